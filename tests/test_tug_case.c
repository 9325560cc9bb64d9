/* Tug geometry from a case file: the defaults are the paper's principal dimensions and pass the checks,
 * overrides reach the geometry, inconsistent values are reported. */
#include "tests/support/test_support.h"

#include <string.h>

#include "cases/case.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"

static void test_tug_case_defaults(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_non_null(c);
    assert_int_equal(gf_case_load_string(c, "", "empty", &err), GF_OK);
    gf_tug_geometry a, b;
    assert_int_equal(gf_tug_geometry_default(&a, &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &b, &err), GF_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(b.propeller_blades, 4);
    assert_true(b.panels_across >= 1);
    /* the paper's Table 2 through the ship section */
    gf_assert_close(b.length_overall, 32.2, 0);
    gf_assert_close(b.breadth, 9.1, 0);
    gf_assert_close(b.depth, 4.5, 0);
    gf_assert_close(b.draft, 3.8, 0);
    gf_case_free(&c);
}

static void test_tug_case_overrides(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_file(c, gf_test_path("cases/tug.cfg"), &err), GF_OK);
    assert_int_equal(gf_case_set(c, "tug.rudder_chord=1.2", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "mesh.symmetry=\"none\"", &err), GF_OK); /* blades need the whole mesh */
    assert_int_equal(gf_case_set(c, "tug.propeller_blades=5", &err), GF_OK);
    gf_tug_geometry g;
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    gf_assert_close(g.rudder_chord, 1.2, 0);
    assert_int_equal(g.propeller_blades, 5);
    /* in range for the schema, inconsistent with the hull: the nozzle would hit the keel */
    assert_int_equal(gf_case_set(c, "tug.shaft_height=0.6", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "shaft_height"));
    gf_case_free(&c);
}

/* The appendage switches, the blade count 0, the appendage refinement and mesh.symmetry reach
 * the geometry; a half mesh with blades, a propeller without skeg and x symmetry are refused. */
static void test_tug_case_model_keys(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_file(c, gf_test_path("cases/tug.cfg"), &err), GF_OK);
    gf_tug_geometry g;
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    /* the default case: every appendage, the propeller as its hub, the port half */
    assert_true(g.with_skeg && g.with_propeller && g.with_nozzle && g.with_rudder && g.with_bilge_keels);
    assert_int_equal(g.half, 1);
    assert_int_equal(g.propeller_blades, 0);
    gf_assert_close(g.panels_across_size, 0.5, 0); /* the appendages refine with the hull below 0.5 m */
    assert_int_equal(gf_case_set(c, "tug.propeller_blades=4", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_EINVAL); /* 4 blades on a half mesh */
    assert_non_null(strstr(err.message, "propeller_blades"));
    gf_error_clear(&err);
    assert_int_equal(gf_case_set(c, "mesh.symmetry=\"none\"", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    assert_int_equal(g.half, 0);
    assert_int_equal(g.propeller_blades, 4);
    gf_assert_close(g.tip_panel_ratio, 1.0, 0); /* the schema's default */
    assert_int_equal(gf_case_set(c, "tug.tip_panel_ratio=0.05", &err), GF_OK); /* in the key's range, */
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_EINVAL);      /* not 0 nor >= 0.1 */
    assert_non_null(strstr(err.message, "tip_panel_ratio"));
    gf_error_clear(&err);
    assert_int_equal(gf_case_set(c, "tug.tip_panel_ratio=0.5", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    gf_assert_close(g.tip_panel_ratio, 0.5, 0);
    assert_int_equal(gf_case_set(c, "mesh.symmetry=\"y\"", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "tug.propeller_blades=0", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "tug.panels_across_size=1.0", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "tug.bilge_keels=false", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    assert_int_equal(g.half, 1);
    assert_int_equal(g.propeller_blades, 0);
    assert_int_equal(g.with_bilge_keels, 0);
    gf_assert_close(g.panels_across_size, 1.0, 0);
    assert_int_equal(gf_case_set(c, "tug.skeg=false", &err), GF_OK); /* the hub runs out of the skeg */
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "skeg"));
    gf_error_clear(&err);
    assert_int_equal(gf_case_set(c, "tug.propeller=false", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_OK);
    assert_int_equal(gf_case_set(c, "mesh.symmetry=\"xy\"", &err), GF_OK);
    assert_int_equal(gf_tug_geometry_from_case(c, &g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "mesh.symmetry"));
    gf_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tug_case_defaults),
        cmocka_unit_test(test_tug_case_overrides),
        cmocka_unit_test(test_tug_case_model_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
