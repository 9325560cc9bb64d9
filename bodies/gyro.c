/* Gyrostabiliser dynamics: see gyro.h for the equations (DESIGN.md "Gyro physics"). */
#include "bodies/gyro.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define GF_PI 3.14159265358979323846

void gf_gyro_params_default(gf_gyro_params *g)
{
    memset(g, 0, sizeof *g);
    snprintf(g->name, sizeof g->name, "gyro1");
    g->spin_inertia = 1275.0;                 /* Table 1 */
    g->spin_rate = 2000.0 * 2.0 * GF_PI / 60.0; /* 2000 r/min rated (Table 1) = 209.44 rad/s */
    g->spin_target = g->spin_rate;
    g->motor_torque = 0.0;
    g->motor_time = 1.0;
    g->gimbal_inertia = 700.0;                /* Table 1 transverse inertia; frame unknown */
    g->mass = 5000.0;                         /* Table 1 flywheel mass */
    g->transverse_inertia[0] = 700.0;
    g->transverse_inertia[1] = 700.0;
    /* Section 2: flywheel centre 20 m from the bow, 0.75 m above the main deck.
       Bow at x = LOA/2 = 16.1 m, deck at z = depth - draft = 0.7 m. */
    g->position[0] = 32.2 / 2.0 - 20.0;
    g->position[1] = 0.0;
    g->position[2] = 4.5 - 3.8 + 0.75;
    g->damper = 0.0;
    g->brake_torque = 0.0;
    g->brake_rate = 1e-3;
    g->stop_angle = 70.0 * GF_PI / 180.0;
    g->stop_stiffness = 1e8;
    g->stop_damping = 1e5;
    g->actuator_limit = INFINITY;
}

int gf_gyro_check(const gf_gyro_params *g, gf_error *err)
{
    if (!g)
        return GF_ERROR(err, GF_EINVAL, "gyro: no parameters");
    const char *n = g->name[0] ? g->name : "gyro";
    if (!(g->spin_inertia > 0.0) || !isfinite(g->spin_inertia))
        return GF_ERROR(err, GF_EINVAL, "%s: spin inertia %g kg m^2 must be positive and finite", n, g->spin_inertia);
    if (!(g->gimbal_inertia > 0.0) || !isfinite(g->gimbal_inertia))
        return GF_ERROR(err, GF_EINVAL, "%s: gimbal inertia %g kg m^2 must be positive and finite", n, g->gimbal_inertia);
    if (!isfinite(g->spin_rate) || !isfinite(g->spin_target))
        return GF_ERROR(err, GF_EINVAL, "%s: spin rate %g / target %g rad/s must be finite", n, g->spin_rate, g->spin_target);
    if (!(g->motor_torque >= 0.0) || (g->motor_torque > 0.0 && !(g->motor_time > 0.0)))
        return GF_ERROR(err, GF_EINVAL, "%s: motor torque %g N m must be >= 0 and motor time %g s > 0", n,
                        g->motor_torque, g->motor_time);
    if (!(g->mass >= 0.0) || !(g->transverse_inertia[0] >= 0.0) || !(g->transverse_inertia[1] >= 0.0))
        return GF_ERROR(err, GF_EINVAL, "%s: mass %g kg and transverse inertias (%g, %g) kg m^2 must be >= 0", n,
                        g->mass, g->transverse_inertia[0], g->transverse_inertia[1]);
    if (!(g->damper >= 0.0) || !(g->brake_torque >= 0.0))
        return GF_ERROR(err, GF_EINVAL, "%s: damper %g N m s/rad and brake %g N m must be >= 0", n, g->damper,
                        g->brake_torque);
    if (g->brake_torque > 0.0 && !(g->brake_rate > 0.0))
        return GF_ERROR(err, GF_EINVAL, "%s: brake regularisation rate %g rad/s must be > 0", n, g->brake_rate);
    if (!(g->stop_angle > 0.0) || !(g->stop_angle < GF_PI))
        return GF_ERROR(err, GF_EINVAL, "%s: end stop angle %g rad must lie in (0, pi) (stops at +-angle)", n,
                        g->stop_angle);
    if (!(g->stop_stiffness > 0.0) || !(g->stop_damping >= 0.0))
        return GF_ERROR(err, GF_EINVAL, "%s: stop stiffness %g N m/rad must be > 0 and stop damping %g >= 0", n,
                        g->stop_stiffness, g->stop_damping);
    if (!(g->actuator_limit >= 0.0))
        return GF_ERROR(err, GF_EINVAL, "%s: actuator torque limit %g N m must be >= 0", n, g->actuator_limit);
    return GF_OK;
}

void gf_gyro_init_state(const gf_gyro_params *g, double beta0, double state[GF_GYRO_NSTATE])
{
    state[GF_GYRO_BETA] = beta0;
    state[GF_GYRO_BETA_DOT] = 0.0;
    state[GF_GYRO_SPIN] = g->spin_rate;
}

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static inline void torques(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const gf_gyro_command *cmd,
                           gf_gyro_output *out)
{
    const double b = state[GF_GYRO_BETA], bd = state[GF_GYRO_BETA_DOT], W = state[GF_GYRO_SPIN];

    /* Damper: the gyro's own plus the controller's continuous damping. */
    double c = g->damper + (cmd && cmd->damping > 0.0 ? cmd->damping : 0.0);
    double tau_d = -c * bd;
    /* Brake: Coulomb friction regularised by tanh (a smooth, dissipative approximation). */
    double tau_b = 0.0;
    if (cmd && g->brake_torque > 0.0 && cmd->brake > 0.0)
        tau_b = -g->brake_torque * clamp(cmd->brake, 0.0, 1.0) * tanh(bd / g->brake_rate);
    /* Soft end stops: spring beyond the stop angle, damper while moving deeper in. */
    double tau_s = 0.0, tau_spring = 0.0, e_stop = 0.0, over = fabs(b) - g->stop_angle;
    if (over > 0.0) {
        double sgn = b > 0.0 ? 1.0 : -1.0;
        tau_spring = -g->stop_stiffness * over * sgn;
        e_stop = 0.5 * g->stop_stiffness * over * over;
        tau_s = tau_spring;
        if (bd * sgn > 0.0)
            tau_s -= g->stop_damping * bd;
    }
    /* Actuator, limited. */
    double tau_a = 0.0;
    if (cmd && g->actuator_limit > 0.0)
        tau_a = clamp(cmd->torque, -g->actuator_limit, g->actuator_limit);
    const double tau = tau_d + tau_b + tau_s + tau_a;

    /* Spin motor: speed governor with a torque limit. */
    double tau_m = 0.0;
    if (g->motor_torque > 0.0)
        tau_m = clamp(g->spin_inertia * (g->spin_target - W) / g->motor_time, -g->motor_torque, g->motor_torque);

    out->H = g->spin_inertia * W;
    out->tau = tau;
    out->tau_damper = tau_d;
    out->tau_brake = tau_b;
    out->tau_stop = tau_s;
    out->tau_actuator = tau_a;
    out->tau_motor = tau_m;
    out->power_tau = bd * tau;
    out->stop_energy = e_stop;
    out->power_nonconservative = bd * (tau - tau_spring);
}

void gf_gyro_torques(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const gf_gyro_command *cmd,
                     gf_gyro_output *out)
{
    torques(g, state, cmd, out);
}

/* The state derivative, the ship moment and (out != NULL) everything else; inlined into the
 * two entry points so that gf_gyro_rates computes only what it returns. */
static inline void derivative(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const double omega[3],
                              double q_dot, const gf_gyro_command *cmd, double dstate[GF_GYRO_NSTATE],
                              double moment[3], gf_gyro_output *out)
{
    const double b = state[GF_GYRO_BETA], bd = state[GF_GYRO_BETA_DOT];
    const double p = omega[0], q = omega[1], r = omega[2];
    const double cb = cos(b), sb = sin(b);
    gf_gyro_output o;
    torques(g, state, cmd, &o);
    const double H = o.H, tau = o.tau, tau_m = o.tau_motor;

    /* Gyroscopic torque on the gimbal: minus the y component of (omega x H),
       (omega x s)_y = r sin b - p cos b. */
    const double gyro_torque = H * (p * cb - r * sb);

    dstate[GF_GYRO_BETA] = bd;
    dstate[GF_GYRO_BETA_DOT] = (gyro_torque + tau) / g->gimbal_inertia - q_dot;
    dstate[GF_GYRO_SPIN] = tau_m / g->spin_inertia;

    const double w_abs = bd + q; /* absolute gimbal rate about y */
    moment[0] = -H * w_abs * cb - tau_m * sb;
    moment[1] = -tau;
    moment[2] = H * w_abs * sb - tau_m * cb;
    if (out) {
        o.moment[0] = moment[0];
        o.moment[1] = moment[1];
        o.moment[2] = moment[2];
        o.gyro_torque = gyro_torque;
        *out = o;
    }
}

void gf_gyro_derivative(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const double omega[3],
                        double q_dot, const gf_gyro_command *cmd, double dstate[GF_GYRO_NSTATE], gf_gyro_output *out)
{
    double moment[3];
    derivative(g, state, omega, q_dot, cmd, dstate, moment, out);
}

void gf_gyro_rates(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], const double omega[3], double q_dot,
                   const gf_gyro_command *cmd, double dstate[GF_GYRO_NSTATE], double moment[3])
{
    derivative(g, state, omega, q_dot, cmd, dstate, moment, NULL);
}

void gf_gyro_add_mass_matrix(const gf_gyro_params *g, const double ref[3], double M[36])
{
    const double m = g->mass;
    const double x = g->position[0] - ref[0], y = g->position[1] - ref[1], z = g->position[2] - ref[2];
    /* Rigid-body mass matrix of a point mass at r = (x, y, z) from the reference point:
       [[m I, -m [r]x], [m [r]x, -m [r]x [r]x]] (Fossen 2011, Eq. 3.44) plus rotary inertia. */
    const double rx[3][3] = {{0, -z, y}, {z, 0, -x}, {-y, x, 0}};
    for (int i = 0; i < 3; i++) {
        M[i * 6 + i] += m;
        for (int j = 0; j < 3; j++) {
            M[i * 6 + 3 + j] += -m * rx[i][j];
            M[(3 + i) * 6 + j] += m * rx[i][j];
            double s = 0.0;
            for (int k = 0; k < 3; k++)
                s += rx[i][k] * rx[k][j];
            M[(3 + i) * 6 + 3 + j] += -m * s;
        }
    }
    M[3 * 6 + 3] += g->transverse_inertia[0];
    M[5 * 6 + 5] += g->transverse_inertia[1];
}

double gf_gyro_energy(const gf_gyro_params *g, const double state[GF_GYRO_NSTATE], double q)
{
    const double w = state[GF_GYRO_BETA_DOT] + q, W = state[GF_GYRO_SPIN];
    return 0.5 * g->gimbal_inertia * w * w + 0.5 * g->spin_inertia * W * W;
}
