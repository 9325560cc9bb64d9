/* Validation: floating hemisphere in deep water, heave, against Hulme (1982)
 * (tests/reference/hulme1982_hemisphere_heave: A = A33/(rho V), B = B33/(rho V w),
 * V = 2/3 pi a^3, over ka = 0.1 .. 5, which includes the irregular frequencies of the
 * unextended equation), plus the consistency relations that need no reference:
 * excitation by diffraction = by the Haskind relation, and damping = radiated energy flux
 * from the excitation (axisymmetric body: B33 = k w |X3|^2 / (2 rho g^2) in deep water,
 * Newman 1977 eq. 6.171 with |X| independent of the heading). Uses the library's Green
 * function and panel integrals. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/bem/bem.h"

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
    /* 748 panels on the whole body (size 0.15 a, polar rows graded to a quarter of the tallest
     * at the waterline: 44 x 17), a quarter stored */
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = lid};
    assert_int_equal(gf_mesh_hemisphere_graded(a, 0.15, 0.25, &po, &m, &err), GF_OK);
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
    assert_int_equal(r->npanel_wetted, 748); /* target: at most 2000 on the whole body */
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
            /* 0.5 % and 1.5 % on this mesh (measured worst 0.15 % and 0.69 %, at ka = 3; the
             * uniform 484-panel mesh had 1.01 % and 1.5 %) */
            gf_assert_close(cabs(xh - xd), 0, 0.005 * cabs(xd));
            gf_assert_rel(r->hydro->damping[gf_hydro_ij(f, 2, 2)], bflux, 0.015);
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
    /* A33 within 0.6 %, B33 within 1 % on this 748-panel graded mesh (measured: worst A33
     * -0.39 % at ka = 0.1, B33 -0.60 % at ka = 0.1, -0.16 % at ka = 3; the uniform 484-panel mesh
     * of the same size had B33 +3.2 % at ka = 3, its error growing with ka as the potential
     * concentrates at the waterline; the whole table on 1664 panels: see the bench) */
    run_hemisphere(1, 0.006, 0.01, 1);
}

/* The same without the lid must fail near the irregular frequency: shows the test can fail
 * and that the extended equation is what makes it pass. */
static void test_no_lid_is_spoiled(void **state)
{
    (void)state;
    run_hemisphere(0, 0.006, 0.01, 0);
}

static gf_bem_result *solve_small(const gf_mesh *m, double depth, int cache, int lid)
{
    gf_bem_options o;
    gf_bem_options_init(&o);
    double w[2] = {1.5, 3.0}, heading = 30;
    o.depth = depth;
    o.nfreq = 2;
    o.omega = w;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 1;
    o.lid = lid;
    o.rankine_cache = cache;
    o.threads = 2;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err))
        fail_msg("%s", err.message);
    return r;
}

/* The Rankine integrals computed once per mesh and reused (the default) against the same
 * problem recomputing them at every frequency: the same numbers up to round-off, in finite
 * depth (1/r + 1/r2 and 1/r1 groups) and deep water, with the lid and the limits (whose
 * free-surface image changes sign), on a half and on a whole mesh. */
static void test_rankine_cache(void **state)
{
    (void)state;
    const double depths[2] = {3.0, INFINITY};
    const int syms[2] = {GF_SYM_Y, GF_SYM_NONE};
    for (int id = 0; id < 2; id++)
        for (int is = 0; is < 2; is++) {
            gf_error err = {0};
            gf_mesh *m = NULL;
            gf_primitive_options po = {.symmetry = syms[is], .lid = 1};
            assert_int_equal(gf_mesh_hemisphere(1.0, 0.45, &po, &m, &err), GF_OK);
            gf_bem_result *a = solve_small(m, depths[id], 0, GF_BEM_LID_MESH);
            gf_bem_result *b = solve_small(m, depths[id], -1, GF_BEM_LID_MESH);
            assert_int_equal(a->rankine_cached, 1);
            assert_int_equal(b->rankine_cached, 0);
            double dA = gf_max_rel_diff(a->hydro->added_mass, b->hydro->added_mass, 72);
            double dB = gf_max_rel_diff(a->hydro->damping, b->hydro->damping, 72);
            double d0 = gf_max_rel_diff(a->hydro->added_mass_zero, b->hydro->added_mass_zero, 36);
            double di = gf_max_rel_diff(a->hydro->added_mass_inf, b->hydro->added_mass_inf, 36);
            double dX = 0, sX = 0;
            for (int k = 0; k < 12; k++) {
                dX = fmax(dX, cabs(a->hydro->excitation[k] - b->hydro->excitation[k]));
                sX = fmax(sX, cabs(b->hydro->excitation[k]));
            }
            print_message("h %g, %s: cached vs recomputed dA %.1e dB %.1e dA0 %.1e dAinf %.1e dX %.1e (%d unknowns)\n",
                          depths[id], gf_symmetry_name(syms[is]), dA, dB, d0, di, dX / sX, a->nunknown);
            assert_true(dA < 1e-10 && dB < 1e-10 && d0 < 1e-10 && di < 1e-10 && dX / sX < 1e-10);
            gf_bem_result_free(&a);
            gf_bem_result_free(&b);
            gf_mesh_free(&m);
        }
}

/* The automatic lid of a slender waterplane on a coarse mesh keeps its inner half: a ship-like
 * box 32 x 9 m at 2 m panels (waterline edges about 2 m, so the 2.5-edge rule alone would drop
 * every panel within 5 m of the waterline, i.e. all of a lid 4.5 m deep). */
static void test_lid_slender(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 0};
    assert_int_equal(gf_mesh_box(32, 9, 3.8, 2.0, &po, &m, &err), GF_OK);
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.nfreq = 0;
    o.limits = 1;
    o.lid = GF_BEM_LID_AUTO;
    gf_bem_result *r = NULL;
    assert_int_equal(gf_bem_solve(m, &o, &r, &err), GF_OK);
    print_message("slender box: %d lid panels kept, %d left out, gap %.2f m, irregular frequencies above %.1f rad/s\n",
                  r->nlid, r->nlid_dropped, r->lid_gap, r->omega_irregular);
    /* the gap is at most half the lid's depth (4.5 m less half a lid cell), so the lid cells
     * of the inner half are kept: here the middle strip of cells 3.8 m wide, about 39 % of the
     * 288 m^2 waterplane (the 2.5-edge rule alone: none); asserted: at least 30 % */
    assert_true(r->lid_gap <= 0.5 * 4.5 + 1e-9);
    double area = 0;
    for (int p = 0; p < r->mesh->npanel; p++)
        if (r->mesh->part[p] == GF_PART_LID)
            area += r->mesh->area[p];
    print_message("  kept lid area %.1f m^2 of 288\n", area);
    assert_true(area >= 0.3 * 288);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hulme_with_lid),
        cmocka_unit_test(test_no_lid_is_spoiled),
        cmocka_unit_test(test_rankine_cache),
        cmocka_unit_test(test_lid_slender),
    };
    return cmocka_run_group_tests_name("bem_hemisphere", tests, NULL, NULL);
}
