/* Free-surface Green functions of linear water-wave theory, finite and infinite depth.
 *
 * Conventions (the contract): time factor exp(+i w t), K = w^2/g, depth h, z up, free surface
 * z = 0, bed z = -h, field point x = (x, y, z), source xi = (xi, eta, zeta), R the horizontal
 * distance, r = |x - xi|, r1 the distance to the image above the free surface (vertical offset
 * z + zeta), r2 the distance to the image below the bed (vertical offset z + zeta + 2h),
 * k0 tanh(k0 h) = K, C0 = (k0^2 - K^2) / (h (k0^2 - K^2) + K). No 1/(4 pi) factor.
 *
 *   finite depth:  G = 1/r + 1/r2
 *        + 2 PV int_0^inf (k + K) e^{-kh} cosh k(z+h) cosh k(zeta+h) / (k sinh kh - K cosh kh) J0(kR) dk
 *        - 2 pi i C0 cosh k0(z+h) cosh k0(zeta+h) J0(k0 R)
 *   deep water:    G = 1/r + 1/r1 + 2 K PV int_0^inf e^{k(z+zeta)} J0(kR) / (k - K) dk
 *                      - 2 pi i K e^{K(z+zeta)} J0(KR)
 *
 * Limits (the w = 0 and w = inf problems the BEM needs):
 *   K = INFINITY: phi = 0 on z = 0.  Deep: G = 1/r - 1/r1.  Finite depth: G = 1/r + 1/r2
 *        - 2 int_0^inf e^{-kh} cosh k(z+h) cosh k(zeta+h) / cosh(kh) J0(kR) dk (the K -> inf limit
 *        of the integrand; reached as K -> inf wherever z + zeta < 0).
 *   K = 0, deep: G = 1/r + 1/r1 (rigid lid).
 *   K = 0, finite depth (rigid lid and rigid bed): the Neumann Green function of the layer is
 *        defined only up to an additive constant and G(K) diverges like -(1/h) ln K as K -> 0.
 *        We return G0 = lim_{K->0} [G(K) - c(K)], c(K) = -(2/h) (ln(k0 h / 2) + gamma) - i pi / h
 *        (gamma = Euler's constant), i.e. John's (1950) series at K = 0:
 *        G0 = -(2/h) ln(R/h) + (4/h) sum_{n>=1} cos(n pi (z+h)/h) cos(n pi (zeta+h)/h) K0(n pi R/h).
 *        gf_green_k0_constant() returns c(K) so callers can check or undo the shift.
 *
 * Methods (solver/green/green.c): John's (1950) eigenfunction series for R >= R_john; nearer, per-frequency
 * bicubic Hermite tables of the smooth remainders (the wavenumber integrals after the deep-water
 * asymptote is taken out, from a fixed Gauss rule; and the deep-water function L with its
 * logarithmic singularity at the free-surface image subtracted analytically), built in
 * gf_green_alloc (one (R, z + zeta) table holding the integral's part in s1 and L together, one
 * (R, |z - zeta|) table for the part in s2: two lookups per evaluation), also for K = 0 and K = inf
 * (the limits of the integrands, with the nearest source images taken out analytically) and for
 * short waves (the L table then covers k0 R <= 60,
 * k0 |z + zeta| <= 40 and L's large-distance expansion serves beyond). The finite-depth (R, z + zeta)
 * tables hold their part with the propagating mode's real part -2 pi P(s1) Y0(k0 R) (regularised
 * at R = 0) taken out and added back exactly, so they need a wavelength-fine grid only near
 * R = 0 and the free surface. Should a grid ever exceed the
 * set-up budget, direct evaluation of the same integrals (exact to rounding, ~40 us) is the fallback.
 *
 * Accuracy target: |G - G_exact| <= 1e-6 |G|, |grad G - exact| <= 1e-5 |grad G| everywhere
 * except within 1e-6 m of the singular points; never NaN or Inf for finite input. Where G or its
 * gradient (nearly) vanishes the tables hold about 1e-9 (G) and 1e-7 (gradient) of the magnitude of
 * the Rankine terms instead (tests/test_green_eval.c asserts these figures).
 * Evaluation is thread-safe (a gf_green is read-only after gf_green_alloc) and deterministic. */
/* Extremes (every finite input gives a finite result or GF_EINVAL, at a bounded set-up cost):
 *   ranges: finite depth GF_GREEN_DEPTH_MIN <= h <= GF_GREEN_DEPTH_MAX, and 0 < K within
 *        [GF_GREEN_K_MIN, GF_GREEN_K_MAX] besides K = 0 and K = inf; outside, gf_green_alloc refuses.
 *   set-up: tables that would exceed the node budget (K h beyond about 1e4) are not built and the
 *        integrals are evaluated directly (bounded: about 250 k nodes and one L per point).
 *   long waves, K h < GF_GREEN_LONG_KH: within R < 4 h, G(K) = G0 + c(K) (the K -> 0 form above),
 *        whose error O(K h ln(K h)) / h is below 1e-8 / h there, while the integrals at this K lose
 *        digits to cancellation (K h < 1e-12: 1e-8 / h and growing); John's series at this K beyond.
 *   short waves on a deep layer, K h >= GF_GREEN_DEEP_KH: the finite-depth G equals the deep-water
 *        G up to e^{-2 k0 h} (nothing in double) and the bed's part, which is algebraic, not
 *        exponential: ~ (l / h)^2 for points within l of the source's surface image. Points with R,
 *        |z|, |zeta| <= 1e-3 h take the deep-water function (for WAVE less the bed image 1/r2);
 *        farther ones the finite-depth integrals, whose propagating mode loses about 1e-16 k0 h
 *        relative (2h + z + zeta rounds). */
#ifndef GF_GREEN_H
#define GF_GREEN_H
#define GF_GREEN_DEPTH_MIN 1e-100
#define GF_GREEN_DEPTH_MAX 1e100
#define GF_GREEN_K_MIN 1e-100
#define GF_GREEN_K_MAX 1e100
#define GF_GREEN_LONG_KH 1e-10
#define GF_GREEN_DEEP_KH 1e6

#include <complex.h>

#include "solver/base/status.h"

typedef struct gf_green gf_green; /* per (depth, K) set-up; read-only after alloc; thread-safe eval */

/* depth > 0 (m) or INFINITY for deep water; K = w^2/g >= 0 (1/m), or INFINITY.
 * Builds the per-frequency tables (the set-up cost; see tests/bench_green.c). */
gf_green *gf_green_alloc(double depth, double K, gf_error *err);
void gf_green_free(gf_green **g);
/* The same set-up for a caller that evaluates only pairs with horizontal distance R <= reach_R and
 * -(z + zeta) <= reach_t (m; INFINITY for no bound): the tables then span no more than that, so that
 * their set-up cost scales with the body in wavelengths (deep water: instead of 60 x 40 wavelengths)
 * or in depths (finite depth: R <= reach_R and -(z + zeta) <= reach_t, each rounded up to a whole
 * number of the tables' cells (h / 64 or finer), instead of 4 h (R at least h; John's series beyond)
 * and 2 h (the k rule beyond); the nodes are the whole tables' own, so within the reach the values
 * are those of gf_green_alloc to rounding). Points beyond the reach are evaluated directly (deep
 * water, or the k rule) or by John's series, to the same accuracy, slower. reach_R or reach_t = 0:
 * no tables at all (every evaluation direct, about 1000x slower; a set-up of microseconds). */
gf_green *gf_green_alloc_reach(double depth, double K, double reach_R, double reach_t, gf_error *err);
/* The set-up for a caller that expects to evaluate about `points` pairs (the line protocol of
 * `gyroflume green`, a spot check). The tables cost 0.01 to 0.2 s to build (bench_green) and then
 * about 0.1 us a pair; without them a pair costs 10 to 50 us (the k rule and L evaluated directly,
 * exact to rounding) after a set-up of about 0.1 ms. Below GF_GREEN_TABLE_POINTS expected pairs the
 * set-up is the direct one (as gf_green_alloc_reach with a zero reach), from it on gf_green_alloc's. */
#define GF_GREEN_TABLE_POINTS 4096.0
gf_green *gf_green_alloc_points(double depth, double K, double points, gf_error *err);

enum { GF_GREEN_FULL = 0, GF_GREEN_WAVE = 1 };

/* Points closer than this (m) to a singular point count as on it. */
#define GF_GREEN_COINCIDENT 1e-100

/* G and grad_x G (gradient with respect to the FIELD point x) at x for a source at xi.
 * FULL: the complete G above. WAVE: FULL minus the Rankine terms of gf_green_rankine_terms
 * (which the panel integrals integrate exactly); what remains is bounded except for a
 * logarithmic singularity at R = 0, z + zeta = 0 when 0 < K < inf.
 * Points must lie in the fluid: -h <= z, zeta <= 0 (GF_EINVAL otherwise; tiny excursions
 * of 1e-9 h are clamped). At a singular point (r = 0 for FULL, or R = 0 and z = zeta = 0 where
 * the wave part is log-singular) the function returns GF_EINVAL and sets G and dG to 0 (closer than GF_GREEN_COINCIDENT counts as on it).
 * dG may be NULL when only G is wanted. */
int gf_green_eval(const gf_green *g, const double x[3], const double xi[3], int part,
                  double complex *G, double complex dG[3]);

/* G with the gradients with respect to the field point (dG, as gf_green_eval) and to the source
 * point (dGxi = grad_xi G); either may be NULL. In the common finite-depth case (tables, source
 * below z = 0 and above the bed) dGxi costs a few operations more than gf_green_eval; elsewhere it
 * comes from a second evaluation by reciprocity, G(x, xi) = G(xi, x). */
int gf_green_eval_both(const gf_green *g, const double x[3], const double xi[3], int part, double complex *G,
                       double complex dG[3], double complex dGxi[3]);

/* Batch entry point: n pairs (x[i], xi[i]); G[i], dG[i] (dG may be NULL). Returns GF_OK or
 * the first error (the corresponding outputs are 0; the others are still computed). */
int gf_green_eval_many(const gf_green *g, int n, const double (*x)[3], const double (*xi)[3],
                       int part, double complex *G, double complex (*dG)[3]);

typedef struct gf_rankine_term {
    double coef;   /* multiplier of 1/|x - image| (-) */
    double zsign;  /* image vertical coordinate = zsign * zeta + zshift: +1 for the source itself, -1 for a reflection */
    double zshift; /* (m): 0, or -2h for the bed image */
} gf_rankine_term;

/* G_rankine(x, xi) = sum_k coef_k / |x - (xi, eta, zsign_k*zeta + zshift_k)|.
 * e.g. 1/r: (1, +1, 0); free-surface image 1/r1: (+-1, -1, 0); bed image 1/r2: (1, -1, -2h).
 * Writes at most max terms (max >= 3 always suffices); returns the count. */
int gf_green_rankine_terms(const gf_green *g, gf_rankine_term *terms, int max);

/* Facts of the set-up, for callers that adapt quadrature to the wavelength. */
double gf_green_depth(const gf_green *g);      /* h (m), INFINITY for deep water */
double gf_green_K(const gf_green *g);          /* K = w^2/g (1/m) */
double gf_green_wavenumber(const gf_green *g); /* k0 (1/m): k0 tanh(k0 h) = K; K in deep water */
/* c(K) of the K -> 0 finite-depth regularisation above (0 for deep water and K = inf; at K = 0
 * the divergent constant is not representable: returns 0). */
double complex gf_green_k0_constant(const gf_green *g);

#endif
