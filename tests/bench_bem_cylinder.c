/* Validation in finite depth: truncated vertical cylinders against WAMIT v7.2 (R = 0.35 m,
 * draft 0.63 m, h = 3 m; tests/reference/wamit_v72_cylinder_h3m_wecsim) and HAMS (R = 1 m,
 * draft 0.5 m, h = 10 m; tests/reference/hams_certtest_cylinder_h10m), both with
 * irregular-frequency removal. Compared: added mass, damping and excitation of surge, heave
 * and pitch (about the origin on the waterplane, as both references: WAMIT XBODY = 0 and HAMS's
 * Reference_body_center 0 0 0), in WAMIT's non-dimensional form (.1: A/rho, B/(rho w); .3:
 * X/(rho g)); the error of each coefficient is taken relative to its largest magnitude over the
 * frequencies compared (so that a coefficient passing through zero is not judged by its zero).
 *  1. On the references' own meshes (WAMIT's cyl.gdf, 1008 hull + 336 lid panels; HAMS's
 *     HullMesh.pnl + WaterplaneMesh.pnl, 276 + 132): the same discretisation, so the same
 *     numbers up to the codes' integration. Asserted: WAMIT within 1 % (every coefficient),
 *     HAMS within 4 % (the diagonal ones and X1, X3; its couplings are printed only: HAMS's own
 *     A15 and A51 differ by up to 13 % on that mesh).
 *  2. Mesh convergence on our cylinders graded towards the edges (gf_mesh_cylinder_graded,
 *     ratio 0.25), three sizes halving: the coefficients and the Richardson estimate of their
 *     limit against the references, which are themselves single coarse meshes. Asserted: the
 *     last halving changes the diagonal added masses by less than 1 % of their scale. The converged values are not asserted against the references: they differ from
 *     them by the references' own discretisation error. Measured limits (ref - limit, relative to
 *     the largest |ref|): WAMIT A11 +0.4 %, A33 +1.5 %, A55 +2.2 .. +2.6 %, A15 -1.2 %, B and X
 *     within 1.3 %; HAMS A11 +4 %, A33 +2.3 .. +4 %, A55 +7 .. +10 %, A15 about -35 %, X5 +20 ..
 *     +53 % (its 276 panels resolve neither the bottom edge nor the pitch couplings).
 * A benchmark rather than a test (about 2 minutes); it fails (non-zero
 * exit) when an assertion is not met. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh_io.h"
#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"
#include "solver/bem/bem.h"

#define NW 3

/* Abar, Bbar of pair (i, j) (1-based) at period T from a WAMIT .1 file. */
static int wamit1(const char *path, double T, int i, int j, double *a, double *b)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) {
        double p, x, y = 0;
        int ii, jj;
        if (sscanf(line, "%lf %d %d %lf %lf", &p, &ii, &jj, &x, &y) == 5 && ii == i && jj == j &&
            fabs(p - T) <= 2e-6 * T) {
            *a = x;
            *b = y;
            found = 1;
        }
    }
    fclose(f);
    return found;
}

/* Re, Im of mode i at period T and heading beta from a WAMIT .3 file. */
static int wamit3(const char *path, double T, double beta, int i, double complex *x)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) {
        double p, b, mag, ph, re, im;
        int ii;
        if (sscanf(line, "%lf %lf %d %lf %lf %lf %lf", &p, &b, &ii, &mag, &ph, &re, &im) == 7 && ii == i &&
            fabs(p - T) <= 2e-6 * T && fabs(b - beta) < 1e-6) {
            *x = re + I * im;
            found = 1;
        }
    }
    fclose(f);
    return found;
}

typedef struct cyl_case {
    const char *name;
    double radius, draft, depth, g;
    const char *file1, *file3;
    double period[NW]; /* periods as printed in the reference files (s) */
} cyl_case;

static const cyl_case wamit_case = {"WAMIT h=3", 0.35, 0.63, 3.0, 9.81,
                                    "tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.1",
                                    "tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.3",
                                    {3.141594, 1.570797, 1.047198}};
/* HAMS input: deep-water wavenumbers w^2/g = 0.5, 1.0, 2.0 1/m with g = 9.80665 */
static const cyl_case hams_case = {"HAMS h=10", 1.0, 0.5, 10.0, 9.80665,
                                   "tests/reference/hams_certtest_cylinder_h10m/Buoy.1",
                                   "tests/reference/hams_certtest_cylinder_h10m/Buoy.3",
                                   {2.837491, 2.006409, 1.418746}};

static gf_bem_result *solve_cylinder(const cyl_case *c, const gf_mesh *m)
{
    double omega[NW], heading = 0;
    for (int f = 0; f < NW; f++)
        omega[f] = 2 * M_PI / c->period[f];
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.rho = 1000;
    o.g = c->g;
    o.depth = c->depth;
    o.nfreq = NW;
    o.omega = omega;
    o.nheading = 1;
    o.heading = &heading;
    o.limits = 0;
    o.lid = GF_BEM_LID_MESH;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("%s", err.message);
    return r;
}

/* The coefficients compared, WAMIT-normalised: 0..9 = A, B of the pairs 11 33 55 15 51, 10..12 =
 * X1 X3 X5 (complex, heading 0). */
enum { NQ = 13 };
static const int pairs[5][2] = {{1, 1}, {3, 3}, {5, 5}, {1, 5}, {5, 1}};
static const char *qname(int q)
{
    static const char *names[NQ] = {"A11", "B11", "A33", "B33", "A55", "B55", "A15", "B15",
                                    "A51", "B51", "X1",  "X3",  "X5"};
    return names[q];
}

static void ours_of(const cyl_case *c, const gf_bem_result *r, double complex v[NQ][NW])
{
    const gf_hydro *h = r->hydro;
    for (int f = 0; f < NW; f++) {
        double w = 2 * M_PI / c->period[f];
        for (int q = 0; q < 5; q++) {
            int i = pairs[q][0] - 1, j = pairs[q][1] - 1;
            v[2 * q][f] = h->added_mass[gf_hydro_ij(f, i, j)] / 1000.0;
            v[2 * q + 1][f] = h->damping[gf_hydro_ij(f, i, j)] / (1000.0 * w);
        }
        for (int k = 0; k < 3; k++)
            v[10 + k][f] = h->excitation[gf_hydro_fhm(h, f, 0, 2 * k)] / (1000.0 * c->g);
    }
}

static void reference_of(const cyl_case *c, double complex v[NQ][NW])
{
    const char *p1 = gf_test_path(c->file1), *p3 = gf_test_path(c->file3);
    for (int f = 0; f < NW; f++) {
        for (int q = 0; q < 5; q++) {
            double a = 0, b = 0;
            if (!wamit1(p1, c->period[f], pairs[q][0], pairs[q][1], &a, &b))
                fail_msg("%s: period %g pair %d%d not in %s", c->name, c->period[f], pairs[q][0], pairs[q][1],
                         c->file1);
            v[2 * q][f] = a;
            v[2 * q + 1][f] = b;
        }
        for (int k = 0; k < 3; k++)
            if (!wamit3(p3, c->period[f], 0.0, 2 * k + 1, &v[10 + k][f]))
                fail_msg("%s: period %g mode %d not in %s", c->name, c->period[f], 2 * k + 1, c->file3);
    }
}

/* The scale of coefficient q: the reference's largest |value| over the frequencies. */
static double ref_scale(double complex ref[NQ][NW], int q)
{
    double scale = 0;
    for (int k = 0; k < NW; k++)
        scale = fmax(scale, cabs(ref[q][k]));
    return scale;
}

/* Error of coefficient q at frequency f relative to its scale. */
static double rel_err(double complex ours[NQ][NW], double complex ref[NQ][NW], int q, int f)
{
    return cabs(ours[q][f] - ref[q][f]) / ref_scale(ref, q);
}

/* 1. On the reference's own mesh: print every coefficient; the worst of those in `asserted`
 * (bit q) must be within tol. */
static void own_mesh(const cyl_case *c, const gf_mesh *m, unsigned asserted, double tol)
{
    gf_bem_result *r = solve_cylinder(c, m);
    double complex ours[NQ][NW], ref[NQ][NW];
    ours_of(c, r, ours);
    reference_of(c, ref);
    double worst = 0;
    char what[64] = "";
    for (int q = 0; q < NQ; q++)
        for (int f = 0; f < NW; f++) {
            double e = rel_err(ours, ref, q, f);
            double w = 2 * M_PI / c->period[f];
            if (q < 10)
                print_message("%s own mesh w %.3f %s ours %+.5e ref %+.5e  err %.2f%%%s\n", c->name, w, qname(q),
                              creal(ours[q][f]), creal(ref[q][f]), 100 * e, (asserted >> q) & 1 ? "" : " (printed only)");
            else
                print_message("%s own mesh w %.3f %s ours %+.5e %+.5ei ref %+.5e %+.5ei  err %.2f%%%s\n", c->name, w,
                              qname(q), creal(ours[q][f]), cimag(ours[q][f]), creal(ref[q][f]), cimag(ref[q][f]),
                              100 * e, (asserted >> q) & 1 ? "" : " (printed only)");
            if (((asserted >> q) & 1) && e > worst) {
                worst = e;
                snprintf(what, sizeof what, "%s at w = %.3f", qname(q), w);
            }
        }
    print_message("%s own mesh: %d wetted + %d lid panels (%d lid left out), worst asserted %.2f%% (%s), %.1f s\n",
                  c->name, r->npanel_wetted, r->nlid, r->nlid_dropped, 100 * worst, what, r->time_total);
    if (!(worst <= tol))
        fail_msg("%s own mesh: worst error %.2f%% (%s) > %.1f%%", c->name, 100 * worst, what, 100 * tol);
    gf_bem_result_free(&r);
}

static void test_wamit_own_mesh(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_mesh_read(gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.gdf"), &m, &err),
                     GF_OK);
    own_mesh(&wamit_case, m, (1u << NQ) - 1, 0.01); /* measured 0.29 % (X1 at w = 6) */
    gf_mesh_free(&m);
}

static void test_hams_own_mesh(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *hull = NULL, *lid = NULL;
    assert_int_equal(gf_mesh_read(gf_test_path("tests/reference/hams_certtest_cylinder_h10m/HullMesh.pnl"), &hull, &err),
                     GF_OK);
    assert_int_equal(
        gf_mesh_read(gf_test_path("tests/reference/hams_certtest_cylinder_h10m/WaterplaneMesh.pnl"), &lid, &err), GF_OK);
    gf_mesh *m = gf_mesh_concat(hull, lid, &err);
    assert_non_null(m);
    /* A11 B11 A33 B33 A55 X1 X3 (measured worst 3.4 %: X1 at w = 4.43) */
    unsigned diag = (1u << 0) | (1u << 1) | (1u << 2) | (1u << 3) | (1u << 4) | (1u << 10) | (1u << 11);
    own_mesh(&hams_case, m, diag, 0.04);
    gf_mesh_free(&m);
    gf_mesh_free(&hull);
    gf_mesh_free(&lid);
}

/* 2. Convergence on graded parametric meshes of sizes s0, s0/2, s0/4. */
static void convergence(const cyl_case *c, double s0)
{
    enum { NS = 3 };
    double complex v[NS][NQ][NW], ref[NQ][NW];
    int np[NS];
    reference_of(c, ref);
    for (int k = 0; k < NS; k++) {
        gf_error err = {0};
        gf_mesh *m = NULL;
        gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
        assert_int_equal(gf_mesh_cylinder_graded(c->radius, c->draft, s0 / (1 << k), 0.25, &po, &m, &err), GF_OK);
        gf_bem_result *r = solve_cylinder(c, m);
        ours_of(c, r, v[k]);
        np[k] = r->npanel_wetted;
        gf_bem_result_free(&r);
        gf_mesh_free(&m);
    }
    print_message("%s: graded cylinders (ratio 0.25), %d / %d / %d panels (whole body)\n", c->name, np[0], np[1],
                  np[2]);
    for (int q = 0; q < NQ; q++)
        for (int f = 0; f < NW; f++) {
            /* Richardson from the last three: the observed ratio of successive changes r; limit
             * v2 + d2 r' / (1 - r') with r' = d2 / d1 when it is a contraction, else v2 */
            double complex d1 = v[1][q][f] - v[0][q][f], d2 = v[2][q][f] - v[1][q][f];
            double ratio = cabs(d1) > 0 ? cabs(d2) / cabs(d1) : 0.0;
            double complex lim = v[2][q][f];
            if (ratio < 0.8 && creal(d1 * conj(d2)) > 0)
                lim += d2 * ratio / (1.0 - ratio);
            const double scale = ref_scale(ref, q);
            print_message("%s w %.3f %s  %+.5e  %+.5e  %+.5e  -> %+.5e (changes ratio %.2f)  ref %+.5e  ref - limit "
                          "%+.2f%%\n",
                          c->name, 2 * M_PI / c->period[f], qname(q), creal(v[0][q][f]), creal(v[1][q][f]),
                          creal(v[2][q][f]), creal(lim), ratio, creal(ref[q][f]),
                          100 * cabs(ref[q][f] - lim) / scale * (creal(ref[q][f] - lim) < 0 ? -1 : 1));
            /* the diagonal added masses are near their limit: the last halving of the panel size
             * changes them by less than 1 % of their scale */
            if ((q == 0 || q == 2 || q == 4) && !(cabs(d2) < 0.01 * scale))
                fail_msg("%s: %s at w = %.3f not converged (last change %.2f%%)", c->name, qname(q),
                         2 * M_PI / c->period[f], 100 * cabs(d2) / scale);
        }
}

static void test_wamit_convergence(void **state)
{
    (void)state;
    convergence(&wamit_case, 0.09); /* 532 / 1872 / 7000 panels */
}

static void test_hams_convergence(void **state)
{
    (void)state;
    convergence(&hams_case, 0.25); /* 308 / 1040 / 4056 panels */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wamit_own_mesh),
        cmocka_unit_test(test_hams_own_mesh),
        cmocka_unit_test(test_wamit_convergence),
        cmocka_unit_test(test_hams_convergence),
    };
    return cmocka_run_group_tests_name("bem_cylinder", tests, NULL, NULL);
}
