/* A synthetic frequency-domain model with closed-form radiation memory, for testing and
 * benchmarking the time domain without a BEM run. It is NOT a hull: each mode's retardation
 * function is a sum of damped second-order terms,
 *     K^_i(s) = sum_q k_q s / (s^2 + 2 zeta_q w_q s + w_q^2)                         (1)
 * so that (time factor exp(+i w t), K^(jw) = B + j w (A - A_inf)):
 *     B_i(w) = sum_q k_q 2 zeta_q w_q w^2 / |D_q|^2 >= 0 (passive),
 *     A_i(w) = A_inf,i + sum_q k_q (w_q^2 - w^2) / |D_q|^2,  D_q = w_q^2 - w^2 + 2 j zeta_q w_q w,
 *     K_i(t) = sum_q k_q exp(-zeta_q w_q t) (cos(w_d t) - zeta_q w_q / w_d sin(w_d t)),
 *              w_d = w_q sqrt(1 - zeta_q^2).
 * Excitation per unit amplitude: X_i(w) = x_i exp(-(w / w_x)^2) exp(-j w tau_i). */
#ifndef GF_TD_ANALYTIC_H
#define GF_TD_ANALYTIC_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"

#define GF_ANALYTIC_TERMS 2

typedef struct gf_analytic_mode {
    double mass;           /* rigid-body mass or inertia (kg, kg m^2) */
    double restoring;      /* C_ii (N/m, N m/rad) */
    double added_mass_inf; /* A_inf,ii */
    double k[GF_ANALYTIC_TERMS];     /* gains k_q of (1) (N/m/s^... ); 0 = term unused */
    double zeta[GF_ANALYTIC_TERMS];  /* damping ratios zeta_q (-), < 1 */
    double omega0[GF_ANALYTIC_TERMS];/* natural frequencies w_q (rad/s) */
    double x;              /* excitation magnitude at w = 0 (N/m, N m/m) */
    double tau;            /* excitation phase lag per rad/s (s) */
} gf_analytic_mode;

typedef struct gf_analytic_ship {
    gf_analytic_mode mode[6]; /* surge .. yaw */
    double omega_x;           /* excitation roll-off frequency w_x (rad/s) */
    int nfreq;                /* number of table frequencies */
    double omega_min, omega_max; /* table range (rad/s) */
    double heading;           /* the one heading of the table (deg) */
} gf_analytic_ship;

/* Build the table (has_limits = 1: A_inf and A(0) exact). */
int gf_analytic_hydro(const gf_analytic_ship *s, gf_hydro **out, gf_error *err);
/* Closed forms of (1) for mode i. */
double _Complex gf_analytic_K_hat(const gf_analytic_ship *s, int i, double omega);
double gf_analytic_K(const gf_analytic_ship *s, int i, double t);
/* A ship-like default: 32 m tug-sized numbers (roll period ~3.8 s). */
void gf_analytic_ship_default(gf_analytic_ship *s);

#endif
