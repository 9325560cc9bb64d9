/* Gyros and their controller from a case file (keys "gyro.*" and "paper.*" of
 * cases/case_schema.c). For the time-domain integrator (solver/td) and the roll models. */
#ifndef GF_GYRO_CASE_H
#define GF_GYRO_CASE_H

#include "bodies/controller.h"
#include "bodies/gyro.h"
#include "cases/case.h"
#include "solver/base/status.h"

#define GF_GYRO_CASE_MAX 8

/* Fill g[0..*n) (at most max) from gyro.count, gyro.positions and the unit keys; spin from
 * gyro.spin_rpm (r/min -> rad/s), zero initial spin if gyro.spin_up. Checks every gyro. */
int gf_gyro_params_from_case(const gf_case *c, gf_gyro_params *g, int max, int *n, gf_error *err);

/* Controller name (gyro.controller) and parameters for gyro g (H, I_g and stops from it). */
int gf_controller_params_from_case(const gf_case *c, const gf_gyro_params *g, gf_controller_params *p,
                                   const char **name, gf_error *err);

#endif
