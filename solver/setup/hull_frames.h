/* The hull in the frames of the free-surface field (run.h5 /field/hull, solver/io/run_h5.h):
 * the wetted panels of the hydro.h5 the run used, the body's displacement at each frame and
 * the panel pressure
 *
 *     p(q, t) = p_wave(q, t) + p_hs(q, t) + p_R(q, t)
 *
 * p_wave + p_hs of solver/td/hull_pressure.h (incident + diffracted, hydrostatic change), and
 * p_R the radiated pressure, built so that its integral is the radiation force F_R(t) the time
 * domain applied (gf_td_results.force, slot radiation: -A_inf x'' - mu, mu the state space's or
 * the convolution's memory force):
 *
 *     p_R(q, t) = sum_j s_j(t) P_j(q),   P_j(q) = -rho Re phi_j,q(w_N)                  (R)
 *     G s(t) = F_R(t),   G_ij = -sum_q P_j(q) n_i,q a_q   (= A_ij(w_N))
 *
 * phi_j,q(w_N) the radiation potential of panel q per unit velocity of mode j at the table's
 * highest frequency (hydro.h5 /gyroflume/solution), n_i the generalised normal about ref and
 * a_q the panel area (the BEM's own centroid integration, so that G is the table's A(w_N) to
 * round-off). -rho phi_j a_j is the pressure in phase with the acceleration of mode j (p =
 * -i w rho phi v, a = i w v); at w_N it is the shape closest to the w = inf one of the
 * -A_inf x'' term that the table holds (the BEM solves w = inf for A_inf but keeps no panel
 * potentials of it). Exact: -sum_q p_R n_i a_q = F_R,i in all six modes at every frame (G is
 * solved by LU with full pivoting; a mode whose pivot is below 1e-12 of the largest, a shape
 * with no force of its own, gets s_j = 0 and its force is then not reproduced). Approximated:
 * the distribution over the panels, one shape per mode for the whole of F_R (the memory part
 * mu has the shape of -rho Re phi(w_N) instead of its own frequency content, which the
 * transforms of the panel pressures p_m(w) = -i w rho phi_m would give per panel, as
 * field_frames.h does for the elevation, but whose panel integral would then be the
 * table's K(t) convolution and not the applied state space to round-off). */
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
 * results r of a run on hydro h (read from hydro_path) in waves w with the excitation ramp ramp_s
 * and the radiation memory memory_s (the length T of (M)):
 * the pose interpolated linearly between the records around t_k. *available = 0 and GF_OK (hf
 * empty) when the hydro.h5 holds no panels or no diffraction potentials: the run then has no hull
 * in its field. */
int gf_hull_frames_build(const char *hydro_path, const gf_hydro *h, const gf_waves *w, double ramp_s,
                         double memory_s, const gf_td_results *r, double field_dt, int nframe, gf_hull_frames *hf,
                         int *available, gf_error *err);
void gf_hull_frames_release(gf_hull_frames *hf);

#endif
