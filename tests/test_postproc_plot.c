/* run.h5 reader (solver/io/run_read.h) against the writer of solver/io/run_h5.h on a synthetic
 * record, and figures through gnuplot (postproc/plot.h, figures.h, gyroflume plot): non-empty
 * PNG files for a small run and for a hydro table, each with its CSV table equal to the data
 * drawn; the negligible rule (a coefficient below 1e-9 of the largest of its kind drawn as
 * zero) on a hemisphere's A66 and not on its A33; K(t) read back at its dimensional scale from
 * a dimensional and a BEMIO-normalised (K / rho) file; the convergence figure with its
 * Richardson limit; the target spectrum beside the measured one; units on the axis labels
 * (the SVG text); nothing left behind on failure; the maps of a synthetic field.h5 (written by
 * solver/io/field_h5.h's writer): the amplitude and phase they draw equal |v| and arg v of the
 * file's values (incident + diffracted for the total wave), NaN off the water, the frequency and
 * heading choices and their refusals, and a points file refused. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "postproc/figures.h"
#include "postproc/plot.h"
#include "solver/io/run_read.h"
#include "solver/cli/commands.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"
#include "solver/io/hydro_irf.h"
#include "solver/io/radiation_h5.h"
#include "solver/io/run_h5.h"
#include "solver/td/radiation_memory.h"
#include "solver/td/td_analytic.h"

enum { NT = 1201 };

/* A synthetic run: roll 5 deg at 1.5 rad/s, a gyro precessing at 20 deg, dt 0.05 s. */
static void synthetic(gf_td_results *r)
{
    memset(r, 0, sizeof *r);
    r->nt = NT;
    r->natt = 1;
    r->t = calloc(NT, sizeof(double));
    r->x = calloc(NT * 6, sizeof(double));
    r->v = calloc(NT * 6, sizeof(double));
    r->eta = calloc(NT, sizeof(double));
    r->att = calloc(NT * GF_TD_ATT_NOUT, sizeof(double));
    r->force = calloc(NT * 30, sizeof(double));
    r->energy = calloc(NT, sizeof(double));
    for (int k = 0; k < NT; k++) {
        double t = 0.05 * k;
        r->t[k] = t;
        r->x[k * 6 + 3] = 5 * M_PI / 180 * sin(1.5 * t);
        r->v[k * 6 + 3] = 5 * M_PI / 180 * 1.5 * cos(1.5 * t);
        r->eta[k] = 0.75 * cos(1.5 * t);
        r->att[k * GF_TD_ATT_NOUT + GF_TD_ATT_ANGLE] = 20 * M_PI / 180 * cos(1.5 * t);
        r->att[k * GF_TD_ATT_NOUT + GF_TD_ATT_SPIN] = 209.4;
        r->att[k * GF_TD_ATT_NOUT + GF_TD_ATT_TORQUE] = 1e4 * sin(1.5 * t);
        r->force[k * 30 + 24 + 3] = -2e5 * cos(1.5 * t);
    }
    r->summary.roll_mean_amplitude_deg = 5.0;
    r->summary.precession_max_deg = 20.0;
    r->summary.wave_hs_measured = 4 * 0.75 / sqrt(2.0);
}

static void release(gf_td_results *r)
{
    free(r->t), free(r->x), free(r->v), free(r->eta), free(r->att), free(r->force), free(r->energy);
}

static int png_ok(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    unsigned char sig[8] = {0};
    size_t n = fread(sig, 1, 8, f);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fclose(f);
    return n == 8 && memcmp(sig, "\x89PNG\r\n\x1a\n", 8) == 0 && size > 2000;
}

static void run_round_trip(void **state)
{
    (void)state;
    const char *dir = gf_test_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/run.h5", dir);
    gf_td_results r;
    synthetic(&r);
    gf_error err = {0};
    gf_run_meta meta = {.case_text = "a = 1;", .case_hash = "abc123", .radiation = "none", .dt = 0.05, .anti_roll_rate = 0.642};
    assert_int_equal(gf_run_h5_write(path, &r, NULL, &meta, &err), GF_OK);
    assert_int_equal(gf_h5_file_kind(path), GF_H5_RUN);
    gf_run_data d;
    assert_int_equal(gf_run_read(path, &d, &err), GF_OK);
    assert_int_equal(d.nt, NT);
    assert_int_equal(d.ngyro, 1);
    for (int k = 0; k < NT; k += 97) {
        gf_assert_close(d.t[k], r.t[k], 0);
        gf_assert_close(d.motions[k * 6 + 3], r.x[k * 6 + 3], 0);
        gf_assert_close(d.gyro_angle[k], r.att[k * GF_TD_ATT_NOUT], 0);
        gf_assert_close(d.gimbal_torque[k], r.att[k * GF_TD_ATT_NOUT + GF_TD_ATT_TORQUE], 0);
        gf_assert_close(d.gyro_moment[k * 6 + 3], r.force[k * 30 + 27], 0);
        gf_assert_close(d.eta[k], r.eta[k], 0);
    }
    gf_assert_close(d.roll_mean_amplitude_deg, 5.0, 0);
    gf_assert_close(d.anti_roll_rate, 0.642, 0);
    assert_string_equal(d.case_hash, "abc123");
    assert_string_equal(d.case_text, "a = 1;");
    assert_true(gf_run_gyro_active(&d));
    gf_run_data_release(&d);
    /* not a run.h5 */
    gf_error e2 = {0};
    assert_int_equal(gf_run_read(dir, &d, &e2), GF_EIO);
    release(&r);
}

static void run_figures(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/run.h5", dir);
    gf_td_results r;
    synthetic(&r);
    gf_error err = {0};
    assert_int_equal(gf_run_h5_write(path, &r, NULL, NULL, &err), GF_OK);
    release(&r);
    /* through the command, as a user would */
    char figs[600];
    snprintf(figs, sizeof figs, "%s/figs", dir);
    char *argv[] = {"plot", path, "-o", figs, "--quiet", "--t0", "5", NULL};
    assert_int_equal(gf_cmd_plot(7, argv), 0);
    const char *names[] = {"roll", "precession", "waves", "spectrum"};
    for (int k = 0; k < 4; k++) {
        char p[700];
        snprintf(p, sizeof p, "%s/%s.png", figs, names[k]);
        assert_true(png_ok(p));
    }
    /* svg */
    char *argv2[] = {"plot", path, "-o", figs, "--quiet", "--what", "roll", "--format", "svg", NULL};
    assert_int_equal(gf_cmd_plot(9, argv2), 0);
    char p[700];
    snprintf(p, sizeof p, "%s/roll.svg", figs);
    struct stat sb;
    assert_int_equal(stat(p, &sb), 0);
    assert_true(sb.st_size > 1000);
    /* a bad --what is a bad value (1), as every option's */
    char *argv3[] = {"plot", path, "--what", "rol", "--quiet", NULL};
    assert_int_equal(gf_cmd_plot(5, argv3), 1);
}

static void hydro_figures(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    gf_analytic_ship s;
    gf_analytic_ship_default(&s);
    gf_hydro *h = NULL;
    gf_error err = {0};
    assert_int_equal(gf_analytic_hydro(&s, &h, &err), GF_OK);
    char path[512];
    snprintf(path, sizeof path, "%s/hydro.h5", dir);
    assert_int_equal(gf_hydro_write_h5(path, h, NULL, &err), GF_OK);
    gf_hydro_free(&h);
    assert_int_equal(gf_h5_file_kind(path), GF_H5_HYDRO);
    char *argv[] = {"plot", path, "--quiet", NULL};
    assert_int_equal(gf_cmd_plot(3, argv), 0);
    const char *names[] = {"hydro_added_mass", "hydro_damping", "hydro_excitation"};
    for (int k = 0; k < 3; k++) {
        char p[700];
        snprintf(p, sizeof p, "%s/%s.png", dir, names[k]);
        assert_true(png_ok(p));
    }
}

/* A CSV file read back: the header's column count and the numbers of every row (text cells,
 * e.g. the source column, are skipped by strtod and counted as NaN). */
typedef struct csv {
    int ncol;
    long nrow;
    double v[4096][80];
    char header[4096];
} csv;

static int csv_read(const char *path, csv *c)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return -1;
    char line[65536];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return -1;
    }
    snprintf(c->header, sizeof c->header, "%s", line);
    c->ncol = 1;
    for (char *p = line; *p; p++)
        c->ncol += *p == ',';
    while (fgets(line, sizeof line, f) && c->nrow < 4096) {
        char *p = line;
        for (int k = 0; k < c->ncol && k < 80; k++) {
            char *end;
            c->v[c->nrow][k] = strtod(p, &end);
            if (end == p)
                c->v[c->nrow][k] = NAN;
            p = strchr(p, ',');
            if (p == NULL)
                break;
            p++;
        }
        c->nrow++;
    }
    fclose(f);
    return 0;
}

static int file_has(const char *path, const char *text)
{
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return 0;
    static char buf[4 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return strstr(buf, text) != NULL;
}

/* The analytic ship's table with RAOs (yaw's negligible: 1e-20 of the others) and the
 * hemisphere's A66 (2.66e-29 kg m^2 from the BEM) in place of its own. */
static gf_hydro *table_with_rao(void)
{
    gf_analytic_ship s;
    gf_analytic_ship_default(&s);
    s.nfreq = 20;
    gf_hydro *h = NULL;
    gf_error err = {0};
    assert_int_equal(gf_analytic_hydro(&s, &h, &err), GF_OK);
    h->rao = calloc((size_t)h->nfreq * h->nheading * 6, sizeof(double complex));
    assert_non_null(h->rao);
    for (int f = 0; f < h->nfreq; f++)
        for (int m = 0; m < 6; m++)
            h->rao[gf_hydro_fhm(h, f, 0, m)] = (m == 5 ? 1e-20 : 0.1 * (m + 1)) * cexp(I * 0.4 * f) / (1 + f);
    for (int f = 0; f < h->nfreq; f++)
        h->added_mass[gf_hydro_ij(f, 5, 5)] = 2.66e-29 * (1 + 0.01 * f);
    return h;
}

static void hydro_tables_equal_data(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    gf_hydro *h = table_with_rao();
    gf_error err = {0};
    char path[512];
    snprintf(path, sizeof path, "%s/hydro.h5", dir);
    assert_int_equal(gf_hydro_write_h5(path, h, NULL, &err), GF_OK);
    gf_hydro *r = NULL;
    assert_int_equal(gf_hydro_read_h5(path, &r, &err), GF_OK);
    char figs[600];
    snprintf(figs, sizeof figs, "%s/figs", dir);
    char *argv[] = {"plot", path, "-o", figs, "--quiet", "--format", "svg", NULL};
    assert_int_equal(gf_cmd_plot(7, argv), 0);
    const char *names[] = {"hydro_added_mass", "hydro_damping", "hydro_coupling_added_mass", "hydro_coupling_damping",
                           "hydro_excitation", "hydro_rao_amplitude", "hydro_rao_phase"};
    char p[700];
    for (int k = 0; k < 7; k++) {
        snprintf(p, sizeof p, "%s/%s.svg", figs, names[k]);
        assert_true(file_has(p, "<svg"));
        snprintf(p, sizeof p, "%s/%s.csv", figs, names[k]);
        assert_int_equal(access(p, F_OK), 0);
    }
    /* no impulse response in the file: no K(t) figure */
    snprintf(p, sizeof p, "%s/hydro_irf.svg", figs);
    assert_int_equal(access(p, F_OK), -1);
    int nf = r->nfreq;
    static csv c;
    /* added mass: omega + 6 diagonals; rows w = 0 (A(0)), the table, w = inf (A(inf)) */
    snprintf(p, sizeof p, "%s/hydro_added_mass.csv", figs);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 7);
    assert_int_equal(c.nrow, nf + 2);
    assert_non_null(strstr(c.header, "A44 (kg m^2)"));
    assert_true(c.v[0][0] == 0 && isinf(c.v[nf + 1][0]));
    for (int i = 0; i < 6; i++) {
        assert_true(c.v[0][1 + i] == r->added_mass_zero[i * 7]);
        assert_true(c.v[nf + 1][1 + i] == r->added_mass_inf[i * 7]);
        for (int f = 0; f < nf; f++) {
            assert_true(c.v[1 + f][0] == r->omega[f]);
            assert_true(c.v[1 + f][1 + i] == r->added_mass[gf_hydro_ij(f, i, i)]);
        }
    }
    /* couplings: omega + 12 (ij and ji of six pairs), B24 in the first pair */
    snprintf(p, sizeof p, "%s/hydro_coupling_damping.csv", figs);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 13);
    assert_int_equal(c.nrow, nf);
    assert_non_null(strstr(c.header, "B24 (N s),B42 (N s)"));
    for (int f = 0; f < nf; f++)
        assert_true(c.v[f][1] == r->damping[gf_hydro_ij(f, 1, 3)] && c.v[f][2] == r->damping[gf_hydro_ij(f, 3, 1)]);
    /* RAO amplitude (m/m, deg/m for rotations) and phase (deg, unwrapped: equal modulo 360) */
    snprintf(p, sizeof p, "%s/hydro_rao_amplitude.csv", figs);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 1 + 6 * r->nheading);
    assert_int_equal(c.nrow, nf);
    for (int f = 0; f < nf; f++)
        for (int m = 0; m < 6; m++)
            assert_true(c.v[f][1 + m] == cabs(r->rao[gf_hydro_fhm(r, f, 0, m)]) * (m >= 3 ? 180.0 / M_PI : 1));
    snprintf(p, sizeof p, "%s/hydro_rao_phase.csv", figs);
    assert_int_equal(csv_read(p, &c), 0);
    for (int f = 0; f < nf; f++)
        for (int m = 0; m < 6; m++) {
            double d = c.v[f][1 + m] - carg(r->rao[gf_hydro_fhm(r, f, 0, m)]) * 180.0 / M_PI;
            assert_true(fabs(d - 360.0 * round(d / 360.0)) < 1e-9);
        }
    /* the negligible rule: A66 and the yaw RAO drawn as zero with the note, A33 not */
    double mx;
    assert_true(gf_fig_negligible(r, GF_FIG_KIND_ADDED_MASS, 5, 5, &mx));
    gf_assert_close(mx, 2.66e-29 * 1.19, 1e-12);
    assert_false(gf_fig_negligible(r, GF_FIG_KIND_ADDED_MASS, 2, 2, NULL));
    assert_false(gf_fig_negligible(r, GF_FIG_KIND_ADDED_MASS, 3, 3, NULL));
    assert_true(gf_fig_negligible(r, GF_FIG_KIND_RAO, 5, 0, NULL));
    assert_false(gf_fig_negligible(r, GF_FIG_KIND_RAO, 3, 0, NULL));
    snprintf(p, sizeof p, "%s/hydro_added_mass.svg", figs);
    assert_true(file_has(p, "max |A66|"));
    assert_false(file_has(p, "max |A33|"));
    snprintf(p, sizeof p, "%s/hydro_rao_amplitude.svg", figs);
    assert_true(file_has(p, "max |RAO6|"));
    assert_false(file_has(p, "max |RAO4|"));
    /* units on the axes (the SVG text of the labels) */
    snprintf(p, sizeof p, "%s/hydro_added_mass.svg", figs);
    assert_true(file_has(p, "frequency ω (rad/s)"));
    assert_true(file_has(p, "(kg m²)"));
    snprintf(p, sizeof p, "%s/hydro_rao_amplitude.svg", figs);
    assert_true(file_has(p, "(deg/m)"));
    assert_true(file_has(p, "(m/m)"));
    gf_hydro_free(&r);
    gf_hydro_free(&h);
}

static void irf_read_and_drawn(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    gf_analytic_ship s;
    gf_analytic_ship_default(&s);
    gf_hydro *h = NULL;
    gf_error err = {0};
    assert_int_equal(gf_analytic_hydro(&s, &h, &err), GF_OK);
    gf_retardation *ret = NULL;
    assert_int_equal(gf_retardation_compute(h, 20.0, 0.1, &ret, &err), GF_OK);
    char path[512];
    for (int normalised = 0; normalised < 2; normalised++) {
        snprintf(path, sizeof path, "%s/hydro%d.h5", dir, normalised);
        assert_int_equal(gf_hydro_write_h5(path, h, NULL, &err), GF_OK);
        gf_hydro_irf irf;
        assert_int_equal(gf_hydro_irf_read(path, h, &irf, &err), GF_OK);
        assert_int_equal(irf.nt, 0); /* a fresh file without K(t) */
        /* BEMIO's K is K / rho */
        double *K = malloc(sizeof(double) * 36 * (size_t)ret->nt);
        memcpy(K, ret->K, sizeof(double) * 36 * (size_t)ret->nt);
        for (long k = 0; k < 36L * ret->nt && normalised; k++)
            ret->K[k] /= h->rho;
        /* dimensional in gyroflume's own group, or K / rho in BEMIO's (scaled = 0) */
        const char *group = normalised ? "/body1/hydro_coeffs/radiation_damping" : GF_RADIATION_H5_DIMENSIONAL;
        assert_int_equal(gf_radiation_write_h5(path, group, h, ret, NULL, NULL, &err), GF_OK);
        memcpy(ret->K, K, sizeof(double) * 36 * (size_t)ret->nt);
        assert_int_equal(gf_hydro_irf_read(path, h, &irf, &err), GF_OK);
        assert_int_equal(irf.nt, ret->nt);
        assert_int_equal(irf.normalised, normalised);
        for (int t = 0; t < ret->nt; t += 7)
            for (int q = 0; q < 36; q++)
                gf_assert_close(irf.K[(long)q * irf.nt + t], K[(long)t * 36 + q], 1e-14 * fabs(K[q]) + 1e-300);
        gf_hydro_irf_release(&irf);
        free(K);
        char figs[600];
        snprintf(figs, sizeof figs, "%s/figs%d", dir, normalised);
        char *argv[] = {"plot", path, "-o", figs, "--quiet", NULL};
        assert_int_equal(gf_cmd_plot(5, argv), 0);
        char p[700];
        snprintf(p, sizeof p, "%s/hydro_irf.png", figs);
        assert_true(png_ok(p));
        snprintf(p, sizeof p, "%s/hydro_irf_coupling.png", figs);
        assert_true(png_ok(p));
        static csv c;
        snprintf(p, sizeof p, "%s/hydro_irf.csv", figs);
        assert_int_equal(csv_read(p, &c), 0);
        assert_int_equal(c.ncol, 7);
        assert_int_equal(c.nrow, ret->nt);
        for (int i = 0; i < 6; i++)
            gf_assert_close(c.v[3][1 + i], ret->K[3 * 36 + i * 7], 1e-14 * fabs(ret->K[i * 7]) + 1e-300);
    }
    /* a K that does not belong to the table's B is refused */
    for (long k = 0; k < 36L * ret->nt; k++)
        ret->K[k] *= 1e3;
    assert_int_equal(gf_radiation_write_h5(path, GF_RADIATION_H5_DIMENSIONAL, h, ret, NULL, NULL, &err), GF_OK);
    gf_hydro_irf irf;
    gf_error e2 = {0};
    assert_int_equal(gf_hydro_irf_read(path, h, &irf, &e2), GF_EPARSE);
    assert_non_null(strstr(e2.message, "do not belong together"));
    gf_retardation_free(&ret);
    gf_hydro_free(&h);
}

static void convergence_figure(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    /* f = 2 + 0.5 h^2 on h = 0.4, 0.2, 0.1: order 2, limit 2 */
    double h[3] = {0.4, 0.2, 0.1}, f[3], z[3] = {1e-30, -2e-30, 1e-30};
    for (int k = 0; k < 3; k++)
        f[k] = 2 + 0.5 * h[k] * h[k];
    gf_fig_converged q[2] = {{"volume", "m^3", NAN, f, {0}, 0}, {"A66", "kg m^2", 1.2, z, {0}, 1}};
    gf_richardson_estimate(h, f, &q[0].rich);
    gf_richardson_estimate(h, z, &q[1].rich);
    gf_fig_written out = {0};
    gf_error err = {0};
    assert_int_equal(gf_fig_convergence(q, 2, h, 3, 2, "test", dir, "conv", "svg", &out, &err), GF_OK);
    assert_int_equal(out.n, 2);
    char p[700];
    snprintf(p, sizeof p, "%s/conv.svg", dir);
    assert_true(file_has(p, "Richardson limit 2 (order p = 2.00)"));
    assert_true(file_has(p, "GCI band"));
    assert_true(file_has(p, "effective panel size h (m)"));
    assert_true(file_has(p, "(m³)"));
    assert_true(file_has(p, "max |A66|"));
    static csv c;
    snprintf(p, sizeof p, "%s/conv.csv", dir);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 1 + 1 + 3 + 6);
    assert_int_equal(c.nrow, 2);
    for (int k = 0; k < 3; k++)
        assert_true(c.v[0][2 + k] == f[k]);
    gf_assert_close(c.v[0][6], 2.0, 1e-9);     /* extrapolated */
    gf_assert_close(c.v[0][5], 2.0, 1e-6);     /* order */
    assert_true(c.v[1][10] == 1);              /* negligible */
}

static void spectrum_with_target(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/run.h5", dir);
    gf_td_results r;
    synthetic(&r);
    gf_error err = {0};
    assert_int_equal(gf_run_h5_write(path, &r, NULL, NULL, &err), GF_OK);
    release(&r);
    gf_run_data d;
    assert_int_equal(gf_run_read(path, &d, &err), GF_OK);
    double w[50], S[50];
    for (int k = 0; k < 50; k++)
        w[k] = 0.08 * (k + 1), S[k] = exp(-(w[k] - 1.5) * (w[k] - 1.5));
    gf_fig_target t = {50, w, S, "target test"};
    const char *labels[1] = {"run"};
    gf_fig_written out = {0};
    assert_int_equal(gf_fig_runs_target(&d, labels, &t, 1, dir, GF_FIG_SPECTRUM, "svg", 5.0, &out, &err), GF_OK);
    gf_run_data_release(&d);
    assert_int_equal(out.n, 3); /* spectrum.svg, spectrum.csv, spectrum_target.csv */
    char p[700];
    snprintf(p, sizeof p, "%s/spectrum.svg", dir);
    assert_true(file_has(p, "run: target test"));
    assert_true(file_has(p, "(m² s/rad)"));
    static csv c;
    snprintf(p, sizeof p, "%s/spectrum_target.csv", dir);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 2);
    assert_int_equal(c.nrow, 50);
    for (int k = 0; k < 50; k++)
        assert_true(c.v[k][0] == w[k] && c.v[k][1] == S[k]);
    snprintf(p, sizeof p, "%s/spectrum.csv", dir);
    assert_int_equal(csv_read(p, &c), 0);
    assert_int_equal(c.ncol, 3);
    assert_true(c.nrow > 10);
}

static void failed_plot_leaves_nothing(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    double x[3] = {0, 1, 2}, y[3] = {1, 2, 3};
    gf_plot_figure f;
    memset(&f, 0, sizeof f);
    f.npanel = 1;
    f.panel[0].nseries = 1;
    f.panel[0].series[0].n = 3, f.panel[0].series[0].x = x, f.panel[0].series[0].y = y;
    char path[600];
    snprintf(path, sizeof path, "%s/missing-folder/a.png", dir);
    gf_error err = {0};
    assert_int_not_equal(gf_plot_write(&f, path, "png", &err), GF_OK);
    snprintf(path, sizeof path, "%s/a.png", dir);
    gf_error e2 = {0};
    assert_int_equal(gf_plot_write(&f, path, "jpeg", &e2), GF_EINVAL);
    assert_int_equal(access(path, F_OK), -1);
    assert_int_equal(gf_plot_write(&f, path, "png", &e2), GF_OK);
    assert_true(png_ok(path));
    /* only a.png in the folder: no temporary files */
    char cmd[800];
    snprintf(cmd, sizeof cmd, "test $(ls -A '%s' | wc -l) -eq 1", dir);
    assert_int_equal(system(cmd), 0);
}

/* A synthetic field value of wave (0 incident, 1 diffraction, 2 radiation), quantity (0
 * elevation, 1 pressure), frequency, heading or mode and point: distinct everywhere, every
 * quadrant of the phase. */
static double complex field_value(int wave, int q, int f, int r, long i)
{
    double a = 0.1 + 0.37 * wave + 0.05 * q + 0.21 * f + 0.13 * r + 0.011 * (double)i;
    return (1.0 + 1e3 * q) * a * cexp(I * (0.7 * (double)i + 1.3 * r - 2.1 * f + wave));
}

enum { FNX = 4, FNY = 3, FNP = FNX * FNY };

/* field.h5 at path on the FNX x FNY grid (kind GRID) or its points (POINTS), point 5 inside the
 * hull; 2 frequencies, 2 headings. */
static void write_field(const char *path, int kind)
{
    gf_error err = {0};
    gf_hydro *h = gf_hydro_alloc(2, 2, &err);
    assert_non_null(h);
    h->omega[0] = 0.8, h->omega[1] = 1.2, h->heading[0] = 0.0, h->heading[1] = 90.0;
    h->rho = 1025.0, h->g = 9.81, h->depth = INFINITY;
    static double xyz[FNP][3], gx[FNX] = {-3, -1, 1, 3}, gy[FNY] = {-2, 0, 2};
    static unsigned char cls[FNP];
    for (long i = 0; i < FNP; i++)
        xyz[i][0] = gx[i % FNX], xyz[i][1] = gy[i / FNX], xyz[i][2] = 0.0, cls[i] = i == 5 ? 1 : 0;
    gf_field_set set = {.kind = kind, .n = FNP, .xyz = (const double(*)[3])xyz, .cls = cls,
                        .n0 = kind == GF_FIELD_SET_GRID ? FNX : FNP, .n1 = kind == GF_FIELD_SET_GRID ? FNY : 1,
                        .axis0 = gx, .axis1 = gy};
    gf_field_h5_info info = {.hydro = h, .nset = 1, .set = &set, .hydro_path = "synthetic.h5",
                             .hydro_sha256 = "0000000000000000000000000000000000000000000000000000000000000000",
                             .command = "--grid synthetic", .no_velocity = 1};
    static double complex v[2][3][6 * FNP];
    gf_field_h5 *w = NULL;
    assert_int_equal(gf_field_h5_begin(path, &info, &w, &err), GF_OK);
    for (int f = 0; f < 2; f++) {
        for (int wave = 0; wave < 3; wave++)
            for (int q = 0; q < 2; q++)
                for (int r = 0; r < (wave == 2 ? 6 : 2); r++)
                    for (long i = 0; i < FNP; i++)
                        v[q][wave][r * FNP + i] = cls[i] ? NAN : field_value(wave, q, f, r, i);
        gf_field_values fv = {.incident_elevation = v[0][0], .incident_pressure = v[1][0],
                              .diffraction_elevation = v[0][1], .diffraction_pressure = v[1][1],
                              .radiation_elevation = v[0][2], .radiation_pressure = v[1][2]};
        assert_int_equal(gf_field_h5_write(w, 0, f, &fv, &err), GF_OK);
    }
    assert_int_equal(gf_field_h5_commit(&w, &err), GF_OK);
    gf_hydro_free(&h);
}

static void field_maps(void **state)
{
    (void)state;
    if (!gf_plot_available())
        fail_msg("gnuplot is not on PATH (the figures are drawn by it)");
    const char *dir = gf_test_tmpdir();
    char path[512], ppath[512];
    snprintf(path, sizeof path, "%s/field.h5", dir);
    snprintf(ppath, sizeof ppath, "%s/points_field.h5", dir);
    write_field(path, GF_FIELD_SET_GRID);
    write_field(ppath, GF_FIELD_SET_POINTS);
    assert_int_equal(gf_h5_file_kind(path), GF_H5_FIELD);
    assert_int_equal(gf_h5_file_kind(ppath), GF_H5_FIELD);
    gf_error err = {0};
    gf_field_file f;
    assert_int_equal(gf_field_file_read(path, &f, &err), GF_OK);
    assert_int_equal(f.kind, GF_FIELD_SET_GRID);
    assert_int_equal(f.nx, FNX);
    assert_int_equal(f.ny, FNY);
    assert_int_equal(f.nf, 2);
    assert_int_equal(f.nh, 2);
    assert_true(f.y[2] == 2.0 && f.w[1] == 1.2 && f.wave_dir[1] == 90.0);
    double amp[FNP], ph[FNP];
    const char *qn[2] = {"elevation", "pressure"};
    for (int q = 0; q < 2; q++)
        for (int wave = GF_FIG_WAVE_TOTAL; wave <= GF_FIG_WAVE_RADIATION; wave++)
            for (int fr = 0; fr < 2; fr++)
                for (int r = 0; r < (wave == GF_FIG_WAVE_RADIATION ? 6 : 2); r++) {
                    assert_int_equal(gf_fig_fieldmap_values(path, &f, qn[q], wave, fr, r, amp, ph, &err), GF_OK);
                    for (long i = 0; i < FNP; i++) {
                        double complex v = wave == GF_FIG_WAVE_TOTAL ? field_value(0, q, fr, r, i) + field_value(1, q, fr, r, i)
                                           : field_value(wave == GF_FIG_WAVE_DIFFRACTION ? 1 : 2, q, fr, r, i);
                        if (i == 5) {
                            assert_true(isnan(amp[i]) && isnan(ph[i]));
                            continue;
                        }
                        gf_assert_close(amp[i], cabs(v), 1e-13 * cabs(v));
                        gf_assert_close(ph[i], carg(v) * 180.0 / M_PI, 1e-11);
                    }
                }
    /* the choices: nearest table frequency inside the table, exact headings */
    int k = -1;
    assert_int_equal(gf_fig_field_omega(&f, 1.1, &k, &err), GF_OK);
    assert_int_equal(k, 1);
    assert_int_equal(gf_fig_field_omega(&f, 0.8, &k, &err), GF_OK);
    assert_int_equal(k, 0);
    gf_error e2 = {0};
    assert_int_equal(gf_fig_field_omega(&f, 1.3, &k, &e2), GF_EINVAL);
    assert_non_null(strstr(e2.message, "outside the field's frequencies 0.8 .. 1.2 rad/s"));
    e2 = (gf_error){0};
    assert_int_equal(gf_fig_field_omega(&f, 0.7, &k, &e2), GF_EINVAL);
    assert_int_equal(gf_fig_field_heading(&f, 450.0, &k, &err), GF_OK);
    assert_int_equal(k, 1);
    e2 = (gf_error){0};
    assert_int_equal(gf_fig_field_heading(&f, 45.0, &k, &e2), GF_EINVAL);
    assert_non_null(strstr(e2.message, "(0, 90 deg)"));
    /* one figure: its name and a PNG of two stacked maps */
    char name[256], png[800];
    gf_fig_fieldmap_name(&f, "elevation", GF_FIG_WAVE_RADIATION, 1, 3, name, sizeof name);
    assert_string_equal(name, "field_elevation_radiation_roll_w1.2");
    gf_fig_fieldmap_name(&f, "pressure", GF_FIG_WAVE_TOTAL, 0, 1, name, sizeof name);
    assert_string_equal(name, "field_pressure_total_w0.8_h90");
    gf_fig_written out = {0};
    assert_int_equal(gf_fig_fieldmap(path, &f, "pressure", GF_FIG_WAVE_TOTAL, 0, 1, dir, "png", &out, &err), GF_OK);
    assert_int_equal(out.n, 1);
    snprintf(png, sizeof png, "%s/field_pressure_total_w0.8_h90.png", dir);
    assert_string_equal(out.path[0], png);
    assert_true(png_ok(png));
    assert_int_equal(gf_fig_fieldmap(path, &f, "velocity", GF_FIG_WAVE_TOTAL, 0, 1, dir, "png", &out, &e2), GF_EINVAL);
    gf_field_file_release(&f);
    /* a field.h5 of points is read, but not drawn as a map */
    assert_int_equal(gf_field_file_read(ppath, &f, &err), GF_OK);
    assert_int_equal(f.kind, GF_FIELD_SET_POINTS);
    assert_int_equal(f.npoint, FNP);
    assert_int_equal(gf_fig_fieldmap_values(ppath, &f, "elevation", GF_FIG_WAVE_DIFFRACTION, 1, 0, amp, ph, &err), GF_OK);
    gf_assert_close(amp[7], cabs(field_value(1, 0, 1, 0, 7)), 1e-13);
    assert_int_equal(gf_fig_fieldmap(ppath, &f, "elevation", GF_FIG_WAVE_TOTAL, 0, 0, dir, "png", &out, &e2), GF_EINVAL);
    assert_int_equal(out.n, 1);
    gf_field_file_release(&f);
    /* a run.h5 is not a field.h5 */
    assert_int_equal(gf_field_file_read(png, &f, &e2), GF_EIO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(run_round_trip),
        cmocka_unit_test(run_figures),
        cmocka_unit_test(hydro_figures),
        cmocka_unit_test(hydro_tables_equal_data),
        cmocka_unit_test(irf_read_and_drawn),
        cmocka_unit_test(convergence_figure),
        cmocka_unit_test(spectrum_with_target),
        cmocka_unit_test(failed_plot_leaves_nothing),
        cmocka_unit_test(field_maps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
