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
 *   /field/{x[nx], y[ny], time[Nf], elevation[Nf][ny][nx]}  incident-wave elevation on a grid
 *             (an approximation: the diffracted and radiated waves are not included), when
 *             meta.field_dt > 0
 *   / attributes: software, version, case_text, case_hash, conventions, radiation, dt
 * With the field, run.xmf (XDMF 2, a temporal collection of a 3DCoRectMesh with nz = 1 and
 * the elevation as a point attribute, hyperslabs of /field/elevation) is written next to
 * run.h5 (same name, .xmf) for ParaView. */
#ifndef GF_RUN_H5_H
#define GF_RUN_H5_H

#include "solver/base/status.h"
#include "solver/td/td.h"
#include "solver/td/waves.h"

typedef struct gf_run_meta {
    const char *case_text;  /* effective case text (libconfig) */
    const char *case_hash;  /* its SHA-256 (hex) */
    const char *radiation;  /* "state_space" | "convolution" | "none" | "paper model" */
    double dt;              /* time step (s) */
    double anti_roll_rate;  /* (Phi_off - Phi_on) / Phi_off, or NaN */
    double field_dt;        /* interval of the free-surface frames (s); 0 = no field */
    double field_grid[6];   /* x_min, x_max, nx, y_min, y_max, ny of the field grid (m, m, -, m, m, -) */
    double ramp_s;          /* the excitation ramp, applied to the field as to the excitation (s) */
} gf_run_meta;

int gf_run_h5_write(const char *path, const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                    gf_error *err);

#endif
