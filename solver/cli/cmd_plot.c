/* gyroflume plot: figures of run.h5 and hydro.h5 files through gnuplot (postproc/figures.h). */
#include <errno.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "postproc/figures.h"
#include "postproc/plot.h"
#include "solver/io/run_read.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/io/hydro_h5.h"
#include "solver/base/json.h"

static const char usage[] =
    "usage: gyroflume plot FILE.h5 [FILE2.h5 ...] [-o DIR] [--what roll|precession|waves|spectrum|all]\n"
    "                      [--format png|svg] [--t0 S] [--json] [--quiet]\n"
    "\n"
    "Figures through gnuplot. run.h5 files (from sim, run or batch; several are overlaid, e.g.\n"
    "run_gyro_off.h5 and run.h5): roll.png (roll angle against time, with each run's mean\n"
    "amplitude), precession.png (precession angle and gimbal torque of the first gyro),\n"
    "waves.png (wave elevation at the origin), spectrum.png (roll and wave spectral densities).\n"
    "hydro.h5 files (BEMIO, from bem; several overlaid, e.g. mesh sizes): hydro_added_mass.png,\n"
    "hydro_damping.png, hydro_excitation.png: A_ii, B_ii and |X_i| against frequency per mode.\n"
    "Each figure is written to a temporary name and renamed when gnuplot succeeded; the paths\n"
    "written are printed on stdout.\n"
    "\n"
    "  -o, --output DIR      folder of the figures (default: the folder of the first file);\n"
    "                        created if missing\n"
    "  --what W              run figures to draw, a comma list of roll, precession, waves,\n"
    "                        spectrum, all (default all)\n"
    "  --format F            png (default) or svg\n"
    "  --t0 S                start of the spectra (s; default 50, or the record start if shorter)\n"
    "  --json                print {\"figures\": [paths]} as one JSON object on stdout\n"
    "  -q, --quiet           print nothing on success\n"
    "  -h, --help            print this text and exit (0)\n"
    "  --set                 not taken: plot reads result files, not cases (a usage error)\n"
    "\n"
    "exit codes: 0 success, 1 bad input (a file that is neither run.h5 nor hydro.h5, or both\n"
    "            kinds mixed), 2 usage error, 3 I/O error, 5 out of memory, 6 unsupported\n"
    "            (gnuplot not on PATH), 7 library failure (HDF5, or gnuplot failed)\n";

/* Legend label: the file name without .h5, with the folder when names repeat. */
static void make_label(const char *path, char *out, size_t n, int with_dir)
{
    char a[4096], b[4096];
    snprintf(a, sizeof a, "%s", path);
    snprintf(b, sizeof b, "%s", path);
    char *base = basename(a), *dir = basename(dirname(b));
    size_t len = strlen(base);
    if (len > 3 && strcmp(base + len - 3, ".h5") == 0)
        base[len - 3] = '\0';
    if (with_dir && strcmp(dir, ".") != 0)
        snprintf(out, n, "%s/%s", dir, base);
    else
        snprintf(out, n, "%s", base);
}

static int mkdir_one(const char *dir, gf_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", dir, strerror(errno));
    return GF_OK;
}

int gf_cmd_plot(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "plot", usage);
    const char *what_text = "all", *format = "png";
    double t0 = 50.0;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--what", &what_text, NULL),
                                     GF_CLI_OPT_TEXT("--format", &format, "png|svg"),
                                     GF_CLI_OPT_NUMBER("--t0", &t0),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.nset)
        return gf_cli_usage_error(&cli, "plot takes result files, not case keys (--set)");
    if (cli.npositional < 1)
        return gf_cli_usage_error(&cli, "give at least one run.h5 or hydro.h5");
    gf_error err = {0};
    int what = 0;
    if (gf_fig_parse_what(what_text, &what, &err))
        return gf_cli_usage_error(&cli, "%s", err.message);
    if (!gf_plot_available()) {
        GF_ERROR(&err, GF_EUNSUPPORTED, "gnuplot is not on PATH (install gnuplot-nox)");
        return gf_cli_fail(&cli, &err);
    }
    int n = cli.npositional, kind0 = -2, rc = GF_OK;
    for (int k = 0; k < n && rc == GF_OK; k++) {
        int kind = gf_h5_file_kind(cli.positional[k]);
        if (kind == GF_H5_UNREADABLE)
            rc = GF_ERROR(&err, GF_EIO, "cannot open %s as HDF5 (missing or not an HDF5 file)", cli.positional[k]);
        else if (kind == GF_H5_UNKNOWN)
            rc = GF_ERROR(&err, GF_EPARSE, "%s is neither a run.h5 (/time, /body1/motions) nor a hydro.h5 (BEMIO)",
                          cli.positional[k]);
        else if (kind0 != -2 && kind != kind0)
            rc = GF_ERROR(&err, GF_EINVAL, "%s: give either run.h5 files or hydro.h5 files, not both",
                          cli.positional[k]);
        kind0 = kind;
    }
    char dir[4096];
    if (cli.output) {
        snprintf(dir, sizeof dir, "%s", cli.output);
    } else {
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s", cli.positional[0]);
        snprintf(dir, sizeof dir, "%s", dirname(tmp));
    }
    if (rc == GF_OK)
        rc = mkdir_one(dir, &err);
    /* labels: file names, with their folder when two inputs share a file name */
    char labels[8][256];
    const char *lp[8];
    for (int k = 0; k < n; k++) {
        int dup = 0;
        char a[256], b[256];
        make_label(cli.positional[k], a, sizeof a, 0);
        for (int q = 0; q < n; q++) {
            make_label(cli.positional[q], b, sizeof b, 0);
            dup |= q != k && strcmp(a, b) == 0;
        }
        make_label(cli.positional[k], labels[k], sizeof labels[k], dup);
        lp[k] = labels[k];
    }
    gf_fig_written written = {0};
    if (rc == GF_OK && kind0 == GF_H5_RUN) {
        gf_run_data runs[8];
        int nread = 0;
        for (int k = 0; k < n && rc == GF_OK; k++) {
            rc = gf_run_read(cli.positional[k], &runs[k], &err);
            if (rc == GF_OK) {
                nread++;
                size_t len = strlen(labels[k]);
                snprintf(labels[k] + len, sizeof labels[k] - len, " (gyro %s)",
                         gf_run_gyro_active(&runs[k]) ? "on" : "off");
            }
        }
        if (rc == GF_OK)
            rc = gf_fig_runs(runs, lp, n, dir, what, format, t0, &written, &err);
        for (int k = 0; k < nread; k++)
            gf_run_data_release(&runs[k]);
    } else if (rc == GF_OK) {
        gf_hydro *h[8] = {0};
        for (int k = 0; k < n && rc == GF_OK; k++)
            rc = gf_hydro_read_h5(cli.positional[k], &h[k], &err);
        if (rc == GF_OK)
            rc = gf_fig_hydro((const gf_hydro *const *)h, lp, n, dir, format, &written, &err);
        for (int k = 0; k < n; k++)
            gf_hydro_free(&h[k]);
    }
    if (rc)
        return gf_cli_fail(&cli, &err);
    if (cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_array_begin(&j, "figures");
        for (int k = 0; k < written.n; k++)
            gf_json_string(&j, NULL, written.path[k]);
        gf_json_array_end(&j);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (!cli.quiet) {
        for (int k = 0; k < written.n; k++)
            printf("wrote %s\n", written.path[k]);
    }
    return 0;
}
