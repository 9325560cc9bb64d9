/* The time-domain integrator on the closed-form model of solver/td/td_analytic.h:
 * steady state against the frequency-domain RAO, state space against convolution, energy
 * conservation with a gyro, time-step convergence, and the checks before a run. */
#include "tests/support/test_support.h"
#include "tests/support/steady_amplitude.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "solver/td/td.h"
#include "solver/td/td_analytic.h"
#include "tests/support/td_defaults.h"

/* A gyro written here from ../shared/DESIGN.md "Gyro physics" (independent of bodies/):
 * state (b, b'); moment on the ship about x -H (b' + q) cos b, about z +H (b' + q) sin b,
 * about y -tau; I_g b'' = H (p cos b - r sin b) - I_g q' + tau, tau = -c b' (damper). */
typedef struct test_gyro {
    double H, Ig, c;
    double rate;   /* controller rate (Hz) for the sampling check; 0 = none */
    int samples;   /* number of samples taken */
} test_gyro;

static int tg_nstates(const void *s) { (void)s; return 2; }
static void tg_initial(const void *s, double *y) { (void)s; y[0] = 0.0; y[1] = 0.0; }
static double tg_rate(const void *s) { return ((const test_gyro *)s)->rate; }
static void tg_sample(void *s, double t, const double *x, const double *v, const double *y)
{
    (void)t; (void)x; (void)v; (void)y;
    ((test_gyro *)s)->samples++;
}
static void tg_evaluate(const void *s, double t, const double *y, const double *v, double F[6], double *dy)
{
    (void)t;
    const test_gyro *g = s;
    double b = y[0], bd = y[1], q = v[4], tau = -g->c * bd;
    memset(F, 0, sizeof(double) * 6);
    F[3] = -g->H * (bd + q) * cos(b);
    F[4] = -tau;
    F[5] = g->H * (bd + q) * sin(b);
    dy[0] = bd;
    dy[1] = (g->H * (v[3] * cos(b) - v[5] * sin(b)) + tau) / g->Ig;
}
static void tg_acceleration(const void *s, double t, const double *y, const double *a, double *dy)
{
    (void)s; (void)t; (void)y;
    dy[1] -= a[4]; /* - I_g q' / I_g */
}
static void tg_outputs(const void *s, double t, const double *y, const double *v, double out[GF_TD_ATT_NOUT])
{
    (void)t; (void)v;
    const test_gyro *g = s;
    out[GF_TD_ATT_ANGLE] = y[0];
    out[GF_TD_ATT_RATE] = y[1];
    out[GF_TD_ATT_SPIN] = 0.0;
    out[GF_TD_ATT_TORQUE] = -g->c * y[1];
    out[GF_TD_ATT_GAIN] = 0.0;
}
static double tg_energy(const void *s, const double *y, const double *v)
{
    const test_gyro *g = s;
    double w = v[4] + y[1];
    return 0.5 * g->Ig * w * w;
}
static const gf_td_attachment_ops tg_ops = {tg_nstates,  tg_initial,      tg_rate,    tg_sample,
                                             tg_evaluate, tg_acceleration, tg_outputs, tg_energy};

static gf_analytic_ship ship;
static gf_hydro *hydro;

static int setup(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_analytic_ship_default(&ship);
    return gf_analytic_hydro(&ship, &hydro, &err);
}

static int teardown(void **state)
{
    (void)state;
    gf_hydro_free(&hydro);
    return 0;
}

/* A(w), B(w) of the closed form. */
static void fd_coefficients(int i, double w, double *A, double *B)
{
    double complex K = gf_analytic_K_hat(&ship, i, w);
    *B = creal(K);
    *A = ship.mode[i].added_mass_inf + cimag(K) / w;
}

/* Gyro locked (no attachment), small regular beam waves: roll and heave in steady state equal
 * the RAO (-w^2 (M + A(w)) + i w (B(w) + B_ext) + C) x = X within 1 % at five frequencies
 * around the roll resonance. */
static void test_rao_regular_waves(void **state)
{
    (void)state;
    gf_error err = {0};
    const double bext = 2.0e5, H = 0.1;
    /* Roll resonance of the model: the peak of |RAO| on a fine scan. */
    double wpk = 0.0, best = 0.0;
    for (double w = 1.0; w < 2.5; w += 0.001) {
        double A, B;
        fd_coefficients(3, w, &A, &B);
        double complex Z = -w * w * (ship.mode[3].mass + A) + I * w * (B + bext) + ship.mode[3].restoring;
        if (1.0 / cabs(Z) > best) {
            best = 1.0 / cabs(Z);
            wpk = w;
        }
    }
    const double factors[5] = {0.85, 0.93, 1.0, 1.07, 1.15};
    for (int f = 0; f < 5; f++) {
        double w = factors[f] * wpk;
        gf_wave_params wp = {"regular", H, 2 * M_PI / w, GF_PERIOD_PEAK, 0, 90.0, 0, 1, 0, 0, INFINITY, 9.81};
        gf_waves *waves = NULL;
        assert_int_equal(gf_waves_synthesise(&wp, &waves, &err), 0);
        gf_td_params p = gf_test_td_defaults();
        p.dt = 0.02;
        p.duration = 260.0;
        p.modes = (1 << 2) | (1 << 3) | (1 << 4);
        p.radiation = GF_TD_RADIATION_STATE_SPACE;
        p.linear_damping[3 * 7] = bext;
        p.ramp_s = 20.0;
        gf_td *td = gf_td_alloc(&p, hydro, waves, NULL, 0, &err);
        assert_non_null(td);
        assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
        const gf_td_results *r = gf_td_get_results(td);
        int modes[2] = {3, 2};
        for (int q = 0; q < 2; q++) {
            int i = modes[q];
            double A, B;
            fd_coefficients(i, w, &A, &B);
            double b = i == 3 ? bext : 0.0;
            double complex Xe = ship.mode[i].x * exp(-(w / ship.omega_x) * (w / ship.omega_x)) * cexp(-I * w * ship.mode[i].tau);
            double complex Z = -w * w * (ship.mode[i].mass + A) + I * w * (B + b) + ship.mode[i].restoring;
            double complex rao = 0.5 * H * Xe / Z, xt = gf_test_steady_amplitude(r, i, w, 10.0);
            print_message("w = %.3f mode %d: |x_td| %.5g |x_fd| %.5g rel diff %.2e\n", w, i + 1, cabs(xt), cabs(rao),
                          cabs(xt - rao) / cabs(rao));
            assert_true(cabs(xt - rao) < 0.01 * cabs(rao));
        }
        gf_td_free(&td);
        assert_null(td);
        gf_waves_free(&waves);
    }
}

static double rms_diff(const gf_td_results *a, const gf_td_results *b, int i, double *rms_a)
{
    double d = 0.0, s = 0.0;
    for (int k = 0; k < a->nt; k++) {
        double u = a->x[(long)k * 6 + i], v = b->x[(long)k * 6 + i];
        d += (u - v) * (u - v);
        s += u * u;
    }
    *rms_a = sqrt(s / a->nt);
    return sqrt(d / a->nt);
}

/* State space against the direct convolution: free roll decay and an irregular sea. */
static void test_state_space_vs_convolution(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_wave_params wp = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0, 90.0, 3, 100, 0, 0, INFINITY, 9.81};
    gf_waves *waves = NULL;
    assert_int_equal(gf_waves_synthesise(&wp, &waves, &err), 0);
    for (int sea = 0; sea < 2; sea++) {
        const gf_td_results *r[2];
        gf_td *td[2];
        for (int m = 0; m < 2; m++) {
            gf_td_params p = gf_test_td_defaults();
            p.dt = 0.02;
            p.duration = sea ? 200.0 : 60.0;
            p.modes = (1 << 1) | (1 << 2) | (1 << 3) | (1 << 4);
            p.radiation = m ? GF_TD_RADIATION_CONVOLUTION : GF_TD_RADIATION_STATE_SPACE;
            p.memory_s = 30.0;
            p.linear_damping[3 * 7] = 53360.0;
            if (!sea) {
                p.x0[3] = 5.0 * M_PI / 180;
                p.x0[2] = 0.2;
            }
            p.ramp_s = sea ? 10.0 : 0.0;
            td[m] = gf_td_alloc(&p, hydro, sea ? waves : NULL, NULL, 0, &err);
            assert_non_null(td[m]);
            assert_int_equal(gf_td_run(td[m], NULL, NULL, &err), 0);
            r[m] = gf_td_get_results(td[m]);
        }
        int modes[2] = {3, 2};
        for (int q = 0; q < 2; q++) {
            double rms, d = rms_diff(r[0], r[1], modes[q], &rms);
            print_message("%s mode %d: rms %.4g, rms(ss - conv) / rms %.2e\n", sea ? "irregular" : "free decay",
                          modes[q] + 1, rms, d / rms);
            assert_true(d < 0.01 * rms);
        }
        if (sea)
            gf_assert_rel(r[0]->summary.roll_significant_amplitude_deg, r[1]->summary.roll_significant_amplitude_deg, 0.01);
        double ainf[36];
        assert_int_equal(gf_td_added_mass_inf(td[0], ainf), 0);
        gf_td_free(&td[0]);
        gf_td_free(&td[1]);
    }
    gf_waves_free(&waves);
}

/* Ship + gyro without damping, waves or radiation memory: energy conserved to 1e-6 over 200 s
 * (the gyroscopic moments do no work). With the damper: energy lost = int c b'^2 dt. */
static void test_energy_gyro(void **state)
{
    (void)state;
    gf_error err = {0};
    for (int damped = 0; damped < 2; damped++) {
        test_gyro g = {1275.0 * 2000 * M_PI / 30, 700.0, damped ? 2.0e4 : 0.0, 0.0, 0};
        gf_td_attachment att = {&tg_ops, &g};
        gf_td_params p = gf_test_td_defaults();
        p.dt = 0.005;
        p.duration = 200.0;
        p.modes = (1 << 3) | (1 << 4) | (1 << 5);
        p.radiation = GF_TD_RADIATION_NONE;
        p.x0[3] = 8.0 * M_PI / 180;
        p.v0[4] = 0.02;
        p.v0[5] = 0.01;
        gf_hydro *h = gf_hydro_alloc(hydro->nfreq, 1, &err);
        memcpy(h->mass, hydro->mass, sizeof h->mass);
        memcpy(h->restoring, hydro->restoring, sizeof h->restoring);
        memcpy(h->added_mass_inf, hydro->added_mass_inf, sizeof h->added_mass_inf);
        memcpy(h->omega, hydro->omega, sizeof(double) * h->nfreq);
        h->has_limits = 1;
        gf_td *td = gf_td_alloc(&p, h, NULL, &att, 1, &err);
        assert_non_null(td);
        assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
        const gf_td_results *r = gf_td_get_results(td);
        double e0 = r->energy[0], e1 = r->energy[r->nt - 1], bmax = r->summary.precession_max_deg;
        if (!damped) {
            double emax = 0.0;
            for (int k = 0; k < r->nt; k++)
                emax = fmax(emax, fabs(r->energy[k] - e0));
            print_message("undamped: max |E - E0| / E0 = %.2e over 200 s, max precession %.1f deg\n", emax / e0, bmax);
            assert_true(bmax > 5.0); /* the gyro did move */
            assert_true(emax < 1e-6 * e0);
        } else {
            double diss = 0.0;
            for (int k = 0; k + 1 < r->nt; k++) {
                double b0 = r->att[k * GF_TD_ATT_NOUT + GF_TD_ATT_RATE], b1 = r->att[(k + 1) * GF_TD_ATT_NOUT + GF_TD_ATT_RATE];
                diss += 0.5 * g.c * (b0 * b0 + b1 * b1) * (r->t[k + 1] - r->t[k]);
            }
            print_message("damped: energy lost %.6g J, dissipated %.6g J\n", e0 - e1, diss);
            assert_true(e0 - e1 > 0.1 * e0);
            gf_assert_rel(diss, e0 - e1, 1e-4);
        }
        gf_td_free(&td);
        gf_hydro_free(&h);
    }
}

/* Halving the time step changes the statistics by less than 0.5 %. */
static void test_time_step_convergence(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_wave_params wp = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0, 90.0, 11, 200, 0, 0, INFINITY, 9.81};
    gf_waves *waves = NULL;
    assert_int_equal(gf_waves_synthesise(&wp, &waves, &err), 0);
    gf_td_summary s[2];
    for (int k = 0; k < 2; k++) {
        test_gyro g = {1275.0 * 2000 * M_PI / 30, 700.0, 3.0e4, 10.0, 0};
        gf_td_attachment att = {&tg_ops, &g};
        gf_td_params p = gf_test_td_defaults();
        p.dt = k ? 0.025 : 0.05;
        p.duration = 300.0;
        p.radiation = GF_TD_RADIATION_STATE_SPACE;
        p.modes = (1 << 1) | (1 << 2) | (1 << 3) | (1 << 4) | (1 << 5);
        p.linear_damping[3 * 7] = 53360.0;
        p.ramp_s = 10.0;
        p.transient_s = 20.0;
        gf_td *td = gf_td_alloc(&p, hydro, waves, &att, 1, &err);
        assert_non_null(td);
        assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
        s[k] = gf_td_get_results(td)->summary;
        assert_true(g.samples > 0);
        assert_int_equal(g.samples, (int)(300.0 * 10.0) + 1); /* sampled at 10 Hz from t = 0 */
        gf_td_free(&td);
    }
    print_message("dt 0.05 vs 0.025: roll rms %.5f / %.5f deg, significant %.5f / %.5f, precession %.4f / %.4f\n",
                  s[0].roll_rms_deg, s[1].roll_rms_deg, s[0].roll_significant_amplitude_deg,
                  s[1].roll_significant_amplitude_deg, s[0].precession_max_deg, s[1].precession_max_deg);
    gf_assert_rel(s[0].roll_rms_deg, s[1].roll_rms_deg, 0.005);
    gf_assert_rel(s[0].roll_mean_amplitude_deg, s[1].roll_mean_amplitude_deg, 0.005);
    gf_assert_rel(s[0].roll_significant_amplitude_deg, s[1].roll_significant_amplitude_deg, 0.005);
    gf_assert_rel(s[0].precession_max_deg, s[1].precession_max_deg, 0.005);
    gf_assert_rel(s[0].wave_hs_measured, s[1].wave_hs_measured, 0.005);
    gf_waves_free(&waves);
}

/* Errors before a run: a time step that does not divide the controller period, a selected
 * mode missing from the table, a step too large for the radiation poles. */
/* A table without the w = inf solution: A_inf from Ogilvie's relation, the run as with the
 * exact A_inf within 1 %. */
static void test_estimated_inf(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_td_params p = gf_test_td_defaults();
    p.dt = 0.02;
    p.duration = 60.0;
    p.modes = (1 << 2) | (1 << 3);
    p.linear_damping[21] = 53360.0;
    p.x0[3] = 0.05;
    p.x0[2] = 0.1;
    gf_td *a = gf_td_alloc(&p, hydro, NULL, NULL, 0, &err);
    hydro->has_limits = 0;
    gf_td *b = gf_td_alloc(&p, hydro, NULL, NULL, 0, &err);
    hydro->has_limits = 1;
    assert_non_null(a);
    assert_non_null(b);
    double ainf[36];
    assert_int_equal(gf_td_added_mass_inf(b, ainf), 1);
    gf_assert_rel(ainf[21], ship.mode[3].added_mass_inf, 0.01);
    assert_int_equal(gf_td_run(a, NULL, NULL, &err), 0);
    assert_int_equal(gf_td_run(b, NULL, NULL, &err), 0);
    double rms, d = rms_diff(gf_td_get_results(a), gf_td_get_results(b), 3, &rms);
    print_message("estimated A_inf: roll rms diff %.2e of rms %.3g\n", d / rms, rms);
    assert_true(d < 0.01 * rms);
    gf_td_free(&a);
    gf_td_free(&b);
}

static void test_checks(void **state)
{
    (void)state;
    gf_error err = {0};
    test_gyro g = {1e5, 700.0, 0.0, 10.0, 0};
    gf_td_attachment att = {&tg_ops, &g};
    gf_td_params p = gf_test_td_defaults();
    p.dt = 0.03;
    p.duration = 10.0;
    p.radiation = GF_TD_RADIATION_NONE;
    assert_null(gf_td_alloc(&p, hydro, NULL, &att, 1, &err));
    assert_int_equal(err.code, GF_EINVAL);
    assert_non_null(strstr(err.message, "controller period"));
    gf_error_clear(&err);
    p.dt = 0.2; /* longer than the 0.1 s controller period */
    assert_null(gf_td_alloc(&p, hydro, NULL, &att, 1, &err));
    gf_error_clear(&err);

    gf_hydro *h = gf_hydro_alloc(4, 1, &err);
    for (int f = 0; f < 4; f++)
        h->omega[f] = 0.5 + f;
    h->has_limits = 1;
    h->mass[0] = 1.0; /* only surge */
    p.dt = 0.01;
    p.modes = 1 | 8;
    assert_null(gf_td_alloc(&p, h, NULL, NULL, 0, &err));
    assert_non_null(strstr(err.message, "roll"));
    gf_error_clear(&err);
    /* Roll has mass but no hydrodynamic coefficients: a mode missing from hydro.h5. */
    h->mass[21] = 1.0;
    h->added_mass_inf[0] = 1.0;
    p.radiation = GF_TD_RADIATION_STATE_SPACE;
    assert_null(gf_td_alloc(&p, h, NULL, NULL, 0, &err));
    assert_non_null(strstr(err.message, "missing from hydro.h5"));
    gf_error_clear(&err);
    p.radiation = GF_TD_RADIATION_NONE;
    gf_hydro_free(&h);

    p.modes = 0; /* no mode: refused, as is a non-positive recording interval */
    assert_null(gf_td_alloc(&p, hydro, NULL, NULL, 0, &err));
    assert_non_null(strstr(err.message, "sim.modes"));
    gf_error_clear(&err);
    p.modes = 63;
    p.output_every = 0;
    assert_null(gf_td_alloc(&p, hydro, NULL, NULL, 0, &err));
    assert_non_null(strstr(err.message, "sim.output_every"));
    gf_error_clear(&err);
    p.output_every = 1;
    p.dt = 5.0;
    p.duration = 100.0;
    p.radiation = GF_TD_RADIATION_STATE_SPACE;
    assert_null(gf_td_alloc(&p, hydro, NULL, NULL, 0, &err));
    assert_non_null(strstr(err.message, "radiation pole"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rao_regular_waves),
        cmocka_unit_test(test_state_space_vs_convolution),
        cmocka_unit_test(test_energy_gyro),
        cmocka_unit_test(test_time_step_convergence),
        cmocka_unit_test(test_estimated_inf),
        cmocka_unit_test(test_checks),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
