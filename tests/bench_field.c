/* The cost of `gyroflume field` (solver/bem/field.h) per point and per frequency on the default
 * tug (cases/tug.cfg, 16 m depth), and the agreement of its two evaluations:
 *   - the sum over every panel (opt.expansion = 0) and
 *   - the default: the cylindrical multipole expansion (solver/bem/field_expansion.h) at the points
 *     beyond r_e = 1.25 R_b of the hull's centre, the panel sum inside.
 * One frequency (default T = 4 s, the case's peak period), beam seas (one heading: 7 right-hand
 * sides), the z = 0 grid of the default flume (x = -100 .. 100, y = -50 .. 50 at 1 m: 201 x 101).
 * Prints the Green function's and the expansion's set-up per frequency, the CPU s per point of
 * each path with and without the velocity (on a sample of points inside and outside r_e), the
 * largest difference of the two on that sample (pressure and velocity, relative to the largest
 * value of each right-hand side on the sample), the measured time of the whole grid with the
 * velocity and the projected time of the grid per frequency on 2 cores (CPU / 2) for both paths,
 * against the target of 60 s for the whole table (docs/FIELDS.md, Cost). CPU time is process CPU
 * time (all threads).
 * Usage: bench_field [--size S] [--period T] [--no-full]   (default: 2 m panels, T = 4 s) */
#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/clock.h"
#include "solver/bem/bem.h"
#include "solver/bem/field.h"
#include "tests/support/tug_bench.h"

#define NX 201
#define NY 101
#define NSAMPLE 120 /* sample points in each zone */

typedef struct timing {
    double cpu, wall;
} timing;

/* Pressure and (with_u) velocity of every right-hand side at n points: p[7 n], u[21 n]. */
static int run(const gf_field *f, long n, const double (*x)[3], const unsigned char *cls, int with_u,
               double complex *p, double complex *u, timing *t)
{
    gf_error err = {0};
    gf_field_values v = {.radiation_pressure = p, .diffraction_pressure = p + 6 * (size_t)n};
    if (with_u) {
        v.radiation_velocity = u;
        v.diffraction_velocity = u + 18 * (size_t)n;
    }
    double c0 = gf_cpu_time(), w0 = gf_wall_time();
    int rc = gf_field_frequency(f, 0, n, x, cls, &v, &err);
    t->cpu = gf_cpu_time() - c0;
    t->wall = gf_wall_time() - w0;
    if (rc)
        fprintf(stderr, "bench_field: %s\n", err.message);
    return rc;
}

/* Largest |a - b| over the largest |b| of each of the 7 right-hand sides, m values per point. */
static double difference(long n, int m, const double complex *a, const double complex *b)
{
    double worst = 0;
    for (int r = 0; r < 7; r++) {
        double s = 0, e = 0;
        for (size_t i = (size_t)r * n * m; i < (size_t)(r + 1) * n * m; i++) {
            s = fmax(s, cabs(b[i]));
            e = fmax(e, cabs(a[i] - b[i]));
        }
        if (s > 0)
            worst = fmax(worst, e / s);
    }
    return worst;
}

int main(int argc, char **argv)
{
    double size = 2, period = 4;
    int full = 1;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--size") && a + 1 < argc)
            size = atof(argv[++a]);
        else if (!strcmp(argv[a], "--period") && a + 1 < argc)
            period = atof(argv[++a]);
        else if (!strcmp(argv[a], "--no-full"))
            full = 0;
        else {
            fprintf(stderr, "usage: bench_field [--size S] [--period T] [--no-full]\n");
            return 2;
        }
    }
    gf_tug_bench tb;
    if (gf_tug_bench_setup("bench_field", size, NULL, 0, &tb))
        return 1;
    gf_bem_options o;
    gf_tug_bench_options(&tb, "default", &o);
    double omega = 2 * M_PI / period, heading = 90;
    o.nfreq = 1;
    o.omega = &omega;
    o.nheading = 1;
    o.heading = &heading;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    double c0 = gf_cpu_time();
    if (gf_bem_solve(tb.m, &o, &r, &err)) {
        fprintf(stderr, "bench_field: %s\n", err.message);
        return 1;
    }
    printf("bench_field: tug, %g m panels (%d panels), T = %g s, beam seas, depth %g m: BEM %.1f CPU s\n", size,
           r->mesh->npanel, period, o.depth, gf_cpu_time() - c0);
    gf_field_input in = {.mesh = r->mesh,
                         .hydro = r->hydro,
                         .radiation_potential = r->radiation_potential,
                         .diffraction_potential = r->diffraction_potential};
    /* the timings on one thread (process CPU time is then the work, without the waiting of idle
     * threads on a loaded machine); the whole grid at the end on OMP_NUM_THREADS */
    gf_field_options fo;
    gf_field_options_init(&fo);
    fo.threads = 1;
    gf_field *fast = NULL, *direct = NULL, *fast_mt = NULL;
    if (gf_field_alloc(&in, &fo, &fast, &err)) {
        fprintf(stderr, "bench_field: %s\n", err.message);
        return 1;
    }
    fo.threads = 0;
    if (gf_field_alloc(&in, &fo, &fast_mt, &err)) {
        fprintf(stderr, "bench_field: %s\n", err.message);
        return 1;
    }
    fo.threads = 1;
    fo.expansion = 0;
    if (gf_field_alloc(&in, &fo, &direct, &err)) {
        fprintf(stderr, "bench_field: %s\n", err.message);
        return 1;
    }
    double cen[2], re;
    gf_field_expansion_region(fast, cen, &re);

    /* the grid, its classes, and the zones */
    long ng = (long)NX * NY;
    double(*x)[3] = malloc((size_t)ng * sizeof *x);
    unsigned char *cls = malloc((size_t)ng);
    for (long i = 0; i < ng; i++) {
        x[i][0] = -100 + (double)(i % NX);
        x[i][1] = -50 + (double)(i / NX);
        x[i][2] = 0;
    }
    c0 = gf_cpu_time();
    if (gf_field_classify(fast, ng, (const double(*)[3])x, cls, &err)) {
        fprintf(stderr, "bench_field: %s\n", err.message);
        return 1;
    }
    double t_class = gf_cpu_time() - c0;
    long nwater = 0, nnear = 0;
    for (long i = 0; i < ng; i++)
        if (cls[i] == GF_FIELD_WATER) {
            nwater++;
            nnear += hypot(x[i][0] - cen[0], x[i][1] - cen[1]) < re;
        }
    long nfar = nwater - nnear;
    printf("  grid %d x %d at 1 m: %ld points in the water, %ld inside r_e = %.2f m of (%.2f, %.2f), %ld beyond; "
           "classes %.2f CPU s\n",
           NX, NY, nwater, nnear, re, cen[0], cen[1], nfar, t_class);

    /* sample: every k-th water point of each zone, NSAMPLE of each */
    long ns = 0;
    double(*xs)[3] = malloc(2 * NSAMPLE * sizeof *xs);
    unsigned char *cs = malloc(2 * NSAMPLE);
    for (int zone = 0; zone < 2; zone++) {
        long nz = zone ? nfar : nnear, step = nz / NSAMPLE > 1 ? nz / NSAMPLE : 1, seen = 0, got = 0;
        for (long i = 0; i < ng && got < NSAMPLE; i++) {
            if (cls[i] != GF_FIELD_WATER || (hypot(x[i][0] - cen[0], x[i][1] - cen[1]) >= re) != zone)
                continue;
            if (seen++ % step == 0) {
                memcpy(xs[ns], x[i], sizeof xs[ns]);
                cs[ns++] = GF_FIELD_WATER;
                got++;
            }
        }
    }
    long nsn = 0;
    for (long i = 0; i < ns; i++)
        nsn += hypot(xs[i][0] - cen[0], xs[i][1] - cen[1]) < re;
    long nsf = ns - nsn;
    size_t nv = 7 * (size_t)ns;
    double complex *p[2], *u[2];
    for (int j = 0; j < 2; j++) {
        p[j] = malloc(nv * sizeof *p[j]);
        u[j] = malloc(3 * nv * sizeof *u[j]);
    }
    /* set-up per frequency: one far point by each path (the least of two runs) */
    double one[1][3] = {{cen[0] + re + 5, cen[1], 0}};
    unsigned char c1 = GF_FIELD_WATER;
    timing t;
    double setup_green = INFINITY, setup_exp = INFINITY;
    for (int k = 0; k < 2; k++) {
        if (run(direct, 1, (const double(*)[3])one, &c1, 0, p[0], u[0], &t))
            return 1;
        setup_green = fmin(setup_green, t.cpu);
        if (run(fast, 1, (const double(*)[3])one, &c1, 0, p[1], u[1], &t))
            return 1;
        setup_exp = fmin(setup_exp, t.cpu);
    }
    printf("  set-up per frequency (CPU s): Green function %.2f, and the expansion's coefficients %.2f\n", setup_green,
           setup_exp - setup_green);
    /* per point: the panel sum on the sample's near and far halves; the expansion on every grid
     * point beyond r_e; with and without the velocity */
    double per[2][2][2]; /* [path: direct, fast][zone: near, far][velocity] */
    long nf = 0;
    double(*xf)[3] = malloc((size_t)(nfar > 0 ? nfar : 1) * sizeof *xf);
    unsigned char *cf = malloc((size_t)(nfar > 0 ? nfar : 1));
    double complex *pf = malloc(7 * (size_t)(nfar > 0 ? nfar : 1) * sizeof *pf);
    double complex *uf = malloc(21 * (size_t)(nfar > 0 ? nfar : 1) * sizeof *uf);
    for (long i = 0; i < ng; i++)
        if (cls[i] == GF_FIELD_WATER && hypot(x[i][0] - cen[0], x[i][1] - cen[1]) >= re) {
            memcpy(xf[nf], x[i], sizeof xf[nf]);
            cf[nf++] = GF_FIELD_WATER;
        }
    for (int vel = 0; vel < 2; vel++) {
        for (int zone = 0; zone < 2; zone++) {
            long off = zone ? nsn : 0, cnt = zone ? nsf : nsn;
            per[0][zone][vel] = 0;
            if (cnt == 0)
                continue;
            if (run(direct, cnt, (const double(*)[3])(xs + off), cs + off, vel, p[0], u[0], &t))
                return 1;
            per[0][zone][vel] = (t.cpu - setup_green) / cnt;
        }
        per[1][0][vel] = per[0][0][vel]; /* inside r_e the default is the panel sum */
        per[1][1][vel] = 0;
        if (nf > 0) {
            if (run(fast, nf, (const double(*)[3])xf, cf, vel, pf, uf, &t))
                return 1;
            per[1][1][vel] = (t.cpu - setup_exp) / nf;
        }
    }
    free(xf);
    free(cf);
    free(pf);
    free(uf);
    for (int vel = 0; vel < 2; vel++)
        printf("  CPU s per point %s the velocity: panel sum %.4f (inside r_e) %.4f (beyond); expansion beyond "
               "r_e %.2e (%.0fx)\n",
               vel ? "with" : "without", per[0][0][vel], per[0][1][vel], per[1][1][vel],
               per[1][1][vel] > 0 ? per[0][1][vel] / per[1][1][vel] : 0);
    /* agreement on the whole sample, with the velocity */
    if (run(direct, ns, (const double(*)[3])xs, cs, 1, p[0], u[0], &t) ||
        run(fast, ns, (const double(*)[3])xs, cs, 1, p[1], u[1], &t))
        return 1;
    double dlo = INFINITY, dhi = 0;
    for (long i = 0; i < ns; i++) {
        double d = hypot(xs[i][0] - cen[0], xs[i][1] - cen[1]);
        dlo = fmin(dlo, d);
        dhi = fmax(dhi, d);
    }
    printf("  expansion against the panel sum on %ld points (%ld inside r_e, %ld beyond, %.1f .. %.0f m from the "
           "centre): pressure %.2e, velocity %.2e of the largest value\n",
           ns, nsn, nsf, dlo, dhi, difference(ns, 1, p[1], p[0]), difference(ns, 3, u[1], u[0]));
    for (int vel = 0; vel < 2; vel++) {
        double cd = setup_green + nnear * per[0][0][vel] + nfar * per[0][1][vel];
        double cf = setup_exp + nnear * per[1][0][vel] + nfar * per[1][1][vel];
        printf("  projected grid %s the velocity, per frequency: panel sum %.0f CPU s (%.0f s on 2 cores), "
               "expansion %.0f CPU s (%.1f s on 2 cores); target 60 s: ratio %.2f\n",
               vel ? "with" : "without", cd, cd / 2, cf, cf / 2, cf / 2 / 60);
    }
    if (full) {
        double complex *pg = malloc(7 * (size_t)ng * sizeof *pg), *ug = malloc(21 * (size_t)ng * sizeof *ug);
        if (!pg || !ug || run(fast_mt, ng, (const double(*)[3])x, cls, 1, pg, ug, &t))
            return 1;
        printf("  measured grid with the velocity (expansion): %.1f CPU s, %.1f s wall on %d threads\n", t.cpu, t.wall,
               omp_get_max_threads());
        free(pg);
        free(ug);
    }
    for (int j = 0; j < 2; j++) {
        free(p[j]);
        free(u[j]);
    }
    free(xs);
    free(cs);
    free(x);
    free(cls);
    gf_field_free(&fast);
    gf_field_free(&direct);
    gf_field_free(&fast_mt);
    gf_bem_result_free(&r);
    gf_tug_bench_free(&tb);
    return 0;
}
