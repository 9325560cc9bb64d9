/* Richardson extrapolation (postproc/convergence.h) on sequences of known order, and on the
 * hemisphere's hydrostatics, whose exact values are known (V = 2/3 pi r^3, Awp = pi r^2). */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdio.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "postproc/convergence.h"

static void known_order_uniform(void **state)
{
    (void)state;
    double h[3] = {1.0, 0.5, 0.25}, f[3];
    for (int k = 0; k < 3; k++)
        f[k] = 2.0 + 3.0 * h[k] * h[k];
    gf_richardson r;
    gf_richardson_estimate(h, f, &r);
    assert_int_equal(r.status, GF_RICHARDSON_MONOTONE);
    gf_assert_close(r.order, 2.0, 1e-9);
    gf_assert_close(r.extrapolated, 2.0, 1e-9);
    /* GCI = 1.25 |e| / f_f / (r^p - 1): e = f_f - f_m = 3 (0.0625 - 0.25) */
    gf_assert_rel(r.gci_fine, 1.25 * fabs(3 * (0.0625 - 0.25)) / f[2] / 3.0, 1e-9);
    gf_assert_rel(r.rel_change, fabs(f[2] - f[1]) / f[2], 1e-12);
}

static void known_order_unequal_ratios(void **state)
{
    (void)state;
    /* f = 5 - 0.7 h^1.5 on sizes with ratios 1.6 and 2.5 */
    double h[3] = {0.8, 0.5, 0.2}, f[3];
    for (int k = 0; k < 3; k++)
        f[k] = 5.0 - 0.7 * pow(h[k], 1.5);
    gf_richardson r;
    gf_richardson_estimate(h, f, &r);
    assert_int_equal(r.status, GF_RICHARDSON_MONOTONE);
    gf_assert_close(r.order, 1.5, 1e-8);
    gf_assert_close(r.extrapolated, 5.0, 1e-8);
}

static void first_order(void **state)
{
    (void)state;
    double h[3] = {0.9, 0.3, 0.1}, f[3];
    for (int k = 0; k < 3; k++)
        f[k] = -1.0 + 0.25 * h[k];
    gf_richardson r;
    gf_richardson_estimate(h, f, &r);
    gf_assert_close(r.order, 1.0, 1e-8);
    gf_assert_close(r.extrapolated, -1.0, 1e-9);
}

static void not_monotone(void **state)
{
    (void)state;
    gf_richardson r;
    double h[3] = {1.0, 0.5, 0.25};
    double osc[3] = {1.0, 1.2, 1.1};
    gf_richardson_estimate(h, osc, &r);
    assert_int_equal(r.status, GF_RICHARDSON_OSCILLATORY);
    assert_true(isnan(r.order));
    double grow[3] = {1.0, 1.1, 1.4}; /* differences grow under refinement */
    gf_richardson_estimate(h, grow, &r);
    assert_int_equal(r.status, GF_RICHARDSON_DIVERGENT);
    double flat[3] = {1.0, 1.5, 1.5};
    gf_richardson_estimate(h, flat, &r);
    assert_int_equal(r.status, GF_RICHARDSON_CONVERGED);
    double bad_h[3] = {0.25, 0.5, 1.0};
    gf_richardson_estimate(bad_h, flat, &r);
    assert_int_equal(r.status, GF_RICHARDSON_BAD_INPUT);
}

/* The hemisphere meshed at three sizes: the polyhedral volume and waterplane converge at
 * second order to the exact values. */
static void hemisphere_volume(void **state)
{
    (void)state;
    double h[3] = {0.4, 0.2, 0.1}, vol[3], awp[3];
    for (int k = 0; k < 3; k++) {
        gf_error err = {0};
        gf_case *c = gf_case_alloc(&err);
        char set[64];
        assert_int_equal(gf_case_set(c, "mesh.source=\"hemisphere\"", &err), GF_OK);
        assert_int_equal(gf_case_set(c, "mesh.radius=1.0", &err), GF_OK);
        snprintf(set, sizeof set, "mesh.size=%g", h[k]);
        assert_int_equal(gf_case_set(c, set, &err), GF_OK);
        gf_mesh *m = NULL;
        assert_int_equal(gf_mesh_from_case(c, &m, &err), GF_OK);
        gf_hydrostatics hs;
        assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
        vol[k] = hs.volume;
        awp[k] = hs.waterplane_area;
        gf_mesh_free(&m);
        gf_case_free(&c);
    }
    gf_richardson r;
    gf_richardson_estimate(h, vol, &r);
    assert_int_equal(r.status, GF_RICHARDSON_MONOTONE);
    assert_true(r.order > 1.7 && r.order < 2.3);
    gf_assert_rel(r.extrapolated, 2.0 / 3.0 * M_PI, 5e-4);
    gf_richardson_estimate(h, awp, &r);
    assert_true(r.order > 1.7 && r.order < 2.3);
    gf_assert_rel(r.extrapolated, M_PI, 2e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(known_order_uniform),   cmocka_unit_test(known_order_unequal_ratios),
        cmocka_unit_test(first_order),           cmocka_unit_test(not_monotone),
        cmocka_unit_test(hemisphere_volume),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
