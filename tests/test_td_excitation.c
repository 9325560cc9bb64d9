/* The excitation sums of the time domain (gf_wave_series, solver/td/waves.h) against the direct
 * sums evaluated here in long double: a 200-component PM sea on the half-step grid of
 * dt = 0.01 s (Chebyshev blocks), the same on a coarse grid (the direct path), a single
 * regular component, and blocks visited out of order. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "solver/td/waves.h"

#define NOUT 7

/* sum_k Re c[k][m] exp(i w_k q delta), in long double with the phase reduced exactly as the
 * product w_k (q delta) in long double. */
static void direct(const gf_waves *w, const double complex *c, long q, double delta, double out[NOUT])
{
    for (int m = 0; m < NOUT; m++) {
        long double s = 0.0L;
        for (int k = 0; k < w->n; k++) {
            long double ph = (long double)w->omega[k] * ((long double)q * (long double)delta);
            s += (long double)creal(c[k * NOUT + m]) * cosl(ph) - (long double)cimag(c[k * NOUT + m]) * sinl(ph);
        }
        out[m] = (double)s;
    }
}

/* Coefficients: amplitude times a fixed complex "transfer" per output and component, so
 * that the outputs have different phases and sizes (like six force modes and the elevation). */
static double complex *coefficients(const gf_waves *w, double scale[NOUT])
{
    double complex *c = malloc(sizeof(double complex) * (size_t)w->n * NOUT);
    for (int m = 0; m < NOUT; m++)
        scale[m] = 0.0;
    for (int k = 0; k < w->n; k++)
        for (int m = 0; m < NOUT; m++) {
            double complex x = (1.0 + m) * 1e5 * cexp(I * (0.7 * m + w->omega[k] * (0.3 + 0.1 * m)));
            c[k * NOUT + m] = w->amplitude[k] * cexp(I * w->phase[k]) * x;
            scale[m] += cabs(c[k * NOUT + m]);
        }
    return c;
}

static void check_series(const gf_waves *w, double delta, int expect_chebyshev, double rtol)
{
    gf_error err = {0};
    double scale[NOUT];
    double complex *c = coefficients(w, scale);
    gf_wave_series *s = gf_wave_series_alloc(w->n, w->omega, NOUT, c, delta, &err);
    assert_non_null(s);
    int L, N;
    gf_wave_series_layout(s, &L, &N);
    if (expect_chebyshev)
        assert_true(N >= 0 && L > N + 1);
    else
        assert_int_equal(N, -1);
    double worst = 0.0;
    /* the first blocks sample by sample, then samples late in an hour's run, then back */
    long qs[2000], qlate = (long)(3590.0 / delta);
    int nq = 0;
    for (long q = 0; q < 1500; q++)
        qs[nq++] = q;
    for (long q = qlate; q < qlate + 400; q++)
        qs[nq++] = q;
    for (long q = 3 * L - 5; q < 3 * L + 95; q++)
        qs[nq++] = q;
    for (int i = 0; i < nq; i++) {
        double got[NOUT], ref[NOUT];
        gf_wave_series_eval(s, qs[i], got);
        direct(w, c, qs[i], delta, ref);
        for (int m = 0; m < NOUT; m++) {
            double e = fabs(got[m] - ref[m]) / scale[m];
            if (e > worst)
                worst = e;
        }
    }
    print_message("delta %g s, %d components: block %d samples, degree %d; worst |error| / sum |c| = %.2e\n", delta,
                  w->n, L, N, worst);
    assert_true(worst < rtol);
    gf_wave_series_free(&s);
    free(c);
}

static void test_series_irregular(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_wave_params wp = {"pm", 1.5, 4.0, GF_PERIOD_PEAK, 0, 90.0, 7, 200, 0, 0, 16.0, 9.81};
    gf_waves *w = NULL;
    assert_int_equal(gf_waves_synthesise(&wp, &w, &err), 0);
    /* half steps of dt = 0.01 s: Chebyshev; at t ~ 3600 s the phase w t ~ 2e4 rad carries
       rounding of order 1e-12 in any double evaluation, hence 1e-11 */
    check_series(w, 0.005, 1, 1e-11);
    /* half steps of dt = 1 s: the direct sum */
    check_series(w, 0.5, 0, 1e-11);
    gf_waves_free(&w);
}

static void test_series_regular(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_wave_params wp = {"regular", 0.2, 3.7, GF_PERIOD_PEAK, 0, 90.0, 0, 1, 0, 0, INFINITY, 9.81};
    gf_waves *w = NULL;
    assert_int_equal(gf_waves_synthesise(&wp, &w, &err), 0);
    check_series(w, 0.005, 0, 1e-11);
    gf_waves_free(&w);
}

static void test_series_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    double om[2] = {1.0, -1.0};
    double complex c[2] = {1.0, 1.0};
    assert_null(gf_wave_series_alloc(2, om, 1, c, 0.01, &err));
    assert_int_equal(err.code, GF_EINVAL);
    gf_error err2 = {0};
    assert_null(gf_wave_series_alloc(1, om, 1, c, 0.0, &err2));
    assert_int_equal(err2.code, GF_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_series_irregular),
        cmocka_unit_test(test_series_regular),
        cmocka_unit_test(test_series_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
