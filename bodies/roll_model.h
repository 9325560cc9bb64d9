/* Roll-only ship with gyrostabilisers and a controller: a small time-domain model for
 * tests and for comparing controllers before the 6-DOF Cummins integrator (solver/td) runs.
 *
 *   I phi'' + B1 phi' + B2 |phi'| phi' + C f(phi) = M_wave(t) + sum_gyros M_x
 *   f(phi) = phi (linear) or sin(phi) (restoring_nonlinear),
 *   M_wave(t) = sum_i a_i cos(w_i t + e_i),
 * each gyro by gf_gyro_derivative with ship rates (p, q, r) = (phi', 0, 0), the controller
 * sampled every 1/rate s with a zero-order hold (bodies/controller.h). Fixed-step classical
 * RK4; the controller samples at step boundaries, so dt must divide the controller period
 * (checked). No radiation memory: I includes a constant added inertia, B1 the damping. */
#ifndef GF_ROLL_MODEL_H
#define GF_ROLL_MODEL_H

#include "bodies/controller.h"
#include "bodies/gyro.h"
#include "solver/base/status.h"

typedef struct gf_roll_model {
    double inertia;              /* kg m^2: roll inertia including added inertia (> 0) */
    double damping_linear;       /* N m s/rad: B1 */
    double damping_quadratic;    /* N m s^2/rad^2: B2 */
    double restoring;            /* N m/rad: C44 = rho g V GM */
    int restoring_nonlinear;     /* 1: C sin(phi) instead of C phi */
    int ncomponent;              /* number of wave-moment components */
    const double *moment_amp;    /* [ncomponent] N m: a_i */
    const double *moment_freq;   /* [ncomponent] rad/s: w_i */
    const double *moment_phase;  /* [ncomponent] rad: e_i */
    int ngyro;                   /* number of gyros (0..8) */
    const gf_gyro_params *gyro;  /* [ngyro] */
    const char *controller;      /* strategy name (NULL: "free"); one controller instance per gyro */
    gf_controller_params ctrl;   /* its parameters */
    double phi0, phi_dot0;       /* rad, rad/s: initial roll and roll rate */
    double dt;                   /* s: RK4 step */
    double duration;             /* s: simulated time */
} gf_roll_model;

#define GF_ROLL_MAX_GYRO 8

typedef struct gf_roll_result {
    int nt;              /* number of samples (one per step, t = 0 .. duration) */
    double *t;           /* [nt] s */
    double *phi;         /* [nt] rad */
    double *phi_dot;     /* [nt] rad/s */
    double *beta;        /* [nt] rad: precession angle of gyro 0 (0 without gyros) */
    double *beta_dot;    /* [nt] rad/s: its rate */
    double *tau;         /* [nt] N m: its total gimbal torque */
    double *energy;      /* [nt] J: 1/2 I phi'^2 + C (1 - cos phi or phi^2/2) + sum (1/2 I_g b'^2 + stop spring energy) (no spin energy) */
    double *dissipated;  /* [nt] J: work taken out by ship damping and the non-conservative gimbal torques (damper, brake, stop damper, actuator), integrated */
    double *wave_work;   /* [nt] J: work of the wave moment, integrated */
    int *level;          /* [nt] controller level of gyro 0 (paper law; -1 otherwise) */
    double beta_max;     /* rad: max |b| over all gyros and the run */
    double tau_max;      /* N m: max |tau| */
} gf_roll_result;

int gf_roll_model_run(const gf_roll_model *m, gf_roll_result *res, gf_error *err);
void gf_roll_result_free(gf_roll_result *res);

/* Mean amplitude of a record between t0 and t1: the mean of |x| at the local extrema
 * (maxima and minima) of x inside [t0, t1] (the paper's "average roll amplitude";
 * Eq. 14 and Table 5). Returns NAN if there is no extremum. Also the count if n != NULL. */
double gf_mean_peak_amplitude(const double *t, const double *x, int nt, double t0, double t1, int *n);

#endif
