/* run.h5 reader (solver/io/run_read.h) against the writer of solver/io/run_h5.h on a synthetic
 * record, and figures through gnuplot (postproc/plot.h, figures.h, gyroflume plot): non-empty
 * PNG files for a small run and for a hydro table; nothing left behind on failure. */
#include "tests/support/test_support.h"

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
#include "solver/io/hydro_h5.h"
#include "solver/io/run_h5.h"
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
    /* bad --what is a usage error */
    char *argv3[] = {"plot", path, "--what", "rol", "--quiet", NULL};
    assert_int_equal(gf_cmd_plot(5, argv3), GF_EXIT_USAGE);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(run_round_trip),
        cmocka_unit_test(run_figures),
        cmocka_unit_test(hydro_figures),
        cmocka_unit_test(failed_plot_leaves_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
