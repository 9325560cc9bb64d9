/* The effective wave slope of the seed paper's Section 4 model (bodies/paper_model.h) from the
 * BEM roll excitation of the hull, instead of a factor typed in.
 *
 * The paper drives its roll equation with D h alpha_m0 sin(w t), alpha_m0 "the maximum
 * significant wave slope". For a real hull the roll moment of a wave of amplitude A is not
 * C44 k A (the moment of a wave slope k A acting on the restoring) but |X_4(w, beta)| A, the
 * BEM roll excitation (Froude-Krylov plus diffraction). Their ratio is the classical
 * effective wave-slope coefficient (e.g. Lloyd, Seakeeping, 1989, Sec. 11; Bhattacharyya 1978):
 *
 *     r = |X_4(w, beta)| / (C44 k)          (X_4 per unit wave amplitude)
 *
 * with C44 = rho g V GM_T the hull's roll restoring from the same hydro.h5 (about its reference
 * point, the CoG), k the wavenumber of w at the table's depth (linear dispersion), w = 2 pi / T
 * at the paper's period and beta its heading (beam seas, 90 deg). X_4 between table points is
 * interpolated as everywhere in the time domain (gf_hydro_excitation_at: linear in w and heading
 * on magnitude and unwrapped phase); a period outside the table is an error, never an end value.
 * The paper model then uses alpha_m0 = r k H / 2. */
#ifndef GF_TD_PAPER_H
#define GF_TD_PAPER_H

#include "bodies/paper_model.h"
#include "cases/case.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"

typedef struct gf_paper_slope {
    double factor;        /* r = |X_4| / (C44 k), - */
    double omega;         /* w = 2 pi / T, rad/s */
    double wavenumber;    /* k at the table's depth, 1/m */
    double roll_excitation; /* |X_4(w, beta)|, N m per m of wave amplitude */
    double c44;           /* roll restoring of the table, N m/rad */
    double heading;       /* beta, deg */
    double depth;         /* m (INFINITY = deep) */
    char hydro[4096];     /* the hydro.h5 it came from ("" when computed from a table in memory) */
} gf_paper_slope;

/* r at period T (s) and heading (deg) from table h. */
int gf_paper_slope_from_hydro(const gf_hydro *h, double period, double heading_deg, gf_paper_slope *out,
                              gf_error *err);

/* paper.slope_hydro of the case: "" leaves p->slope_factor (paper.slope_factor) as it is
 * (*used = 0); a hydro.h5 path, or a case file (.cfg) whose `gyroflume run` cache entry in
 * folder paper.slope_cache is read (the same key as run: gf_hydro_cache_key), sets
 * p->slope_factor = r at the case's waves.period and waves.heading (*used = 1). info may be NULL. */
int gf_paper_slope_from_case(const gf_case *c, gf_paper_params *p, gf_paper_slope *info, int *used, gf_error *err);

/* From a case: keys "paper.*", plus ship.* and gyro.spin_rpm (see cases/case_schema.c). */
int gf_paper_model_params_from_case(const gf_case *c, gf_paper_params *p, gf_error *err);

#endif
