/* Viscous roll damping: linear, quadratic, and an Ikeda-type component estimate at zero speed.
 *
 * Roll damping moment (about the roll axis, opposing the motion):
 *   M = -B1 phi' - B2 |phi'| phi'
 * B1: linear (N m s/rad; the paper's Table 2 "unit roll damping moment" 53,360),
 * B2: quadratic (N m s^2/rad^2).
 * Equivalent linearisation at roll amplitude phi_a and frequency w (equal dissipation per
 * cycle for phi = phi_a sin w t):  B_eq = B1 + 8/(3 pi) w phi_a B2.
 *
 * Ikeda's component method at zero forward speed (Ikeda, Himeno & Tanaka 1978; Himeno 1981,
 * "Prediction of ship roll damping - state of the art", Univ. Michigan NAME Report 239;
 * ITTC 2011 Recommended Procedure 7.5-02-07-04.5), every component an EQUIVALENT LINEAR
 * damping at (w, phi_a):
 *   friction  B_F  (Kato 1958 as used by Ikeda),
 *   eddy      B_E  (Ikeda 1978, zero speed, Lewis-form section),
 *   bilge keel B_BK = B_BKN (normal force on the keels) + B_BKH (hull pressure they cause),
 *   lift      B_L = 0 at zero speed (proportional to forward speed),
 *   wave      B_W: from the BEM (radiation damping), not here.
 * Approximations (named): the hull is represented by its midship section (a Lewis form from
 * B, d and the midship coefficient), applied over an effective length L_eff = L Cb / Cm (the
 * prismatic length) for the eddy component and over the bilge keel length for the keel
 * components; the keel sits at the bilge at the distance r_b from the roll axis.
 * The quadratic coefficient that reproduces a component linear in phi_a is
 * B2 = B_eq / (8/(3 pi) w phi_a) (gf_roll_damping_quadratic_from_equivalent). */
#ifndef GF_ROLL_DAMPING_H
#define GF_ROLL_DAMPING_H

#include "solver/base/status.h"

typedef struct gf_roll_damping {
    double linear;     /* B1, N m s/rad */
    double quadratic;  /* B2, N m s^2/rad^2 */
} gf_roll_damping;

/* Damping moment on the ship for roll rate phi_dot (rad/s): -B1 phi' - B2 |phi'| phi'. */
double gf_roll_damping_moment(const gf_roll_damping *d, double phi_dot);
/* B_eq = B1 + 8/(3 pi) w phi_a B2. */
double gf_roll_damping_equivalent(const gf_roll_damping *d, double omega, double phi_a);
/* B2 with the same dissipation per cycle as a linear B_eq at (w, phi_a). */
double gf_roll_damping_quadratic_from_equivalent(double B_eq, double omega, double phi_a);

typedef struct gf_ikeda_hull {
    double length;          /* L, m: length between perpendiculars (or waterline) */
    double breadth;         /* B, m */
    double draft;           /* d, m */
    double block_coefficient;   /* Cb */
    double midship_coefficient; /* Cm = sigma of the midship section, A_m / (B d) (< 1) */
    double og;              /* OG, m: roll axis (centre of gravity) BELOW the waterline positive (Ikeda's sign); a G above the waterline is negative */
    double bilge_radius;    /* R_b, m; 0 = Ikeda's estimate R_b = 2 d sqrt(H0 (sigma - 1) / (pi - 4)) limited to d and B/2 */
    double bk_length;       /* l_BK, m: bilge keel length (0 = no keels) */
    double bk_breadth;      /* b_BK, m: bilge keel breadth (height) */
    double rho;             /* kg/m^3 */
    double nu;              /* m^2/s: kinematic viscosity (1.14e-6 at 15 C sea water) */
} gf_ikeda_hull;

typedef struct gf_ikeda_components {
    double friction;        /* B_F, N m s/rad */
    double eddy;            /* B_E */
    double bk_normal;       /* B_BKN */
    double bk_pressure;     /* B_BKH */
    double lift;            /* B_L (0 at zero speed) */
    double total;           /* sum (without wave damping) */
    /* intermediate values for checks and reports */
    double r_f;             /* m: Ikeda's mean radius for friction */
    double wetted_surface;  /* m^2: S_F = L (1.7 d + Cb B) */
    double r_b;             /* m: distance roll axis -> bilge keel */
    double bilge_radius;    /* m: R_b used */
    double eddy_coefficient;/* C_R of the midship section */
    double lewis_a1, lewis_a3; /* Lewis coefficients of the midship section */
} gf_ikeda_components;

/* The tug of the seed paper (Table 2: L 32.2, B 9.1, d 3.8; Cb 0.45 on LOA as in
 * bodies/paper_model.h, Cm 0.85 (assumed), G 0.8 m below the waterline (KG ~ 3.0 m: KM ~ 4.0 m
 * estimated from KB ~ 0.55 d and BM = I_T / V, minus GM 1.052 m), bilge keels 10 m x 0.3 m (the
 * paper modelled keels but gives no size: an assumption), rho 1025, nu 1.14e-6. */
void gf_ikeda_hull_default(gf_ikeda_hull *h);
int gf_ikeda_check(const gf_ikeda_hull *h, gf_error *err);

/* All components at roll frequency w (rad/s) and amplitude phi_a (rad). */
int gf_ikeda_estimate(const gf_ikeda_hull *h, double omega, double phi_a, gf_ikeda_components *c, gf_error *err);

/* Building blocks (public for tests and reports). */
/* Kato's friction damping for a surface S at mean radius r_f (Himeno 1981 Eq. 3.1-3.3):
 * B_F = 4/(3 pi) rho S r_f^3 phi_a w C_f, C_f = 1.328 Re^-1/2 (+ 0.014 Re^-0.114 turbulent
 * correction when turbulent != 0), Re = 0.512 (r_f phi_a)^2 w / nu. */
double gf_ikeda_friction_kato(double rho, double nu, double S, double r_f, double omega, double phi_a, int turbulent);
/* Lewis coefficients (a1, a3) of a section with half-breadth/draft H0 and area coefficient sigma. */
void gf_lewis_coefficients(double H0, double sigma, double *a1, double *a3);
/* Area coefficient of a Lewis section, sigma = pi/4 (1 - a1^2 - 3 a3^2) / ((1 + a3)^2 - a1^2). */
double gf_lewis_sigma(double a1, double a3);
/* Ikeda's eddy-making coefficient C_R of a Lewis section (B, d, sigma, OG, R_b). */
double gf_ikeda_eddy_coefficient(double B, double d, double sigma, double og, double bilge_radius);

#endif
