/* The hull in the frames of the free-surface field (run.h5 /field/hull, solver/io/run_h5.h):
 * the wetted panels of the hydro.h5 the run used, the body's displacement at each frame and
 * the panel pressure of solver/td/hull_pressure.h from it. */
#ifndef GF_HULL_FRAMES_H
#define GF_HULL_FRAMES_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/io/run_h5.h"
#include "solver/td/td.h"
#include "solver/td/waves.h"

/* The data a gf_run_hull points at (owned). */
typedef struct gf_hull_frames {
    gf_run_hull hull;
    double *vertex, *centroid, *normal, *area, *pose, *pressure;
    int *panel;
} gf_hull_frames;

/* The frames t_k = k field_dt, k = 0 .. nframe - 1 (nframe as run.h5's /field/time) of the
 * results r of a run on hydro h (read from hydro_path) in waves w with the excitation ramp ramp_s:
 * the pose interpolated linearly between the records around t_k. *available = 0 and GF_OK (hf
 * empty) when the hydro.h5 holds no panels or no diffraction potentials: the run then has no hull
 * in its field. */
int gf_hull_frames_build(const char *hydro_path, const gf_hydro *h, const gf_waves *w, double ramp_s,
                         const gf_td_results *r, double field_dt, int nframe, gf_hull_frames *hf, int *available,
                         gf_error *err);
void gf_hull_frames_release(gf_hull_frames *hf);

#endif
