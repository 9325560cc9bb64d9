/* (d) Panel integrals of a complete gf_green: the Rankine terms exactly (images by
 * reflection), the wave part by adaptive Gauss quadrature (see panel_integrals.h). */
#include "solver/panel/panel_integrals.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/green/green.h"

int gf_panel_green_init(gf_panel_green *pg, const gf_green *green, double depth, double K, gf_error *err)
{
    memset(pg, 0, sizeof *pg);
    if (!green) return GF_ERROR(err, GF_EINVAL, "panel integrals: no Green function");
    if (!(depth > 0.0)) return GF_ERROR(err, GF_EINVAL, "panel integrals: depth %g (expected > 0 or inf)", depth);
    if (!(K >= 0.0)) return GF_ERROR(err, GF_EINVAL, "panel integrals: K %g (expected >= 0)", K);
    /* The set-up must be the Green function's own (it cannot be changed behind our back). */
    double gd = gf_green_depth(green), gK = gf_green_K(green);
    if (!(gd == depth || (isfinite(gd) && fabs(gd - depth) <= 1e-12 * gd)))
        return GF_ERROR(err, GF_EINVAL, "panel integrals: depth %g differs from the Green function's %g", depth, gd);
    if (!(gK == K || (isfinite(gK) && fabs(gK - K) <= 1e-12 * gK)))
        return GF_ERROR(err, GF_EINVAL, "panel integrals: K %g differs from the Green function's %g", K, gK);
    pg->green = green;
    pg->depth = depth;
    pg->K = K;
    pg->k0 = gf_green_wavenumber(green); /* k0 tanh(k0 h) = K */
    /* The wave part varies on the scale 1/k0 (oscillation and e^{k z} decay). In finite depth
     * it also holds the images of the source that are not among the Rankine terms (repeated
     * reflections in the bed and the surface, at zeta + 2 m h and -zeta + 2 m h beyond the three
     * subtracted ones): 1/r-type poles at least 2h - |z - zeta| from the field point, which
     * gf_panel_influence passes to the quadrature as rule.pole_distance (error estimate of a
     * pole, not a length). */
    double len = INFINITY;
    if (K > 0.0 && isfinite(K)) len = 1.0 / fmax(pg->k0, K);
    pg->length = len;
    pg->tol = 1e-8;
    pg->max_level = 14;
    gf_rankine_term terms[GF_PANEL_MAX_TERMS + 1];
    int n = gf_green_rankine_terms(green, terms, GF_PANEL_MAX_TERMS + 1);
    if (n < 0 || n > GF_PANEL_MAX_TERMS)
        return GF_ERROR(err, GF_EUNSUPPORTED, "panel integrals: the Green function has %d Rankine terms (expected 0..%d)",
                        n, GF_PANEL_MAX_TERMS);
    pg->nterm = n;
    for (int k = 0; k < n; k++) {
        if (!(terms[k].zsign == 1.0 || terms[k].zsign == -1.0))
            return GF_ERROR(err, GF_EINVAL, "panel integrals: Rankine term %d has zsign %g (expected +1 or -1)", k,
                            terms[k].zsign);
        pg->coef[k] = terms[k].coef;
        pg->zsign[k] = terms[k].zsign;
        pg->zshift[k] = terms[k].zshift;
    }
    return GF_OK;
}

/* Kernel adapter: the wave part of G and its gradients. grad_xi G comes from reciprocity,
 * G(x, xi) = G(xi, x), so grad_xi G(x, xi) is the field gradient of G(xi, x). In deep water
 * the wave part depends on x - xi only through the horizontal distance and on z + zeta, so
 * grad_xi = (-dG/dx, -dG/dy, +dG/dz) without a second evaluation. */
/* min(z, 0) (the surface clamp of the source and field depths) as a comparison: fmin is a
 * library call at -O2 (its NaN rules), and it is evaluated for every pair; NaN gives 0 as fmin */
static inline double below_surface(double z)
{
    return z < 0.0 ? z : 0.0;
}

static int wave_kernel(void *user, const double x[3], const double xi[3], int need, double complex *G,
                       double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    const gf_panel_green *pg = user;
    double complex g, dg[3] = {0, 0, 0};
    /* A warped quad at the waterline is integrated over its mean plane (Hess & Smith), whose
     * Gauss points can lie a little above z = 0 although every vertex is at or below it (the
     * BEM rejects meshes with vertices above the free surface before it starts). The wave
     * part is defined for z <= 0 only: such points take their projection onto z = 0, an error
     * of the order of the flat-panel approximation itself. */
    double xc[3] = {x[0], x[1], below_surface(x[2])}, xic[3] = {xi[0], xi[1], below_surface(xi[2])};
    x = xc;
    xi = xic;
    if (!(need & GF_PANEL_NEED_GRAD)) {
        /* S and D only: one evaluation with the roles swapped. By reciprocity G(x, xi) = G(xi, x),
         * and grad_xi G(x, xi) is the field gradient of G(xi, x): one call gives both (half the
         * cost of evaluating G(x, xi) and then G(xi, x) for its gradient). */
        int rc = gf_green_eval(pg->green, xi, x, GF_GREEN_WAVE, &g, (need & GF_PANEL_NEED_D) ? dg : NULL);
        if (rc)
            return GF_ERROR(err, rc, "panel integrals: Green function failed at x (%g, %g, %g), xi (%g, %g, %g)",
                            x[0], x[1], x[2], xi[0], xi[1], xi[2]);
        *G = g;
        for (int k = 0; k < 3; k++) dGxi[k] = dg[k];
        return GF_OK;
    }
    /* the gradient only when it is used (it costs extra) */
    int want_grad = (need & GF_PANEL_NEED_GRAD) || ((need & GF_PANEL_NEED_D) && !isfinite(pg->depth));
    int rc = gf_green_eval(pg->green, x, xi, GF_GREEN_WAVE, &g, want_grad ? dg : NULL);
    if (rc)
        return GF_ERROR(err, rc, "panel integrals: Green function failed at x (%g, %g, %g), xi (%g, %g, %g)", x[0],
                        x[1], x[2], xi[0], xi[1], xi[2]);
    *G = g;
    for (int k = 0; k < 3; k++) dGx[k] = dg[k];
    if (need & GF_PANEL_NEED_D) {
        if (!isfinite(pg->depth)) {
            dGxi[0] = -dg[0];
            dGxi[1] = -dg[1];
            dGxi[2] = dg[2];
        } else {
            double complex g2;
            rc = gf_green_eval(pg->green, xi, x, GF_GREEN_WAVE, &g2, dGxi);
            if (rc)
                return GF_ERROR(err, rc, "panel integrals: Green function failed at x (%g, %g, %g), xi (%g, %g, %g)",
                                xi[0], xi[1], xi[2], x[0], x[1], x[2]);
        }
    }
    return GF_OK;
}

int gf_panel_influence(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need, int side,
                       gf_panel_influence_result *out, gf_error *err)
{
    int rc = gf_panel_influence_wave(pg, panel, x, need, out, err);
    if (rc) return rc;
    for (int k = 0; k < pg->nterm; k++) {
        gf_panel_rankine r;
        gf_panel_rankine_image(panel, pg->zsign[k], pg->zshift[k], x, need, side, &r);
        out->S += pg->coef[k] * r.S;
        out->D += pg->coef[k] * r.D;
        for (int a = 0; a < 3; a++) out->dS[a] += pg->coef[k] * r.dS[a];
        out->singular |= r.singular;
    }
    return GF_OK;
}

/* The distance from field point x to the nearest image of the wave part that is not among the
 * Rankine terms, over a panel (centroid depth zc, radius rad), floored at 1e-3 h; INFINITY in deep
 * water. The images of a source at zeta in the layer lie at +-zeta + 2 m h (m integer; those of
 * K = 0 and K = inf, and for 0 < K < inf the singularities of the wavenumber integrals, whose
 * integrands decay like e^{-k (2h - |z - zeta|)} and e^{-k (|z| + |zeta|)}). Taken out: zeta (1/r),
 * -zeta (1/r1), -zeta - 2h (1/r2). Of the others the nearest are zeta -+ 2h, at vertical distance
 * 2h - |z - zeta| >= h from x: 2h - |z - zc| - rad. (Not 2h - |z| - |zeta|, the distance to the
 * bed image 1/r2, which is a Rankine term: a body close to the bed keeps its panels' rules.) */
static double image_pole_distance(const gf_panel_green *pg, const double x[3], double zc, double rad)
{
    if (!isfinite(pg->depth)) return INFINITY;
    double pole = 2.0 * pg->depth - fabs(x[2] - zc) - rad;
    if (!(pole > 1e-3 * pg->depth)) pole = 1e-3 * pg->depth;
    return pole;
}

static int influence_wave_with(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need,
                               gf_panel_kernel kernel, void *user, gf_panel_influence_result *out, gf_error *err)
{
    memset(out, 0, sizeof *out);
    /* Deep water at w = 0 and w = inf: G is the Rankine terms alone, no wave part. */
    if (!isfinite(pg->depth) && !(pg->K > 0.0 && isfinite(pg->K))) return GF_OK;
    /* The wave part: log-singular where r1 -> 0, i.e. at the image of x above z = 0; none at the
     * limits w = 0 and w = inf of deep water, and no log term when K = 0. */
    const double pole = image_pole_distance(pg, x, panel->centroid[2], panel->radius);
    /* The log term's size against the wave part's (rule.log_weight, used by the one-point
     * centroid rule): near the image point the wave part is -2K log r1 + ... (the coefficient
     * 2K set by the free-surface condition, the same in any depth), and its imaginary part is
     * 2 pi K e^{K (z + zeta)} J0(K R) in deep water, 2 pi C0 cosh(k0 (z + h)) cosh(k0 (zeta + h))
     * J0(k0 R) in finite depth, with C0 cosh^2(k0 h) >= 0.9 K for every k0 h (0.93 K at its
     * minimum near k0 h = 2, K at k0 h -> inf, more in shallow water). So |wave part| >=
     * 0.9 * 2 pi K e^{-k0 d} J0(k0 d) within a distance d of the image point, and the log
     * coefficient over the wave part's size is at most e^{k0 d} / (0.9 pi J0(k0 d)) (0.35 at
     * k0 d -> 0, 0.62 at k0 d = 0.5); used for k0 d <= 1 (beyond, 1: no information). d: the
     * panel's farthest point from the image point. */
    double log_weight = 0.0;
    if (pg->K > 0.0 && isfinite(pg->K) && pg->k0 > 0.0 && isfinite(pg->k0)) {
        double dv[3] = {panel->centroid[0] - x[0], panel->centroid[1] - x[1], panel->centroid[2] + x[2]};
        double kd = pg->k0 * (sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) + panel->radius);
        /* (J0(t) >= 1 - t^2 / 4 for t <= 1: the series alternates with decreasing terms) */
        if (kd <= 1.0) log_weight = fmin(1.0, exp(kd) / (0.9 * M_PI * (1.0 - 0.25 * kd * kd)));
    }
    gf_panel_quadrature_rule rule = {pg->length, pg->K > 0.0 && isfinite(pg->K), {x[0], x[1], -x[2]}, pg->tol,
                                     pg->max_level, pole, log_weight};
    return gf_panel_quadrature(panel, x, kernel, user, &rule, need, out, err);
}

int gf_panel_influence_wave(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need,
                            gf_panel_influence_result *out, gf_error *err)
{
    return influence_wave_with(pg, panel, x, need, wave_kernel, (void *)pg, out, err);
}

/* ---- The row table (APPROXIMATION, used by the BEM: pg->row_table = 1) ---------------------
 * For a fixed field point x the wave part of G depends on the source point only through its
 * horizontal distance R from x and its depth t = -zeta: G(R, t), with grad_xi G =
 * (G_R e_R, -G_t), e_R the horizontal unit vector from x to xi. The one-point pairs of a row
 * need G and grad_xi G at the centroids of most of the mesh's panels; instead of one
 * Green-function call each, G, G_R and G_zeta are tabulated on a grid in (R, t) (one call per
 * node, with the roles swapped as in wave_kernel, so the gradient is grad_xi) and interpolated
 * by tensor cubic Lagrange polynomials. The grid is uniform in mapped coordinates whose spacing
 * is below min(Ds, hm sqrt(R^2 + a^2)) in R and likewise in t, a = |z| + a0: graded towards the
 * free-surface image of x, where the wave part's -2K log r1 term lives (in the mapped
 * coordinates log r1 is smooth, with singularities at complex distance ~1, so cubic
 * interpolation errs by about 0.03 hm^4 of the log coefficient), and Ds = ROW_TABLE_DS / k0
 * away from it (the smooth part's error 0.047 (k0 Ds)^4 relative, by the same plane-wave
 * derivative bound the Gauss estimates of panel_integrals.c use). hm = 0.25 and k0 Ds = 0.3
 * make these bounds 1.2e-4 and 3.8e-4, below the one-point rule's own tolerance (1e-3); the
 * errors measured on meshes in tests/test_bem_fastpath.c are 2-5e-5 of the row's largest
 * entry. Columns whose stencil comes within ROW_TABLE_KEEP mapped cells of the image point
 * (only rows on or very near z = 0) are evaluated directly, and so is the whole row when the
 * table would need more than half as many nodes as the points it serves, the centroids of the
 * one-point pairs and the Gauss points of the whole-panel rules (a node is one Green-function
 * call, like a direct evaluation, and a lookup costs a small fraction of one: the table pays
 * while it has fewer nodes than about 0.8 of those points; half leaves room for the general
 * path's points, which are not counted). Counting the points rather than the columns keeps the
 * table for the rows of short periods, where most pairs take 2 x 2 Gauss points.
 * The t axis is graded with a length a_t = a0 2^(m/2) <= a, the largest of that geometric
 * ladder (its level m): at least as fine as a everywhere (spacing hm sqrt(t^2 + a_t^2) <=
 * hm sqrt(t^2 + a^2), so the error bound above holds), at most half a node's spacing
 * (log(2) / (2 hm) = 1.4 cells) more nodes, and the same t axis for all the rows of a
 * level: the mapped depths of the panels' centroids and 2 x 2 Gauss points can then be
 * computed once per frequency and level (gf_panel_row_plan) instead of once per pair, which
 * takes a logarithm and a square root out of every lookup. */
#define ROW_TABLE_HM 0.25   /* mapped step (relative spacing near the image point) */
#define ROW_TABLE_DS 0.3    /* k0 times the largest spacing */
#define ROW_TABLE_KEEP 6.0  /* mapped cells kept between a stencil and the image point */

typedef struct row_axis {
    double a, Ds, hm;       /* grading a (m), largest spacing Ds (m), mapped step near R = 0 */
    double ia, iDs, ihm;    /* their inverses */
} row_axis;

static void axis_init(row_axis *ax, double a, double Ds, double hm)
{
    ax->a = a;
    ax->Ds = Ds;
    ax->hm = hm;
    ax->ia = 1.0 / a;
    ax->iDs = 1.0 / Ds;
    ax->ihm = 1.0 / hm;
}

/* Mapped coordinate (in grid cells) u(R) = R / Ds + asinh(R / a) / hm: the node spacing
 * 1 / u'(R) is below both Ds and hm sqrt(R^2 + a^2), and u is odd and analytic in R (no
 * junction between the graded and the uniform part, whose second-derivative jump would cost
 * the cubic its order), so that G, even in R, may be mirrored to R < 0. */
static inline double axis_map(const row_axis *ax, double R)
{
    double q = R * ax->ia; /* R >= 0: asinh(q) = log(q + sqrt(q^2 + 1)) */
    return R * ax->iDs + log(q + sqrt(q * q + 1.0)) * ax->ihm;
}

/* axis_map of four points at once from their horizontal offsets (ex, ey): R = sqrt(ex^2 + ey^2)
 * and u(R) in R[4], u[4]. The logarithm is log_ge1 below, not the library's, so that both builds
 * of the row pass (four lanes, or two SSE2 pairs) give the same numbers; it agrees with the
 * library's log to 2 ulp, which moves u by below 1e-15 cells. */
typedef double axis_v4d __attribute__((vector_size(32)));
typedef long long axis_v4l __attribute__((vector_size(32)));
typedef double axis_v2d __attribute__((vector_size(16)));

/* (vectors by pointer: a 32-byte vector passed by value changes the ABI of the baseline build) */
static inline __attribute__((always_inline)) void axis_sqrt4(axis_v4d *x)
{
#if defined(__SSE2__)
    axis_v2d lo = {(*x)[0], (*x)[1]}, hi = {(*x)[2], (*x)[3]};
    lo = __builtin_ia32_sqrtpd(lo);
    hi = __builtin_ia32_sqrtpd(hi);
    *x = (axis_v4d){lo[0], lo[1], hi[0], hi[1]};
#else
    *x = (axis_v4d){sqrt((*x)[0]), sqrt((*x)[1]), sqrt((*x)[2]), sqrt((*x)[3])};
#endif
}

/* log x lane by lane for finite x >= 1: x = 2^e m, m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s),
 * s = (m - 1) / (m + 1), |s| <= 0.1716, by its series 2 s (1 + s^2 / 3 + ... + s^20 / 21), whose
 * remainder is below (s^2)^11 / 23 < 1.4e-18 relative; log x = e log 2 + log m with log 2 split in
 * a part exact in e log 2 and the rest (measured against glibc over [1, e^16]: 2 ulp at worst). */
static inline __attribute__((always_inline)) void log_ge1(axis_v4d *x)
{
    axis_v4l b = (axis_v4l)*x;
    axis_v4l eb = b >> 52; /* the biased exponent (x > 0) */
    axis_v4d m = (axis_v4d)((b & 0x000fffffffffffffLL) | 0x3ff0000000000000LL); /* [1, 2) */
    axis_v4l big = m > 1.4142135623730951;                                      /* all ones: halve m */
    m = (axis_v4d)(((axis_v4l)m & ~big) | ((axis_v4l)(m * 0.5) & big));
    eb -= big;
    /* the exponent as a double, exactly: 2^52 + eb read as a double, less 2^52 and the bias */
    axis_v4d e = (axis_v4d)(eb | 0x4330000000000000LL) - (4503599627370496.0 + 1023.0);
    axis_v4d f = m - 1.0, s = f / (2.0 + f), z = s * s;
    axis_v4d q = z * (1.0 / 21) + 1.0 / 19;
    q = q * z + 1.0 / 17;
    q = q * z + 1.0 / 15;
    q = q * z + 1.0 / 13;
    q = q * z + 1.0 / 11;
    q = q * z + 1.0 / 9;
    q = q * z + 1.0 / 7;
    q = q * z + 1.0 / 5;
    q = q * z + 1.0 / 3;
    axis_v4d lm = 2.0 * s + 2.0 * s * (z * q);
    const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    *x = e * ln2_hi + (e * ln2_lo + lm);
}

static inline __attribute__((always_inline)) void axis_map4(const row_axis *ax, const double *ex, const double *ey,
                                                            double *R, double *u)
{
    axis_v4d x, y;
    memcpy(&x, ex, sizeof x);
    memcpy(&y, ey, sizeof y);
    axis_v4d r = x * x + y * y;
    axis_sqrt4(&r);
    axis_v4d q = r * ax->ia, w = q * q + 1.0;
    axis_sqrt4(&w);
    w += q;
    log_ge1(&w);
    axis_v4d v = r * ax->iDs + w * ax->ihm;
    memcpy(R, &r, sizeof r);
    memcpy(u, &v, sizeof v);
}

static double axis_unmap(const row_axis *ax, double u)
{
    /* Newton from the smaller of the two one-term inverses (u is convex-concave: converges) */
    double R = fmin(u * ax->Ds, ax->a * sinh(u * ax->hm));
    for (int it = 0; it < 60; it++) {
        double f = axis_map(ax, R) - u, df = ax->iDs + ax->ihm / sqrt(R * R + ax->a * ax->a);
        double dR = f / df;
        R -= dR;
        if (fabs(dR) <= 1e-14 * (fabs(R) + ax->a)) break;
    }
    return R;
}

/* The finest grading length a0 of the row tables at wavenumber k0, and the level m and
 * length a_t = a0 2^(m/2) of the t axis for the grading length a >= a0 (the largest a_t <= a;
 * m = 0 for a below a0). */
static double row_grading_a0(double k0)
{
    return 0.01 * (ROW_TABLE_DS / k0) / ROW_TABLE_HM;
}

static double row_level_length(double a0, int m)
{
    return (m & 1) ? ldexp(a0, m / 2) * M_SQRT2 : ldexp(a0, m / 2);
}

static int row_level(double a0, double a)
{
    if (!(a > a0)) return 0;
    int m = (int)floor(2.0 * log2(a / a0));
    if (m < 0) m = 0;
    while (m > 0 && row_level_length(a0, m) > a) m--;
    while (row_level_length(a0, m + 1) <= a) m++;
    return m;
}

/* cubic Lagrange weights at s of the nodes 0, 1, 2, 3 */
static inline void lagrange4(double s, double w[4])
{
    double s1 = s - 1.0, s2 = s - 2.0, s3 = s - 3.0;
    const double sixth = 1.0 / 6.0;
    w[0] = -s1 * s2 * s3 * sixth;
    w[1] = 0.5 * s * s2 * s3;
    w[2] = -0.5 * s * s1 * s3;
    w[3] = s * s1 * s2 * sixth;
}

typedef struct row_table {
    const gf_panel_green *pg;
    double xc[3];         /* the field point (z clamped to <= 0) */
    row_axis ar, at;      /* R and t = -zeta axes */
    double Ds;            /* largest spacing (m) */
    int nr, nt;           /* nodes: R at mapped -2 .. nr - 3 (two mirrored), t at 0 .. nt - 1 */
    double *T;            /* [nt][nr][6] G, G_R, G_zeta (re, im) */
    unsigned char *bad;   /* [nt][nr] 1 where the Green function failed (the image point itself) */
    int nbad;
    double ts;            /* mapped t of the image point (t = -|z|) */
    int level;            /* the t axis's grading level (row_level) */
    long lookups, calls;  /* interpolated points, Green-function calls of the direct fallbacks */
    int deep;             /* 1: deep water's shared table (deep_table_build): the t axis is
                             T = -(z + zeta) = tz + t, with the field point's tz = -z; 0: the row's own */
    double tz;            /* deep: -z of the field point (m) */
} row_table;

static void row_table_free(row_table *tb)
{
    free(tb->T);
    free(tb->bad);
    tb->T = NULL;
    tb->bad = NULL;
}

/* The nodes of a table on its axes (tb->ar, tb->at set, nr x nt nodes with the two mirrored
 * columns R < 0): G, G_R and G_zeta of the wave part for sources at xi = (xc_x + R, xc_y, -t) and
 * the field point xc (roles swapped as in wave_kernel: the gradient is grad_xi), one Green-function
 * call a node; a node whose value is not finite is marked bad. `what` names the table in the
 * out-of-memory message. */
static int row_table_fill(row_table *tb, const gf_panel_green *pg, const double xc[3], int nr, int nt, long nodes,
                          const char *what, gf_error *err)
{
    tb->nr = nr;
    tb->nt = nt;
    tb->T = malloc(sizeof(double) * 6 * (size_t)nr * (size_t)nt);
    tb->bad = calloc((size_t)nr * (size_t)nt, 1);
    double *Rn = malloc(sizeof(double) * (size_t)nr);
    if (!tb->T || !tb->bad || !Rn) {
        free(Rn);
        row_table_free(tb);
        GF_ERROR(err, GF_ENOMEM, "panel integrals: out of memory for a %s of %d x %d nodes", what, nr, nt);
        return -1;
    }
    for (int ir = 2; ir < nr; ir++) Rn[ir] = axis_unmap(&tb->ar, ir - 2);
    for (int it = 0; it < nt; it++) {
        double t = axis_unmap(&tb->at, it);
        for (int ir = 2; ir < nr; ir++) {
            double xi[3] = {xc[0] + Rn[ir], xc[1], -t}, *v = tb->T + 6 * ((size_t)it * nr + ir);
            double complex g = 0, dg[3] = {0, 0, 0};
            if (gf_green_eval(pg->green, xi, xc, GF_GREEN_WAVE, &g, dg) != GF_OK || !isfinite(creal(g)) ||
                !isfinite(cimag(g)) || !isfinite(creal(dg[0])) || !isfinite(cimag(dg[0])) ||
                !isfinite(creal(dg[2])) || !isfinite(cimag(dg[2])))
                tb->bad[(size_t)it * nr + ir] = 1;
            v[0] = creal(g);
            v[1] = cimag(g);
            v[2] = creal(dg[0]);
            v[3] = cimag(dg[0]);
            v[4] = creal(dg[2]);
            v[5] = cimag(dg[2]);
        }
        for (int m = 0; m < 2; m++) { /* R = -(m + 1) cells: G even, G_R odd */
            double *dst = tb->T + 6 * ((size_t)it * nr + (1 - m)), *src = tb->T + 6 * ((size_t)it * nr + (3 + m));
            dst[0] = src[0];
            dst[1] = src[1];
            dst[2] = -src[2];
            dst[3] = -src[3];
            dst[4] = src[4];
            dst[5] = src[5];
            tb->bad[(size_t)it * nr + (1 - m)] = tb->bad[(size_t)it * nr + (3 + m)];
        }
    }
    free(Rn);
    for (size_t q = 0; q < (size_t)nr * (size_t)nt; q++) tb->nbad += tb->bad[q];
    tb->calls = nodes;
    return 0;
}

/* Build the table of the field point xc for sources with R <= Rmax, t <= tmax; 0 if it would
 * need more than `budget` nodes (then nothing is allocated). */
static int row_table_build(row_table *tb, const gf_panel_green *pg, const double xc[3], double Rmax, double tmax,
                           long budget, gf_error *err)
{
    memset(tb, 0, sizeof *tb);
    const double hm = ROW_TABLE_HM, Ds = ROW_TABLE_DS / pg->k0;
    const double a0 = row_grading_a0(pg->k0), a = fabs(xc[2]) + a0;
    tb->pg = pg;
    memcpy(tb->xc, xc, sizeof tb->xc);
    tb->Ds = Ds;
    tb->level = row_level(a0, a);
    axis_init(&tb->ar, a, Ds, hm);
    axis_init(&tb->at, row_level_length(a0, tb->level), Ds, hm);
    int nr = (int)ceil(axis_map(&tb->ar, Rmax)) + 4, nt = (int)ceil(axis_map(&tb->at, tmax)) + 3;
    if (nt < 4) nt = 4;
    long nodes = (long)(nr - 2) * nt;
    if (nodes > budget) return 0;
    if (row_table_fill(tb, pg, xc, nr, nt, nodes, "row table", err)) return -1;
    /* the image point in mapped coordinates: R = 0, t = -|z| (u is odd) */
    tb->ts = -axis_map(&tb->at, fabs(xc[2]));
    return 1;
}

/* Deep water's shared table. In deep water the wave part depends on the source and field points
 * only through R and T = -(z + zeta) (green.h), so one table of G, G_R and G_zeta over (R, T) serves
 * every row of a frequency; nodes as row_table_build's (one Green-function call each, the field
 * point on z = 0 and the source at depth T), the same mapped axes with the grading length a0
 * (row_grading_a0) on both: the singular point (the free-surface image) is the table's corner
 * R = T = 0 for every row. Near it the wave part is -2K log r1 + smooth, r1 = sqrt(R^2 + T^2): in the
 * mapped coordinates, for R, T >> a0, log r1 = (1/2) log(e^{2 hm uR} + e^{2 hm uT}) + const, smooth
 * with its nearest complex singularities pi / (2 hm) = 6.3 cells away, so cubic interpolation errs
 * by the same O(hm^4) of the log coefficient as in the row's table; the smooth part on the scale 1/K
 * by 0.047 (K Ds)^4 as there. Stencils within ROW_TABLE_KEEP mapped cells of the corner are
 * evaluated directly (tests/test_bem_fastpath.c measures the table against direct rows). Covers
 * R <= Rmax, T <= Tmax (m); 0 if it would need more than budget nodes. */
static int deep_table_build(row_table *tb, const gf_panel_green *pg, double Rmax, double Tmax, long budget,
                            gf_error *err)
{
    memset(tb, 0, sizeof *tb);
    const double hm = ROW_TABLE_HM, Ds = ROW_TABLE_DS / pg->k0, a0 = row_grading_a0(pg->k0);
    tb->pg = pg;
    tb->Ds = Ds;
    tb->deep = 1;
    axis_init(&tb->ar, a0, Ds, hm);
    axis_init(&tb->at, a0, Ds, hm);
    int nr = (int)ceil(axis_map(&tb->ar, Rmax)) + 4, nt = (int)ceil(axis_map(&tb->at, Tmax)) + 3;
    if (nt < 4) nt = 4;
    long nodes = (long)(nr - 2) * nt;
    if (nodes > budget) return 0;
    const double x0[3] = {0.0, 0.0, 0.0};
    if (row_table_fill(tb, pg, x0, nr, nt, nodes, "deep-water table", err)) return -1;
    tb->ts = 0.0; /* the singular point: T = 0 */
    return 1;
}

/* G and grad_xi G of the source point xi (z clamped) from the table: 1, or 0 if xi is outside
 * it or too near the image point (then the caller evaluates directly). */
/* The mapped coordinates of a source point: ur (the R node index, + 2 for the mirrored
 * nodes), ut, and its horizontal offset (ex, ey) and distance R from the field point. */
static inline void row_table_map_R(const row_table *tb, const double xi[3], double m[5])
{
    double ex = xi[0] - tb->xc[0], ey = xi[1] - tb->xc[1], R = sqrt(ex * ex + ey * ey);
    m[0] = axis_map(&tb->ar, R) + 2.0;
    m[2] = ex;
    m[3] = ey;
    m[4] = R;
}

static inline void row_table_map(const row_table *tb, const double xi[3], double m[5])
{
    row_table_map_R(tb, xi, m);
    m[1] = tb->deep ? axis_map(&tb->at, tb->tz - below_surface(xi[2])) : axis_map(&tb->at, -below_surface(xi[2]));
}

/* The stencil of the mapped point (ur, ut): its first node (kr, kt), 1; or 0 if the point is
 * outside the table or too near the image point, or a node of the stencil failed. */
static inline __attribute__((always_inline)) int row_table_stencil(const row_table *tb, double ur, double ut, int *kr,
                                                                  int *kt)
{
    const int nr = tb->nr, nt = tb->nt;
    /* (plain comparisons instead of fmin/fmax: those are library calls at -O2, four per pair;
     * the arguments here are finite or the bounds test below rejects them) */
    if (!(ur <= nr - 2) || !(ut <= nt - 1)) return 0;
    /* keep clear of the image point (mapped distance from the stencil) */
    double dr = ur - 4.0, dt = ut - tb->ts - 2.0;
    dr = dr > 0.0 ? dr : 0.0;
    dt = dt > 0.0 ? dt : 0.0;
    if (dr * dr + dt * dt < ROW_TABLE_KEEP * ROW_TABLE_KEEP) return 0;
    int r = (int)ur - 1, t = (int)ut - 1; /* (ur, ut >= 0: truncation is floor) */
    if (r > nr - 4) r = nr - 4;
    if (t < 0) t = 0;
    if (t > nt - 4) t = nt - 4;
    if (tb->nbad) { /* (only rows on z = 0, whose image point is a node) */
        for (int b = 0; b < 4; b++)
            for (int a = 0; a < 4; a++)
                if (tb->bad[(size_t)(t + b) * nr + r + a]) return 0;
    }
    *kr = r;
    *kt = t;
    return 1;
}

/* row_table_lookup from the mapped coordinates m of row_table_map (always inlined: called out
 * of line, its results went through memory, and the caller's (re, im) loads of them stalled on
 * store forwarding, about a tenth of the row loop's time) */
static inline __attribute__((always_inline)) int row_table_lookup_mapped(row_table *tb, const double m[5], double complex *G, double complex dG[3])
{
    const int nr = tb->nr;
    const double ur = m[0], ut = m[1], ex = m[2], ey = m[3], R = m[4];
    int kr, kt;
    if (!row_table_stencil(tb, ur, ut, &kr, &kt)) return 0;
    double wr[4], wt[4];
    lagrange4(ur - kr, wr);
    lagrange4(ut - kt, wt);
    /* (re, im) pairs as vector lanes (GCC/Clang vector extension): per stencil row b,
     * v_m = sum_a wr[a] node(kr + a)_m and acc_m += wt[b] v_m, the operations of the scalar form
     * lane by lane in the same order (the same numbers). G and G_R, the first four doubles of a
     * node, go as one four-lane vector (one AVX register in the x86-64-v3 clone of the row pass,
     * two SSE2 registers otherwise), G_zeta as a two-lane one. T holds 6 doubles per node from a
     * malloc'ed base, so the vectors are 16-byte aligned (the types say no more). */
    typedef double v2d __attribute__((vector_size(16)));
    typedef double v4d __attribute__((vector_size(32), aligned(16)));
    v4d a01 = {0, 0, 0, 0};
    v2d a2 = {0, 0};
    const v4d W0 = {wr[0], wr[0], wr[0], wr[0]}, W1 = {wr[1], wr[1], wr[1], wr[1]},
              W2 = {wr[2], wr[2], wr[2], wr[2]}, W3 = {wr[3], wr[3], wr[3], wr[3]};
    const v2d w0 = {wr[0], wr[0]}, w1 = {wr[1], wr[1]}, w2 = {wr[2], wr[2]}, w3 = {wr[3], wr[3]};
    for (int b = 0; b < 4; b++) {
        const double *r0 = tb->T + 6 * ((size_t)(kt + b) * nr + kr);
        const v4d tw4 = {wt[b], wt[b], wt[b], wt[b]};
        const v2d tw = {wt[b], wt[b]};
        a01 += tw4 * (W0 * *(const v4d *)r0 + W1 * *(const v4d *)(r0 + 6) + W2 * *(const v4d *)(r0 + 12) +
                      W3 * *(const v4d *)(r0 + 18));
        a2 += tw * (w0 * *(const v2d *)(r0 + 4) + w1 * *(const v2d *)(r0 + 10) + w2 * *(const v2d *)(r0 + 16) +
                    w3 * *(const v2d *)(r0 + 22));
    }
    const v2d a0 = {a01[0], a01[1]}, a1 = {a01[2], a01[3]};
    const double a0r = a0[0], a0i = a0[1], a1r = a1[0], a1i = a1[1], a2r = a2[0], a2i = a2[1];
    double complex gR = a1r + I * a1i;
    double er = R > 0.0 ? 1.0 / R : 0.0;
    *G = a0r + I * a0i;
    dG[0] = ex * er * gR;
    dG[1] = ey * er * gR;
    dG[2] = a2r + I * a2i;
    tb->lookups++;
    return 1;
}

/* A panel's rule from the table, its weights folded into the interpolation: for points p_k
 * (mapped coordinates m[k] of row_table_map, k < np <= 9) with weights w_k,
 *   S = sum_k w_k G(p_k),   D = sum_k w_k n . grad_xi G(p_k) = sum_k w_k (c_k G_R(p_k) + n_z G_zeta(p_k)),
 * c_k = (n_x e_x + n_y e_y) / R at p_k (grad_xi G = (e_x / R G_R, e_y / R G_R, G_zeta), as in
 * row_table_lookup_mapped). Each point's interpolant is sum_b wt_k[b] (sum_a wr_k[a] node(b, a)), so
 * the point's weights w_k (for G), w_k c_k (for G_R) and w_k n_z (for G_zeta) multiply its t-weights
 * wt_k[b] and the stencil rows go straight into the panel's two sums: the same products as the
 * lookups followed by the rule's sums, without each point's complex gradient and its separate
 * accumulation (equal to them to round-off: the association differs). 1, or 0 with nothing done
 * if a point is outside the table or too near the image point (the caller then takes the points
 * one by one). */
static inline __attribute__((always_inline)) int row_table_panel(row_table *tb, const double (*m)[5], int np,
                                                                const double *w, const double n[3],
                                                                double complex *S, double complex *D)
{
    const int nr = tb->nr;
    int kr[9], kt[9];
    for (int k = 0; k < np; k++) /* all points' stencils first */
        if (!row_table_stencil(tb, m[k][0], m[k][1], &kr[k], &kt[k])) return 0;
    typedef double v2d __attribute__((vector_size(16)));
    typedef double v4d __attribute__((vector_size(32), aligned(16)));
    v4d acc = {0, 0, 0, 0}; /* (S re, S im, D re, D im) of the G and G_R columns */
    v2d accz = {0, 0};      /* D's G_zeta part (re, im) */
    for (int k = 0; k < np; k++) {
        double wr[4], wt[4];
        lagrange4(m[k][0] - kr[k], wr);
        lagrange4(m[k][1] - kt[k], wt);
        const double R = m[k][4], er = R > 0.0 ? 1.0 / R : 0.0;
        const double wk = w[k], wc = wk * ((n[0] * m[k][2] + n[1] * m[k][3]) * er), wz = wk * n[2];
        const v4d W0 = {wr[0], wr[0], wr[0], wr[0]}, W1 = {wr[1], wr[1], wr[1], wr[1]},
                  W2 = {wr[2], wr[2], wr[2], wr[2]}, W3 = {wr[3], wr[3], wr[3], wr[3]};
        const v2d w0 = {wr[0], wr[0]}, w1 = {wr[1], wr[1]}, w2 = {wr[2], wr[2]}, w3 = {wr[3], wr[3]};
        for (int b = 0; b < 4; b++) {
            const double *r0 = tb->T + 6 * ((size_t)(kt[k] + b) * nr + kr[k]);
            const v4d tw4 = {wk * wt[b], wk * wt[b], wc * wt[b], wc * wt[b]};
            const v2d tw = {wz * wt[b], wz * wt[b]};
            acc += tw4 * (W0 * *(const v4d *)r0 + W1 * *(const v4d *)(r0 + 6) + W2 * *(const v4d *)(r0 + 12) +
                          W3 * *(const v4d *)(r0 + 18));
            accz += tw * (w0 * *(const v2d *)(r0 + 4) + w1 * *(const v2d *)(r0 + 10) +
                          w2 * *(const v2d *)(r0 + 16) + w3 * *(const v2d *)(r0 + 22));
        }
    }
    *S = acc[0] + I * acc[1];
    *D = (acc[2] + accz[0]) + I * (acc[3] + accz[1]);
    tb->lookups += np;
    return 1;
}

static int row_table_lookup(row_table *tb, const double xi[3], double complex *G, double complex dG[3])
{
    double m[5];
    row_table_map(tb, xi, m);
    return row_table_lookup_mapped(tb, m, G, dG);
}

/* The quadrature's kernel with the table (S and D only; anything else goes to wave_kernel). */
static int table_kernel(void *user, const double x[3], const double xi[3], int need, double complex *G,
                        double complex dGx[3], double complex dGxi[3], gf_error *err)
{
    row_table *tb = user;
    if (!(need & GF_PANEL_NEED_GRAD)) {
        double xic[3] = {xi[0], xi[1], below_surface(xi[2])};
        if (row_table_lookup(tb, xic, G, dGxi)) return GF_OK;
    }
    tb->calls++;
    return wave_kernel((void *)tb->pg, x, xi, need, G, dGx, dGxi, err);
}

/* The n of the whole-panel Gauss rule gf_panel_quadrature takes for the wave part of the
 * panel of brief p at x once the one-point rule is out (0: it subdivides, or tol is not valid
 * and the general path reports it): the rule of influence_wave_with (its pole distance, the
 * singular point x reflected in z = 0; the log weight is not used by this choice). */
static int gauss_order(const gf_panel_green *pg, const gf_panel_brief *p, const double x[3], double tol)
{
    if (!(tol > 0.0)) return 0;
    const double pole = image_pole_distance(pg, x, p->centroid[2], p->radius);
    gf_panel_quadrature_rule rule = {pg->length, pg->K > 0.0 && isfinite(pg->K), {x[0], x[1], -x[2]}, tol,
                                     pg->max_level, pole, 0.0};
    return gf_panel_gauss_order(&p->gauss, &rule);
}

/* ---- The row plan: what the row tables of one frequency share over one panel set -------- */
enum { PLAN_POINTS = 5 }; /* the centroid, then the 2 x 2 Gauss points */

struct gf_panel_row_plan {
    const gf_panel *panel; /* the panels it was made for (not owned) */
    int n;                 /* their number */
    double k0;             /* the wavenumber it was made for (1/m) */
    int nlevel;            /* t-axis levels 0 .. nlevel - 1 held */
    double *ut;            /* [nlevel][n][PLAN_POINTS] mapped t of each panel's centroid and 2 x 2 Gauss points */
    double *gauss2;        /* [n][4][3] x, y (m) and weight (m^2) of each panel's 2 x 2 Gauss points, packed
                            * (the row pass reads them for every 2 x 2 pair: 96 bytes a panel instead of the
                            * panels' two cache lines at a 1.2 kB stride) */
    double *gz2;           /* deep water: [n][4] z (m) of those points (the shared table maps -(z + zeta) per row) */
    row_table deep;        /* deep water: the table shared by all rows (deep_table_build; T NULL: none) */
};

/* The t-axis levels a plan holds for field points down to zmax (m) at wavenumber k0 (1/m). */
static int plan_levels(double k0, double zmax)
{
    const double a0 = row_grading_a0(k0);
    return row_level(a0, zmax + a0) + 1;
}

size_t gf_panel_row_plan_bytes(double k0, double zmax, int n)
{
    if (!(k0 > 0.0) || !isfinite(k0) || !(zmax >= 0.0) || !isfinite(zmax) || n <= 0) return 0;
    return sizeof(gf_panel_row_plan) +
           sizeof(double) * (size_t)n * ((size_t)plan_levels(k0, zmax) * PLAN_POINTS + 12);
}

/* Deep water's plan: the packed 2 x 2 Gauss points (with their depths) and the shared table over the
 * reach of the panel set's pairs: R up to the diagonal of the panels' horizontal box, T = -(z + zeta)
 * up to twice the deepest point (both widened by the radii; a pair beyond is evaluated directly).
 * The table's nodes are one Green-function call each, like the direct evaluations it replaces: it is
 * built when it has fewer nodes than a quarter of the centroid pairs n^2 (its lookups cost a small
 * fraction of a call) and than DEEP_TABLE_MAX_NODES, else the rows keep their own tables. */
/* The most nodes of the shared table (48 MB): beyond (very short waves on a long body) the rows'
 * own tables serve. */
#define DEEP_TABLE_MAX_NODES 1000000L

/* the nodes deep_table_build takes for the reach (Rmax, Tmax) at wavenumber k0 */
static long deep_table_nodes(double k0, double Rmax, double Tmax)
{
    row_axis ax;
    axis_init(&ax, row_grading_a0(k0), ROW_TABLE_DS / k0, ROW_TABLE_HM);
    double nr = ceil(axis_map(&ax, Rmax)) + 4, nt = fmax(4.0, ceil(axis_map(&ax, Tmax)) + 3);
    double nodes = (nr - 2) * nt;
    return nodes < 1e18 ? (long)nodes : (long)1e18;
}

size_t gf_panel_row_plan_bytes_deep(double K, double Rmax, double Tmax, int n)
{
    if (!(K > 0.0) || !isfinite(K) || !(Rmax >= 0.0) || !isfinite(Rmax) || !(Tmax >= 0.0) || !isfinite(Tmax) || n <= 0)
        return 0;
    long nodes = deep_table_nodes(K, Rmax, Tmax), budget = (long)n * n / 4;
    /* (a table beyond either bound is not built at this K but may be at a smaller one: the bound) */
    if (nodes > budget) nodes = budget;
    if (nodes > DEEP_TABLE_MAX_NODES) nodes = DEEP_TABLE_MAX_NODES;
    return sizeof(gf_panel_row_plan) + sizeof(double) * (size_t)n * 16 + (size_t)nodes * (6 * sizeof(double) + 1);
}

static int deep_plan_alloc(const gf_panel_green *pg, const gf_panel *panel, const gf_panel_brief *brief, int n,
                           gf_panel_row_plan **out, gf_error *err)
{
    gf_panel_row_plan *pl = gf_calloc(1, sizeof *pl, err);
    if (!pl) return err->code;
    pl->gauss2 = gf_malloc((size_t)n * 12, sizeof *pl->gauss2, err);
    pl->gz2 = pl->gauss2 ? gf_malloc((size_t)n * 4, sizeof *pl->gz2, err) : NULL;
    if (!pl->gz2) {
        gf_panel_row_plan_free(&pl);
        return err->code;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int j = 0; j < n; j++) {
        const double(*pt)[4] = gf_panel_gauss_points(panel + j, 2);
        for (int k = 0; k < 4; k++) {
            pl->gauss2[12 * (size_t)j + 3 * k] = pt[k][0];
            pl->gauss2[12 * (size_t)j + 3 * k + 1] = pt[k][1];
            pl->gauss2[12 * (size_t)j + 3 * k + 2] = pt[k][3];
            pl->gz2[4 * (size_t)j + k] = pt[k][2];
        }
        const double *c = brief ? brief[j].centroid : panel[j].centroid;
        const double r = brief ? brief[j].radius : panel[j].radius;
        for (int a = 0; a < 3; a++) {
            lo[a] = c[a] - r < lo[a] ? c[a] - r : lo[a];
            hi[a] = c[a] + r > hi[a] ? c[a] + r : hi[a];
        }
    }
    pl->panel = panel;
    pl->n = n;
    pl->k0 = pg->k0;
    double Rmax = hypot(hi[0] - lo[0], hi[1] - lo[1]), Tmax = 2.0 * (lo[2] < 0.0 ? -lo[2] : 0.0);
    if (isfinite(Rmax) && isfinite(Tmax)) {
        long budget = (long)n * n / 4;
        int rc = deep_table_build(&pl->deep, pg, Rmax, Tmax, budget < DEEP_TABLE_MAX_NODES ? budget : DEEP_TABLE_MAX_NODES, err);
        if (rc < 0) {
            gf_panel_row_plan_free(&pl);
            return err->code;
        }
    }
    *out = pl;
    return GF_OK;
}

int gf_panel_row_plan_alloc(const gf_panel_green *pg, const gf_panel *panel, const gf_panel_brief *brief, int n,
                            gf_panel_row_plan **out, gf_error *err)
{
    *out = NULL;
    const int has_kd = pg->K > 0.0 && isfinite(pg->K) && pg->k0 > 0.0 && isfinite(pg->k0);
    if (!pg->row_table || !has_kd || n <= 0) return GF_OK; /* no row tables: nothing to share */
    if (!isfinite(pg->depth)) return deep_plan_alloc(pg, panel, brief, n, out, err);
    const double a0 = row_grading_a0(pg->k0), Ds = ROW_TABLE_DS / pg->k0;
    /* the deepest field point a row of this panel set can have is a centroid */
    double zmax = 0.0;
    for (int j = 0; j < n; j++) {
        const double *c = brief ? brief[j].centroid : panel[j].centroid;
        double t = -below_surface(c[2]);
        zmax = t > zmax ? t : zmax;
    }
    int nlevel = plan_levels(pg->k0, zmax);
    gf_panel_row_plan *pl = gf_calloc(1, sizeof *pl, err);
    if (!pl) return err->code;
    pl->ut = gf_malloc((size_t)nlevel * (size_t)n * PLAN_POINTS, sizeof *pl->ut, err);
    pl->gauss2 = pl->ut ? gf_malloc((size_t)n * 12, sizeof *pl->gauss2, err) : NULL;
    if (!pl->gauss2) {
        free(pl->ut);
        free(pl);
        return err->code;
    }
    for (int j = 0; j < n; j++) {
        const double(*pt)[4] = gf_panel_gauss_points(panel + j, 2);
        for (int k = 0; k < 4; k++) {
            pl->gauss2[12 * (size_t)j + 3 * k] = pt[k][0];
            pl->gauss2[12 * (size_t)j + 3 * k + 1] = pt[k][1];
            pl->gauss2[12 * (size_t)j + 3 * k + 2] = pt[k][3];
        }
    }
    pl->panel = panel;
    pl->n = n;
    pl->k0 = pg->k0;
    pl->nlevel = nlevel;
    for (int m = 0; m < nlevel; m++) {
        row_axis at;
        axis_init(&at, row_level_length(a0, m), Ds, ROW_TABLE_HM);
        for (int j = 0; j < n; j++) {
            double *u = pl->ut + ((size_t)m * (size_t)n + (size_t)j) * PLAN_POINTS;
            const double *c = brief ? brief[j].centroid : panel[j].centroid;
            u[0] = axis_map(&at, -below_surface(c[2]));
            const double(*pt)[4] = gf_panel_gauss_points(panel + j, 2);
            for (int k = 0; k < 4; k++) u[1 + k] = axis_map(&at, -below_surface(pt[k][2]));
        }
    }
    *out = pl;
    return GF_OK;
}

void gf_panel_row_plan_free(gf_panel_row_plan **plan)
{
    if (!plan || !*plan) return;
    free((*plan)->ut);
    free((*plan)->gauss2);
    free((*plan)->gz2);
    row_table_free(&(*plan)->deep);
    free(*plan);
    *plan = NULL;
}

/* The one-point decision of the pair (x, panel p): 1 if the centroid rule meets pg->tol, else 0
 * (the terms in the order of centroid_rule_ok, panel_integrals.c, so that the decision is the
 * same to the last bit). sx, sy, sz: the singular point, x reflected in z = 0. */
static inline __attribute__((always_inline)) int one_point_ok(const gf_panel_green *pg, const gf_panel_brief *p, const double x[3], double sx,
                               double sy, double sz, int has_len, int has_log, int has_kd, int finite_depth)
{
    const double L = pg->length, tol = pg->tol;
    const double *c = p->centroid;
    double rad = p->radius;
    if (has_len && rad > 0.5 * L) return 0;
    double m2 = p->m2;
    double e = has_len ? 0.5 * p->m1 / (L * L) : 0.0, qlog = 0.0, epole = 0.0;
    double dx = sx - c[0], dy = sy - c[1], dz = sz - c[2];
    double dist = sqrt(dx * dx + dy * dy + dz * dz);
    if (has_log) {
        if (!(dist >= 2.0 * rad)) return 0;
        qlog = 0.5 * m2 * 1.0 / ((dist - rad) * (dist - rad)); /* the log term at weight 1 */
    }
    if (finite_depth) {
        const double pole = image_pole_distance(pg, x, c[2], rad);
        if (!(pole >= 2.0 * rad)) return 0;
        epole = 0.5 * m2 * 2.0 * pole / ((pole - rad) * (pole - rad) * (pole - rad));
    }
    if (e + qlog + epole <= tol) return 1;
    /* the weight's upper bound 1 fails: the exact weight of gf_panel_influence_wave (< 1 only
     * for k0 d <= 1) */
    double kd = has_kd ? pg->k0 * (dist + rad) : INFINITY;
    if (has_log && kd <= 1.0) {
        double w = fmin(1.0, exp(kd) / (0.9 * M_PI * (1.0 - 0.25 * kd * kd)));
        if (!(w > 0.0)) w = 1.0;
        return e + 0.5 * m2 * w / ((dist - rad) * (dist - rad)) + epole <= tol;
    }
    return 0;
}

/* What the steps of one row pass share: the field point, the panels, the flags of the one-point
 * test, the rule of every pair, the row table and the plan's data. */
typedef struct row_pass {
    const gf_panel_green *pg;
    const gf_panel *panel;
    const gf_panel_brief *brief; /* or NULL: made per pair */
    int n;
    const double *x;             /* the field point */
    double xc[3];                /* x below the surface (below_surface) */
    double sx, sy, sz;           /* the singular point: x reflected in z = 0 */
    int has_len, has_log, has_kd, finite_depth;
    unsigned char *rule;         /* [n] 255: the one-point rule; ng > 0: the whole-panel n x n Gauss rule; 0: the general path */
    row_table *tab;              /* the row table, or NULL */
    const double *ut, *g2;       /* the plan's mapped depths at the table's level and packed 2 x 2 Gauss points, or NULL */
    const double *gz2;           /* deep water's shared table: the plan's depths of the 2 x 2 Gauss points, or NULL */
    long calls;                  /* Green-function evaluations outside the table */
} row_pass;

/* Columns per block of the row pass, and the largest whole-panel Gauss rule whose points are
 * mapped to the table's coordinates with the block. */
enum { ROW_BLOCK = 64, ROW_GAUSS_MAPPED = 3 };

/* The rule of every pair (rp->rule), and the points the row's pairs need (*points, for the
 * table's budget) and the reach of the panels from the field point (*R2 the largest squared
 * horizontal distance of a centroid, *tmax the deepest centroid, *rmax the largest radius) when
 * the table is wanted. */
static inline __attribute__((always_inline)) void row_rules(row_pass *rp, int want_table, long *points, double *R2,
                                                            double *tmax, double *rmax)
{
    const gf_panel_green *pg = rp->pg;
    for (int j = 0; j < rp->n; j++) {
        gf_panel_brief bj;
        if (!rp->brief) gf_panel_brief_init(rp->panel + j, &bj);
        const gf_panel_brief *p = rp->brief ? rp->brief + j : &bj;
        int one = one_point_ok(pg, p, rp->x, rp->sx, rp->sy, rp->sz, rp->has_len, rp->has_log, rp->has_kd,
                               rp->finite_depth);
        int ng = one ? 0 : gauss_order(pg, p, rp->x, pg->tol);
        rp->rule[j] = one ? 255 : (unsigned char)ng;
        *points += one ? 1 : ng * ng;
        if (want_table) {
            const double *c = p->centroid;
            double ex = c[0] - rp->xc[0], ey = c[1] - rp->xc[1];
            double r2 = ex * ex + ey * ey, tj = -below_surface(c[2]), rj = p->radius;
            *R2 = r2 > *R2 ? r2 : *R2;
            *tmax = tj > *tmax ? tj : *tmax;
            *rmax = rj > *rmax ? rj : *rmax;
        }
    }
}

/* The mapped table coordinates of the points of columns j0 .. j1 - 1 (straight-line code whose
 * square roots and logarithms overlap from one column to the next): each point's t (the plan's,
 * else mapped here) and horizontal offset, then R and its mapped u four points at a time; into
 * mapb (centroids of the one-point pairs) and mapg (the Gauss points of the others). */
static inline __attribute__((always_inline)) void row_block_map(const row_pass *rp, int j0, int j1,
                                                                double (*mapb)[5],
                                                                double (*mapg)[ROW_GAUSS_MAPPED * ROW_GAUSS_MAPPED][5])
{
    const row_table *tab = rp->tab;
    const double *ut = rp->ut, *g2 = rp->g2, *gz2 = rp->gz2;
    enum { MAXP = ROW_BLOCK * (1 + ROW_GAUSS_MAPPED * ROW_GAUSS_MAPPED) };
    double pex[MAXP + 3], pey[MAXP + 3], pR[MAXP + 3], pu[MAXP + 3], *dst[MAXP];
    /* deep water's shared table: T = tz + t of every point, mapped four at a time below */
    double pT[MAXP + 3], pT0[MAXP + 3], pTR[MAXP + 3], pTu[MAXP + 3];
    const int deep = tab->deep;
    const double tz = tab->tz;
    int np = 0;
    for (int j = j0; j < j1; j++) {
        const int ng = rp->rule[j];
        if (ng == 255) {
            const double *c = rp->brief ? rp->brief[j].centroid : rp->panel[j].centroid;
            double *m = mapb[j - j0];
            if (deep) pT[np] = tz - below_surface(c[2]);
            else m[1] = ut ? ut[(size_t)j * PLAN_POINTS] : axis_map(&tab->at, -below_surface(c[2]));
            pex[np] = m[2] = c[0] - tab->xc[0];
            pey[np] = m[3] = c[1] - tab->xc[1];
            dst[np++] = m;
        } else if (ng == 2 && (ut || (deep && gz2))) {
            /* the 2 x 2 Gauss points, from the plan */
            const double *q2 = g2 + 12 * (size_t)j;
            for (int k = 0; k < 4; k++) {
                double *m = mapg[j - j0][k];
                if (deep) pT[np] = tz - below_surface(gz2[4 * (size_t)j + (size_t)k]);
                else m[1] = ut[(size_t)j * PLAN_POINTS + 1 + (size_t)k];
                pex[np] = m[2] = q2[3 * k] - tab->xc[0];
                pey[np] = m[3] = q2[3 * k + 1] - tab->xc[1];
                dst[np++] = m;
            }
        } else if (ng >= 1 && ng <= ROW_GAUSS_MAPPED) {
            /* the whole-panel Gauss points (2 x 2 without a plan, 1 x 1, 3 x 3) */
            const double(*pt)[4] = gf_panel_gauss_points(rp->panel + j, ng);
            for (int k = 0; k < ng * ng; k++) {
                double *m = mapg[j - j0][k];
                if (deep) pT[np] = tz - below_surface(pt[k][2]);
                else m[1] = axis_map(&tab->at, -below_surface(pt[k][2]));
                pex[np] = m[2] = pt[k][0] - tab->xc[0];
                pey[np] = m[3] = pt[k][1] - tab->xc[1];
                dst[np++] = m;
            }
        }
    }
    for (int q = np; q < ((np + 3) & ~3); q++) pex[q] = pey[q] = pT[q] = 0.0;
    for (int q = 0; q < np; q += 4) axis_map4(&tab->ar, pex + q, pey + q, pR + q, pu + q);
    if (deep) {
        /* (T >= 0, so sqrt(T^2 + 0) is T itself: axis_map4 maps it as a distance) */
        for (int q = 0; q < ((np + 3) & ~3); q++) pT0[q] = 0.0;
        for (int q = 0; q < np; q += 4) axis_map4(&tab->at, pT + q, pT0 + q, pTR + q, pTu + q);
        for (int q = 0; q < np; q++) dst[q][1] = pTu[q];
    }
    for (int q = 0; q < np; q++) {
        dst[q][0] = pu[q] + 2.0;
        dst[q][4] = pR[q];
    }
}

/* A one-point pair (column j, panel p): S = A G(x, c), D = A n . grad_xi G at the centroid c,
 * from the table (m: c's mapped coordinates), else one Green-function call with the roles
 * swapped (outside the table or too near the image point). */
static inline __attribute__((always_inline)) int row_one_point(row_pass *rp, int j, const gf_panel_brief *p,
                                                               const double m[5], double complex *S,
                                                               double complex *D, gf_error *err)
{
    const double *c = p->centroid;
    if (rp->tab && row_table_panel(rp->tab, (const double(*)[5])m, 1, &p->area, p->normal, S + j, D + j))
        return GF_OK;
    double complex g, dg[3] = {0, 0, 0};
    double xi[3] = {c[0], c[1], below_surface(c[2])};
    const double *xc = rp->xc;
    int rc = gf_green_eval(rp->pg->green, xi, xc, GF_GREEN_WAVE, &g, dg);
    if (rc)
        return GF_ERROR(err, rc, "panel integrals: Green function failed at x (%g, %g, %g), xi (%g, %g, %g)", xc[0],
                        xc[1], xc[2], xi[0], xi[1], xi[2]);
    rp->calls++;
    S[j] = p->area * g;
    D[j] = p->area * (p->normal[0] * dg[0] + p->normal[1] * dg[1] + p->normal[2] * dg[2]);
    return GF_OK;
}

/* A pair (column j, panel p) on gf_panel_quadrature's next choice, the whole panel's ng x ng
 * Gauss rule, chosen from the brief's prepared shape by the same function and its points
 * evaluated here as quad_point_global does with the kernel influence_wave_with would pass (the
 * table, else wave_kernel): the same numbers without the general path's per-pair set-up.
 * mg: the points' mapped coordinates (ng <= ROW_GAUSS_MAPPED). */
static inline __attribute__((always_inline)) int row_gauss(row_pass *rp, int j, const gf_panel_brief *p, int ng,
                                                           const double (*mg)[5], double complex *S,
                                                           double complex *D, gf_error *err)
{
    const gf_panel *pj = rp->panel + j;
    row_table *tab = rp->tab;
    int rc = GF_OK;
    if (tab && ng <= ROW_GAUSS_MAPPED) {
        double w[ROW_GAUSS_MAPPED * ROW_GAUSS_MAPPED];
        if (ng == 2 && (rp->ut || rp->gz2))
            for (int k = 0; k < 4; k++) w[k] = rp->g2[12 * (size_t)j + 3 * k + 2];
        else {
            const double(*pt)[4] = gf_panel_gauss_points(pj, ng);
            for (int k = 0; k < ng * ng; k++) w[k] = pt[k][3];
        }
        if (row_table_panel(tab, mg, ng * ng, w, p->normal, S + j, D + j))
            return GF_OK;
    }
    const double(*pt)[4] = gf_panel_gauss_points(pj, ng);
    double complex sacc = 0, dacc = 0;
    for (int k = 0; k < ng * ng; k++) {
        double complex g = 0, dgx[3] = {0, 0, 0}, dg[3] = {0, 0, 0};
        int got = 0;
        if (tab && ng <= ROW_GAUSS_MAPPED) {
            got = row_table_lookup_mapped(tab, mg[k], &g, dg);
        } else if (tab) {
            const double xi[3] = {pt[k][0], pt[k][1], below_surface(pt[k][2])};
            got = row_table_lookup(tab, xi, &g, dg);
        }
        if (!got) {
            rc = wave_kernel((void *)rp->pg, rp->x, pt[k], GF_PANEL_NEED_S | GF_PANEL_NEED_D, &g, dgx, dg, err);
            if (rc) break;
            if (tab) tab->calls++;
        }
        const double w = pt[k][3];
        sacc += w * g;
        dacc += w * (pj->normal[0] * dg[0] + pj->normal[1] * dg[1] + pj->normal[2] * dg[2]);
    }
    if (!tab) rp->calls += ng * ng;
    S[j] = sacc;
    D[j] = dacc;
    return rc;
}

/* A pair (column j) on the general path: gf_panel_influence_wave, with the table's kernel when
 * there is a table. */
static inline __attribute__((always_inline)) int row_general(row_pass *rp, int j, double complex *S, double complex *D,
                                                             gf_error *err)
{
    gf_panel_influence_result r;
    const int need = GF_PANEL_NEED_S | GF_PANEL_NEED_D;
    int rc = rp->tab ? influence_wave_with(rp->pg, rp->panel + j, rp->x, need, table_kernel, rp->tab, &r, err)
                     : gf_panel_influence_wave(rp->pg, rp->panel + j, rp->x, need, &r, err);
    if (rc) return rc;
    if (!rp->tab) rp->calls += r.npoint;
    S[j] = r.S;
    D[j] = r.D;
    return GF_OK;
}

/* gf_panel_influence_wave for one field point and n panels: the same numbers, without the
 * per-pair overhead of the general path where it can be avoided. Most pairs of a ship mesh
 * take the one-point rule at the area centroid (gf_panel_quadrature's first test); for those
 * the test is evaluated here from the packed panel data with the shared distance to the
 * singular point (the image of x above z = 0, which is also the point the log weight is
 * measured from), the exponential of the log weight only when the test with the weight's
 * upper bound 1 fails and the exact weight could still pass it (the test is monotone in the
 * weight), and one Green-function call with the roles swapped (reciprocity, as wave_kernel).
 * The others go through the general path. Without pg->row_table: identical results to calling
 * gf_panel_influence_wave per panel. With it, the Green-function values at the centroids and at
 * the general path's quadrature points come from the row table where it is valid; a plan
 * (gf_panel_row_plan_alloc of the same pg and panels, else NULL) gives the same numbers sooner. */
/* (built twice, for x86-64-v3 (AVX2) and the baseline, the loader picking the one the CPU
 * runs: the four-lane lookups above, and the steps above always inlined so that each build
 * has its own. No FMA contraction in ISO C mode (-std=c11), so both give the same numbers.) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(GF_NO_TARGET_CLONES)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
int gf_panel_influence_wave_row(const gf_panel_green *pg, const gf_panel *panel, const gf_panel_brief *brief, int n,
                                const gf_panel_row_plan *plan, const double x[3], double complex *S,
                                double complex *D, long *npoint, gf_error *err)
{
    if (!isfinite(pg->depth) && !(pg->K > 0.0 && isfinite(pg->K))) {
        for (int j = 0; j < n; j++) S[j] = D[j] = 0;
        if (npoint) *npoint = 0;
        return GF_OK;
    }
    row_pass rp = {.pg = pg, .panel = panel, .brief = brief, .n = n, .x = x};
    rp.has_log = pg->K > 0.0 && isfinite(pg->K);
    rp.has_kd = rp.has_log && pg->k0 > 0.0 && isfinite(pg->k0);
    rp.has_len = isfinite(pg->length) && pg->length > 0.0;
    rp.sx = x[0], rp.sy = x[1], rp.sz = -x[2];
    rp.xc[0] = x[0], rp.xc[1] = x[1], rp.xc[2] = below_surface(x[2]);
    rp.finite_depth = isfinite(pg->depth);
    const int want_table = pg->row_table && rp.has_kd && n >= 64;
    /* First the rule of every pair, and the points the row's pairs need */
    rp.rule = gf_malloc((size_t)(n > 0 ? n : 1), 1, err);
    if (!rp.rule) return err->code;
    double R2 = 0.0, tmax = 0.0, rmax = 0.0;
    long points = 0;
    row_rules(&rp, want_table, &points, &R2, &tmax, &rmax);
    /* the row table, when it needs at most half as many nodes as the row's pairs have points
     * (quadrature points lie within a panel radius of the centroid) */
    row_table tb;
    const int shared = want_table && plan && plan->deep.T && plan->panel == panel && plan->n == n && plan->k0 == pg->k0;
    if (shared) {
        /* deep water: the plan's table, seen from this row's field point */
        tb = plan->deep;
        memcpy(tb.xc, rp.xc, sizeof tb.xc);
        tb.tz = -rp.xc[2];
        tb.lookups = tb.calls = 0;
        rp.tab = &tb;
        rp.g2 = plan->gauss2;
        rp.gz2 = plan->gz2;
    } else if (want_table) {
        int ok = row_table_build(&tb, pg, rp.xc, sqrt(R2) + rmax, tmax + rmax, points / 2, err);
        if (ok < 0) {
            free(rp.rule);
            return err->code;
        }
        if (ok) rp.tab = &tb;
    }
    /* the plan's mapped depths, when it was made for these panels at this frequency */
    if (rp.tab && plan && plan->panel == panel && plan->n == n && plan->k0 == pg->k0 && rp.tab->level < plan->nlevel) {
        rp.ut = plan->ut + (size_t)rp.tab->level * (size_t)n * PLAN_POINTS;
        rp.g2 = plan->gauss2;
    }
    /* By blocks of columns: first the mapped table coordinates of the block, then the table
     * stencils and the other paths. */
    int rc = GF_OK;
    for (int j0 = 0; j0 < n && !rc; j0 += ROW_BLOCK) {
        const int j1 = j0 + ROW_BLOCK < n ? j0 + ROW_BLOCK : n;
        double mapb[ROW_BLOCK][5], mapg[ROW_BLOCK][ROW_GAUSS_MAPPED * ROW_GAUSS_MAPPED][5];
        if (rp.tab) row_block_map(&rp, j0, j1, mapb, mapg);
        for (int j = j0; j < j1 && !rc; j++) {
            gf_panel_brief bj;
            if (!brief) gf_panel_brief_init(panel + j, &bj);
            const gf_panel_brief *p = brief ? brief + j : &bj;
            const int ng = rp.rule[j];
            if (ng == 255)
                rc = row_one_point(&rp, j, p, mapb[j - j0], S, D, err);
            else if (ng > 0)
                rc = row_gauss(&rp, j, p, ng, (const double(*)[5])mapg[j - j0], S, D, err);
            else
                rc = row_general(&rp, j, S, D, err);
        }
    }
    free(rp.rule);
    long calls = rp.calls;
    if (rp.tab) {
        calls += rp.tab->calls;
        if (!shared) row_table_free(rp.tab);
    }
    if (rc) return rc;
    if (npoint) *npoint = calls;
    return GF_OK;
}

void gf_panel_brief_init(const gf_panel *p, gf_panel_brief *b)
{
    memcpy(b->centroid, p->centroid, sizeof b->centroid);
    memcpy(b->normal, p->normal, sizeof b->normal);
    b->area = p->area;
    b->radius = p->radius;
    /* the expression of centroid_rule_ok (panel_integrals.c), to the last bit */
    b->m2 = (p->second_moment[0][0] + p->second_moment[1][1] + p->second_moment[2][2]) / p->area;
    b->m1 = p->moment_max / p->area;
    gf_panel_gauss_shape_init(p, &b->gauss);
}
