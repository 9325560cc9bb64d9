#include "postproc/spectrum.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>

int gf_spectrum_density(const double *t, const double *x, long n, long stride, double t0, double omega_max,
                        int band, double *omega, double *S, int max, int *nout, gf_error *err)
{
    *nout = 0;
    if (stride < 1)
        stride = 1;
    if (band < 1)
        band = 1;
    long i0 = 0;
    while (i0 < n && t[i0] < t0)
        i0++;
    long N = n - i0;
    if (N < 8)
        return GF_ERROR(err, GF_EINVAL, "spectrum: %ld samples after t0 = %g s, need at least 8", N, t0);
    double dt = (t[n - 1] - t[i0]) / (double)(N - 1);
    if (!(dt > 0))
        return GF_ERROR(err, GF_EINVAL, "spectrum: time does not increase");
    for (long k = i0 + 1; k < n; k++)
        if (fabs(t[k] - t[k - 1] - dt) > 1e-6 * dt + 1e-9)
            return GF_ERROR(err, GF_EINVAL, "spectrum: time step not uniform at sample %ld (%g s against %g s)",
                            k, t[k] - t[k - 1], dt);
    double mean = 0;
    for (long k = 0; k < N; k++)
        mean += x[(i0 + k) * stride];
    mean /= (double)N;
    double T = (double)N * dt; /* period of the discrete transform */
    double dw = 2 * M_PI / T, wnyq = M_PI / dt;
    if (omega_max <= 0 || omega_max > wnyq)
        omega_max = wnyq;
    int kmax = (int)floor(omega_max / dw * (1 + 1e-12)); /* keep the Nyquist bin despite round-off */
    int produced = 0;
    double acc_w = 0, acc_s = 0;
    int acc_n = 0;
    for (int k = 1; k <= kmax && produced < max; k++) {
        double wk = k * dw;
        /* sum x_n exp(-i wk n dt) by rotation, refreshed every 1024 samples */
        double complex sum = 0, ph = 1, rot = cexp(-I * wk * dt);
        for (long m = 0; m < N; m++) {
            if ((m & 1023) == 0)
                ph = cexp(-I * wk * dt * (double)m);
            sum += (x[(i0 + m) * stride] - mean) * ph;
            ph *= rot;
        }
        double complex a = 2.0 / (double)N * sum;
        /* at the Nyquist bin (even N) the cosine has no negative-frequency twin: half the 2/N power */
        double s = creal(a * conj(a)) / (2 * dw);
        if (2 * k == N)
            s *= 0.5;
        acc_w += wk;
        acc_s += s;
        if (++acc_n == band) {
            omega[produced] = acc_w / band;
            S[produced] = acc_s / band;
            produced++;
            acc_w = acc_s = 0;
            acc_n = 0;
        }
    }
    *nout = produced;
    return GF_OK;
}
