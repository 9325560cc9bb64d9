/* Observed order of convergence from three solutions on refined meshes (Richardson
 * extrapolation), for `gyroflume converge`. Kernel: no I/O.
 *
 * Model: f(h) = f0 + C h^p for panel size h. With three sizes h_c > h_m > h_f and values
 * f_c, f_m, f_f the differences e_cm = f_m - f_c and e_mf = f_f - f_m satisfy
 *     e_cm / e_mf = (h_c^p - h_m^p) / (h_m^p - h_f^p),                                   (1)
 * which for a constant ratio r = h_c/h_m = h_m/h_f is r^p, p = ln(e_cm/e_mf) / ln r
 * (Richardson 1911; Roache 1998, "Verification and Validation in Computational Science",
 * ch. 5). For unequal ratios (1) is solved for p by bisection (its right side increases
 * with p). Then (with r_f = h_m/h_f)
 *     f0 = f_f + e_mf / (r_f^p - 1)                      (extrapolated value)
 *     GCI_fine = 1.25 |e_mf / f_f| / (r_f^p - 1)          (Roache's grid convergence index,
 *                                                          safety factor 1.25 for 3 meshes)
 * The order is defined only for monotone convergence (e_cm e_mf > 0 and |e_mf| < |e_cm|
 * for equal ratios); oscillatory or diverging sequences are reported as such, with NaN order. */
#ifndef GF_CONVERGENCE_H
#define GF_CONVERGENCE_H

typedef enum gf_richardson_status {
    GF_RICHARDSON_MONOTONE = 0,    /* order, extrapolation and GCI defined */
    GF_RICHARDSON_CONVERGED = 1,   /* the two finest agree to round-off: nothing left to estimate */
    GF_RICHARDSON_OSCILLATORY = 2, /* differences change sign: no order */
    GF_RICHARDSON_DIVERGENT = 3,   /* differences grow (p <= 0, or out of (0, 30)): no order */
    GF_RICHARDSON_BAD_INPUT = 4    /* sizes not strictly decreasing and positive, or values not finite */
} gf_richardson_status;

typedef struct gf_richardson {
    int status;          /* gf_richardson_status */
    double order;        /* observed order p (-), NaN unless MONOTONE */
    double extrapolated; /* f0 (same unit as f), NaN unless MONOTONE */
    double gci_fine;     /* grid convergence index of the finest value (fraction, not %), NaN unless MONOTONE */
    double rel_change;   /* |f_f - f_m| / |f_f| between the two finest (fraction); NaN if f_f = 0 */
} gf_richardson;

/* h[3] panel sizes, coarse to fine (strictly decreasing, > 0); f[3] the values on them. */
void gf_richardson_estimate(const double h[3], const double f[3], gf_richardson *r);
const char *gf_richardson_status_name(int status);

#endif
