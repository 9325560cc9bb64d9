/* Exact Rankine panel integrals (solver/panel/panel_integrals.h, parts a and b) against closed forms,
 * an independent brute-force quadrature (tests/test_panel_reference.h) and the solid angle of
 * closed polyhedra. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/panel/panel_integrals.h"
#include "tests/test_panel_reference.h"

static void must_init(gf_panel *p, const double (*v)[3], int nv)
{
    gf_error err = {0};
    int rc = gf_panel_init(p, v, nv, NULL, &err);
    if (rc) fail_msg("gf_panel_init: %s", err.message);
}

/* ---- closed forms ------------------------------------------------------------------------- */

/* Rectangle [-a, a] x [-b, b] in z = 0, normal +z. */
static void rectangle(gf_panel *p, double a, double b, double z)
{
    const double v[4][3] = {{-a, -b, z}, {a, -b, z}, {a, b, z}, {-a, b, z}};
    must_init(p, v, 4);
}

static void test_closed_forms(void **state)
{
    (void)state;
    gf_panel p;
    gf_panel_rankine r;
    /* Square of side 2a at its centre: int 1/r = 8 a asinh(1). */
    double a = 0.7;
    rectangle(&p, a, a, -1.0);
    const double c[3] = {0, 0, -1.0};
    gf_panel_rankine_eval(&p, c, GF_PANEL_NEED_ALL, +1, &r);
    gf_assert_rel(r.S, 8.0 * a * asinh(1.0), 1e-14);
    gf_assert_close(r.D, 2.0 * M_PI, 1e-14);
    gf_assert_close(r.dS[0], 0.0, 1e-14);
    gf_assert_close(r.dS[1], 0.0, 1e-14);
    gf_assert_close(r.dS[2], -2.0 * M_PI, 1e-14);
    assert_int_equal(r.singular, 0);
    gf_panel_rankine_eval(&p, c, GF_PANEL_NEED_ALL, -1, &r);
    gf_assert_close(r.D, -2.0 * M_PI, 1e-14);
    gf_assert_close(r.dS[2], 2.0 * M_PI, 1e-14);
    gf_panel_rankine_eval(&p, c, GF_PANEL_NEED_ALL, 0, &r);
    gf_assert_close(r.D, 0.0, 1e-14);
    gf_assert_close(r.dS[2], 0.0, 1e-14);

    /* Rectangle with half-sides a, b at its centre: 4 [a asinh(b/a) + b asinh(a/b)]. */
    double b = 0.2;
    rectangle(&p, a, b, 0.0);
    const double o[3] = {0, 0, 0};
    gf_panel_rankine_eval(&p, o, GF_PANEL_NEED_S, 1, &r);
    gf_assert_rel(r.S, 4.0 * (a * asinh(b / a) + b * asinh(a / b)), 1e-14);
    /* At a vertex of an A x B rectangle: A asinh(B/A) + B asinh(A/B); on an edge midpoint, two halves. */
    double A = 2 * a, B = 2 * b;
    const double corner[3] = {a, b, 0};
    gf_panel_rankine_eval(&p, corner, GF_PANEL_NEED_ALL, 1, &r);
    gf_assert_rel(r.S, A * asinh(B / A) + B * asinh(A / B), 1e-14);
    gf_assert_close(r.D, M_PI / 2, 1e-14); /* the interior angle, from the fluid side */
    assert_int_equal(r.singular, 1);
    assert_true(isfinite(r.dS[0]) && isfinite(r.dS[1]) && isfinite(r.dS[2]));
    const double mid[3] = {0, -b, 0};
    gf_panel_rankine_eval(&p, mid, GF_PANEL_NEED_S | GF_PANEL_NEED_D, -1, &r);
    gf_assert_rel(r.S, 2.0 * (a * asinh(B / a) + B * asinh(a / B)), 1e-14);
    gf_assert_close(r.D, -M_PI, 1e-14);

    /* Solid angle on the axis at height h: 4 atan(a b / (h sqrt(a^2 + b^2 + h^2))), and
     * int 1/r on the axis by the 1-D integral over rings is checked by brute force below. */
    for (double h = 1e-9; h < 1e3; h *= 7.3) {
        const double x[3] = {0, 0, h}, y[3] = {0, 0, -h};
        double om = 4.0 * atan(a * b / (h * sqrt(a * a + b * b + h * h)));
        gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 0, &r);
        gf_assert_rel(r.D, om, 1e-13);
        gf_assert_rel(r.dS[2], -om, 1e-13);
        gf_panel_rankine_eval(&p, y, GF_PANEL_NEED_D, 0, &r);
        gf_assert_rel(r.D, -om, 1e-13);
    }

    /* Equilateral triangle of side l at its centroid: sqrt(3) l asinh(sqrt(3)). */
    double l = 1.3;
    const double tri[3][3] = {{0, 0, 0}, {l, 0, 0}, {0.5 * l, 0.5 * sqrt(3.0) * l, 0}};
    must_init(&p, tri, 3);
    gf_assert_close(p.area, sqrt(3.0) / 4 * l * l, 1e-14);
    gf_panel_rankine_eval(&p, p.centroid, GF_PANEL_NEED_ALL, 1, &r);
    gf_assert_rel(r.S, sqrt(3.0) * l * asinh(sqrt(3.0)), 1e-14);
    gf_assert_close(hypot(r.dS[0], r.dS[1]), 0.0, 1e-13);
}

/* ---- brute force -------------------------------------------------------------------------- */

typedef struct rk_user {
    const double *x;
    const double *n;
    double zsign, zshift; /* kernel 1/|x - (xi, eta, zsign zeta + zshift)| */
} rk_user;

/* values: S, dS/dx, dS/dy, dS/dz, D */
static void rk_fn(void *user, const double xi[3], double *val)
{
    const rk_user *u = user;
    double im[3] = {xi[0], xi[1], u->zsign * xi[2] + u->zshift};
    double d[3] = {u->x[0] - im[0], u->x[1] - im[1], u->x[2] - im[2]};
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = sqrt(r2), r3 = r2 * r;
    val[0] = 1.0 / r;
    for (int k = 0; k < 3; k++) val[1 + k] = -d[k] / r3;
    /* d/dn_xi of 1/|x - T xi| = n . T (x - T xi) / r^3 */
    val[4] = (u->n[0] * d[0] + u->n[1] * d[1] + u->n[2] * u->zsign * d[2]) / r3;
}

typedef struct shape {
    const char *name;
    int nv;
    double v[4][3];
} shape;

/* Planar test panels: a square, a skewed quad in a tilted plane, a thin triangle, a right triangle. */
static const shape shapes[] = {
    {"square", 4, {{0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}}},
    {"skew quad", 4, {{0.1, -0.2, -1.5}, {1.3, 0.1, -1.23}, {1.0, 1.2, -1.18}, {-0.3, 0.8, -1.48}}}, /* in z = -1.5 + 0.2 x + 0.1 y */
    {"thin triangle", 3, {{0, 0, 0}, {2.0, 0.05, -0.4}, {0.3, 0.35, -0.1}}},
    {"triangle", 3, {{0, -1, -0.5}, {0, 0, -0.5}, {-0.8, -1.0, -1.5}}},
};

static void shape_normal(const shape *s, double n[3])
{
    gf_panel p;
    must_init(&p, (const double(*)[3])s->v, s->nv);
    memcpy(n, p.normal, sizeof p.normal);
}

static double vnorm(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* Compare one point; returns the worst relative error seen. */
static double check_point(const shape *s, const gf_panel *p, const double x[3], double zsign, double zshift,
                          double tol, const char *what)
{
    double n[3];
    shape_normal(s, n);
    rk_user u = {x, n, zsign, zshift};
    /* singular point of the kernel: x mapped back through the image map */
    double xs[3] = {x[0], x[1], zsign * (x[2] - zshift)};
    double ref[5];
    ref_integrate((const double(*)[3])s->v, s->nv, n, xs, 0, rk_fn, &u, 5, ref);
    gf_panel_rankine r;
    if (zsign == 1.0 && zshift == 0.0)
        gf_panel_rankine_eval(p, x, GF_PANEL_NEED_ALL, 0, &r);
    else
        gf_panel_rankine_image(p, zsign, zshift, x, GF_PANEL_NEED_ALL, 0, &r);
    double gerr[3] = {r.dS[0] - ref[1], r.dS[1] - ref[2], r.dS[2] - ref[3]};
    double gn = vnorm(ref + 1);
    double eS = fabs(r.S - ref[0]) / fabs(ref[0]);
    double eG = vnorm(gerr) / gn;
    double eD = fabs(r.D - ref[4]) / gn;
    double worst = fmax(eS, fmax(eG, eD));
    if (!(worst <= tol))
        fail_msg("%s, %s, x = (%.17g, %.17g, %.17g): S %.15g ref %.15g (%.2e), |dS - ref| / |ref| %.2e, D %.15g ref "
                 "%.15g (%.2e)",
                 s->name, what, x[0], x[1], x[2], r.S, ref[0], eS, eG, r.D, ref[4], eD);
    return worst;
}

/* Deterministic pseudo-random numbers in [0, 1). */
static double rnd(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static void test_brute_force(void **state)
{
    (void)state;
    unsigned long seed = 12345;
    double worst = 0.0;
    int count = 0;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        const shape *s = &shapes[is];
        gf_panel p;
        must_init(&p, (const double(*)[3])s->v, s->nv);
        double size = 2.0 * p.radius;
        /* (1) random directions at distances from 1e-6 to 100 panel sizes from the centroid */
        for (int k = 0; k < 24; k++) {
            double dist = size * pow(10.0, -6.0 + 8.0 * rnd(&seed));
            double d[3] = {rnd(&seed) - 0.5, rnd(&seed) - 0.5, rnd(&seed) - 0.5};
            double l = vnorm(d);
            double x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + dist * d[a] / l;
            worst = fmax(worst, check_point(s, &p, x, 1.0, 0.0, 1e-8, "random"));
            count++;
        }
        /* (2) near every vertex and edge midpoint, off the plane and in the plane outside */
        for (int i = 0; i < s->nv; i++) {
            const double *A = p.vertex[i], *B = p.vertex[(i + 1) % s->nv];
            double mid[3] = {0.5 * (A[0] + B[0]), 0.5 * (A[1] + B[1]), 0.5 * (A[2] + B[2])};
            double e[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
            double m[3] = {e[1] * p.normal[2] - e[2] * p.normal[1], e[2] * p.normal[0] - e[0] * p.normal[2],
                           e[0] * p.normal[1] - e[1] * p.normal[0]};
            double lm = vnorm(m);
            for (int a = 0; a < 3; a++) m[a] /= lm;
            for (double eps = 1e-7; eps < 1.0; eps *= 10.0) {
                for (int w = 0; w < 4; w++) {
                    const double *base = w < 2 ? A : mid;
                    double x[3];
                    for (int a = 0; a < 3; a++)
                        x[a] = base[a] + eps * size * (w % 2 == 0 ? p.normal[a] : m[a]); /* above, or outside in-plane */
                    worst = fmax(worst, check_point(s, &p, x, 1.0, 0.0, 1e-8, w % 2 ? "in-plane outside" : "above"));
                    count++;
                }
            }
        }
        /* (3) in the plane, far: 10 and 100 sizes */
        for (double f = 10.0; f <= 100.0; f *= 10.0) {
            double x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + f * size * p.e1[a] + 0.3 * f * size * p.e2[a];
            worst = fmax(worst, check_point(s, &p, x, 1.0, 0.0, 1e-8, "in-plane far"));
            count++;
        }
        /* (4) image terms: free-surface image (-1, 0), bed image (-1, -2h), a shift (+1, -3) */
        const double img[3][2] = {{-1.0, 0.0}, {-1.0, -32.0}, {1.0, -3.0}};
        for (int k = 0; k < 3; k++) {
            for (int j = 0; j < 6; j++) {
                double dist = size * pow(10.0, -3.0 + 5.0 * rnd(&seed));
                double d[3] = {rnd(&seed) - 0.5, rnd(&seed) - 0.5, rnd(&seed) - 0.5};
                double l = vnorm(d);
                /* a point near the image panel */
                double ic[3] = {p.centroid[0], p.centroid[1], img[k][0] * p.centroid[2] + img[k][1]};
                double x[3];
                for (int a = 0; a < 3; a++) x[a] = ic[a] + dist * d[a] / l;
                worst = fmax(worst, check_point(s, &p, x, img[k][0], img[k][1], 1e-8, "image"));
                count++;
            }
        }
    }
    printf("brute force: %d points, worst relative error %.2e\n", count, worst);
}

/* In-plane gradient at points on the panel (a principal value: not integrable by brute force):
 * against a fourth-order central difference of the brute-force S. */
static void test_inplane_gradient(void **state)
{
    (void)state;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        const shape *s = &shapes[is];
        gf_panel p;
        must_init(&p, (const double(*)[3])s->v, s->nv);
        double n[3];
        shape_normal(s, n);
        /* two interior points: the centroid and a point towards vertex 0 */
        for (int w = 0; w < 2; w++) {
            double x[3];
            for (int a = 0; a < 3; a++) x[a] = w == 0 ? p.centroid[a] : 0.6 * p.centroid[a] + 0.4 * p.vertex[0][a];
            gf_panel_rankine r;
            gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 1, &r);
            gf_assert_close(r.D, 2.0 * M_PI, 1e-13);
            double g_n = r.dS[0] * n[0] + r.dS[1] * n[1] + r.dS[2] * n[2];
            gf_assert_close(g_n, -2.0 * M_PI, 1e-13);
            const double *dir[2] = {p.e1, p.e2};
            for (int k = 0; k < 2; k++) {
                double h = 1e-3 * p.radius, Sv[4];
                const double off[4] = {-2, -1, 1, 2};
                for (int j = 0; j < 4; j++) {
                    double y[3];
                    for (int a = 0; a < 3; a++) y[a] = x[a] + off[j] * h * dir[k][a];
                    rk_user u = {y, n, 1.0, 0.0};
                    double ref[5];
                    ref_integrate((const double(*)[3])s->v, s->nv, n, y, 0, rk_fn, &u, 5, ref);
                    Sv[j] = ref[0];
                }
                double fd = (Sv[0] - 8 * Sv[1] + 8 * Sv[2] - Sv[3]) / (12 * h);
                double g = r.dS[0] * dir[k][0] + r.dS[1] * dir[k][1] + r.dS[2] * dir[k][2];
                if (!(fabs(g - fd) <= 1e-8 * 2.0 * M_PI)) fail_msg("%s point %d dir %d: %.15g fd %.15g", s->name, w, k, g, fd);
            }
        }
    }
}

/* The multipole expansion against the exact formulas at and beyond its switch-over distance. */
static void test_multipole(void **state)
{
    (void)state;
    unsigned long seed = 99;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        gf_panel p;
        must_init(&p, (const double(*)[3])shapes[is].v, shapes[is].nv);
        for (int k = 0; k < 20; k++) {
            double dist = GF_PANEL_MULTIPOLE_RATIO * p.radius * (1.0 + 3.0 * rnd(&seed));
            double d[3] = {rnd(&seed) - 0.5, rnd(&seed) - 0.5, rnd(&seed) - 0.5};
            double l = vnorm(d), x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + dist * d[a] / l;
            gf_panel_rankine m, e;
            gf_panel_rankine_multipole(&p, x, GF_PANEL_NEED_ALL, &m);
            gf_panel_rankine_exact(&p, x, GF_PANEL_NEED_ALL, 0, &e);
            double gerr[3] = {m.dS[0] - e.dS[0], m.dS[1] - e.dS[1], m.dS[2] - e.dS[2]};
            gf_assert_rel(m.S, e.S, 1e-10);
            assert_true(vnorm(gerr) <= 1e-10 * vnorm(e.dS));
            gf_assert_close(m.D, e.D, 1e-10 * vnorm(e.dS));
            /* and the dispatcher picks the expansion there */
            gf_panel_rankine v;
            gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 0, &v);
            gf_assert_close(v.S, m.S, 0.0);
        }
        /* The expansion is a real approximation: at 30 radii it is visibly off (so the switch matters). */
        double x[3];
        for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + 30.0 * p.radius * p.e1[a];
        gf_panel_rankine m, e;
        gf_panel_rankine_multipole(&p, x, GF_PANEL_NEED_S, &m);
        gf_panel_rankine_exact(&p, x, GF_PANEL_NEED_S, 0, &e);
        assert_true(fabs(m.S - e.S) > 1e-9 * fabs(e.S));
    }
}

/* The Gauss rules used between GF_PANEL_GAUSS4_RATIO radii and the multipole against the
 * exact formulas (the dispatcher's choice, at random points in that range). */
static void test_far_gauss(void **state)
{
    (void)state;
    unsigned long seed = 321;
    double worst = 0.0;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        gf_panel p;
        must_init(&p, (const double(*)[3])shapes[is].v, shapes[is].nv);
        for (int k = 0; k < 200; k++) {
            double ratio = GF_PANEL_GAUSS4_RATIO * pow(GF_PANEL_MULTIPOLE_RATIO / GF_PANEL_GAUSS4_RATIO, rnd(&seed));
            double d[3] = {rnd(&seed) - 0.5, rnd(&seed) - 0.5, rnd(&seed) - 0.5};
            if (k % 4 == 0) /* in the panel's plane */
                for (int a = 0; a < 3; a++) d[a] = p.e1[a] * (rnd(&seed) - 0.5) + p.e2[a] * (rnd(&seed) - 0.5);
            double l = vnorm(d), x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + ratio * 1.0001 * p.radius * d[a] / l;
            gf_panel_rankine g, e;
            gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 0, &g);
            gf_panel_rankine_exact(&p, x, GF_PANEL_NEED_ALL, 0, &e);
            double gerr[3] = {g.dS[0] - e.dS[0], g.dS[1] - e.dS[1], g.dS[2] - e.dS[2]};
            double err = fmax(fabs(g.S - e.S) / fabs(e.S), fmax(vnorm(gerr), fabs(g.D - e.D)) / vnorm(e.dS));
            if (!(err <= 1e-10)) fail_msg("%s at %.1f radii: error %.2e", shapes[is].name, ratio, err);
            worst = fmax(worst, err);
        }
    }
    printf("far-field Gauss rules: worst relative error %.2e\n", worst);
}

/* ---- closed polyhedra ---------------------------------------------------------------------- */

typedef struct poly {
    int nface;
    int nv[8];
    double v[8][4][3];
} poly;

/* Unit cube [0,1]^3, faces counter-clockwise seen from outside. */
static void make_cube(poly *c)
{
    static const double P[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    static const int F[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    c->nface = 6;
    for (int f = 0; f < 6; f++) {
        c->nv[f] = 4;
        for (int a = 0; a < 4; a++) memcpy(c->v[f][a], P[F[f][a]], sizeof P[0]);
    }
}

/* An irregular tetrahedron, faces oriented outward. */
static void make_tet(poly *c)
{
    static const double P[4][3] = {{0, 0, 0}, {2, 0.1, 0}, {0.3, 1.5, 0.2}, {0.5, 0.4, 1.7}};
    static const int F[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    c->nface = 4;
    for (int f = 0; f < 4; f++) {
        c->nv[f] = 3;
        for (int a = 0; a < 3; a++) memcpy(c->v[f][a], P[F[f][a]], sizeof P[0]);
    }
}

static double poly_solid_angle(const poly *c, const double x[3], int side)
{
    double sum = 0.0;
    for (int f = 0; f < c->nface; f++) {
        gf_panel p;
        must_init(&p, (const double(*)[3])c->v[f], c->nv[f]);
        gf_panel_rankine r;
        gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, side, &r);
        assert_true(isfinite(r.S) && isfinite(r.D) && isfinite(r.dS[0]) && isfinite(r.dS[1]) && isfinite(r.dS[2]));
        sum += r.D;
    }
    return sum;
}

static void test_polyhedra(void **state)
{
    (void)state;
    poly c;
    make_cube(&c);
    const double in[3] = {0.3, 0.6, 0.2}, out1[3] = {1.5, 0.5, 0.5}, out2[3] = {-30, 50, 10};
    gf_assert_close(poly_solid_angle(&c, in, 0), -4 * M_PI, 1e-13);
    gf_assert_close(poly_solid_angle(&c, out1, 0), 0.0, 1e-13);
    gf_assert_close(poly_solid_angle(&c, out2, 0), 0.0, 1e-13);
    /* On a face: from outside (the fluid side) 0, from inside -4 pi, principal value -2 pi. */
    const double face[3] = {0.3, 0.6, 1.0};
    gf_assert_close(poly_solid_angle(&c, face, +1), 0.0, 1e-13);
    gf_assert_close(poly_solid_angle(&c, face, -1), -4 * M_PI, 1e-13);
    gf_assert_close(poly_solid_angle(&c, face, 0), -2 * M_PI, 1e-13);
    /* On an edge: -pi (a quarter of -4 pi); at a vertex: -pi/2 (principal values). */
    const double edge[3] = {0.4, 0.0, 0.0}, vert[3] = {1, 1, 1};
    gf_assert_close(poly_solid_angle(&c, edge, 0), -M_PI, 1e-13);
    gf_assert_close(poly_solid_angle(&c, vert, 0), -M_PI / 2, 1e-13);
    /* Near the surface inside and outside. */
    const double nin[3] = {0.5, 0.5, 1.0 - 1e-11}, nout[3] = {0.5, 0.5, 1.0 + 1e-11};
    gf_assert_close(poly_solid_angle(&c, nin, 0), -4 * M_PI, 1e-9);
    gf_assert_close(poly_solid_angle(&c, nout, 0), 0.0, 1e-9);
    /* Near an edge from outside */
    const double ne[3] = {0.5, -1e-9, -1e-9};
    gf_assert_close(poly_solid_angle(&c, ne, 0), 0.0, 1e-9);

    make_tet(&c);
    const double tin[3] = {0.5, 0.4, 0.3}, tout[3] = {-0.2, 0.4, 0.3};
    gf_assert_close(poly_solid_angle(&c, tin, 0), -4 * M_PI, 1e-13);
    gf_assert_close(poly_solid_angle(&c, tout, 0), 0.0, 1e-13);
    /* At a face centroid, the limits from outside and from inside differ by 4 pi. */
    double fc[3];
    for (int a = 0; a < 3; a++) fc[a] = (c.v[2][0][a] + c.v[2][1][a] + c.v[2][2][a]) / 3.0;
    gf_assert_close(poly_solid_angle(&c, fc, 1) - poly_solid_angle(&c, fc, -1), 4 * M_PI, 1e-13);
}

/* n . grad_x S = -D for every flat panel, and Gauss's theorem: the flux of grad_x S of a source
 * panel out of a closed surface enclosing it is -4 pi times the panel's area. */
static void test_normal_gradient_identity(void **state)
{
    (void)state;
    unsigned long seed = 7;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        gf_panel p;
        must_init(&p, (const double(*)[3])shapes[is].v, shapes[is].nv);
        for (int k = 0; k < 50; k++) {
            double x[3];
            for (int a = 0; a < 3; a++) x[a] = p.centroid[a] + 4.0 * (rnd(&seed) - 0.5);
            gf_panel_rankine r;
            gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 0, &r);
            gf_assert_close(r.dS[0] * p.normal[0] + r.dS[1] * p.normal[1] + r.dS[2] * p.normal[2], -r.D, 1e-13);
        }
    }
    /* Flux through a closed cube of the field of a source panel inside it: the divergence
     * theorem gives int_cube n . grad S dA = -4 pi area(panel), computed here by a tensor Gauss
     * rule on each cube face (the field is smooth there). */
    const double sp[4][3] = {{0.3, 0.3, 0.4}, {0.7, 0.35, 0.45}, {0.65, 0.7, 0.6}, {0.35, 0.6, 0.5}};
    gf_panel src;
    must_init(&src, sp, 4);
    poly c;
    make_cube(&c);
    double gx[REF_NG], gw[REF_NG];
    ref_gauss(gx, gw);
    double flux = 0.0;
    const int nsub = 8;
    for (int f = 0; f < 6; f++) {
        gf_panel face;
        must_init(&face, (const double(*)[3])c.v[f], 4);
        for (int su = 0; su < nsub; su++)
            for (int sv = 0; sv < nsub; sv++)
                for (int i = 0; i < REF_NG; i++)
                    for (int j = 0; j < REF_NG; j++) {
                        double u = (su + 0.5 * (1 + gx[i])) / nsub, v = (sv + 0.5 * (1 + gx[j])) / nsub;
                        double x[3];
                        for (int a = 0; a < 3; a++)
                            x[a] = (1 - u) * (1 - v) * c.v[f][0][a] + u * (1 - v) * c.v[f][1][a] +
                                   u * v * c.v[f][2][a] + (1 - u) * v * c.v[f][3][a];
                        gf_panel_rankine r;
                        gf_panel_rankine_eval(&src, x, GF_PANEL_NEED_GRAD, 0, &r);
                        double w = 0.25 * gw[i] * gw[j] / (nsub * nsub) * face.area;
                        flux += w * (r.dS[0] * face.normal[0] + r.dS[1] * face.normal[1] + r.dS[2] * face.normal[2]);
                    }
    }
    gf_assert_rel(flux, -4.0 * M_PI * src.area, 1e-9);
}

/* No NaN or Inf at vertices, edges, their extensions and the centroid, for every side/need. */
static void test_no_nan(void **state)
{
    (void)state;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        gf_panel p;
        must_init(&p, (const double(*)[3])shapes[is].v, shapes[is].nv);
        int nv = p.nvertex;
        double pts[32][3];
        int np = 0;
        for (int i = 0; i < nv; i++) {
            const double *A = p.vertex[i], *B = p.vertex[(i + 1) % nv];
            for (int a = 0; a < 3; a++) {
                pts[np][a] = A[a];
                pts[np + 1][a] = 0.5 * (A[a] + B[a]);
                pts[np + 2][a] = 2.0 * B[a] - A[a]; /* on the edge's line beyond B */
                pts[np + 3][a] = 1.5 * A[a] - 0.5 * B[a];
            }
            np += 4;
        }
        memcpy(pts[np++], p.centroid, sizeof p.centroid);
        for (int k = 0; k < np; k++)
            for (int side = -1; side <= 1; side++)
                for (int need = 1; need <= GF_PANEL_NEED_ALL; need++) {
                    gf_panel_rankine r;
                    gf_panel_rankine_eval(&p, pts[k], need, side, &r);
                    assert_true(isfinite(r.S) && isfinite(r.D) && isfinite(r.dS[0]) && isfinite(r.dS[1]) &&
                                isfinite(r.dS[2]));
                    gf_panel_rankine_image(&p, -1.0, 0.0, pts[k], need, side, &r);
                    assert_true(isfinite(r.S) && isfinite(r.D) && isfinite(r.dS[0]));
                }
        /* S on the edge equals the limit from nearby points (continuity of S). */
        double mid[3], near[3];
        for (int a = 0; a < 3; a++) {
            mid[a] = 0.5 * (p.vertex[0][a] + p.vertex[1][a]);
            near[a] = mid[a] + 1e-9 * p.radius * p.normal[a];
        }
        gf_panel_rankine r0, r1;
        gf_panel_rankine_eval(&p, mid, GF_PANEL_NEED_ALL, 1, &r0);
        gf_panel_rankine_eval(&p, near, GF_PANEL_NEED_ALL, 1, &r1);
        gf_assert_rel(r0.S, r1.S, 1e-7);
        gf_assert_close(r0.D, M_PI, 1e-13);
        gf_assert_close(r1.D, M_PI, 1e-7);
        assert_int_equal(r0.singular, 1);
    }
}

/* A non-convex quad (a dart, reflex vertex 1) equals the sum of its two triangles (0, 1, 3)
 * and (1, 2, 3), which the brute-force test covers: S, grad S and D everywhere, including
 * near and at the reflex vertex and on the panel. */
static void test_nonconvex(void **state)
{
    (void)state;
    const double dart[4][3] = {{0, -2, -1}, {0.5, -2, -0.5}, {1.0, -2, -1.0}, {0.5, -2, 0.2}};
    const double t1[3][3] = {{0, -2, -1}, {0.5, -2, -0.5}, {0.5, -2, 0.2}};
    const double t2[3][3] = {{0.5, -2, -0.5}, {1.0, -2, -1.0}, {0.5, -2, 0.2}};
    gf_panel p, a, b;
    must_init(&p, dart, 4);
    must_init(&a, t1, 3);
    must_init(&b, t2, 3);
    gf_assert_close(p.area, a.area + b.area, 1e-15);
    unsigned long seed = 11;
    for (int k = 0; k < 60; k++) {
        double x[3];
        if (k < 40) {
            double dist = pow(10.0, -6.0 + 7.0 * rnd(&seed));
            double d[3] = {rnd(&seed) - 0.5, rnd(&seed) - 0.5, rnd(&seed) - 0.5};
            double l = vnorm(d);
            for (int c = 0; c < 3; c++) x[c] = dart[1][c] + dist * d[c] / l; /* around the reflex vertex */
        } else {
            for (int c = 0; c < 3; c++) x[c] = p.centroid[c] + 2.0 * (rnd(&seed) - 0.5);
            if (k % 3 == 0) x[1] = -2.0; /* in the plane */
        }
        gf_panel_rankine r, ra, rb;
        gf_panel_rankine_eval(&p, x, GF_PANEL_NEED_ALL, 1, &r);
        gf_panel_rankine_eval(&a, x, GF_PANEL_NEED_ALL, 1, &ra);
        gf_panel_rankine_eval(&b, x, GF_PANEL_NEED_ALL, 1, &rb);
        if (ra.singular || rb.singular) continue; /* on the shared diagonal: the triangles see an edge */
        double g[3] = {ra.dS[0] + rb.dS[0], ra.dS[1] + rb.dS[1], ra.dS[2] + rb.dS[2]};
        /* (rounding: points down to 1e-6 from the vertex) */
        gf_assert_rel(r.S, ra.S + rb.S, 1e-10);
        gf_assert_close(r.D, ra.D + rb.D, 1e-9 * vnorm(g));
        for (int c = 0; c < 3; c++) gf_assert_close(r.dS[c], g[c], 1e-9 * vnorm(g));
    }
}

/* Panels built from a mesh; errors for bad panels. */
static void test_init_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_panel p;
    const double tri[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    assert_int_equal(gf_panel_init(&p, tri, 2, NULL, &err), GF_EINVAL);
    gf_error_clear(&err);
    const double flat[3][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    assert_int_equal(gf_panel_init(&p, flat, 3, NULL, &err), GF_EINVAL);
    gf_error_clear(&err);
    const double down[3] = {0, 0, -1};
    assert_int_equal(gf_panel_init(&p, tri, 3, down, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "against the vertex order"));
    gf_error_clear(&err);
    /* From a mesh: a warped quad gets the plane through the mesh centroid with the mesh normal. */
    gf_mesh *m = gf_mesh_alloc(4, 1, &err);
    assert_non_null(m);
    const double v[12] = {0, 0, -1, 1, 0, -1.02, 1, 1, -1, 0, 1, -0.98};
    memcpy(m->vertex, v, sizeof v);
    const int q[4] = {0, 1, 2, 3};
    memcpy(m->panel, q, sizeof q);
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    assert_int_equal(gf_panel_from_mesh(&p, m, 0, &err), GF_OK);
    double d[3] = {m->centroid[0] - p.centroid[0], m->centroid[1] - p.centroid[1], m->centroid[2] - p.centroid[2]};
    gf_assert_close(d[0] * p.normal[0] + d[1] * p.normal[1] + d[2] * p.normal[2], 0.0, 1e-15);
    gf_panel_rankine r;
    gf_panel_rankine_eval(&p, &m->centroid[0], GF_PANEL_NEED_D, 1, &r);
    gf_assert_close(r.D, 2 * M_PI, 1e-12);
    assert_int_equal(gf_panel_from_mesh(&p, m, 1, &err), GF_EINVAL);
    gf_mesh_free(&m);
}

/* Reflection keeps the orientation: the image of a panel has the mirrored normal and the
 * same area; the double image is the panel. */
static void test_reflect(void **state)
{
    (void)state;
    gf_panel p, q, r2;
    must_init(&p, (const double(*)[3])shapes[1].v, 4);
    gf_panel_reflect(&p, -1.0, -10.0, &q);
    gf_assert_close(q.area, p.area, 1e-14);
    gf_assert_close(q.normal[2], -p.normal[2], 1e-15);
    gf_assert_close(q.normal[0], p.normal[0], 1e-15);
    gf_assert_close(q.centroid[2], -p.centroid[2] - 10.0, 1e-14);
    gf_panel_reflect(&q, -1.0, -10.0, &r2);
    for (int a = 0; a < 4; a++)
        for (int k = 0; k < 3; k++) gf_assert_close(r2.vertex[a][k], p.vertex[a][k], 1e-14);
    /* The image equals the panel built from the mirrored vertices in reversed order: same
     * integrals everywhere (triangles and quads). */
    unsigned long seed = 5;
    for (size_t is = 0; is < sizeof shapes / sizeof shapes[0]; is++) {
        const shape *s = &shapes[is];
        gf_panel a, img, ref;
        must_init(&a, (const double(*)[3])s->v, s->nv);
        gf_panel_reflect(&a, -1.0, -7.0, &img);
        double v[4][3];
        for (int k = 0; k < s->nv; k++) {
            int src = (s->nv - k) % s->nv;
            v[k][0] = a.vertex[src][0];
            v[k][1] = a.vertex[src][1];
            v[k][2] = -a.vertex[src][2] - 7.0;
        }
        must_init(&ref, (const double(*)[3])v, s->nv);
        gf_assert_close(img.area, ref.area, 1e-14);
        for (int k = 0; k < 3; k++) gf_assert_close(img.normal[k], ref.normal[k], 1e-14);
        for (int t = 0; t < 20; t++) {
            double x[3];
            /* near (exact formulas) and 20 to 80 radii away (the Gauss rules) */
            double reach = t < 10 ? 3.0 : 120.0 * ref.radius;
            for (int k = 0; k < 3; k++) x[k] = ref.centroid[k] + reach * (rnd(&seed) - 0.5);
            if (t == 0) memcpy(x, ref.centroid, sizeof x);
            gf_panel_rankine r1, r2b;
            gf_panel_rankine_eval(&img, x, GF_PANEL_NEED_ALL, 1, &r1);
            gf_panel_rankine_eval(&ref, x, GF_PANEL_NEED_ALL, 1, &r2b);
            /* far away both are Gauss rules, on differently numbered vertices: equal to their error */
            double tl = t < 10 ? 1e-12 : 1e-10;
            gf_assert_close(r1.S, r2b.S, tl * fabs(r2b.S));
            gf_assert_close(r1.D, r2b.D, tl * vnorm(r2b.dS));
            for (int k = 0; k < 3; k++) gf_assert_close(r1.dS[k], r2b.dS[k], tl * vnorm(r2b.dS));
            if (t == 0) continue; /* the expansion is for distant points only */
            gf_panel_rankine_multipole(&img, x, GF_PANEL_NEED_ALL, &r1);
            gf_panel_rankine_multipole(&ref, x, GF_PANEL_NEED_ALL, &r2b);
            gf_assert_close(r1.S, r2b.S, 1e-13 * fabs(r2b.S));
            gf_assert_close(r1.D, r2b.D, 1e-13 * vnorm(r2b.dS));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_forms),       cmocka_unit_test(test_brute_force),
        cmocka_unit_test(test_inplane_gradient),   cmocka_unit_test(test_multipole),
        cmocka_unit_test(test_far_gauss),
        cmocka_unit_test(test_polyhedra),          cmocka_unit_test(test_normal_gradient_identity),
        cmocka_unit_test(test_no_nan),             cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_reflect),          cmocka_unit_test(test_nonconvex),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
