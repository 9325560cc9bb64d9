/* What the symmetry planes buy (make bench): the hemisphere (radius 1 m, no lid, deep water
 * unless --depth) stored whole, as a half (y >= 0, two parity blocks) and as a quarter
 * (x, y >= 0, four blocks), solved in one run with the same options: 20 frequencies
 * (ka = 0.1 .. 3.9), one oblique heading (30 deg, so every block has a diffraction right-hand
 * side), the 6 radiation modes, no limits, the threads of OMP_NUM_THREADS.
 * Per mesh size (768 and 1920 panels of the whole body): wall and CPU time per frequency, the
 * CPU split into the kernel's per-frequency set-up (the Green function's tables: once per
 * frequency whatever the blocks), the assembly and the factorisation + solves, and the ratios
 * whole / quarter (targets 6x at 768 panels and 8x at 1920) and whole / half. The block
 * structure alone bounds them: the assembly falls to a quarter (a half), the LU to a sixteenth
 * (a quarter) and the set-up stays, so the best ratio is
 *     (asm + lu + setup) / (asm / 4 + lu / 16 + setup),
 * printed from the whole mesh's own split next to the measured one. Results of the three meshes
 * are compared (max relative difference of A, B and X). On a loaded machine the wall times
 * scatter; the CPU ratios are steadier. Prints figures only; never fails on timing.
 * Usage: bench_bem_symmetry [--depth h] [--nfreq n] [panels ...] (panels: 768 and/or 1920). */
#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"
#include "solver/base/clock.h"
#include "solver/bem/bem.h"
#include "tests/support/test_support.h"

typedef struct run {
    gf_bem_result *r;
    double wall, cpu; /* of gf_bem_solve (s) */
} run;

static int solve(const gf_mesh *m, double depth, int nf, const double *w, run *out)
{
    gf_bem_options o;
    gf_bem_options_init(&o);
    double heading = 30;
    o.depth = depth;
    o.nfreq = nf;
    o.omega = w;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.lid = GF_BEM_LID_NONE;
    o.ref[2] = -0.2; /* off the waterplane: every coupling of the rotations non-zero */
    gf_error err = {0};
    double t0 = gf_wall_time(), c0 = gf_cpu_time();
    if (gf_bem_solve(m, &o, &out->r, &err) != GF_OK) {
        printf("  bem failed: %s\n", err.message);
        return 1;
    }
    out->wall = gf_wall_time() - t0;
    out->cpu = gf_cpu_time() - c0;
    return 0;
}

/* The quarter hemisphere (x, y >= 0) of about npanel panels on the whole body: the graded
 * meshes with 768 (48 x 16) and 1920 (80 x 24) panels, else the uniform one of the nearest size. */
static int hemisphere_quarter(int npanel, gf_mesh **m, gf_error *err)
{
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 0};
    if (npanel == 768)
        return gf_mesh_hemisphere_graded(1.0, 0.135, 0.5, &po, m, err);
    if (npanel == 1920)
        return gf_mesh_hemisphere_graded(1.0, 0.0825, 0.6, &po, m, err);
    /* 4 n^2 panels at size pi / (2 n) */
    int n = (int)lround(sqrt(npanel / 4.0));
    return gf_mesh_hemisphere(1.0, 0.5 * M_PI / (n > 2 ? n : 2) + 1e-9, &po, m, err);
}

/* m[0] whole, m[1] half (y >= 0), m[2] quarter: the half and the whole made from the quarter by
 * gf_mesh_expand_symmetry, so that the three describe the same panels exactly (a whole mesh
 * meshed on its own places its y < 0 vertices by its own cos and sin, mirror images only to
 * round-off, which can tip a quadrature decision and moves A and B by 1e-8). */
static int hemisphere_meshes(int npanel, gf_mesh *m[3], gf_error *err)
{
    int rc = hemisphere_quarter(npanel, &m[2], err);
    if (!rc)
        rc = gf_mesh_expand_symmetry(m[2], 1e-9, &m[0], err);
    if (!rc) {
        /* the quarter mirrored about x = 0 only: the half y >= 0 */
        m[2]->symmetry = GF_SYM_X;
        rc = gf_mesh_expand_symmetry(m[2], 1e-9, &m[1], err);
        m[2]->symmetry = GF_SYM_XY;
        if (!rc)
            m[1]->symmetry = GF_SYM_Y;
    }
    return rc;
}

static void line(const char *name, const run *x, int nf)
{
    const gf_bem_result *r = x->r;
    double other = x->cpu - r->cpu_setup - r->cpu_assembly - r->cpu_solve;
    printf("  %-8s %5d unknowns x %d: wall %7.3f s/freq, CPU %7.3f s/freq (set-up %.3f, assembly %.3f, solve %.3f, "
           "rest %.3f)%s\n",
           name, r->nunknown, r->nblock, x->wall / nf, x->cpu / nf, r->cpu_setup / nf, r->cpu_assembly / nf,
           r->cpu_solve / nf, other / nf, r->freq_parallel ? ", frequency-parallel" : "");
}

static void bench_size(int npanel, double depth, int nf, const double *w)
{
    gf_error err = {0};
    gf_mesh *m[3] = {NULL, NULL, NULL};
    if (hemisphere_meshes(npanel, m, &err)) {
        printf("  mesh failed: %s\n", err.message);
        for (int k = 0; k < 3; k++)
            gf_mesh_free(&m[k]);
        return;
    }
    printf("-- hemisphere, %d panels (whole), depth %g m, %d frequencies, heading 30 deg, no lid, %d threads\n",
           m[0]->npanel, depth, nf, omp_get_max_threads());
    run x[3] = {{0}};
    int ok = 1;
    for (int s = 0; s < 3 && ok; s++)
        ok = !solve(m[s], depth, nf, w, &x[s]);
    if (ok) {
        line("whole", &x[0], nf);
        line("half", &x[1], nf);
        line("quarter", &x[2], nf);
        const gf_bem_result *f = x[0].r;
        double asm_ = f->cpu_assembly, lu = f->cpu_solve, set = f->cpu_setup, rest = x[0].cpu - asm_ - lu - set;
        double bound4 = x[0].cpu / (asm_ / 4 + lu / 16 + set + rest), bound2 = x[0].cpu / (asm_ / 2 + lu / 4 + set + rest);
        double target = npanel == 768 ? 6.0 : npanel == 1920 ? 8.0 : NAN;
        printf("  whole / quarter: wall %.2fx, CPU %.2fx (target %gx; block structure's bound from the whole mesh's "
               "split: %.2fx, %.2fx without the set-up)\n",
               x[0].wall / x[2].wall, x[0].cpu / x[2].cpu, target, bound4,
               (x[0].cpu - set) / (asm_ / 4 + lu / 16 + rest));
        printf("  whole / half:    wall %.2fx, CPU %.2fx (bound %.2fx)\n", x[0].wall / x[1].wall, x[0].cpu / x[1].cpu,
               bound2);
        printf("  assembly CPU whole / quarter %.2fx (4 expected), solve CPU %.2fx (16 expected)\n",
               asm_ / x[2].r->cpu_assembly, lu / x[2].r->cpu_solve);
        for (int s = 1; s < 3; s++) {
            const gf_hydro *a = x[s].r->hydro, *b = f->hydro;
            printf("  %s vs whole: A %.1e, B %.1e, X %.1e (max relative difference)\n", s == 1 ? "half" : "quarter",
                   gf_max_rel_diff(a->added_mass, b->added_mass, 36 * nf), gf_max_rel_diff(a->damping, b->damping, 36 * nf),
                   gf_max_rel_diff_complex(a->excitation, b->excitation, 6 * nf));
        }
    }
    for (int s = 0; s < 3; s++) {
        gf_bem_result_free(&x[s].r);
        gf_mesh_free(&m[s]);
    }
}

int main(int argc, char **argv)
{
    double depth = INFINITY;
    int nf = 20, sizes[8], ns = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--depth") && a + 1 < argc)
            depth = atof(argv[++a]);
        else if (!strcmp(argv[a], "--nfreq") && a + 1 < argc)
            nf = atoi(argv[++a]);
        else if (ns < 8)
            sizes[ns++] = atoi(argv[a]);
    }
    if (ns == 0) {
        sizes[ns++] = 768;
        sizes[ns++] = 1920;
    }
    if (nf < 1 || nf > 200) {
        fprintf(stderr, "bench_bem_symmetry: --nfreq between 1 and 200\n");
        return 2;
    }
    double *w = malloc(sizeof *w * (size_t)nf);
    if (!w)
        return 1;
    for (int k = 0; k < nf; k++) {
        double ka = nf > 1 ? 0.1 + 3.8 * k / (nf - 1) : 1.0;
        w[k] = sqrt(9.81 * ka * (isfinite(depth) ? tanh(ka * depth) : 1.0));
    }
    for (int s = 0; s < ns; s++)
        bench_size(sizes[s], depth, nf, w);
    free(w);
    return 0;
}
