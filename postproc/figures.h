/* The standard figures of gyroflume (what `gyroflume plot` and `gyroflume report` draw), built
 * from the readers of run.h5 and hydro.h5 and written with postproc/plot.h.
 *
 * Runs (several overlaid, e.g. gyro off and on):
 *   roll.png        roll angle (deg) against time
 *   precession.png  precession angle (deg) and gimbal torque (kN m) against time
 *   waves.png       wave elevation at the origin (m) against time
 *   spectrum.png    roll and wave-elevation spectral densities against frequency
 *                   (periodogram after sim.transient-like t0, band-averaged; postproc/spectrum.h)
 * Hydro tables (several overlaid, e.g. mesh sizes):
 *   hydro_added_mass.png, hydro_damping.png, hydro_excitation.png: A_ii(w), B_ii(w) and
 *   |X_i(w)| (first heading, or all headings for one file) per mode, 2 x 3 panels. */
#ifndef GF_FIGURES_H
#define GF_FIGURES_H

#include "solver/io/run_read.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"

enum { GF_FIG_ROLL = 1, GF_FIG_PRECESSION = 2, GF_FIG_WAVES = 4, GF_FIG_SPECTRUM = 8, GF_FIG_ALL = 15 };

#define GF_FIG_WRITTEN_MAX 16

typedef struct gf_fig_written {
    int n;                              /* number of files written */
    char path[GF_FIG_WRITTEN_MAX][4200]; /* their paths */
} gf_fig_written;

/* Parse "roll", "precession", "waves", "spectrum", "all" or a comma list into GF_FIG_* bits. */
int gf_fig_parse_what(const char *text, int *what, gf_error *err);

/* Figures of n runs with legend labels; t0 is the start of the spectra (s). */
int gf_fig_runs(const gf_run_data *runs, const char *const *labels, int n, const char *dir, int what,
                const char *format, double t0, gf_fig_written *out, gf_error *err);
/* Figures of n hydro tables with legend labels. */
int gf_fig_hydro(const gf_hydro *const *h, const char *const *labels, int n, const char *dir, const char *format,
                 gf_fig_written *out, gf_error *err);

#endif
