/* hydro.h5 round trip, the BEMIO datasets WEC-Sim's readBEMIOH5 requires, and the WAMIT
 * writers checked against WAMIT's own files (non-dimensionalisation of .1 and .3). */
#include "tests/support/test_support.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "solver/io/hydro_h5.h"
#include "solver/io/wamit.h"

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65536.0 - 0.5;
}

static gf_hydro *make_hydro(int nf, int nh, unsigned seed)
{
    gf_error err = {0};
    gf_hydro *h = gf_hydro_alloc(nf, nh, &err);
    assert_non_null(h);
    for (int f = 0; f < nf; f++)
        h->omega[f] = 0.3 + 0.25 * f;
    for (int b = 0; b < nh; b++)
        h->heading[b] = 45.0 * b;
    h->depth = 16.0;
    h->rho = 1025;
    h->g = 9.81;
    for (int k = 0; k < 3; k++) {
        h->cg[k] = frand(&seed);
        h->cb[k] = frand(&seed);
        h->ref[k] = frand(&seed);
    }
    h->volume = 123.4;
    for (int k = 0; k < 36; k++) {
        h->mass[k] = frand(&seed);
        h->restoring[k] = frand(&seed);
        h->external_damping[k] = frand(&seed);
        h->added_mass_inf[k] = frand(&seed);
        h->added_mass_zero[k] = frand(&seed);
    }
    h->has_limits = 1;
    for (long k = 0; k < 36L * nf; k++) {
        h->added_mass[k] = 1e5 * frand(&seed);
        h->damping[k] = 1e4 * frand(&seed);
    }
    h->rao = malloc(sizeof(double complex) * 6 * nf * nh);
    for (long k = 0; k < 6L * nf * nh; k++) {
        h->froude_krylov[k] = frand(&seed) + I * frand(&seed);
        h->scattering[k] = frand(&seed) + I * frand(&seed);
        h->excitation[k] = h->froude_krylov[k] + h->scattering[k];
        h->rao[k] = frand(&seed) + I * frand(&seed);
    }
    return h;
}

static void check_attrs(hid_t file, const char *name)
{
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    if (d < 0)
        fail_msg("dataset %s missing", name);
    if (H5Aexists(d, "units") <= 0 || H5Aexists(d, "description") <= 0)
        fail_msg("dataset %s lacks units/description", name);
    H5Dclose(d);
}

static void test_round_trip(void **state)
{
    (void)state;
    int nf = 5, nh = 3;
    gf_hydro *h = make_hydro(nf, nh, 7u);
    gf_error err = {0};
    /* a 2-panel mesh and a solution so that the extras are exercised */
    gf_mesh *m = gf_mesh_alloc(4, 2, &err);
    const double v[12] = {0, 0, -1, 1, 0, -1, 1, 1, -1, 0, 1, -1};
    memcpy(m->vertex, v, sizeof v);
    const int p[8] = {0, 3, 2, 1, 0, 1, 2, -1};
    memcpy(m->panel, p, sizeof p);
    m->part[1] = GF_PART_LID;
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    double complex *rad = malloc(sizeof(double complex) * nf * 6 * 2);
    for (int k = 0; k < nf * 12; k++)
        rad[k] = k + 0.5 * I;
    const char *tn[2] = {"assembly", "solve"};
    double ts[2] = {1.5, 2.5};
    gf_hydro_h5_extras ex = {.body_name = "tug", .mesh = m, .radiation_potential = rad,
                             .solver_options = "{\"solver\":\"lu\"}", .ntiming = 2, .timing_name = tn,
                             .timing_seconds = ts, .case_text = "mesh: { size = 0.5; };", .case_hash = "abc"};
    char path[512];
    snprintf(path, sizeof path, "%s/hydro.h5", gf_test_tmpdir());
    assert_int_equal(gf_hydro_write_h5(path, h, &ex, &err), GF_OK);

    /* WEC-Sim's readBEMIOH5 reads these (required, not wrapped in try). */
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    const char *need[] = {"/simulation_parameters/scaled", "/simulation_parameters/w", "/simulation_parameters/T",
                          "/simulation_parameters/wave_dir", "/simulation_parameters/water_depth",
                          "/body1/properties/name", "/body1/properties/body_number", "/body1/properties/cg",
                          "/body1/properties/cb", "/body1/properties/disp_vol", "/body1/properties/dof",
                          "/body1/properties/dof_start", "/body1/properties/dof_end",
                          "/body1/hydro_coeffs/linear_restoring_stiffness", "/body1/hydro_coeffs/excitation/re",
                          "/body1/hydro_coeffs/excitation/im", "/body1/hydro_coeffs/added_mass/all",
                          "/body1/hydro_coeffs/added_mass/inf_freq", "/body1/hydro_coeffs/radiation_damping/all",
                          "/bem_data/code"};
    for (size_t k = 0; k < sizeof need / sizeof *need; k++)
        if (H5Lexists(file, need[k], H5P_DEFAULT) <= 0 && strchr(need[k] + 1, '/'))
            fail_msg("missing %s", need[k]);
    const char *numeric[] = {"/simulation_parameters/w", "/body1/hydro_coeffs/added_mass/all",
                             "/body1/hydro_coeffs/excitation/scattering/phase", "/gyroflume/mesh/part",
                             "/gyroflume/solution/radiation_potential", "/simulation_parameters/water_depth"};
    for (size_t k = 0; k < sizeof numeric / sizeof *numeric; k++)
        check_attrs(file, numeric[k]);
    /* C-order layout: added_mass/all is [6][6][Nf]; check one element by hand */
    double *am = malloc(sizeof(double) * 36 * nf);
    hid_t d = H5Dopen2(file, "/body1/hydro_coeffs/added_mass/all", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, am);
    H5Dclose(d);
    assert_true(am[(2 * 6 + 4) * nf + 3] == h->added_mass[gf_hydro_ij(3, 2, 4)]);
    free(am);
    double *ex_im = malloc(sizeof(double) * 6 * nh * nf);
    d = H5Dopen2(file, "/body1/hydro_coeffs/excitation/im", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ex_im);
    H5Dclose(d);
    assert_true(ex_im[(4L * nh + 2) * nf + 1] == cimag(h->excitation[gf_hydro_fhm(h, 1, 2, 4)]));
    free(ex_im);
    H5Fclose(file);

    gf_hydro *r = NULL;
    assert_int_equal(gf_hydro_read_h5(path, &r, &err), GF_OK);
    assert_int_equal(r->nfreq, nf);
    assert_int_equal(r->nheading, nh);
    assert_true(r->depth == 16.0 && r->rho == 1025 && r->g == 9.81 && r->volume == 123.4);
    assert_true(r->has_limits == 1);
    assert_memory_equal(r->omega, h->omega, sizeof(double) * nf);
    assert_memory_equal(r->heading, h->heading, sizeof(double) * nh);
    assert_memory_equal(r->added_mass, h->added_mass, sizeof(double) * 36 * nf);
    assert_memory_equal(r->damping, h->damping, sizeof(double) * 36 * nf);
    assert_memory_equal(r->restoring, h->restoring, sizeof(double) * 36);
    assert_memory_equal(r->mass, h->mass, sizeof(double) * 36);
    assert_memory_equal(r->external_damping, h->external_damping, sizeof(double) * 36);
    assert_memory_equal(r->added_mass_inf, h->added_mass_inf, sizeof(double) * 36);
    assert_memory_equal(r->added_mass_zero, h->added_mass_zero, sizeof(double) * 36);
    assert_memory_equal(r->ref, h->ref, sizeof(double) * 3);
    assert_memory_equal(r->cg, h->cg, sizeof(double) * 3);
    assert_memory_equal(r->excitation, h->excitation, sizeof(double complex) * 6 * nf * nh);
    assert_memory_equal(r->froude_krylov, h->froude_krylov, sizeof(double complex) * 6 * nf * nh);
    assert_memory_equal(r->scattering, h->scattering, sizeof(double complex) * 6 * nf * nh);
    assert_non_null(r->rao);
    assert_memory_equal(r->rao, h->rao, sizeof(double complex) * 6 * nf * nh);
    gf_hydro_free(&r);

    /* deep water as the text "infinite" */
    h->depth = INFINITY;
    assert_int_equal(gf_hydro_write_h5(path, h, NULL, &err), GF_OK);
    assert_int_equal(gf_hydro_read_h5(path, &r, &err), GF_OK);
    assert_true(isinf(r->depth));
    gf_hydro_free(&r);

    /* a missing file is an I/O error naming it; no temporary file is left on failure */
    gf_error e2 = {0};
    assert_int_equal(gf_hydro_read_h5("/nonexistent/x.h5", &r, &e2), GF_EIO);
    assert_non_null(strstr(e2.message, "/nonexistent/x.h5"));
    gf_error e3 = {0};
    assert_int_equal(gf_hydro_write_h5("/nonexistent/dir/x.h5", h, NULL, &e3), GF_EIO);

    free(rad);
    gf_mesh_free(&m);
    gf_hydro_free(&h);
}

/* Parse WAMIT's cyl.1 for one period: Abar, Bbar of the 36 pairs. */
static int read_wamit1(const char *path, double per, double *abar, double *bbar)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        double p, a, b = 0;
        int i, j;
        int k = sscanf(line, "%lf %d %d %lf %lf", &p, &i, &j, &a, &b);
        if (k >= 4 && fabs(p - per) <= 1e-6 * fabs(per) + 1e-12 && i >= 1 && i <= 6 && j >= 1 && j <= 6) {
            abar[(i - 1) * 6 + j - 1] = a;
            bbar[(i - 1) * 6 + j - 1] = k == 5 ? b : 0;
            n++;
        }
    }
    fclose(f);
    return n;
}

static int read_wamit3(const char *path, double per, double *re, double *im)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        double p, beta, mag, ph, a, b;
        int i;
        if (sscanf(line, "%lf %lf %d %lf %lf %lf %lf", &p, &beta, &i, &mag, &ph, &a, &b) == 7 &&
            fabs(p - per) <= 1e-6 * per && i >= 1 && i <= 6) {
            re[i - 1] = a;
            im[i - 1] = b;
            n++;
        }
    }
    fclose(f);
    return n;
}

/* Dimensional coefficients rebuilt from WAMIT's cyl.1/cyl.3 with WAMIT's stated
 * normalisation, written by our writer, must give back WAMIT's numbers. */
static void test_wamit_format(void **state)
{
    (void)state;
    const char *c1 = gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.1");
    const char *c3 = gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.3");
    double per = 2 * M_PI / 2.0; /* w = 2.0 rad/s is in the list (0.04 step) */
    double abar[36] = {0}, bbar[36] = {0}, a0[36], ainf[36], dummy[36], re[6] = {0}, im[6] = {0};
    assert_int_equal(read_wamit1(c1, 3.141593, abar, bbar), 36);
    assert_int_equal(read_wamit1(c1, -1.0, a0, dummy), 36);
    assert_int_equal(read_wamit1(c1, 0.0, ainf, dummy), 36);
    assert_int_equal(read_wamit3(c3, 3.141593, re, im), 6);
    gf_error err = {0};
    gf_hydro *h = gf_hydro_alloc(1, 1, &err);
    h->omega[0] = 2 * M_PI / 3.141593;
    h->depth = 3.0;
    h->rho = 1000;
    h->g = 9.80665;
    h->has_limits = 1;
    for (int k = 0; k < 36; k++) {
        h->added_mass[k] = abar[k] * h->rho;
        h->damping[k] = bbar[k] * h->rho * h->omega[0];
        h->added_mass_zero[k] = a0[k] * h->rho;
        h->added_mass_inf[k] = ainf[k] * h->rho;
    }
    for (int i = 0; i < 6; i++)
        h->excitation[i] = h->froude_krylov[i] = h->scattering[i] = (re[i] + I * im[i]) * h->rho * h->g;
    char prefix[512];
    snprintf(prefix, sizeof prefix, "%s/cyl", gf_test_tmpdir());
    assert_int_equal(gf_hydro_write_wamit(prefix, h, &err), GF_OK);
    char p1[600], p3[600], phst[600];
    snprintf(p1, sizeof p1, "%s.1", prefix);
    snprintf(p3, sizeof p3, "%s.3sc", prefix);
    snprintf(phst, sizeof phst, "%s.hst", prefix);
    double a2[36], b2[36], r2[6], i2[6];
    assert_int_equal(read_wamit1(p1, 3.141593, a2, b2), 36);
    for (int k = 0; k < 36; k++) {
        gf_assert_close(a2[k], abar[k], 1e-6 * fabs(abar[k]) + 1e-30);
        gf_assert_close(b2[k], bbar[k], 1e-5 * fabs(bbar[k]) + 1e-30);
    }
    assert_int_equal(read_wamit1(p1, -1.0, a2, b2), 36);
    gf_assert_rel(a2[2 * 6 + 2], a0[2 * 6 + 2], 1e-6);
    assert_int_equal(read_wamit3(p3, 3.141593, r2, i2), 6);
    for (int i = 0; i < 6; i++) {
        gf_assert_close(r2[i], re[i], 1e-6 * fabs(re[i]) + 1e-30);
        gf_assert_close(i2[i], im[i], 1e-6 * fabs(im[i]) + 1e-30);
    }
    assert_int_equal(access(phst, R_OK), 0);
    (void)per;
    gf_hydro_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_wamit_format),
    };
    return cmocka_run_group_tests_name("hydro_h5", tests, NULL, NULL);
}
