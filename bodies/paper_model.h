/* The seed paper's own roll model (Li et al. 2022, Section 4, Eqs. 6, 8 and 13), as printed:
 *
 *   (I + J) phi'' + K phi' + D h phi + J_R theta beta' cos(beta) = D h alpha_m0 sin(w t)
 *   beta' = gamma alpha phi' - chi beta          (while the gyro is on; beta = 0 before)
 *
 * gamma by level of the windowed maximum roll rate (Tables 3 and 4, ordering as in
 * bodies/controller.c), gyro on from 100 s to 200 s, T = 3.0 s, phi = phi' = beta = 0 at t = 0.
 * Fixed-step classical RK4 (step params.dt, default 0.005 s; halving it changes the Table 5
 * metrics by < 1e-4 relative). The gain level is updated at every step from the stored roll
 * rates of the last `window` seconds (a sliding maximum) and held over the step.
 *
 * The paper's gaps and our decisions (also in the report):
 *  - theta, the spin rate: printed "(rad/s)"; 2000 r/min = 209.44 rad/s gives J_R theta =
 *    267 kN m s (Table 1). spin_units = GF_PAPER_SPIN_RAD_S uses that; GF_PAPER_SPIN_RPM_AS_RAD_S
 *    uses the r/min number as if it were rad/s (J_R theta = 2.55e6), 9.55 x stronger, which is
 *    what Table 5 needs.
 *  - D, "the weight of ship and gyrostabilizer": 348 GT is a volume measure, not a weight.
 *    Default D = rho g Cb L B T with L = 32.2 m (LOA, the only length given), B = 9.1 m,
 *    T = 3.8 m and Cb = 0.45 referred to LOA (a harbour tug's Cb of about 0.5 on a waterline
 *    length of about 0.9 LOA); V = 501 m^3, D = 5.04 MN. Override with params.displacement.
 *    This gives C44 = D h = 5.30e6 N m/rad and a roll period 2 pi sqrt((I+J)/C44) = 4.20 s.
 *  - alpha_m0, "maximum significant wave slope" of a regular wave of height H and period T:
 *    alpha_m0 = r k H / 2 with k from the linear dispersion relation w^2 = g k tanh(k d)
 *    (deep water k = w^2/g when depth is infinite; at T = 3 s and the paper's 16 m depth the
 *    two agree to 1.2e-6) and r an effective-slope reduction factor, default 1 (none: the paper
 *    names no reduction).
 *  - the amplitude metric of Table 5: the mean of |phi| at every local extremum of phi in
 *    0-100 s (Phi_B, gyro off) and 100-200 s (Phi_A, gyro on); R = (Phi_B - Phi_A) / Phi_B
 *    (Eq. 14). The first interval contains the start-up transient from rest.
 *  - the window tau of Eq. 11: default 1.1 x the model's own roll period.
 *
 * Results against Table 5 (tests/test_paper_model.c; H = 0.5 / 1.5 / 2.5 m):
 *  printed (rad/s), slope k H/2:    Phi_B 7.49 / 22.5 / 37.4 deg, R 16.9 / 10.4 / 10.4 %
 *    (the printed slope rolls the ship 2.7x more than Table 5, and above phi'_4 = 0.503 rad/s
 *    the paper's own level 0 switches the gyro off);
 *  slope factor r = 0.367 (calibrated so that Phi_B(0.5 m) = 2.75 deg):
 *    printed (rad/s):               R 45.9 / 16.7 / 12.7 %
 *    rpm_as_rad_s:                  Phi_A 0.34 / 3.86 / 9.62 deg, R 87.6 / 53.1 / 30.0 %
 *  Table 5:                         Phi_A 0.47 / 2.57 / 5.45 deg, R 82.9 / 68.6 / 45.3 %.
 *  Table 5's Phi_B is not linear in H (2.75 / 8.19 / 9.98 deg) although the gyro-off model is,
 *  so its 2.5 m row cannot be matched by any parameter choice of the printed equations. */
#ifndef GF_PAPER_MODEL_H
#define GF_PAPER_MODEL_H

#include "bodies/controller.h"
#include "solver/base/status.h"

typedef enum gf_paper_spin_units {
    GF_PAPER_SPIN_RAD_S = 0,        /* theta = spin_rpm * 2 pi / 60 (the printed physics) */
    GF_PAPER_SPIN_RPM_AS_RAD_S = 1  /* theta = spin_rpm taken as rad/s (the reading that matches Table 5) */
} gf_paper_spin_units;

typedef struct gf_paper_params {
    double roll_inertia;   /* I + J, kg m^2: total roll inertia (Table 2: 2,370,000) */
    double damping;        /* K, N m s/rad: linear roll damping (Table 2: 53,360) */
    double displacement;   /* D, N: weight of ship and gyro (see header; 0 = from dimensions) */
    double length, breadth, draft; /* m: for D when displacement = 0 (32.2, 9.1, 3.8) */
    double block_coefficient;      /* -: Cb on length (0.45) */
    double rho, g;         /* kg/m^3, m/s^2 */
    double gm;             /* h, m: metacentric height (Table 2: 1.052) */
    double spin_inertia;   /* J_R, kg m^2 (Table 1: 1275) */
    double spin_rpm;       /* n, r/min (Table 1: 2000) */
    int spin_units;        /* gf_paper_spin_units */
    double wave_height;    /* H, m: regular wave height */
    double wave_period;    /* T, s (3.0) */
    double depth;          /* m: water depth for the wavenumber (INFINITY = deep) */
    double slope_factor;   /* r, -: effective wave slope factor (1) */
    double alpha, chi;     /* -, 1/s: Eq. 8 (9.545, 1.2) */
    double gamma[GF_PAPER_LEVELS];              /* Table 3/4 gains, level 0..4 */
    double rate_threshold[GF_PAPER_LEVELS - 1]; /* rad/s: phi'_1..phi'_4 */
    double window;         /* s: tau of Eq. 11; 0 = 1.1 x roll period */
    double gyro_on, gyro_off; /* s: the gyro works for gyro_on <= t < gyro_off (100, 200) */
    double duration;       /* s: simulated time (200) */
    double dt;             /* s: RK4 step (0.005) */
    double metric_split;   /* s: Phi_B over [0, split], Phi_A over [split, duration] (100) */
} gf_paper_params;

typedef struct gf_paper_result {
    int nt;                /* samples (one per step) */
    double *t;             /* [nt] s */
    double *phi;           /* [nt] rad */
    double *phi_dot;       /* [nt] rad/s */
    double *beta;          /* [nt] rad */
    double *beta_dot;      /* [nt] rad/s */
    double *moment;        /* [nt] N m: gyro moment on the ship, -J_R theta beta' cos(beta) */
    int *level;            /* [nt] control level 0..4 (-1 while the gyro is off) */
    /* summary */
    double H;              /* N m s: J_R theta as used */
    double displacement;   /* N: D as used */
    double wave_slope;     /* rad: alpha_m0 as used */
    double wavenumber;     /* 1/m */
    double roll_period;    /* s: 2 pi sqrt((I+J) / (D h)) */
    double window;         /* s: tau as used */
    double phi_b;          /* rad: mean peak amplitude over [0, split] */
    double phi_a;          /* rad: mean peak amplitude over [split, duration] */
    double anti_roll;      /* -: (phi_b - phi_a) / phi_b */
    double beta_max;       /* rad: max |beta| */
    double steady_amplitude_off; /* rad: analytic steady amplitude without gyro, D h alpha / |C - (I+J) w^2 + i K w| */
} gf_paper_result;

/* The paper's values (Tables 1-4, Section 4.2) with the decisions of the header. */
void gf_paper_params_default(gf_paper_params *p);
/* Effective quantities (no simulation): D, alpha_m0, k, H. */
int gf_paper_model_derived(const gf_paper_params *p, double *D, double *alpha_m0, double *k, double *H,
                           gf_error *err);
/* Run the model; res is filled (free with gf_paper_result_free). */
int gf_paper_model_run(const gf_paper_params *p, gf_paper_result *res, gf_error *err);
void gf_paper_result_free(gf_paper_result *res);



#endif
