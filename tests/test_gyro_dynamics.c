/* Gyro dynamics (bodies/gyro.h): energy, dissipation, linearised eigenvalues, end stops,
 * mass matrix, parameter checks. Every check is against an analytic value. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <string.h>

#include "bodies/gyro.h"
#include "bodies/roll_model.h"
#include "solver/base/lapack.h"

#define PI 3.14159265358979323846


/* Ship roll data of the paper's tug (Table 2, C from D = 5.04 MN, GM 1.052 m). */
static const double I44 = 2370000.0, C44 = 5.30e6;

static gf_gyro_params test_gyro(double gimbal_inertia)
{
    gf_gyro_params g;
    gf_gyro_params_default(&g);
    g.gimbal_inertia = gimbal_inertia;
    g.stop_angle = 170.0 * PI / 180.0; /* out of the way unless a test wants the stops */
    g.stop_damping = 0.0;
    return g;
}

/* Roll-only ship + free gimbal, no damping, no waves, nonlinear (cos b with b up to ~40 deg):
 * 1/2 I phi'^2 + 1/2 C phi^2 + 1/2 I_g b'^2 is conserved (the gyroscopic moments do no work). */
static void test_energy_roll_only(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(2.0e4);
    gf_roll_model m = {0};
    m.inertia = I44;
    m.restoring = C44;
    m.ngyro = 1;
    m.gyro = &g;
    m.controller = "free";
    gf_controller_params_default(&m.ctrl);
    /* A free gimbal has a neutral precession mode and the nonlinear coupling makes it drift:
       from phi' = 0.007 rad/s it wanders to about 2.5 rad within 200 s, short of the stop
       at 170 deg (inside the stop the test would measure RK4's error at the stop's kink). */
    m.phi_dot0 = 0.007;
    m.dt = 1e-3;
    m.duration = 200.0;
    gf_roll_result r;
    gf_error err = {0};
    assert_int_equal(gf_roll_model_run(&m, &r, &err), GF_OK);
    double e0 = r.energy[0], worst = 0.0;
    for (int i = 0; i < r.nt; i++) {
        double d = fabs(r.energy[i] - e0) / e0;
        if (d > worst)
            worst = d;
    }
    /* the gimbal did swing through large angles, so the test exercises the nonlinear coupling */
    assert_true(r.beta_max > 1.0 && r.beta_max < g.stop_angle);
    if (!(worst < 1e-6))
        fail_msg("relative energy drift %g > 1e-6 (beta max %g rad)", worst, r.beta_max);
    gf_roll_result_free(&r);
}

/* Free rigid ship in 3 axes (Euler's equations, no restoring) with a free gimbal and the
 * pitch coupling -I_g q': total kinetic energy 1/2 w.Iw + 1/2 I_g (b' + q)^2 is conserved. */
static void rigid_rhs(const gf_gyro_params *g, const double *In, const double *y, double *dy)
{
    const double *w = y; /* p q r */
    double M[3];
    gf_gyro_output o;
    /* tau = 0 (no damper/stops in range), so the ship's pitch equation does not contain b'' */
    double Mg[3];
    double dg[GF_GYRO_NSTATE];
    /* first pass for the moment (q_dot does not enter the moment) */
    gf_gyro_derivative(g, y + 3, w, 0.0, NULL, dg, &o);
    memcpy(Mg, o.moment, sizeof Mg);
    M[0] = (In[1] - In[2]) * w[1] * w[2] + Mg[0];
    M[1] = (In[2] - In[0]) * w[2] * w[0] + Mg[1];
    M[2] = (In[0] - In[1]) * w[0] * w[1] + Mg[2];
    for (int k = 0; k < 3; k++)
        dy[k] = M[k] / In[k];
    gf_gyro_derivative(g, y + 3, w, dy[1], NULL, dy + 3, NULL);
}

static void test_energy_three_axes(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(2.0e4);
    const double In[3] = {2.37e6, 1.2e7, 1.3e7};
    double y[3 + GF_GYRO_NSTATE] = {0.005, 0.002, -0.003};
    gf_gyro_init_state(&g, 0.6, y + 3);
    const int ny = 3 + GF_GYRO_NSTATE;
    double k1[6], k2[6], k3[6], k4[6], t[6];
    const double h = 1e-3;
    double e0 = 0.0, worst = 0.0, bmax = 0.0;
    for (long n = 0; n <= 200000; n++) {
        double e = 0.5 * (In[0] * y[0] * y[0] + In[1] * y[1] * y[1] + In[2] * y[2] * y[2]) +
                   0.5 * g.gimbal_inertia * (y[3 + 1] + y[1]) * (y[3 + 1] + y[1]);
        if (n == 0)
            e0 = e;
        if (fabs(e - e0) / e0 > worst)
            worst = fabs(e - e0) / e0;
        if (fabs(y[3]) > bmax)
            bmax = fabs(y[3]);
        rigid_rhs(&g, In, y, k1);
        for (int i = 0; i < ny; i++)
            t[i] = y[i] + 0.5 * h * k1[i];
        rigid_rhs(&g, In, t, k2);
        for (int i = 0; i < ny; i++)
            t[i] = y[i] + 0.5 * h * k2[i];
        rigid_rhs(&g, In, t, k3);
        for (int i = 0; i < ny; i++)
            t[i] = y[i] + h * k3[i];
        rigid_rhs(&g, In, t, k4);
        for (int i = 0; i < ny; i++)
            y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    assert_true(bmax > 0.5 && bmax < g.stop_angle);
    if (!(worst < 1e-6))
        fail_msg("relative energy drift %g > 1e-6 (beta max %g rad)", worst, bmax);
}

/* With the precession damper: energy lost = energy the damper dissipated (integrated from
 * the gyro's own reported power b' tau), to 1e-6 of the initial energy. */
static void test_damper_dissipation(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(2.0e4);
    g.damper = 4.0e5;
    gf_roll_model m = {0};
    m.inertia = I44;
    m.restoring = C44;
    m.ngyro = 1;
    m.gyro = &g;
    m.controller = "free";
    gf_controller_params_default(&m.ctrl);
    m.phi0 = 0.1;
    m.dt = 1e-3;
    m.duration = 200.0;
    gf_roll_result r;
    gf_error err = {0};
    assert_int_equal(gf_roll_model_run(&m, &r, &err), GF_OK);
    const double e0 = r.energy[0], e1 = r.energy[r.nt - 1], d = r.dissipated[r.nt - 1];
    assert_true(e0 - e1 > 0.5 * e0); /* the damper really took most of the energy */
    gf_assert_close(e0 - e1, d, 1e-6 * e0);
    gf_roll_result_free(&r);
}

/* Small-angle linearisation: I phi'' + B phi' + C phi + H b' = 0, I_g b'' + c b' - H phi' = 0
 * has the characteristic polynomial s [I I_g s^3 + (I c + B I_g) s^2 + (C I_g + B c + H^2) s + C c].
 * Eigenvalues of the numerical Jacobian of (ship + gf_gyro_derivative) must equal its roots. */
static void lin_rhs(const gf_gyro_params *g, double B, const double *y, double *dy)
{
    double omega[3] = {y[1], 0, 0}, gs[GF_GYRO_NSTATE] = {y[2], y[3], g->spin_rate}, dg[GF_GYRO_NSTATE];
    gf_gyro_output o;
    gf_gyro_derivative(g, gs, omega, 0.0, NULL, dg, &o);
    dy[0] = y[1];
    dy[1] = (-B * y[1] - C44 * y[0] + o.moment[0]) / I44;
    dy[2] = dg[0];
    dy[3] = dg[1];
}

static void test_linearised_eigenvalues(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(700.0);
    g.damper = 3.0e4;
    const double B = 53360.0, H = g.spin_inertia * g.spin_rate, Ig = g.gimbal_inertia, c = g.damper;
    /* Jacobian at rest by central differences (the system is linear there to O(eps^2)). */
    double J[16];
    for (int j = 0; j < 4; j++) {
        double yp[4] = {0}, ym[4] = {0}, fp[4], fm[4], eps = 1e-7;
        yp[j] = eps;
        ym[j] = -eps;
        lin_rhs(&g, B, yp, fp);
        lin_rhs(&g, B, ym, fm);
        for (int i = 0; i < 4; i++)
            J[i + 4 * j] = (fp[i] - fm[i]) / (2 * eps); /* column-major */
    }
    int n = 4, lda = 4, ld1 = 1, lwork = 64, info;
    double wr[4], wi[4], work[64], dummy[1];
    dgeev_("N", "N", &n, J, &lda, wr, wi, dummy, &ld1, dummy, &ld1, work, &lwork, &info, 1, 1);
    assert_int_equal(info, 0);
    /* Roots of the cubic by Durand-Kerner (independent of LAPACK). */
    double a3 = I44 * Ig, a2 = I44 * c + B * Ig, a1 = C44 * Ig + B * c + H * H, a0 = C44 * c;
    double complex z[3] = {0.4 + 0.9 * I, -1.3 + 0.2 * I, -0.7 - 3.1 * I};
    for (int k = 0; k < 3; k++)
        z[k] *= 100.0;
    for (int it = 0; it < 2000; it++)
        for (int k = 0; k < 3; k++) {
            double complex p = ((z[k] + a2 / a3) * z[k] + a1 / a3) * z[k] + a0 / a3, d = 1.0;
            for (int j = 0; j < 3; j++)
                if (j != k)
                    d *= z[k] - z[j];
            z[k] -= p / d;
        }
    /* every analytic root is an eigenvalue, and the fourth eigenvalue is 0 */
    int zero = 0;
    for (int i = 0; i < 4; i++)
        if (hypot(wr[i], wi[i]) < 1e-6)
            zero++;
    assert_int_equal(zero, 1);
    for (int k = 0; k < 3; k++) {
        double best = INFINITY;
        for (int i = 0; i < 4; i++) {
            double d = cabs(z[k] - (wr[i] + I * wi[i]));
            if (d < best)
                best = d;
        }
        if (!(best < 1e-6 * cabs(z[k])))
            fail_msg("root %g%+gi not an eigenvalue (closest %g away)", creal(z[k]), cimag(z[k]), best);
    }
}

/* Soft end stops: a large roll drives a free, undamped gimbal into the stop. The overshoot
 * never exceeds the energy bound d = (t + sqrt(t^2 + k I_g b'^2)) / k with b' the largest
 * precession rate and t the largest gyroscopic torque H |phi'|max; the stop torque is recorded. */
static void test_end_stops(void **state)
{
    (void)state;
    gf_gyro_params g;
    gf_gyro_params_default(&g); /* stops at 70 deg, k = 1e8 N m/rad */
    gf_roll_model m = {0};
    m.inertia = I44;
    m.restoring = C44;
    m.damping_linear = 53360.0;
    double amp = C44 * 0.15, w = 2 * PI / 4.0, ph = 0.0;
    m.ncomponent = 1;
    m.moment_amp = &amp;
    m.moment_freq = &w;
    m.moment_phase = &ph;
    m.ngyro = 1;
    m.gyro = &g;
    m.controller = "free";
    gf_controller_params_default(&m.ctrl);
    m.dt = 1e-3;
    m.duration = 60.0;
    gf_roll_result r;
    gf_error err = {0};
    assert_int_equal(gf_roll_model_run(&m, &r, &err), GF_OK);
    double bdmax = 0.0, pmax = 0.0, taumax = 0.0;
    for (int i = 0; i < r.nt; i++) {
        bdmax = fmax(bdmax, fabs(r.beta_dot[i]));
        pmax = fmax(pmax, fabs(r.phi_dot[i]));
        taumax = fmax(taumax, fabs(r.tau[i]));
    }
    const double H = g.spin_inertia * g.spin_rate, t = H * pmax, k = g.stop_stiffness;
    const double bound = (t + sqrt(t * t + k * g.gimbal_inertia * bdmax * bdmax)) / k;
    assert_true(r.beta_max > g.stop_angle);          /* the stop was reached */
    assert_true(r.beta_max <= g.stop_angle + bound);  /* and held */
    assert_true(taumax > 0.5 * k * (r.beta_max - g.stop_angle)); /* the stop torque is in the record */
    gf_roll_result_free(&r);
}

/* Gyroscopic moment directions (DESIGN.md): b' > 0, b = 0 gives -H b' about x; at b = 90 deg
 * the moment is about z. The gimbal is driven by +H p cos b. */
static void test_moment_directions(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(700.0);
    const double H = g.spin_inertia * g.spin_rate;
    double s[3] = {0.0, 0.2, g.spin_rate}, d[3], w[3] = {0.1, 0.0, 0.0};
    gf_gyro_output o;
    gf_gyro_derivative(&g, s, w, 0.0, NULL, d, &o);
    gf_assert_rel(o.moment[0], -H * 0.2, 1e-14);
    gf_assert_close(o.moment[2], 0.0, 1e-9);
    gf_assert_rel(d[1], H * 0.1 / g.gimbal_inertia, 1e-14);
    s[0] = PI / 2;
    w[0] = 0.0;
    w[2] = 0.1;
    gf_gyro_derivative(&g, s, w, 0.0, NULL, d, &o);
    gf_assert_close(o.moment[0], 0.0, 1e-9);
    gf_assert_rel(o.moment[2], H * 0.2, 1e-14);
    gf_assert_rel(d[1], -H * 0.1 / g.gimbal_inertia, 1e-14);
    /* actuator limit and damper */
    gf_gyro_command cmd = {1e9, 1000.0, 0.0};
    g.actuator_limit = 5e4;
    s[0] = 0.0;
    w[2] = 0.0;
    gf_gyro_derivative(&g, s, w, 0.0, &cmd, d, &o);
    gf_assert_close(o.tau_actuator, 5e4, 1e-9);
    gf_assert_close(o.tau_damper, -1000.0 * 0.2, 1e-12);
    gf_assert_close(o.moment[1], -o.tau, 1e-9);
}

/* Mass matrix of a point mass (Fossen): the roll-yaw and roll-sway terms of a mass at (x,0,z). */
static void test_mass_matrix(void **state)
{
    (void)state;
    gf_gyro_params g;
    gf_gyro_params_default(&g);
    double M[36] = {0}, ref[3] = {0, 0, 0};
    gf_gyro_add_mass_matrix(&g, ref, M);
    const double m = g.mass, x = g.position[0], z = g.position[2];
    gf_assert_close(M[0], m, 1e-9);
    gf_assert_close(M[3 * 6 + 3], m * z * z + g.transverse_inertia[0], 1e-6);
    gf_assert_close(M[4 * 6 + 4], m * (x * x + z * z), 1e-6);
    gf_assert_close(M[5 * 6 + 5], m * x * x + g.transverse_inertia[1], 1e-6);
    gf_assert_close(M[3 * 6 + 5], -m * x * z, 1e-6); /* I_xz product term */
    gf_assert_close(M[1 * 6 + 3], -m * z, 1e-9);     /* sway-roll: m z_g with the sign of -m [r]x */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            gf_assert_close(M[i * 6 + j], M[j * 6 + i], 1e-9);
}

static void test_spin_up(void **state)
{
    (void)state;
    gf_gyro_params g = test_gyro(700.0);
    g.spin_rate = 0.0;
    g.spin_target = 209.44;
    g.motor_torque = 2000.0;
    double s[3] = {0.0, 0.0, 0.0}, d[3], w[3] = {0, 0, 0};
    gf_gyro_output o;
    gf_gyro_derivative(&g, s, w, 0.0, NULL, d, &o);
    gf_assert_close(d[2], 2000.0 / g.spin_inertia, 1e-12); /* torque-limited */
    gf_assert_close(o.moment[2], -2000.0, 1e-9);           /* reaction on the ship about the spin axis */
    s[2] = 209.44 - 0.1;
    gf_gyro_derivative(&g, s, w, 0.0, NULL, d, &o);
    gf_assert_close(d[2], 0.1 / g.motor_time, 1e-9); /* governor near the target */
}

static void test_check(void **state)
{
    (void)state;
    gf_gyro_params g;
    gf_error err = {0};
    gf_gyro_params_default(&g);
    assert_int_equal(gf_gyro_check(&g, &err), GF_OK);
    g.gimbal_inertia = -1.0;
    assert_int_equal(gf_gyro_check(&g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "gimbal inertia"));
    gf_gyro_params_default(&g);
    g.stop_angle = -0.5;
    gf_error e2 = {0};
    assert_int_equal(gf_gyro_check(&g, &e2), GF_EINVAL);
    assert_non_null(strstr(e2.message, "stop"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_roll_only),   cmocka_unit_test(test_energy_three_axes),
        cmocka_unit_test(test_damper_dissipation), cmocka_unit_test(test_linearised_eigenvalues),
        cmocka_unit_test(test_end_stops),          cmocka_unit_test(test_moment_directions),
        cmocka_unit_test(test_mass_matrix),        cmocka_unit_test(test_spin_up),
        cmocka_unit_test(test_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
