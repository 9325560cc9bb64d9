/* Meshes and stability from case files. */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/setup/mesh_case.h"
#include "mesh/mesh_ops.h"

static gf_case *load(const char *text)
{
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_non_null(c);
    if (gf_case_load_string(c, text, "test.cfg", &err) != GF_OK)
        fail_msg("case: %s", err.message);
    return c;
}

static void test_sources(void **state)
{
    (void)state;
    const char *texts[] = {
        "mesh = { source = \"hemisphere\"; radius = 2.0; size = 0.4; };",
        "mesh = { source = \"sphere\"; radius = 1.0; depth = 3.0; size = 0.4; };",
        "mesh = { source = \"cylinder\"; radius = 1.0; draft = 2.0; size = 0.4; symmetry = \"xy\"; lid = true; };",
        "mesh = { source = \"box\"; length = 8.0; breadth = 3.0; draft = 1.5; size = 0.5; };",
    };
    const double volume_rel[] = {2.0 / 3.0 * M_PI * 8.0, 4.0 / 3.0 * M_PI, M_PI * 2.0, 36.0};
    const double tol[] = {2e-2, 7e-2, 3e-2, 1e-14}; /* coarse inscribed polyhedra: a few % low */
    for (int k = 0; k < 4; k++) {
        gf_case *c = load(texts[k]);
        gf_error err = {0};
        gf_mesh *m = NULL;
        assert_int_equal(gf_mesh_from_case(c, &m, &err), GF_OK);
        gf_hydrostatics hs;
        assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
        gf_assert_rel(hs.volume, volume_rel[k], tol[k]);
        if (k == 2) {
            int counts[GF_PART_COUNT];
            gf_mesh_part_counts(m, counts);
            assert_int_equal(m->symmetry, GF_SYM_XY);
            assert_true(counts[GF_PART_LID] > 0);
        }
        gf_mesh_free(&m);
        gf_case_free(&c);
    }
}

static void test_file_and_unsupported(void **state)
{
    (void)state;
    char text[600];
    snprintf(text, sizeof text, "mesh = { source = \"file\"; file = \"%s\"; };",
             gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.gdf"));
    gf_case *c = load(text);
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_mesh_from_case(c, &m, &err), GF_OK);
    assert_int_equal(m->npanel, 1344);
    gf_mesh_free(&m);
    gf_case_free(&c);
    c = load("mesh = { source = \"file\"; };");
    assert_int_equal(gf_mesh_from_case(c, &m, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "mesh.file"));
    gf_case_free(&c);
    c = load("mesh = { source = \"cad\"; };");
    gf_error e2 = {0};
    assert_int_equal(gf_mesh_from_case(c, &m, &e2), GF_EINVAL);
    assert_non_null(strstr(e2.message, "needs mesh.file"));
    assert_null(m);
    gf_case_free(&c);
}

/* ship.gm_t places the CoG so that GM_T is the target; ship.cog otherwise; nothing: no CoG. */
static void test_stability(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_hydrostatics hs;
    gf_stability st;
    double rho, g;
    int have;
    gf_case *c = load("environment = { rho = 1000.0; g = 9.8; };\n"
                      "ship = { gm_t = 0.75; cog = [1.0, 0.0, 5.0]; };\n"
                      "mesh = { source = \"box\"; length = 10.0; breadth = 4.0; draft = 2.0; size = 1.0; };");
    assert_int_equal(gf_mesh_from_case(c, &m, &err), GF_OK);
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
    assert_int_equal(gf_mesh_case_stability(c, &hs, NULL, 0, 0, &have, &st, &rho, &g, &err), GF_OK);
    assert_true(have);
    gf_assert_close(rho, 1000.0, 0);
    gf_assert_close(g, 9.8, 0);
    gf_assert_rel(st.gm_t, 0.75, 1e-13);
    gf_assert_rel(st.cog[2], -1.0 + 16.0 / 24.0 - 0.75, 1e-13); /* zb + B^2/(12 T) - GM */
    gf_assert_close(st.cog[0], 1.0, 0);                          /* x from ship.cog */
    gf_assert_rel(st.restoring[3 * 6 + 3], 1000.0 * 9.8 * 80.0 * 0.75, 1e-12);
    /* mass = rho V, CoG 1 m aft of the centre of buoyancy: C46 = rho g V (xg - xb) */
    gf_assert_rel(st.restoring[3 * 6 + 5], 1000.0 * 9.8 * 80.0 * 1.0, 1e-12);
    /* --cog and --rho override */
    const double cog[3] = {0, 0, -1.0};
    assert_int_equal(gf_mesh_case_stability(c, &hs, cog, 1025.0, 0, &have, &st, &rho, &g, &err), GF_OK);
    gf_assert_rel(st.gm_t, -1.0 + 16.0 / 24.0 + 1.0, 1e-13);
    gf_assert_close(rho, 1025.0, 0);
    gf_case_free(&c);
    c = load("mesh = { source = \"box\"; };");
    assert_int_equal(gf_mesh_case_stability(c, &hs, NULL, 0, 0, &have, &st, &rho, &g, &err), GF_OK);
    assert_false(have);
    gf_case_free(&c);
    gf_mesh_free(&m);
}

/* Which mesh keys act on which mesh.source (the notes of the command line). */
static void test_key_applies(void **state)
{
    (void)state;
    gf_case *c = load("mesh = { source = \"file\"; file = \"hull.gdf\"; };");
    assert_false(gf_mesh_case_key_applies(c, "mesh.radius"));
    assert_false(gf_mesh_case_key_applies(c, "mesh.size")); /* no Gmsh lid asked for */
    assert_false(gf_mesh_case_key_applies(c, "mesh.stl_tolerance"));
    assert_false(gf_mesh_case_key_applies(c, "tug.nstation"));
    assert_false(gf_mesh_case_key_applies(c, "mesh.symmetry")); /* files carry their own */
    assert_true(gf_mesh_case_key_applies(c, "mesh.cut_waterline"));
    assert_true(gf_mesh_case_key_applies(c, "environment.depth")); /* not a mesh key */
    assert_true(gf_mesh_case_key_applies(c, "ship.length"));
    gf_case_free(&c);
    c = load("mesh = { source = \"file\"; file = \"hull.STL\"; lid = true; };");
    assert_true(gf_mesh_case_key_applies(c, "mesh.size")); /* the lid is meshed at mesh.size */
    assert_true(gf_mesh_case_key_applies(c, "mesh.stl_tolerance"));
    gf_case_free(&c);
    c = load("mesh = { source = \"hemisphere\"; };");
    assert_true(gf_mesh_case_key_applies(c, "mesh.radius"));
    assert_true(gf_mesh_case_key_applies(c, "mesh.size"));
    assert_false(gf_mesh_case_key_applies(c, "mesh.depth"));
    assert_false(gf_mesh_case_key_applies(c, "mesh.file"));
    assert_false(gf_mesh_case_key_applies(c, "tug.skeg_x_fwd"));
    assert_false(gf_mesh_case_key_applies(c, "cad.waterplane_z"));
    gf_case_free(&c);
    c = load("mesh = { source = \"tug\"; };");
    assert_true(gf_mesh_case_key_applies(c, "tug.skeg_x_fwd"));
    assert_true(gf_mesh_case_key_applies(c, "mesh.symmetry"));
    assert_false(gf_mesh_case_key_applies(c, "mesh.lid"));
    gf_case_free(&c);
}

/* The inertia forms: none (unknown), radii of gyration and the tensor about the reference
 * point, the tug's roll inertia and gyradii about the CoG; two forms or a tensor that is not
 * a body are refused. */
static void test_inertia(void **state)
{
    (void)state;
    gf_stability st;
    memset(&st, 0, sizeof st);
    st.mass = 2000.0;
    st.cog[2] = -0.5;
    st.ref[2] = -0.5;
    double I[9];
    int given = 1;
    gf_error err = {0};
    char missing[400];
    gf_case *c = load("");
    assert_int_equal(gf_mesh_case_inertia_form(c, missing, sizeof missing), GF_INERTIA_NONE);
    assert_non_null(strstr(missing, "ship.radii_of_gyration"));
    assert_non_null(strstr(missing, "ship.inertia"));
    assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &err), GF_OK);
    assert_false(given);
    assert_true(isnan(I[0]) && isnan(I[4]));
    gf_case_free(&c);
    c = load("ship = { radii_of_gyration = [0.5, 1.0, 2.0]; };");
    assert_int_equal(gf_mesh_case_inertia_form(c, NULL, 0), GF_INERTIA_RADII);
    assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &err), GF_OK);
    assert_true(given);
    gf_assert_close(I[0], 500.0, 0);
    gf_assert_close(I[4], 2000.0, 0);
    gf_assert_close(I[8], 8000.0, 0);
    gf_assert_close(I[1], 0.0, 0);
    gf_case_free(&c);
    c = load("ship = { inertia = [100.0, 200.0, 250.0, -10.0, 5.0, 0.0]; };");
    assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &err), GF_OK);
    assert_true(given);
    gf_assert_close(I[1], -10.0, 0);
    gf_assert_close(I[3], -10.0, 0);
    gf_assert_close(I[2], 5.0, 0);
    gf_assert_close(I[6], 5.0, 0);
    gf_assert_close(I[8], 250.0, 0);
    gf_case_free(&c);
    /* the tug's form, about the CoG, moved to a reference point 1 m below it */
    c = load("ship = { length = 20.0; roll_inertia = 3000.0; pitch_gyradius = 0.25; yaw_gyradius = 0.2; };");
    st.ref[2] = -1.5;
    assert_int_equal(gf_mesh_case_inertia_form(c, NULL, 0), GF_INERTIA_TUG);
    assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &err), GF_OK);
    gf_assert_rel(I[0], 3000.0 + 2000.0 * 1.0, 1e-15);
    gf_assert_rel(I[4], 2000.0 * 25.0 + 2000.0 * 1.0, 1e-15);
    gf_assert_rel(I[8], 2000.0 * 16.0, 1e-15); /* r along z: no shift about z */
    st.ref[2] = -0.5;
    gf_case_free(&c);
    /* incomplete: the roll inertia alone names the two gyradii */
    c = load("ship = { roll_inertia = 3000.0; };");
    assert_int_equal(gf_mesh_case_inertia_form(c, missing, sizeof missing), GF_INERTIA_NONE);
    assert_non_null(strstr(missing, "ship.pitch_gyradius and ship.yaw_gyradius"));
    assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &err), GF_OK);
    assert_false(given);
    gf_case_free(&c);
    /* refused: two forms; a tensor of 4 numbers; a non-symmetric 9; radii about a reference
     * point 2 m from the CoG that are shorter than 2 m */
    const char *bad[] = {"ship = { radii_of_gyration = [1.0, 1.0, 1.0]; roll_inertia = 5.0; };",
                         "ship = { inertia = [1.0, 1.0, 1.0, 0.0]; };",
                         "ship = { inertia = [1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; };",
                         "ship = { radii_of_gyration = [1.0, 1.0]; };",
                         "ship = { radii_of_gyration = [1.0, 1.0, 1.0]; };"};
    const char *word[] = {"more than one form", "6 numbers", "symmetric", "3 numbers", "positive definite"};
    for (int k = 0; k < 5; k++) {
        c = load(bad[k]);
        if (k == 4)
            st.ref[2] = 1.5;
        gf_error e = {0};
        assert_int_equal(gf_mesh_case_inertia(c, &st, I, &given, &e), GF_EINVAL);
        if (strstr(e.message, word[k]) == NULL)
            fail_msg("case %d: '%s' does not say '%s'", k, e.message, word[k]);
        gf_case_free(&c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sources),
        cmocka_unit_test(test_file_and_unsupported),
        cmocka_unit_test(test_stability),
        cmocka_unit_test(test_key_applies),
        cmocka_unit_test(test_inertia),
    };
    return cmocka_run_group_tests_name("mesh_case", tests, NULL, NULL);
}
