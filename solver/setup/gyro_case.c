/* Gyros and controllers from case keys (see gyro_case.h). */
#include "solver/setup/gyro_case.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define GF_PI 3.14159265358979323846
#define DEG (GF_PI / 180.0)

int gf_gyro_params_from_case(const gf_case *c, gf_gyro_params *g, int max, int *n, gf_error *err)
{
    *n = 0;
    int count = gf_case_int(c, "gyro.count");
    if (count < 0 || count > max)
        return GF_ERROR(err, GF_EINVAL, "gyro.count = %d: at most %d gyros", count, max);
    double pos[3 * GF_GYRO_CASE_MAX];
    int npos = gf_case_doubles(c, "gyro.positions", pos, 3 * GF_GYRO_CASE_MAX);
    if (count > 0 && (npos == 0 || !(gf_case_double(c, "gyro.spin_inertia") > 0)))
        return GF_ERROR(err, GF_EINVAL,
                        "gyro.count = %d needs the gyro unit's own values: gyro.positions, gyro.spin_inertia, "
                        "gyro.gimbal_inertia, gyro.mass, gyro.transverse_inertia (cases/tug.cfg gives the paper's "
                        "Table 1 flywheel)",
                        count);
    if (count > 0 && npos != 3 * count && npos != 3)
        return GF_ERROR(err, GF_EINVAL,
                        "gyro.positions holds %d numbers: expected 3 (all gyros at one place) or 3 x gyro.count = %d",
                        npos, 3 * count);
    for (int i = 0; i < count; i++) {
        gf_gyro_params *p = &g[i];
        gf_gyro_params_default(p);
        snprintf(p->name, sizeof p->name, "gyro%d", i + 1);
        p->spin_inertia = gf_case_double(c, "gyro.spin_inertia");
        p->spin_target = gf_case_double(c, "gyro.spin_rpm") * 2.0 * GF_PI / 60.0;
        p->spin_rate = gf_case_bool(c, "gyro.spin_up") ? 0.0 : p->spin_target;
        p->motor_torque = gf_case_double(c, "gyro.motor_torque");
        if (gf_case_bool(c, "gyro.spin_up") && !(p->motor_torque > 0.0))
            return GF_ERROR(err, GF_EINVAL, "gyro.spin_up = true needs gyro.motor_torque > 0 (got %g N m)",
                            p->motor_torque);
        p->gimbal_inertia = gf_case_double(c, "gyro.gimbal_inertia");
        p->mass = gf_case_double(c, "gyro.mass");
        p->transverse_inertia[0] = p->transverse_inertia[1] = gf_case_double(c, "gyro.transverse_inertia");
        const double *q = npos == 3 ? pos : pos + 3 * i;
        memcpy(p->position, q, 3 * sizeof(double));
        p->damper = gf_case_double(c, "gyro.damper");
        p->brake_torque = gf_case_double(c, "gyro.brake_torque");
        p->stop_angle = gf_case_double(c, "gyro.stop_angle") * DEG;
        p->stop_stiffness = gf_case_double(c, "gyro.stop_stiffness");
        p->stop_damping = gf_case_double(c, "gyro.stop_damping");
        p->actuator_limit = gf_case_double(c, "gyro.actuator_limit");
        int rc = gf_gyro_check(p, err);
        if (rc) {
            gf_error_prefix(err, "case keys gyro.*");
            return rc;
        }
    }
    *n = count;
    return GF_OK;
}

int gf_controller_params_from_case(const gf_case *c, const gf_gyro_params *g, gf_controller_params *p,
                                   const char **name, gf_error *err)
{
    gf_controller_params_default(p);
    gf_controller_params_from_gyro(p, g);
    *name = gf_case_string(c, "gyro.controller");
    if (!gf_controller_find(*name))
        return GF_ERROR(err, GF_EINVAL, "gyro.controller = \"%s\" unknown", *name);
    p->rate = gf_case_double(c, "gyro.controller_rate");
    p->servo_bandwidth = gf_case_double(c, "gyro.servo_bandwidth");
    p->torque_limit = gf_case_double(c, "gyro.actuator_limit");
    p->window = gf_case_double(c, "gyro.window");
    p->roll_period = gf_case_double(c, "gyro.roll_period");
    p->alpha = gf_case_double(c, "paper.alpha");
    p->chi = gf_case_double(c, "paper.chi");
    if (gf_case_doubles(c, "paper.gamma", p->gamma, GF_PAPER_LEVELS) != GF_PAPER_LEVELS ||
        gf_case_doubles(c, "paper.rate_thresholds", p->rate_threshold, GF_PAPER_LEVELS - 1) != GF_PAPER_LEVELS - 1)
        return GF_ERROR(err, GF_EINVAL, "paper.gamma needs 5 gains and paper.rate_thresholds 4 rates");
    p->beta_target = gf_case_double(c, "gyro.beta_target") * DEG;
    p->gain_max = gf_case_double(c, "gyro.gain_max");
    const double H = g->spin_inertia * g->spin_target;
    double cd = gf_case_double(c, "gyro.damper_design");
    p->damper = cd > 0.0 ? cd
                         : gf_controller_damper_design(H, g->gimbal_inertia, 0.10, 2.0 * GF_PI / 4.0,
                                                       0.75 * g->stop_angle);
    /* Let the strategy check the rest (rates, bandwidth) without keeping an instance. */
    gf_controller *tmp = gf_controller_alloc(*name, p, err);
    if (!tmp) {
        gf_error_prefix(err, "case keys gyro.*");
        return err ? err->code : GF_EINVAL;
    }
    gf_controller_free(&tmp);
    return GF_OK;
}
