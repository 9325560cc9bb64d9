/* Spectral density (postproc/spectrum.h): Parseval (the density integrates to the variance)
 * and the peak of a sinusoid; and the JSON reader (solver/base/json_read.h). */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/json_read.h"
#include "postproc/spectrum.h"

static void parseval(void **state)
{
    (void)state;
    long n = 2000;
    double dt = 0.05, *t = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n);
    unsigned s = 12345;
    double mean = 0;
    for (long k = 0; k < n; k++) {
        s = s * 1103515245u + 12345u;
        t[k] = k * dt;
        x[k] = 0.3 + sin(1.3 * t[k]) + ((s >> 8) & 0xffff) / 65536.0 - 0.5;
        mean += x[k];
    }
    mean /= n;
    double var = 0;
    for (long k = 0; k < n; k++)
        var += (x[k] - mean) * (x[k] - mean);
    var /= n;
    int max = 2000, m = 0;
    double *w = malloc(sizeof(double) * max), *S = malloc(sizeof(double) * max);
    gf_error err = {0};
    /* all bins up to Nyquist, no smoothing: exact Parseval */
    assert_int_equal(gf_spectrum_density(t, x, n, 1, 0.0, 0.0, 1, w, S, max, &m, &err), GF_OK);
    double dw = 2 * M_PI / (n * dt), sum = 0;
    for (int k = 0; k < m; k++)
        sum += S[k] * dw;
    gf_assert_rel(sum, var, 1e-9);
    /* band averaging keeps the sum */
    int m4 = 0;
    assert_int_equal(gf_spectrum_density(t, x, n, 1, 0.0, 0.0, 4, w, S, max, &m4, &err), GF_OK);
    assert_int_equal(m4, m / 4);
    double sum4 = 0;
    for (int k = 0; k < m4; k++)
        sum4 += S[k] * 4 * dw;
    gf_assert_rel(sum4, var, 0.02); /* the last m mod 4 bins are dropped: tiny, noise only */
    free(t), free(x), free(w), free(S);
}

static void sinusoid_peak(void **state)
{
    (void)state;
    long n = 4000;
    double dt = 0.1, T = n * dt, w0 = 2 * M_PI * 37 / T; /* on a bin */
    double *t = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * 6 * n);
    for (long k = 0; k < n; k++) {
        t[k] = 10.0 + k * dt;
        x[6 * k + 3] = 2.0 * cos(w0 * t[k] + 0.4); /* strided like run.h5's roll column */
    }
    int m = 0, max = 500;
    double w[500], S[500];
    gf_error err = {0};
    assert_int_equal(gf_spectrum_density(t, x + 3, n, 6, 0.0, 3.0, 1, w, S, max, &m, &err), GF_OK);
    int kbest = 0;
    for (int k = 1; k < m; k++)
        if (S[k] > S[kbest])
            kbest = k;
    gf_assert_close(w[kbest], w0, 1e-9);
    gf_assert_rel(S[kbest] * (2 * M_PI / T), 2.0, 1e-9); /* the variance a^2/2 in one bin */
    free(t), free(x);
}

static void spectrum_errors(void **state)
{
    (void)state;
    double t[10] = {0, 1, 2, 3, 4, 5, 6, 7.5, 8, 9}, x[10] = {0};
    double w[10], S[10];
    int m;
    gf_error err = {0};
    assert_int_equal(gf_spectrum_density(t, x, 10, 1, 0.0, 0.0, 1, w, S, 10, &m, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "not uniform"));
}

static void json_reader(void **state)
{
    (void)state;
    gf_jv *v = NULL;
    gf_error err = {0};
    const char *text = " {\"a\": {\"b\": [1, 2.5e3, -0.5], \"s\": \"x\\\"y\\u00e9\\n\"}, \"t\": true, \"n\": null,"
                       " \"k.dot\": 7} ";
    assert_int_equal(gf_jv_parse(text, &v, &err), GF_OK);
    const gf_jv *b = gf_jv_path(v, "a.b");
    assert_non_null(b);
    assert_int_equal(b->type, GF_JV_ARRAY);
    assert_int_equal(b->n, 3);
    gf_assert_close(b->items[1].number, 2500.0, 0);
    assert_string_equal(gf_jv_string_at(v, "a.s"), "x\"y\xc3\xa9\n");
    gf_assert_close(gf_jv_number_at(v, "t"), 1.0, 0);
    assert_true(isnan(gf_jv_number_at(v, "n")));
    assert_true(isnan(gf_jv_number_at(v, "missing.path")));
    gf_assert_close(gf_jv_get(v, "k.dot")->number, 7.0, 0);
    gf_jv_free(&v);
    assert_null(v);
    const char *bad[] = {"{\"a\": 1,}", "{\"a\" 1}", "[1, 2", "\"open", "{} x", ""};
    for (int k = 0; k < 6; k++) {
        gf_error e = {0};
        assert_int_equal(gf_jv_parse(bad[k], &v, &e), GF_EPARSE);
        assert_null(v);
        assert_non_null(strstr(e.message, "character"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parseval),
        cmocka_unit_test(sinusoid_peak),
        cmocka_unit_test(spectrum_errors),
        cmocka_unit_test(json_reader),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
