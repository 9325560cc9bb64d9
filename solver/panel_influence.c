/* (d) Panel integrals of a complete gf_green: the Rankine terms exactly (images by
 * reflection), the wave part by adaptive Gauss quadrature (see panel_integrals.h). */
#include "solver/panel_integrals.h"

#include <math.h>
#include <string.h>

#include "solver/green.h"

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
     * subtracted ones): 1/r-type poles at least 2h - |z| - |zeta| from the field point, which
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
    double xc[3] = {x[0], x[1], fmin(x[2], 0.0)}, xic[3] = {xi[0], xi[1], fmin(xi[2], 0.0)};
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

int gf_panel_influence_wave(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need,
                            gf_panel_influence_result *out, gf_error *err)
{
    memset(out, 0, sizeof *out);
    /* Deep water at w = 0 and w = inf: G is the Rankine terms alone, no wave part. */
    if (!isfinite(pg->depth) && !(pg->K > 0.0 && isfinite(pg->K))) return GF_OK;
    /* The wave part: log-singular where r1 -> 0, i.e. at the image of x above z = 0; none at the
     * limits w = 0 and w = inf of deep water, and no log term when K = 0. */
    double pole = INFINITY;
    if (isfinite(pg->depth)) {
        /* nearest image not among the Rankine terms: 2h - |z| - |zeta| over the panel (>= 2 (h - draft)) */
        pole = 2.0 * pg->depth - fabs(x[2]) - (fabs(panel->centroid[2]) + panel->radius);
        if (!(pole > 1e-3 * pg->depth)) pole = 1e-3 * pg->depth;
    }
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
    return gf_panel_quadrature(panel, x, wave_kernel, (void *)pg, &rule, need, out, err);
}

/* gf_panel_influence_wave for one field point and n panels: the same numbers, without the
 * per-pair overhead of the general path where it can be avoided. Most pairs of a ship mesh
 * take the one-point rule at the area centroid (gf_panel_quadrature's first test); for those
 * the test is evaluated here from the panel's precomputed data with the shared distance to
 * the singular point (the image of x above z = 0, which is also the point the log weight is
 * measured from), the exponential of the log weight only when the test with the weight's
 * upper bound 1 fails and the exact weight could still pass it (the test is monotone in the
 * weight), and one Green-function call with the roles swapped (reciprocity, as wave_kernel).
 * The others go through gf_panel_influence_wave. Identical results to calling that per panel. */
int gf_panel_influence_wave_row(const gf_panel_green *pg, const gf_panel *panel, int n, const double x[3],
                                double complex *S, double complex *D, long *npoint, gf_error *err)
{
    long calls = 0;
    if (!isfinite(pg->depth) && !(pg->K > 0.0 && isfinite(pg->K))) {
        for (int j = 0; j < n; j++) S[j] = D[j] = 0;
        if (npoint) *npoint = 0;
        return GF_OK;
    }
    const int has_log = pg->K > 0.0 && isfinite(pg->K);
    const int has_kd = has_log && pg->k0 > 0.0 && isfinite(pg->k0);
    const double L = pg->length, tol = pg->tol;
    const int has_len = isfinite(L) && L > 0.0;
    const double sx = x[0], sy = x[1], sz = -x[2]; /* the singular point: x reflected in z = 0 */
    const double xc[3] = {x[0], x[1], fmin(x[2], 0.0)};
    const int finite_depth = isfinite(pg->depth);
    for (int j = 0; j < n; j++) {
        const gf_panel *p = panel + j;
        const double *c = p->centroid;
        double rad = p->radius;
        int one = !(has_len && rad > 0.5 * L);
        if (one) {
            /* the terms in the order of centroid_rule_ok (panel_integrals.c), so that the
             * decision is the same to the last bit */
            double m2 = (p->second_moment[0][0] + p->second_moment[1][1] + p->second_moment[2][2]) / p->area;
            double e = has_len ? 0.5 * m2 / (L * L) : 0.0, qlog = 0.0, epole = 0.0;
            double dx = sx - c[0], dy = sy - c[1], dz = sz - c[2];
            double dist = sqrt(dx * dx + dy * dy + dz * dz);
            if (has_log) {
                if (!(dist >= 2.0 * rad)) one = 0;
                else qlog = 0.5 * m2 * 1.0 / ((dist - rad) * (dist - rad)); /* the log term at weight 1 */
            }
            if (one && finite_depth) {
                double pole = 2.0 * pg->depth - fabs(x[2]) - (fabs(c[2]) + rad);
                if (!(pole > 1e-3 * pg->depth)) pole = 1e-3 * pg->depth;
                if (!(pole >= 2.0 * rad)) one = 0;
                else epole = 0.5 * m2 * 2.0 * pole / ((pole - rad) * (pole - rad) * (pole - rad));
            }
            if (one && !(e + qlog + epole <= tol)) {
                /* the weight's upper bound 1 fails: the exact weight of gf_panel_influence_wave
                 * (< 1 only for k0 d <= 1) */
                one = 0;
                double kd = has_kd ? pg->k0 * (dist + rad) : INFINITY;
                if (has_log && kd <= 1.0) {
                    double w = fmin(1.0, exp(kd) / (0.9 * M_PI * (1.0 - 0.25 * kd * kd)));
                    if (!(w > 0.0)) w = 1.0;
                    one = e + 0.5 * m2 * w / ((dist - rad) * (dist - rad)) + epole <= tol;
                }
            }
        }
        if (one) {
            double complex g, dg[3] = {0, 0, 0};
            double xi[3] = {c[0], c[1], fmin(c[2], 0.0)};
            int rc = gf_green_eval(pg->green, xi, xc, GF_GREEN_WAVE, &g, dg);
            if (rc)
                return GF_ERROR(err, rc, "panel integrals: Green function failed at x (%g, %g, %g), xi (%g, %g, %g)",
                                xc[0], xc[1], xc[2], xi[0], xi[1], xi[2]);
            calls++;
            S[j] = p->area * g;
            D[j] = p->area * (p->normal[0] * dg[0] + p->normal[1] * dg[1] + p->normal[2] * dg[2]);
        } else {
            gf_panel_influence_result r;
            int rc = gf_panel_influence_wave(pg, p, x, GF_PANEL_NEED_S | GF_PANEL_NEED_D, &r, err);
            if (rc) return rc;
            calls += r.npoint;
            S[j] = r.S;
            D[j] = r.D;
        }
    }
    if (npoint) *npoint = calls;
    return GF_OK;
}
