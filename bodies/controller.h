/* Gyro controllers behind one interface (a const strategy table).
 *
 * A controller is sampled at a fixed rate (params.rate, Hz). At each sample it reads the
 * measured ship roll state and the gimbal state (gf_controller_input) and writes a
 * gf_gyro_command (actuator torque, extra linear damping, brake), which the integrator
 * holds constant until the next sample (zero-order hold). Controller memory (sliding
 * windows, filters) lives in a caller-owned array of doubles of the strategy's state size,
 * so the step functions are pure given (params, state, input).
 *
 * Strategies (gf_controller_find(name)):
 *  "paper"   The paper's variable-gain law (Li et al. 2022, Eq. 8 and Tables 3-4):
 *            b'_cmd = gamma alpha phi' - chi b, alpha = 9.545, chi = 1.2, gamma by level of
 *            phi'_max = max |phi'| over the window tau (Eq. 11), realised as a precession-rate
 *            servo: tau = -H (p cos b - r sin b) + I_g q' + I_g w_s (b'_cmd - b'), limited to
 *            params.torque_limit (feed-forward of the gyroscopic torque plus a velocity loop of
 *            bandwidth w_s = servo_bandwidth).
 *  "damper"  The passive linear damper of the paper's CFD model: tau = -c b' applied
 *            continuously (command.damping = c, no actuator), c = params.damper.
 *  "adaptive" Our design: a precession-rate servo like "paper" with a continuous gain
 *            b'_cmd = K phi' - chi_a b, K chosen every sample from the windowed roll-rate
 *            amplitude and frequency so that the predicted precession amplitude is
 *            beta_target (a fraction of the stop angle), and an end-stop guard that cuts the
 *            command when b approaches the stop while moving towards it. See controller.c.
 *  "locked"  Gimbal held by the brake (b' ~ 0): the gyro-off reference with spin kept.
 *  "free"    No torque at all (an undamped gimbal; for tests). */
#ifndef GF_CONTROLLER_H
#define GF_CONTROLLER_H

#include "bodies/gyro.h"
#include "solver/base/status.h"

#define GF_PAPER_LEVELS 5 /* control levels 0..4 of Table 3 */

typedef struct gf_controller_params {
    double rate;            /* Hz: controller sample rate (> 0; default 100) */
    /* paper variable-gain law */
    double alpha;           /* -: control standard parameter (9.545) */
    double chi;             /* 1/s: precession-angle feedback gain (1.2) */
    double gamma[GF_PAPER_LEVELS];        /* -: gain of level 0..4 (0, 0.050, 0.139, 0.347, 1.000) */
    double rate_threshold[GF_PAPER_LEVELS - 1]; /* rad/s: phi'_1..phi'_4 (0.100, 0.120, 0.281, 0.503), increasing */
    double window;          /* s: tau, the sliding window of phi'_max (slightly longer than the roll period) */
    /* precession-rate servo (paper and adaptive) */
    double servo_bandwidth; /* rad/s: w_s of the velocity loop (default 20) */
    double torque_limit;    /* N m: servo torque limit (INFINITY = none) */
    int feedforward;        /* 1: cancel the gyroscopic torque H (p cos b - r sin b) in the servo (default 1) */
    /* passive damper */
    double damper;          /* N m s/rad: c of the passive damper */
    /* adaptive law */
    double beta_target;     /* rad: precession amplitude the adaptive gain aims at (default 0.75 x stop) */
    double gain_max;        /* -: upper limit of the adaptive gain K (rad/s of b' per rad/s of roll rate) */
    double chi_adaptive;    /* 1/s: centring feedback of the adaptive law */
    double guard_angle;     /* rad: where the end-stop guard starts cutting the command (default 0.80 x stop) */
    double guard_margin;    /* rad: the guard's command reaches zero at stop - margin (default 0.05 x stop) */
    double stop_angle;      /* rad: the gyro's end stop (copied from gf_gyro_params.stop_angle) */
    double roll_period;     /* s: roll natural period estimate (first guess of the adaptive law) */
    /* physical data the servo needs (copied from the gyro) */
    double gimbal_inertia;  /* kg m^2: I_g */
} gf_controller_params;

typedef struct gf_controller_input {
    double t;        /* s: sample time */
    double phi;      /* rad: roll angle */
    double p, q, r;  /* rad/s: ship angular velocity (ship axes) */
    double q_dot;    /* rad/s^2: pitch acceleration (0 if unknown) */
    double beta;     /* rad: precession angle */
    double beta_dot; /* rad/s: precession rate */
    double H;        /* N m s: spin angular momentum I_s W */
} gf_controller_input;

typedef struct gf_controller_report {
    double rate_command;  /* rad/s: commanded precession rate (NAN for torque/damping laws) */
    double gain;          /* -: active gain (paper: gamma alpha; adaptive: K; damper: c) */
    int level;            /* paper: control level 0..4 of Table 3; others -1 */
    double roll_rate_max; /* rad/s: windowed max |phi'| (paper and adaptive) */
} gf_controller_report;

typedef struct gf_controller_strategy {
    const char *name;
    const char *doc;
    /* number of doubles of controller memory for these parameters */
    int (*state_size)(const gf_controller_params *p);
    /* check the parameters and initialise the memory */
    int (*init)(const gf_controller_params *p, double *state, gf_error *err);
    /* one sample: update memory, write the command held until the next sample */
    void (*step)(const gf_controller_params *p, double *state, const gf_controller_input *in,
                 gf_gyro_command *cmd, gf_controller_report *rep);
} gf_controller_strategy;

/* The strategies; NULL-terminated list for help texts. */
const gf_controller_strategy *gf_controller_find(const char *name);
const gf_controller_strategy *const *gf_controller_list(void);

/* Defaults: paper Tables 3-4 (see controller.c for the ordering decision), rate 100 Hz,
 * window 4.5 s (roll period of the tug ~4.1 s), servo 20 rad/s, no torque limit, damper
 * from gf_controller_damper_design for the paper's gyro, adaptive beta_target 1.5 x 70 deg
 * (a linear amplitude beyond the stops, so the guard shapes a trapezoidal precession). */
void gf_controller_params_default(gf_controller_params *p);
/* Fill the fields copied from the gyro (I_g, stop angle). */
void gf_controller_params_from_gyro(gf_controller_params *p, const gf_gyro_params *g);

/* The paper's level (0..4) for a windowed maximum roll rate (Table 3, ordering in controller.c). */
int gf_controller_paper_level(const gf_controller_params *p, double roll_rate_max);

/* Design value of the passive damper (documented in controller.c): the c at which the
 * quasi-static precession amplitude H p_d / (c w_d) equals beta_d for a design roll-rate
 * amplitude p_d at frequency w_d, but not below I_g w_d (above that the gimbal inertia
 * rather than the damper limits the precession). */
double gf_controller_damper_design(double H, double gimbal_inertia, double p_design,
                                   double w_design, double beta_design);

/* An integrator with a fixed step dt samples the controller at step boundaries: dt must not
 * exceed the controller period 1/rate and must divide it (to 1e-6 relative), else the
 * zero-order hold would sample irregularly. Returns GF_EINVAL with a message naming both. */
int gf_controller_check_time_step(const gf_controller_params *p, double dt, gf_error *err);

/* A controller instance with its memory and the zero-order hold (opaque; for integrators). */
typedef struct gf_controller gf_controller;
gf_controller *gf_controller_alloc(const char *name, const gf_controller_params *p, gf_error *err);
void gf_controller_free(gf_controller **c);
/* If t >= the next sample time, step the law (once) and hold its command; return the held
 * command in cmd (and the last report). The first call samples at its t. Returns 1 if it
 * sampled, 0 if it held. */
int gf_controller_update(gf_controller *c, const gf_controller_input *in, gf_gyro_command *cmd,
                         gf_controller_report *rep);
double gf_controller_period(const gf_controller *c); /* s: 1 / rate */
const char *gf_controller_name(const gf_controller *c);

#endif
