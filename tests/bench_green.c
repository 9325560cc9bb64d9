/* Speed of the Green function: nanoseconds per evaluation of G with its gradient on
 * one thread, finite depth h = 16 m and deep water, points drawn the way a ship mesh draws them
 * (field and source points in a 50 m x 10 m x 6 m box under the free surface: R up to ~50 m,
 * depths 0 to 6 m), periods 2 to 20 s; the per-frequency set-up (gf_green_alloc) timed separately.
 * Also the BEM's two limits at h = 16 m, K = inf (w = inf) and K = 0 (w = 0), on the same points.
 * Targets: < 100 ns per finite-depth evaluation after < 0.2 s set-up per frequency.
 * Each frequency's loop is timed GF_BENCH_REPS times (default 5) on the same set-up: the columns give
 * the mean, the minimum and the median of those runs per period and the means of each over the
 * periods 2-20 s (the minimum is the figure least sensitive to other work on the machine).
 * Then the set-up over a body's reach (gf_green_alloc_reach, as the BEM's kernel asks for it,
 * solver/bem/bem_kernel.c: the panels' horizontal extent and twice their depth, 1 % more, plus the
 * row tables' margin 1.2 / k0, the depth capped at h + the panels' depth) against the whole tables
 * (gf_green_alloc): CPU seconds per frequency, mean over 20 frequencies, for the hemisphere of
 * bench_bem_scaling (radius 1 m, h = 3 m, w = 1 .. 5 rad/s) and a tug-like body (32.2 x 9.1 m,
 * 4.2 m deep with its appendages, h = 16 m, periods 8 .. 1.6 s).
 * Figures only: no pass/fail. GF_BENCH_N sets the evaluations per frequency and run (default 200000). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver/base/dispersion.h"
#include "solver/green/green.h"
#include "solver/cli/progress.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

/* Mean CPU seconds per frequency of the whole tables and of those over a body's reach (horizontal
 * extent Lx x Ly, depth d) in depth h, at 20 frequencies w0 .. w1 (rad/s) */
static void reach_setup(const char *what, double h, double Lx, double Ly, double d, double w0, double w1)
{
    double sum[2] = {0.0, 0.0};
    enum { NW = 20 };
    for (int k = 0; k < NW; k++) {
        double w = w0 + (w1 - w0) * k / (NW - 1), K = w * w / 9.81, k0 = gf_wavenumber(w, h, 9.81);
        double reach_R = 1.01 * hypot(Lx, Ly) + 1.2 / k0, reach_t = fmin(1.01 * 2.0 * d + 1.2 / k0, h + 1.01 * d);
        for (int m = 0; m < 2; m++) {
            gf_error err = {0};
            double t0 = gf_cpu_time();
            gf_green *g = m ? gf_green_alloc_reach(h, K, reach_R, reach_t, &err) : gf_green_alloc(h, K, &err);
            sum[m] += gf_cpu_time() - t0;
            if (!g) {
                printf("  alloc failed: %s\n", err.message);
                return;
            }
            gf_green_free(&g);
        }
    }
    printf("  %s: set-up CPU per frequency, whole tables %.4f s, over the body's reach %.4f s (ratio %.2f)\n", what,
           sum[0] / NW, sum[1] / NW, sum[1] / sum[0]);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    const char *e = getenv("GF_BENCH_N"), *er = getenv("GF_BENCH_REPS");
    int n = e ? atoi(e) : 200000, reps = er ? atoi(er) : 5;
    if (n < 1000) n = 1000;
    if (reps < 1) reps = 1;
    if (reps > 50) reps = 50;
    enum { NP = 4096 };
    static double x[NP][3], xi[NP][3];
    for (int i = 0; i < NP; i++) {
        x[i][0] = 50.0 * urand() - 25.0;
        x[i][1] = 10.0 * urand() - 5.0;
        x[i][2] = -6.0 * urand();
        xi[i][0] = 50.0 * urand() - 25.0;
        xi[i][1] = 10.0 * urand() - 5.0;
        xi[i][2] = -6.0 * urand();
        if (i % 5 == 0) x[i][2] = 0.0; /* waterline panels */
    }
    /* period 0 stands for w = inf (K = inf), -1 for w = 0 (K = 0): the BEM's two limits; 0.9 s is a
     * short wave (K h = 80 at h = 16 m), outside the ship's range and not in the means; 2.55 s is
     * K h = 9.9 at h = 16 m, the largest set-up (two poles, the finest S grid) */
    const double periods[] = {2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0, 0.0, -1.0, 0.9, 2.55};
    const int nper = 10, nall = (int)(sizeof periods / sizeof periods[0]);
    const double depths[2] = {16.0, INFINITY};
    printf("bench_green: %d evaluations of G + grad G per frequency and run, %d runs, one thread; ship-mesh points (R <= 50 m, depth 0-6 m)\n",
           n, reps);
    for (int d = 0; d < 2; d++) {
        double sum_ns = 0.0, sum_setup = 0.0, worst_ns = 0.0, worst_setup = 0.0, sum_min = 0.0, sum_med = 0.0;
        printf("%s\n  period (s)   K (1/m)    set-up CPU (s)  ns/eval (thread CPU time): mean   min  median\n",
               isinf(depths[d]) ? "deep water" : "finite depth h = 16 m");
        for (int p = 0; p < nall; p++) {
            double w = 2.0 * M_PI / periods[p], K = periods[p] == 0.0 ? INFINITY : (periods[p] < 0.0 ? 0.0 : w * w / 9.81);
            gf_error err = {0};
            double t0 = gf_cpu_time(), w0 = gf_wall_time();
            gf_green *g = gf_green_alloc(depths[d], K, &err);
            double t1 = gf_cpu_time(), w1 = gf_wall_time();
            if (!g) {
                printf("  alloc failed: %s\n", err.message);
                return 1;
            }
            double complex G, dG[3], acc = 0.0;
            double run_ns[50], ns = 0.0;
            for (int r = 0; r < reps; r++) {
                double t2 = gf_thread_cpu_time();
                for (int i = 0; i < n; i++) {
                    int k = i & (NP - 1);
                    gf_green_eval(g, x[k], xi[k], GF_GREEN_FULL, &G, dG);
                    acc += G + dG[2];
                }
                run_ns[r] = 1e9 * (gf_thread_cpu_time() - t2) / n;
                ns += run_ns[r] / reps;
            }
            qsort(run_ns, (size_t)reps, sizeof run_ns[0], cmp_double);
            double mn = run_ns[0], med = reps % 2 ? run_ns[reps / 2] : 0.5 * (run_ns[reps / 2 - 1] + run_ns[reps / 2]), su = t1 - t0;
            char label[32];
            if (p < nper) snprintf(label, sizeof label, "%8.1f", periods[p]);
            else if (periods[p] > 0.0) snprintf(label, sizeof label, "T %4.2f s", periods[p]);
            else snprintf(label, sizeof label, "%s", isinf(K) ? "K = inf " : "K = 0   ");
            printf("  %-10s   %9.5g   %10.4f   %8.1f %6.1f %6.1f   (set-up wall %.3f s; checksum %.3g)\n", label, K, su, ns, mn, med,
                   w1 - w0, creal(acc) / reps);
            gf_green_free(&g);
            if (p >= nper) continue;
            sum_ns += ns;
            sum_min += mn;
            sum_med += med;
            sum_setup += su;
            if (ns > worst_ns) worst_ns = ns;
            if (su > worst_setup) worst_setup = su;
        }
        printf("  periods 2-20 s: mean %.1f ns/eval (worst period %.1f), ratio to the 100 ns target %.2f (worst %.2f); mean of the minima "
               "%.1f, of the medians %.1f\n",
               sum_ns / nper, worst_ns, sum_ns / nper / 100.0, worst_ns / 100.0, sum_min / nper, sum_med / nper);
        printf("  mean set-up %.4f s (worst %.4f), ratio to the 0.2 s target %.2f (worst %.2f)\n", sum_setup / nper, worst_setup,
               sum_setup / nper / 0.2, worst_setup / 0.2);
    }
    printf("set-up over a body's reach (gf_green_alloc_reach, as the BEM asks for it)\n");
    reach_setup("hemisphere a = 1 m, h = 3 m, w = 1 .. 5 rad/s", 3.0, 2.0, 2.0, 1.0, 1.0, 5.0);
    reach_setup("hemisphere a = 1 m, deep water, w = 1 .. 5 rad/s", INFINITY, 2.0, 2.0, 1.0, 1.0, 5.0);
    reach_setup("tug-like 32.2 x 9.1 x 4.2 m, h = 16 m, T = 8 .. 1.6 s", 16.0, 32.2, 9.1, 4.2, 2.0 * M_PI / 8.0, 2.0 * M_PI / 1.6);
    return 0;
}
