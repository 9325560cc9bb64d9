/* Controllers (bodies/controller.h): the paper's levels and window, the zero-order hold, the
 * precession-rate servo, the damper design value, and the adaptive law against (a) and (b)
 * in the roll-only model. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "bodies/controller.h"
#include "bodies/roll_model.h"

#define PI 3.14159265358979323846

/* Table 3 as printed: level 4 (gamma = 1) for phi'max <= 0.100, 3 for (0.100, 0.120],
 * 2 for (0.120, 0.281], 1 for (0.281, 0.503], 0 above 0.503 rad/s. */
static void test_paper_levels(void **state)
{
    (void)state;
    gf_controller_params p;
    gf_controller_params_default(&p);
    const double r[] = {0.0, 0.100, 0.1001, 0.120, 0.1201, 0.281, 0.2811, 0.503, 0.5031, 2.0};
    const int lv[] = {4, 4, 3, 3, 2, 2, 1, 1, 0, 0};
    for (int i = 0; i < 10; i++)
        if (gf_controller_paper_level(&p, r[i]) != lv[i])
            fail_msg("rate %g: level %d, Table 3 says %d", r[i], gf_controller_paper_level(&p, r[i]), lv[i]);
    /* and the gains of Table 4 with level 0 off */
    gf_assert_close(p.gamma[0], 0.0, 0.0);
    gf_assert_close(p.gamma[4], 1.0, 0.0);
    gf_assert_close(p.gamma[1], 0.050, 0.0);
}

/* The windowed maximum (Eq. 11): after the roll rate drops from 0.3 to 0.05 rad/s the level stays
 * at 1 (the 0.3 is still in the window) and switches to 4 one window length later; the
 * commanded rate is gamma alpha p - chi b. */
static void test_paper_window_and_command(void **state)
{
    (void)state;
    gf_controller_params p;
    gf_controller_params_default(&p);
    p.window = 2.0;
    gf_error err = {0};
    gf_controller *c = gf_controller_alloc("paper", &p, &err);
    assert_non_null(c);
    gf_gyro_command cmd;
    gf_controller_report rep;
    double t_switch = -1.0;
    for (int k = 0; k <= 600; k++) {
        double t = k * 0.01;
        gf_controller_input in = {t, 0.0, t < 1.0 ? 0.3 : 0.05, 0, 0, 0, 0.2, 0.0, 2.67e5};
        assert_int_equal(gf_controller_update(c, &in, &cmd, &rep), 1);
        if (t < 1.0)
            assert_int_equal(rep.level, 1);
        if (t_switch < 0 && rep.level == 4)
            t_switch = t;
        if (k == 50)
            gf_assert_rel(rep.rate_command, 0.05 * 9.545 * 0.3 - 1.2 * 0.2, 1e-12);
    }
    /* the last 0.3 sample is at t = 0.99; it leaves the window 2.0 s later */
    gf_assert_close(t_switch, 0.99 + 2.0 + 0.01, 0.011);
    gf_assert_rel(rep.rate_command, 1.0 * 9.545 * 0.05 - 1.2 * 0.2, 1e-12);
    gf_controller_free(&c);
    assert_null(c);
}

/* Zero-order hold: stepping every 1 ms, a 50 Hz controller samples exactly at t = 0, 0.02, ...
 * and holds its command in between. */
static void test_zero_order_hold(void **state)
{
    (void)state;
    gf_controller_params p;
    gf_controller_params_default(&p);
    p.rate = 50.0;
    gf_error err = {0};
    gf_controller *c = gf_controller_alloc("paper", &p, &err);
    assert_non_null(c);
    int samples = 0;
    gf_gyro_command held = {0, 0, 0}, cmd;
    for (int k = 0; k < 1000; k++) {
        double t = k * 1e-3;
        gf_controller_input in = {t, 0.0, 0.05 * sin(3.0 * t), 0, 0, 0, 0.0, 0.0, 2.67e5};
        int s = gf_controller_update(c, &in, &cmd, NULL);
        if (s) {
            samples++;
            assert_true(k % 20 == 0);
            held = cmd;
        } else {
            gf_assert_close(cmd.torque, held.torque, 0.0);
        }
    }
    assert_int_equal(samples, 50);
    gf_assert_close(gf_controller_period(c), 0.02, 1e-15);
    gf_controller_free(&c);
}

static gf_roll_model tug_model(gf_gyro_params *g, double *amp, double *w, double *ph, double H, double T)
{
    gf_roll_model m = {0};
    m.inertia = 2.37e6;        /* Table 2 */
    m.restoring = 5.30e6;      /* D h with D from Cb 0.45 (bodies/paper_model.h) */
    m.damping_linear = 53360.0;
    *w = 2 * PI / T;
    /* wave moment C r k H/2 with an effective slope factor r = 0.3 (about what the paper's
       Table 5 gyro-off amplitudes imply; see bodies/paper_model.h) */
    *amp = m.restoring * 0.3 * (*w) * (*w) / 9.81 * H / 2.0;
    *ph = 0.0;
    m.ncomponent = 1;
    m.moment_amp = amp;
    m.moment_freq = w;
    m.moment_phase = ph;
    m.ngyro = 1;
    m.gyro = g;
    gf_controller_params_default(&m.ctrl);
    m.dt = 2e-3;
    m.duration = 200.0;
    return m;
}

/* The precession-rate servo makes b' follow the paper's command gamma alpha phi' - chi b:
 * RMS tracking error below 10 % of the RMS command (velocity loop 20 rad/s at 100 Hz). */
static void test_servo_tracking(void **state)
{
    (void)state;
    gf_gyro_params g;
    gf_gyro_params_default(&g);
    double amp, w, ph;
    gf_roll_model m = tug_model(&g, &amp, &w, &ph, 0.5, 4.0);
    m.controller = "paper";
    gf_roll_result r;
    gf_error err = {0};
    assert_int_equal(gf_roll_model_run(&m, &r, &err), GF_OK);
    double e2 = 0.0, c2 = 0.0;
    for (int i = 0; i < r.nt; i++) {
        if (r.t[i] < 20.0 || r.level[i] < 0)
            continue;
        double cmd = m.ctrl.gamma[r.level[i]] * m.ctrl.alpha * r.phi_dot[i] - m.ctrl.chi * r.beta[i];
        e2 += (r.beta_dot[i] - cmd) * (r.beta_dot[i] - cmd);
        c2 += cmd * cmd;
    }
    assert_true(c2 > 0.0);
    printf("servo: RMS tracking error %.4f of the RMS commanded precession rate\n", sqrt(e2 / c2));
    if (!(sqrt(e2 / c2) < 0.10))
        fail_msg("servo RMS tracking error %.3f of the command", sqrt(e2 / c2));
    gf_roll_result_free(&r);
}

/* Damper design value c = max(H p_d / (w_d beta_d), I_g w_d). */
static void test_damper_design(void **state)
{
    (void)state;
    const double H = 1275.0 * 2000.0 * PI / 30.0;
    gf_assert_rel(gf_controller_damper_design(H, 700.0, 0.1, PI / 2, 0.75 * 70 * PI / 180), H * 0.1 / (PI / 2 * 0.9163),
                  1e-4);
    gf_assert_rel(gf_controller_damper_design(10.0, 700.0, 0.1, 2.0, 1.0), 1400.0, 1e-12);
    gf_controller_params p;
    gf_controller_params_default(&p);
    gf_assert_rel(p.damper, 1.855e4, 0.001);
    gf_gyro_command cmd;
    gf_controller_report rep;
    gf_error err = {0};
    gf_controller *c = gf_controller_alloc("damper", &p, &err);
    gf_controller_input in = {0, 0, 0.1, 0, 0, 0, 0, 0.3, H};
    gf_controller_update(c, &in, &cmd, &rep);
    gf_assert_close(cmd.damping, p.damper, 0.0);
    gf_assert_close(cmd.torque, 0.0, 0.0);
    gf_controller_free(&c);
}

/* The adaptive law beats the paper's law and the passive damper on mean roll amplitude in
 * regular beam seas of the paper (T = 3 and 4 s, H = 0.5, 1.5, 2.5 m) in the roll-only model,
 * and never enters the end stops (the damper does). */
static void test_adaptive_beats_paper_and_damper(void **state)
{
    (void)state;
    const double Ts[2] = {3.0, 4.0}, Hs[3] = {0.5, 1.5, 2.5};
    const char *names[3] = {"paper", "damper", "adaptive"};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 3; j++) {
            double a[3], bmax[3];
            for (int k = 0; k < 3; k++) {
                gf_gyro_params g;
                gf_gyro_params_default(&g);
                double amp, w, ph;
                gf_roll_model m = tug_model(&g, &amp, &w, &ph, Hs[j], Ts[i]);
                m.controller = names[k];
                gf_roll_result r;
                gf_error err = {0};
                assert_int_equal(gf_roll_model_run(&m, &r, &err), GF_OK);
                a[k] = gf_mean_peak_amplitude(r.t, r.phi, r.nt, 100.0, 200.0, NULL);
                bmax[k] = r.beta_max;
                gf_roll_result_free(&r);
            }
            if (!(a[2] < a[0] && a[2] < a[1]))
                fail_msg("T %g H %g: adaptive %.3f deg, paper %.3f, damper %.3f", Ts[i], Hs[j], a[2] * 180 / PI,
                         a[0] * 180 / PI, a[1] * 180 / PI);
            if (!(bmax[2] < 70.0 * PI / 180.0))
                fail_msg("T %g H %g: adaptive precession %.2f deg reached the stop", Ts[i], Hs[j], bmax[2] * 180 / PI);
        }
}

static void test_bad_parameters(void **state)
{
    (void)state;
    gf_controller_params p;
    gf_controller_params_default(&p);
    gf_error err = {0};
    assert_null(gf_controller_alloc("pid", &p, &err));
    assert_int_equal(err.code, GF_EINVAL);
    assert_non_null(strstr(err.message, "pid"));
    p.servo_bandwidth = 200.0; /* above the 100 Hz sample rate */
    gf_error e2 = {0};
    assert_null(gf_controller_alloc("paper", &p, &e2));
    assert_non_null(strstr(e2.message, "bandwidth"));
    gf_controller_params_default(&p);
    p.rate_threshold[2] = 0.05;
    gf_error e3 = {0};
    assert_null(gf_controller_alloc("paper", &p, &e3));
    assert_non_null(strstr(e3.message, "increase"));
    /* every strategy in the list can be found and initialised with the defaults */
    const gf_controller_strategy *const *list = gf_controller_list();
    gf_controller_params_default(&p);
    for (int i = 0; list[i]; i++) {
        gf_error e = {0};
        gf_controller *c = gf_controller_alloc(list[i]->name, &p, &e);
        assert_non_null(c);
        assert_string_equal(gf_controller_name(c), list[i]->name);
        gf_controller_free(&c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_levels),   cmocka_unit_test(test_paper_window_and_command),
        cmocka_unit_test(test_zero_order_hold), cmocka_unit_test(test_servo_tracking),
        cmocka_unit_test(test_damper_design),  cmocka_unit_test(test_adaptive_beats_paper_and_damper),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
