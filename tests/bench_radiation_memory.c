/* The radiation state space of a hydro.h5, pair by pair, and its robustness:
 *     build/tests/bench_radiation_memory [HYDRO.h5 [--perturbed OUT.h5]] [--tolerance T] [--max-order N]
 * (no file: the closed-form ship of solver/td/td_analytic.h). Prints for every pair with memory
 * its order, fit error (against the causal K^ the identification fits) and table error
 * (against the table's own A and B), the poles; the 6x6 passivity; the CPU time of the
 * identification; then the same table with every A(w), B(w), A_inf entry multiplied by
 * 1 + 1e-5 u, u uniform in [-1, 1] from a fixed seed, identified again, and the largest change
 * of K^(jw) (0..4 w_N) and K(t) (0..40 s) per pair, relative to the pair's scale (its own for a
 * diagonal pair, sqrt(max|K^_ii| max|K^_jj|) for a coupling). --perturbed writes that table
 * as a hydro.h5, for `gyroflume sim --set sim.hydro=...` on both. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver/io/hydro_h5.h"
#include "solver/td/radiation_memory.h"
#include "solver/td/td_analytic.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void perturb(gf_hydro *h, double eps)
{
    unsigned long long s = 20261214ULL;
    for (long q = 0; q < 36L * h->nfreq; q++) {
        for (int k = 0; k < 2; k++) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            double u = 2.0 * ((double)(s >> 11) / 9007199254740992.0) - 1.0;
            if (k == 0)
                h->added_mass[q] *= 1.0 + eps * u;
            else
                h->damping[q] *= 1.0 + eps * u;
        }
    }
    for (int q = 0; q < 36; q++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        h->added_mass_inf[q] *= 1.0 + eps * (2.0 * ((double)(s >> 11) / 9007199254740992.0) - 1.0);
    }
}

static double kmax(const gf_radiation_ss *ss, int i, int j, double wmax)
{
    double m = 0.0;
    for (double w = 0.0; w < 4.0 * wmax; w += 0.005 * wmax)
        m = fmax(m, cabs(gf_radiation_ss_eval(ss, i, j, w)));
    return m;
}

int main(int argc, char **argv)
{
    const char *path = NULL, *out = NULL;
    double tol = 0.002;
    int maxo = 16;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--perturbed") == 0 && a + 1 < argc)
            out = argv[++a];
        else if (strcmp(argv[a], "--tolerance") == 0 && a + 1 < argc)
            tol = atof(argv[++a]);
        else if (strcmp(argv[a], "--max-order") == 0 && a + 1 < argc)
            maxo = atoi(argv[++a]);
        else
            path = argv[a];
    }
    gf_error err = {0};
    gf_hydro *h = NULL, *hp = NULL;
    if (path) {
        if (gf_hydro_read_h5(path, &h, &err) || gf_hydro_read_h5(path, &hp, &err)) {
            fprintf(stderr, "bench_radiation_memory: %s\n", err.message);
            return 1;
        }
    } else {
        gf_analytic_ship ship;
        gf_analytic_ship_default(&ship);
        if (gf_analytic_hydro(&ship, &h, &err) || gf_analytic_hydro(&ship, &hp, &err))
            return 1;
        printf("(no hydro.h5 given: the closed-form ship of solver/td/td_analytic.h)\n");
    }
    perturb(hp, 1e-5);
    if (out && gf_hydro_write_h5(out, hp, NULL, &err)) {
        fprintf(stderr, "bench_radiation_memory: %s\n", err.message);
        return 1;
    }
    double wmax = h->omega[h->nfreq - 1];
    gf_radiation_ss *s0 = NULL, *s1 = NULL;
    double t0 = cpu_now();
    if (gf_radiation_ss_identify(h, h->added_mass_inf, tol, maxo, &s0, &err)) {
        fprintf(stderr, "bench_radiation_memory: %s\n", err.message);
        return 1;
    }
    double t1 = cpu_now();
    if (gf_radiation_ss_identify(hp, hp->added_mass_inf, tol, maxo, &s1, &err)) {
        fprintf(stderr, "bench_radiation_memory: %s\n", err.message);
        return 1;
    }
    printf("%d frequencies %.4g..%.4g rad/s; tolerance %g, max order %d: %d states, identification %.2f s CPU\n",
           h->nfreq, h->omega[0], wmax, tol, maxo, s0->nstates, t1 - t0);
    printf("passive (diagonal) %d; 6x6: smallest eigenvalue of the normalised sym Re K^ %.3g\n", s0->passive,
           s0->matrix_min_eig);
    double dmax[6];
    for (int i = 0; i < 6; i++)
        dmax[i] = kmax(s0, i, i, wmax);
    printf("pair  order  fit_error  table_error  |dK^|/scale  |dK(t)|/scale  poles (rad/s)\n");
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6, n = s0->order[p];
        if (n == 0 && s1->order[p] == 0)
            continue;
        double ref = sqrt(dmax[i] * dmax[j]), dk = 0.0, kt = 0.0, dkt = 0.0;
        for (double w = 0.0; w < 4.0 * wmax; w += 0.002 * wmax)
            dk = fmax(dk, cabs(gf_radiation_ss_eval(s0, i, j, w) - gf_radiation_ss_eval(s1, i, j, w)));
        for (double t = 0.0; t < 40.0; t += 0.01) {
            kt = fmax(kt, sqrt(fabs(gf_radiation_ss_impulse(s0, i, i, t) * gf_radiation_ss_impulse(s0, j, j, t))));
            dkt = fmax(dkt, fabs(gf_radiation_ss_impulse(s0, i, j, t) - gf_radiation_ss_impulse(s1, i, j, t)));
        }
        printf("%d-%d  %2d/%2d  %9.3e  %11.3e  %11.3e  %13.3e ", i + 1, j + 1, n, s1->order[p], s0->fit_error[p],
               s0->table_error[p], dk / ref, kt > 0.0 ? dkt / kt : 0.0);
        const double *A = s0->A + s0->a_offset[p];
        for (int k = 0; k < n;) {
            if (k + 1 < n && A[k * n + k + 1] != 0.0) {
                printf(" %.3g%+.3gj", A[k * n + k], A[k * n + k + 1]);
                k += 2;
            } else {
                printf(" %.3g", A[k * n + k]);
                k++;
            }
        }
        printf("\n");
    }
    gf_radiation_ss_free(&s0);
    gf_radiation_ss_free(&s1);
    gf_hydro_free(&h);
    gf_hydro_free(&hp);
    return 0;
}
