/* Speed of the Green function (issue 3): nanoseconds per evaluation of G with its gradient on
 * one thread, finite depth h = 16 m and deep water, points drawn the way a ship mesh draws them
 * (field and source points in a 50 m x 10 m x 6 m box under the free surface: R up to ~50 m,
 * depths 0 to 6 m), periods 2 to 20 s; the per-frequency set-up (gf_green_alloc) timed separately.
 * Also the BEM's two limits at h = 16 m, K = inf (w = inf) and K = 0 (w = 0), on the same points.
 * Targets: < 100 ns per finite-depth evaluation after < 0.2 s set-up per frequency.
 * Figures only: no pass/fail. GF_BENCH_N sets the evaluations per frequency (default 200000). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "solver/green.h"
#include "solver/progress.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

int main(void)
{
    const char *e = getenv("GF_BENCH_N");
    int n = e ? atoi(e) : 200000;
    if (n < 1000) n = 1000;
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
    printf("bench_green: %d evaluations of G + grad G per frequency, one thread; ship-mesh points (R <= 50 m, depth 0-6 m)\n", n);
    for (int d = 0; d < 2; d++) {
        double sum_ns = 0.0, sum_setup = 0.0, worst_ns = 0.0, worst_setup = 0.0;
        printf("%s\n  period (s)   K (1/m)    set-up CPU (s)  ns/eval (thread CPU time)\n", isinf(depths[d]) ? "deep water" : "finite depth h = 16 m");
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
            double t2 = gf_thread_cpu_time();
            for (int i = 0; i < n; i++) {
                int k = i & (NP - 1);
                gf_green_eval(g, x[k], xi[k], GF_GREEN_FULL, &G, dG);
                acc += G + dG[2];
            }
            double t3 = gf_thread_cpu_time();
            double ns = 1e9 * (t3 - t2) / n, su = t1 - t0;
            if (p < nper)
                printf("  %8.1f   %9.5f   %10.4f   %8.1f   (set-up wall %.3f s; checksum %.3g)\n", periods[p], K, su, ns,
                       w1 - w0, creal(acc));
            else if (periods[p] > 0.0)
                printf("  T %4.2f s   %9.5f   %10.4f   %8.1f   (set-up wall %.3f s; checksum %.3g)\n", periods[p], K, su, ns,
                       w1 - w0, creal(acc));
            else
                printf("  %s   %9g   %10.4f   %8.1f   (set-up wall %.3f s; checksum %.3g)\n", isinf(K) ? "K = inf " : "K = 0   ",
                       K, su, ns, w1 - w0, creal(acc));
            gf_green_free(&g);
            if (p >= nper) continue;
            sum_ns += ns;
            sum_setup += su;
            if (ns > worst_ns) worst_ns = ns;
            if (su > worst_setup) worst_setup = su;
        }
        printf("  periods 2-20 s: mean %.1f ns/eval (worst %.1f), ratio to the 100 ns target %.2f (worst %.2f)\n", sum_ns / nper, worst_ns,
               sum_ns / nper / 100.0, worst_ns / 100.0);
        printf("  mean set-up %.4f s (worst %.4f), ratio to the 0.2 s target %.2f (worst %.2f)\n", sum_setup / nper, worst_setup,
               sum_setup / nper / 0.2, worst_setup / 0.2);
    }
    return 0;
}
