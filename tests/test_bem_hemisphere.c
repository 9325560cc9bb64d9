/* Validation: floating hemisphere in deep water, heave, against Hulme (1982)
 * (tests/reference/hulme1982_hemisphere_heave: A = A33/(rho V), B = B33/(rho V w),
 * V = 2/3 pi a^3, over ka = 0.1 .. 5, which includes the irregular frequencies of the
 * unextended equation), plus the consistency relations that need no reference:
 * excitation by diffraction = by the Haskind relation, and damping = radiated energy flux
 * from the excitation (axisymmetric body: B33 = k w |X3|^2 / (2 rho g^2) in deep water,
 * Newman 1977 eq. 6.171 with |X| independent of the heading). Uses the library's Green
 * function and panel integrals; skipped in a build without them. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/bem.h"

typedef struct hulme_row {
    double ka, a, b;
} hulme_row;

static int read_hulme(hulme_row *rows, int max)
{
    FILE *f = fopen(gf_test_path("tests/reference/hulme1982_hemisphere_heave/HulmeResult.dat"), "r");
    assert_non_null(f);
    char line[256];
    int n = 0;
    while (fgets(line, sizeof line, f) && n < max)
        if (line[0] != '#' && sscanf(line, "%lf %lf %lf", &rows[n].ka, &rows[n].a, &rows[n].b) == 3)
            n++;
    fclose(f);
    return n;
}

/* ka values checked here (the whole table 0.1 .. 5 runs in tests/bench_bem.c): low, the
 * damping peak, and 2 .. 3 where the first irregular frequency of the unextended equation lies */
static const double test_ka[] = {0.1, 0.5, 1.0, 2.0, 2.5, 3.0};

static void run_hemisphere(int lid, double tol_a, double tol_b, int expect_pass)
{
    if (!gf_bem_default_kernel())
        skip();
    hulme_row rows[64];
    int n = read_hulme(rows, 64);
    double a = 1.0, g = 9.81, rho = 1025, V = 2.0 / 3.0 * M_PI * a * a * a;
    double omega[64], ka[64], A[64], B[64];
    int nf = 0;
    for (int k = 0; k < n; k++)
        for (size_t q = 0; q < sizeof test_ka / sizeof *test_ka; q++)
            if (fabs(rows[k].ka - test_ka[q]) < 1e-9) {
            ka[nf] = rows[k].ka;
            A[nf] = rows[k].a;
            B[nf] = rows[k].b;
            omega[nf] = sqrt(rows[k].ka / a * g);
            nf++;
        }
    assert_int_equal(nf, (int)(sizeof test_ka / sizeof *test_ka));
    gf_error err = {0};
    gf_mesh *m = NULL;
    /* 484 panels on the whole body (size 0.15 a), a quarter stored */
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = lid};
    assert_int_equal(gf_mesh_hemisphere(a, 0.15, &po, &m, &err), GF_OK);
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.rho = rho;
    o.g = g;
    o.nfreq = nf;
    o.omega = omega;
    double heading = 0;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.lid = lid ? GF_BEM_LID_MESH : GF_BEM_LID_NONE;
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("%s", err.message);
    assert_true(r->npanel_wetted <= 2000);
    double worst_a = 0, worst_b = 0, worst_ka = 0;
    for (int f = 0; f < nf; f++) {
        double a33 = r->hydro->added_mass[gf_hydro_ij(f, 2, 2)] / (rho * V);
        double b33 = r->hydro->damping[gf_hydro_ij(f, 2, 2)] / (rho * V * omega[f]);
        double ea = fabs(a33 - A[f]) / A[f], eb = fabs(b33 - B[f]) / B[f];
        print_message("ka %4.2f  A33 %.4f (Hulme %.4f, %+.2f%%)  B33 %.4f (Hulme %.4f, %+.2f%%)\n", ka[f], a33, A[f],
                      100 * (a33 / A[f] - 1), b33, B[f], 100 * (b33 / B[f] - 1));
        if (ea > worst_a) {
            worst_a = ea;
            worst_ka = ka[f];
        }
        worst_b = fmax(worst_b, eb);
        if (lid) {
            /* Haskind vs diffraction, and damping vs energy flux (independent of Hulme) */
            double complex xd = r->hydro->excitation[gf_hydro_fhm(r->hydro, f, 0, 2)];
            double complex xh = r->haskind[gf_hydro_fhm(r->hydro, f, 0, 2)];
            double k = omega[f] * omega[f] / g;
            double bflux = k * omega[f] * cabs(xd) * cabs(xd) / (2 * rho * g * g);
            print_message("          |X3 Haskind - X3 diffraction| / |X3| = %.3f%%, B33 / energy flux - 1 = %+.3f%%\n",
                          100 * cabs(xh - xd) / cabs(xd), 100 * (r->hydro->damping[gf_hydro_ij(f, 2, 2)] / bflux - 1));
            /* 1.5 % and 2 % on this coarse mesh (0.5 % and 1.5 % at ka <= 2) */
            gf_assert_close(cabs(xh - xd), 0, 0.015 * cabs(xd));
            gf_assert_rel(r->hydro->damping[gf_hydro_ij(f, 2, 2)], bflux, 0.02);
        }
    }
    print_message("worst relative error A33 %.2f%% (at ka = %.2f), B33 %.2f%% (lid %d)\n", 100 * worst_a, worst_ka,
                  100 * worst_b, lid);
    if (expect_pass) {
        if (!(worst_a <= tol_a && worst_b <= tol_b))
            fail_msg("hemisphere heave: worst errors A33 %.2f%%, B33 %.2f%% (allowed %.2f%%, %.2f%%)", 100 * worst_a,
                     100 * worst_b, 100 * tol_a, 100 * tol_b);
    } else if (!(worst_a > tol_a)) {
        fail_msg("without the lid the irregular frequency should spoil A33 (worst %.2f%%)", 100 * worst_a);
    }
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

static void test_hulme_with_lid(void **state)
{
    (void)state;
    /* A33 within 1 %, B33 within 3.5 % on this 484-panel mesh (B33 is small at ka = 3 and its
     * error grows with ka: +0.1 % at ka = 1, +3.1 % at ka = 3; 1024 panels: see the bench) */
    run_hemisphere(1, 0.01, 0.035, 1);
}

/* The same without the lid must fail near the irregular frequency: shows the test can fail
 * and that the extended equation is what makes it pass. */
static void test_no_lid_is_spoiled(void **state)
{
    (void)state;
    run_hemisphere(0, 0.01, 0.035, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hulme_with_lid),
        cmocka_unit_test(test_no_lid_is_spoiled),
    };
    return cmocka_run_group_tests_name("bem_hemisphere", tests, NULL, NULL);
}
