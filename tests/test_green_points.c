/* The few-point set-up of the Green function (gf_green_alloc_points, solver/green/green.h; the
 * default of `gyroflume green`): for a few expected points it evaluates the integrals directly,
 * without the per-frequency tables; from GF_GREEN_TABLE_POINTS on it is gf_green_alloc's set-up.
 * Checked at random pairs over every regime of the line protocol (finite depth at K h from 1e-3 to
 * 1e3, K = 0, K = inf, the long- and short-wave extremes, deep water), inside and beyond the tables'
 * reach, on the free surface and the bed: the direct values are within the tables' stated accuracy
 * (green.h, "Accuracy target": 1e-6 |G| and 1e-5 |grad G|, with the floors of 1e-9 and 1e-7 of the
 * Rankine terms' magnitude where G or its gradient nearly vanishes, the criterion of
 * test_green_eval.c) of the independent reference (tests/support/green_reference.c), and within
 * twice it of the table values (each method within it of the exact value); both give the same
 * statuses at the singular points and outside the fluid; many expected points give gf_green_alloc's
 * set-up, to the bit; a negative count is refused with gf_green_alloc's messages otherwise. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <string.h>

#include "solver/green/green.h"
#include "tests/support/green_reference.h"

static unsigned long long rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double gradnorm(const double complex d[3])
{
    return sqrt(creal(d[0] * conj(d[0]) + d[1] * conj(d[1]) + d[2] * conj(d[2])));
}

/* a depth in [-L, 0]: on the surface, on the bed, very near the surface, or anywhere */
static double pick_depth(double L)
{
    double u = urand();
    if (u < 0.15) return 0.0;
    if (u < 0.25) return -L;
    if (u < 0.45) return -L * pow(10.0, -6.0 * urand());
    return -L * urand();
}

/* |a - b| within m times the tables' accuracy for G (b the value the accuracy is taken relative to);
 * Rankine magnitudes sg, sd at distance r */
static int within(double complex Ga, const double complex dGa[3], double complex Gb, const double complex dGb[3], double sg,
                  double sd, double r, double m)
{
    double complex d[3] = {dGa[0] - dGb[0], dGa[1] - dGb[1], dGa[2] - dGb[2]};
    double eg = cabs(Ga - Gb), ed = gradnorm(d);
    return eg <= m * (1e-6 * cabs(Gb) + 1e-9 * sg) && ed <= m * (1e-5 * gradnorm(dGb) + 1e-7 * (sd + cabs(Gb) / r));
}

static void test_points_equal_tables(void **state)
{
    (void)state;
    static const double set[][2] = {{16.0, 0.5},  {1.0, 5.0},   {1.0, 1e-3},    {5.0, 0.02},     {2.0, 1.5},
                                    {3.0, 20.0},  {1.0, 1e3},   {16.0, 0.0},    {16.0, INFINITY}, {1.0, 1e-11},
                                    {1e6, 1.0},   {INFINITY, 0.3}, {INFINITY, 5.0}, {INFINITY, 0.0}, {INFINITY, INFINITY}};
    int nset = (int)(sizeof set / sizeof set[0]), total = 0;
    rng_state = 19;
    for (int c = 0; c < nset; c++) {
        double h = set[c][0], K = set[c][1];
        gf_error err = {0};
        gf_green *gt = gf_green_alloc(h, K, &err), *gp = gf_green_alloc_points(h, K, 1.0, &err);
        assert_non_null(gt);
        assert_non_null(gp);
        /* lengths: the depth, or in deep water the wavelength's scale (1 m at K = 0 and inf) */
        double L = isfinite(h) ? (K > 0.0 && isfinite(K) ? fmin(h, 1e3 / K) : h) : (K > 0.0 && isfinite(K) ? 1.0 / K : 1.0);
        int fails = 0, n = 0;
        for (int i = 0; i < 120; i++) {
            /* R up to 6 L: John's series beyond 4 h, the tables (or L's expansion) within */
            double R = i % 10 == 0 ? 0.0 : 6.0 * L * (i % 3 == 0 ? pow(10.0, -4.0 * urand()) : urand()), az = 6.283 * urand();
            double x[3] = {R * cos(az), R * sin(az), pick_depth(fmin(L, isfinite(h) ? h : L))};
            double xi[3] = {0.0, 0.0, pick_depth(fmin(L, isfinite(h) ? h : L))};
            if (isfinite(h) && h > L && i % 4 == 1) x[2] = -h * urand(), xi[2] = -h + h * 1e-3 * urand(); /* deep in the layer */
            double complex Gt, dGt[3], Gp, dGp[3];
            int rt = gf_green_eval(gt, x, xi, GF_GREEN_FULL, &Gt, dGt), rp = gf_green_eval(gp, x, xi, GF_GREEN_FULL, &Gp, dGp);
            assert_int_equal(rp, rt);
            if (rt) continue; /* (a singular point: both refuse it) */
            double sg = 0.0, sd = 0.0;
            gf_rankine_term t[3];
            int nt = gf_green_rankine_terms(gt, t, 3);
            for (int k = 0; k < nt; k++) {
                double r = hypot(R, x[2] - (t[k].zsign * xi[2] + t[k].zshift));
                sg += fabs(t[k].coef) / r;
                sd += fabs(t[k].coef) / (r * r);
            }
            n++;
            /* the direct values against the independent reference, to the tables' accuracy (they are
             * exact to rounding); against the tables to twice it (each within it of the exact value) */
            double complex Gr = Gt, dGr[3] = {dGt[0], dGt[1], dGt[2]};
            int with_ref = !(isfinite(h) && K * h > 1e4); /* (at K h = 1e6 the reference's integral takes minutes) */
            if (with_ref) assert_int_equal(gf_ref_green(h, K, x, xi, GF_REF_AUTO, &Gr, dGr), 0);
            double r = hypot(R, x[2] - xi[2]);
            int okr = !with_ref || within(Gp, dGp, Gr, dGr, sg, sd, r, 1.0), okt = within(Gp, dGp, Gt, dGt, sg, sd, r, 2.0);
            if (!okr || !okt) {
                if (++fails <= 5) {
                    double complex ep[3], et[3];
                    for (int k = 0; k < 3; k++) ep[k] = dGp[k] - dGr[k], et[k] = dGt[k] - dGr[k];
                    print_message("h %.17g K %.17g x (%.17g %.17g %.17g) xi (0 0 %.17g): points %.15g%+.15gi, tables "
                                  "%.15g%+.15gi, reference %.15g%+.15gi; |grad| %.3e, errors (points / tables) G %.2e / "
                                  "%.2e, grad %.2e / %.2e\n",
                                  h, K, x[0], x[1], x[2], xi[2], creal(Gp), cimag(Gp), creal(Gt), cimag(Gt), creal(Gr),
                                  cimag(Gr), gradnorm(dGr), cabs(Gp - Gr), cabs(Gt - Gr), gradnorm(ep), gradnorm(et));
                }
            }
        }
        assert_int_equal(fails, 0);
        assert_true(n >= 100);
        total += n;
        /* outside the fluid: the same refusal */
        double xa[3] = {1.0, 0.0, 0.5}, xia[3] = {0.0, 0.0, -0.5};
        double complex G, dG[3];
        assert_int_equal(gf_green_eval(gp, xa, xia, GF_GREEN_FULL, &G, dG), gf_green_eval(gt, xa, xia, GF_GREEN_FULL, &G, dG));
        gf_green_free(&gt);
        gf_green_free(&gp);
    }
    print_message("few-point set-up vs tables: %d pairs at %d (h, K), all within the tables' accuracy\n", total, nset);
}

/* From GF_GREEN_TABLE_POINTS expected points on, the set-up is gf_green_alloc's: the same values to the bit. */
static void test_points_many_is_tables(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_green *gt = gf_green_alloc(16.0, 0.5, &err), *gp = gf_green_alloc_points(16.0, 0.5, GF_GREEN_TABLE_POINTS, &err);
    assert_non_null(gt);
    assert_non_null(gp);
    double x[3] = {3.1, 1.2, -0.7}, xi[3] = {0.2, -0.4, -2.5};
    double complex Gt, dGt[3], Gp, dGp[3];
    assert_int_equal(gf_green_eval(gt, x, xi, GF_GREEN_WAVE, &Gt, dGt), 0);
    assert_int_equal(gf_green_eval(gp, x, xi, GF_GREEN_WAVE, &Gp, dGp), 0);
    assert_true(memcmp(&Gt, &Gp, sizeof Gt) == 0);
    assert_true(memcmp(dGt, dGp, sizeof dGt) == 0);
    gf_green_free(&gt);
    gf_green_free(&gp);
}

static void test_points_refused(void **state)
{
    (void)state;
    gf_error err = {0};
    assert_null(gf_green_alloc_points(16.0, 0.5, -1.0, &err));
    assert_int_equal(err.code, GF_EINVAL);
    assert_non_null(strstr(err.message, "points"));
    gf_error e2 = {0};
    assert_null(gf_green_alloc_points(16.0, 0.5, NAN, &e2));
    assert_int_equal(e2.code, GF_EINVAL);
    gf_error e3 = {0}, e4 = {0};
    assert_null(gf_green_alloc_points(-1.0, 0.5, 1.0, &e3)); /* the ranges and messages of gf_green_alloc */
    assert_null(gf_green_alloc(-1.0, 0.5, &e4));
    assert_int_equal(e3.code, e4.code);
    assert_string_equal(e3.message, e4.message);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_points_equal_tables),
        cmocka_unit_test(test_points_many_is_tables),
        cmocka_unit_test(test_points_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
