/* Waves: wave spectra (a strategy table) and the synthesis of a long-crested sea as a sum
 * of linear Airy components, with the excitation each component puts on the ship.
 *
 * Elevation (time factor exp(+i w t), heading beta = direction the waves travel, from +x
 * counter-clockwise):
 *     eta(x, y, t) = sum_k a_k cos(w_k t - k_k (x cos beta + y sin beta) + phi_k)
 * Excitation (X(w, beta) per unit amplitude, phase relative to the crest at the origin):
 *     F_m(t) = Re sum_k a_k X_m(w_k, beta) exp(i (w_k t + phi_k))
 *
 * Spectra (one-sided, in circular frequency, S in m^2 s/rad, int_0^inf S dw = Hs^2/16):
 *   Pierson-Moskowitz in its two-parameter (Hs, Tp) form (ITTC 1978; DNV-RP-C205 eq. 3.5.5):
 *     S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4),  wp = 2 pi / Tp
 *   JONSWAP (Hasselmann et al. 1973; DNV-RP-C205 eq. 3.5.6):
 *     S(w) = A_g S_PM(w) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 (w <= wp), 0.09,
 *     with A_g computed numerically so that int S = Hs^2/16 exactly (DNV's 1 - 0.287 ln gamma
 *     is the same normalisation, approximated).
 *
 * The period given by the user (waves.period) is the peak period Tp by default; the mean
 * period T1 = 2 pi m0/m1 and the zero-crossing period Tz = 2 pi sqrt(m0/m2) are accepted too and
 * converted to Tp through the spectrum's own moments (for PM, T1 = 0.772 Tp, Tz = 0.710 Tp).
 * The paper's "wave period T = 4.0 s" of its PM sea is read as Tp: STAR-CCM+'s
 * Pierson-Moskowitz wave (the paper's solver) is specified by significant height and peak
 * period, and the paper observes the roll period equal to T, which is where a lightly damped
 * response to a PM sea of peak 4 s near the 3.8 s roll resonance concentrates.
 *
 * Discretisation: N components over [w_lo, w_hi], by default the band holding 99 % of the
 * spectrum's energy (0.5 % cut at each end; Hs of the components is then 0.995 of the target).
 * The band is cut into N equal bins of width dw and each component's frequency is drawn
 * uniformly inside its bin; a_k = sqrt(2 S(w_k) dw).
 * With equal spacing the record would repeat after 2 pi / dw (gf_waves.repeat_period); the
 * random perturbation makes the frequencies incommensurate, so the record does not repeat.
 * Random numbers (frequency perturbation and phases) come from splitmix64 (Steele, Lea and
 * Flood 2014) seeded by waves.seed, so a realisation is the same on every platform and libc.
 *
 * A regular wave is one component: a = H/2 (waves.hs is then the wave HEIGHT), w = 2 pi / T,
 * phase 0 (a crest at the origin at t = 0).
 *
 * Excitation is interpolated from the hydro table linearly in w on magnitude and unwrapped
 * phase (re/im interpolation shrinks the magnitude between points where the phase turns
 * quickly, as it does for a long ship at short waves), and linearly in heading the same way
 * (modulo 360; a heading the table does not cover is an error, never the nearest heading).
 * Outside the table's frequency range X is held at the nearest end value; the fraction of
 * wave variance outside the range is reported (gf_waves_excitation) so that a user sees it. */
#ifndef GF_WAVES_H
#define GF_WAVES_H

#include "solver/base/dispersion.h"
#include <complex.h>
#include <stdint.h>

#include "solver/base/hydro.h"
#include "solver/base/status.h"

/* Parameters of a spectrum in its canonical form. */
typedef struct gf_spectrum_params {
    double hs;    /* significant wave height Hm0 = 4 sqrt(m0) (m) */
    double tp;    /* peak period (s) */
    double gamma; /* JONSWAP peak enhancement factor (-); ignored by PM */
    double norm;  /* normalisation of the shape so that m0 = Hs^2/16 (-); 0: computed on each
                     call; gf_spectrum_prepare stores it once */
} gf_spectrum_params;

/* Strategy table of wave spectra. */
typedef struct gf_wave_spectrum {
    const char *name; /* case-file name: "pm", "jonswap" */
    const char *doc;  /* one line with the source */
    /* S(w) (m^2 s/rad) at circular frequency w (rad/s); 0 for w <= 0. */
    double (*density)(const gf_spectrum_params *p, double omega);
} gf_wave_spectrum;

extern const gf_wave_spectrum gf_spectrum_pierson_moskowitz;
extern const gf_wave_spectrum gf_spectrum_jonswap;
/* Fill p->norm for spectrum s (so that density is cheap). */
void gf_spectrum_prepare(const gf_wave_spectrum *s, gf_spectrum_params *p);
/* By name ("pm", "jonswap"); NULL if unknown. */
const gf_wave_spectrum *gf_wave_spectrum_find(const char *name);

typedef enum gf_period_type {
    GF_PERIOD_PEAK = 0, /* Tp: 2 pi / w at the spectral peak */
    GF_PERIOD_MEAN = 1, /* T1 = 2 pi m0 / m1 */
    GF_PERIOD_ZERO = 2  /* Tz = 2 pi sqrt(m0 / m2) */
} gf_period_type;
/* "peak" | "mean" | "zero"; -1 if unknown. */
int gf_period_type_from_name(const char *name);

/* Spectral moment m_n = int_0^inf w^n S(w) dw by composite Simpson on a fine grid (m^2 (rad/s)^n). */
double gf_spectrum_moment(const gf_wave_spectrum *s, const gf_spectrum_params *p, int n);
/* Peak period Tp of spectrum s (with shape parameter gamma) whose period of the given type is
 * `period`. Exact for any shape: periods of a given type scale with Tp. */
int gf_spectrum_peak_period(const gf_wave_spectrum *s, double gamma, double period, int period_type,
                            double *tp, gf_error *err);

/* What the user asks for. */
typedef struct gf_wave_params {
    const char *spectrum; /* "regular" | "pm" | "jonswap" */
    double hs;            /* significant height (m); for "regular" the wave height H (m) */
    double period;        /* period (s) of type period_type; for "regular" the wave period */
    int period_type;      /* gf_period_type (irregular only) */
    double gamma;         /* JONSWAP gamma (-) */
    double heading;       /* direction the waves travel (deg, from +x counter-clockwise) */
    uint64_t seed;        /* seed of the random phases and frequency perturbation */
    int ncomponents;      /* number of components N (irregular) */
    double omega_min;     /* lower end of the band (rad/s); <= 0: automatic (0.5 % of the energy below) */
    double omega_max;     /* upper end of the band (rad/s); <= 0: automatic (0.5 % of the energy above) */
    double depth;         /* water depth for the dispersion relation (m); INFINITY for deep */
    double g;             /* gravity (m/s^2) */
} gf_wave_params;

/* A realisation: plain data, arrays owned. */
typedef struct gf_waves {
    int n;              /* number of components */
    double *amplitude;  /* [n] a_k (m) */
    double *omega;      /* [n] w_k (rad/s) */
    double *wavenumber; /* [n] k_k from w^2 = g k tanh(k h) (rad/m) */
    double *phase;      /* [n] phi_k (rad) */
    double heading;     /* beta (deg) */
    double hs_target;   /* significant height of the target (m); for regular the height H */
    double tp;          /* peak period of the target spectrum (s); for regular the period */
    double hs_discrete; /* 4 sqrt(sum a_k^2 / 2) of the components (m) */
    double domega;      /* bin width (rad/s); 0 for regular */
    double repeat_period; /* 2 pi / domega: when an equally spaced set would repeat (s); INFINITY for regular */
    int regular;        /* 1 for a regular wave */
    char spectrum[16];  /* "regular" | "pm" | "jonswap" */
} gf_waves;

int gf_waves_synthesise(const gf_wave_params *p, gf_waves **out, gf_error *err);
void gf_waves_free(gf_waves **w);

/* Elevation eta(x, y, t) (m). */
double gf_waves_elevation(const gf_waves *w, double x, double y, double t);

/* Incident-wave elevation on a rectangular grid at time t: out[iy][ix] at (x[ix], y[iy]),
 * by separable phasors exp(-i k x cos b) exp(-i k y sin b) (one complex product per component
 * and point, no trigonometry in the loop). */
void gf_waves_elevation_grid(const gf_waves *w, double t, const double *x, int nx, const double *y, int ny,
                             double *out);
/* The same grid at many times: the phasors of x and y computed once (gf_waves_grid_alloc, the
 * arrays copied), each time one complex product per component and column and a real
 * multiply-add per component and point (gf_waves_grid_eval; one thread at a time on a grid).
 * gf_waves_elevation_grid is one evaluation of a grid of its own (NaN on a failure of memory). */
typedef struct gf_waves_grid gf_waves_grid;
gf_waves_grid *gf_waves_grid_alloc(const gf_waves *w, const double *x, int nx, const double *y, int ny, gf_error *err);
void gf_waves_grid_eval(gf_waves_grid *g, double t, double *out);
void gf_waves_grid_free(gf_waves_grid **g);

/* Complex excitation coefficients c[k][m] = a_k X_m(w_k, beta) exp(i phi_k) (N, N m) for the
 * 6 modes, so that F_m(t) = Re sum_k c[k][m] exp(i w_k t). outside_fraction (may be NULL)
 * receives the fraction of sum a_k^2 at frequencies outside the hydro table. */
int gf_waves_excitation(const gf_waves *w, const gf_hydro *h, double complex *c, double *outside_fraction,
                        gf_error *err);
/* X(w, beta) for one frequency and heading by the interpolation above: out[6]. */
int gf_hydro_excitation_at(const gf_hydro *h, double omega, double heading_deg, double complex out[6],
                           gf_error *err);
/* The interpolation of X above between two complex values with weight t in [0, 1] of b:
 * magnitude linear, the phase linear with the difference taken in (-pi, pi] (unwrapping between
 * neighbouring table points). */
double complex gf_interp_magphase(double complex a, double complex b, double t);
/* Where heading b (deg) falls in h's headings: a quantity of the table at b is interpolated
 * between headings i0 and i1 with weight t of i1. Headings are matched modulo 360; a table that
 * closes the circle (its gap from the last heading to the first + 360 no wider than its widest
 * interior step) interpolates across 360. A heading outside the table is GF_EINVAL. */
int gf_hydro_heading_weights(const gf_hydro *h, double b, int *i0, int *i1, double *t, gf_error *err);

/* Fast evaluation of sums of sinusoids on a uniform time grid, for the excitation in the
 * time domain:
 *     s_m(q) = Re sum_k c[k][m] exp(i w_k q delta),   m = 0 .. nout-1,  q = 0, 1, 2, ...
 * The grid is cut into blocks of L samples starting at t_b = b L delta. In each block the
 * phasors exp(i w_k t_b) are computed exactly (cos, sin: no rounding accumulates over the run)
 * and exp(i w_k tau), tau in [0, (L-1) delta], is replaced by its Chebyshev interpolant of
 * degree N at the first-kind points, so that a block costs nout x n x (N+1) products and each
 * sample nout x (N+1), instead of nout x n per sample. Its error is below
 *     4 sum_{n > N} (x/2)^n / n!,   x = w_max (L-1) delta / 2
 * times sum_k |c[k][m]| (Chebyshev coefficients of exp(i x u) are 2 i^n J_n(x), |J_n(x)| <=
 * (x/2)^n / n!, and the interpolant's error is at most twice the dropped coefficients: Trefethen,
 * Approximation Theory and Approximation Practice, 2013, Thms 8.1 and 8.2); N is chosen to make
 * that bound 2^-53, the unit round-off: an approximation at the level of the rounding of the
 * sum itself. L minimises the operation count; when no L makes the interpolation cheaper than
 * the direct sum (few components, or a coarse grid), the block uses the exact offsets
 * exp(i w_k l delta) instead (the direct sum). */
typedef struct gf_wave_series gf_wave_series; /* opaque */
/* n components of frequencies omega[n] (rad/s, >= 0) and coefficients c[n][nout]; grid step
 * delta (s). The arrays are copied. */
gf_wave_series *gf_wave_series_alloc(int n, const double *omega, int nout, const double complex *c, double delta,
                                     gf_error *err);
/* out[nout] = s_m(q), q >= 0. Fastest with q non-decreasing (each block is computed once). */
void gf_wave_series_eval(gf_wave_series *s, long q, double *out);
/* Samples per block and Chebyshev degree in use (degree -1: direct sum). */
void gf_wave_series_layout(const gf_wave_series *s, int *block, int *degree);
void gf_wave_series_free(gf_wave_series **s);

/* splitmix64: the state advances by the golden gamma; returns 64 random bits. */
uint64_t gf_splitmix64(uint64_t *state);
/* Uniform in [0, 1) with 53 random bits. */
double gf_random_uniform(uint64_t *state);

#endif
