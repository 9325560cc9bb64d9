/* gf_panel_influence (part d): panel integrals of the complete free-surface Green function
 * (solver/green/green.h) = exact Rankine terms + adaptive quadrature of the wave part, against the
 * independent Duffy quadrature of tests/test_panel_reference.h applied to each Rankine term
 * (graded towards x's own image) and to the wave part (graded towards x reflected in z = 0),
 * for deep water and for h = 16 m, at points from on the panel to 100 panel sizes away.
 * grad_xi of the wave part in the reference comes from reciprocity, G(x, xi) = G(xi, x), which
 * is itself checked here. Finite-depth references use few points: the finite-depth Green function
 * is the expensive one. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/green/green.h"
#include "solver/panel/panel_integrals.h"
#include "tests/test_panel_reference.h"

typedef struct shape {
    const char *name;
    int nv;
    double v[4][3];
} shape;

static const shape shapes[] = {
    {"lid quad", 4, {{0, 0, 0}, {0.5, 0, 0}, {0.5, 0.4, 0}, {0, 0.4, 0}}},
    {"side quad", 4, {{0, 0, -0.5}, {0, 0, 0}, {0.6, 0, 0}, {0.6, 0, -0.5}}},
    {"bilge triangle", 3, {{0, 0.5, -1.0}, {0.5, 0.55, -1.3}, {0.1, 0.9, -0.9}}},
    {"keel quad", 4, {{0, 0, -3.8}, {0, 0.5, -3.8}, {0.6, 0.5, -3.8}, {0.6, 0, -3.8}}},
};

typedef struct wave_user {
    const gf_green *g;
    const double *x;
    const double *n;
    int failed;
} wave_user;

/* values: Re, Im of G, dG/dx, dG/dy, dG/dz, n . grad_xi G (WAVE part) */
static void wave_fn(void *user, const double xi[3], double *val)
{
    wave_user *u = user;
    double complex G, dG[3], G2, dGxi[3];
    if (gf_green_eval(u->g, u->x, xi, GF_GREEN_WAVE, &G, dG) || gf_green_eval(u->g, xi, u->x, GF_GREEN_WAVE, &G2, dGxi))
        u->failed = 1;
    double complex D = u->n[0] * dGxi[0] + u->n[1] * dGxi[1] + u->n[2] * dGxi[2];
    double complex all[5] = {G, dG[0], dG[1], dG[2], D};
    for (int i = 0; i < 5; i++) {
        val[2 * i] = creal(all[i]);
        val[2 * i + 1] = cimag(all[i]);
    }
}

typedef struct rk_user {
    const double *x;
    const double *n;
    double zsign, zshift;
} rk_user;

/* values: S, dS/dx, dS/dy, dS/dz, D of 1/|x - (xi, eta, zsign zeta + zshift)| */
static void rk_fn(void *user, const double xi[3], double *val)
{
    const rk_user *u = user;
    double d[3] = {u->x[0] - xi[0], u->x[1] - xi[1], u->x[2] - (u->zsign * xi[2] + u->zshift)};
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = sqrt(r2), r3 = r2 * r;
    val[0] = 1.0 / r;
    for (int k = 0; k < 3; k++) val[1 + k] = -d[k] / r3;
    val[4] = (u->n[0] * d[0] + u->n[1] * d[1] + u->n[2] * u->zsign * d[2]) / r3;
}

static double cnorm3(const double complex *a)
{
    return sqrt(creal(a[0] * conj(a[0]) + a[1] * conj(a[1]) + a[2] * conj(a[2])));
}

/* Reference S, grad S, D of the complete G at x over shape s; the wave part by the Duffy
 * reference, or (smooth = 1: x's image far from the panel) by a tensor Gauss rule, which needs
 * far fewer evaluations of the Green function. */
static void reference(const gf_green *g, const shape *s, const double n[3], const double x[3], int smooth,
                      double complex *S, double complex dS[3], double complex *D)
{
    gf_rankine_term terms[8];
    int nt = gf_green_rankine_terms(g, terms, 8);
    *S = 0;
    *D = 0;
    dS[0] = dS[1] = dS[2] = 0;
    for (int k = 0; k < nt; k++) {
        rk_user u = {x, n, terms[k].zsign, terms[k].zshift};
        double xs[3] = {x[0], x[1], terms[k].zsign * (x[2] - terms[k].zshift)}, r[5];
        ref_integrate((const double(*)[3])s->v, s->nv, n, xs, 0, rk_fn, &u, 5, r);
        *S += terms[k].coef * r[0];
        for (int a = 0; a < 3; a++) dS[a] += terms[k].coef * r[1 + a];
        *D += terms[k].coef * r[4];
    }
    wave_user w = {g, x, n, 0};
    double xs[3] = {x[0], x[1], -x[2]}, r[10];
    if (smooth)
        ref_tensor((const double(*)[3])s->v, s->nv, n, 2, wave_fn, &w, 10, r);
    else
        ref_integrate((const double(*)[3])s->v, s->nv, n, xs, 1, wave_fn, &w, 10, r);
    assert_int_equal(w.failed, 0);
    *S += r[0] + I * r[1];
    for (int a = 0; a < 3; a++) dS[a] += r[2 + 2 * a] + I * r[3 + 2 * a];
    *D += r[8] + I * r[9];
}

static double compare(const gf_green *g, const gf_panel_green *pg, const shape *s, const double x[3], int smooth,
                      double tol, int *npoint)
{
    gf_error err = {0};
    gf_panel p;
    if (gf_panel_init(&p, (const double(*)[3])s->v, s->nv, NULL, &err)) fail_msg("%s", err.message);
    gf_panel_influence_result out;
    if (gf_panel_influence(pg, &p, x, GF_PANEL_NEED_ALL, 0, &out, &err)) fail_msg("%s", err.message);
    *npoint = out.npoint;
    double complex S, dS[3], D;
    reference(g, s, p.normal, x, smooth, &S, dS, &D);
    double complex e[3] = {out.dS[0] - dS[0], out.dS[1] - dS[1], out.dS[2] - dS[2]};
    /* relative errors, with a floor for integrals that vanish (K = inf on the lid: 1/r - 1/r1 = 0) */
    double sS = fmax(cabs(S), 1e-6 * 2.0 * p.radius), sG = fmax(cnorm3(dS), 1e-6);
    double eS = cabs(out.S - S) / sS, eG = cnorm3(e) / sG, eD = cabs(out.D - D) / sG;
    /* S to tol, the gradient and D (which involve grad G) to 10 tol: the Green function is
     * tabulated per frequency (bicubic Hermite, C1), so two quadratures of it agree only to its
     * interpolation error, 1e-6 for G and 1e-5 for grad G by its contract; the quadrature's own
     * accuracy is tested on an analytic kernel in test_panel_quadrature.c. */
    eG /= 10.0;
    eD /= 10.0;
    double worst = fmax(eS, fmax(eG, eD));
    if (getenv("GF_PANEL_VERBOSE"))
        printf("%-14s h %-4g K %-5g x (%7.3g %7.3g %7.3g): %5d points, errors %.1e %.1e %.1e\n", s->name,
               pg->depth, pg->K, x[0], x[1], x[2], out.npoint, eS, eG, eD);
    if (!(worst <= tol))
        fail_msg("%s, h %g, K %g, x (%.6g, %.6g, %.6g): S %.12g%+.12gi ref %.12g%+.12gi (%.2e), grad %.2e, D %.2e",
                 s->name, pg->depth, pg->K, x[0], x[1], x[2], creal(out.S), cimag(out.S), creal(S), cimag(S), eS, eG,
                 eD);
    return worst;
}

/* Points around each test panel: offsets in panel sizes from the centroid (z clamped to the
 * water), moved off the panel's plane; npt of them, the first `near` of which need the Duffy
 * reference for the wave part (their image above the surface is close to a panel). */
static const double offsets[6][3] = {{0.1, 0.2, -0.01}, {0.5, -0.3, -0.2}, {1.5, 1.0, -0.5},
                                     {10.0, 5.0, 0.0}, {-40.0, 30.0, -2.0}, {100.0, 20.0, -1.0}};

static void run_case(double depth, double K, int first, int last)
{
    gf_error err = {0};
    gf_green *g = gf_green_alloc(depth, K, &err);
    if (!g) fail_msg("gf_green_alloc: %s", err.message);
    gf_panel_green pg;
    assert_int_equal(gf_panel_green_init(&pg, g, depth, K, &err), GF_OK);
    double worst = 0.0;
    long total = 0;
    int cases = 0;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        const shape *s = &shapes[is];
        gf_panel p;
        assert_int_equal(gf_panel_init(&p, (const double(*)[3])s->v, s->nv, NULL, &err), GF_OK);
        double size = 2.0 * p.radius;
        for (int j = first; j <= last; j++) {
            double x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + offsets[j][a] * size;
            x[2] = fmin(p.centroid[2] + offsets[j][2] * size, 0.0);
            if (isfinite(depth)) x[2] = fmax(x[2], -depth);
            /* keep x off the panel itself (the reference has no principal values) */
            double d[3] = {x[0] - p.centroid[0], x[1] - p.centroid[1], x[2] - p.centroid[2]};
            if (fabs(d[0] * p.normal[0] + d[1] * p.normal[1] + d[2] * p.normal[2]) < 1e-3 * size)
                for (int a = 0; a < 3; a++) x[a] += (p.normal[2] > 0.5 ? -0.01 : 0.01) * size * p.normal[a];
            /* the wave part is smooth over the panel when x's image is more than a panel size away */
            double xb[3] = {x[0] - p.centroid[0], x[1] - p.centroid[1], -x[2] - p.centroid[2]};
            int smooth = sqrt(xb[0] * xb[0] + xb[1] * xb[1] + xb[2] * xb[2]) > 3.0 * size;
            if (!smooth && isfinite(depth) && K > 0.0) continue; /* too slow a reference: covered in deep water */
            int np;
            worst = fmax(worst, compare(g, &pg, s, x, smooth, 1e-6, &np));
            total += np;
            cases++;
        }
    }
    printf("h %g K %g: %d cases, worst relative error %.2e (gradient and D: a tenth), mean %ld wave-part points\n",
           depth, K, cases, worst,
           cases ? total / cases : 0);
    gf_green_free(&g);
}

static void test_deep(void **state)
{
    (void)state;
    run_case(INFINITY, 1.0, 0, 5);
    run_case(INFINITY, 0.1, 0, 3);
    run_case(INFINITY, 0.0, 2, 3);
    run_case(INFINITY, INFINITY, 2, 3);
}

static void test_finite_depth(void **state)
{
    (void)state;
    run_case(16.0, 1.0, 2, 4);
    run_case(16.0, 0.1, 3, 3);
    run_case(16.0, 0.0, 2, 3);
}

/* Self terms at the centroid, from the fluid side: the Rankine jump (D = 2 pi per direct term
 * when x lies on the panel; the free-surface image of a lid panel lies on it too) plus the
 * wave part, which is continuous; S against the reference. */
static void test_self_terms(void **state)
{
    (void)state;
    gf_error err = {0};
    const double depths[2] = {INFINITY, 16.0};
    for (int id = 0; id < 2; id++) {
        gf_green *g = gf_green_alloc(depths[id], 0.5, &err);
        assert_non_null(g);
        gf_panel_green pg;
        assert_int_equal(gf_panel_green_init(&pg, g, depths[id], 0.5, &err), GF_OK);
        for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
            const shape *s = &shapes[is];
            gf_panel p;
            assert_int_equal(gf_panel_init(&p, (const double(*)[3])s->v, s->nv, NULL, &err), GF_OK);
            gf_panel_influence_result plus, minus;
            assert_int_equal(gf_panel_influence(&pg, &p, p.centroid, GF_PANEL_NEED_ALL, 1, &plus, &err), GF_OK);
            assert_int_equal(gf_panel_influence(&pg, &p, p.centroid, GF_PANEL_NEED_ALL, -1, &minus, &err), GF_OK);
            double complex S = 0, dS[3] = {1, 0, 0}, D = 0;
            int with_ref = !isfinite(depths[id]); /* finite depth: the jump only (slow Green function) */
            if (with_ref) {
                reference(g, s, p.normal, p.centroid, 0, &S, dS, &D);
                gf_assert_rel(creal(plus.S), creal(S), 1e-8);
                gf_assert_close(cimag(plus.S), cimag(S), 1e-8 * cabs(S));
            }
            /* the jump across the panel: 4 pi times the coefficients of the terms whose image
             * panel contains the centroid, with the sign of n . n' */
            gf_rankine_term t[8];
            int nt = gf_green_rankine_terms(g, t, 8);
            double jump = 0.0;
            for (int k = 0; k < nt; k++) {
                double zc = t[k].zsign * p.centroid[2] + t[k].zshift;
                double nz = t[k].zsign * p.normal[2];
                double nn = p.normal[0] * p.normal[0] + p.normal[1] * p.normal[1] + p.normal[2] * nz;
                if (fabs(zc - p.centroid[2]) < 1e-12 && fabs(fabs(nn) - 1.0) < 1e-12) jump += t[k].coef * 4.0 * M_PI * nn;
            }
            gf_assert_close(creal(plus.D - minus.D), jump, 1e-10);
            gf_assert_close(cimag(plus.D - minus.D), 0.0, 1e-10);
            /* and the wave part of D at the centroid is the reference (x in the plane: the
             * Rankine D is 0 in the principal value, so the mean of the two sides is the wave D) */
            double complex mean = 0.5 * (plus.D + minus.D);
            if (with_ref) assert_true(cabs(mean - D) <= 1e-8 * cnorm3(dS) + 1e-12);
            assert_true(isfinite(creal(plus.dS[0])) && isfinite(cimag(plus.dS[2])));
        }
        gf_green_free(&g);
    }
}

/* Points exactly on vertices and edges of panels in and at the free surface: no error, no
 * NaN (deep water; the finite-depth kernel takes the same path). */
static void test_vertices_edges(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_green *g = gf_green_alloc(INFINITY, 0.7, &err);
    assert_non_null(g);
    gf_panel_green pg;
    assert_int_equal(gf_panel_green_init(&pg, g, INFINITY, 0.7, &err), GF_OK);
    for (size_t is = 0; is < 2; is++) {
        gf_panel p;
        assert_int_equal(gf_panel_init(&p, (const double(*)[3])shapes[is].v, shapes[is].nv, NULL, &err), GF_OK);
        for (int i = 0; i < p.nvertex; i++)
            for (int w = 0; w < 2; w++) {
                double x[3];
                for (int a = 0; a < 3; a++)
                    x[a] = w == 0 ? p.vertex[i][a] : 0.5 * (p.vertex[i][a] + p.vertex[(i + 1) % p.nvertex][a]);
                gf_panel_influence_result out;
                int rc = gf_panel_influence(&pg, &p, x, GF_PANEL_NEED_ALL, 1, &out, &err);
                if (rc) fail_msg("%s: %s", shapes[is].name, err.message);
                assert_int_equal(out.singular, 1);
                double v[8] = {creal(out.S), cimag(out.S), creal(out.D), cimag(out.D),
                               creal(out.dS[0]), cimag(out.dS[1]), creal(out.dS[2]), cimag(out.dS[2])};
                for (int k = 0; k < 8; k++) assert_true(isfinite(v[k]));
            }
    }
    gf_green_free(&g);
}

/* gf_panel_green_init refuses a set-up that is not the Green function's own. */
static void test_init_checks(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_green *g = gf_green_alloc(16.0, 0.3, &err);
    assert_non_null(g);
    gf_panel_green pg;
    assert_int_equal(gf_panel_green_init(&pg, g, 20.0, 0.3, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "depth"));
    gf_error_clear(&err);
    assert_int_equal(gf_panel_green_init(&pg, g, 16.0, 0.4, &err), GF_EINVAL);
    gf_error_clear(&err);
    assert_int_equal(gf_panel_green_init(&pg, g, 16.0, 0.3, &err), GF_OK);
    assert_int_equal(pg.nterm, 3);
    gf_assert_rel(pg.k0 * tanh(pg.k0 * 16.0), 0.3, 1e-12);
    gf_green_free(&g);
}

/* The Green function is symmetric (the reference's grad_xi relies on it). */
/* The one-point rule where its test passes (gf_panel_influence_wave at the BEM's tolerance 1e-3,
 * solver/bem/bem_kernel.c) against the same integral at tol 1e-9: the errors of S (relative to |S|)
 * and of D (relative to |D| + |grad_x S|, as D may vanish by symmetry) must stay below the
 * tolerance. Tug-sized panels (0.5 m square, 0.5 x 0.25 m, a triangle, and the three at 1.4 and
 * 2 times that size) horizontal, vertical and tilted, at the surface, the bilge and the keel, field points 1-40 m away at depths 0 to 4 m,
 * h = 16 m at T = 8 / 4 / 3 / 2.5 / 1.9 s and deep water at T = 4 s: the regime where the test's
 * smooth term (k^2 times the largest principal second moment over the area, panel_integrals.c)
 * decides. Prints the worst ratio error / tolerance and the share of one-point pairs. */
static void test_one_point_error(void **state)
{
    (void)state;
    const double tol = 1e-3;
    const double periods[6] = {8.0, 4.0, 3.0, 2.5, 1.9, 4.0}, depths[6] = {16.0, 16.0, 16.0, 16.0, 16.0, INFINITY};
    const double sq = 0.5, hr = 0.25;
    /* panels: vertices in local (u, v), an origin, axes e1, e2 */
    const double loc[3][4][2] = {{{0, 0}, {sq, 0}, {sq, sq}, {0, sq}}, {{0, 0}, {sq, 0}, {sq, hr}, {0, hr}},
                                 {{0, 0}, {sq, 0}, {0.2, 0.45}, {0.2, 0.45}}};
    const int nvl[3] = {4, 4, 3};
    const double orig[3][3] = {{-1.0, 0.3, -1.2}, {2.0, 4.0, -2.0}, {0.0, -1.0, -3.8}}; /* (all below z = 0) */
    const double ax[3][2][3] = {{{1, 0, 0}, {0, 0, 1}},          /* vertical (side), normal -y */
                                {{1, 0, 0}, {0, 0.6, 0.8}},      /* tilted (bilge) */
                                {{1, 0, 0}, {0, -1, 0}}};        /* horizontal (keel), normal -z */
    const double field[10][3] = {{1.0, 0.5, -0.3}, {2.5, -1.0, -1.0}, {4.0, 3.0, -0.1}, {-3.0, 5.0, -2.5},
                                 {6.0, -6.0, -0.5}, {9.0, 2.0, -3.0}, {-12.0, 4.0, -1.5}, {15.0, -10.0, -0.2},
                                 {25.0, 5.0, -2.0}, {-35.0, -20.0, -3.5}};
    double worst = 0.0;
    int pairs = 0, one = 0;
    for (int ic = 0; ic < 6; ic++) {
        double w = 2.0 * M_PI / periods[ic], K = w * w / 9.80665;
        gf_error err = {0};
        gf_green *g = gf_green_alloc(depths[ic], K, &err);
        assert_non_null(g);
        gf_panel_green fast, ref;
        assert_int_equal(gf_panel_green_init(&fast, g, depths[ic], K, &err), GF_OK);
        ref = fast;
        fast.tol = tol;
        ref.tol = 1e-9;
        for (int ip = 0; ip < 9; ip++) /* three shapes at 1, 1.4 and 2 times their size */
            for (int io = 0; io < 3; io++)
                for (int ia = 0; ia < 3; ia++) {
                    double v[4][3], f = ip / 3 == 0 ? 1.0 : ip / 3 == 1 ? 1.4 : 2.0;
                    for (int k = 0; k < nvl[ip % 3]; k++)
                        for (int a = 0; a < 3; a++)
                            v[k][a] = orig[io][a] + f * (loc[ip % 3][k][0] * ax[ia][0][a] + loc[ip % 3][k][1] * ax[ia][1][a]);
                    gf_panel p;
                    assert_int_equal(gf_panel_init(&p, (const double(*)[3])v, nvl[ip % 3], NULL, &err), GF_OK);
                    for (int jf = 0; jf < 10; jf++) {
                        double x[3];
                        for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + field[jf][a];
                        x[2] = field[jf][2];
                        gf_panel_influence_result a, b;
                        assert_int_equal(gf_panel_influence_wave(&fast, &p, x, GF_PANEL_NEED_S | GF_PANEL_NEED_D, &a, &err), GF_OK);
                        pairs++;
                        if (a.npoint != 1) continue;
                        one++;
                        assert_int_equal(gf_panel_influence_wave(&ref, &p, x, GF_PANEL_NEED_ALL, &b, &err), GF_OK);
                        double eS = cabs(a.S - b.S) / cabs(b.S);
                        double eD = cabs(a.D - b.D) / (cabs(b.D) + cnorm3(b.dS));
                        double r = fmax(eS, eD) / tol;
                        if (r > worst) worst = r;
                        if (r > 1.0)
                            fail_msg("T %g s, h %g: panel %d/%d/%d, field %d: one-point error S %.2e, D %.2e above %g",
                                     periods[ic], depths[ic], ip, io, ia, jf, eS, eD, tol);
                    }
                }
        gf_green_free(&g);
    }
    printf("one-point rule at tolerance %g: %d of %d pairs, worst error %.2f of the tolerance\n", tol, one, pairs,
           worst);
    assert_true(one > pairs / 8); /* the test exercises the one-point regime (1069 of 4860 pairs) */
}

static void test_reciprocity(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_green *g = gf_green_alloc(16.0, 0.3, &err);
    assert_non_null(g);
    const double x[3] = {0.3, -1.2, -0.7}, xi[3] = {2.1, 0.4, -3.3};
    double complex a, b;
    assert_int_equal(gf_green_eval(g, x, xi, GF_GREEN_WAVE, &a, NULL), GF_OK);
    assert_int_equal(gf_green_eval(g, xi, x, GF_GREEN_WAVE, &b, NULL), GF_OK);
    assert_true(cabs(a - b) <= 1e-6 * cabs(a));
    gf_green_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reciprocity),
        cmocka_unit_test(test_one_point_error),
        cmocka_unit_test(test_init_checks),
        cmocka_unit_test(test_vertices_edges),
        cmocka_unit_test(test_deep),
        cmocka_unit_test(test_finite_depth),
        cmocka_unit_test(test_self_terms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
