/* Real-time factor of the time domain: 6-DOF ship (the closed-form model of
 * solver/td_analytic.h, radiation as state space of every diagonal pair), one gyro
 * (bodies/gyro.h, or a linear-damper gyro written here), 200 wave components. One thread.
 * Target: >= 10,000 x real time. */
#include <stdio.h>
#include <string.h>
#include <math.h>

#include "solver/progress.h"
#include "solver/td.h"
#include "solver/td_analytic.h"
#include "solver/td_gyro.h"

typedef struct bench_gyro {
    double H, Ig, c;
} bench_gyro;

static int bg_nstates(const void *s) { (void)s; return 2; }
static void bg_initial(const void *s, double *y) { (void)s; y[0] = y[1] = 0.0; }
static double bg_rate(const void *s) { (void)s; return 20.0; }
static void bg_sample(void *s, double t, const double *x, const double *v, const double *y)
{
    (void)s; (void)t; (void)x; (void)v; (void)y;
}
static void bg_force(const void *s, double t, const double *y, const double *v, double F[6])
{
    (void)t;
    const bench_gyro *g = s;
    double b = y[0], bd = y[1], q = v[4];
    memset(F, 0, sizeof(double) * 6);
    F[3] = -g->H * (bd + q) * cos(b);
    F[4] = g->c * bd;
    F[5] = g->H * (bd + q) * sin(b);
}
static void bg_derivative(const void *s, double t, const double *y, const double *v, const double *a, double *dy)
{
    (void)t;
    const bench_gyro *g = s;
    dy[0] = y[1];
    dy[1] = (g->H * (v[3] * cos(y[0]) - v[5] * sin(y[0])) - g->c * y[1]) / g->Ig - a[4];
}
static void bg_outputs(const void *s, double t, const double *y, const double *v, double out[GF_TD_ATT_NOUT])
{
    (void)t; (void)v;
    const bench_gyro *g = s;
    out[0] = y[0];
    out[1] = y[1];
    out[2] = 209.4;
    out[3] = -g->c * y[1];
    out[4] = 0.0;
}
static const gf_td_attachment_ops bg_ops = {bg_nstates, bg_initial, bg_rate, bg_sample, bg_force,
                                             bg_derivative, bg_outputs, NULL};

int main(void)
{
    gf_error err = {0};
    gf_analytic_ship ship;
    gf_analytic_ship_default(&ship);
    gf_hydro *h = NULL;
    if (gf_analytic_hydro(&ship, &h, &err))
        return 1;
    gf_wave_params wp = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0, 90.0, 1, 200, 0, 0, 16.0, 9.81};
    gf_waves *w = NULL;
    if (gf_waves_synthesise(&wp, &w, &err))
        return 1;
    /* Two configurations: (a) dt = 0.01 s (the case default) with bodies/gyro.h and the
     * paper's controller (servo bandwidth 20 rad/s, 100 Hz), every step recorded; (b) dt = 0.05 s
     * with a linear damper written here (c / I_g = 29 1/s), recorded every 10 steps (0.5 s).
     * A stiff damper (c / I_g > 280 1/s) needs dt < 0.01 s with RK4. */
    const double dts[2] = {0.01, 0.05}, cs[2] = {1.5e5, 2.0e4};
    const int every[2] = {1, 10};
    for (int c = 0; c < 2; c++) {
        bench_gyro g = {1275.0 * 2000 * M_PI / 30, 700.0, cs[c]};
        gf_td_attachment att = {&bg_ops, &g};
        /* (a) uses bodies/gyro.h with the paper's variable-gain controller at 100 Hz. */
        gf_td_gyro tg;
        gf_controller *ctl = NULL;
        if (c == 0) {
            memset(&tg, 0, sizeof tg);
            gf_gyro_params_default(&tg.params);
            gf_controller_params cp;
            gf_controller_params_default(&cp);
            gf_controller_params_from_gyro(&cp, &tg.params);
            ctl = gf_controller_alloc("paper", &cp, &err);
            if (ctl == NULL)
                return 1;
            tg.controller = ctl;
            att.ops = &gf_td_gyro_ops;
            att.self = &tg;
        }
        gf_td_params p = {0};
        p.dt = dts[c];
        p.duration = 3600.0;
        p.radiation = GF_TD_RADIATION_STATE_SPACE;
        p.linear_damping[21] = 53360.0;
        p.ramp_s = 10.0;
        p.output_every = every[c];
        gf_td *td = gf_td_alloc(&p, h, w, &att, 1, &err);
        if (td == NULL) {
            fprintf(stderr, "bench_td: %s\n", err.message);
            return 1;
        }
        const gf_radiation_ss *ss = gf_td_state_space(td);
        double t0 = gf_wall_time();
        if (gf_td_run(td, NULL, NULL, &err)) {
            fprintf(stderr, "bench_td: %s\n", err.message);
            return 1;
        }
        double wall = gf_wall_time() - t0, rtf = p.duration / wall;
        if (c == 0)
            printf("(a) 6-DOF + 1 gyro (bodies/gyro.h, paper controller at 100 Hz)");
        else
            printf("(b) 6-DOF + 1 gyro (linear damper, c/I_g %.0f 1/s)", g.c / g.Ig);
        printf(" + %d radiation states + %d wave components, dt %.3g s, recorded every %d steps, %.0f s simulated\n",
               ss->nstates, w->n, p.dt, every[c], p.duration);
        printf("    wall %.4f s, real-time factor %.0f x (target 10000 x, ratio %.2f)\n", wall, rtf, rtf / 10000.0);
        gf_td_free(&td);
        gf_controller_free(&ctl);
    }
    gf_waves_free(&w);
    gf_hydro_free(&h);
    return 0;
}
