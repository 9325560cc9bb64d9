/* Wave spectra and synthesis: spectral moments against the closed forms, a 3-hour
 * realisation against its target (Welch estimate of the record), dispersion, the PRNG's
 * published test vector, and the excitation interpolation. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "solver/td/waves.h"

/* PM closed forms: S = A w^-5 exp(-B w^-4), m_n = A/4 B^((n-4)/4) Gamma((4-n)/4), B = 5/4 wp^4:
 * T1/Tp = 1 / (1.25^(1/4) Gamma(3/4)), Tz/Tp = 1 / (1.25 pi)^(1/4). */
static void test_pm_moments(void **state)
{
    (void)state;
    gf_spectrum_params p = {2.0, 7.0, 0.0, 0.0};
    gf_spectrum_prepare(&gf_spectrum_pierson_moskowitz, &p);
    double m0 = gf_spectrum_moment(&gf_spectrum_pierson_moskowitz, &p, 0);
    gf_assert_rel(m0, 2.0 * 2.0 / 16.0, 1e-6);
    double m1 = gf_spectrum_moment(&gf_spectrum_pierson_moskowitz, &p, 1);
    double m2 = gf_spectrum_moment(&gf_spectrum_pierson_moskowitz, &p, 2);
    gf_assert_rel(2 * M_PI * m0 / m1 / 7.0, 1.0 / (pow(1.25, 0.25) * tgamma(0.75)), 1e-5);
    gf_assert_rel(2 * M_PI * sqrt(m0 / m2) / 7.0, 1.0 / pow(1.25 * M_PI, 0.25), 1e-5);

    gf_error err = {0};
    double tp;
    assert_int_equal(gf_spectrum_peak_period(&gf_spectrum_pierson_moskowitz, 0.0, 4.0, GF_PERIOD_ZERO, &tp, &err), 0);
    gf_assert_rel(tp, 4.0 * pow(1.25 * M_PI, 0.25), 1e-5);
}

static void test_jonswap_normalised(void **state)
{
    (void)state;
    gf_spectrum_params p = {1.5, 4.0, 3.3, 0.0};
    gf_spectrum_prepare(&gf_spectrum_jonswap, &p);
    gf_assert_rel(gf_spectrum_moment(&gf_spectrum_jonswap, &p, 0), 1.5 * 1.5 / 16.0, 1e-6);
    /* DNV-RP-C205's approximate normalisation A = 1 - 0.287 ln gamma is within 1 %. */
    gf_spectrum_params q = {1.5, 4.0, 1.0, 0.0};
    gf_spectrum_prepare(&gf_spectrum_jonswap, &q);
    double w = 2 * M_PI / 4.0;
    double ratio = gf_spectrum_jonswap.density(&p, w) / (3.3 * gf_spectrum_pierson_moskowitz.density(&q, w));
    gf_assert_rel(ratio, 1.0 - 0.287 * log(3.3), 0.01);
    /* gamma = 1 is PM. */
    gf_assert_rel(gf_spectrum_jonswap.density(&q, 1.3), gf_spectrum_pierson_moskowitz.density(&q, 1.3), 1e-6);
}

/* In-place radix-2 FFT (test-local, independent of the library). */
static void fft(double complex *x, int n)
{
    for (int i = 1, j = 0; i < n; i++) {
        int bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j) {
            double complex t = x[i];
            x[i] = x[j];
            x[j] = t;
        }
    }
    for (int len = 2; len <= n; len <<= 1) {
        double complex wl = cexp(-2.0 * I * M_PI / len);
        for (int i = 0; i < n; i += len) {
            double complex w = 1.0;
            for (int k = 0; k < len / 2; k++) {
                double complex u = x[i + k], v = x[i + k + len / 2] * w;
                x[i + k] = u + v;
                x[i + k + len / 2] = u - v;
                w *= wl;
            }
        }
    }
}

/* Welch estimate (Hann, 50 % overlap) of the one-sided spectrum in rad/s of record x[n]
 * sampled at dt: S[i] at w = 2 pi i / (nseg dt), i = 0..nseg/2. */
static void welch(const double *x, int n, double dt, int nseg, double *S)
{
    double complex *buf = malloc(sizeof *buf * nseg);
    double *win = malloc(sizeof *win * nseg), wsum = 0.0;
    for (int i = 0; i < nseg; i++) {
        win[i] = 0.5 - 0.5 * cos(2 * M_PI * i / nseg);
        wsum += win[i] * win[i];
    }
    for (int i = 0; i <= nseg / 2; i++)
        S[i] = 0.0;
    int count = 0;
    for (int start = 0; start + nseg <= n; start += nseg / 2) {
        double mean = 0.0;
        for (int i = 0; i < nseg; i++)
            mean += x[start + i] / nseg;
        for (int i = 0; i < nseg; i++)
            buf[i] = (x[start + i] - mean) * win[i];
        fft(buf, nseg);
        for (int i = 0; i <= nseg / 2; i++) {
            double p = creal(buf[i] * conj(buf[i])) * dt / wsum; /* two-sided per Hz */
            S[i] += (i == 0 || i == nseg / 2 ? 1.0 : 2.0) * p / (2 * M_PI);
        }
        count++;
    }
    for (int i = 0; i <= nseg / 2; i++)
        S[i] /= count;
    free(buf);
    free(win);
}

/* Peak period of a measured spectrum: least-squares fit of the target family's shape (Hs from
 * the record's variance, Tp free) by golden-section search. The argmax of a raw line spectrum
 * is not a consistent estimator (the component density in any small band is random). */
static double fitted_tp(const gf_wave_spectrum *s, double gamma, const double *S, int nseg, double dt,
                        double hs, double tp0)
{
    double a = 0.7 * tp0, b = 1.3 * tp0, gr = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - gr * (b - a), d = a + gr * (b - a);
    double fc = 0, fd = 0;
    for (int pass = 0; pass < 60; pass++) {
        double tps[2] = {c, d}, f[2];
        for (int q = 0; q < 2; q++) {
            gf_spectrum_params p = {hs, tps[q], gamma, 0.0};
            gf_spectrum_prepare(s, &p);
            double r = 0.0;
            for (int i = 1; i <= nseg / 2; i++) {
                double w = 2 * M_PI * i / (nseg * dt);
                double e = S[i] - s->density(&p, w);
                r += e * e;
            }
            f[q] = r;
        }
        fc = f[0];
        fd = f[1];
        if (fc < fd) {
            b = d;
        } else {
            a = c;
        }
        c = b - gr * (b - a);
        d = a + gr * (b - a);
    }
    (void)fc;
    (void)fd;
    return 0.5 * (a + b);
}

static void check_realisation(const char *spectrum, double gamma, double hs, double tp, uint64_t seed)
{
    gf_error err = {0};
    gf_wave_params p = {spectrum, hs, tp, GF_PERIOD_PEAK, gamma, 90.0, seed, 200, 0.0, 0.0, INFINITY, 9.81};
    gf_waves *w = NULL;
    assert_int_equal(gf_waves_synthesise(&p, &w, &err), 0);
    assert_int_equal(w->n, 200);
    /* Frequencies strictly increasing and not equally spaced. */
    for (int k = 1; k < w->n; k++)
        assert_true(w->omega[k] > w->omega[k - 1]);
    const double dt = 0.25, duration = 3 * 3600.0;
    int n = (int)(duration / dt);
    double *x = malloc(sizeof *x * n), var = 0.0, mean = 0.0;
    for (int i = 0; i < n; i++) {
        x[i] = gf_waves_elevation(w, 3.0, -2.0, i * dt);
        mean += x[i] / n;
    }
    for (int i = 0; i < n; i++)
        var += (x[i] - mean) * (x[i] - mean) / n;
    double hs_meas = 4.0 * sqrt(var);
    gf_assert_rel(hs_meas, hs, 0.02);

    const int nseg = 4096;
    double *S = malloc(sizeof *S * (nseg / 2 + 1));
    welch(x, n, dt, nseg, S);
    /* Hs from the Welch spectrum's area too. */
    double m0 = 0.0;
    for (int i = 1; i <= nseg / 2; i++)
        m0 += S[i] * 2 * M_PI / (nseg * dt);
    gf_assert_rel(4.0 * sqrt(m0), hs, 0.02);
    const gf_wave_spectrum *s = gf_wave_spectrum_find(spectrum);
    double tp_meas = fitted_tp(s, gamma, S, nseg, dt, hs_meas, tp);
    print_message("%s: Hs %.4f (target %.3f), Tp fitted %.4f (target %.3f)\n", spectrum, hs_meas, hs, tp_meas, tp);
    gf_assert_rel(tp_meas, tp, 0.03);
    free(S);
    free(x);
    gf_waves_free(&w);
    assert_null(w);
}

static void test_pm_3h_realisation(void **state)
{
    (void)state;
    check_realisation("pm", 0.0, 1.5, 4.0, 12345);
}

static void test_jonswap_3h_realisation(void **state)
{
    (void)state;
    check_realisation("jonswap", 3.3, 2.5, 8.0, 7);
}

/* Published first outputs of splitmix64 from state 0 (Vigna's reference implementation). */
static void test_splitmix64_vector(void **state)
{
    (void)state;
    uint64_t s = 0;
    assert_true(gf_splitmix64(&s) == 0xE220A8397B1DCDAFULL);
    assert_true(gf_splitmix64(&s) == 0x6E789E6AA1B965F4ULL);
    /* Same seed, same realisation. */
    gf_error err = {0};
    gf_wave_params p = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0.0, 90.0, 99, 50, 0.0, 0.0, INFINITY, 9.81};
    gf_waves *a = NULL, *b = NULL;
    assert_int_equal(gf_waves_synthesise(&p, &a, &err), 0);
    assert_int_equal(gf_waves_synthesise(&p, &b, &err), 0);
    assert_memory_equal(a->phase, b->phase, sizeof(double) * 50);
    gf_assert_rel(a->repeat_period, 2 * M_PI / a->domega, 1e-15);
    gf_waves_free(&a);
    gf_waves_free(&b);
}

static void test_dispersion_and_regular(void **state)
{
    (void)state;
    double h = 16.0, g = 9.81;
    for (double w = 0.2; w < 5.0; w += 0.7) {
        double k = gf_wavenumber(w, h, g);
        gf_assert_rel(g * k * tanh(k * h), w * w, 1e-12);
    }
    gf_assert_rel(gf_wavenumber(2.0, INFINITY, g), 4.0 / g, 1e-15);
    gf_error err = {0};
    gf_wave_params p = {"regular", 0.4, 5.0, GF_PERIOD_PEAK, 0.0, 45.0, 1, 1, 0.0, 0.0, INFINITY, g};
    gf_waves *w = NULL;
    assert_int_equal(gf_waves_synthesise(&p, &w, &err), 0);
    assert_int_equal(w->n, 1);
    /* Crest at the origin at t = 0 with amplitude H/2; a quarter wavelength along the heading, zero. */
    gf_assert_close(gf_waves_elevation(w, 0, 0, 0), 0.2, 1e-15);
    double lambda = 2 * M_PI / w->wavenumber[0], c = cos(M_PI / 4);
    gf_assert_close(gf_waves_elevation(w, 0.25 * lambda * c, 0.25 * lambda * c, 0), 0.0, 1e-12);
    gf_waves_free(&w);
    /* The grid evaluation equals the pointwise one (an irregular sea). */
    gf_wave_params q = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0.0, 60.0, 3, 40, 0.0, 0.0, 16.0, g};
    assert_int_equal(gf_waves_synthesise(&q, &w, &err), 0);
    double xs[3] = {-10, 0, 7.5}, ys[2] = {-3, 4}, grid[6];
    gf_waves_elevation_grid(w, 12.3, xs, 3, ys, 2, grid);
    for (int iy = 0; iy < 2; iy++)
        for (int ix = 0; ix < 3; ix++)
            gf_assert_close(grid[iy * 3 + ix], gf_waves_elevation(w, xs[ix], ys[iy], 12.3), 1e-12);
    /* ... and a prepared grid at several times (its phasors reused) */
    gf_waves_grid *wg = gf_waves_grid_alloc(w, xs, 3, ys, 2, &err);
    assert_non_null(wg);
    for (int k = 0; k < 3; k++) {
        double t = 5.0 + 17.25 * k;
        gf_waves_grid_eval(wg, t, grid);
        for (int iy = 0; iy < 2; iy++)
            for (int ix = 0; ix < 3; ix++)
                gf_assert_close(grid[iy * 3 + ix], gf_waves_elevation(w, xs[ix], ys[iy], t), 1e-12);
    }
    gf_waves_grid_free(&wg);
    assert_null(wg);
    gf_waves_free(&w);
    /* Bad input gets an error. */
    p.period = -1.0;
    assert_int_equal(gf_waves_synthesise(&p, &w, &err), GF_EINVAL);
    assert_null(w);
}

/* A body whose excitation is that of a point at x0 = 20 m: X = X0 exp(-i k x0 cos beta)
 * with k = w^2/g. Magnitude/phase interpolation between table points 0.05 rad/s apart is
 * exact in magnitude and, the phase being quadratic in w, within its curvature in phase. */
static void test_excitation_interpolation(void **state)
{
    (void)state;
    gf_error err = {0};
    int nf = 60;
    gf_hydro *h = gf_hydro_alloc(nf, 2, &err);
    h->heading[0] = 0.0;
    h->heading[1] = 90.0;
    double x0 = 20.0, g = 9.81;
    for (int f = 0; f < nf; f++) {
        double w = 0.2 + 0.05 * f;
        h->omega[f] = w;
        for (int b = 0; b < 2; b++)
            for (int m = 0; m < 6; m++)
                h->excitation[gf_hydro_fhm(h, f, b, m)] =
                    (1000.0 * (m + 1)) * cexp(-I * w * w / g * x0 * cos(h->heading[b] * M_PI / 180));
    }
    double complex x[6];
    double w = 1.2 + 0.025; /* mid-way between two table points */
    assert_int_equal(gf_hydro_excitation_at(h, w, 0.0, x, &err), 0);
    gf_assert_rel(cabs(x[3]), 4000.0, 1e-12);
    double exact_phase = -w * w / g * x0, dphase = 0.25 * 0.05 * 0.05 * 2 * x0 / g; /* curvature bound */
    gf_assert_close(remainder(carg(x[3]) - exact_phase, 2 * M_PI), 0.0, dphase);
    /* Re/Im interpolation would lose magnitude here: the phase turns by ~0.5 rad per table step. */
    /* Heading half-way (45 deg) and modulo 360 (-315 = 45). */
    double complex y[6];
    assert_int_equal(gf_hydro_excitation_at(h, 1.2, 45.0, x, &err), 0);
    assert_int_equal(gf_hydro_excitation_at(h, 1.2, -315.0, y, &err), 0);
    gf_assert_close(cabs(x[0] - y[0]), 0.0, 1e-9);
    gf_assert_rel(cabs(x[0]), 1000.0, 1e-12);
    /* A heading the table does not cover is an error (0..90 only). */
    assert_int_equal(gf_hydro_excitation_at(h, 1.2, 180.0, x, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "heading"));
    gf_hydro_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pm_moments),
        cmocka_unit_test(test_jonswap_normalised),
        cmocka_unit_test(test_pm_3h_realisation),
        cmocka_unit_test(test_jonswap_3h_realisation),
        cmocka_unit_test(test_splitmix64_vector),
        cmocka_unit_test(test_dispersion_and_regular),
        cmocka_unit_test(test_excitation_interpolation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
