/* The gyrostabiliser: a flywheel spinning in a gimbal that precesses about the ship's
 * athwartships (y) axis. Physics of ../shared/DESIGN.md "Gyro physics".
 *
 * Geometry. Ship axes x forward, y to port, z up. The gimbal angle b (precession angle)
 * is a rotation about +y; b = 0 puts the spin axis vertical (+z), and in ship axes the
 * spin axis is s = (sin b, 0, cos b). The flywheel's spin angular momentum is H = I_s W s,
 * W the spin rate relative to the gimbal (rad/s), I_s the polar inertia (1275 kg m^2 for
 * the paper's flywheel, Table 1).
 *
 * Equations (omega_ship = (p, q, r) in ship axes, gimbal absolute rate about y = b' + q):
 *   dH/dt = (omega_ship + b' e_y) x H  (H constant in magnitude while the spin is constant)
 *   ship moment about x:  M_x = -H (b' + q) cos b       (the anti-roll moment)
 *   ship moment about z:  M_z = +H (b' + q) sin b
 *   ship moment about y:  M_y = -tau                     (reaction of damper/brake/stops/actuator)
 *   gimbal:               I_g b'' = H (p cos b - r sin b) - I_g q' + tau
 *   spin (spin-up only):  I_s W' = tau_m,  and the ship feels -tau_m along s.
 * with tau = tau_damper + tau_brake + tau_stop + tau_actuator (all about +y, on the gimbal).
 * The gyroscopic moments do no work: p M_x + q M_y + r M_z + (b' + q)(I_g (b'' + q')) =
 * b' tau, so the total energy (ship + 1/2 I_g (b' + q)^2) changes only by the work of tau.
 *
 * Approximations (named): the spin angular momentum uses the spin relative to the gimbal,
 * I_s W, and neglects I_s (omega_ship . s) (< 1e-3 of I_s W for roll rates < 0.2 rad/s at
 * 209 rad/s); the flywheel's transverse inertia about x and z and the gimbal frame's are
 * lumped into the ship's rigid-body inertia (gf_gyro_add_mass_matrix), the precession-axis
 * inertia I_g stays in the gimbal equation; spin bearing friction is ignored (as the paper).
 *
 * Position. A gyro's position affects only its mass and inertia in the ship's 6x6
 * rigid-body mass matrix (gf_gyro_add_mass_matrix): the gyroscopic moments are pure
 * couples, the same about any point, so the dynamics do not otherwise depend on where
 * the gyro sits.
 *
 * End stops (default +-70 deg) are soft stops: beyond |b| = stop_angle a stiff spring
 * and damper act, tau_stop = -k (|b| - b_stop) sign(b) - c_s b' (the damper only while
 * inside the stop zone and moving further in). The angle is never clipped; the stop
 * torque is reported. A gimbal hitting the stop at rate b'_hit under a steady driving
 * torque tau_drive overshoots it by at most d, 1/2 k d^2 = 1/2 I_g b'_hit^2 + |tau_drive| d
 * (energy, damping neglected).
 *
 * Several gyros: each has its own parameter struct and its own GF_GYRO_NSTATE state
 * values; the ship feels the sum of their moments.
 *
 * gf_gyro_derivative is a pure function: no hidden state, no I/O, no allocation. */
#ifndef GF_GYRO_H
#define GF_GYRO_H

#include "solver/base/status.h"

/* State of one gyro: precession angle b (rad), precession rate b' (rad/s), spin rate W (rad/s). */
#define GF_GYRO_NSTATE 3
enum { GF_GYRO_BETA = 0, GF_GYRO_BETA_DOT = 1, GF_GYRO_SPIN = 2 };

typedef struct gf_gyro_params {
    char name[32];           /* label for outputs ("gyro1") */
    double spin_inertia;     /* I_s, kg m^2: flywheel polar inertia about its spin axis (> 0) */
    double spin_rate;        /* W0, rad/s: initial spin rate (209.44 = 2000 r/min) */
    double spin_target;      /* rad/s: spin rate the motor drives to (used when motor_torque > 0) */
    double motor_torque;     /* N m: spin motor torque limit; 0 = spin held constant (no spin dynamics) */
    double motor_time;       /* s: speed-governor time constant, tau_m = clamp(I_s (target - W) / motor_time, +-motor_torque) */
    double gimbal_inertia;   /* I_g, kg m^2: flywheel transverse inertia + gimbal frame about the precession axis (> 0) */
    double mass;             /* kg: total mass of the gyro unit (flywheel, gimbal, frame) for the mass matrix */
    double transverse_inertia[2]; /* kg m^2: unit inertia about its own x and z axes at b = 0 (mass matrix only) */
    double position[3];      /* m: flywheel centre in ship axes (x forward, y port, z up; origin waterplane centre) */
    double damper;           /* c, N m s/rad: linear precession damper, tau_d = -c b' (>= 0) */
    double brake_torque;     /* N m: brake (Coulomb) torque at full application, >= 0 */
    double brake_rate;       /* rad/s: regularisation of the brake, tau_b = -T_b u tanh(b'/brake_rate) (> 0) */
    double stop_angle;       /* rad: end stop angle, |b| beyond it engages the soft stop (default 70 deg) */
    double stop_stiffness;   /* N m/rad: soft-stop spring (> 0) */
    double stop_damping;     /* N m s/rad: soft-stop damper, acting while b is inside the stop zone and moving deeper */
    double actuator_limit;   /* N m: actuator torque limit |tau_a| <= limit (INFINITY = none; 0 = no actuator) */
} gf_gyro_params;

/* What the controller (bodies/controller.h) sends to one gyro; held constant between
 * controller samples (zero-order hold) by the integrator. */
typedef struct gf_gyro_command {
    double torque;  /* N m: actuator torque requested about +y (clamped to actuator_limit) */
    double damping; /* N m s/rad: extra linear precession damping applied continuously (>= 0), tau = -damping b' */
    double brake;   /* 0..1: brake application (0 = released, 1 = full brake_torque) */
} gf_gyro_command;

/* Everything the gyro does at one instant (for recording and for the ship equations). */
typedef struct gf_gyro_output {
    double moment[3];    /* N m: moment on the ship about x, y, z (ship axes; a pure couple) */
    double H;            /* N m s: spin angular momentum I_s W */
    double tau;          /* N m: total gimbal torque about +y (damper + brake + stop + actuator) */
    double tau_damper;   /* N m: linear damper part (params.damper and command.damping) */
    double tau_brake;    /* N m: brake part */
    double tau_stop;     /* N m: end-stop part (0 inside the stops) */
    double tau_actuator; /* N m: actuator torque after the limit */
    double tau_motor;    /* N m: spin motor torque */
    double gyro_torque;  /* N m: gyroscopic driving torque on the gimbal H (p cos b - r sin b) */
    double power_tau;    /* W: b' tau, the power the gimbal torques put into the system (damper < 0) */
    double stop_energy;  /* J: potential energy stored in the soft-stop springs, 1/2 k (|b| - b_stop)^2 */
    double power_nonconservative; /* W: b' (tau - stop spring torque): power of damper, brake, stop damper, actuator */
} gf_gyro_output;

/* Defaults: the paper's flywheel (Table 1: I_s = 1275 kg m^2, 2000 r/min, 5000 kg,
 * transverse 700 kg m^2) at the paper's position (20 m from the bow, 0.75 m above the
 * main deck: x = 32.2/2 - 20 = -3.9 m, z = 4.5 - 3.8 + 0.75 = 1.45 m), gimbal inertia
 * 700 kg m^2 (transverse flywheel inertia; the frame is not given in the paper),
 * no damper, no brake, stops at +-70 deg with stiffness 1e8 N m/rad, no actuator limit. */
void gf_gyro_params_default(gf_gyro_params *g);

/* Check a parameter set (positive inertias, stops > 0, limits >= 0...). */
int gf_gyro_check(const gf_gyro_params *g, gf_error *err);

/* Initial state: b = b0, b' = 0, W = spin_rate. */
void gf_gyro_init_state(const gf_gyro_params *g, double beta0, double state[GF_GYRO_NSTATE]);

/* State derivative and ship moment. omega = (p, q, r) ship angular velocity (rad/s) in
 * ship axes, q_dot = pitch acceleration (rad/s^2) (the -I_g q' term; pass 0 for roll-only),
 * cmd = actuator command (NULL = none). Writes dstate[GF_GYRO_NSTATE] and, if out != NULL,
 * the moments and torques. Pure function. */
void gf_gyro_derivative(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE],
                        const double omega[3], double q_dot, const gf_gyro_command *cmd,
                        double dstate[GF_GYRO_NSTATE], gf_gyro_output *out);

/* gf_gyro_derivative's state derivative and ship moment (N m, ship axes) only, for an
 * integrator's stages (the same numbers, without the rest of gf_gyro_output). Pure function. */
void gf_gyro_rates(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const double omega[3], double q_dot,
                   const gf_gyro_command *cmd, double dstate[GF_GYRO_NSTATE], double moment[3]);

/* The gimbal torques alone (no trigonometry: they do not depend on the ship's motion): fills
 * H, tau and its parts, tau_motor, power_tau, stop_energy and power_nonconservative of out
 * (moment and gyro_torque are left as they are). gf_gyro_derivative uses it. Pure function. */
void gf_gyro_torques(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const gf_gyro_command *cmd,
                     gf_gyro_output *out);

/* Add the gyro unit's rigid-body mass and inertia (point mass at position plus the
 * transverse inertias about its own x and z; the precession-axis inertia I_g is NOT
 * added, it lives in the gimbal equation) to a 6x6 mass matrix M[36] (row-major, modes
 * surge..yaw) about the reference point ref[3]. */
void gf_gyro_add_mass_matrix(const gf_gyro_params *g, const double ref[3], double M[36]);

/* Kinetic energy of the gimbal and flywheel that the gyro state holds (J):
 * 1/2 I_g (b' + q)^2 + 1/2 I_s W^2. */
double gf_gyro_energy(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], double q);

#endif
