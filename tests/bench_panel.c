/* Speed of the panel integrals on a ship-sized box (32 x 9 x 3.8 m, 1 m panels, with lid):
 * ns per panel pair for the exact Rankine integrals (direct and free-surface image), and the
 * number of wave-part kernel evaluations per pair the adaptive quadrature asks for at the
 * tug's shortest and longest periods (2 s, 20 s) and two tolerances (the cost of the wave part
 * is that count times the cost of one gf_green_eval). One thread. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mesh/primitives.h"
#include "solver/green/green.h"
#include "solver/panel/panel_integrals.h"
#include "solver/cli/progress.h"

/* A stand-in for the deep-water wave part: decays as e^{K v}, oscillates, log-singular at r1 = 0. */
static int standin(void *user, const double x[3], const double xi[3], int need, double complex *G,
                   double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    (void)need, (void)err;
    double K = *(const double *)user;
    double dx = x[0] - xi[0], dy = x[1] - xi[1], v = x[2] + xi[2];
    double R2 = dx * dx + dy * dy, r1 = sqrt(R2 + v * v), e = exp(K * v);
    *G = e * (log(r1 - v + 1e-300) + I * cos(K * sqrt(R2)));
    for (int k = 0; k < 3; k++) dGx[k] = dGxi[k] = e;
    return GF_OK;
}

int main(void)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options opt = {GF_SYM_NONE, 1};
    if (gf_mesh_box(32.0, 9.0, 3.8, 1.0, &opt, &m, &err)) {
        fprintf(stderr, "bench_panel: %s\n", err.message);
        return 1;
    }
    int n = m->npanel;
    gf_panel *p = malloc(sizeof *p * n);
    for (int i = 0; i < n; i++)
        if (gf_panel_from_mesh(&p[i], m, i, &err)) {
            fprintf(stderr, "bench_panel: %s\n", err.message);
            return 1;
        }
    printf("box 32 x 9 x 3.8 m, 1 m panels with lid: %d panels, %ld pairs\n", n, (long)n * n);
    double sink = 0.0;
    const int needs[2] = {GF_PANEL_NEED_S | GF_PANEL_NEED_D, GF_PANEL_NEED_ALL};
    const char *need_name[2] = {"S + D", "S + grad + D"};
    for (int k = 0; k < 2; k++) {
        double t0 = gf_cpu_time();
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                gf_panel_rankine r;
                gf_panel_rankine_eval(&p[j], &m->centroid[3 * i], needs[k], 1, &r);
                sink += r.S + r.D + r.dS[2];
            }
        double t1 = gf_cpu_time();
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                gf_panel_rankine r;
                gf_panel_rankine_image(&p[j], -1.0, 0.0, &m->centroid[3 * i], needs[k], 1, &r);
                sink += r.S + r.D + r.dS[2];
            }
        double t2 = gf_cpu_time();
        printf("Rankine %-13s: %6.1f ns per pair direct, %6.1f ns per pair free-surface image (reflection included)\n",
               need_name[k], 1e9 * (t1 - t0) / ((double)n * n), 1e9 * (t2 - t1) / ((double)n * n));
    }
    {
        double t0 = gf_cpu_time();
        long cnt = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                if (i == j) continue;
                gf_panel_rankine r;
                gf_panel_rankine_multipole(&p[j], &m->centroid[3 * i], GF_PANEL_NEED_ALL, &r);
                sink += r.S;
                cnt++;
            }
        printf("multipole (for reference): %.1f ns per pair\n", 1e9 * (gf_cpu_time() - t0) / cnt);
    }
    const double periods[2] = {2.0, 20.0}, tols[3] = {1e-8, 1e-6, 1e-4};
    for (int ip = 0; ip < 2; ip++)
        for (int it = 0; it < 3; it++) {
            double w = 2 * M_PI / periods[ip], K = w * w / 9.81;
            gf_panel_quadrature_rule rule = {1.0 / K, 1, {0, 0, 0}, tols[it], 14, 0, 0};
            long points = 0, maxp = 0;
            double t0 = gf_cpu_time();
            for (int i = 0; i < n; i++) {
                const double *x = &m->centroid[3 * i];
                rule.singular[0] = x[0];
                rule.singular[1] = x[1];
                rule.singular[2] = -x[2];
                for (int j = 0; j < n; j++) {
                    gf_panel_influence_result out;
                    gf_panel_quadrature(&p[j], x, standin, &K, &rule, GF_PANEL_NEED_ALL, &out, &err);
                    points += out.npoint;
                    if (out.npoint > maxp) maxp = out.npoint;
                    sink += creal(out.S);
                }
            }
            double t = gf_cpu_time() - t0;
            printf("wave part, T %4.1f s (K %.4f 1/m), tol %.0e: %.1f kernel points per pair (max %ld), %.0f ns per pair "
                   "with a stand-in kernel (exp, log, cos)\n",
                   periods[ip], K, tols[it], (double)points / ((double)n * n), maxp, 1e9 * t / ((double)n * n));
        }
    /* The complete G (solver/green/green.h): gf_panel_influence on pairs from the first
     * `rows` collocation points against every panel, for the tug's depth and deep water. */
    const double depths[2] = {INFINITY, 16.0};
    for (int id = 0; id < 2; id++) {
        double w = 2 * M_PI / 6.0, K = w * w / 9.81;
        gf_green *g = gf_green_alloc(depths[id], K, &err);
        gf_panel_green pg;
        if (!g || gf_panel_green_init(&pg, g, depths[id], K, &err)) {
            fprintf(stderr, "bench_panel: %s\n", err.message);
            return 1;
        }
        int rows = isfinite(depths[id]) ? 2 : 40;
        long points = 0;
        double t0 = gf_cpu_time();
        for (int i = 0; i < rows; i++)
            for (int j = 0; j < n; j++) {
                gf_panel_influence_result out;
                if (gf_panel_influence(&pg, &p[j], &m->centroid[3 * i], GF_PANEL_NEED_ALL, 1, &out, &err)) {
                    fprintf(stderr, "bench_panel: %s\n", err.message);
                    return 1;
                }
                points += out.npoint;
                sink += creal(out.S);
            }
        double t = gf_cpu_time() - t0;
        printf("gf_panel_influence, h %g, T 6 s, tol %.0e: %.1f us per pair (%.1f wave points per pair; %d rows x %d panels)\n",
               depths[id], pg.tol, 1e6 * t / ((double)rows * n), (double)points / ((double)rows * n), rows, n);
        gf_green_free(&g);
    }
    printf("(checksum %g)\n", sink);
    free(p);
    gf_mesh_free(&m);
    return 0;
}
