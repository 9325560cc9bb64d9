/* The hull in the frames of the free-surface field (run.h5 /field/hull, solver/io/run_h5.h):
 * the wetted panels of the hydro.h5 the run used, the body's displacement at each frame and
 * the panel pressure
 *
 *     p(q, t) = p_wave(q, t) + p_hs(q, t) + p_R(q, t)
 *
 * p_wave + p_hs of solver/td/hull_pressure.h (incident + diffracted, hydrostatic change), and
 * p_R the radiated pressure, whose integral is the radiation force F_R(t) the time domain
 * applied (gf_td_results.force, slot radiation: -A_inf x'' - mu, mu the memory force of the
 * state space or of the convolution), exactly, in all six modes at every frame:
 *
 *     p_R(q, t) = p_M(q, t) + sum_j s_j(t) P_j(q)                                        (R)
 *     G s(t) = F_R(t) + sum_q p_M(q, t) n_q a_q,   G_ij = -sum_q P_j(q) n_i,q a_q
 *
 * n_i the generalised normal (n, (x - ref) x n) and a_q the panel area. p_M is the memory part of
 * the linear radiated pressure of each panel (Cummins 1962, per panel as radiation_memory.h is
 * for the force): with the radiation potential phi_q,m(w) per unit velocity of mode m at the
 * table's frequencies (hydro.h5 /gyroflume/solution), p = -i w rho phi v = f v + i w m v,
 * f = rho w Im phi, m = -rho Re phi (time factor exp(+i w t)), and
 *
 *     p_M(q, t) = sum_m int_0^T k_q,m(tau) v_m(t - tau) dtau,
 *     k_q,m(tau) = (2/pi) int_0^inf f_q,m(w) cos(w tau) dw                                (M)
 *
 * f linear between 0 (f = 0 at w = 0) and the table's frequencies, beyond the last one w_N the
 * tail f(w_N) (w_N / w)^2 on a geometric grid (ratio 1.05) to 20 w_N, integrated exactly on the
 * linear pieces (Filon-type); T the run's memory (sim.memory), tau on the largest multiple of the
 * record interval at or below pi / (4 w_N), the trapezoid rule on the recorded velocity (linear
 * between records, zero before them). P_j is the panel's infinite-frequency pressure per unit
 * acceleration m_inf,q,j (the -A_inf x'' part): the hydro.h5 keeps no panel potentials at
 * w = inf (the BEM solves it for A_inf only), so it is Ogilvie's relation per panel,
 * m_inf = m(w) - (2/pi) PV int f(u) / (u^2 - w^2) du (exact on the linear pieces), averaged
 * over the upper half of the table's frequencies as radiation_memory.h estimates A_inf. G is
 * then near -A_inf, and s near the acceleration x''.
 *
 * Exact (round-off of the sums and of the 6 x 6 solve): -sum_q p_R n_i a_q = F_R,i. G is solved by
 * LU with full pivoting; a mode whose pivot is below 1e-12 of the largest (a shape with no force
 * of its own) gets s_j = 0, and its force is then not reproduced. Approximated: the distribution
 * over the panels. p_M is the table's linear memory of each panel; s carries -A_inf x'' and the
 * difference between the force the time domain applied (its state space fit, or the
 * convolution of the corrected K(t)) and the integral of p_M, on the shapes m_inf. */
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
