/* BEM benchmarks (make bench): the heavy runs kept out of the tests.
 *  1. Hemisphere heave against Hulme (1982) over the whole table ka = 0.1 .. 5: the uniform mesh of
 *     1024 panels and the mesh graded towards the waterline (ratio 0.25, 1664 panels) that meets
 *     the 1 % target (A33 within 0.2 %, B33 within 0.3 %).
 *  2. Symmetric (quarter) against full mesh: agreement and speed-up.
 *  3. LU against GMRES on the same BEM problem: agreement, time, iterations.
 *  4. Dense LU of the solver interface against plain zgetrf on a matrix of the same size (GFLOP/s).
 *  5. The largest hemisphere by the iterative path: unknowns, time per frequency, memory.
 * The tug figures (and the symmetric ship-like box) are in tests/bench_bem_tug.c.
 * Prints figures only; never fails on timing. */
#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/base/lapack.h"
#include "solver/bem/bem.h"
#include "solver/bem/linear_solver.h"
#include "solver/cli/progress.h"
#include "tests/support/test_support.h"

static gf_bem_result *solve(const gf_mesh *m, int nf, const double *w, int method, int limits)
{
    gf_bem_options o;
    gf_bem_options_init(&o);
    double heading = 0;
    o.nfreq = nf;
    o.omega = w;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = limits;
    o.linear.method = method;
    o.linear.tol = 1e-10; /* the default of bem.gmres_tol */
    o.lid = GF_BEM_LID_MESH;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK) {
        printf("  bem failed: %s\n", err.message);
        return NULL;
    }
    return r;
}

/* ratio: the waterline row's height over the tallest row (gf_mesh_hemisphere_graded; 1: uniform) */
static void bench_hulme(double ratio)
{
    printf("-- 1. hemisphere heave vs Hulme (1982), deep water, size 0.1 a, waterline ratio %g (quarter stored)\n",
           ratio);
    FILE *f = fopen(GF_SOURCE_DIR "/tests/reference/hulme1982_hemisphere_heave/HulmeResult.dat", "r");
    if (!f) {
        printf("  reference not found\n");
        return;
    }
    double ka[64], A[64], B[64], w[64];
    int n = 0;
    char line[256];
    while (fgets(line, sizeof line, f) && n < 64)
        if (line[0] != '#' && sscanf(line, "%lf %lf %lf", &ka[n], &A[n], &B[n]) == 3 && ka[n] >= 0.1 - 1e-9 &&
            ka[n] <= 5 + 1e-9) {
            w[n] = sqrt(ka[n] * 9.81);
            n++;
        }
    fclose(f);
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    gf_mesh_hemisphere_graded(1.0, 0.1, ratio, &po, &m, &err);
    gf_bem_result *r = solve(m, n, w, GF_LINEAR_AUTO, 1);
    if (r) {
        double V = 2.0 / 3.0 * M_PI, rho = 1025, wa = 0, wb = 0;
        for (int k = 0; k < n; k++) {
            double a = r->hydro->added_mass[gf_hydro_ij(k, 2, 2)] / (rho * V);
            double b = r->hydro->damping[gf_hydro_ij(k, 2, 2)] / (rho * V * w[k]);
            printf("  ka %4.2f  A33 %.4f (Hulme %.4f, %+.2f%%)  B33 %.4f (Hulme %.4f, %+.2f%%)\n", ka[k], a, A[k],
                   100 * (a / A[k] - 1), b, B[k], 100 * (b / B[k] - 1));
            wa = fmax(wa, fabs(a / A[k] - 1));
            wb = fmax(wb, fabs(b / B[k] - 1));
        }
        printf("  A33(0) %.4f (Hulme 0.8310), A33(inf) %.4f (exact 0.5)\n",
               r->hydro->added_mass_zero[14] / (rho * V), r->hydro->added_mass_inf[14] / (rho * V));
        printf("  worst: A33 %.2f%%, B33 %.2f%%; %d wetted + %d lid panels (%d lid left out), irregular frequencies "
               "above ka = %.1f; %.1f s (assembly %.1f, solve %.1f), %d threads\n",
               100 * wa, 100 * wb, r->npanel_wetted, r->nlid, r->nlid_dropped,
               r->omega_irregular * r->omega_irregular / 9.81, r->time_total, r->time_assembly, r->time_solve,
               r->threads);
        gf_bem_result_free(&r);
    }
    gf_mesh_free(&m);
}

static void bench_symmetry_and_solvers(void)
{
    printf("-- 2./3. hemisphere size 0.15 a, ka = 1 and 2.5: quarter vs full mesh, LU vs GMRES\n");
    double w[2] = {sqrt(9.81), sqrt(2.5 * 9.81)};
    gf_error err = {0};
    gf_mesh *q = NULL, *full = NULL;
    gf_primitive_options pq = {.symmetry = GF_SYM_XY, .lid = 1}, pf = {.symmetry = GF_SYM_NONE, .lid = 1};
    gf_mesh_hemisphere(1.0, 0.15, &pq, &q, &err);
    gf_mesh_hemisphere(1.0, 0.15, &pf, &full, &err);
    gf_bem_result *rq = solve(q, 2, w, GF_LINEAR_LU, 0), *rf = solve(full, 2, w, GF_LINEAR_LU, 0);
    gf_bem_result *rg = solve(full, 2, w, GF_LINEAR_GMRES, 0);
    if (rq && rf && rg) {
        double dA = gf_max_rel_diff(rq->hydro->added_mass, rf->hydro->added_mass, 72);
        double dB = gf_max_rel_diff(rq->hydro->damping, rf->hydro->damping, 72);
        printf("  quarter: %d unknowns x %d blocks, %.2f s;  full: %d unknowns, %.2f s;  speed-up %.1fx\n",
               rq->nunknown, rq->nblock, rq->time_total, rf->nunknown, rf->time_total, rf->time_total / rq->time_total);
        printf("  quarter vs full: max |dA| / max|A| = %.2e, max |dB| / max|B| = %.2e\n", dA, dB);
        printf("  GMRES vs LU (full mesh): dA %.2e, dB %.2e; GMRES %d iterations, solve %.2f s vs LU %.2f s\n",
               gf_max_rel_diff(rg->hydro->added_mass, rf->hydro->added_mass, 72),
               gf_max_rel_diff(rg->hydro->damping, rf->hydro->damping, 72), rg->gmres_iterations, rg->time_solve,
               rf->time_solve);
    }
    gf_bem_result_free(&rq);
    gf_bem_result_free(&rf);
    gf_bem_result_free(&rg);
    gf_mesh_free(&q);
    gf_mesh_free(&full);
}

static void bench_lu(int n)
{
    printf("-- 4. dense LU, n = %d, %d threads\n", n, omp_get_max_threads());
    size_t N = (size_t)n * n;
    double complex *A = malloc(sizeof *A * N), *B = malloc(sizeof *B * N);
    unsigned long long s = 7;
    for (size_t k = 0; k < N; k++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        A[k] = ((double)(s >> 11) / 9007199254740992.0 - 0.5) + I * 0.1;
    }
    for (int i = 0; i < n; i++)
        A[(size_t)i * n + i] += n;
    memcpy(B, A, sizeof *A * N);
    int *ipiv = malloc(sizeof(int) * n), info;
    double t0 = gf_wall_time();
    zgetrf_(&n, &n, B, &n, ipiv, &info);
    double t_plain = gf_wall_time() - t0;
    gf_error err = {0};
    gf_linear_solver *ls = gf_linear_solver_alloc(n, &(gf_linear_options){.method = GF_LINEAR_LU}, &err);
    gf_linear_solver_factor(ls, A, NULL, NULL, &err);
    gf_linear_stats st = gf_linear_solver_stats(ls);
    double fl = 8.0 / 3.0 * (double)n * n * n;
    printf("  zgetrf alone %.2f s (%.1f GFLOP/s); gf_linear_solver LU %.2f s (%.1f GFLOP/s, %.0f%% of zgetrf)\n", t_plain,
           fl / t_plain * 1e-9, st.factor_time, fl / st.factor_time * 1e-9, 100 * t_plain / st.factor_time);
    gf_linear_solver_free(&ls);
    free(A);
    free(B);
    free(ipiv);
}

static void bench_iterative(double size)
{
    printf("-- 5. iterative path: hemisphere size %.3f a, quarter stored, ka = 1\n", size);
    double w = sqrt(9.81);
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    gf_mesh_hemisphere(1.0, size, &po, &m, &err);
    gf_bem_result *r = solve(m, 1, &w, GF_LINEAR_GMRES, 0);
    if (r) {
        printf("  %d wetted panels, %d unknowns x %d blocks: %.1f s per frequency (assembly %.1f, GMRES %.1f, %d "
               "iterations), planned %.2f GiB, peak RSS %.2f GiB\n",
               r->npanel_wetted, r->nunknown, r->nblock, r->time_total, r->time_assembly, r->time_solve,
               r->gmres_iterations, r->memory_planned / 1073741824.0, gf_memory_peak() / 1073741824.0);
        double V = 2.0 / 3.0 * M_PI;
        printf("  A33 %.4f (Hulme 0.4284), B33 %.4f (Hulme 0.2484)\n", r->hydro->added_mass[14] / (1025 * V),
               r->hydro->damping[14] / (1025 * V * w));
    }
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

int main(void)
{
    bench_hulme(1.0);
    bench_hulme(0.25);
    bench_symmetry_and_solvers();
    bench_lu(3000);
    bench_iterative(0.05);
    return 0;
}
