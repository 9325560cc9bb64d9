/* The standard figures of gyroflume (what `gyroflume plot`, `report` and `converge` draw),
 * built from the readers of run.h5 and hydro.h5 and written with postproc/plot.h. Every
 * figure has a CSV table of the numbers it draws beside it (same name, .csv).
 *
 * Runs (several overlaid, e.g. gyro off and on):
 *   roll.png        roll angle (deg) against time
 *   precession.png  precession angle (deg) and gimbal torque (kN m) against time
 *   waves.png       wave elevation at the origin (m) against time
 *   spectrum.png    roll and wave-elevation spectral densities against frequency
 *                   (periodogram after t0, band-averaged; postproc/spectrum.h), with the
 *                   target spectrum of the sea over the measured one when it is given
 * Hydro tables (several overlaid, e.g. mesh sizes), 2 x 3 panels each:
 *   hydro_added_mass    A_ii(w) per mode, A_ii(inf) as a dashed line and A_ii(0) as a mark
 *                       at w = 0 when the table has its limits
 *   hydro_damping       B_ii(w)
 *   hydro_coupling_added_mass, hydro_coupling_damping: the off-diagonal terms a ship's
 *                       modes couple by port-starboard symmetry, sway-roll-yaw (24, 26, 46)
 *                       and surge-heave-pitch (13, 15, 35), A_ij solid and A_ji dashed
 *   hydro_excitation    |X_i(w)| per heading
 *   hydro_rao_amplitude, hydro_rao_phase: RAO per mode against w, one curve per heading
 *                       (m/m, deg/m; phase in deg, unwrapped along w), when the table has RAOs
 *   hydro_irf, hydro_irf_coupling: the radiation impulse response K_ij(t), when the file has it
 * A coefficient whose largest magnitude is below GF_FIG_NEGLIGIBLE of the largest of its kind
 * (all 36 entries of the matrix, or the 6 modes, after scaling rotations by the body's length
 * V^(1/3) so that kg and kg m^2 compare) is drawn as zero and labelled "negligible", not
 * autoscaled into round-off noise (A66 of a hemisphere is 1e-29 kg m^2). The CSV tables hold
 * the file's values as they are.
 * Convergence (gyroflume converge): each quantity against the effective panel size, with its
 * Richardson limit (dashed), the fitted f0 + C h^p through the three finest sizes (dotted) and
 * the GCI band f_f (1 +- GCI) of the finest value (shaded). */
#ifndef GF_FIGURES_H
#define GF_FIGURES_H

#include "postproc/convergence.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_irf.h"
#include "solver/io/run_read.h"

/* GF_FIG_FIELD (the free-surface map, gf_fig_field) is not part of GF_FIG_ALL: it needs a run with
 * sim.field_every. */
enum { GF_FIG_ROLL = 1, GF_FIG_PRECESSION = 2, GF_FIG_WAVES = 4, GF_FIG_SPECTRUM = 8, GF_FIG_ALL = 15, GF_FIG_FIELD = 16 };

#define GF_FIG_WRITTEN_MAX 48
#define GF_FIG_NEGLIGIBLE 1e-9 /* relative to the largest coefficient of the same kind */

typedef struct gf_fig_written {
    int n;                              /* number of files written */
    char path[GF_FIG_WRITTEN_MAX][4200]; /* their paths */
} gf_fig_written;

/* Parse "roll", "precession", "waves", "spectrum", "all", "field" or a comma list into GF_FIG_* bits. */
int gf_fig_parse_what(const char *text, int *what, gf_error *err);

/* The target spectrum of a run's sea, S(w) (m^2 s/rad) at n frequencies (borrowed). */
typedef struct gf_fig_target {
    int n;
    const double *omega;
    const double *S;
    char label[128]; /* legend, e.g. "target JONSWAP H_s 2.5 m, T_p 8 s, gamma 3.3" */
} gf_fig_target;

/* Figures of n runs with legend labels; t0 is the start of the spectra (s). out lists the
 * figures and tables written (may be NULL). */
int gf_fig_runs(const gf_run_data *runs, const char *const *labels, int n, const char *dir, int what,
                const char *format, double t0, gf_fig_written *out, gf_error *err);
/* The same with the target spectra of the runs (targets[k].n = 0 or targets NULL: none). */
int gf_fig_runs_target(const gf_run_data *runs, const char *const *labels, const gf_fig_target *targets, int n,
                       const char *dir, int what, const char *format, double t0, gf_fig_written *out,
                       gf_error *err);
/* The free-surface field of one run.h5 (its /field): field.png, the elevation of the frame nearest
 * to time t (NaN: the last frame) as a colour map with the hull's waterline at that frame (the
 * edges of its panels at z = 0 at rest, on the vertices moved by the frame's pose) when the run
 * has /field/hull, and field.csv (x, y, elevation of that frame); with animate also every frame
 * as field_NNNN.png (NNNN the frame's index) on the colour scale of the largest |elevation| of
 * all frames. */
int gf_fig_field(const char *path, const char *dir, const char *format, double t, int animate,
                 gf_fig_written *out, gf_error *err);

/* Maps of a field.h5 grid (`gyroflume field`; gf_field_file_read): one figure per quantity
 * ("elevation" or "pressure"), frequency and wave, the amplitude |v| (viridis, from 0) over
 * the phase arg v (deg in (-180, 180], a cyclic palette; exp(+i w t) as in field.h5) on the
 * grid, points not in the water (NaN) left grey, so the hull's waterline shows as the edge of
 * the grey region. Waves: GF_FIG_WAVE_TOTAL the incident + diffracted wave of a heading (the
 * total wave about a fixed body), GF_FIG_WAVE_DIFFRACTION the diffracted wave of a heading,
 * GF_FIG_WAVE_RADIATION the radiated wave of a mode (per unit velocity amplitude). */
enum { GF_FIG_WAVE_TOTAL = 0, GF_FIG_WAVE_DIFFRACTION = 1, GF_FIG_WAVE_RADIATION = 2 };
/* The numbers such a map draws: amp[npoint] and phase[npoint] (deg) of wave at frequency
 * ifreq, heading or mode index (0..5), NaN where the file has NaN. */
int gf_fig_fieldmap_values(const char *path, const gf_field_file *f, const char *quantity, int wave, int ifreq,
                           int index, double *amp, double *phase, gf_error *err);
/* The figure's file name without folder and extension:
 *   field_Q_total_wW_hH, field_Q_diffraction_wW_hH, field_Q_radiation_MODE_wW
 * (Q the quantity, W the frequency in rad/s and H the heading in deg as %g, MODE surge .. yaw). */
void gf_fig_fieldmap_name(const gf_field_file *f, const char *quantity, int wave, int ifreq, int index, char *name,
                          size_t n);
/* Draw that figure as dir/NAME.format (png or svg); its path goes to out (may be NULL). */
int gf_fig_fieldmap(const char *path, const gf_field_file *f, const char *quantity, int wave, int ifreq, int index,
                    const char *dir, const char *format, gf_fig_written *out, gf_error *err);
/* The table frequency nearest to w (rad/s) into *ifreq; GF_EINVAL naming the table's range when
 * w lies outside [w_min, w_max] (beyond 1e-9 relative). */
int gf_fig_field_omega(const gf_field_file *f, double w, int *ifreq, gf_error *err);
/* The table heading equal to b (deg, modulo 360, to 1e-6 deg) into *ih; GF_EINVAL listing the
 * table's headings otherwise. */
int gf_fig_field_heading(const gf_field_file *f, double b, int *ih, gf_error *err);

/* Figures of n hydro tables with legend labels. */
int gf_fig_hydro(const gf_hydro *const *h, const char *const *labels, int n, const char *dir, const char *format,
                 gf_fig_written *out, gf_error *err);
/* The same with their impulse responses (irf NULL, or irf[k] NULL / nt = 0: none). */
int gf_fig_hydro_irf(const gf_hydro *const *h, const gf_hydro_irf *const *irf, const char *const *labels, int n,
                     const char *dir, const char *format, gf_fig_written *out, gf_error *err);

/* Kinds of coefficient for the negligible rule. */
enum { GF_FIG_KIND_ADDED_MASS = 0, GF_FIG_KIND_DAMPING = 1, GF_FIG_KIND_EXCITATION = 2, GF_FIG_KIND_RAO = 3 };
/* 1 if coefficient (i, j) (modes 0..5; j ignored for excitation and RAO) of h is negligible
 * by the rule above; *maxabs (may be NULL) gets its largest magnitude over the frequencies
 * (and headings), in its own unit. A kind the table does not hold (no RAO) is never negligible. */
int gf_fig_negligible(const gf_hydro *h, int kind, int i, int j, double *maxabs);

/* One quantity of a convergence study: its values on the n sizes and their Richardson estimate. */
typedef struct gf_fig_converged {
    const char *name;   /* e.g. "volume", "A33" */
    const char *unit;   /* e.g. "m^3" ("^2", "^3" are drawn as superscripts) */
    double omega;       /* rad/s for frequency-domain quantities, NaN otherwise */
    const double *value;/* [n] coarse to fine */
    gf_richardson rich; /* from the three finest */
    int negligible;     /* zero to round-off: drawn as such */
} gf_fig_converged;
/* Figure `name` (and name.csv) of nq quantities against the effective panel sizes h[n] (m),
 * coarse to fine, one panel per quantity (at most 6), in a layout of `cols` columns. */
int gf_fig_convergence(const gf_fig_converged *q, int nq, const double *h, int n, int cols, const char *title,
                       const char *dir, const char *name, const char *format, gf_fig_written *out, gf_error *err);
/* The table of every quantity of a study: name, unit, omega, the values per size, status,
 * order, extrapolated value, GCI (fraction), into path. */
int gf_fig_convergence_csv(const gf_fig_converged *q, int nq, const double *h, int n, const char *path,
                           gf_error *err);

#endif
