/* The seed paper's Section 4 model (bodies/paper_model.h) against Table 5 and against
 * analytic properties. Table 5 of Li et al. (2022), H = 0.5 / 1.5 / 2.5 m, T = 3.0 s:
 *   Phi_B (0-100 s, gyro off) 2.75 / 8.19 / 9.98 deg, Phi_A (100-200 s) 0.47 / 2.57 / 5.45 deg,
 *   R 82.9 / 68.6 / 45.3 %.
 * What is asserted (and why):
 *  - as printed (spin in rad/s, H = 267 kN m s), the anti-roll rate is far below Table 5:
 *    less than 0.6 x the table at every height, both with the printed wave slope and with the
 *    slope calibrated on Phi_B(0.5 m) (so the gap is not a matter of the sea);
 *  - reading the 2000 r/min as 2000 rad/s (H = 2.55e6 N m s), with the calibrated slope, the
 *    anti-roll rate lies within 20 percentage points of Table 5 at every height and closer to it
 *    than the printed reading. Measured (Cb 0.45, window 1.1 T_n): 87.6 / 53.1 / 30.0 %;
 *    Cb 0.50 gives 90.1 / 56.5 / 31.8 % and Cb 0.60 gives 93.0 / 92.3 / 64.5 %: the table lies
 *    inside the displacement uncertainty.
 *  - Table 5's gyro-off column is not linear in H (9.98 / 2.75 = 3.6 for a 5x wave), which no
 *    linear gyro-off model (as printed) can reproduce; ours gives 13.75 deg at 2.5 m. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "bodies/paper_model.h"
#include "solver/setup/td_paper.h"
#include "cases/case.h"
#include "solver/td/waves.h"

#define PI 3.14159265358979323846
#define DEG (180.0 / PI)

static const double table_H[3] = {0.5, 1.5, 2.5};
static const double table_R[3] = {0.829, 0.686, 0.453};
static const double calibrated_slope = 0.367; /* Phi_B(0.5 m) = 2.75 deg with Cb 0.45 */

static void run(int units, double H, double slope, gf_paper_result *r)
{
    gf_paper_params p;
    gf_paper_params_default(&p);
    p.spin_units = units;
    p.wave_height = H;
    p.slope_factor = slope;
    gf_error err = {0};
    assert_int_equal(gf_paper_model_run(&p, r, &err), GF_OK);
}

static void test_angular_momentum(void **state)
{
    (void)state;
    gf_paper_params p;
    gf_paper_params_default(&p);
    double D, a, k, H;
    assert_int_equal(gf_paper_model_derived(&p, &D, &a, &k, &H, NULL), GF_OK);
    gf_assert_rel(H, 267.0e3, 1e-3); /* Table 1 "267.0" kN m s */
    p.spin_units = GF_PAPER_SPIN_RPM_AS_RAD_S;
    double H2;
    assert_int_equal(gf_paper_model_derived(&p, NULL, NULL, NULL, &H2, NULL), GF_OK);
    gf_assert_rel(H2 / H, 60.0 / (2.0 * PI), 1e-12); /* the "9.5 times" */
    /* D = rho g Cb L B T and alpha_m0 = k H / 2 with k = w^2 / g */
    gf_assert_rel(D, 1025.0 * 9.81 * 0.45 * 32.2 * 9.1 * 3.8, 1e-12);
    const double w = 2 * PI / 3.0;
    gf_assert_rel(a, w * w / 9.81 * 1.5 / 2.0, 1e-12);
}

static void test_wavenumber(void **state)
{
    (void)state;
    const double w = 2 * PI / 3.0, g = 9.81;
    gf_assert_rel(gf_wavenumber(w, 16.0, g), w * w / g, 2e-6); /* the paper's 16 m is deep at T = 3 s */
    const double w8 = 2 * PI / 8.0, k = gf_wavenumber(w8, 16.0, g);
    gf_assert_rel(g * k * tanh(k * 16.0), w8 * w8, 1e-12);
    assert_true(k > w8 * w8 / g); /* shallower water, shorter wave */
}

/* Gyro never on: the long-run mean peak amplitude equals the analytic steady amplitude
 * D h alpha / |D h - (I+J) w^2 + i K w| (checks the integrator and the amplitude metric). */
static void test_steady_state_gyro_off(void **state)
{
    (void)state;
    gf_paper_params p;
    gf_paper_params_default(&p);
    p.gyro_on = p.gyro_off = 1e9;
    p.duration = 1000.0;
    p.metric_split = 800.0;
    gf_paper_result r;
    gf_error err = {0};
    assert_int_equal(gf_paper_model_run(&p, &r, &err), GF_OK);
    gf_assert_rel(r.phi_a, r.steady_amplitude_off, 2e-3);
    gf_assert_close(r.beta_max, 0.0, 0.0);
    gf_paper_result_free(&r);
}

/* The two readings against Table 5 (see the header of this file). */
static void test_table5_readings(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++) {
        gf_paper_result printed, printed_cal, rpm_cal;
        run(GF_PAPER_SPIN_RAD_S, table_H[i], 1.0, &printed);
        run(GF_PAPER_SPIN_RAD_S, table_H[i], calibrated_slope, &printed_cal);
        run(GF_PAPER_SPIN_RPM_AS_RAD_S, table_H[i], calibrated_slope, &rpm_cal);
        printf("H %.1f m: printed R %.1f %% (slope kH/2), %.1f %% (calibrated); rpm-as-rad/s R %.1f %% "
               "(Phi_B %.2f, Phi_A %.2f deg); Table 5 %.1f %%\n",
               table_H[i], 100 * printed.anti_roll, 100 * printed_cal.anti_roll, 100 * rpm_cal.anti_roll,
               rpm_cal.phi_b * DEG, rpm_cal.phi_a * DEG, 100 * table_R[i]);
        if (!(printed.anti_roll < 0.6 * table_R[i]) || !(printed_cal.anti_roll < 0.6 * table_R[i]))
            fail_msg("H %.1f: printed physics gives R %.3f / %.3f, not far below Table 5's %.3f", table_H[i],
                     printed.anti_roll, printed_cal.anti_roll, table_R[i]);
        if (!(fabs(rpm_cal.anti_roll - table_R[i]) < 0.20))
            fail_msg("H %.1f: rpm-as-rad/s R %.3f outside 20 points of Table 5's %.3f", table_H[i], rpm_cal.anti_roll,
                     table_R[i]);
        assert_true(fabs(rpm_cal.anti_roll - table_R[i]) < fabs(printed_cal.anti_roll - table_R[i]));
        if (i == 0)
            gf_assert_rel(rpm_cal.phi_b * DEG, 2.75, 0.01); /* the calibration itself */
        gf_paper_result_free(&printed);
        gf_paper_result_free(&printed_cal);
        gf_paper_result_free(&rpm_cal);
    }
}

/* Gyro off, the model is linear: Phi_B scales with H (Table 5's 2.5 m column does not). */
static void test_gyro_off_linear_in_height(void **state)
{
    (void)state;
    gf_paper_result a, b;
    run(GF_PAPER_SPIN_RAD_S, 0.5, calibrated_slope, &a);
    run(GF_PAPER_SPIN_RAD_S, 2.5, calibrated_slope, &b);
    gf_assert_rel(b.phi_b / a.phi_b, 5.0, 1e-9);
    assert_true(fabs(9.98 / 2.75 - 5.0) > 1.0);
    /* the gyro is off in 0-100 s: beta stays 0 there, and the levels are -1 */
    for (int i = 0; i < a.nt && a.t[i] < 100.0 - 1e-9; i++) {
        gf_assert_close(a.beta[i], 0.0, 0.0);
        assert_int_equal(a.level[i], -1);
    }
    gf_paper_result_free(&a);
    gf_paper_result_free(&b);
}

/* Halving the RK4 step changes Phi_A by less than 1e-4 (relative). */
static void test_step_convergence(void **state)
{
    (void)state;
    for (int u = 0; u < 2; u++) {
        gf_paper_params p;
        gf_paper_params_default(&p);
        p.spin_units = u;
        p.slope_factor = calibrated_slope;
        gf_paper_result r1, r2;
        assert_int_equal(gf_paper_model_run(&p, &r1, NULL), GF_OK);
        p.dt /= 2.0;
        assert_int_equal(gf_paper_model_run(&p, &r2, NULL), GF_OK);
        gf_assert_rel(r2.phi_a, r1.phi_a, 1e-4);
        gf_paper_result_free(&r1);
        gf_paper_result_free(&r2);
    }
}

/* From a case: the shipped case files load and give the parameters they say. */
static void test_params_from_case(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_non_null(c);
    assert_int_equal(gf_case_load_file(c, gf_test_path("cases/paper_section4_rpm.cfg"), &err), GF_OK);
    gf_paper_params p;
    assert_int_equal(gf_paper_model_params_from_case(c, &p, &err), GF_OK);
    assert_int_equal(p.spin_units, GF_PAPER_SPIN_RPM_AS_RAD_S);
    /* the slope comes from the tug's BEM roll excitation (solver/setup/td_paper.h), not a typed-in factor */
    assert_string_equal(gf_case_string(c, "paper.slope_hydro"), "cases/tug.cfg");
    gf_assert_close(p.wave_period, 3.0, 0.0);
    gf_assert_close(p.duration, 200.0, 0.0);
    gf_assert_close(p.gyro_on, 100.0, 0.0);
    gf_assert_close(p.roll_inertia, 2370000.0, 0.0);
    assert_true(isinf(p.depth));
    assert_int_equal(gf_case_set(c, "waves.hs=0.5", &err), GF_OK);
    assert_int_equal(gf_paper_model_params_from_case(c, &p, &err), GF_OK);
    gf_assert_close(p.wave_height, 0.5, 0.0);
    gf_case_free(&c);
    c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_file(c, gf_test_path("cases/paper_section4.cfg"), &err), GF_OK);
    assert_int_equal(gf_paper_model_params_from_case(c, &p, &err), GF_OK);
    assert_int_equal(p.spin_units, GF_PAPER_SPIN_RAD_S);
    gf_assert_close(p.slope_factor, 1.0, 0.0);
    gf_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_angular_momentum),      cmocka_unit_test(test_wavenumber),
        cmocka_unit_test(test_steady_state_gyro_off), cmocka_unit_test(test_table5_readings),
        cmocka_unit_test(test_gyro_off_linear_in_height), cmocka_unit_test(test_step_convergence),
        cmocka_unit_test(test_params_from_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
