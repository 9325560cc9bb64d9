/* The layout of run.h5 (../shared/DESIGN.md "run.h5"), written by run_h5.c and read by
 * run_read.c: the paths of its groups and datasets, their units and the names of its
 * attributes. Arrays in C order; every dataset has "units" and "description" attributes.
 *   /time[Nt]                                              s
 *   /body1/motions[Nt][6], /body1/velocities[Nt][6]        m, rad; m/s, rad/s (modes surge..yaw)
 *   /body1/energy[Nt]                                      J (1/2 v'(M+A_inf)v + 1/2 x'Cx + gyros)
 *   /gyro/{angle, rate, spin, gimbal_torque, gain_level}[Nt][Ngyro]
 *   /waves/elevation_origin[Nt]                            m
 *   /waves/components/{amplitude, omega, wavenumber, phase}[Nc], attributes heading (deg),
 *             spectrum, hs_target, tp
 *   /forces/{excitation, radiation, restoring, viscous, gyro}[Nt][6]   N, N m
 *   /summary: attributes roll_mean_amplitude_deg, roll_significant_amplitude_deg, roll_rms_deg,
 *             precession_max_deg, gimbal_torque_rms, wave_hs_measured, npeaks, wall_s,
 *             anti_roll_rate (NaN when not known), definitions; what the statistics rest on
 *             (solver/td/statistics.h): transient_s, record_s, roll_cycles, the 95 % intervals
 *             roll_mean_amplitude_ci95_{low,high}_deg and roll_significant_amplitude_ci95_{low,
 *             high}_deg, the standard errors roll_{mean,significant}_amplitude_se_deg,
 *             peaks_effective, statistics_flag ("ok", "few_cycles", ...), note (one line, ""
 *             when none), ci_method
 *   /field/{x[nx], y[ny], time[Nf], elevation[Nf][ny][nx]}  incident-wave elevation on a grid
 *             (an approximation: the diffracted and radiated waves are not included), when
 *             the run has a field interval
 *   /field/hull/{vertices[Nv][3], panels[Np][4], centroids[Np][3], normals[Np][3], areas[Np],
 *             pose[Nf][6], points[Nf][Nv][3], pressure[Nf][Np]}  the wetted hull at rest, its
 *             displacement and moved vertices at the frame times, the panel pressure (Pa),
 *             when the hydro.h5 holds the panels and their diffraction potentials
 *   / attributes: software, version, case_text, case_hash, radiation, dt, conventions */
#ifndef GF_RUN_LAYOUT_H
#define GF_RUN_LAYOUT_H

#include "solver/td/td.h"

/* groups */
#define GF_RUN_BODY "/body1"
#define GF_RUN_GYRO "/gyro"
#define GF_RUN_WAVES "/waves"
#define GF_RUN_COMPONENTS GF_RUN_WAVES "/components"
#define GF_RUN_FIELD "/field"
#define GF_RUN_FORCES "/forces"
#define GF_RUN_SUMMARY "/summary"

/* datasets and their units */
#define GF_RUN_TIME "/time"
#define GF_RUN_TIME_UNITS "s"
#define GF_RUN_MOTIONS GF_RUN_BODY "/motions"
#define GF_RUN_MOTIONS_UNITS "m, rad"
#define GF_RUN_VELOCITIES GF_RUN_BODY "/velocities"
#define GF_RUN_VELOCITIES_UNITS "m/s, rad/s"
#define GF_RUN_ENERGY GF_RUN_BODY "/energy"
#define GF_RUN_ENERGY_UNITS "J"
#define GF_RUN_ETA GF_RUN_WAVES "/elevation_origin"
#define GF_RUN_ETA_UNITS "m"
#define GF_RUN_FIELD_X GF_RUN_FIELD "/x"
#define GF_RUN_FIELD_Y GF_RUN_FIELD "/y"
#define GF_RUN_FIELD_TIME GF_RUN_FIELD "/time"
#define GF_RUN_FIELD_ELEVATION GF_RUN_FIELD "/elevation"
#define GF_RUN_FIELD_UNITS "m" /* x, y and the elevation; time in s */
#define GF_RUN_HULL GF_RUN_FIELD "/hull"
#define GF_RUN_HULL_VERTICES GF_RUN_HULL "/vertices"
#define GF_RUN_HULL_PANELS GF_RUN_HULL "/panels"
#define GF_RUN_HULL_CENTROIDS GF_RUN_HULL "/centroids"
#define GF_RUN_HULL_NORMALS GF_RUN_HULL "/normals"
#define GF_RUN_HULL_AREAS GF_RUN_HULL "/areas"
#define GF_RUN_HULL_POSE GF_RUN_HULL "/pose"
#define GF_RUN_HULL_POINTS GF_RUN_HULL "/points"
#define GF_RUN_HULL_PRESSURE GF_RUN_HULL "/pressure"
#define GF_RUN_HULL_PRESSURE_UNITS "Pa"
#define GF_RUN_FORCE_UNITS "N, N m"

/* /gyro/<name>[Nt][Ngyro] of each attachment output (td.h, GF_TD_ATT_*) */
static const char *const gf_run_gyro_path[GF_TD_ATT_NOUT] = {
    GF_RUN_GYRO "/angle", GF_RUN_GYRO "/rate", GF_RUN_GYRO "/spin", GF_RUN_GYRO "/gimbal_torque",
    GF_RUN_GYRO "/gain_level"};
static const char *const gf_run_gyro_units[GF_TD_ATT_NOUT] = {"rad", "rad/s", "rad/s", "N m", ""};

/* /forces/<name>[Nt][6] of the five force slots of gf_td_results.force */
enum { GF_RUN_NFORCE = 5, GF_RUN_FORCE_GYRO = 4 };
static const char *const gf_run_force_path[GF_RUN_NFORCE] = {
    GF_RUN_FORCES "/excitation", GF_RUN_FORCES "/radiation", GF_RUN_FORCES "/restoring", GF_RUN_FORCES "/viscous",
    GF_RUN_FORCES "/gyro"};

/* /waves/components/<name>[Nc] */
#define GF_RUN_COMP_AMPLITUDE GF_RUN_COMPONENTS "/amplitude"
#define GF_RUN_COMP_OMEGA GF_RUN_COMPONENTS "/omega"
#define GF_RUN_COMP_WAVENUMBER GF_RUN_COMPONENTS "/wavenumber"
#define GF_RUN_COMP_PHASE GF_RUN_COMPONENTS "/phase"
#define GF_RUN_COMP_AMPLITUDE_UNITS "m"
#define GF_RUN_COMP_OMEGA_UNITS "rad/s"
#define GF_RUN_COMP_WAVENUMBER_UNITS "rad/m"
#define GF_RUN_COMP_PHASE_UNITS "rad"
/* ... and the attributes of /waves/components */
#define GF_RUN_COMP_HEADING "heading" /* deg */
#define GF_RUN_COMP_SPECTRUM "spectrum"
#define GF_RUN_COMP_HS_TARGET "hs_target" /* m */
#define GF_RUN_COMP_TP "tp"               /* s */

/* the /summary attributes the reader takes (in gf_run_data's order), then the writer's others */
enum { GF_RUN_NSUMMARY = 7 };
static const char *const gf_run_summary_key[GF_RUN_NSUMMARY] = {
    "roll_mean_amplitude_deg", "roll_significant_amplitude_deg", "roll_rms_deg", "precession_max_deg",
    "gimbal_torque_rms", "wave_hs_measured", "anti_roll_rate"};
#define GF_RUN_SUMMARY_NPEAKS "npeaks"
#define GF_RUN_SUMMARY_WALL "wall_s"
#define GF_RUN_SUMMARY_DEFINITIONS "definitions"
#define GF_RUN_SUMMARY_TRANSIENT "transient_s"
#define GF_RUN_SUMMARY_RECORD "record_s"
#define GF_RUN_SUMMARY_CYCLES "roll_cycles"
#define GF_RUN_SUMMARY_MEAN_CI_LOW "roll_mean_amplitude_ci95_low_deg"
#define GF_RUN_SUMMARY_MEAN_CI_HIGH "roll_mean_amplitude_ci95_high_deg"
#define GF_RUN_SUMMARY_SIG_CI_LOW "roll_significant_amplitude_ci95_low_deg"
#define GF_RUN_SUMMARY_SIG_CI_HIGH "roll_significant_amplitude_ci95_high_deg"
#define GF_RUN_SUMMARY_MEAN_SE "roll_mean_amplitude_se_deg"
#define GF_RUN_SUMMARY_SIG_SE "roll_significant_amplitude_se_deg"
#define GF_RUN_SUMMARY_PEAKS_EFFECTIVE "peaks_effective"
#define GF_RUN_SUMMARY_FLAG "statistics_flag"
#define GF_RUN_SUMMARY_NOTE "note"
#define GF_RUN_SUMMARY_CI_METHOD "ci_method"

/* root attributes */
#define GF_RUN_ATTR_SOFTWARE "software"
#define GF_RUN_ATTR_VERSION "version"
#define GF_RUN_ATTR_CASE_TEXT "case_text"
#define GF_RUN_ATTR_CASE_HASH "case_hash"
#define GF_RUN_ATTR_RADIATION "radiation"
#define GF_RUN_ATTR_DT "dt"
#define GF_RUN_ATTR_CONVENTIONS "conventions"

#endif
