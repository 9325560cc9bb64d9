/* The effective wave slope of the paper's Section 4 model from a BEM roll excitation
 * (solver/setup/td_paper.h): r = |X_4(w, beta)| / (C44 k), checked on a table in memory against the
 * definition evaluated here independently (magnitude interpolated by hand, k by bisection on the
 * dispersion relation), through hydro.h5 and a case, and its errors. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/io/hydro_h5.h"
#include "solver/setup/td_paper.h"

static gf_hydro *table(void)
{
    gf_error err = {0};
    gf_hydro *h = gf_hydro_alloc(3, 2, &err);
    assert_non_null(h);
    h->rho = 1025.0;
    h->g = 9.81;
    h->depth = 16.0;
    const double w[3] = {1.5, 2.0, 2.5};
    memcpy(h->omega, w, sizeof w);
    h->heading[0] = 60.0;
    h->heading[1] = 90.0;
    for (int f = 0; f < 3; f++)
        for (int i = 0; i < 6; i++) {
            h->mass[i * 7] = 1e5;
            h->added_mass[gf_hydro_ij(f, i, i)] = 1e4;
            h->damping[gf_hydro_ij(f, i, i)] = 1e3 * (f + 1);
        }
    h->restoring[21] = 7.4e6;
    h->restoring[14] = 2.6e6;
    /* roll excitation, N m per m: magnitudes 4e5, 3e5, 2e5 at 90 deg, half of that at 60 deg */
    for (int f = 0; f < 3; f++)
        for (int b = 0; b < 2; b++) {
            double mag = (4e5 - 1e5 * f) * (b == 1 ? 1.0 : 0.5);
            h->excitation[gf_hydro_fhm(h, f, b, 3)] = mag * cexp(I * (0.3 + 0.4 * f));
            h->excitation[gf_hydro_fhm(h, f, b, 1)] = 1e5;
        }
    return h;
}

/* k tanh(k d) = w^2 / g by bisection (independent of the library's Newton). */
static double wavenumber(double w, double d, double g)
{
    double lo = 1e-8, hi = 10.0 * w * w / g + 10.0;
    for (int it = 0; it < 200; it++) {
        double m = 0.5 * (lo + hi);
        if (m * tanh(m * d) > w * w / g)
            hi = m;
        else
            lo = m;
    }
    return 0.5 * (lo + hi);
}

static void test_slope_definition(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = table();
    gf_paper_slope s;
    /* at a table point */
    assert_int_equal(gf_paper_slope_from_hydro(h, 2 * M_PI / 2.0, 90.0, &s, &err), 0);
    double k = wavenumber(2.0, 16.0, 9.81);
    gf_assert_rel(s.wavenumber, k, 1e-10);
    gf_assert_rel(s.roll_excitation, 3e5, 1e-12);
    gf_assert_rel(s.factor, 3e5 / (7.4e6 * k), 1e-10);
    /* between frequencies and headings: magnitudes interpolate linearly */
    assert_int_equal(gf_paper_slope_from_hydro(h, 2 * M_PI / 2.25, 75.0, &s, &err), 0);
    k = wavenumber(2.25, 16.0, 9.81);
    gf_assert_rel(s.roll_excitation, 2.5e5 * 0.75, 1e-10);
    gf_assert_rel(s.factor, 2.5e5 * 0.75 / (7.4e6 * k), 1e-10);
    /* the paper model driven with it: D h alpha_m0 = (D h / C44) |X_4| H / 2 */
    gf_paper_params p;
    gf_paper_params_default(&p);
    p.wave_period = 2 * M_PI / 2.25;
    p.wave_height = 1.5;
    p.depth = 16.0;
    p.slope_factor = s.factor;
    double D, alpha, kk, H;
    assert_int_equal(gf_paper_model_derived(&p, &D, &alpha, &kk, &H, &err), 0);
    gf_assert_rel(D * p.gm * alpha, D * p.gm / 7.4e6 * s.roll_excitation * 0.75, 1e-9);
    gf_hydro_free(&h);
}

static void test_slope_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = table();
    gf_paper_slope s;
    /* a period outside the table is an error, never the end value */
    assert_int_equal(gf_paper_slope_from_hydro(h, 8.0, 90.0, &s, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "bem.periods"));
    gf_error_clear(&err);
    /* a heading the table does not cover */
    assert_int_not_equal(gf_paper_slope_from_hydro(h, 3.0, 180.0, &s, &err), 0);
    gf_error_clear(&err);
    h->restoring[21] = -1.0;
    assert_int_equal(gf_paper_slope_from_hydro(h, 3.0, 90.0, &s, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "C44"));
    gf_hydro_free(&h);
}

/* paper.slope_hydro through a hydro.h5 file and a case; a case file without a cached BEM. */
static void test_slope_case(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = table();
    char path[512], text[2048];
    snprintf(path, sizeof path, "%s/slope_hydro.h5", gf_test_tmpdir());
    if (gf_hydro_write_h5(path, h, NULL, &err))
        fail_msg("write: %s", err.message);
    gf_hydro_free(&h);
    snprintf(text, sizeof text,
             "waves = { spectrum = \"regular\"; hs = 1.5; period = 3.1415926535897931; heading = 90.0; };\n"
             "paper = { slope_hydro = \"%s\"; slope_factor = 0.9; };\n"
             "ship = { roll_inertia = 2370000.0; };\n",
             path);
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_string(c, text, "slope", &err), 0);
    gf_paper_params p;
    assert_int_equal(gf_paper_model_params_from_case(c, &p, &err), 0);
    gf_assert_rel(p.slope_factor, 0.9, 1e-15);
    gf_paper_slope s;
    int used = 0;
    if (gf_paper_slope_from_case(c, &p, &s, &used, &err))
        fail_msg("slope: %s", err.message);
    assert_int_equal(used, 1);
    gf_assert_rel(p.slope_factor, 3e5 / (7.4e6 * wavenumber(2.0, 16.0, 9.81)), 1e-10);
    gf_case_free(&c);

    /* a hull case whose hydro.h5 was never computed: an error that says how to get it */
    char cfg[512];
    snprintf(cfg, sizeof cfg, "%s/hull.cfg", gf_test_tmpdir());
    FILE *f = fopen(cfg, "w");
    assert_non_null(f);
    fputs("mesh = { source = \"cylinder\"; radius = 2.0; draft = 1.5; size = 1.0; };\n", f);
    fclose(f);
    snprintf(text, sizeof text,
             "paper = { slope_hydro = \"%s\"; slope_cache = \"%s/no-cache\"; };\nship = { roll_inertia = 2370000.0; };\n",
             cfg, gf_test_tmpdir());
    c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_string(c, text, "slope", &err), 0);
    assert_int_equal(gf_paper_model_params_from_case(c, &p, &err), 0);
    assert_int_equal(gf_paper_slope_from_case(c, &p, &s, &used, &err), GF_EIO);
    assert_non_null(strstr(err.message, "gyroflume run"));
    assert_int_equal(used, 0);
    gf_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slope_definition),
        cmocka_unit_test(test_slope_errors),
        cmocka_unit_test(test_slope_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
