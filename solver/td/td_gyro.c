#include "solver/td/td_gyro.h"

#include <math.h>
#include <string.h>

static int g_nstates(const void *s)
{
    (void)s;
    return GF_GYRO_NSTATE;
}

static void g_initial(const void *s, double *y)
{
    gf_gyro_init_state(&((const gf_td_gyro *)s)->params, 0.0, y);
}

static double g_rate(const void *s)
{
    const gf_td_gyro *g = s;
    return g->controller ? 1.0 / gf_controller_period(g->controller) : 0.0;
}

static void g_sample(void *s, double t, const double x[6], const double v[6], const double *y)
{
    gf_td_gyro *g = s;
    if (g->controller == NULL)
        return;
    gf_controller_input in = {t, x[3], v[3], v[4], v[5], 0.0, y[GF_GYRO_BETA], y[GF_GYRO_BETA_DOT],
                              g->params.spin_inertia * y[GF_GYRO_SPIN]};
    gf_controller_update(g->controller, &in, &g->command, &g->report);
}

static const gf_gyro_command *held(const gf_td_gyro *g)
{
    return g->controller ? &g->command : NULL;
}

/* Moments and the gimbal equation with q' = 0 (the moments do not depend on q'); the -q'
   term of the gimbal equation I_g b'' = ... - I_g q' is added by g_acceleration. */
static void g_evaluate(const void *s, double t, const double *y, const double v[6], double F[6], double *dy)
{
    (void)t;
    const gf_td_gyro *g = s;
    F[0] = F[1] = F[2] = 0.0;
    gf_gyro_rates(&g->params, y, v + 3, 0.0, held(g), dy, F + 3);
}

static void g_acceleration(const void *s, double t, const double *y, const double a[6], double *dy)
{
    (void)s;
    (void)t;
    (void)y;
    dy[GF_GYRO_BETA_DOT] -= a[4];
}

static void g_outputs(const void *s, double t, const double *y, const double v[6], double out[GF_TD_ATT_NOUT])
{
    (void)t;
    (void)v;
    const gf_td_gyro *g = s;
    gf_gyro_output o;
    gf_gyro_torques(&g->params, y, held(g), &o);
    out[GF_TD_ATT_ANGLE] = y[GF_GYRO_BETA];
    out[GF_TD_ATT_RATE] = y[GF_GYRO_BETA_DOT];
    out[GF_TD_ATT_SPIN] = y[GF_GYRO_SPIN];
    out[GF_TD_ATT_TORQUE] = o.tau;
    out[GF_TD_ATT_GAIN] = g->controller ? (g->report.level >= 0 ? g->report.level : g->report.gain) : 0.0;
}

static double g_energy(const void *s, const double *y, const double v[6])
{
    const gf_td_gyro *g = s;
    gf_gyro_output o;
    gf_gyro_torques(&g->params, y, held(g), &o);
    return gf_gyro_energy(&g->params, y, v[4]) + o.stop_energy;
}

const gf_td_attachment_ops gf_td_gyro_ops = {g_nstates, g_initial,  g_rate,    g_sample,
                                             g_evaluate, g_acceleration, g_outputs, g_energy};
