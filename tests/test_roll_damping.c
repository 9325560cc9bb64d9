/* Viscous roll damping (bodies/roll_damping.h) against independent computations. */
#include "tests/support/test_support.h"

#include <stdio.h>

#include "bodies/roll_damping.h"

#define PI 3.14159265358979323846

/* B_eq from equal dissipation: integrate the quadratic moment's work over one cycle numerically. */
static void test_equivalent_linearisation(void **state)
{
    (void)state;
    gf_roll_damping d = {53360.0, 4.0e6};
    const double w = 1.5, a = 0.14;
    const int n = 200000;
    double work = 0.0;
    for (int i = 0; i < n; i++) { /* midpoint rule over one period */
        double t = (i + 0.5) * (2 * PI / w) / n, pd = a * w * cos(w * t);
        work += -gf_roll_damping_moment(&d, pd) * pd * (2 * PI / w) / n;
    }
    /* a linear damper B_eq dissipates pi w a^2 B_eq per cycle */
    gf_assert_rel(gf_roll_damping_equivalent(&d, w, a), work / (PI * w * a * a), 1e-8);
    gf_assert_rel(gf_roll_damping_quadratic_from_equivalent(gf_roll_damping_equivalent(&d, w, a) - d.linear, w, a),
                  d.quadratic, 1e-12);
}

/* Kato's laminar friction against Stokes' second problem: a surface oscillating tangentially
 * with speed U cos(w t) feels a wall shear whose in-phase part is rho U sqrt(w nu / 2)
 * (Stokes 1851), so a surface S at radius r rolling at phi' has B = rho S r^2 sqrt(w nu / 2).
 * Kato's C_f = 1.328 / sqrt(0.512 (r phi_a)^2 w / nu) gives B_F = 4/(3 pi) 1.328 / sqrt(0.512)
 * rho S r^2 sqrt(w nu): 1.114 times Stokes, independent of amplitude. */
static void test_friction_stokes_limit(void **state)
{
    (void)state;
    const double rho = 1025, nu = 1.14e-6, S = 300.0, r = 3.0, w = 1.3;
    const double stokes = rho * S * r * r * sqrt(w * nu / 2.0);
    const double ratio = 4.0 / (3.0 * PI) * 1.328 / sqrt(0.512) * sqrt(2.0);
    for (double a = 0.02; a < 0.5; a *= 3.0) {
        double B = gf_ikeda_friction_kato(rho, nu, S, r, w, a, 0);
        gf_assert_rel(B / stokes, ratio, 1e-12);
        /* the turbulent correction only adds */
        assert_true(gf_ikeda_friction_kato(rho, nu, S, r, w, a, 1) > B);
    }
    gf_assert_rel(ratio, 1.11398, 1e-4);
}

/* Lewis forms: the circle, and the round trip H0, sigma -> a1, a3 -> H0, sigma. */
static void test_lewis(void **state)
{
    (void)state;
    double a1, a3;
    gf_lewis_coefficients(1.0, PI / 4.0, &a1, &a3);
    gf_assert_close(a1, 0.0, 1e-12);
    gf_assert_close(a3, 0.0, 1e-12);
    const double H0s[3] = {0.8, 1.2, 1.6}, sig[3] = {0.7, 0.85, 0.95};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            gf_lewis_coefficients(H0s[i], sig[j], &a1, &a3);
            gf_assert_rel(gf_lewis_sigma(a1, a3), sig[j], 1e-10);
            gf_assert_rel((1 + a1 + a3) / (1 - a1 + a3), H0s[i], 1e-10);
        }
}

/* Eddy making: a circular section rolling about its centre sheds (almost) no eddies (Ikeda's
 * C_R is then ~1e-3 of a full section's), and a full box-like section with a small bilge
 * radius has C_R of order 1 (0.82 here; the sharp-cornered limit of Ikeda 1978 is of that order). */
static void test_eddy_limits(void **state)
{
    (void)state;
    const double d = 2.0;
    double circle = gf_ikeda_eddy_coefficient(2 * d, d, PI / 4.0, 0.0, d);
    double box = gf_ikeda_eddy_coefficient(2.5 * d, d, 0.98, 0.0, 0.1 * d);
    assert_true(box > 0.3 && box < 3.0);
    assert_true(circle < 1e-2 * box);
}

/* Bilge keel normal force: as phi_a -> 0 the Keulegan-Carpenter term of C_D dominates and
 * B_BKN -> 8/(3 pi) rho r_b^2 l b^2 w f 22.5 / pi (independent of amplitude); the hull-pressure
 * part and the total are positive; lift is zero at zero speed. */
static void test_bilge_keel(void **state)
{
    (void)state;
    gf_ikeda_hull h;
    gf_ikeda_hull_default(&h);
    gf_ikeda_components c;
    gf_error err = {0};
    const double w = 1.5;
    assert_int_equal(gf_ikeda_estimate(&h, w, 1e-7, &c, &err), GF_OK);
    const double f = 1.0 + 0.3 * exp(-160.0 * (1.0 - h.midship_coefficient));
    const double lim = 8.0 / (3.0 * PI) * h.rho * c.r_b * c.r_b * h.bk_length * h.bk_breadth * h.bk_breadth * w * f *
                       22.5 / PI;
    gf_assert_rel(c.bk_normal, lim, 1e-5);
    assert_int_equal(gf_ikeda_estimate(&h, w, 0.14, &c, &err), GF_OK);
    assert_true(c.bk_pressure > 0.0 && c.bk_normal > c.bk_pressure);
    assert_true(c.friction > 0.0 && c.eddy > 0.0);
    gf_assert_close(c.lift, 0.0, 0.0);
    gf_assert_close(c.total, c.friction + c.eddy + c.bk_normal + c.bk_pressure, 1e-9 * c.total);
    /* no keels, no keel damping */
    h.bk_length = 0.0;
    assert_int_equal(gf_ikeda_estimate(&h, w, 0.14, &c, &err), GF_OK);
    gf_assert_close(c.bk_normal + c.bk_pressure, 0.0, 0.0);
    /* bad input */
    h.draft = -1.0;
    assert_int_equal(gf_ikeda_estimate(&h, w, 0.14, &c, &err), GF_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_equivalent_linearisation), cmocka_unit_test(test_friction_stokes_limit),
        cmocka_unit_test(test_lewis), cmocka_unit_test(test_eddy_limits), cmocka_unit_test(test_bilge_keel)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
