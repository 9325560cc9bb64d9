/* The finite-depth tables limited to a body's reach (gf_green_alloc_reach with a finite reach_t:
 * the depth direction t = -(z + zeta) tabulated up to reach_t, rounded up to a whole number of the
 * tables' cells, instead of the layer's 2 h; s = |z - zeta| up to min(h, that); R up to reach_R
 * rounded up likewise, at least h, instead of 4 h).
 * (a) Inside the limited range the limited tables hold the whole layer's nodes (the same cells
 *     from 0), so G and grad G equal those of the whole tables (gf_green_alloc: R <= 4 h,
 *     t <= 2 h) to rounding: within 1e-11 of |G| and |grad G| (each plus 1e-9 of the size
 *     of the Rankine terms, 2 / r1, and 1e-7 of their gradient's, where the wave part nearly
 *     vanishes).
 * (b) Beyond it (t up to 2 h) the k rule is evaluated directly: within the tables' accuracy of
 *     the whole tables, 3e-6 |G| and 3e-5 |grad G| (for the two approximations together), or where
 *     G or its gradient nearly vanishes twice the floors above (green.h's 1e-9 and 1e-7 of the
 *     Rankine terms' size, for each of them).
 * (b') Likewise beyond the horizontal reach (R over reach_R rounded up to a whole number of cells,
 *     at least h): John's series, to the same accuracy.
 * (c) The limits are real: the set-up lists the tables' end at t < 2 h among its hand-over lines,
 *     and John's series from R within a cell above reach_R (or h).
 * Cases: h = 3 m (the hemisphere's bench depth) at K h from 0.3 to 15 (both pole forms of the
 * asymptote, short waves with the corner table), h = 16 m (the tug's flume), K = 0 and K = inf. */
#include "tests/support/test_support.h"
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "solver/green/green.h"
#include "solver/green/green_internal.h"

static unsigned long long seed = 4242;

static double urand(void)
{
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 9007199254740992.0;
}

/* The differences of G and of the gradient's norm: eg, ed relative to |b| plus 1e-9 (G) and 1e-7
 * (gradient) of the size of the Rankine terms (2 / r1, 2 / r1^2); og, od as fractions of what two
 * approximations to the tables' accuracy may differ by (green.h): 3e-6 |G| and 3e-5 |grad G|, or
 * where G or its gradient nearly vanishes twice those floors */
static void diff(double complex ga, const double complex *da, double complex gb, const double complex *db, double r1,
                 double *eg, double *ed, double *og, double *od)
{
    double nb = 0, nd = 0;
    for (int a = 0; a < 3; a++) {
        nb += cabs(db[a]) * cabs(db[a]);
        nd += cabs(da[a] - db[a]) * cabs(da[a] - db[a]);
    }
    double fg = 1e-9 * 2.0 / r1, fd = 1e-7 * 2.0 / (r1 * r1);
    *eg = cabs(ga - gb) / (cabs(gb) + fg);
    *ed = sqrt(nd) / (sqrt(nb) + fd);
    *og = cabs(ga - gb) / (3e-6 * cabs(gb) + 2.0 * fg);
    *od = sqrt(nd) / (3e-5 * sqrt(nb) + 2.0 * fd);
}

static void test_depth_range(void **state)
{
    (void)state;
    /* (h, K, reach_R, reach_t) */
    static const double set[][4] = {{3.0, 0.1, 8.2, 2.5},  {3.0, 0.4, 4.6, 2.2}, {3.0, 1.25, 3.0, 2.1},
                                    {3.0, 2.55, 2.5, 2.0}, {3.0, 5.0, 2.5, 2.0}, {16.0, 0.23, 38.0, 8.0},
                                    {16.0, 1.6, 34.0, 7.7}, {16.0, 0.0, 34.0, 7.7}, {16.0, INFINITY, 34.0, 7.7}};
    for (size_t c = 0; c < sizeof set / sizeof set[0]; c++) {
        double h = set[c][0], K = set[c][1], rR = set[c][2], rt = set[c][3];
        gf_error err = {0};
        gf_green *part = gf_green_alloc_reach(h, K, rR, rt, &err);
        assert_non_null(part);
        gf_green *full = gf_green_alloc(h, K, &err); /* the whole tables: R <= 4 h, t <= 2 h */
        assert_non_null(full);
        /* (c) the tables end at t in [reach_t, 2 h) */
        gf_green_edge e[16];
        int ne = gf_green_edges(part, e, 16), found = 0;
        double Tend = 2.0 * h, Rend = 0.0;
        for (int k = 0; k < ne && k < 16; k++) {
            if (e[k].axis == 1 && strstr(e[k].what, "tables end")) found = 1, Tend = e[k].at;
            if (e[k].axis == 0 && strstr(e[k].what, "John's series")) Rend = e[k].at;
        }
        assert_true(found);
        assert_true(Tend >= rt && Tend < 2.0 * h);
        /* and R at reach_R rounded up to a whole number of the tables' cells (at most h / 64 more),
         * at least h */
        assert_true(Rend >= rR || Rend == h);
        assert_true(Rend >= h && Rend <= fmax(h, rR + h / 64.0 + 1e-12));
        double in_g = 0, in_d = 0, out_g = 0, out_d = 0;
        int nin = 0, nout = 0, nfar = 0;
        for (int k = 0; k < 4500; k++) {
            /* (a) field and source points at depths within reach_t / 2 (the pair's t <= reach_t)
             * and R <= reach_R; (b) one of them deeper, down to 0.99 h, or R beyond the tables'
             * end (up to 1.5 reach_R; John's series) */
            int deeper = k % 3 == 2, farther = !deeper && k % 3 == 1 && k % 2 == 1, beyond = deeper || farther;
            double zmax = deeper ? 0.99 * h : 0.5 * rt, R = (farther ? 1.5 : 1.0) * rR * urand(), az = 7.0 * urand();
            double x[3] = {0.0, 0.0, -zmax * urand()}, xi[3] = {R * cos(az), R * sin(az), -zmax * urand()};
            if (k % 11 == 0) x[2] = 0.0; /* on the free surface */
            double t = -(x[2] + xi[2]), r1 = hypot(R, t);
            if (r1 < 1e-3) continue;
            if (deeper && t <= Tend) continue;
            if (farther && R < Rend) continue;
            if (!beyond && R > rR) continue;
            nfar += farther;
            for (int pt = 0; pt < 2; pt++) {
                double complex gp, gf, dp[3], df[3];
                assert_int_equal(gf_green_eval(part, x, xi, pt, &gp, dp), GF_OK);
                assert_int_equal(gf_green_eval(full, x, xi, pt, &gf, df), GF_OK);
                double eg, ed, og, od;
                diff(gp, dp, gf, df, r1, &eg, &ed, &og, &od);
                if (beyond) {
                    out_g = fmax(out_g, og), out_d = fmax(out_d, od), nout++;
                } else {
                    in_g = fmax(in_g, eg), in_d = fmax(in_d, ed), nin++;
                }
                /* gf_green_eval_both (the BEM's call) too */
                double complex gb, db[3], dbx[3];
                assert_int_equal(gf_green_eval_both(part, x, xi, pt, &gb, db, dbx), GF_OK);
                diff(gb, db, gf, df, r1, &eg, &ed, &og, &od);
                if (beyond) out_g = fmax(out_g, og), out_d = fmax(out_d, od);
                else in_g = fmax(in_g, eg), in_d = fmax(in_d, ed);
            }
        }
        printf("    h %g, K %g, reach R %g t %g (tables to R %.3f of 4h = %g, t %.3f of 2h = %g): inside %d: G %.1e "
               "grad %.1e; beyond %d (%d in R): G %.2f grad %.2f of the allowance\n",
               h, K, rR, rt, Rend, 4.0 * h, Tend, 2.0 * h, nin, in_g, in_d, nout, nfar, out_g, out_d);
        assert_true(nin > 1000);
        assert_true(nout > 100);
        assert_true(Rend >= 4.0 * h || nfar > 50);
        assert_true(in_g < 1e-11);
        assert_true(in_d < 1e-11);
        assert_true(out_g < 1.0);
        assert_true(out_d < 1.0);
        gf_green_free(&part);
        gf_green_free(&full);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_depth_range)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
