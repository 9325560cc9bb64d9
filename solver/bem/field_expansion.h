/* Cylindrical multipole expansion of Green's representation outside a circle enclosing the body
 * (finite depth), for the far points of solver/bem/field.h. Internal to solver/bem.
 *
 * John's (1950) eigenfunction series of the finite-depth Green function (solver/green/green.c,
 * no 1/(4 pi)), for horizontal distance R > 0:
 *     G = P_0 Z_0(z) Z_0(zeta) H0(k_0 R) + sum_{n>=1} P_n Z_n(z) Z_n(zeta) K0(k_n R),
 *     P_0 = -2 pi i C,  Z_0(z) = cosh k_0(z + h) / cosh k_0 h,  C = k_0^2 / (h (k_0^2 - K^2) + K),
 *     P_n = 4 (k_n^2 + K^2) / (h (k_n^2 + K^2) - K),  Z_n(z) = cos k_n(z + h),  k_n tan k_n h = -K,
 * H0 = H0^(2) (outgoing for exp(+i w t)). About a centre c, with the field point at polar (r, theta)
 * and the source at (rho, alpha), rho < r, Graf's addition theorem (Abramowitz & Stegun 9.1.79,
 * DLMF 10.23(ii); DLMF 10.44(ii) for the modified functions; both checked against the panel sum
 * in tests/test_field.c) gives
 *     H0(k R) = sum_m H_|m|(k r) e^{i m theta} J_|m|(k rho) e^{-i m alpha},
 *     K0(k R) = sum_m K_|m|(k r) e^{i m theta} I_|m|(k rho) e^{-i m alpha},
 * so that 4 pi phi(x) = sum_q [s_q G(x, xi_q) + d_q dG/dn_xi(x, xi_q)] over the panels separates:
 *     phi(x) = sum_n Z_n(z) sum_{m=-M_n}^{M_n} A_{n m} F_{n |m|}(r) e^{i m theta},
 *     A_{n m} = (P_n / 4 pi) sum_panels int [s Z_n(zeta) B_{n m} + d dn(Z_n(zeta) B_{n m})] dS,
 * B_{0 m} = J_|m|(k_0 rho) e^{-i m alpha}, B_{n m} = I_|m|(k_n rho) e^{-i m alpha}; the velocity is
 * the analytic gradient of the same sum. The panel integrals of the coefficients are tensor
 * Gauss-Legendre rules on the panels' bilinear maps, subdivided with the shortest length scale
 * of the kept terms (the expansion is exact; its errors are the truncation and these rules).
 *
 * Truncation (the criterion, for a requested relative accuracy tol): the expansion serves points
 * with r >= r_e = factor R_b (R_b the largest horizontal distance of a panel vertex from c). The
 * terms of order m at r >= r_e fall at least like q^m, q = R_b / r_e, once m exceeds k_n r_e, so a
 * term dropped with magnitude t leaves a tail below t / (1 - q). The field scale of right-hand side
 * r is the root-mean-square of its propagating part on the circle r_e,
 *     Phi_r = |Z_0(0)| (sum_m |A_{0 m r} H_m(k_0 r_e)|^2)^(1/2)   (Parseval),
 * and a term (n, m) is kept when, for some r, |A_{n m r}| |F_{n m}(r_e)| max|Z_n| / (1 - q) >
 * tol Phi_r / (N + 1), N + 1 the number of modes: the dropped terms then sum to at most tol Phi_r
 * at every r >= r_e. Orders are first taken to an a-priori bound (the source bound
 * |J_m(k R_b) H_m(k r_e)| below 1e-3 tol of the m = 0 one, and no more than keeps the Bessel
 * functions of the second kind finite in double), modes to e^{-k_n (r_e - R_b)} below 1e-3 tol. */
#ifndef GF_FIELD_EXPANSION_H
#define GF_FIELD_EXPANSION_H

#include <complex.h>

#include "solver/base/status.h"
#include "solver/panel/panel_integrals.h"

typedef struct gf_field_expansion gf_field_expansion;

/* Coefficients of nr right-hand sides: dip[p][nr] and src[p][nr] the dipole and source strengths
 * of panel p (as 4 pi phi = sum dip D + src S), finite depth h, K = w^2/g, k0 the wavenumber.
 * threads: OpenMP threads of the coefficients (over the modes; the same numbers with any count).
 * GF_EUNSUPPORTED for deep water (the caller then keeps panel-by-panel integration). */
int gf_field_expansion_alloc(const gf_panel *panel, int np, const double complex *dip, const double complex *src,
                             int nr, double depth, double K, double k0, double tol, double factor, int threads,
                             gf_field_expansion **out, gf_error *err);
void gf_field_expansion_free(gf_field_expansion **e);

/* The circle of the expansion for the panels: centre c (the middle of their horizontal extent),
 * R_b the largest horizontal distance of a vertex from c (m); r_e = factor R_b. */
void gf_field_expansion_circle(const gf_panel *panel, int np, double c[2], double *R_b);

/* The number of terms (modes and orders, sum_n (2 M_n + 1)) of the a-priori truncation that
 * gf_field_expansion_alloc would start from with these arguments, without its coefficients: its
 * set-up integrates every term over every panel, about one panel pass a term for one right-hand
 * side, where a point summed panel by panel is one panel pass. -1 where the expansion does not
 * apply (deep water, K out of (0, inf), a bad factor or tolerance) or memory ran out. */
long gf_field_expansion_terms(const gf_panel *panel, int np, double depth, double K, double k0, double tol,
                              double factor);

/* 1 when x is at r >= r_e from the centre (the expansion serves it). */
int gf_field_expansion_covers(const gf_field_expansion *e, const double x[3]);

/* phi[nr] and grad[nr][3] (may be NULL) at x (covered). work: gf_field_expansion_work values. */
void gf_field_expansion_eval(const gf_field_expansion *e, const double x[3], double complex *phi,
                             double complex (*grad)[3], double complex *work);
size_t gf_field_expansion_work(const gf_field_expansion *e);

/* Facts, for tests and reports: modes (1 + evanescent), the largest order, r_e and R_b (m). */
void gf_field_expansion_size(const gf_field_expansion *e, int *nmode, int *mmax, double *r_e, double *R_b);

#endif
