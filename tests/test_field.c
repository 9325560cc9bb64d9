/* Wave fields from the stored panel solution (solver/bem/field.h), floating hemisphere of radius
 * a = 1 m, deep water and depth 3 a:
 *   energy: the radiated wave of forced heave carries through a circle of radius R the power
 *     the body loses to damping, (1/2) rho g C_g R int |eta_3|^2 dtheta = (1/2) B33 (per unit
 *     velocity amplitude; Newman 1977, 6.17), with B33 from the BEM's pressure integral;
 *   far field: |eta| sqrt(R) constant and the phase advancing by -k dR (outgoing waves of
 *     exp(+i w t)); the scattered potential tends to the Kochin far field of the same panels;
 *   incident wave: elevation e^{-i k x cos beta} with unit amplitude;
 *   classes: inside the hull, under it, in the water; points above z = 0 or below the bed
 *     refused; a solution without potentials refused;
 *   the same numbers with 1 and 2 threads. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/base/dispersion.h"
#include "solver/bem/bem.h"
#include "solver/bem/field.h"

typedef struct solved {
    gf_bem_result *r;
    gf_field *field;
    double omega, k, depth;
} solved;

/* Hemisphere (748 wetted panels, lid from the mesh) at ka = 1, heading 0, solved with the
 * per-panel potentials kept. */
static void solve_hemisphere(double depth, int threads, solved *s)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    assert_int_equal(gf_mesh_hemisphere_graded(1.0, 0.15, 0.25, &po, &m, &err), GF_OK);
    gf_bem_options o;
    gf_bem_options_init(&o);
    s->depth = depth;
    s->k = 1.0;
    s->omega = sqrt(9.81 * s->k * (isinf(depth) ? 1 : tanh(s->k * depth)));
    o.depth = depth;
    o.nfreq = 1;
    o.omega = &s->omega;
    double heading = 0;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.lid = GF_BEM_LID_MESH;
    o.keep_solution = 1;
    o.threads = threads;
    if (gf_bem_solve(m, &o, &s->r, &err) != GF_OK)
        fail_msg("%s", err.message);
    gf_mesh_free(&m);
    gf_field_input in = {.mesh = s->r->mesh,
                         .hydro = s->r->hydro,
                         .radiation_potential = s->r->radiation_potential,
                         .diffraction_potential = s->r->diffraction_potential};
    gf_field_options fo;
    gf_field_options_init(&fo);
    fo.threads = threads;
    if (gf_field_alloc(&in, &fo, &s->field, &err) != GF_OK)
        fail_msg("%s", err.message);
}

static void solved_free(solved *s)
{
    gf_field_free(&s->field);
    gf_bem_result_free(&s->r);
}

/* Points on the circle of radius R at z, n of them. */
static double (*circle(double R, double z, int n))[3]
{
    double(*x)[3] = malloc((size_t)n * sizeof *x);
    for (int i = 0; i < n; i++) {
        double t = 2 * M_PI * i / n;
        x[i][0] = R * cos(t);
        x[i][1] = R * sin(t);
        x[i][2] = z;
    }
    return x;
}

/* Radiated elevation of the six modes and scattered elevation at n points at z = 0. */
static void elevations(const solved *s, long n, const double (*x)[3], double complex *rad, double complex *dif)
{
    gf_error err = {0};
    unsigned char *cls = malloc((size_t)n);
    assert_int_equal(gf_field_classify(s->field, n, x, cls, &err), GF_OK);
    gf_field_values v = {.radiation_elevation = rad, .diffraction_elevation = dif};
    if (gf_field_frequency(s->field, 0, n, x, cls, &v, &err) != GF_OK)
        fail_msg("%s", err.message);
    free(cls);
}

static void check_energy(double depth)
{
    solved s;
    solve_hemisphere(depth, 0, &s);
    const gf_hydro *h = s.r->hydro;
    double B33 = h->damping[gf_hydro_ij(0, 2, 2)];
    double cg = gf_group_velocity(s.omega, s.k, depth, h->g);
    int n = 64;
    double complex *rad = malloc(6 * (size_t)n * sizeof *rad), *dif = malloc((size_t)n * sizeof *dif);
    for (double R = 10; R <= 20; R += 10) {
        double(*x)[3] = circle(R, 0, n);
        elevations(&s, n, (const double(*)[3])x, rad, dif);
        double sum = 0;
        for (int i = 0; i < n; i++)
            sum += creal(rad[2 * n + i] * conj(rad[2 * n + i]));
        double flux = 0.5 * h->rho * h->g * cg * R * sum * 2 * M_PI / n;
        printf("depth %g, R %g: radiated flux %.6g W per (m/s)^2, B33 / 2 = %.6g (%+.3f %%)\n", depth, R, flux,
               0.5 * B33, 100 * (flux / (0.5 * B33) - 1));
        gf_assert_rel(flux, 0.5 * B33, 0.01);
        free(x);
    }
    free(rad);
    free(dif);
    solved_free(&s);
}

static void test_energy_deep(void **state)
{
    (void)state;
    check_energy(INFINITY);
}

static void test_energy_finite(void **state)
{
    (void)state;
    check_energy(3.0);
}

/* |eta| sqrt(R) and the phase along a ray; the scattered wave against the Kochin far field. */
static void test_far_field(void **state)
{
    (void)state;
    solved s;
    solve_hemisphere(INFINITY, 0, &s);
    const double R[3] = {10, 20, 40}, theta = 0.3;
    double x[3][3];
    for (int i = 0; i < 3; i++) {
        x[i][0] = R[i] * cos(theta);
        x[i][1] = R[i] * sin(theta);
        x[i][2] = 0;
    }
    double complex rad[6 * 3], dif[3];
    elevations(&s, 3, (const double(*)[3])x, rad, dif);
    /* the radiated potential outside the body's circle is a sum of outgoing cylindrical waves
     * H_m^(2)(k R) e^{i m theta}; a heaving hemisphere radiates m = 0 only, so along a ray
     * eta(R) / eta(R0) = H0(k R) / H0(k R0), whose large-R form is sqrt(R0 / R) e^{-i k (R - R0)} */
    const double complex *e3 = rad + 2 * 3;
    for (int i = 1; i < 3; i++) {
        double complex H0 = j0(s.k * R[i]) - I * y0(s.k * R[i]), H00 = j0(s.k * R[0]) - I * y0(s.k * R[0]);
        double complex q = e3[i] / e3[0], qh = H0 / H00;
        double amp = cabs(e3[i]) * sqrt(R[i]) / (cabs(e3[0]) * sqrt(R[0]));
        double dphase = carg(q * cexp(I * s.k * (R[i] - R[0])));
        printf("R %g: |eta3| sqrt(R) relative to R = 10: %.5f, phase + k dR: %+.5f rad; against H0(kR): "
               "|ratio| %.6f, phase %+.2e rad\n",
               R[i], amp, dphase, cabs(q / qh), carg(q / qh));
        gf_assert_close(amp, 1, 0.01);
        gf_assert_close(dphase, 0, 0.02);
        gf_assert_close(cabs(q / qh), 1, 1e-3);
        gf_assert_close(carg(q / qh), 0, 1e-3);
    }
    /* the velocity (central differences of the representation): for an m = 0 outgoing wave
     * phi ~ H0(k r), so u_r / phi = -k H1(k r) / H0(k r) and u_theta = 0 */
    gf_error err = {0};
    {
        unsigned char cls[3];
        double complex pr[6 * 3], vel[6 * 3 * 3];
        assert_int_equal(gf_field_classify(s.field, 3, (const double(*)[3])x, cls, &err), GF_OK);
        gf_field_values v = {.radiation_pressure = pr, .radiation_velocity = vel};
        assert_int_equal(gf_field_frequency(s.field, 0, 3, (const double(*)[3])x, cls, &v, &err), GF_OK);
        for (int i = 0; i < 3; i++) {
            double complex phi = pr[2 * 3 + i] / (-I * s.omega * 1025);
            const double complex *u = vel + (2 * 3 + i) * 3;
            double complex ur = u[0] * cos(theta) + u[1] * sin(theta), ut = -u[0] * sin(theta) + u[1] * cos(theta);
            double kr = s.k * R[i];
            double complex expect = -s.k * (j1(kr) - I * y1(kr)) / (j0(kr) - I * y0(kr));
            printf("R %g: u_r / phi = %.6f%+.6fi 1/m, -k H1 / H0 = %.6f%+.6fi; |u_theta / u_r| = %.1e\n", R[i],
                   creal(ur / phi), cimag(ur / phi), creal(expect), cimag(expect), cabs(ut / ur));
            gf_assert_close(cabs(ur / phi - expect), 0, 2e-3 * cabs(expect));
            assert_true(cabs(ut / ur) < 2e-3);
        }
    }
    /* Kochin far field of the scattered wave (heading 0, right-hand side 6) */
    double complex H[7];
    double th = theta;
    assert_int_equal(gf_field_kochin(s.field, 0, 1, &th, H, &err), GF_OK);
    double rel[3];
    for (int i = 0; i < 3; i++) {
        double complex phi = gf_field_far_potential(s.field, 0, R[i], 0, H[6]);
        double complex eta = -I * s.omega / 9.81 * phi;
        rel[i] = cabs(dif[i] - eta) / cabs(eta);
        double complex eta3 = -I * s.omega / 9.81 * gf_field_far_potential(s.field, 0, R[i], 0, H[2]);
        printf("R %g: scattered |eta - eta_Kochin| / |eta_Kochin| = %.2e, radiated (heave) %.2e\n", R[i], rel[i],
               cabs(e3[i] - eta3) / cabs(eta3));
    }
    assert_true(rel[2] < 0.02);
    assert_true(rel[2] < 0.6 * rel[0]); /* the approach as 1 / R */
    solved_free(&s);
}

/* The incident wave, the classes, the refusals and the thread count. */
static void test_points(void **state)
{
    (void)state;
    solved s1;
    solve_hemisphere(3.0, 1, &s1);
    gf_error err = {0};
    /* the same solution on two threads */
    gf_field_input in2 = {.mesh = s1.r->mesh,
                          .hydro = s1.r->hydro,
                          .radiation_potential = s1.r->radiation_potential,
                          .diffraction_potential = s1.r->diffraction_potential};
    gf_field_options fo2;
    gf_field_options_init(&fo2);
    fo2.threads = 2;
    gf_field *f2 = NULL;
    assert_int_equal(gf_field_alloc(&in2, &fo2, &f2, &err), GF_OK);
    const double x[6][3] = {{0, 0, -0.5}, {0.3, 0.2, 0}, {2, 0, 0}, {3, 1, -1}, {-4, 2, -3}, {1.0, 0, -0.2}};
    unsigned char cls[6];
    assert_int_equal(gf_field_classify(s1.field, 6, x, cls, &err), GF_OK);
    assert_int_equal(cls[0], GF_FIELD_INSIDE);
    assert_int_equal(cls[1], GF_FIELD_UNDER);
    assert_int_equal(cls[2], GF_FIELD_WATER);
    assert_int_equal(cls[3], GF_FIELD_WATER);
    assert_int_equal(cls[4], GF_FIELD_WATER);
    assert_int_equal(cls[5], GF_FIELD_WATER);
    size_t nq = 7 * 6 * 3;
    double complex *a = calloc(2 * nq * 3, sizeof *a), *b = calloc(2 * nq * 3, sizeof *b);
    double complex *ie = malloc(6 * sizeof *ie);
    gf_field_values va = {.incident_elevation = ie,
                          .diffraction_pressure = a,
                          .diffraction_velocity = a + 6,
                          .radiation_pressure = a + 24,
                          .radiation_velocity = a + 60};
    gf_field_values vb = {.diffraction_pressure = b,
                          .diffraction_velocity = b + 6,
                          .radiation_pressure = b + 24,
                          .radiation_velocity = b + 60};
    if (gf_field_frequency(s1.field, 0, 6, x, cls, &va, &err) != GF_OK)
        fail_msg("%s", err.message);
    if (gf_field_frequency(f2, 0, 6, x, cls, &vb, &err) != GF_OK)
        fail_msg("%s", err.message);
    for (int i = 0; i < 168; i++)
        assert_memory_equal(&a[i], &b[i], sizeof a[i]);
    assert_true(isnan(creal(a[0])));            /* inside */
    assert_true(isnan(creal(ie[1])));           /* under the hull */
    assert_true(isnan(creal(ie[3])));           /* below z = 0: no elevation */
    gf_assert_close(creal(ie[2]), cos(s1.k * 2), 1e-12); /* e^{-i k x} at x = 2 */
    gf_assert_close(cimag(ie[2]), -sin(s1.k * 2), 1e-12);
    /* the velocity's vertical component at z = 0 is K phi: w = (i g / w) K eta ... checked through
     * the pressure: u_z = K phi = K p / (-i w rho) */
    double K = s1.omega * s1.omega / 9.81;
    double complex pz = a[24 + 2 * 6 + 2] / (-I * s1.omega * 1025);
    double complex uz = a[60 + (2 * 6 + 2) * 3 + 2];
    gf_assert_close(cabs(uz - K * pz), 0, 1e-9 * cabs(uz));
    /* refusals */
    const double above[1][3] = {{5, 0, 0.1}}, below[1][3] = {{5, 0, -3.5}};
    assert_int_equal(gf_field_classify(s1.field, 1, above, cls, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "above the free surface"));
    gf_error_clear(&err);
    assert_int_equal(gf_field_classify(s1.field, 1, below, cls, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "below the bed"));
    gf_error_clear(&err);
    gf_field_input in = {.mesh = s1.r->mesh, .hydro = s1.r->hydro, .radiation_potential = NULL};
    gf_field *f = NULL;
    assert_int_equal(gf_field_alloc(&in, NULL, &f, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "keep_solution"));
    assert_null(f);
    free(a);
    free(b);
    free(ie);
    gf_field_free(&f2);
    solved_free(&s1);
}

/* Largest difference of the pressure (over the largest |p| of each right-hand side) and of the velocity
 * (over the largest |u|) between two fields at n points. */
static void field_difference(gf_field *a, gf_field *b, long n, const double (*x)[3], int nr, double *dp,
                             double *du)
{
    gf_error err = {0};
    unsigned char *cls = malloc((size_t)n);
    assert_int_equal(gf_field_classify(a, n, x, cls, &err), GF_OK);
    for (long i = 0; i < n; i++)
        assert_int_equal(cls[i], GF_FIELD_WATER);
    size_t nv = (size_t)nr * (size_t)n;
    double complex *p[2], *u[2];
    gf_field *f[2] = {a, b};
    for (int j = 0; j < 2; j++) {
        p[j] = malloc(nv * sizeof *p[j]);
        u[j] = malloc(3 * nv * sizeof *u[j]);
        gf_field_values v = {.radiation_pressure = p[j],
                             .radiation_velocity = u[j],
                             .diffraction_pressure = p[j] + 6 * (size_t)n,
                             .diffraction_velocity = u[j] + 18 * (size_t)n};
        if (gf_field_frequency(f[j], 0, n, x, cls, &v, &err) != GF_OK)
            fail_msg("%s", err.message);
    }
    *dp = *du = 0;
    for (int r = 0; r < nr; r++) {
        double sp = 0, su = 0, ep = 0, eu = 0;
        for (long i = 0; i < n; i++) {
            size_t k = (size_t)r * n + i;
            sp = fmax(sp, cabs(p[1][k]));
            ep = fmax(ep, cabs(p[0][k] - p[1][k]));
            for (int c = 0; c < 3; c++) {
                su = fmax(su, cabs(u[1][3 * k + c]));
                eu = fmax(eu, cabs(u[0][3 * k + c] - u[1][3 * k + c]));
            }
        }
        if (sp > 0)
            *dp = fmax(*dp, ep / sp);
        if (su > 0)
            *du = fmax(*du, eu / su);
    }
    for (int j = 0; j < 2; j++) {
        free(p[j]);
        free(u[j]);
    }
    free(cls);
}

/* The multipole expansion of the far points (solver/bem/field_expansion.h) against the panel-by-panel
 * representation at points near the hull (inside the expansion radius 1.25 R_b: the panel sum) and
 * beyond it, at z = 0, mid-depth and near the bed, finite depth 3 a: pressure to
 * 1e-5 of its largest value (the direct path's own quadrature: 1e-6 per panel integral), velocity to
 * 1e-4 (the direct path's central differences: 2e-5); and the check is sharp: an expansion truncated
 * at 1e-2 of the field scale misses by more than the check admits. */
static void check_expansion(double depth)
{
    solved s;
    solve_hemisphere(depth, 0, &s);
    gf_error err = {0};
    gf_field_input in = {.mesh = s.r->mesh,
                         .hydro = s.r->hydro,
                         .radiation_potential = s.r->radiation_potential,
                         .diffraction_potential = s.r->diffraction_potential};
    gf_field_options o;
    gf_field_options_init(&o);
    o.expansion = 0;
    gf_field *direct = NULL, *coarse = NULL;
    assert_int_equal(gf_field_alloc(&in, &o, &direct, &err), GF_OK);
    gf_field_options_init(&o);
    o.expansion_tol = 1e-2;
    assert_int_equal(gf_field_alloc(&in, &o, &coarse, &err), GF_OK);
    /* the circle of the expansion: the hemisphere's waterline vertices are at R_b = a = 1 */
    double cen[2], re;
    gf_field_expansion_region(s.field, cen, &re);
    assert_true(hypot(cen[0], cen[1]) < 1e-9 && fabs(re - 1.25) < 1e-6);
    gf_field_expansion_region(direct, cen, &re);
    assert_true(isinf(re));
    /* near the hull (1.05 a, 1.2 a: the panel sum), just beyond r_e and far */
    const double R[6] = {1.05, 1.2, 1.3, 1.6, 3, 8}, Z[3] = {0, -0.5, -0.95 * depth};
    long n = 6 * 3 * 12;
    double(*x)[3] = malloc((size_t)n * sizeof *x);
    long i = 0;
    for (int a = 0; a < 6; a++)
        for (int b = 0; b < 3; b++)
            for (int t = 0; t < 12; t++, i++) {
                double th = 2 * M_PI * (t + 0.3) / 12;
                x[i][0] = R[a] * cos(th);
                x[i][1] = R[a] * sin(th);
                x[i][2] = Z[b];
            }
    double dp, du, cp, cu;
    field_difference(s.field, direct, n, (const double(*)[3])x, 7, &dp, &du);
    field_difference(coarse, direct, n, (const double(*)[3])x, 7, &cp, &cu);
    printf("depth %g: expansion against the panel integrals at r = 1.05 .. 8 a: pressure %.2e, velocity %.2e of "
           "their largest; truncated at 1e-2: %.2e, %.2e\n",
           depth, dp, du, cp, cu);
    assert_true(dp < 1e-5);
    assert_true(du < 1e-4);
    assert_true(cp > 1e-5 || cu > 1e-4);
    free(x);
    gf_field_free(&direct);
    gf_field_free(&coarse);
    solved_free(&s);
}

static void test_expansion_finite(void **state)
{
    (void)state;
    check_expansion(3.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_deep),
        cmocka_unit_test(test_energy_finite),
        cmocka_unit_test(test_far_field),
        cmocka_unit_test(test_points),
        cmocka_unit_test(test_expansion_finite),
    };
    return cmocka_run_group_tests_name("field", tests, NULL, NULL);
}
