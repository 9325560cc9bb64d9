/* One-sided spectral density of a uniformly sampled record (roll, wave elevation) for the
 * spectra of `gyroflume plot`. Kernel: no I/O.
 *
 * Periodogram of the record after t0 with its mean removed: with T the record length,
 * dw = 2 pi / T and the Fourier amplitudes a_k = (2/N) sum_n x_n exp(-i w_k t_n) at
 * w_k = k dw (k >= 1), S(w_k) = |a_k|^2 / (2 dw), so that sum_k S(w_k) dw equals the
 * variance (Parseval) when all k up to Nyquist are kept. Smoothed by averaging `band`
 * adjacent bins (Bartlett/Daniell band averaging, which keeps the sum, i.e. the variance,
 * and cuts the scatter of the raw periodogram by sqrt(band)). Phasors by exact rotation,
 * refreshed from cos/sin every 1024 samples (as the time domain advances its waves). */
#ifndef GF_SPECTRUM_H
#define GF_SPECTRUM_H

#include "solver/base/status.h"

/* t[n] uniformly spaced (checked to 1e-6 relative), x[n]; record t >= t0. Frequencies up to
 * omega_max (rad/s; <= 0: Nyquist). Writes up to max values into omega[] (band centres,
 * rad/s) and S[] (unit of x squared per rad/s); returns the count in *nout. */
int gf_spectrum_density(const double *t, const double *x, long n, long stride, double t0, double omega_max,
                        int band, double *omega, double *S, int max, int *nout, gf_error *err);

#endif
