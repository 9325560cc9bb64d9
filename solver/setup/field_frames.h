/* The diffracted and radiated waves in the free-surface frames of a time-domain run (run.h5
 * /field/elevation, solver/io/run_h5.h), from the frequency-domain fields of solver/bem/field.h
 * on the frame grid, computed once per run from the hydro.h5's stored panel solution.
 *
 * Linear, time factor exp(+i w t), the conventions of field.h. At a grid point x (z = 0):
 *
 *   eta(x, t) = eta_I(x, t) + eta_D(x, t) + eta_R(x, t)
 *
 * Diffracted (the wave components k of solver/td/waves.h, with the excitation's ramp r(t)):
 *   eta_D(x, t) = r(t) Re sum_k a_k D(x; w_k, beta) exp(i (w_k t + phi_k))               (1)
 * D the diffraction elevation per unit amplitude of field.h at the table's frequencies and
 * headings, interpolated to w_k and beta as the excitation X is (waves.h: linearly in heading,
 * then in w, on magnitude and phase; held at the table's end values outside its frequencies),
 * so that the diffracted wave and the excitation the run applied are the same interpolation, of
 * D exp(+i k rho) (the scattered wave's travel phase taken out, put back at w_k).
 *
 * Radiated (Cummins 1962; Ogilvie 1964: the body's velocity history through causal impulse
 * responses, as the radiation force of solver/td/radiation_memory.h). R_m(x; w), the radiated
 * elevation per unit velocity amplitude of mode m (field.h), is the Fourier transform of a
 * causal impulse response k_m(x, tau) (the elevation at x after a unit velocity impulse of mode
 * m):   R_m(x; w) = int_0^inf k_m(x, tau) exp(-i w tau) dtau, so
 *   k_m(x, tau) = (2/pi) int_0^inf Re R_m cos(w tau) dw = -(2/pi) int_0^inf Im R_m sin(w tau) dw
 * for tau > 0. The kernel used is the mean of the two forms,
 *   k_m(x, tau) = (1/pi) int_0^inf [Re R_m cos(w tau) - Im R_m sin(w tau)] dw,           (2)
 * (1/(2 pi)) int_-inf^inf R_m exp(i w tau) dw, which for a causal R_m is the same function and
 * whose transform over all tau is R_m itself at every frequency; its part at tau < 0 is the
 * table's departure from causality (the interpolation of a phase that turns between table
 * points), reported as causality. R_m is taken as radiation_memory.h takes B(w): linear (re, im)
 * between the table's frequencies, zero at w = 0 and linear from there to the first frequency,
 * with the travel phase exp(-i k rho) (rho the horizontal distance from the reference point)
 * taken out before the interpolation and put back on a fine grid w_q = q dw, beyond the last
 * frequency w_N the tail Re R~(w_N) (w_N / w)^2 + i Im R~(w_N) w_N / w (R~ = R exp(+i k rho);
 * continuous at w_N, the 1/w of the rigid-lid limit) up to 4 w_N; (2) is the trapezoid sum on
 * that grid, an inverse FFT (dw dtau = 2 pi / N, dw at most 0.3 rad of phase per step over the
 * kernel's length and the travel delay). Then
 *   eta_R(x, t) = sum_m int_0^T k_m(x, tau) v_m(t - tau) dtau                              (3)
 * (trapezoid rule on a step dtau), v_m the recorded velocity (linear between records, zero
 * before t = 0). There is no instantaneous (infinite-frequency) term: the free-surface elevation
 * of a potential is -(1/g) dphi/dt, and the w -> inf limit of the potential, phi = 0 on the free
 * surface away from the body, has none. The memory T is the time the slowest-travelling
 * frequency of the table (the smallest group velocity over the table's frequencies) takes from
 * the reference point to the farthest grid point, plus the run's radiation memory (sim.memory);
 * the step dtau is the largest multiple of the record interval at or below pi / (4 w_N) (four
 * samples per period of the table's highest frequency).
 *
 * Points that are not in the water (field.h: inside the hull, under it on z = 0 within the
 * waterline, on its surface) are NaN in every frame. */
#ifndef GF_FIELD_FRAMES_H
#define GF_FIELD_FRAMES_H

#include <stddef.h>

#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/td/td.h"
#include "solver/td/waves.h"

typedef struct gf_field_frames_options {
    double memory_s;       /* the run's radiation memory (s), added to the travel time of T */
    int radiated;          /* 1: (1) + (3); 0: the diffracted wave (1) only */
    size_t memory_limit;   /* bytes the transfer functions, components and kernels may take (0: 2 GiB) */
    /* called once before the frequency-domain fields with total = table frequencies, then after
     * each frequency (done of total); may be NULL */
    void (*progress)(void *user, long done, long total);
    void *user;
} gf_field_frames_options;

/* What the frames hold (out of gf_field_frames_build). */
typedef struct gf_field_frames_info {
    long npoint, nwater;   /* grid points, those in the water */
    int radiated_modes;    /* bit mask of the modes whose radiated wave is in the frames (bit 0 surge) */
    double memory_s;       /* T of (3) (s) */
    double dtau;           /* step of (3) (s) */
    int ntau;              /* kernel samples, tau = 0 .. (ntau - 1) dtau */
    int nfine;             /* samples N of the transform of (2) (a power of 2) */
    double causality;      /* max over points and modes of max_{tau<0} |k| / max_{tau>=0} |k| on the kernel
                              grid mirrored to tau < 0 (0 for a causal table) */
    size_t bytes;          /* memory of the transfer functions and kernels */
} gf_field_frames_info;

/* The diffracted + radiated elevation at the frames t_k = k field_dt, k = 0 .. nframe - 1, on the
 * grid x_min, x_max, nx, y_min, y_max, ny (grid[6], as run_h5.h's field_grid) of the results r of
 * a run on hydro h (read from hydro_path) in waves w with the excitation ramp ramp_s:
 * *scattered [nframe][ny][nx] (m; owned by the caller: free), NaN at the points not in the water.
 * *available = 0 and GF_OK (*scattered NULL) when the hydro.h5 holds no panels or no panel
 * solution. GF_ENOMEM naming the sizes when the grid times the table needs more than
 * opt->memory_limit. */
int gf_field_frames_build(const char *hydro_path, const gf_hydro *h, const gf_waves *w, double ramp_s,
                          const gf_td_results *r, double field_dt, int nframe, const double grid[6],
                          const gf_field_frames_options *opt, double **scattered, int *available,
                          gf_field_frames_info *info, gf_error *err);

#endif
