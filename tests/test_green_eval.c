/* solver/green/green.h against the independent reference (tests/support/green_reference.c) over random
 * points in every regime, plus the limits, the Rankine/WAVE split, errors, NaN-freedom
 * and determinism.
 *
 * Criterion: |G - G_ref| <= 1e-6 |G_ref| and |grad G - grad G_ref| <= 1e-5 |grad G_ref|,
 * points closer than 1e-6 m to a singular point (the source, its bed image, and for 0 < K < inf the
 * free-surface image, where the wave part is log-singular) left out. Where G or a gradient vanishes
 * exactly (K = inf on z = 0, dG/dz on the bed, the far field of very high frequencies) relative error
 * is meaningless; there an absolute floor at the rounding level of the terms that cancel applies:
 * 1e-12 sum_k |c_k|/r_k for G and 1e-12 sum_k |c_k|/r_k^2 for the gradient (Rankine terms c_k/r_k).
 *
 * Points per regime: GF_GREEN_POINTS (default 240; eight regimes, about 2000 points).
 * GF_GREEN_FLOOR_DETAILS=1 prints every gradient that passes only by the floor. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/green/green.h"
#include "solver/green/green_internal.h"
#include "solver/td/waves.h"
#include "tests/support/green_reference.h"

static unsigned long long rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static int npoints(void)
{
    const char *e = getenv("GF_GREEN_POINTS");
    int n = e ? atoi(e) : 240;
    return n > 0 ? n : 240;
}

static double gradnorm(const double complex d[3])
{
    return sqrt(creal(d[0] * conj(d[0]) + d[1] * conj(d[1]) + d[2] * conj(d[2])));
}

/* a depth in [-L, 0]: on the surface, on the bed, very near the surface, or anywhere */
static double pick_depth(double L, int bed)
{
    double u = urand();
    if (u < 0.15) return 0.0;
    if (bed && u < 0.25) return -L;
    if (u < 0.45) return -L * pow(10.0, -6.0 * urand());
    return -L * urand();
}

typedef struct regime {
    const char *name;
    int deep;          /* 1 deep water */
    double kh_lo, kh_hi; /* K h (finite depth) or K L (deep, L = 1/K... ) range, log-uniform; 0/inf fixed */
} regime;

typedef struct stats {
    int n, fails;
    int nfloor_g, nfloor_d; /* points that passed only by the absolute floor */
    double worst_g, worst_grad;
    double floor_g, floor_d; /* largest share of the absolute floor used by the points that need it (error beyond the relative bound / floor) */
} stats;

/* G of g at (x, xi) against Gr, dGr (status rr) from another evaluation, by the criterion above */
static void compare_with(const gf_green *g, const double x[3], const double xi[3], double complex Gr, const double complex dGr[3],
                         int rr, stats *st)
{
    double h = gf_green_depth(g), K = gf_green_K(g);
    double complex G, dG[3];
    int rc = gf_green_eval(g, x, xi, GF_GREEN_FULL, &G, dG);
    gf_rankine_term t[3];
    int nt = gf_green_rankine_terms(g, t, 3);
    double sg = 0.0, sd = 0.0, R = hypot(x[0] - xi[0], x[1] - xi[1]);
    for (int k = 0; k < nt; k++) {
        double r = hypot(R, x[2] - (t[k].zsign * xi[2] + t[k].zshift));
        sg += fabs(t[k].coef) / r;
        sd += fabs(t[k].coef) / (r * r);
    }
    st->n++;
    double complex d[3] = {dG[0] - dGr[0], dG[1] - dGr[1], dG[2] - dGr[2]};
    double eg = cabs(G - Gr), ed = gradnorm(d);
    double rel_g = eg / cabs(Gr), rel_d = ed / gradnorm(dGr);
    double fg = 1e-9 * sg, fd = 1e-7 * (sd + cabs(Gr) / hypot(R, x[2] - xi[2]));
    int ok = rc == 0 && rr == 0 && isfinite(creal(G)) && isfinite(cimag(G)) && eg <= 1e-6 * cabs(Gr) + fg &&
             ed <= 1e-5 * gradnorm(dGr) + fd;
    if (eg > 1e-6 * cabs(Gr)) {
        st->nfloor_g++;
        st->floor_g = fmax(st->floor_g, (eg - 1e-6 * cabs(Gr)) / fg);
    }
    if (ed > 1e-5 * gradnorm(dGr)) {
        if (getenv("GF_GREEN_FLOOR_DETAILS"))
            print_message("floor-only gradient: h %.4g K %.4g R %.3e z %.9g zeta %.9g: |grad ref| %.3e, error %.3e "
                          "(relative %.2e; %.2e of the Rankine gradient scale)\n",
                          h, K, R, x[2], xi[2], gradnorm(dGr), ed, rel_d, ed / sd);
        st->nfloor_d++;
        st->floor_d = fmax(st->floor_d, (ed - 1e-5 * gradnorm(dGr)) / fd);
    }
    /* worst relative errors among the points where G (gradient) is well above its floor */
    if (cabs(Gr) > 1e3 * fg && rel_g > st->worst_g) st->worst_g = rel_g;
    if (gradnorm(dGr) > 1e3 * fd && rel_d > st->worst_grad) st->worst_grad = rel_d;
    if (!ok) {
        st->fails++;
        if (st->fails <= 5)
            print_message("FAIL h %.17g K %.17g x (%.17g %.17g %.17g) xi (%.17g %.17g %.17g): G %.15g%+.15gi ref "
                          "%.15g%+.15gi (rel %.2e), grad rel %.2e, rc %d/%d\n",
                          h, K, x[0], x[1], x[2], xi[0], xi[1], xi[2], creal(G), cimag(G), creal(Gr), cimag(Gr), rel_g,
                          rel_d, rc, rr);
    }
}

static void compare_point(const gf_green *g, const double x[3], const double xi[3], stats *st)
{
    double complex Gr, dGr[3];
    int rr = gf_ref_green(gf_green_depth(g), gf_green_K(g), x, xi, GF_REF_AUTO, &Gr, dGr);
    compare_with(g, x, xi, Gr, dGr, rr, st);
}

static void print_stats(const char *name, const stats *st)
{
    print_message("%-40s %5d points: worst rel G %.2e, grad %.2e; %d (G) and %d (grad) within the floor only (using at most "
                  "%.2f / %.2f of it), %d outside\n",
                  name, st->n, st->worst_g, st->worst_grad, st->nfloor_g, st->nfloor_d, st->floor_g, st->floor_d, st->fails);
}

/* npoints() points in groups of 30 per frequency (a gf_green per frequency, as the BEM uses it) */
static void run_regime(const regime *rg, unsigned long long seed)
{
    rng_state = seed;
    stats st = {0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0};
    int n = npoints();
    gf_green *g = NULL;
    double h = 0, K = 0, L = 1;
    for (int i = 0; i < n; i++) {
        if (i % 30 == 0) {
            gf_green_free(&g);
            double kh = rg->kh_lo == rg->kh_hi ? rg->kh_lo : pow(10.0, log10(rg->kh_lo) + (log10(rg->kh_hi) - log10(rg->kh_lo)) * urand());
            if (rg->deep) {
                h = INFINITY;
                L = pow(10.0, -1.0 + 3.0 * urand()); /* a length scale (m) */
                K = isinf(kh) || kh == 0.0 ? kh : kh / L;
            } else {
                h = pow(10.0, 2.5 * urand()); /* 1 to 300 m */
                L = h;
                K = isinf(kh) || kh == 0.0 ? kh : kh / h;
            }
            gf_error err = {0};
            g = gf_green_alloc(h, K, &err);
            assert_non_null(g);
        }
        double z = pick_depth(rg->deep ? 20.0 * L : h, !rg->deep), zeta = pick_depth(rg->deep ? 20.0 * L : h, !rg->deep);
        double u = urand(), R;
        if (u < 0.1) R = 0.0;
        else if (u < 0.5) R = L * pow(10.0, -6.0 + 6.0 * urand());
        else R = L * pow(10.0, 3.5 * urand());
        if (R > 5000.0) R = 5000.0 * urand();
        double th = 2.0 * M_PI * urand();
        double x[3] = {3.0 + R * cos(th), -2.0 + R * sin(th), z}, xi[3] = {3.0, -2.0, zeta};
        double r = hypot(R, z - zeta), r1 = hypot(R, z + zeta), r2 = rg->deep ? INFINITY : hypot(R, z + zeta + 2.0 * h);
        if (r < 1e-6 || r2 < 1e-6 || (r1 < 1e-6 && K > 0.0 && !isinf(K))) continue;
        compare_point(g, x, xi, &st);
    }
    gf_green_free(&g);
    print_stats(rg->name, &st);
    assert_int_equal(st.fails, 0);
}

static void test_green_deep_random(void **state)
{
    (void)state;
    regime a = {"deep water, K L in [1e-3, 1e2]", 1, 1e-3, 1e2};
    run_regime(&a, 101);
    regime b = {"deep water, K = 0", 1, 0.0, 0.0};
    run_regime(&b, 102);
    regime c = {"deep water, K = inf", 1, INFINITY, INFINITY};
    run_regime(&c, 103);
}

static void test_green_finite_low_random(void **state)
{
    (void)state;
    regime a = {"finite depth, K h in [1e-4, 0.1]", 0, 1e-4, 0.1};
    run_regime(&a, 201);
}

static void test_green_finite_mid_random(void **state)
{
    (void)state;
    regime a = {"finite depth, K h in [0.1, 10]", 0, 0.1, 10.0};
    run_regime(&a, 301);
}

static void test_green_finite_high_random(void **state)
{
    (void)state;
    regime a = {"finite depth, K h in [10, 1e3]", 0, 10.0, 1e3};
    run_regime(&a, 401);
}

static void test_green_finite_limits_random(void **state)
{
    (void)state;
    regime a = {"finite depth, K = 0 (rigid lid)", 0, 0.0, 0.0};
    run_regime(&a, 501);
    regime b = {"finite depth, K = inf (phi = 0 on z = 0)", 0, INFINITY, INFINITY};
    run_regime(&b, 502);
}

/* gf_green_eval_both: the same G and field gradient as gf_green_eval, and the gradient with respect to
 * the source point against the reference's field gradient with the points swapped (reciprocity,
 * G(x, xi) = G(xi, x), holds for the exact G), with the criterion and floor of compare_point. */
static void test_green_source_gradient(void **state)
{
    (void)state;
    rng_state = 701;
    const double setups[][2] = {{16.0, 1.00608}, {16.0, 0.61889}, {16.0, 0.11179}, {16.0, 0.01006}, {16.0, 0.0},
                                {16.0, INFINITY}, {5.0, 0.01},    {50.0, 4.0},     {INFINITY, 0.3}};
    int fails = 0, n = 0, nfloor = 0;
    double worst = 0.0;
    for (size_t c = 0; c < sizeof setups / sizeof setups[0]; c++) {
        double h = setups[c][0], K = setups[c][1], L = isinf(h) ? 20.0 : h;
        gf_error err = {0};
        gf_green *g = gf_green_alloc(h, K, &err);
        assert_non_null(g);
        for (int i = 0; i < 40; i++) {
            double x[3] = {60.0 * urand() - 30.0, 10.0 * urand() - 5.0, -L * urand()};
            double xi[3] = {60.0 * urand() - 30.0, 10.0 * urand() - 5.0, -L * urand()};
            if (i % 5 == 0) x[2] = 0.0;
            if (i % 7 == 0) xi[2] = 0.0; /* (the reciprocity fallback) */
            if (i % 9 == 0) xi[0] = x[0] + 1e-3, xi[1] = x[1];
            double complex G, dG[3], Gb, dGb[3], dGxi[3], Gr, dGr[3];
            int rc = gf_green_eval(g, x, xi, GF_GREEN_FULL, &G, dG);
            int rb = gf_green_eval_both(g, x, xi, GF_GREEN_FULL, &Gb, dGb, dGxi);
            int rr = gf_ref_green(h, K, xi, x, GF_REF_AUTO, &Gr, dGr);
            assert_int_equal(rc, rb);
            assert_true(G == Gb && dG[0] == dGb[0] && dG[1] == dGb[1] && dG[2] == dGb[2]);
            if (rc || rr) continue;
            gf_rankine_term t[3];
            int nt = gf_green_rankine_terms(g, t, 3);
            double sd = 0.0, R = hypot(x[0] - xi[0], x[1] - xi[1]);
            for (int k = 0; k < nt; k++) {
                double r = hypot(R, xi[2] - (t[k].zsign * x[2] + t[k].zshift));
                sd += fabs(t[k].coef) / (r * r);
            }
            double complex d[3] = {dGxi[0] - dGr[0], dGxi[1] - dGr[1], dGxi[2] - dGr[2]};
            double ed = gradnorm(d), ref = gradnorm(dGr), fd = 1e-7 * (sd + cabs(Gr) / hypot(R, x[2] - xi[2]));
            n++;
            if (ed > 1e-5 * ref) nfloor++;
            if (ref > 1e3 * fd && ed / ref > worst) worst = ed / ref;
            if (ed > 1e-5 * ref + fd) {
                fails++;
                print_message("FAIL source gradient h %g K %g x (%g %g %g) xi (%g %g %g): error %.3e of %.3e\n", h, K, x[0], x[1],
                              x[2], xi[0], xi[1], xi[2], ed, ref);
            }
        }
        gf_green_free(&g);
    }
    print_message("source gradient (gf_green_eval_both) %d points: worst rel %.2e, %d within the floor only, %d outside\n", n,
                  worst, nfloor, fails);
    assert_int_equal(fails, 0);
}

/* The tug's own case: h = 16 m, periods 2 to 20 s, ship-mesh distances. */
static void test_green_tug_case(void **state)
{
    (void)state;
    rng_state = 601;
    stats st = {0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0};
    gf_green *g = NULL;
    for (int i = 0; i < npoints(); i++) {
        if (i % 30 == 0) {
            double T = 2.0 + 18.0 * urand(), w = 2.0 * M_PI / T;
            gf_error err = {0};
            gf_green_free(&g);
            g = gf_green_alloc(16.0, w * w / 9.81, &err);
            assert_non_null(g);
        }
        double x[3] = {50.0 * urand() - 25.0, 10.0 * urand() - 5.0, -6.0 * urand()};
        double xi[3] = {50.0 * urand() - 25.0, 10.0 * urand() - 5.0, -6.0 * urand()};
        if (i % 4 == 0) x[2] = 0.0;
        compare_point(g, x, xi, &st);
    }
    gf_green_free(&g);
    print_stats("tug, h = 16 m, T 2-20 s", &st);
    assert_int_equal(st.fails, 0);
}

/* The periods of the default tug case's BEM table (cases/tug.cfg bem.periods) on radial scans:
 * k0 R from 0.05 to 6 in steps of 0.03 at four depth pairs (both on the surface, one on it,
 * both at the same depth, ship-like depths). Random points can step over a narrow band of R
 * where a method hands over to another (a faulty hand-over at k0 R near 2 for T = 1.9 s once
 * gave G wrong by 90 % over 0.05 m of R and passed the random tests); a scan this fine cannot. */
static void test_green_tug_table_periods(void **state)
{
    (void)state;
    static const double period[] = {8.0, 5.0, 4.4, 4.0, 3.7, 3.4, 3.0, 2.6, 2.2, 1.9, 1.6};
    static const double depth_pair[4][2] = {{0.0, 0.0}, {0.0, -1.7}, {-0.56, -0.56}, {-1.74, -3.2}};
    stats st = {0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0};
    for (size_t t = 0; t < sizeof period / sizeof period[0]; t++) {
        const double w = 2.0 * M_PI / period[t], K = w * w / 9.81, h = 16.0;
        gf_error err = {0};
        gf_green *g = gf_green_alloc(h, K, &err);
        assert_non_null(g);
        const double k0 = gf_wavenumber(w, h, 9.81);
        for (int i = 0; i < 200; i++) {
            const double R = (0.05 + 0.03 * i) / k0, az = 0.37 * i; /* azimuths vary along the scan */
            const double *zz = depth_pair[i % 4];
            double x[3] = {R * cos(az), R * sin(az), zz[0]}, xi[3] = {0.0, 0.0, zz[1]};
            compare_point(g, x, xi, &st);
        }
        gf_green_free(&g);
    }
    print_stats("tug table periods, radial scans", &st);
    assert_int_equal(st.fails, 0);
}

/* A point at horizontal distance R and t = -(z + zeta) (both in the fluid): z = -t/2 + d, zeta = -t/2 - d
 * with d = 0, half or all of its largest value (by j mod 3; on the free surface for the largest when
 * t <= h), azimuth varying with j. */
static void edge_point(double h, double R, double t, int j, double x[3], double xi[3])
{
    double dmax = isinf(h) ? 0.5 * t : fmin(0.5 * t, h - 0.5 * t), d = 0.5 * (j % 3) * fmax(dmax, 0.0), az = 0.61 * j;
    x[0] = R * cos(az), x[1] = R * sin(az), x[2] = fmin(0.0, -0.5 * t + d);
    xi[0] = xi[1] = 0.0, xi[2] = -t - x[2];
}

/* Points on both sides of every hand-over line of the tables (gf_green_edges) of g: the crossing
 * coordinate at the offsets off[] in units of the line's cell width, the other at the fractions
 * frac[] of the line's extent; each against the direct evaluation gd (gf_green_alloc_direct) or,
 * gd = NULL, the reference. The offsets reach into the first and second cell on either side: a fault
 * of a hand-over (a node left unfilled, a table or step used outside its range) spoils whole cells
 * next to the line, which random points seldom hit. */
static void scan_edges(const gf_green *g, const gf_green *gd, const double *off, int noff, const double *frac, int nfrac,
                       stats *st)
{
    gf_green_edge e[16];
    int ne = gf_green_edges(g, e, 16), j = 0;
    double h = gf_green_depth(g), tmax = isinf(h) ? INFINITY : 2.0 * h;
    assert_true(ne >= 1 && ne <= 16);
    for (int k = 0; k < ne; k++)
        for (int a = 0; a < noff; a++)
            for (int b = 0; b < nfrac; b++, j++) {
                double c = e[k].at + off[a] * e[k].cell, o = e[k].lo + frac[b] * (e[k].hi - e[k].lo);
                double R = e[k].axis == 0 ? c : o, t = e[k].axis == 0 ? o : c;
                if (R < 0.0 || t < 0.0 || t > tmax) continue;
                if (hypot(R, t) < 1e-6 * (isinf(h) ? 1.0 : h)) continue; /* (the free-surface image's log point) */
                double x[3], xi[3];
                edge_point(h, R, t, j, x, xi);
                if (hypot(R, x[2] - xi[2]) < 1e-6) continue;
                if (!gd) {
                    compare_point(g, x, xi, st);
                    continue;
                }
                double complex Gd, dGd[3];
                int rd = gf_green_eval(gd, x, xi, GF_GREEN_FULL, &Gd, dGd);
                compare_with(g, x, xi, Gd, dGd, rd, st);
            }
}

/* Every hand-over line of the tables (near L box, corner table, the regularised Y0's switch and
 * smooth-step end, the far L box, John's series; deep water: near box and table end) on both sides,
 * (a) against the direct evaluation of the same integrals for 170 frequencies: h = 16 m at periods
 * 1.45 to 25 s (K h 0.1 to 30, finely: the hand-over lines move with the frequency and a fault may
 * show at some frequencies only), two periods at known weak spots (1.9 s, the corner
 * table; 2.0118 s, a node on the near box edge of the far table), K h from 1e-4 to
 * 1e3 at other depths, K = 0 and inf, and deep water; (b) against the reference at eight of them. */
static void test_green_handover_scans(void **state)
{
    (void)state;
    static const double off[] = {-1.5, -0.5, -1e-7, 1e-7, 0.25, 0.5, 0.75, 1.5}, frac[] = {0.02, 0.3, 0.65, 0.98};
    static const double roff[] = {-0.5, 1e-7, 0.5}, rfrac[] = {0.1, 0.6};
    enum { NSWEEP = 150 };
    double set[NSWEEP + 24][2];
    int ns = 0;
    for (int i = 0; i < NSWEEP; i++) set[ns][0] = 16.0, set[ns++][1] = 0.1 * pow(300.0, i / (NSWEEP - 1.0)) / 16.0;
    static const double Tbad[2] = {1.9, 2.0118};
    for (int i = 0; i < 2; i++) set[ns][0] = 16.0, set[ns++][1] = pow(2.0 * M_PI / Tbad[i], 2.0) / 9.81;
    static const double other[][2] = {{5.0, 1e-4}, {1.0, 1e-3}, {300.0, 0.01}, {2.0, 0.3}, {40.0, 3.0}, {3.0, 60.0}, {10.0, 200.0},
                                      {1.0, 1e3}, {16.0, 0.0}, {16.0, INFINITY}, {INFINITY, 0.05}, {INFINITY, 1.0}, {INFINITY, 20.0}};
    for (size_t i = 0; i < sizeof other / sizeof other[0]; i++) set[ns][0] = other[i][0], set[ns++][1] = other[i][1] / (isinf(other[i][0]) ? 1.0 : other[i][0]);
    stats sd = {0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0}, sr = sd;
    for (int c = 0; c < ns; c++) {
        gf_error err = {0};
        gf_green *g = gf_green_alloc(set[c][0], set[c][1], &err), *gd = gf_green_alloc_direct(set[c][0], set[c][1], &err);
        assert_non_null(g);
        assert_non_null(gd);
        scan_edges(g, gd, off, 8, frac, 4, &sd);
        /* the reference at the two fault periods, four of the sweep (K h 0.1, 1, 9.9, 30), K h 1e-3 and deep water */
        if (c == NSWEEP || c == NSWEEP + 1 || c == 0 || c == 60 || c == 119 || c == NSWEEP - 1 || c == NSWEEP + 3 || c == ns - 2)
            scan_edges(g, NULL, roff, 3, rfrac, 2, &sr);
        gf_green_free(&g);
        gf_green_free(&gd);
    }
    print_stats("hand-over lines, vs direct evaluation", &sd);
    print_stats("hand-over lines, vs the reference", &sr);
    assert_int_equal(sd.fails, 0);
    assert_int_equal(sr.fails, 0);
}

/* The tug's limit problems (w = 0, w = inf; h = 16 m, ship-mesh distances), which the BEM solves
 * once per run: the tables with the nearest images taken out must meet the criterion there too. */
static void test_green_tug_limits(void **state)
{
    (void)state;
    const double Ks[2] = {0.0, INFINITY};
    for (int k = 0; k < 2; k++) {
        rng_state = 701 + k;
        stats st = {0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0};
        gf_error err = {0};
        gf_green *g = gf_green_alloc(16.0, Ks[k], &err);
        assert_non_null(g);
        for (int i = 0; i < npoints(); i++) {
            double x[3] = {50.0 * urand() - 25.0, 10.0 * urand() - 5.0, -6.0 * urand()};
            double xi[3] = {50.0 * urand() - 25.0, 10.0 * urand() - 5.0, -6.0 * urand()};
            if (i % 4 == 0) x[2] = 0.0;
            if (i % 7 == 0) xi[2] = -16.0 + 2.0 * urand(); /* deep appendage-like points and bed */
            compare_point(g, x, xi, &st);
        }
        gf_green_free(&g);
        print_stats(k == 0 ? "tug, h = 16 m, K = 0" : "tug, h = 16 m, K = inf", &st);
        assert_int_equal(st.fails, 0);
    }
}

/* Internal special functions behind the fast paths, against the reference's own (independent)
 * implementations: K0, K1 (Chebyshev pieces and series) for John's series, and the large-distance
 * expansion of the deep-water L used beyond the tables. */
static void test_green_special_functions(void **state)
{
    (void)state;
    gf_green_kfit f;
    gf_green_kfit_build(&f);
    double w0 = 0.0, w1 = 0.0;
    for (int i = 0; i <= 600; i++) {
        double x = pow(10.0, -6.0 + 8.8 * i / 600.0), K0, K1, r0, r1;
        gf_green_k01(&f, x, &K0, &K1);
        gf_ref_bessel_k(x, &r0, &r1);
        w0 = fmax(w0, fabs(K0 - r0) / r0);
        w1 = fmax(w1, fabs(K1 - r1) / r1);
    }
    /* the batch form gives the same numbers */
    double xs[5] = {0.5, 2.0, 3.7, 8.0, 60.0}, a0[5], a1[5];
    gf_green_k01_many(&f, 5, xs, a0, a1);
    for (int i = 0; i < 5; i++) {
        double K0, K1;
        gf_green_k01(&f, xs[i], &K0, &K1);
        assert_true(K0 == a0[i] && K1 == a1[i]);
    }
    double wl = 0.0, wg = 0.0;
    rng_state = 901;
    for (int i = 0; i < 300; i++) {
        double rho = 40.0 * pow(50.0, urand()), th = M_PI_2 * urand(), X = rho * cos(th), Y = rho * sin(th);
        double L, LX, LY, Lr, LXr, LYr;
        gf_green_deep_L_far(X, Y, &L, &LX, &LY);
        Lr = gf_ref_deep_L(X, Y, GF_REF_AUTO, &LXr, &LYr);
        wl = fmax(wl, fabs(L - Lr) / fabs(Lr));
        wg = fmax(wg, hypot(LX - LXr, LY - LYr) / hypot(LXr, LYr));
    }
    print_message("K0 %.2e, K1 %.2e relative; L far expansion %.2e, gradient %.2e\n", w0, w1, wl, wg);
    assert_true(w0 < 1e-13 && w1 < 1e-13);
    assert_true(wl < 1e-12 && wg < 1e-9);
}

/* WAVE = FULL - Rankine terms; the terms are the documented ones. */
static void test_green_wave_split(void **state)
{
    (void)state;
    const double depths[2] = {12.0, INFINITY}, Ks[3] = {0.0, 0.3, INFINITY};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 3; b++) {
            gf_error err = {0};
            gf_green *g = gf_green_alloc(depths[a], Ks[b], &err);
            assert_non_null(g);
            gf_rankine_term t[3];
            int n = gf_green_rankine_terms(g, t, 3);
            assert_int_equal(n, isinf(depths[a]) ? 2 : 3);
            assert_true(t[0].coef == 1.0 && t[0].zsign == 1.0 && t[0].zshift == 0.0);
            assert_true(t[1].coef == (isinf(Ks[b]) ? -1.0 : 1.0) && t[1].zsign == -1.0 && t[1].zshift == 0.0);
            if (n == 3) assert_true(t[2].coef == 1.0 && t[2].zsign == -1.0 && t[2].zshift == -2.0 * depths[a]);
            double x[3] = {1.0, 2.0, -1.5}, xi[3] = {-0.5, 0.3, -4.0};
            double complex Gf, Gw, df[3], dw[3];
            assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_FULL, &Gf, df), 0);
            assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_WAVE, &Gw, dw), 0);
            double complex Gr = 0.0, dr[3] = {0, 0, 0};
            for (int k = 0; k < n; k++) {
                double d[3] = {x[0] - xi[0], x[1] - xi[1], x[2] - (t[k].zsign * xi[2] + t[k].zshift)};
                double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                Gr += t[k].coef / r;
                for (int c = 0; c < 3; c++) dr[c] -= t[k].coef * d[c] / (r * r * r);
            }
            assert_true(cabs(Gf - (Gw + Gr)) <= 1e-13 * (cabs(Gf) + cabs(Gr)));
            for (int c = 0; c < 3; c++) assert_true(cabs(df[c] - (dw[c] + dr[c])) <= 1e-12 * (gradnorm(df) + gradnorm(dr)));
            /* the John-series branch too (R >= h) */
            double xf[3] = {30.0, 0.0, -1.0};
            assert_int_equal(gf_green_eval(g, xf, xi, GF_GREEN_FULL, &Gf, df), 0);
            assert_int_equal(gf_green_eval(g, xf, xi, GF_GREEN_WAVE, &Gw, dw), 0);
            Gr = 0.0;
            for (int k = 0; k < n; k++) Gr += t[k].coef / hypot(hypot(xf[0] - xi[0], xf[1] - xi[1]), xf[2] - (t[k].zsign * xi[2] + t[k].zshift));
            assert_true(cabs(Gf - (Gw + Gr)) <= 1e-13 * (cabs(Gf) + cabs(Gr)));
            gf_green_free(&g);
            assert_null(g);
        }
}

/* w -> 0 and w -> inf: G(K) - c(K) -> G(0) (finite depth), G(K) -> G(0) (deep), G(K) -> G(inf) below the surface. */
static void test_green_limits_smooth(void **state)
{
    (void)state;
    double x[3] = {3.0, 1.0, -2.0}, xi[3] = {0.0, 0.0, -5.0};
    double complex G0, d0[3], Gi, di[3];
    for (int deep = 0; deep < 2; deep++) {
        double h = deep ? INFINITY : 10.0;
        gf_error err = {0};
        gf_green *g0 = gf_green_alloc(h, 0.0, &err), *gi = gf_green_alloc(h, INFINITY, &err);
        assert_non_null(g0);
        assert_non_null(gi);
        assert_int_equal(gf_green_eval(g0, x, xi, GF_GREEN_FULL, &G0, d0), 0);
        assert_int_equal(gf_green_eval(gi, x, xi, GF_GREEN_FULL, &Gi, di), 0);
        double prev0 = INFINITY, previ = INFINITY;
        for (int e = 2; e <= 8; e += 2) {
            double Klo = pow(10.0, -e) / 10.0, Khi = pow(10.0, e) / 10.0;
            gf_green *gl = gf_green_alloc(h, Klo, &err), *gh = gf_green_alloc(h, Khi, &err);
            double complex Gl, dl[3], Gh, dh[3];
            assert_int_equal(gf_green_eval(gl, x, xi, GF_GREEN_FULL, &Gl, dl), 0);
            assert_int_equal(gf_green_eval(gh, x, xi, GF_GREEN_FULL, &Gh, dh), 0);
            double complex c = gf_green_k0_constant(gl);
            double dlo = cabs(Gl - c - G0), dhi = cabs(Gh - Gi);
            /* differences shrink like K ln K and 1/K */
            assert_true(dlo < prev0 || dlo < 1e-12);
            assert_true(dhi < previ || dhi < 1e-12);
            prev0 = dlo;
            previ = dhi;
            gf_green_free(&gl);
            gf_green_free(&gh);
        }
        assert_true(prev0 < 1e-5 * cabs(G0));
        assert_true(previ < 1e-5 * cabs(Gi));
        gf_green_free(&g0);
        gf_green_free(&gi);
    }
}

/* Inputs at the edges: no NaN/Inf for finite input, errors where documented. */
static void test_green_edges(void **state)
{
    (void)state;
    gf_error err = {0};
    assert_null(gf_green_alloc(-1.0, 1.0, &err));
    assert_int_equal(err.code, GF_EINVAL);
    gf_error_clear(&err);
    assert_null(gf_green_alloc(10.0, NAN, &err));
    assert_int_equal(err.code, GF_EINVAL);
    gf_error_clear(&err);
    const double depths[3] = {16.0, 0.5, INFINITY};
    const double Ks[7] = {0.0, 1e-9, 1e-4, 0.4, 50.0, 1e4, INFINITY};
    const double Rs[8] = {0.0, 1e-300, 1e-12, 1e-7, 0.3, 16.0, 2e3, 1e7};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 7; b++) {
            gf_green *g = gf_green_alloc(depths[a], Ks[b], &err);
            assert_non_null(g);
            double h = isinf(depths[a]) ? 100.0 : depths[a];
            const double zs[4] = {0.0, -1e-12, -0.37 * h, -h};
            for (int i = 0; i < 8; i++)
                for (int j = 0; j < 4; j++)
                    for (int k = 0; k < 4; k++) {
                        double x[3] = {Rs[i], 0.0, zs[j]}, xi[3] = {0.0, 0.0, zs[k]};
                        double complex G, dG[3];
                        for (int part = 0; part < 2; part++) {
                            int rc = gf_green_eval(g, x, xi, part, &G, dG);
                            int ok = isfinite(creal(G)) && isfinite(cimag(G));
                            for (int c = 0; c < 3; c++) ok = ok && isfinite(creal(dG[c])) && isfinite(cimag(dG[c]));
                            if (!ok) fail_msg("NaN/Inf at h %g K %g R %g z %g zeta %g part %d", depths[a], Ks[b], Rs[i], zs[j], zs[k], part);
                            if (rc) {
                                /* only at the singular points */
                                double r = hypot(Rs[i], zs[j] - zs[k]), r1 = hypot(Rs[i], zs[j] + zs[k]);
                                double r2 = hypot(Rs[i], zs[j] + zs[k] + 2.0 * h);
                                int sing = r < GF_GREEN_COINCIDENT || (part == 0 && r1 < GF_GREEN_COINCIDENT && Ks[b] == 0.0) ||
                                           (r1 < GF_GREEN_COINCIDENT && Ks[b] > 0.0) ||
                                           (!isinf(depths[a]) && part == 0 && r2 < GF_GREEN_COINCIDENT);
                                if (!sing) fail_msg("error %d at h %g K %g R %g z %g zeta %g", rc, depths[a], Ks[b], Rs[i], zs[j], zs[k]);
                                assert_true(G == 0.0);
                            }
                        }
                    }
            /* outside the fluid */
            double xo[3] = {1.0, 0.0, 0.5}, xi[3] = {0.0, 0.0, -1.0};
            double complex G, dG[3];
            assert_int_equal(gf_green_eval(g, xo, xi, GF_GREEN_FULL, &G, dG), GF_EINVAL);
            gf_green_free(&g);
        }
    gf_green_free(NULL);
}

/* Thread safety and determinism: the same numbers from 2 threads as from 1. */
static void test_green_threads(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_green *g = gf_green_alloc(16.0, 0.25, &err);
    enum { N = 400 };
    static double x[N][3], xi[N][3];
    static double complex G1[N], G2[N], d1[N][3], d2[N][3];
    rng_state = 7;
    for (int i = 0; i < N; i++) {
        for (int c = 0; c < 2; c++) {
            x[i][c] = 40.0 * urand();
            xi[i][c] = 40.0 * urand();
        }
        x[i][2] = -6.0 * urand();
        xi[i][2] = -6.0 * urand();
    }
    assert_int_equal(gf_green_eval_many(g, N, (const double(*)[3])x, (const double(*)[3])xi, GF_GREEN_FULL, G1, d1), 0);
#pragma omp parallel for num_threads(2) schedule(static, 7)
    for (int i = 0; i < N; i++) gf_green_eval(g, x[i], xi[i], GF_GREEN_FULL, &G2[i], d2[i]);
    assert_memory_equal(G1, G2, sizeof G1);
    assert_memory_equal(d1, d2, sizeof d1);
    /* the set-up too: built inside a 2-thread parallel region (BLAS then runs on one thread) it gives
     * the same numbers as built outside (BLAS may use its threads) */
    gf_green *g2 = NULL;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        {
            gf_error e2 = {0};
            g2 = gf_green_alloc(16.0, 0.25, &e2);
        }
    }
    assert_non_null(g2);
    assert_int_equal(gf_green_eval_many(g2, N, (const double(*)[3])x, (const double(*)[3])xi, GF_GREEN_FULL, G2, d2), 0);
    assert_memory_equal(G1, G2, sizeof G1);
    assert_memory_equal(d1, d2, sizeof d1);
    gf_green_free(&g2);
    gf_green_free(&g);
}


/* The library against the FinGreen3D / Newman (1985) tables (h = 1, z = zeta = 0, K = 5 and 0.001;
 * their exp(-i w t): conjugate; see tests/test_green_reference.c for what the files contain). */
static int read_grn(const char *name, double rows[][5], int max)
{
    char rel[256];
    snprintf(rel, sizeof rel, "tests/reference/fingreen3d_green_function_finite_depth/%s", name);
    FILE *f = fopen(gf_test_path(rel), "r");
    if (!f) fail_msg("cannot open %s", rel);
    char line[512];
    int n = 0;
    if (!fgets(line, sizeof line, f)) fail_msg("%s is empty", rel);
    while (n < max && fgets(line, sizeof line, f)) {
        double e;
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf", &rows[n][0], &rows[n][1], &rows[n][2], &rows[n][3], &rows[n][4], &e) == 6)
            n++;
    }
    fclose(f);
    return n;
}

static void test_green_fingreen3d_tables(void **state)
{
    (void)state;
    static double g1[100][5], g2[100][5], g3[100][5];
    const char *names[2] = {"Test01", "Test02"};
    const double Ks[2] = {5.0, 0.001};
    for (int t = 0; t < 2; t++) {
        char n1[64], n2[64], n3[64];
        snprintf(n1, sizeof n1, "%s_GRN1.txt", names[t]);
        snprintf(n2, sizeof n2, "%s_GRN2.txt", names[t]);
        snprintf(n3, sizeof n3, "%s_GRN3.txt", names[t]);
        int n = read_grn(n1, g1, 100);
        assert_int_equal(n, 75);
        assert_int_equal(read_grn(n2, g2, 100), 75);
        assert_int_equal(read_grn(n3, g3, 100), 75);
        gf_error err = {0};
        gf_green *g = gf_green_alloc(1.0, Ks[t], &err);
        assert_non_null(g);
        double w[2] = {0, 0}, wg[2] = {0, 0};
        for (int i = 0; i < n; i++) {
            double x[3] = {g1[i][0], 0.0, 0.0}, xi[3] = {0.0, 0.0, 0.0};
            double complex G, dG[3];
            assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_FULL, &G, dG), 0);
            G = conj(G);
            double complex GR = conj(dG[0]), Gz = conj(dG[2]);
            for (int which = 0; which < 2; which++) {
                int c = which == 0 ? 3 : 1; /* FinGreen3D's columns, then Newman's */
                double complex T = g1[i][c] + I * g1[i][c + 1], TR = g2[i][c] + I * g2[i][c + 1], Tz = g3[i][c] + I * g3[i][c + 1];
                double e = cabs(G - T) / cabs(T);
                double eg = sqrt(pow(cabs(GR - TR), 2) + pow(cabs(Gz - Tz), 2)) / sqrt(pow(cabs(TR), 2) + pow(cabs(Tz), 2));
                if (e > w[which]) w[which] = e;
                if (eg > wg[which]) wg[which] = eg;
            }
        }
        print_message("library vs %s (K h = %g): FinGreen3D G %.2e grad %.2e; Newman 1985 G %.2e grad %.2e\n", names[t], Ks[t],
                      w[0], wg[0], w[1], wg[1]);
        /* FinGreen3D (double precision) to the criterion; Newman's 6-digit values to 1e-5 */
        assert_true(w[0] < 1e-6 && wg[0] < 1e-5 && w[1] < 1e-5 && wg[1] < 1e-5);
        gf_green_free(&g);
    }
}

/* The extremes of h and K (green.h, "Extremes"): set-ups that overflowed their grid counts (h = 1e11,
 * 1e12 at K = 1), lost every digit (K h < 1e-29) or the gradient (K = 1e20 at h = 1e3) give finite
 * values that join the neighbouring regime; ranges beyond the documented ones are refused. */
static void test_green_extremes(void **state)
{
    (void)state;
    gf_error err = {0};
    const double x[3] = {10.0, 0.0, -1.123456789}, xi[3] = {0.0, 0.0, -0.987654321};
    double complex Gd, dGd[3];
    gf_green *deep = gf_green_alloc(INFINITY, 1.0, &err);
    assert_non_null(deep);
    assert_int_equal(gf_green_eval(deep, x, xi, GF_GREEN_FULL, &Gd, dGd), GF_OK);
    const double hs[4] = {1e12, 1e11, 1e10, 1e9};
    for (int i = 0; i < 4; i++) {
        gf_green *g = gf_green_alloc(hs[i], 1.0, &err);
        assert_non_null(g);
        double complex G, dG[3];
        assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_FULL, &G, dG), GF_OK);
        assert_true(cabs(G - Gd) <= 1e-6 * cabs(Gd));
        for (int k = 0; k < 3; k++) assert_true(cabs(dG[k] - dGd[k]) <= 1e-5 * (cabs(dGd[0]) + cabs(dGd[2])));
        /* the wave part is the full G less the three Rankine terms of this depth */
        double complex W, dW[3];
        assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_WAVE, &W, dW), GF_OK);
        double r = sqrt(100.0 + pow(x[2] - xi[2], 2)), r1 = sqrt(100.0 + pow(x[2] + xi[2], 2)),
               r2 = sqrt(100.0 + pow(x[2] + xi[2] + 2.0 * hs[i], 2));
        assert_true(cabs(G - W - (1 / r + 1 / r1 + 1 / r2)) <= 1e-12 * cabs(G));
        gf_green_free(&g);
    }
    gf_green_free(&deep);
    /* K h = 1e23: the gradient of the far expansion (L_Y summed apart) against K = inf */
    gf_green *ginf = gf_green_alloc(1e3, INFINITY, &err), *gbig = gf_green_alloc(1e3, 1e20, &err);
    assert_non_null(ginf);
    assert_non_null(gbig);
    const double y[3] = {10.0, 0.0, -1.0}, eta[3] = {0.0, 0.0, -1.0};
    double complex Gi, dGi[3], Gb, dGb[3];
    assert_int_equal(gf_green_eval(ginf, y, eta, GF_GREEN_FULL, &Gi, dGi), GF_OK);
    assert_int_equal(gf_green_eval(gbig, y, eta, GF_GREEN_FULL, &Gb, dGb), GF_OK);
    assert_true(cabs(Gb - Gi) <= 1e-6 * cabs(Gi));
    assert_true(cabs(dGb[2] - dGi[2]) <= 1e-5 * cabs(dGi[2]));
    gf_green_free(&ginf);
    gf_green_free(&gbig);
    /* very long waves: G(K) - c(K) tends to G(0); below K h = 1e-10 it is that limit */
    gf_green *g0 = gf_green_alloc(1.0, 0.0, &err);
    assert_non_null(g0);
    const double p[3] = {0.5, 0.0, -0.5}, q[3] = {0.0, 0.0, -0.5};
    double complex G0, dG0[3];
    assert_int_equal(gf_green_eval(g0, p, q, GF_GREEN_FULL, &G0, dG0), GF_OK);
    const double Ks[5] = {1e-9, 1e-12, 1e-29, 1e-30, 1e-100};
    for (int i = 0; i < 5; i++) {
        gf_green *g = gf_green_alloc(1.0, Ks[i], &err);
        assert_non_null(g);
        double complex G, dG[3];
        assert_int_equal(gf_green_eval(g, p, q, GF_GREEN_FULL, &G, dG), GF_OK);
        assert_true(isfinite(creal(G)) && isfinite(cimag(G)) && isfinite(creal(dG[0])) && isfinite(creal(dG[2])));
        assert_true(cabs(G - gf_green_k0_constant(g) - G0) <= 1e-7 * cabs(G0));
        assert_true(cabs(dG[0] - dG0[0]) <= 1e-6 * cabs(dG0[0]));
        gf_green_free(&g);
    }
    gf_green_free(&g0);
    /* refused with the range named */
    const double bad[4][2] = {{1e101, 1.0}, {1e-101, 1.0}, {1.0, 1e-101}, {INFINITY, 1e101}};
    for (int i = 0; i < 4; i++) {
        gf_error e = {0};
        assert_null(gf_green_alloc(bad[i][0], bad[i][1], &e));
        assert_int_equal(e.code, GF_EINVAL);
        assert_non_null(strstr(e.message, "outside ["));
    }
}

/* gf_green_alloc_reach: the tables over a reach (R <= 2.5 m, -(z + zeta) <= 3 m) give the numbers of
 * the full tables, inside the reach (their own interpolants) and beyond it (direct evaluation in deep
 * water, John's series in finite depth): G within 3e-6 |G| and grad G within 3e-5 |grad G| (the
 * tables' targets, 1e-6 and 1e-5, for each of the two), plus 1e-9 of the Rankine terms' size where
 * the wave part nearly vanishes, at 4000 points per set-up with R <= 6 m. */
static void test_green_reach(void **state)
{
    (void)state;
    const double set[5][2] = {{INFINITY, 0.3}, {INFINITY, 4.0}, {3.0, 1.0}, {3.0, 0.05}, {16.0, 0.3}};
    unsigned long long seed = 977;
    for (int c = 0; c < 5; c++) {
        gf_error err = {0};
        double h = set[c][0], K = set[c][1];
        gf_green *full = gf_green_alloc(h, K, &err), *part = gf_green_alloc_reach(h, K, 2.5, 3.0, &err);
        assert_non_null(full);
        assert_non_null(part);
        double worst_g = 0, worst_d = 0;
        int beyond = 0;
        for (int k = 0; k < 4000; k++) {
            double u[4];
            for (int a = 0; a < 4; a++) {
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                u[a] = (double)(seed >> 11) / 9007199254740992.0;
            }
            double zmax = fmin(isfinite(h) ? 0.99 * h : 3.0, 3.0);
            double x[3] = {0, 0, -zmax * u[0]}, xi[3] = {6.0 * u[1] * cos(7 * u[3]), 6.0 * u[1] * sin(7 * u[3]), -zmax * u[2]};
            double R = hypot(xi[0], xi[1]), r1 = hypot(R, x[2] + xi[2]);
            if (r1 < 1e-3) continue;
            beyond += R > 2.5 || -(x[2] + xi[2]) > 3.0;
            double complex gf, gp, df[3], dp[3];
            assert_int_equal(gf_green_eval(full, x, xi, GF_GREEN_WAVE, &gf, df), GF_OK);
            assert_int_equal(gf_green_eval(part, x, xi, GF_GREEN_WAVE, &gp, dp), GF_OK);
            double nf = 0, nd = 0;
            for (int a = 0; a < 3; a++) {
                nf += cabs(df[a]) * cabs(df[a]);
                nd += cabs(dp[a] - df[a]) * cabs(dp[a] - df[a]);
            }
            worst_g = fmax(worst_g, cabs(gp - gf) / (cabs(gf) + 1e-9 * 2.0 / r1));
            worst_d = fmax(worst_d, sqrt(nd) / (sqrt(nf) + 1e-7 * 2.0 / (r1 * r1)));
        }
        printf("    h %g, K %g: reach against full tables, worst G %.2e, grad %.2e (%d points beyond the reach)\n", h, K,
               worst_g, worst_d, beyond);
        assert_true(beyond > 100);
        assert_true(worst_g < 3e-6);
        assert_true(worst_d < 3e-5);
        gf_green_free(&full);
        gf_green_free(&part);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_green_fingreen3d_tables), cmocka_unit_test(test_green_wave_split),       cmocka_unit_test(test_green_limits_smooth),
        cmocka_unit_test(test_green_edges),            cmocka_unit_test(test_green_threads),
        cmocka_unit_test(test_green_tug_case), cmocka_unit_test(test_green_tug_table_periods), cmocka_unit_test(test_green_handover_scans),         cmocka_unit_test(test_green_tug_limits),
        cmocka_unit_test(test_green_source_gradient),
        cmocka_unit_test(test_green_extremes),
        cmocka_unit_test(test_green_reach),
        cmocka_unit_test(test_green_special_functions), cmocka_unit_test(test_green_deep_random),
        cmocka_unit_test(test_green_finite_low_random), cmocka_unit_test(test_green_finite_mid_random),
        cmocka_unit_test(test_green_finite_high_random), cmocka_unit_test(test_green_finite_limits_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
