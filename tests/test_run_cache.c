/* The hydro.h5 cache of `gyroflume run` (gf_hydro_cache_key, solver/setup/td_case.h): the key
 * changes with every input of the mesh, the hydrostatics and the BEM (including the tug's hull
 * form and the contents of a mesh file), and does not change with the keys of the waves, the
 * gyro, the simulation, or bem.threads, so sweeps over those share one BEM. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/setup/td_case.h"

static const char base[] = "environment = { depth = \"inf\"; };\n"
                           "ship = { gm_t = 0.3; roll_inertia = 40000.0; };\n"
                           "mesh = { source = \"cylinder\"; radius = 2.0; draft = 1.5; size = 1.0; };\n"
                           "bem = { periods = [6.0, 4.0, 3.0]; headings = [90.0]; limits = false; };\n";

/* Key of the base case with one override (NULL: none). */
static void key_with(const char *text, const char *set, char hex[65])
{
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_non_null(c);
    if (gf_case_load_string(c, text, "cache-test", &err))
        fail_msg("case: %s", err.message);
    if (set && gf_case_set(c, set, &err))
        fail_msg("--set %s: %s", set, err.message);
    if (gf_hydro_cache_key(c, hex, &err))
        fail_msg("key: %s", err.message);
    gf_case_free(&c);
}

static void test_key_inputs(void **state)
{
    (void)state;
    char k0[65], k[65];
    key_with(base, NULL, k0);
    assert_int_equal(strlen(k0), 64);
    key_with(base, NULL, k);
    assert_string_equal(k0, k); /* deterministic */

    /* Keys that do not feed the BEM: the same file. */
    static const char *same[] = {"waves.hs=2.5",          "waves.period=6.0",     "waves.heading=60.0",
                                 "waves.seed=7",          "gyro.spin_rpm=1000.0", "gyro.controller=\"damper\"",
                                 "sim.dt=0.005",          "sim.duration=100.0",   "sim.radiation=\"convolution\"",
                                 "bem.threads=2",         "paper.slope_factor=0.5", NULL};
    for (int i = 0; same[i]; i++) {
        key_with(base, same[i], k);
        if (strcmp(k, k0) != 0)
            fail_msg("--set %s changed the hydro.h5 key", same[i]);
    }
    /* Every input of the mesh, hydrostatics and BEM: a new file. */
    static const char *differ[] = {"mesh.size=0.5",          "mesh.radius=2.1",
                                   "bem.periods=[6.0, 4.0]", "bem.headings=[90.0, 180.0]",
                                   "bem.limits=true",        "bem.lid=\"none\"",
                                   "environment.depth=16.0", "environment.rho=1000.0",
                                   "ship.gm_t=0.4",          "ship.roll_inertia=50000.0",
                                   "ship.cog=[0.0, 0.0, -0.4]", "tug.bilge_keel_depth=0.5",
                                   "tug.nstation=25",        "cad.waterplane_z=0.1",
                                   NULL};
    for (int i = 0; differ[i]; i++) {
        key_with(base, differ[i], k);
        if (strcmp(k, k0) == 0)
            fail_msg("--set %s left the hydro.h5 key unchanged", differ[i]);
    }
}

/* A mesh file enters by its contents, not only its name. */
static void test_key_mesh_file(void **state)
{
    (void)state;
    char path[512], text[1024], k1[65], k2[65], k3[65];
    snprintf(path, sizeof path, "%s/body.gdf", gf_test_tmpdir());
    snprintf(text, sizeof text, "mesh = { source = \"file\"; file = \"%s\"; };\n", path);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("test body\n9.81 1.0\n0 0\n1\n0 0 -1  1 0 -1  1 1 -1  0 1 -1\n", f);
    fclose(f);
    key_with(text, NULL, k1);
    key_with(text, NULL, k2);
    assert_string_equal(k1, k2);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("test body\n9.81 1.0\n0 0\n1\n0 0 -1  1 0 -1  1 1 -1  0 1 -1.5\n", f);
    fclose(f);
    key_with(text, NULL, k3);
    assert_string_not_equal(k1, k3);
    /* an unreadable mesh file is an error naming the key, not a key of its name */
    remove(path);
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_string(c, text, "cache-test", &err), 0);
    assert_int_not_equal(gf_hydro_cache_key(c, k3, &err), 0);
    assert_non_null(strstr(err.message, "mesh.file"));
    gf_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_key_inputs),
        cmocka_unit_test(test_key_mesh_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
