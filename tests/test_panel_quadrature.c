/* Adaptive Gauss quadrature of smooth and log-singular kernels over panels
 * (gf_panel_quadrature, part c), with a stand-in for the free-surface wave part:
 *
 *     F(x, xi) = e^{k v} [ log(r1 - v) + i cos(k (x - xi)) cos(k (y - eta)) ],
 *     v = z + zeta <= 0, r1 = |x - (xi, eta, -zeta)|,
 *
 * which, like the deep-water wave part, decays as e^{k v}, oscillates with wavenumber k and is
 * logarithmically singular where r1 -> 0 (both points on the free surface, close together).
 * Reference: the independent Duffy quadrature of tests/test_panel_reference.h. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/panel/panel_integrals.h"
#include "tests/test_panel_reference.h"

typedef struct standin {
    double k;
    int calls;
} standin;

static void standin_eval(double k, const double x[3], const double xi[3], double complex *G, double complex dGx[3],
                         double complex dGxi[3])
{
    double dx = x[0] - xi[0], dy = x[1] - xi[1], v = x[2] + xi[2];
    double r1 = sqrt(dx * dx + dy * dy + v * v);
    double e = exp(k * v), lg = log(r1 - v);
    double cx = cos(k * dx), cy = cos(k * dy), sx = sin(k * dx), sy = sin(k * dy);
    *G = e * (lg + I * cx * cy);
    double complex gx = e * (dx / (r1 * (r1 - v)) - I * k * sx * cy);
    double complex gy = e * (dy / (r1 * (r1 - v)) - I * k * cx * sy);
    double complex gz = k * (*G) - e / r1;
    dGx[0] = gx;
    dGx[1] = gy;
    dGx[2] = gz;
    dGxi[0] = -gx;
    dGxi[1] = -gy;
    dGxi[2] = gz; /* depends on zeta through v only */
}

static int standin_kernel(void *user, const double x[3], const double xi[3], int need, double complex *G,
                          double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    (void)need;
    (void)err;
    standin *s = user;
    s->calls++;
    standin_eval(s->k, x, xi, G, dGx, dGxi);
    return GF_OK;
}

typedef struct ref_user {
    double k;
    const double *x;
    const double *n;
} ref_user;

/* values: Re, Im of S, of dS/dx, dS/dy, dS/dz, of D */
static void standin_ref_fn(void *user, const double xi[3], double *val)
{
    const ref_user *u = user;
    double complex G, dGx[3], dGxi[3];
    standin_eval(u->k, u->x, xi, &G, dGx, dGxi);
    double complex D = u->n[0] * dGxi[0] + u->n[1] * dGxi[1] + u->n[2] * dGxi[2];
    double complex all[5] = {G, dGx[0], dGx[1], dGx[2], D};
    for (int i = 0; i < 5; i++) {
        val[2 * i] = creal(all[i]);
        val[2 * i + 1] = cimag(all[i]);
    }
}

typedef struct shape {
    const char *name;
    int nv;
    double v[4][3];
} shape;

static const shape shapes[] = {
    /* a lid panel in the free surface, normal +z */
    {"lid quad", 4, {{0, 0, 0}, {0.8, 0, 0}, {0.8, 0.6, 0}, {0, 0.6, 0}}},
    /* a hull side panel touching the waterline (normal +y, out of a body at y < 0) */
    {"side quad", 4, {{0, 0, -0.7}, {0, 0, 0}, {0.9, 0, 0}, {0.9, 0, -0.7}}},
    /* a bilge panel, tilted */
    {"bilge triangle", 3, {{0, 0.5, -1.0}, {0.7, 0.6, -1.3}, {0.2, 1.1, -0.9}}},
    /* a lid triangle */
    {"lid triangle", 3, {{0, 0, 0}, {0.5, -0.1, 0}, {0.2, 0.45, 0}}},
};

static double cnorm(const double complex *a, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += creal(a[i]) * creal(a[i]) + cimag(a[i]) * cimag(a[i]);
    return sqrt(s);
}

static double check(const shape *s, double k, const double x[3], double rtol, double tol, int *npoint)
{
    gf_error err = {0};
    gf_panel p;
    if (gf_panel_init(&p, (const double(*)[3])s->v, s->nv, NULL, &err)) fail_msg("%s", err.message);
    standin st = {k, 0};
    gf_panel_quadrature_rule rule = {1.0 / k, 1, {x[0], x[1], -x[2]}, rtol, 8, 0, 0};
    gf_panel_influence_result out;
    assert_int_equal(gf_panel_quadrature(&p, x, standin_kernel, &st, &rule, GF_PANEL_NEED_ALL, &out, &err), GF_OK);
    assert_int_equal(out.npoint, st.calls);
    *npoint = out.npoint;
    if (getenv("GF_PANEL_VERBOSE")) printf("%-14s k %-4g x (%8.3g %8.3g %8.3g) %7d points\n", s->name, k, x[0], x[1], x[2], out.npoint);
    ref_user u = {k, x, p.normal};
    double xs[3] = {x[0], x[1], -x[2]}, ref[10];
    ref_integrate((const double(*)[3])s->v, s->nv, p.normal, xs, 1, standin_ref_fn, &u, 10, ref);
    double complex rS = ref[0] + I * ref[1], rG[3] = {ref[2] + I * ref[3], ref[4] + I * ref[5], ref[6] + I * ref[7]},
                   rD = ref[8] + I * ref[9];
    double complex eG[3] = {out.dS[0] - rG[0], out.dS[1] - rG[1], out.dS[2] - rG[2]};
    double eS = cabs(out.S - rS) / cabs(rS), eg = cnorm(eG, 3) / cnorm(rG, 3), eD = cabs(out.D - rD) / cnorm(rG, 3);
    double worst = fmax(eS, fmax(eg, eD));
    if (!(worst <= tol))
        fail_msg("%s, k %g, x (%.6g, %.6g, %.6g): S err %.2e, grad err %.2e, D err %.2e (%d points)", s->name, k, x[0],
                 x[1], x[2], eS, eg, eD, out.npoint);
    return worst;
}

/* Rule tolerance rtol must give errors below tol on every case (the Gauss error estimate is an
 * estimate, not a bound: the tests allow a factor 2). */
static void standin_cases(double rtol, double tol)
{
    const double ks[3] = {0.05, 1.0, 6.0};
    double worst = 0.0;
    long total = 0;
    int cases = 0, maxpts = 0;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        const shape *s = &shapes[is];
        gf_panel p;
        gf_error err = {0};
        assert_int_equal(gf_panel_init(&p, (const double(*)[3])s->v, s->nv, NULL, &err), GF_OK);
        double size = 2.0 * p.radius;
        for (int ik = 0; ik < 3; ik++) {
            double pts[16][3];
            int np = 0;
            /* on the panel: centroid, a vertex, an edge midpoint (for lid panels: singular) */
            memcpy(pts[np++], p.centroid, sizeof p.centroid);
            memcpy(pts[np++], p.vertex[1], sizeof p.vertex[1]);
            for (int a = 0; a < 3; a++) pts[np][a] = 0.5 * (p.vertex[0][a] + p.vertex[1][a]);
            np++;
            /* near the free surface above/beside the panel, and deeper, and far */
            const double off[6][3] = {{0.3, 0.2, -0.01}, {1.0, 0.5, 0.0}, {0.2, 0.1, -0.5},
                                      {3.0, -2.0, -0.3}, {20.0, 10.0, -1.0}, {-60.0, 70.0, 0.0}};
            for (int j = 0; j < 6; j++) {
                for (int a = 0; a < 3; a++) pts[np][a] = p.centroid[a] + off[j][a] * size;
                pts[np][2] = fmin(off[j][2] * size, 0.0) + (p.centroid[2] < 0 ? 0.5 * p.centroid[2] : 0.0);
                np++;
            }
            for (int j = 0; j < np; j++) {
                int npt;
                worst = fmax(worst, check(s, ks[ik], pts[j], rtol, tol, &npt));
                total += npt;
                if (npt > maxpts) maxpts = npt;
                cases++;
            }
        }
    }
    printf("stand-in kernel, tol %.0e: %d cases, worst relative error %.2e, mean %ld / max %d kernel evaluations\n",
           rtol, cases, worst, total / cases, maxpts);
}

static void test_standin_kernel(void **state)
{
    (void)state;
    standin_cases(1e-9, 2e-9);
    standin_cases(1e-6, 2e-6);
    standin_cases(1e-4, 2e-4);
    standin_cases(1e-3, 2e-3); /* the BEM's wave-part tolerance (solver/bem/bem_kernel.c) */
}

/* A non-convex lid quad (a dart) equals the sum of its two triangles, for field points on the
 * free surface on it, at its reflex vertex and nearby (the Duffy rule about a point of a
 * non-convex panel counts the triangles seen from behind negatively). */
static void test_nonconvex(void **state)
{
    (void)state;
    const double dart[4][3] = {{0, 0, 0}, {0.3, 0.2, 0}, {0.6, 0, 0}, {0.3, 0.6, 0}};
    const double t1[3][3] = {{0, 0, 0}, {0.3, 0.2, 0}, {0.3, 0.6, 0}};
    const double t2[3][3] = {{0.3, 0.2, 0}, {0.6, 0, 0}, {0.3, 0.6, 0}};
    gf_error err = {0};
    gf_panel p, a, b;
    assert_int_equal(gf_panel_init(&p, dart, 4, NULL, &err), GF_OK);
    assert_int_equal(gf_panel_init(&a, t1, 3, NULL, &err), GF_OK);
    assert_int_equal(gf_panel_init(&b, t2, 3, NULL, &err), GF_OK);
    const double pts[5][3] = {{0.15, 0.2, 0}, {0.3, 0.2, 0}, {0.3, 0.1, 0}, {0.45, 0.25, -0.05}, {0.3, 0.4, -0.3}};
    for (int j = 0; j < 5; j++) {
        const double *x = pts[j];
        standin st = {1.0, 0};
        gf_panel_quadrature_rule rule = {1.0, 1, {x[0], x[1], -x[2]}, 1e-9, 8, 0, 0};
        gf_panel_influence_result r, ra, rb;
        assert_int_equal(gf_panel_quadrature(&p, x, standin_kernel, &st, &rule, GF_PANEL_NEED_ALL, &r, &err), GF_OK);
        assert_int_equal(gf_panel_quadrature(&a, x, standin_kernel, &st, &rule, GF_PANEL_NEED_ALL, &ra, &err), GF_OK);
        assert_int_equal(gf_panel_quadrature(&b, x, standin_kernel, &st, &rule, GF_PANEL_NEED_ALL, &rb, &err), GF_OK);
        double complex g[3] = {ra.dS[0] + rb.dS[0], ra.dS[1] + rb.dS[1], ra.dS[2] + rb.dS[2]};
        double complex e[3] = {r.dS[0] - g[0], r.dS[1] - g[1], r.dS[2] - g[2]};
        if (!(cabs(r.S - ra.S - rb.S) <= 2e-9 * cabs(ra.S + rb.S) && cnorm(e, 3) <= 2e-9 * cnorm(g, 3) &&
              cabs(r.D - ra.D - rb.D) <= 2e-9 * cnorm(g, 3)))
            fail_msg("dart at (%g, %g, %g): S %.3e, grad %.3e off", x[0], x[1], x[2],
                     cabs(r.S - ra.S - rb.S) / cabs(ra.S + rb.S), cnorm(e, 3) / cnorm(g, 3));
    }
}

/* Polynomials are integrated exactly by the Gauss rules: moments of the unit right triangle
 * and of a rectangle (independent closed forms). */
static int poly_kernel(void *user, const double x[3], const double xi[3], int need, double complex *G,
                       double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    (void)x;
    (void)need;
    (void)err;
    int which = *(int *)user;
    *G = which == 0 ? 1.0 : which == 1 ? xi[0] * xi[0] : xi[0] * xi[1] + I * xi[1] * xi[1] * xi[1];
    for (int k = 0; k < 3; k++) dGx[k] = dGxi[k] = 0.0;
    return GF_OK;
}

static void test_polynomials(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_panel tri, rect;
    const double t[3][3] = {{0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
    const double r[4][3] = {{1, 2, -3}, {4, 2, -3}, {4, 3, -3}, {1, 3, -3}};
    assert_int_equal(gf_panel_init(&tri, t, 3, NULL, &err), GF_OK);
    assert_int_equal(gf_panel_init(&rect, r, 4, NULL, &err), GF_OK);
    const double x[3] = {100, 100, -100};
    gf_panel_quadrature_rule rule = {0.2, 0, {0, 0, 0}, 1e-9, 10, 0, 0};
    gf_panel_influence_result out;
    const double exact_tri[3][2] = {{0.5, 0}, {1.0 / 12.0, 0}, {1.0 / 24.0, 1.0 / 20.0}};
    /* rectangle [1,4]x[2,3]: area 3, int x^2 = (64 - 1)/3, int x y = (16 - 1)/2 (9 - 4)/2, int y^3 = 3 (81 - 16)/4 */
    const double exact_rect[3][2] = {{3.0, 0}, {21.0, 0}, {18.75, 48.75}};
    for (int which = 0; which < 3; which++) {
        assert_int_equal(gf_panel_quadrature(&tri, x, poly_kernel, &which, &rule, GF_PANEL_NEED_S, &out, &err), GF_OK);
        gf_assert_close(creal(out.S), exact_tri[which][0], 1e-14);
        gf_assert_close(cimag(out.S), exact_tri[which][1], 1e-14);
        assert_int_equal(gf_panel_quadrature(&rect, x, poly_kernel, &which, &rule, GF_PANEL_NEED_S, &out, &err), GF_OK);
        gf_assert_close(creal(out.S), exact_rect[which][0], 1e-12);
        gf_assert_close(cimag(out.S), exact_rect[which][1], 1e-12);
    }
}

/* Errors of the kernel are passed on; a bad tolerance is refused. */
static int failing_kernel(void *user, const double x[3], const double xi[3], int need, double complex *G,
                          double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    (void)user, (void)x, (void)xi, (void)need, (void)G, (void)dGx, (void)dGxi;
    return GF_ERROR(err, GF_ENUMERIC, "kernel failed");
}

static void test_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_panel tri;
    const double t[3][3] = {{0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
    assert_int_equal(gf_panel_init(&tri, t, 3, NULL, &err), GF_OK);
    const double x[3] = {0, 0, -2};
    gf_panel_quadrature_rule rule = {1.0, 1, {0, 0, 2}, 1e-8, 10, 0, 0};
    gf_panel_influence_result out;
    assert_int_equal(gf_panel_quadrature(&tri, x, failing_kernel, NULL, &rule, GF_PANEL_NEED_S, &out, &err), GF_ENUMERIC);
    assert_string_equal(err.message, "kernel failed");
    gf_error_clear(&err);
    rule.tol = 0.0;
    assert_int_equal(gf_panel_quadrature(&tri, x, failing_kernel, NULL, &rule, GF_PANEL_NEED_S, &out, &err), GF_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_standin_kernel),
        cmocka_unit_test(test_polynomials),
        cmocka_unit_test(test_nonconvex),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
