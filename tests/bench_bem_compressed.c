/* The compressed solver (bem.solver = "compressed", solver/bem/bem_hmatrix.h) against the dense
 * one (make bench; never part of the tests). Figures printed, no assertion.
 *
 *  1. A whole hemisphere (radius 1 m, graded to the waterline, with its lid) of about n1 panels
 *     (default 3000), ka = 1, deep water: the compressed solve first, then the dense LU; peak RSS
 *     after each (VmHWM, monotone: the second figure is the dense run's own peak), memory by block
 *     type, time per frequency, and the differences of A33 and B33 relative to the dense values.
 *  2. A hemisphere of about n2 panels (default 12,000): the compressed solve, its peak RSS against
 *     the dense solve's peak from the plan (gf_bem_memory_plan with LU, plus the Rankine cache the
 *     dense run keeps when it fits; the dense run itself is not made); target < 0.3.
 *  3. The whole tug with blades (mesh/tug.h default geometry) at tug_size m (default 0: plan only
 *     at 0.25 m; < 0 skips), 16 m of water, T = 6 s: the plan, and the run if tug_size > 0; target
 *     < 6 GiB.
 *  4. A hemisphere of about n4 wetted panels (default 100,000), no lid (ka = 1 is below its first
 *     irregular frequency, ka ~ 2.5): the plan by block type (and the run only with run4 = 1).
 * Usage: bench_bem_compressed [n1 [n2 [tug_size [n4 [run4]]]]]; 0 skips a part. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "mesh/tug.h"
#include "solver/bem/bem.h"
#include "solver/bem/bem_hmatrix.h"
#include "solver/bem/linear_solver.h"
#include "solver/setup/tug_case.h"

#define GIB 1073741824.0

static gf_mesh *hemisphere_lid(int npanel, int lid)
{
    /* 748 wetted panels at size 0.15 (tests/test_bem_hemisphere.c); the count goes as 1 / size^2 */
    double size = 0.15 * sqrt(748.0 / npanel);
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = lid};
    gf_mesh *m = NULL;
    gf_error err = {0};
    if (gf_mesh_hemisphere_graded(1.0, size, 0.25, &po, &m, &err)) {
        printf("  hemisphere mesh failed: %s\n", err.message);
        return NULL;
    }
    return m;
}

static gf_mesh *hemisphere(int npanel) { return hemisphere_lid(npanel, 1); }

static void options(gf_bem_options *o, int method, const double *omega, double depth)
{
    static const double heading = 0;
    gf_bem_options_init(o);
    o->nfreq = 1;
    o->omega = omega;
    o->nheading = 1;
    o->heading = &heading;
    o->limits = 0;
    o->depth = depth;
    o->linear.method = method;
    o->linear.tol = 1e-10;
}

static int count_lid(const gf_mesh *m)
{
    int n = 0;
    for (int p = 0; p < m->npanel; p++)
        n += m->part[p] == GF_PART_LID;
    return n;
}

/* The dense run's plan: gf_bem_memory_plan with LU plus the Rankine cache it keeps when it fits
 * (2 groups x na x (na + nw) doubles, bem.c). */
static double dense_plan(const gf_mesh *m, const double *omega, double depth)
{
    gf_bem_options o;
    options(&o, GF_LINEAR_LU, omega, depth);
    o.memory_limit = (size_t)1 << 50; /* a plan, not a run */
    int nl = count_lid(m);
    double na = m->npanel, nw = m->npanel - nl;
    return (double)gf_bem_memory_plan(m, &o, nl) + 2.0 * na * (na + nw) * 8;
}

static void report(const char *what, const gf_bem_result *r)
{
    printf("  %s: %d wetted + %d lid panels, %d unknowns, %s, %d threads\n", what, r->npanel_wetted, r->nlid,
           r->nunknown, r->solver, r->threads);
    printf("    time per frequency %.1f s wall (assembly %.1f s, solve %.1f s), GMRES %d iterations\n", r->time_total,
           r->time_assembly, r->time_solve, r->gmres_iterations);
    if (r->compressed_near_blocks)
        printf("    blocks: %d near (dense) %.3f GiB, %d far (low rank) %.3f GiB (planned %.3f GiB), rank max %d, "
               "%.3f of dense S and D\n",
               r->compressed_near_blocks, r->memory_near_planned / GIB, r->compressed_far_blocks, r->memory_far / GIB,
               r->memory_far_planned / GIB, r->compressed_rank_max, r->compressed_ratio);
    printf("    memory planned %.2f GiB, peak RSS so far %.2f GiB\n", r->memory_planned / GIB, gf_memory_peak() / GIB);
}

static gf_bem_result *run_lid(const gf_mesh *m, int method, const double *omega, double depth, int lid)
{
    gf_bem_options o;
    options(&o, method, omega, depth);
    o.lid = lid;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err)) {
        printf("  bem failed: %s\n", err.message);
        return NULL;
    }
    return r;
}

static gf_bem_result *run(const gf_mesh *m, int method, const double *omega, double depth)
{
    return run_lid(m, method, omega, depth, GF_BEM_LID_DEFAULT);
}

static void part1(int n1)
{
    printf("-- 1. hemisphere of about %d panels, ka = 1, deep water: compressed, then dense LU\n", n1);
    gf_mesh *m = hemisphere(n1);
    if (!m)
        return;
    const double omega = sqrt(9.81);
    gf_bem_result *c = run(m, GF_LINEAR_COMPRESSED, &omega, INFINITY);
    double peak_c = gf_memory_peak();
    if (c)
        report("compressed", c);
    gf_bem_result *d = c ? run(m, GF_LINEAR_LU, &omega, INFINITY) : NULL;
    double peak_d = gf_memory_peak();
    if (d) {
        report("dense LU", d);
        double a_c = c->hydro->added_mass[14], a_d = d->hydro->added_mass[14];
        double b_c = c->hydro->damping[14], b_d = d->hydro->damping[14];
        printf("    A33 %.6e / %.6e (difference %.1e relative), B33 %.6e / %.6e (%.1e); peak RSS compressed / dense "
               "%.3f; time compressed / dense %.2f\n",
               a_c, a_d, fabs(a_c - a_d) / fabs(a_d), b_c, b_d, fabs(b_c - b_d) / fabs(b_d), peak_c / peak_d,
               c->time_total / d->time_total);
    }
    gf_bem_result_free(&c);
    gf_bem_result_free(&d);
    gf_mesh_free(&m);
}

static void part2(int n2)
{
    printf("-- 2. hemisphere of about %d panels, ka = 1, deep water: compressed; dense from its plan\n", n2);
    gf_mesh *m = hemisphere(n2);
    if (!m)
        return;
    const double omega = sqrt(9.81);
    double dp = dense_plan(m, &omega, INFINITY);
    printf("  dense LU plan (with the Rankine cache): %.2f GiB for %d panels\n", dp / GIB, m->npanel);
    gf_bem_result *c = run(m, GF_LINEAR_COMPRESSED, &omega, INFINITY);
    if (c) {
        report("compressed", c);
        printf("    peak RSS / dense plan %.3f (target < 0.3); A33 %.6e, B33 %.6e\n", gf_memory_peak() / dp,
               c->hydro->added_mass[14], c->hydro->damping[14]);
    }
    gf_bem_result_free(&c);
    gf_mesh_free(&m);
}

static void part3(double size)
{
    double s = size > 0 ? size : 0.25;
    printf("-- 3. the whole tug with blades at %.2f m, h = 16 m, T = 6 s, compressed%s\n", s,
           size > 0 ? "" : " (plan only)");
    gf_tug_geometry g;
    gf_mesh *m = NULL;
    gf_error err = {0};
    if (gf_tug_geometry_default(&g, &err) || gf_tug_mesh(&g, s, &m, &err)) {
        printf("  tug mesh failed: %s\n", err.message);
        return;
    }
    const double omega = 2 * M_PI / 6.0;
    gf_bem_options o;
    options(&o, GF_LINEAR_COMPRESSED, &omega, 16.0);
    o.memory_limit = (size_t)1 << 50;
    printf("  %d wetted panels; compressed plan (before the lid is generated: scaled) %.2f GiB; dense plan %.2f GiB\n",
           m->npanel - count_lid(m), gf_bem_memory_plan(m, &o, 0) / GIB, dense_plan(m, &omega, 16.0) / GIB);
    if (size > 0) {
        gf_bem_result *c = run(m, GF_LINEAR_COMPRESSED, &omega, 16.0);
        if (c)
            report("compressed", c);
        gf_bem_result_free(&c);
    }
    gf_mesh_free(&m);
}

static void part4(int n4, int run4)
{
    printf("-- 4. hemisphere of about %d panels, no lid, ka = 1, deep water: compressed%s\n", n4,
           run4 ? "" : " (plan only)");
    gf_mesh *m = hemisphere_lid(n4, 0);
    if (!m)
        return;
    const double omega = sqrt(9.81);
    gf_bem_options o;
    options(&o, GF_LINEAR_COMPRESSED, &omega, INFINITY);
    o.lid = GF_BEM_LID_NONE;
    o.memory_limit = (size_t)1 << 50;
    size_t bytes = 0;
    gf_hmatrix_stats st = {0};
    gf_error err = {0};
    if (gf_bem_compressed_plan(m->npanel, m->npanel, (const double(*)[3])m->centroid, 7, &o, 2, &bytes, &st, &err))
        printf("  plan failed: %s\n", err.message);
    printf("  %d panels: compressed plan %.2f GiB: near %d blocks %.2f GiB (%.0f entries a row), far %d blocks %.2f GiB at "
           "the planned rank %d; dense plan %.2f GiB; available %.2f GiB\n",
           m->npanel, gf_bem_memory_plan(m, &o, 0) / GIB, st.nnear, st.near_bytes / GIB,
           (double)st.near_entries / m->npanel, st.nfar, st.far_bytes / GIB, o.compressed.plan_rank,
           dense_plan(m, &omega, INFINITY) / GIB, gf_memory_available() / GIB);
    if (run4) {
        gf_bem_result *c = run_lid(m, GF_LINEAR_COMPRESSED, &omega, INFINITY, GF_BEM_LID_NONE);
        if (c)
            report("compressed", c);
        gf_bem_result_free(&c);
    }
    gf_mesh_free(&m);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0); /* line by line into a log */
    int n1 = argc > 1 ? atoi(argv[1]) : 3000, n2 = argc > 2 ? atoi(argv[2]) : 12000;
    double tug = argc > 3 ? atof(argv[3]) : 0;
    int n4 = argc > 4 ? atoi(argv[4]) : 100000, run4 = argc > 5 ? atoi(argv[5]) : 0;
    if (n1 > 0)
        part1(n1);
    if (n2 > 0)
        part2(n2);
    if (tug >= 0)
        part3(tug);
    if (n4 > 0)
        part4(n4, run4);
    return 0;
}
