/* BEM benchmarks on the tug and a ship-like box (make bench; never part of the tests).
 *
 *  1. The tug (all appendages, mesh/tug.h) in 16 m of water at a panel size (default 0.5 m),
 *     one wave period (6 s, beam seas): unknowns, the once-per-mesh Rankine integrals, the
 *     per-frequency assembly (wave part) and LU solve apart, threads, peak memory; the achieved
 *     GFLOP/s of the factorisation against plain OpenBLAS zgetrf on a matrix of the same size.
 *     Target: assembly under a third of the factorisation (given for one period, over three, and
 *     per added period).
 *  2. Symmetry: a y-symmetric ship-like box (32 x 9 x 3.8 m, the tug's main dimensions; the
 *     tug itself is not y-symmetric: its propeller has 4 blades) meshed whole and as a half,
 *     one period: the per-frequency CPU time of both and the speed-up (target >= 3), and the
 *     largest relative difference of A and B (target 1e-6).
 *  3. The iterative path (GMRES + sparse near-field preconditioner) on a tug mesh (default the
 *     same 0.5 m mesh, then also compared with the LU result): unknowns, time per frequency,
 *     memory. A finer tug mesh (e.g. 0.35 m) is a command-line argument.
 * Times are CPU seconds summed over the threads (the machine is shared), with wall seconds
 * beside them.
 *  4. The iterative path on about 20,000 unknowns per block: the half box of part 2 (see
 *     bench_box_gmres).
 *  5. Symmetry on the case users run: the default tug of cases/tug.cfg (port half, hub only,
 *     mesh.symmetry = y) at a panel size (default 0.5 m) against the whole body mirrored from
 *     that half (gf_mesh_expand_symmetry: the same panels), the case's seven headings, no
 *     limits, dense LU; one period (4 s) and three (8, 4, 1.9 s): CPU time per frequency of
 *     both (assembly and LU apart), the speed-up (target >= 3) and the largest differences of
 *     A, B and X (target 1e-6). A lone period also pays the run's one-off first touch of the
 *     system matrix (fresh huge pages, about 0.5 / 1 s here for half / whole); what a real run
 *     of the case's table pays per frequency is nearer the added-period figure (the 3-period
 *     run minus the 1-period one), whose periods also span the one-point regime (8 s), the
 *     2 x 2 Gauss regime of 0.5 m panels (4 s: 44 % of the pairs) and the period where almost every
 *     pair takes the 2 x 2 rule (1.9 s: 98 %).
 * Usage: bench_bem_tug [size_lu [size_gmres [box_size [unknowns_per_block [tug_sym_size]]]]]; 0 skips
 * a part. */
#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cases/case.h"
#include "solver/setup/mesh_case.h"
#include "solver/setup/tug_case.h"
#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"
#include "mesh/tug.h"
#include "solver/base/lapack.h"
#include "solver/bem/bem.h"
#include "solver/bem/linear_solver.h"
#include "solver/cli/progress.h"
#include "tests/support/test_support.h"


static int bench_threads = 0; /* OpenMP threads at start (Gmsh resets the count to 1 when it meshes) */

/* One BEM run at the periods `period[0..nperiod)` (decreasing), at nheading headings (NULL: beam seas). */
static gf_bem_result *solve_headings(const gf_mesh *m, const double *period, int nperiod, int method, double depth,
                                     const double ref[3], int nheading, const double *headings)
{
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.threads = bench_threads;
    double w[8], beam = 90;
    if (nperiod > 8)
        nperiod = 8;
    for (int f = 0; f < nperiod; f++)
        w[f] = 2 * M_PI / period[f];
    o.depth = depth;
    o.nfreq = nperiod;
    o.omega = w;
    o.nheading = headings ? nheading : 1;
    o.heading = headings ? headings : &beam;
    o.limits = 0;
    o.linear.method = method;
    o.linear.tol = 1e-10; /* the default of bem.gmres_tol */
    if (ref)
        memcpy(o.ref, ref, sizeof o.ref);
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK) {
        printf("  bem failed: %s\n", err.message);
        return NULL;
    }
    return r;
}

static gf_bem_result *solve_periods(const gf_mesh *m, const double *period, int nperiod, int method, double depth,
                                    const double ref[3])
{
    return solve_headings(m, period, nperiod, method, depth, ref, 1, NULL);
}

static gf_bem_result *solve(const gf_mesh *m, double period, int method, double depth, const double ref[3])
{
    return solve_periods(m, &period, 1, method, depth, ref);
}

/* CPU seconds of the wave-part assembly: the assembly without the once-per-mesh Rankine part, with the
 * kernel's per-frequency set-up (the Green function's tables over the panels' reach). */
static double wave_assembly(const gf_bem_result *r) { return r->cpu_assembly + r->cpu_setup - r->cpu_rankine; }

/* CPU seconds of the per-frequency work (the wave-part assembly and the solve). */
static double per_freq(const gf_bem_result *r) { return wave_assembly(r) + r->cpu_solve; }

static void report(const char *what, const gf_bem_result *r)
{
    printf("  %s: %d wetted + %d lid panels (%d lid left out), %d unknowns x %d block(s), %s, %d threads\n", what,
           r->npanel_wetted, r->nlid, r->nlid_dropped, r->nunknown, r->nblock, r->solver, r->threads);
    printf("    Rankine integrals once per mesh: %.1f s CPU (%.2f GiB kept)\n", r->cpu_rankine,
           r->memory_rankine / 1073741824.0);
    printf("    %s: assembly %.1f s CPU, solve %.1f s CPU (wall %.1f / %.1f s)\n",
           r->hydro->nfreq > 1 ? "all frequencies" : "per frequency", wave_assembly(r), r->cpu_solve,
           r->time_assembly, r->time_solve);
    if (r->gmres_iterations)
        printf("    GMRES: %d iterations\n", r->gmres_iterations);
    printf("    memory planned %.2f GiB, peak RSS so far %.2f GiB\n", r->memory_planned / 1073741824.0, gf_memory_peak() / 1073741824.0);
}

static void bench_zgetrf(int n, double t_ours_cpu, double flops)
{
    size_t N = (size_t)n * n;
    double complex *A = malloc(sizeof *A * N);
    int *ipiv = malloc(sizeof(int) * (size_t)n), info;
    if (!A || !ipiv) {
        printf("  zgetrf comparison: out of memory\n");
        free(A);
        free(ipiv);
        return;
    }
    unsigned long long s = 7;
    for (size_t k = 0; k < N; k++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        A[k] = ((double)(s >> 11) / 9007199254740992.0 - 0.5) + I * 0.1;
    }
    for (int i = 0; i < n; i++)
        A[(size_t)i * n + i] += n;
    double c0 = gf_cpu_time(), t0 = gf_wall_time();
    zgetrf_(&n, &n, A, &n, ipiv, &info);
    double c = gf_cpu_time() - c0, t = gf_wall_time() - t0;
    double fl = 8.0 / 3.0 * (double)n * n * n;
    printf("  plain zgetrf n = %d: %.1f s CPU (%.1f GFLOP/s per CPU second), wall %.1f s\n", n, c, fl / c * 1e-9, t);
    if (t_ours_cpu > 0)
        printf("  BEM factorisation + solves: %.1f GFLOP/s per CPU second = %.0f%% of plain zgetrf (target 80%%)\n",
               flops / t_ours_cpu * 1e-9, 100 * (flops / t_ours_cpu) / (fl / c));
    free(A);
    free(ipiv);
}

/* the last tug mesh, reused when the next part asks for the same size (meshing takes minutes) */
static gf_mesh *last_mesh = NULL;
static double last_size = 0;

static gf_mesh *tug(double size)
{
    if (last_mesh && last_size == size) {
        gf_mesh *m = last_mesh;
        last_mesh = NULL;
        return m;
    }
    gf_mesh_free(&last_mesh);
    gf_tug_geometry g;
    gf_mesh *m = NULL;
    gf_error err = {0};
    double c0 = gf_wall_time();
    if (gf_tug_geometry_default(&g, &err) || gf_tug_mesh(&g, size, &m, &err)) {
        printf("  tug mesh failed: %s\n", err.message);
        return NULL;
    }
    printf("  tug mesh at %.2f m: %d panels (%.0f s)\n", size, m->npanel, gf_wall_time() - c0);
    return m;
}

/* A and B of the LU run of part 1, to compare the GMRES run with when it is on the same mesh */
static double lu_size = 0, lu_A[36], lu_B[36];

static void bench_tug_lu(double size)
{
    printf("-- 1. tug, %.2f m panels, h = 16 m, T = 6 s and T = 8, 7, 6 s, beam seas, dense LU\n", size);
    gf_mesh *m = tug(size);
    if (!m)
        return;
    const double ref[3] = {1.31, 0, -0.26};
    /* three periods: a lone frequency also carries the run's one-off costs (the first touch of
     * the matrix, about 1 s here); the ratio is given over the run and for the added frequencies */
    const double periods[3] = {8.0, 7.0, 6.0}; /* increasing frequency */
    gf_bem_result *r1 = solve(m, 6.0, GF_LINEAR_LU, 16, ref);
    gf_bem_result *r = r1 ? solve_periods(m, periods, 3, GF_LINEAR_LU, 16, ref) : NULL;
    if (r) {
        report("tug, 1 period (6 s)", r1);
        report("tug, 3 periods (8, 7, 6 s), totals", r);
        double asm1 = wave_assembly(r1), asm3 = wave_assembly(r);
        printf("    wave-part assembly / factorisation: 1 period %.2f, over 3 periods %.2f, per added period %.2f "
               "(target < 0.33)\n",
               asm1 / r1->cpu_solve, asm3 / r->cpu_solve, (asm3 - asm1) / (r->cpu_solve - r1->cpu_solve));
        lu_size = size;
        memcpy(lu_A, r1->hydro->added_mass, sizeof lu_A); /* T = 6 s, as part 3 */
        memcpy(lu_B, r1->hydro->damping, sizeof lu_B);
        bench_zgetrf(r1->nunknown, r1->cpu_solve, r1->factor_flops);
    }
    gf_bem_result_free(&r);
    gf_bem_result_free(&r1);
    last_mesh = m; /* kept for part 3 */
    last_size = size;
}

static void bench_tug_gmres(double size)
{
    printf("-- 3. tug, %.2f m panels, h = 16 m, T = 6 s: iterative path (GMRES)\n", size);
    gf_mesh *m = tug(size);
    if (!m)
        return;
    const double ref[3] = {1.31, 0, -0.26};
    gf_bem_result *r = solve(m, 6.0, GF_LINEAR_GMRES, 16, ref);
    if (r) {
        report("tug", r);
        if (lu_size == size)
            printf("  GMRES vs LU on the same mesh: max |dA| / max|A| = %.2e, max |dB| / max|B| = %.2e (target 1e-6)\n",
                   gf_max_rel_diff(r->hydro->added_mass, lu_A, 36), gf_max_rel_diff(r->hydro->damping, lu_B, 36));
        gf_bem_result_free(&r);
    }
    gf_mesh_free(&m);
}

static void bench_symmetry(double size)
{
    printf("-- 2. ship-like box 32 x 9 x 3.8 m, %.2f m panels, h = 16 m, T = 6 s: half (y >= 0) vs whole mesh\n", size);
    gf_error err = {0};
    gf_mesh *half = NULL, *whole = NULL;
    gf_primitive_options ph = {.symmetry = GF_SYM_Y, .lid = 1}, pw = {.symmetry = GF_SYM_NONE, .lid = 1};
    if (gf_mesh_box(32, 9, 3.8, size, &ph, &half, &err) || gf_mesh_box(32, 9, 3.8, size, &pw, &whole, &err)) {
        printf("  box mesh failed: %s\n", err.message);
        gf_mesh_free(&half);
        return;
    }
    const double ref[3] = {0, 0, -0.5};
    gf_bem_result *rh = solve(half, 6.0, GF_LINEAR_LU, 16, ref), *rw = solve(whole, 6.0, GF_LINEAR_LU, 16, ref);
    if (rh && rw) {
        report("half", rh);
        report("whole", rw);
        printf("  speed-up per frequency (Rankine part reused): %.2fx (target >= 3); one frequency including the "
               "Rankine part: %.2fx\n",
               per_freq(rw) / per_freq(rh), (rw->cpu_assembly + rw->cpu_setup + rw->cpu_solve) / (rh->cpu_assembly + rh->cpu_setup + rh->cpu_solve));
        printf("  half vs whole: max |dA| / max|A| = %.2e, max |dB| / max|B| = %.2e (target 1e-6)\n",
               gf_max_rel_diff(rh->hydro->added_mass, rw->hydro->added_mass, 36),
               gf_max_rel_diff(rh->hydro->damping, rw->hydro->damping, 36));
    }
    gf_bem_result_free(&rh);
    gf_bem_result_free(&rw);
    gf_mesh_free(&half);
    gf_mesh_free(&whole);
}

/* 4. The iterative path on a large y-symmetric ship-like body: the box of part 2 as a half mesh
 * whose panel size gives about `target` unknowns per symmetry block (wetted + kept lid panels),
 * GMRES with the UMFPACK near-field preconditioner, one period (6 s, beam seas, h = 16 m). The
 * Rankine cache does not fit at this size (the plan leaves it out), so the once-per-mesh part is
 * part of the per-frequency time. The memory plan is checked first; a run that does not fit
 * says so and is skipped. Target: under 10 minutes per frequency on 2 cores within 16 GiB. */
static void bench_box_gmres(int target)
{
    /* unknowns per block of the half box scale as 1 / size^2: 850 at 0.7 m (part 2) */
    double size = 0.7 * sqrt(850.0 / target);
    printf("-- 4. ship-like box 32 x 9 x 3.8 m, half mesh (y >= 0), %.3f m panels (for about %d unknowns per "
           "block), h = 16 m, T = 6 s, GMRES\n",
           size, target);
    gf_error err = {0};
    gf_mesh *half = NULL;
    gf_primitive_options ph = {.symmetry = GF_SYM_Y, .lid = 1};
    if (gf_mesh_box(32, 9, 3.8, size, &ph, &half, &err)) {
        printf("  box mesh failed: %s\n", err.message);
        return;
    }
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.threads = bench_threads;
    double w = 2 * M_PI / 6.0, heading = 90;
    o.depth = 16;
    o.nfreq = 1;
    o.omega = &w;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.linear.method = GF_LINEAR_GMRES;
    o.linear.tol = 1e-10; /* the default of bem.gmres_tol */
    o.ref[2] = -0.5;
    size_t plan = gf_bem_memory_plan(half, &o, 0), avail = gf_memory_available();
    printf("  %d stored panels (wetted and lid, before the lid gap); memory plan of the wetted panels alone %.2f GiB "
           "(gf_bem_solve checks the full plan), %.2f GiB available\n",
           half->npanel, plan / 1073741824.0, avail / 1073741824.0);
    double c0 = gf_cpu_time(), t0 = gf_wall_time();
    gf_bem_result *r = NULL;
    if (gf_bem_solve(half, &o, &r, &err) != GF_OK) {
        printf("  bem failed: %s\n", err.message);
    } else {
        report("half box", r);
        double c = gf_cpu_time() - c0, t = gf_wall_time() - t0;
        printf("  whole run (one frequency, Rankine part included): %.0f s CPU on %d threads = %.1f min per core, "
               "wall %.1f min (target < 10 min on 2 cores, 16 GiB); A33 %.6g, B33 %.6g\n",
               c, r->threads, c / r->threads / 60.0, t / 60.0, r->hydro->added_mass[2 * 6 + 2],
               r->hydro->damping[2 * 6 + 2]);
        gf_bem_result_free(&r);
    }
    gf_mesh_free(&half);
}

/* Largest difference of a and b (n doubles) relative to max |b| (*whole), and the largest
 * relative difference entry by entry over the entries above 1e-3 max |b| (*entry; the smaller
 * ones are round-off of zeros, e.g. the sway-heave coupling of a y-symmetric body). */
static void rel_diffs(const double *a, const double *b, int n, double *whole, double *entry)
{
    double s = 0, d = 0, e = 0;
    for (int k = 0; k < n; k++)
        s = fmax(s, fabs(b[k]));
    for (int k = 0; k < n; k++) {
        d = fmax(d, fabs(a[k] - b[k]));
        if (fabs(b[k]) > 1e-3 * s)
            e = fmax(e, fabs(a[k] - b[k]) / fabs(b[k]));
    }
    *whole = s > 0 ? d / s : d;
    *entry = e;
}

/* Per-frequency CPU seconds of a run: wave-part assembly and LU apart (Rankine part excluded). */
static void per_freq_parts(const gf_bem_result *r, double *asmb, double *lu)
{
    int nf = r->hydro->nfreq;
    *asmb = wave_assembly(r) / nf;
    *lu = r->cpu_solve / nf;
}

static void bench_tug_symmetry(double size)
{
    printf("-- 5. the default tug (cases/tug.cfg: port half, hub only), %.2f m panels, h = 16 m, 7 headings, dense LU: "
           "half vs the whole body mirrored from it\n",
           size);
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    gf_mesh *half = NULL, *whole = NULL;
    char set[64];
    snprintf(set, sizeof set, "mesh.size=%.17g", size);
    double c0 = gf_wall_time();
    if (!c || gf_case_load_file(c, GF_SOURCE_DIR "/cases/tug.cfg", &err) || gf_case_set(c, set, &err) ||
        gf_mesh_from_case(c, &half, &err) || gf_mesh_expand_symmetry(half, 1e-9, &whole, &err)) {
        printf("  tug mesh failed: %s\n", err.message);
        gf_mesh_free(&half);
        gf_case_free(&c);
        return;
    }
    double headings[7];
    int nh = gf_case_doubles(c, "bem.headings", headings, 7);
    gf_case_free(&c);
    printf("  half %d panels, whole %d panels (%.0f s)\n", half->npanel, whole->npanel, gf_wall_time() - c0);
    const double ref[3] = {1.31, 0, -0.26};
    const double one[1] = {4.0}, three[3] = {8.0, 4.0, 1.9};
    /* alternately, each mesh once per period set */
    gf_bem_result *h1 = solve_headings(half, one, 1, GF_LINEAR_LU, 16, ref, nh, headings);
    gf_bem_result *w1 = h1 ? solve_headings(whole, one, 1, GF_LINEAR_LU, 16, ref, nh, headings) : NULL;
    gf_bem_result *h3 = w1 ? solve_headings(half, three, 3, GF_LINEAR_LU, 16, ref, nh, headings) : NULL;
    gf_bem_result *w3 = h3 ? solve_headings(whole, three, 3, GF_LINEAR_LU, 16, ref, nh, headings) : NULL;
    if (w3) {
        report("half, 1 period (4 s)", h1);
        report("whole, 1 period (4 s)", w1);
        const gf_bem_result *rs[4] = {h1, w1, h3, w3};
        const char *names[2] = {"1 period (4 s)", "3 periods (8, 4, 1.9 s)"};
        for (int k = 0; k < 2; k++) {
            double ha, hl, wa, wl;
            per_freq_parts(rs[2 * k], &ha, &hl);
            per_freq_parts(rs[2 * k + 1], &wa, &wl);
            printf("  %s, CPU s per frequency: half assembly %.2f + LU %.2f = %.2f, whole %.2f + %.2f = %.2f; "
                   "speed-up %.2fx (target >= 3; assembly %.2fx, LU %.2fx)\n",
                   names[k], ha, hl, ha + hl, wa, wl, wa + wl, (wa + wl) / (ha + hl), wa / ha, wl / hl);
        }
        double ha1, hl1, wa1, wl1, ha3, hl3, wa3, wl3;
        per_freq_parts(h1, &ha1, &hl1);
        per_freq_parts(w1, &wa1, &wl1);
        per_freq_parts(h3, &ha3, &hl3);
        per_freq_parts(w3, &wa3, &wl3);
        double hadd = (3 * (ha3 + hl3) - (ha1 + hl1)) / 2, wadd = (3 * (wa3 + wl3) - (wa1 + wl1)) / 2;
        printf("  per added period (3-period run minus the 1-period run, over 2): half %.2f s, whole %.2f s, "
               "speed-up %.2fx\n",
               hadd, wadd, wadd / hadd);
        for (int k = 0; k < 2; k++) {
            const gf_hydro *a = rs[2 * k]->hydro, *b = rs[2 * k + 1]->hydro;
            int nf = a->nfreq;
            double dA, eA, dB, eB, dX, eX;
            rel_diffs(a->added_mass, b->added_mass, 36 * nf, &dA, &eA);
            rel_diffs(a->damping, b->damping, 36 * nf, &dB, &eB);
            rel_diffs((const double *)a->excitation, (const double *)b->excitation, 2 * 6 * nh * nf, &dX, &eX);
            printf("  %s, half vs whole: max |d| / max|.| A %.2e, B %.2e, X (re, im) %.2e; entry by entry (above "
                   "1e-3 of the max) A %.2e, B %.2e, X %.2e (target 1e-6)\n",
                   names[k], dA, dB, dX, eA, eB, eX);
        }
    }
    gf_bem_result_free(&h1);
    gf_bem_result_free(&w1);
    gf_bem_result_free(&h3);
    gf_bem_result_free(&w3);
    gf_mesh_free(&half);
    gf_mesh_free(&whole);
}

int main(int argc, char **argv)
{
    double size_lu = argc > 1 ? atof(argv[1]) : 0.5, size_gmres = argc > 2 ? atof(argv[2]) : 0.5;
    double box = argc > 3 ? atof(argv[3]) : 0.7;
    int big = argc > 4 ? atoi(argv[4]) : 20000;
    double tug_sym = argc > 5 ? atof(argv[5]) : 0.5;
    setvbuf(stdout, NULL, _IOLBF, 0); /* line by line into a log */
    bench_threads = omp_get_max_threads();
    printf("bench_bem_tug: %d OpenMP threads\n", omp_get_max_threads());
    if (box > 0)
        bench_symmetry(box);
    if (tug_sym > 0)
        bench_tug_symmetry(tug_sym);
    if (size_lu > 0)
        bench_tug_lu(size_lu);
    if (size_gmres > 0)
        bench_tug_gmres(size_gmres);
    if (big > 0)
        bench_box_gmres(big);
    gf_mesh_free(&last_mesh);
    return 0;
}
