/* run.h5: the results of one time-domain run (../shared/DESIGN.md "run.h5"). Written to a
 * temporary file in the same folder and renamed on success; on failure nothing is left.
 *
 * Layout (arrays in C order, every dataset with "units" and "description" attributes):
 *   /time[Nt]                                   s
 *   /body1/motions[Nt][6], /body1/velocities[Nt][6]   m, rad; m/s, rad/s (modes surge..yaw)
 *   /body1/energy[Nt]                           J (1/2 v'(M+A_inf)v + 1/2 x'Cx + gyros)
 *   /gyro/{angle, rate, spin, gimbal_torque, gain_level}[Nt][Ngyro]
 *   /waves/elevation_origin[Nt]                 m
 *   /waves/components/{amplitude, omega, wavenumber, phase}[Nc], attribute heading (deg)
 *   /forces/{excitation, radiation, restoring, viscous, gyro}[Nt][6]   N, N m
 *   /summary: attributes roll_mean_amplitude_deg, roll_significant_amplitude_deg, roll_rms_deg,
 *             precession_max_deg, gimbal_torque_rms, wave_hs_measured, npeaks, wall_s,
 *             and anti_roll_rate when known (NaN otherwise)
 *   / attributes: software, version, case_text, case_hash, conventions, radiation, dt */
#ifndef GF_RUN_H5_H
#define GF_RUN_H5_H

#include "solver/status.h"
#include "solver/td.h"
#include "solver/waves.h"

typedef struct gf_run_meta {
    const char *case_text;  /* effective case text (libconfig) */
    const char *case_hash;  /* its SHA-256 (hex) */
    const char *radiation;  /* "state_space" | "convolution" | "none" | "paper model" */
    double dt;              /* time step (s) */
    double anti_roll_rate;  /* (Phi_off - Phi_on) / Phi_off, or NaN */
} gf_run_meta;

int gf_run_h5_write(const char *path, const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                    gf_error *err);

#endif
