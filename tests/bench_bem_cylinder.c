/* Validation in finite depth: truncated vertical cylinders against WAMIT v7.2 (R = 0.35 m,
 * draft 0.63 m, h = 3 m; tests/reference/wamit_v72_cylinder_h3m_wecsim) and HAMS (R = 1 m,
 * draft 0.5 m, h = 10 m; tests/reference/hams_certtest_cylinder_h10m), both with
 * irregular-frequency removal. Compared: added mass, damping and excitation of surge, heave
 * and pitch (about the origin on the waterplane, as both references), in WAMIT's
 * non-dimensional form (.1: A/rho, B/(rho w); .3: X/(rho g)); the error of each coefficient
 * is taken relative to its largest magnitude over the frequencies compared (so that a
 * coefficient passing through zero is not judged by its zero). Skipped without green.h.
 * A benchmark rather than a test: with the present finite-depth Green function (about 0.5 ms
 * per evaluation) one frequency of these meshes takes minutes, far beyond the test budget.
 * It still fails (non-zero exit) when the 2 % criterion is not met. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/bem.h"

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
    double radius, draft, depth, g, size;
    const char *file1, *file3;
    double period[NW]; /* periods as printed in the reference files (s) */
    double tol;
} cyl_case;

static void run_cylinder(const cyl_case *c)
{
    if (!gf_bem_default_kernel())
        skip();
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 1};
    assert_int_equal(gf_mesh_cylinder(c->radius, c->draft, c->size, &po, &m, &err), GF_OK);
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
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("%s", err.message);
    const gf_hydro *h = r->hydro;
    const char *p1 = gf_test_path(c->file1), *p3 = gf_test_path(c->file3);
    const int pairs[5][2] = {{1, 1}, {3, 3}, {5, 5}, {1, 5}, {5, 1}};
    double worst = 0;
    char what[64] = "";
    for (int q = 0; q < 5; q++) {
        int i = pairs[q][0], j = pairs[q][1];
        double ours[2][NW], ref[2][NW], scale[2] = {0, 0};
        for (int f = 0; f < NW; f++) {
            double a = 0, b = 0;
            if (!wamit1(p1, c->period[f], i, j, &a, &b))
                fail_msg("%s: period %g pair %d%d not in %s", c->name, c->period[f], i, j, c->file1);
            ref[0][f] = a;
            ref[1][f] = b;
            ours[0][f] = h->added_mass[gf_hydro_ij(f, i - 1, j - 1)] / o.rho;
            ours[1][f] = h->damping[gf_hydro_ij(f, i - 1, j - 1)] / (o.rho * omega[f]);
            for (int k = 0; k < 2; k++)
                scale[k] = fmax(scale[k], fabs(ref[k][f]));
        }
        for (int k = 0; k < 2; k++)
            for (int f = 0; f < NW; f++) {
                double e = fabs(ours[k][f] - ref[k][f]) / scale[k];
                print_message("%s w %.3f %s%d%d ours %+.5e ref %+.5e  err %.2f%%\n", c->name, omega[f], k ? "B" : "A",
                              i, j, ours[k][f], ref[k][f], 100 * e);
                if (e > worst) {
                    worst = e;
                    snprintf(what, sizeof what, "%s%d%d at w = %.3f", k ? "B" : "A", i, j, omega[f]);
                }
            }
    }
    for (int i = 1; i <= 5; i += 2) {
        double complex ref[NW], ours[NW];
        double scale = 0;
        for (int f = 0; f < NW; f++) {
            if (!wamit3(p3, c->period[f], 0.0, i, &ref[f]))
                fail_msg("%s: period %g mode %d not in %s", c->name, c->period[f], i, c->file3);
            ours[f] = h->excitation[gf_hydro_fhm(h, f, 0, i - 1)] / (o.rho * o.g);
            scale = fmax(scale, cabs(ref[f]));
        }
        for (int f = 0; f < NW; f++) {
            double e = cabs(ours[f] - ref[f]) / scale;
            print_message("%s w %.3f X%d ours %+.5e %+.5ei ref %+.5e %+.5ei  err %.2f%%\n", c->name, omega[f], i,
                          creal(ours[f]), cimag(ours[f]), creal(ref[f]), cimag(ref[f]), 100 * e);
            if (e > worst) {
                worst = e;
                snprintf(what, sizeof what, "X%d at w = %.3f", i, omega[f]);
            }
        }
    }
    print_message("%s: %d panels, worst %.2f%% (%s)\n", c->name, r->npanel_wetted, 100 * worst, what);
    if (!(worst <= c->tol))
        fail_msg("%s: worst error %.2f%% (%s) > %.1f%%", c->name, 100 * worst, what, 100 * c->tol);
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

static void test_wamit_cylinder_h3(void **state)
{
    (void)state;
    cyl_case c = {"WAMIT h=3", 0.35, 0.63, 3.0, 9.81, 0.05,
                  "tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.1",
                  "tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.3",
                  {3.141594, 1.570797, 1.047198}, 0.02};
    run_cylinder(&c);
}

static void test_hams_cylinder_h10(void **state)
{
    (void)state;
    /* HAMS input: deep-water wavenumbers w^2/g = 0.5, 1.0, 2.0 1/m with g = 9.80665 */
    cyl_case c = {"HAMS h=10", 1.0, 0.5, 10.0, 9.80665, 0.1,
                  "tests/reference/hams_certtest_cylinder_h10m/Buoy.1",
                  "tests/reference/hams_certtest_cylinder_h10m/Buoy.3",
                  {2.837491, 2.006409, 1.418746}, 0.02};
    run_cylinder(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wamit_cylinder_h3),
        cmocka_unit_test(test_hams_cylinder_h10),
    };
    return cmocka_run_group_tests_name("bem_cylinder", tests, NULL, NULL);
}
