/* A gyro of bodies/gyro.h with its controller of bodies/controller.h as an attachment of
 * the time-domain integrator (solver/td/td.h). The ship moment comes from gf_gyro_derivative
 * with the ship's angular velocity (p, q, r) = (x4', x5', x6') and the held command; the
 * gimbal equation gets the ship's pitch acceleration q' = x5'' of the same stage. The
 * controller is sampled by the integrator at its rate (gf_controller_update, zero-order hold)
 * with q' = 0 at the sample (the sampled servo feed-forward of I_g q' is then omitted:
 * an approximation, small for the tug's pitch accelerations). */
#ifndef GF_TD_GYRO_H
#define GF_TD_GYRO_H

#include "bodies/controller.h"
#include "bodies/gyro.h"
#include "solver/td/td.h"

typedef struct gf_td_gyro {
    gf_gyro_params params;       /* the gyro */
    gf_controller *controller;   /* its controller (not owned), or NULL: no command */
    gf_gyro_command command;     /* held command */
    gf_controller_report report; /* last controller report */
} gf_td_gyro;

extern const gf_td_attachment_ops gf_td_gyro_ops;

#endif
