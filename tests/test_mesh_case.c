/* Meshes and stability from case files. */
#include "tests/support/test_support.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sources),
        cmocka_unit_test(test_file_and_unsupported),
        cmocka_unit_test(test_stability),
    };
    return cmocka_run_group_tests_name("mesh_case", tests, NULL, NULL);
}
