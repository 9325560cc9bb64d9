/* Independent brute-force panel quadrature for the panel-integral tests.
 *
 * Shares no code with solver/panel/panel_integrals.c: the polygon is split into triangles fanned
 * from the point P0 of the panel nearest to the kernel's singular point, each triangle is
 * mapped by the Duffy transformation xi = P0 + lambda (A + s (B - A) - P0), dA = lambda |J| dlambda ds,
 * and both directions are integrated by composite 12-point Gauss-Legendre rules graded
 * geometrically towards the singular point (lambda -> 0) and towards the foot of P0 on the edge.
 * The Gauss rule is computed here by Newton's method on the Legendre polynomial. */
#ifndef GF_TEST_PANEL_REFERENCE_H
#define GF_TEST_PANEL_REFERENCE_H

#include <math.h>
#include <string.h>

#ifndef REF_NG
#define REF_NG 12
#endif
#define REF_MAXV 8

typedef void (*ref_fn)(void *user, const double xi[3], double *values);

static inline void ref_gauss(double *x, double *w)
{
    for (int i = 0; i < REF_NG; i++) {
        double t = cos(M_PI * (i + 0.75) / (REF_NG + 0.5));
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = t;
            for (int k = 2; k <= REF_NG; k++) {
                double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            double dp = REF_NG * (t * p1 - p0) / (t * t - 1.0);
            double dt = p1 / dp;
            t -= dt;
            if (fabs(dt) < 1e-16) {
                x[i] = t;
                w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
                break;
            }
            x[i] = t;
            w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
        }
    }
}

/* Intervals of [0, 1] graded towards 0 with `levels` halvings: [2^-k-1, 2^-k] and [0, 2^-levels]. */
static inline int ref_graded(int levels, double *a, double *b)
{
    int m = 0;
    double hi = 1.0;
    for (int k = 0; k < levels; k++) {
        a[m] = 0.5 * hi;
        b[m] = hi;
        m++;
        hi *= 0.5;
    }
    a[m] = 0.0;
    b[m] = hi;
    return m + 1;
}

static inline double ref_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* int over the planar polygon v[nv] (normal n, any orientation handled by the signed Jacobian
 * relative to n) of fn(xi) (nval components), singular or near-singular at xs. log_sing: the
 * kernel stays log-singular even in the plane (grade lambda fully). */
static inline void ref_integrate(const double (*v)[3], int nv, const double n[3], const double xs[3], int log_sing,
                          ref_fn fn, void *user, int nval, double *res)
{
    double gx[REF_NG], gw[REF_NG];
    ref_gauss(gx, gw);
    for (int k = 0; k < nval; k++) res[k] = 0.0;
    /* P0: projection of xs onto the plane, clamped onto the polygon if it falls outside. */
    double hgt = (xs[0] - v[0][0]) * n[0] + (xs[1] - v[0][1]) * n[1] + (xs[2] - v[0][2]) * n[2];
    double P[3] = {xs[0] - hgt * n[0], xs[1] - hgt * n[1], xs[2] - hgt * n[2]};
    int inside = 1;
    for (int i = 0; i < nv; i++) {
        const double *A = v[i], *B = v[(i + 1) % nv];
        double e[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {P[0] - A[0], P[1] - A[1], P[2] - A[2]};
        double c[3] = {e[1] * w[2] - e[2] * w[1], e[2] * w[0] - e[0] * w[2], e[0] * w[1] - e[1] * w[0]};
        if (ref_dot(c, n) < 0.0) inside = 0;
    }
    if (!inside) {
        double best = INFINITY, Q[3] = {0, 0, 0};
        for (int i = 0; i < nv; i++) {
            const double *A = v[i], *B = v[(i + 1) % nv];
            double e[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {P[0] - A[0], P[1] - A[1], P[2] - A[2]};
            double s = ref_dot(w, e) / ref_dot(e, e);
            s = s < 0 ? 0 : s > 1 ? 1 : s;
            double C[3] = {A[0] + s * e[0], A[1] + s * e[1], A[2] + s * e[2]};
            double d2 = (C[0] - P[0]) * (C[0] - P[0]) + (C[1] - P[1]) * (C[1] - P[1]) + (C[2] - P[2]) * (C[2] - P[2]);
            if (d2 < best) {
                best = d2;
                memcpy(Q, C, sizeof Q);
            }
        }
        memcpy(P, Q, sizeof P);
    }
    double size = 0.0;
    for (int i = 0; i < nv; i++)
        for (int j = 0; j < nv; j++) {
            double d[3] = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
            size = fmax(size, sqrt(ref_dot(d, d)));
        }
    double dxs[3] = {xs[0] - P[0], xs[1] - P[1], xs[2] - P[2]};
    double dist = sqrt(ref_dot(dxs, dxs));
    /* (levels stop at lambda = 2^-40: below that xi rounds to xs and the rest is negligible) */
    int lev_l = dist > 1e-12 * size ? (int)ceil(log2(size / dist)) + 4 : (log_sing ? 40 : 2);
    if (lev_l < 2) lev_l = 2;
    if (lev_l > 40) lev_l = 40;
    double la[64], lb[64];
    int nl = ref_graded(lev_l, la, lb);
    double vals[16];
    for (int i = 0; i < nv; i++) {
        const double *A = v[i], *B = v[(i + 1) % nv];
        double e[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, a[3] = {A[0] - P[0], A[1] - P[1], A[2] - P[2]};
        double c[3] = {a[1] * e[2] - a[2] * e[1], a[2] * e[0] - a[0] * e[2], a[0] * e[1] - a[1] * e[0]};
        double J = ref_dot(c, n); /* signed: twice the triangle's area */
        double len = sqrt(ref_dot(e, e));
        if (fabs(J) <= 1e-15 * len * size) continue; /* P0 on this edge's line: no area */
        double t = fabs(J) / len;                    /* distance from P0 to the edge's line */
        double sf = -ref_dot(a, e) / ref_dot(e, e);  /* foot of P0 on the edge, in [0, 1] units */
        if (sf < 0) sf = 0;
        if (sf > 1) sf = 1;
        int lev_s = (int)ceil(log2(len / t)) + 3;
        if (lev_s < 1) lev_s = 1;
        if (lev_s > 50) lev_s = 50;
        double ga[64], gb[64];
        int ng = ref_graded(lev_s, ga, gb);
        /* s intervals: [sf - (b) sf, sf - (a) sf] on the left, [sf + a (1 - sf), sf + b (1 - sf)] on the right. */
        for (int side = 0; side < 2; side++) {
            double span = side == 0 ? sf : 1.0 - sf;
            if (span <= 0.0) continue;
            for (int is = 0; is < ng; is++) {
                double s0 = side == 0 ? sf - gb[is] * span : sf + ga[is] * span;
                double s1 = side == 0 ? sf - ga[is] * span : sf + gb[is] * span;
                double sm = 0.5 * (s0 + s1), sh = 0.5 * (s1 - s0);
                for (int qs = 0; qs < REF_NG; qs++) {
                    double s = sm + sh * gx[qs];
                    double E[3] = {a[0] + s * e[0], a[1] + s * e[1], a[2] + s * e[2]};
                    for (int il = 0; il < nl; il++) {
                        double lm = 0.5 * (la[il] + lb[il]), lh = 0.5 * (lb[il] - la[il]);
                        for (int ql = 0; ql < REF_NG; ql++) {
                            double lam = lm + lh * gx[ql];
                            double xi[3] = {P[0] + lam * E[0], P[1] + lam * E[1], P[2] + lam * E[2]};
                            fn(user, xi, vals);
                            double wgt = gw[qs] * sh * gw[ql] * lh * lam * J;
                            for (int k = 0; k < nval; k++) res[k] += wgt * vals[k];
                        }
                    }
                }
            }
        }
    }
}

/* For kernels smooth over the panel (field point well away): the bilinear map of the
 * quadrilateral (a triangle as a quadrilateral with vertex 2 doubled) split into ncell x ncell
 * cells with REF_NG x REF_NG Gauss points each. */
static inline void ref_tensor(const double (*v)[3], int nv, const double n[3], int ncell, ref_fn fn, void *user, int nval,
                       double *res)
{
    double gx[REF_NG], gw[REF_NG], vals[16];
    ref_gauss(gx, gw);
    const double *c[4] = {v[0], v[1], v[2], v[nv == 4 ? 3 : 2]};
    for (int k = 0; k < nval; k++) res[k] = 0.0;
    for (int cu = 0; cu < ncell; cu++)
        for (int cv = 0; cv < ncell; cv++)
            for (int i = 0; i < REF_NG; i++)
                for (int j = 0; j < REF_NG; j++) {
                    double u = (cu + 0.5 * (1.0 + gx[i])) / ncell, w = (cv + 0.5 * (1.0 + gx[j])) / ncell;
                    double xi[3], du[3], dw[3];
                    for (int a = 0; a < 3; a++) {
                        xi[a] = (1 - u) * (1 - w) * c[0][a] + u * (1 - w) * c[1][a] + u * w * c[2][a] + (1 - u) * w * c[3][a];
                        du[a] = (1 - w) * (c[1][a] - c[0][a]) + w * (c[2][a] - c[3][a]);
                        dw[a] = (1 - u) * (c[3][a] - c[0][a]) + u * (c[2][a] - c[1][a]);
                    }
                    double cr[3] = {du[1] * dw[2] - du[2] * dw[1], du[2] * dw[0] - du[0] * dw[2],
                                    du[0] * dw[1] - du[1] * dw[0]};
                    double J = ref_dot(cr, n);
                    fn(user, xi, vals);
                    double wgt = 0.25 * gw[i] * gw[j] * J / (ncell * ncell);
                    for (int k = 0; k < nval; k++) res[k] += wgt * vals[k];
                }
}

#endif
