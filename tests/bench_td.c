/* Real-time factor of the time domain: 6-DOF ship (the closed-form model of
 * solver/td_analytic.h, radiation as state space of every diagonal pair), one gyro of
 * bodies/gyro.h with the paper's variable-gain controller, 200 wave components, one thread.
 * Target: >= 10,000 x real time on one core.
 *
 * The figure is simulated time / CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID),
 * so that other jobs on a shared machine do not distort it; wall time is printed too.
 * Configurations:
 *   (a) dt = 0.04 s (100 steps per 4 s roll period; the dt-halving test of tests/test_td.c
 *       holds at 0.05 s), controller at 25 Hz (its servo needs w_s = 20 rad/s < rate),
 *       recorded every 10 steps (0.4 s);
 *   (b) dt = 0.01 s, controller at 100 Hz (the case defaults), every step recorded. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bodies/controller.h"
#include "bodies/gyro.h"
#include "solver/progress.h"
#include "solver/td.h"
#include "solver/td_analytic.h"
#include "solver/td_gyro.h"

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
    const double dts[2] = {0.04, 0.01}, rates[2] = {25.0, 100.0};
    const int every[2] = {10, 1};
    for (int c = 0; c < 2; c++) {
        gf_td_gyro tg;
        memset(&tg, 0, sizeof tg);
        gf_gyro_params_default(&tg.params);
        gf_controller_params cp;
        gf_controller_params_default(&cp);
        gf_controller_params_from_gyro(&cp, &tg.params);
        cp.rate = rates[c];
        gf_controller *ctl = gf_controller_alloc("paper", &cp, &err);
        if (ctl == NULL) {
            fprintf(stderr, "bench_td: %s\n", err.message);
            return 1;
        }
        tg.controller = ctl;
        gf_td_attachment att = {&gf_td_gyro_ops, &tg};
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
        double t0 = gf_wall_time(), c0 = gf_thread_cpu_time();
        if (gf_td_run(td, NULL, NULL, &err)) {
            fprintf(stderr, "bench_td: %s\n", err.message);
            return 1;
        }
        double wall = gf_wall_time() - t0, cpu = gf_thread_cpu_time() - c0, rtf = p.duration / cpu;
        printf("(%c) 6-DOF + 1 gyro (bodies/gyro.h, paper controller %.0f Hz) + %d radiation states + %d wave "
               "components, dt %.3g s, recorded every %d steps, %.0f s simulated\n",
               'a' + c, rates[c], ss->nstates, w->n, p.dt, every[c], p.duration);
        printf("    cpu %.4f s (wall %.4f s): real-time factor %.0f x on one core (target 10000 x, ratio %.2f)\n",
               cpu, wall, rtf, rtf / 10000.0);
        gf_td_free(&td);
        gf_controller_free(&ctl);
    }
    gf_waves_free(&w);
    gf_hydro_free(&h);
    return 0;
}
