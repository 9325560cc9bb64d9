/* The judge first: the independent reference of tests/support/green_reference.c checked against
 * itself (two methods where both converge), against exact identities of the boundary-value
 * problem, and against the published FinGreen3D / Newman (1985) tables.
 *
 * FinGreen3D tables (tests/reference/fingreen3d_green_function_finite_depth, see SOURCES.md):
 * h = 1, z = zeta = 0 (both on the free surface), V = K = 5 (Test01) and 0.001 (Test02), R/h from
 * 0.08 to 6. What we learnt from the files and FinGreen3D.f90's header: the values are the FULL G
 * (TAG = 3: nothing excluded, G = 1/r + 1/r' + G_wave with r' the free-surface image), no 1/(4 pi)
 * factor, the same normalisation as ours; the time factor is exp(-i w t), so their G is the
 * complex conjugate of ours; dG/dR is the derivative with respect to the horizontal distance and
 * dG/dz with respect to the field point's z (at z = zeta = 0 the data obey dG/dz = K G, the
 * free-surface condition). Newman's 1985 "exact values" are given to about 6 significant digits
 * (stored as single precision); FinGreen3D's own columns, in double precision, differ from them
 * by up to 2.4e-6 (their last column) and by 4.8e-6 at R/h = 5.84 (Test01). So we hold the
 * reference to 1e-6 against FinGreen3D's values and to 1e-5 against Newman's. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

static double graddiff(const double complex a[3], const double complex b[3])
{
    double complex d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return gradnorm(d);
}

/* K0(1), K1(1), K0(0.01), K1(10) from Abramowitz & Stegun Table 9.8 (to the digits printed there). */
static void test_reference_bessel_k(void **state)
{
    (void)state;
    double k0, k1;
    gf_ref_bessel_k(1.0, &k0, &k1);
    gf_assert_rel(k0, 0.4210244382, 1e-9);
    gf_assert_rel(k1, 0.6019072302, 1e-9);
    gf_ref_bessel_k(10.0, &k0, &k1);
    gf_assert_rel(k0, 1.778006232e-5, 1e-8);
    gf_assert_rel(k1, 1.864877345e-5, 1e-8);
    /* small argument: K0(x) = -ln(x/2) - gamma + O(x^2 ln x), K1(x) = 1/x + O(x ln x) */
    gf_ref_bessel_k(1e-4, &k0, &k1);
    gf_assert_rel(k0, -log(0.5e-4) - 0.5772156649015329, 1e-8);
    gf_assert_rel(k1, 1e4, 1e-7);
}

/* Deep-water L: the direct k-integral (Y > 0) and the contour-rotated form (X > 0) are
 * different formulas; where both converge they must agree, and dL/dY + L = -1/rho. */
static void test_reference_deep_two_methods(void **state)
{
    (void)state;
    rng_state = 11;
    double worst = 0.0, worst_id = 0.0;
    for (int i = 0; i < 20; i++) {
        double X = pow(10.0, -2.0 + 3.0 * urand()), Y = pow(10.0, -2.0 + 3.0 * urand());
        double ax, ay, bx, by;
        double a = gf_ref_deep_L(X, Y, 1, &ax, &ay), b = gf_ref_deep_L(X, Y, 2, &bx, &by);
        double e = fabs(a - b) / fabs(b), ex = fabs(ax - bx) / (fabs(bx) + fabs(by)), ey = fabs(ay - by) / (fabs(bx) + fabs(by));
        if (e > worst) worst = e;
        if (ex > worst) worst = ex;
        if (ey > worst) worst = ey;
        double rho = hypot(X, Y), id = fabs(ay + a + 1.0 / rho) / (fabs(a) + 1.0 / rho);
        if (id > worst_id) worst_id = id;
        if (!(e < 1e-10 && ex < 1e-10 && ey < 1e-10))
            fail_msg("L(%g, %g): direct %.15g (%.15g, %.15g), rotated %.15g (%.15g, %.15g)", X, Y, a, ax, ay, b, bx, by);
    }
    print_message("reference L: direct vs rotated worst %.2e; dL/dY + L + 1/rho worst %.2e\n", worst, worst_id);
    assert_true(worst_id < 1e-10);
}

/* Known closed forms: L(X, 0) = -(pi/2)(H0(X) + Y0(X)); at X = 1, H0(1) = 0.5686566270 (A&S Table 12.1),
 * Y0(1) = 0.0882569642; and on the axis L(0, Y) = -e^{-Y} Ei(Y) (PV int e^{-tY}/(t-1) dt). */
static void test_reference_deep_closed_forms(void **state)
{
    (void)state;
    double lx, ly;
    double L = gf_ref_deep_L(1.0, 0.0, 2, &lx, &ly);
    gf_assert_rel(L, -M_PI_2 * (0.5686566270 + 0.0882569642), 2e-9);
    /* Ei(1) = 1.8951178164 (A&S Table 5.1) */
    L = gf_ref_deep_L(0.0, 1.0, 1, &lx, &ly);
    gf_assert_rel(L, -exp(-1.0) * 1.8951178164, 1e-9);
    gf_assert_close(lx, 0.0, 1e-12);
}

/* Finite depth: the adaptive k-integral and John's series agree where both converge. */
static void test_reference_fd_integral_vs_john(void **state)
{
    (void)state;
    rng_state = 12;
    double worst = 0.0, worstg = 0.0;
    for (int i = 0; i < 80; i++) {
        double h = pow(10.0, 2.0 * urand()), u = urand();
        double K = u < 0.1 ? 0.0 : (u < 0.2 ? INFINITY : pow(10.0, -4.0 + 6.0 * urand()) / h);
        double R = h * (0.3 + 1.7 * urand()), z = -h * urand(), zeta = -h * urand();
        if (i % 5 == 0) z = 0.0;
        if (i % 7 == 0) zeta = -h;
        double x[3] = {R, 0.0, z}, xi[3] = {0.0, 0.0, zeta};
        double complex Ga, Gb, da[3], db[3];
        assert_int_equal(gf_ref_green(h, K, x, xi, GF_REF_INTEGRAL, &Ga, da), 0);
        assert_int_equal(gf_ref_green(h, K, x, xi, GF_REF_JOHN, &Gb, db), 0);
        /* K = inf with z = 0: G = 0 exactly, both methods leave rounding of the Rankine terms */
        double floor_g = 1e-13 * (1.0 / hypot(R, z - zeta) + 1.0 / hypot(R, z + zeta));
        double e = cabs(Ga - Gb) / cabs(Gb), eg = graddiff(da, db) / gradnorm(db);
        if (e > worst) worst = e;
        if (cabs(Ga - Gb) <= 1e-9 * cabs(Gb) + floor_g) e = 0.0; /* within the rounding floor */
        if (eg > worstg) worstg = eg;
        if (!(e < 1e-9 && eg < 1e-9))
            fail_msg("h %g K %g R %g z %g zeta %g: integral %.15g%+.15gi, John %.15g%+.15gi (grad rel %.2e)", h, K, R, z,
                     zeta, creal(Ga), cimag(Ga), creal(Gb), cimag(Gb), eg);
    }
    print_message("reference FD: integral vs John worst G %.2e grad %.2e\n", worst, worstg);
}

/* Boundary conditions and reciprocity, which neither method imposes term by term. */
static void test_reference_identities(void **state)
{
    (void)state;
    rng_state = 13;
    for (int i = 0; i < 24; i++) {
        double h = i % 3 == 0 ? INFINITY : pow(10.0, 2.0 * urand());
        double L = isinf(h) ? 5.0 : h, K = pow(10.0, -2.0 + 3.0 * urand()) / L;
        double R = L * pow(10.0, -2.0 + 2.5 * urand()), zeta = -L * urand();
        double complex G, dG[3], G2, dG2[3];
        /* free surface: dG/dz = K G at z = 0 */
        double x[3] = {R, 0.0, 0.0}, xi[3] = {0.0, 0.0, zeta};
        assert_int_equal(gf_ref_green(h, K, x, xi, GF_REF_AUTO, &G, dG), 0);
        if (!(cabs(dG[2] - K * G) <= 1e-9 * (cabs(dG[2]) + cabs(K * G))))
            fail_msg("h %g K %g R %g zeta %g: dG/dz %.15g%+.15gi, K G %.15g%+.15gi", h, K, R, zeta, creal(dG[2]),
                     cimag(dG[2]), creal(K * G), cimag(K * G));
        /* bed: dG/dz = 0 at z = -h */
        if (!isinf(h)) {
            double xb[3] = {R, 0.0, -h};
            assert_int_equal(gf_ref_green(h, K, xb, xi, GF_REF_AUTO, &G, dG), 0);
            assert_true(cabs(dG[2]) <= 1e-9 * gradnorm(dG) + 1e-12 / (h * h));
        }
        /* reciprocity G(x, xi) = G(xi, x) */
        double xa[3] = {R * 0.6, R * 0.8, -L * urand()}, xb2[3] = {0.0, 0.0, zeta};
        assert_int_equal(gf_ref_green(h, K, xa, xb2, GF_REF_AUTO, &G, dG), 0);
        assert_int_equal(gf_ref_green(h, K, xb2, xa, GF_REF_AUTO, &G2, dG2), 0);
        assert_true(cabs(G - G2) <= 1e-10 * cabs(G));
    }
    /* K = inf: phi = 0 on z = 0 */
    double x[3] = {0.7, 0.0, 0.0}, xi[3] = {0.0, 0.0, -0.4};
    double complex G, dG[3];
    assert_int_equal(gf_ref_green(1.0, INFINITY, x, xi, GF_REF_INTEGRAL, &G, dG), 0);
    assert_true(cabs(G) < 1e-12);
    assert_int_equal(gf_ref_green(1.0, INFINITY, x, xi, GF_REF_JOHN, &G, dG), 0);
    assert_true(cabs(G) < 1e-12);
}

/* Read columns R/H, Re/Im Newman, Re/Im FinGreen3D of a GRN file; returns rows. */
static int read_grn(const char *name, double rows[][5], int max)
{
    char rel[256];
    snprintf(rel, sizeof rel, "tests/reference/fingreen3d_green_function_finite_depth/%s", name);
    FILE *f = fopen(gf_test_path(rel), "r");
    if (!f) fail_msg("cannot open %s", rel);
    char line[512];
    int n = 0;
    if (!fgets(line, sizeof line, f)) fail_msg("%s is empty", rel);
    while (n < max && fgets(line, sizeof line, f)) {
        double e;
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf", &rows[n][0], &rows[n][1], &rows[n][2], &rows[n][3], &rows[n][4], &e) == 6)
            n++;
    }
    fclose(f);
    return n;
}

static void check_fingreen(const char *test, double K, double *worst_fg, double *worst_nm, double *worstg_fg,
                           double *worstg_nm)
{
    static double g1[100][5], g2[100][5], g3[100][5];
    char n1[64], n2[64], n3[64];
    snprintf(n1, sizeof n1, "%s_GRN1.txt", test);
    snprintf(n2, sizeof n2, "%s_GRN2.txt", test);
    snprintf(n3, sizeof n3, "%s_GRN3.txt", test);
    int n = read_grn(n1, g1, 100);
    assert_int_equal(n, 75);
    assert_int_equal(read_grn(n2, g2, 100), 75);
    assert_int_equal(read_grn(n3, g3, 100), 75);
    for (int i = 0; i < n; i++) {
        double x[3] = {g1[i][0], 0.0, 0.0}, xi[3] = {0.0, 0.0, 0.0};
        double complex G, dG[3];
        assert_int_equal(gf_ref_green(1.0, K, x, xi, GF_REF_AUTO, &G, dG), 0);
        G = conj(G); /* their exp(-i w t) */
        double complex GR = conj(dG[0]), Gz = conj(dG[2]);
        for (int which = 0; which < 2; which++) {
            int c = which == 0 ? 3 : 1; /* FinGreen3D columns 3-4, Newman 1-2 */
            double complex T = g1[i][c] + I * g1[i][c + 1], TR = g2[i][c] + I * g2[i][c + 1], Tz = g3[i][c] + I * g3[i][c + 1];
            double e = cabs(G - T) / cabs(T);
            double eg = sqrt(pow(cabs(GR - TR), 2) + pow(cabs(Gz - Tz), 2)) / sqrt(pow(cabs(TR), 2) + pow(cabs(Tz), 2));
            double *w = which == 0 ? worst_fg : worst_nm, *wg = which == 0 ? worstg_fg : worstg_nm;
            if (e > *w) *w = e;
            if (eg > *wg) *wg = eg;
        }
    }
}

static void test_reference_fingreen3d_tables(void **state)
{
    (void)state;
    double a = 0, b = 0, c = 0, d = 0;
    check_fingreen("Test01", 5.0, &a, &b, &c, &d);
    print_message("reference vs FinGreen3D Test01 (K h = 5): G %.2e grad %.2e; vs Newman 1985: G %.2e grad %.2e\n", a, c, b, d);
    assert_true(a < 1e-6 && c < 1e-5 && b < 1e-5 && d < 1e-5);
    a = b = c = d = 0;
    check_fingreen("Test02", 0.001, &a, &b, &c, &d);
    print_message("reference vs FinGreen3D Test02 (K h = 0.001): G %.2e grad %.2e; vs Newman 1985: G %.2e grad %.2e\n", a, c, b,
                  d);
    assert_true(a < 1e-6 && c < 1e-5 && b < 1e-5 && d < 1e-5);
}

static int timed_setup(void **state)
{
    *state = (void *)(intptr_t)clock();
    return 0;
}

static int timed_teardown(void **state)
{
    print_message("  (%.2f s)\n", (double)(clock() - (clock_t)(intptr_t)*state) / CLOCKS_PER_SEC);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_reference_bessel_k, timed_setup, timed_teardown),
        cmocka_unit_test_setup_teardown(test_reference_deep_two_methods, timed_setup, timed_teardown),
        cmocka_unit_test_setup_teardown(test_reference_deep_closed_forms, timed_setup, timed_teardown),
        cmocka_unit_test_setup_teardown(test_reference_fd_integral_vs_john, timed_setup, timed_teardown),
        cmocka_unit_test_setup_teardown(test_reference_identities, timed_setup, timed_teardown),
        cmocka_unit_test_setup_teardown(test_reference_fingreen3d_tables, timed_setup, timed_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
