/* BEM cost per frequency against mesh size and depth (make bench; never part of the tests).
 *
 * Floating hemisphere, radius 1 m, uniform meshes of 784 and 1936 panels (gf_mesh_hemisphere,
 * sizes 0.115 and 0.073 m), no lid, no limits, one heading, the six radiation problems, dense
 * LU, 20 frequencies w = 1 .. 5 rad/s (ka 0.1 .. 2.5), deep water and h = 3 m. Printed per
 * run: the wall and CPU time per frequency (assembly and solve apart; the once-per-mesh
 * Rankine integrals counted apart; the kernel's set-up, the Green function's tables over the
 * panels' reach, and its share of the CPU time), and the ratios against their targets:
 *   deep / finite depth on the large mesh, per frequency: target <= 1 (deep water is the simpler
 *      Green function and should cost no more);
 *   small / large mesh per frequency, each depth: target <= 0.2 ((784 / 1936)^2 = 0.16 is the
 *      ratio of the number of influence pairs, so 0.2 leaves 25 % for the costs that do not grow
 *      with the pairs: per-frequency set-up that is not proportional to the work it saves).
 * Usage: bench_bem_scaling [symmetry]: "xy" (default: the quarter stored, four blocks) or "none"
 * (the whole mesh). Times are from within one run: wall time, and the CPU time of the whole solve
 * (every thread, the kernel's per-frequency set-up included) less the once-per-mesh Rankine
 * integrals, which on a loaded machine is the steadier figure; ratios of either hold there, the
 * absolute figures do not. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "mesh/primitives.h"
#include "solver/bem/bem.h"
#include "solver/cli/progress.h"

enum { NW = 20 };

typedef struct run_time {
    double wall, assembly, solve, rankine_cpu, cpu; /* per frequency (s), but rankine_cpu (once per mesh) */
    double setup_cpu;                               /* the kernel's set-up (the Green function's tables), CPU per frequency (s) */
    int npanel, ok;
} run_time;

static run_time run(double size, int symmetry, double depth)
{
    run_time t = {0};
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = symmetry, .lid = 0};
    if (gf_mesh_hemisphere(1.0, size, &po, &m, &err) != GF_OK) {
        printf("  mesh failed: %s\n", err.message);
        return t;
    }
    double w[NW], heading = 0;
    for (int k = 0; k < NW; k++) w[k] = 1.0 + 4.0 * k / (NW - 1);
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.depth = depth;
    o.nfreq = NW;
    o.omega = w;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.lid = GF_BEM_LID_NONE;
    o.linear.method = GF_LINEAR_LU;
    gf_bem_result *r = NULL;
    struct timespec c0, c1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    int rc = gf_bem_solve(m, &o, &r, &err);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    if (rc != GF_OK) {
        printf("  bem failed: %s\n", err.message);
        gf_mesh_free(&m);
        return t;
    }
    /* the Rankine integrals are once per mesh: left out of the per-frequency figure */
    double rankine_wall = r->threads > 0 ? r->cpu_rankine / r->threads : 0.0;
    t.wall = (r->time_total - rankine_wall) / NW;
    t.assembly = r->time_assembly / NW;
    t.solve = r->time_solve / NW;
    /* the whole solve's CPU time (the kernel's per-frequency set-up included) less the Rankine integrals */
    t.cpu = ((c1.tv_sec - c0.tv_sec) + 1e-9 * (c1.tv_nsec - c0.tv_nsec) - r->cpu_rankine) / NW;
    t.rankine_cpu = r->cpu_rankine;
    t.setup_cpu = r->cpu_setup / NW;
    t.npanel = r->npanel_wetted;
    t.ok = 1;
    printf("  %4d panels (%d unknowns x %d blocks), depth %-4g: %.3f s per frequency wall (assembly %.3f, solve "
           "%.3f), %.3f s CPU (set-up %.3f, %.0f %%); Rankine once per mesh %.2f s CPU; %d threads\n",
           t.npanel, r->nunknown, r->nblock, depth, t.wall, t.assembly, t.solve, t.cpu, t.setup_cpu,
           t.cpu > 0.0 ? 100.0 * t.setup_cpu / t.cpu : 0.0, t.rankine_cpu, r->threads);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
    return t;
}

int main(int argc, char **argv)
{
    int symmetry = GF_SYM_XY;
    if (argc > 1 && strcmp(argv[1], "none") == 0) symmetry = GF_SYM_NONE;
    printf("-- hemisphere a = 1 m, %d frequencies w = 1 .. 5 rad/s, one heading, no lid, LU, %s mesh\n", NW,
           symmetry == GF_SYM_XY ? "quarter" : "whole");
    run_time s3 = run(0.115, symmetry, 3.0), l3 = run(0.073, symmetry, 3.0);
    run_time sd = run(0.115, symmetry, INFINITY), ld = run(0.073, symmetry, INFINITY);
    if (!(s3.ok && l3.ok && sd.ok && ld.ok)) return 0;
    printf("  deep / h = 3 m, %d panels, per frequency: wall %.2f, CPU %.2f (target <= 1)\n", ld.npanel,
           ld.wall / l3.wall, ld.cpu / l3.cpu);
    printf("  deep / h = 3 m, %d panels, per frequency: wall %.2f, CPU %.2f\n", sd.npanel, sd.wall / s3.wall,
           sd.cpu / s3.cpu);
    printf("  %d / %d panels per frequency, h = 3 m: wall %.3f, CPU %.3f (target <= 0.2; pairs %.3f)\n", s3.npanel,
           l3.npanel, s3.wall / l3.wall, s3.cpu / l3.cpu, pow((double)s3.npanel / l3.npanel, 2));
    printf("  %d / %d panels per frequency, deep:    wall %.3f, CPU %.3f (target <= 0.2)\n", sd.npanel, ld.npanel,
           sd.wall / ld.wall, sd.cpu / ld.cpu);
    return 0;
}
