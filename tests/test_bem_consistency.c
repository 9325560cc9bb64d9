/* Consistency of the BEM without a reference solution (solver/bem/bem_checks.h):
 *   - A and B symmetric, B positive semi-definite;
 *   - excitation by diffraction (Froude-Krylov + scattering) = excitation by the Haskind
 *     relation from the radiation potentials, within 1 %;
 *   - damping = radiated energy flux from the diffraction excitation over the whole circle
 *     of headings (B_ij = k / (8 pi rho g C_g) int X_i conj X_j dbeta), within 1 %, and from
 *     the Haskind (far-field, Kochin) excitation of the radiation potentials alone.
 * Bodies: a hemisphere in finite depth (axisymmetric, kh about 1 where the finite-depth C_g
 * differs from deep water by 20 %), a box (the excitation varies with the heading, so the
 * heading integral is tested) and a truncated cylinder in shallow water. The relations are
 * exact for the continuous problem; what the tests measure is the discretisation error of
 * the constant-panel BEM, so each can fail (the last test shows that the deep-water C_g in
 * finite depth fails the energy check). Uses the library's Green function. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/bem/bem.h"
#include "solver/bem/bem_checks.h"
#include "solver/td/waves.h"

#define NHEAD 24 /* diffraction headings every 15 deg over the circle */

static gf_bem_result *solve(const gf_mesh *m, double depth, int nf, const double *omega, int nh, const double *heading)
{
    gf_error err = {0};
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.depth = depth;
    o.nfreq = nf;
    o.omega = omega;
    o.nheading = nh;
    o.heading = heading;
    o.limits = 0;
    o.keep_solution = 1;
    o.lid = GF_BEM_LID_MESH;
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("%s", err.message);
    return r;
}

static void circle(double *hd, int n)
{
    for (int b = 0; b < n; b++)
        hd[b] = b * 360.0 / n;
}

static const char *mode_name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

/* Print and check every relation at every frequency. The relative errors are asserted on
 * the modes whose excitation (Haskind) or damping B_jj (energy) is at least 5 % of the
 * largest of their kind (forces or moments): a small B_jj is a difference of larger
 * contributions and its relative discretisation error is larger (box pitch at w = 4:
 * B55 = 2 % of B66, its energy error 9.5 / 3.4 / 2.7 % at 320 / 924 / 1280 panels). */
static void check_all(const char *body, const gf_bem_result *r, double tol_sym, double tol_x, double tol_e,
                      double tol_ff)
{
    gf_error err = {0};
    for (int f = 0; f < r->hydro->nfreq; f++) {
        gf_bem_consistency c;
        if (gf_bem_consistency_at(r, f, 72, &c, &err) != GF_OK)
            fail_msg("%s", err.message);
        print_message("%s w %.3f k %.4f Cg %.4f  sym A %.1e B %.1e  eig_min(B) %+.1e\n", body, c.omega, c.wavenumber,
                      c.group_velocity, c.symmetry_added_mass, c.symmetry_damping, c.damping_eig_min);
        for (int i = 0; i < 6; i++)
            print_message("  %-5s |X| %9.4g  Haskind %.3f%%   B %9.4g  energy %+.3f%%  far field %+.3f%%\n",
                          mode_name[i], c.excitation_scale[i], 100 * c.haskind_error[i], c.damping_diag[i],
                          100 * c.energy_error[i], 100 * c.farfield_error[i]);
        assert_true(c.symmetry_added_mass <= tol_sym);
        assert_true(c.symmetry_damping <= tol_sym);
        assert_true(c.damping_eig_min >= -1e-5);
        assert_true(c.energy_done);
        assert_int_equal(c.nheading_farfield, 72);
        double wh, we, wf;
        gf_bem_consistency_worst(&c, 0.05, &wh, &we, &wf);
        print_message("  worst: Haskind %.3f%%, energy %.3f%%, far field %.3f%%\n", 100 * wh, 100 * we, 100 * wf);
        assert_true(wh <= tol_x);
        assert_true(we <= tol_e);
        assert_true(wf <= tol_ff);
    }
}

/* The Haskind excitation of bem_checks.c and the one the BEM computes in its own loop are
 * the same sum; they must agree to rounding (this checks the conventions of the two codes,
 * the comparisons with diffraction check the physics). */
static void same_as_bem_haskind(const gf_bem_result *r)
{
    gf_error err = {0};
    const gf_hydro *h = r->hydro;
    double complex *X = malloc(sizeof *X * 6 * (size_t)h->nheading);
    for (int f = 0; f < h->nfreq; f++) {
        assert_int_equal(gf_bem_haskind_excitation(r, f, h->nheading, h->heading, X, &err), GF_OK);
        for (int b = 0; b < h->nheading; b++)
            for (int i = 0; i < 6; i++) {
                double complex y = r->haskind[gf_hydro_fhm(h, f, b, i)];
                gf_assert_close(cabs(X[b * 6 + i] - y), 0, 1e-9 * (cabs(y) + 1));
            }
    }
    free(X);
}

/* Hemisphere a = 1 m in h = 1.5 m, kh = 0.6 .. 1.8 (C_g / C_g,deep = 1.5 .. 1.1) */
static void test_hemisphere_finite_depth(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.15, &po, &m, &err), GF_OK);
    double omega[] = {2.0, 3.0}, hd[NHEAD];
    circle(hd, NHEAD);
    gf_bem_result *r = solve(m, 1.5, 2, omega, NHEAD, hd);
    same_as_bem_haskind(r);
    /* measured: Haskind <= 0.06 %, energy and far field <= 0.25 % (yaw: no excitation) */
    check_all("hemisphere h=1.5", r, 1e-3, 0.01, 0.01, 0.01);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

/* Box 2 x 1 x 0.5 m in h = 2 m, 1280 panels: the excitation varies with the heading. Sharp
 * edges converge slowly (O(h)); measured at 320 / 924 / 1280 panels: max |A_ij - A_ji| / max|A|
 * 2.0e-3 / 9.5e-4 / 7.6e-4; worst Haskind 0.76 / 0.37 / 0.30 %; energy from diffraction
 * (modes >= 5 %) 1.9 / 0.84 / 0.62 %; far field 2.8 / 1.2 / 0.94 % (roll and pitch). */
static void test_box_finite_depth(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    assert_int_equal(gf_mesh_box(2.0, 1.0, 0.5, 0.0625, &po, &m, &err), GF_OK);
    double omega[] = {2.5, 4.0}, hd[NHEAD];
    circle(hd, NHEAD);
    gf_bem_result *r = solve(m, 2.0, 2, omega, NHEAD, hd);
    check_all("box h=2", r, 1e-3, 0.01, 0.01, 0.015);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

/* Deep-water group velocity in finite depth must fail the energy check: the test can fail */
static void test_deep_group_velocity_fails(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.25, &po, &m, &err), GF_OK);
    double omega[] = {2.0}, hd[NHEAD];
    circle(hd, NHEAD);
    gf_bem_result *r = solve(m, 1.5, 1, omega, NHEAD, hd);
    const gf_hydro *h = r->hydro;
    double Bd[36], Bf[36];
    const double complex *X = h->excitation;
    /* right: finite depth; wrong: the same excitation with the deep-water dispersion and C_g */
    assert_int_equal(gf_bem_energy_damping(omega[0], 1.5, h->rho, h->g, NHEAD, hd, X, Bf, &err), GF_OK);
    assert_int_equal(gf_bem_energy_damping(omega[0], INFINITY, h->rho, h->g, NHEAD, hd, X, Bd, &err), GF_OK);
    double B33 = h->damping[gf_hydro_ij(0, 2, 2)];
    print_message("B33 %.5g  energy, finite depth %.5g (%+.2f%%)  deep-water C_g %.5g (%+.2f%%)\n", B33, Bf[14],
                  100 * (Bf[14] / B33 - 1), Bd[14], 100 * (Bd[14] / B33 - 1));
    assert_true(fabs(Bf[14] / B33 - 1) < 0.02);
    assert_true(fabs(Bd[14] / B33 - 1) > 0.1);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

/* Group velocity: the deep and shallow limits and dw/dk by central differences */
static void test_group_velocity(void **state)
{
    (void)state;
    double g = 9.81, h = 10;
    for (double w = 0.2; w < 4; w += 0.37) {
        double k = gf_wavenumber(w, h, g), dk = 1e-6 * k;
        double wp = sqrt(g * (k + dk) * tanh((k + dk) * h)), wm = sqrt(g * (k - dk) * tanh((k - dk) * h));
        gf_assert_rel(gf_group_velocity(w, k, h, g), (wp - wm) / (2 * dk), 1e-7);
    }
    gf_assert_rel(gf_group_velocity(2.0, 4.0 / g, INFINITY, g), g / 4.0, 1e-14);
    double k = gf_wavenumber(0.01, h, g);
    gf_assert_rel(gf_group_velocity(0.01, k, h, g), sqrt(g * h), 1e-4);
}

/* Energy relation on a synthetic excitation: X_3 = c (constant), X_1 = c cos beta. Then
 * int |X_3|^2 = 2 pi c^2, int |X_1|^2 = pi c^2, int X_1 X_3* = 0 (exact for the trapezoid). */
static void test_energy_formula(void **state)
{
    (void)state;
    gf_error err = {0};
    double hd[16], B[36], w = 1.3, rho = 1000, g = 9.8, h = 7;
    double complex X[16 * 6] = {0};
    circle(hd, 16);
    for (int b = 0; b < 16; b++) {
        X[b * 6 + 2] = 3.0 - 4.0 * I;
        X[b * 6 + 0] = (3.0 - 4.0 * I) * cos(hd[b] * M_PI / 180);
    }
    assert_int_equal(gf_bem_energy_damping(w, h, rho, g, 16, hd, X, B, &err), GF_OK);
    double k = gf_wavenumber(w, h, g), cg = gf_group_velocity(w, k, h, g);
    gf_assert_rel(B[14], k / (8 * M_PI * rho * g * cg) * 2 * M_PI * 25, 1e-12);
    gf_assert_rel(B[0], k / (8 * M_PI * rho * g * cg) * M_PI * 25, 1e-12);
    gf_assert_close(B[2], 0, 1e-12 * B[0]);
    /* headings not covering the circle are refused */
    hd[3] += 1;
    assert_int_equal(gf_bem_energy_damping(w, h, rho, g, 16, hd, X, B, &err), GF_EINVAL);
    /* Jacobi eigenvalues of a known symmetric matrix: diag(1..6) rotated */
    double M[36] = {0};
    for (int i = 0; i < 6; i++)
        M[i * 6 + i] = i + 1;
    double c = cos(0.3), s = sin(0.3), R[36] = {0}, T[36] = {0}, Q[36] = {0};
    for (int i = 0; i < 6; i++)
        R[i * 6 + i] = 1;
    R[0] = c, R[5] = -s, R[30] = s, R[35] = c; /* rotation in the (0, 5) plane */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            for (int q = 0; q < 6; q++)
                T[i * 6 + j] += R[i * 6 + q] * M[q * 6 + j];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            for (int q = 0; q < 6; q++)
                Q[i * 6 + j] += T[i * 6 + q] * R[j * 6 + q];
    double lo, hi;
    gf_sym6_eig_range(Q, &lo, &hi);
    gf_assert_close(lo, 1, 1e-12);
    gf_assert_close(hi, 6, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_group_velocity),
        cmocka_unit_test(test_energy_formula),
        cmocka_unit_test(test_deep_group_velocity_fails),
        cmocka_unit_test(test_hemisphere_finite_depth),
        cmocka_unit_test(test_box_finite_depth),
    };
    return cmocka_run_group_tests_name("bem_consistency", tests, NULL, NULL);
}
