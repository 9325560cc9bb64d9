/* gyroflume plot: figures of run.h5, hydro.h5 and field.h5 files through gnuplot (postproc/figures.h). */
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cases/case.h"
#include "postproc/figures.h"
#include "postproc/plot.h"
#include "solver/io/run_read.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"
#include "solver/io/hydro_irf.h"
#include "solver/base/json.h"
#include "solver/td/waves.h"

static const char usage[] =
    "usage: gyroflume plot FILE.h5 [FILE2.h5 ...] [-o DIR] [--what roll|precession|waves|spectrum|all|field]\n"
    "                      [--format png|svg] [--t0 S] [--frame T] [--animate] [--json] [--quiet]\n"
    "       gyroflume plot FIELD.h5 [-o DIR] [--quantity elevation|pressure] [--omega W[,W...]]\n"
    "                      [--heading B[,B...]] [--format png|svg] [--json] [--quiet]\n"
    "\n"
    "Figures through gnuplot, each with a CSV table of the numbers it draws beside it (same name,\n"
    ".csv; with several files a first column \"source\" names the file of each row).\n"
    "run.h5 files (from sim, run or batch; several are overlaid, e.g. run_gyro_off.h5 and run.h5):\n"
    "  roll        roll angle against time, with each run's mean amplitude\n"
    "  precession  precession angle and gimbal torque of the first gyro\n"
    "  waves       wave elevation at the origin\n"
    "  spectrum    roll and wave spectral densities of the record after --t0, with the target\n"
    "              spectrum of the sea (waves.spectrum, H_s and T_p recorded in run.h5) dashed\n"
    "              over the measured one (spectrum_target.csv)\n"
    "  field       (not part of all; one run.h5 written with sim.field_every > 0) field.png: the\n"
    "              free-surface elevation of the frame nearest --frame T (default the last) as\n"
    "              a colour map with the hull's waterline moved by the frame's pose (when the\n"
    "              run has /field/hull), field.csv its x, y, elevation; with --animate also every\n"
    "              frame as field_NNNN.png on one colour scale (NNNN the frame index; the paths\n"
    "              printed and in --json are the first 48 files written)\n"
    "hydro.h5 files (BEMIO, from bem; several overlaid, e.g. mesh sizes), 2 x 3 panels per mode:\n"
    "  hydro_added_mass           A_ii(w), A_ii(inf) dashed, A_ii(0) a mark at w = 0 (rows w = 0\n"
    "                             and w = inf of the CSV)\n"
    "  hydro_damping              B_ii(w)\n"
    "  hydro_coupling_added_mass  A_ij and A_ji of sway-roll-yaw (24, 26, 46) and surge-heave-\n"
    "  hydro_coupling_damping     pitch (13, 15, 35); B_ij, B_ji the same\n"
    "  hydro_excitation           |X_i(w)| per heading\n"
    "  hydro_rao_amplitude        |RAO_i(w)| per heading (m/m, deg/m), when the file has RAOs\n"
    "  hydro_rao_phase            RAO phase (deg, unwrapped along w)\n"
    "  hydro_irf, hydro_irf_coupling  radiation impulse response K_ij(t), when the file has it\n"
    "field.h5 files (from gyroflume field, a z = 0 grid), one figure per frequency and wave, the\n"
    "amplitude (m per m of wave amplitude, per m/s or rad/s of the mode; Pa per ... for pressure)\n"
    "over the phase (deg, exp(+i w t)) on the grid, points not in the water (the hull) grey:\n"
    "  field_Q_total_wW_hH.png        incident + diffracted wave of heading H (deg)\n"
    "  field_Q_diffraction_wW_hH.png  diffracted wave of heading H\n"
    "  field_Q_radiation_MODE_wW.png  radiated wave of MODE (surge, sway, heave, roll, pitch, yaw)\n"
    "  (Q the quantity, W the frequency in rad/s and H as %g; no CSV beside them: the numbers are\n"
    "  the file's). A field.h5 of --points is refused (1; its values are in the file), a --slice\n"
    "  in it is not drawn; every choice is checked before anything is written.\n"
    "A coefficient below 1e-9 of the largest of its kind (rotations scaled by V^(1/3)) is drawn\n"
    "as zero and labelled negligible; its CSV column keeps the file's values.\n"
    "Each file is written to a temporary name and renamed when it is complete; the paths written\n"
    "are printed on stdout.\n"
    "\n"
    "  -o, --output DIR      folder of the figures (default: the folder of the first file);\n"
    "                        created if missing\n"
    "  --what W              run figures to draw, a comma list of roll, precession, waves,\n"
    "                        spectrum, all (default all)\n"
    "  --format F            png (default) or svg\n"
    "  --t0 S                start of the spectra (s; default 50, or the record start if shorter)\n"
    "  --frame T             time of the field snapshot (s; default the last frame)\n"
    "  --animate             with --what field: every frame of the field as well\n"
    "  --quantity Q          field.h5: elevation (default) or pressure\n"
    "  --omega W[,W...]      field.h5: the table frequencies nearest to W (rad/s; default all);\n"
    "                        a W outside the table's range is refused (1)\n"
    "  --heading B[,B...]    field.h5: headings of the table (deg; default all); another is\n"
    "                        refused (1)\n"
    "  --json                print {\"figures\": [paths of the figures and tables]} as one JSON\n"
    "                        object on stdout\n"
    "  -q, --quiet           print nothing on success\n"
    "  -h, --help            print this text and exit (0)\n"
    "  --set                 not taken: plot reads result files, not cases (a usage error)\n"
    "\n"
    "exit codes: 0 success, 1 bad input (a file that is neither run.h5, hydro.h5 nor field.h5,\n"
    "            kinds mixed, a field.h5 of points, --omega or --heading not in the table),\n"
    "            2 usage error, 3 I/O error, 5 out of memory, 6 unsupported (gnuplot not on\n"
    "            PATH), 7 library failure (HDF5, or gnuplot failed)\n";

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

/* The target spectrum of run r's sea on a grid up to 4 rad/s (the spectra's range), from the
 * spectrum, H_s and T_p recorded in run.h5 and the JONSWAP gamma of its case text. No target
 * (t->n = 0) for a regular wave or a run without its sea. */
enum { TARGET_N = 400 };
static void run_target(const gf_run_data *r, gf_fig_target *t, double *omega, double *S)
{
    memset(t, 0, sizeof *t);
    const gf_wave_spectrum *sp = gf_wave_spectrum_find(r->wave_spectrum);
    if (sp == NULL || !(r->wave_hs_target > 0) || !(r->wave_tp > 0))
        return;
    gf_spectrum_params p = {.hs = r->wave_hs_target, .tp = r->wave_tp, .gamma = 3.3};
    gf_error e = {0};
    gf_case *c = gf_case_alloc(&e);
    if (c && gf_case_load_string(c, r->case_text, "run.h5 case_text", &e) == GF_OK)
        p.gamma = gf_case_double(c, "waves.gamma");
    gf_case_free(&c);
    gf_spectrum_prepare(sp, &p);
    for (int k = 0; k < TARGET_N; k++) {
        omega[k] = 4.0 * (k + 1) / TARGET_N;
        S[k] = sp->density(&p, omega[k]);
    }
    t->n = TARGET_N, t->omega = omega, t->S = S;
    if (strcmp(sp->name, "jonswap") == 0)
        snprintf(t->label, sizeof t->label, "target JONSWAP H_s %g m, T_p %g s, γ %g", p.hs, p.tp, p.gamma);
    else
        snprintf(t->label, sizeof t->label, "target Pierson-Moskowitz H_s %g m, T_p %g s", p.hs, p.tp);
}

static int mkdir_one(const char *dir, gf_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", dir, strerror(errno));
    return GF_OK;
}

/* A comma list of numbers into v[cap]; their count, or -1 when an item is not a finite number. */
static int number_list(const char *text, double *v, int cap)
{
    int n = 0;
    const char *p = text;
    while (*p) {
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno || !isfinite(x) || (*end && *end != ',') || n == cap)
            return -1;
        v[n++] = x;
        p = *end ? end + 1 : end;
    }
    return n;
}

/* The paths written, without the cap of gf_fig_written. */
typedef struct path_list {
    int n, cap;
    char **path; /* [n] */
} path_list;

static int path_list_add(path_list *l, const gf_fig_written *w, gf_error *err)
{
    for (int k = 0; k < w->n; k++) {
        if (l->n == l->cap) {
            int cap = l->cap ? 2 * l->cap : 64;
            char **p = realloc(l->path, sizeof *p * (size_t)cap);
            if (p == NULL)
                return GF_ERROR(err, GF_ENOMEM, "no memory");
            l->path = p, l->cap = cap;
        }
        if ((l->path[l->n] = strdup(w->path[k])) == NULL)
            return GF_ERROR(err, GF_ENOMEM, "no memory");
        l->n++;
    }
    return GF_OK;
}

static void path_list_free(path_list *l)
{
    for (int k = 0; k < l->n; k++)
        free(l->path[k]);
    free(l->path);
    memset(l, 0, sizeof *l);
}

enum { FIELD_PICK_MAX = 256 };

/* The maps of one field.h5 (postproc/figures.h gf_fig_fieldmap): every choice is checked before
 * the first figure is drawn. */
static int plot_field(const char *path, const char *dir, const char *format, const char *quantity,
                      const char *omega_text, const char *heading_text, path_list *list, gf_error *err)
{
    gf_field_file f;
    int rc = gf_field_file_read(path, &f, err);
    if (rc)
        return rc;
    /* the chosen frequency and heading indices: all of the file's, or at most FIELD_PICK_MAX asked */
    int nfs = 0, nhs = 0;
    int *fsel = malloc(sizeof *fsel * (size_t)(f.nf + FIELD_PICK_MAX));
    int *hsel = malloc(sizeof *hsel * (size_t)(f.nh + FIELD_PICK_MAX));
    double v[FIELD_PICK_MAX];
    if (!fsel || !hsel)
        rc = GF_ERROR(err, GF_ENOMEM, "no memory");
    if (rc == GF_OK && f.kind != GF_FIELD_SET_GRID)
        rc = GF_ERROR(err, GF_EINVAL,
                      "%s holds the points of a file (/points/xyz), not a z = 0 grid: plot draws the maps of a "
                      "grid (gyroflume field --grid); the points' values are in the file",
                      path);
    if (rc == GF_OK && omega_text) {
        nfs = number_list(omega_text, v, FIELD_PICK_MAX);
        if (nfs < 1)
            rc = GF_ERROR(err, GF_EINVAL, "--omega '%s': expected a comma list of at most %d frequencies (rad/s)",
                          omega_text, FIELD_PICK_MAX);
        for (int k = 0; rc == GF_OK && k < nfs; k++)
            rc = gf_fig_field_omega(&f, v[k], &fsel[k], err);
    } else if (rc == GF_OK) {
        for (int k = 0; k < f.nf; k++)
            fsel[nfs++] = k;
    }
    if (rc == GF_OK && heading_text) {
        nhs = number_list(heading_text, v, FIELD_PICK_MAX);
        if (nhs < 1)
            rc = GF_ERROR(err, GF_EINVAL, "--heading '%s': expected a comma list of at most %d headings (deg)",
                          heading_text, FIELD_PICK_MAX);
        for (int k = 0; rc == GF_OK && k < nhs; k++)
            rc = gf_fig_field_heading(&f, v[k], &hsel[k], err);
    } else if (rc == GF_OK) {
        for (int k = 0; k < f.nh; k++)
            hsel[nhs++] = k;
    }
    /* a frequency asked twice (two W nearest to the same table value) is drawn once */
    for (int a = 0; rc == GF_OK && a < nfs; a++)
        for (int b = 0; b < a; b++)
            if (fsel[b] == fsel[a]) {
                fsel[a--] = fsel[--nfs];
                break;
            }
    if (rc == GF_OK)
        rc = mkdir_one(dir, err);
    for (int a = 0; a < nfs && rc == GF_OK; a++) {
        for (int wave = GF_FIG_WAVE_TOTAL; wave <= GF_FIG_WAVE_RADIATION && rc == GF_OK; wave++) {
            int nidx = wave == GF_FIG_WAVE_RADIATION ? 6 : nhs;
            for (int q = 0; q < nidx && rc == GF_OK; q++) {
                gf_fig_written one = {0};
                rc = gf_fig_fieldmap(path, &f, quantity, wave, fsel[a], wave == GF_FIG_WAVE_RADIATION ? q : hsel[q],
                                     dir, format, &one, err);
                if (rc == GF_OK)
                    rc = path_list_add(list, &one, err);
            }
        }
    }
    free(fsel);
    free(hsel);
    gf_field_file_release(&f);
    return rc;
}

int gf_cmd_plot(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "plot", usage);
    const char *what_text = "all", *format = "png";
    double t0 = 50.0, frame = NAN;
    int animate = 0;
    const char *quantity = NULL, *omega_text = NULL, *heading_text = NULL;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--what", &what_text, NULL),
                                     GF_CLI_OPT_TEXT("--quantity", &quantity, "elevation|pressure"),
                                     GF_CLI_OPT_TEXT("--omega", &omega_text, NULL),
                                     GF_CLI_OPT_TEXT("--heading", &heading_text, NULL),
                                     GF_CLI_OPT_TEXT("--format", &format, "png|svg"),
                                     GF_CLI_OPT_NUMBER("--t0", &t0),
                                     GF_CLI_OPT_NUMBER("--frame", &frame),
                                     GF_CLI_OPT_FLAG("--animate", &animate),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.nset)
        return gf_cli_usage_error(&cli, "plot takes result files, not case keys (--set)");
    if (cli.npositional < 1)
        return gf_cli_usage_error(&cli, "give at least one run.h5, hydro.h5 or field.h5");
    if (cli.npositional > 8)
        return gf_cli_usage_error(&cli, "at most 8 files are overlaid (%d given)", cli.npositional);
    gf_error err = {0};
    int what = 0;
    if (gf_fig_parse_what(what_text, &what, &err))
        return gf_cli_value_error(&cli, "%s", err.message);
    if (animate && !(what & GF_FIG_FIELD))
        return gf_cli_usage_error(&cli, "--animate draws the field's frames: give --what field");
    if ((what & GF_FIG_FIELD) && cli.npositional != 1)
        return gf_cli_usage_error(&cli, "--what field draws one run.h5 (%d given)", cli.npositional);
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
            rc = GF_ERROR(&err, GF_EPARSE,
                          "%s is neither a run.h5 (/time, /body1/motions), a hydro.h5 (BEMIO) nor a field.h5 "
                          "(/w, /wave_dir, /class, /provenance/hydro_sha256)",
                          cli.positional[k]);
        else if (kind0 != -2 && kind != kind0)
            rc = GF_ERROR(&err, GF_EINVAL, "%s: give files of one kind (run.h5, hydro.h5 or field.h5), not a mix",
                          cli.positional[k]);
        kind0 = kind;
    }
    int field_opts = quantity || omega_text || heading_text;
    if (rc == GF_OK && kind0 == GF_H5_FIELD && n != 1)
        return gf_cli_usage_error(&cli, "plot draws one field.h5 at a time (%d files given)", n);
    if (rc == GF_OK && kind0 == GF_H5_FIELD && (animate || !isnan(frame) || strcmp(what_text, "all") != 0))
        return gf_cli_usage_error(&cli, "--what, --frame and --animate draw run.h5 files, not a field.h5");
    if (rc == GF_OK && kind0 != GF_H5_FIELD && field_opts)
        return gf_cli_usage_error(&cli, "--quantity, --omega and --heading draw a field.h5 (from gyroflume field)");
    char dir[4096];
    if (cli.output) {
        snprintf(dir, sizeof dir, "%s", cli.output);
    } else {
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s", cli.positional[0]);
        snprintf(dir, sizeof dir, "%s", dirname(tmp));
    }
    if (rc == GF_OK && kind0 != GF_H5_FIELD) /* plot_field checks its choices first */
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
    path_list list = {0};
    if (rc == GF_OK && kind0 == GF_H5_FIELD) {
        rc = plot_field(cli.positional[0], dir, format, quantity ? quantity : "elevation", omega_text, heading_text,
                        &list, &err);
    } else if (rc == GF_OK && kind0 == GF_H5_RUN) {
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
        gf_fig_target targets[8];
        double *grid = malloc(sizeof(double) * 2 * TARGET_N * (size_t)n);
        if (rc == GF_OK && grid == NULL)
            rc = GF_ERROR(&err, GF_ENOMEM, "no memory");
        for (int k = 0; k < n && rc == GF_OK; k++) {
            run_target(&runs[k], &targets[k], grid + 2L * TARGET_N * k, grid + 2L * TARGET_N * k + TARGET_N);
            /* runs in the same sea (gyro off and on) draw its target once */
            for (int q = 0; q < k && targets[k].n; q++)
                if (targets[q].n && strcmp(targets[q].label, targets[k].label) == 0)
                    targets[k].n = 0;
        }
        if (rc == GF_OK && (what & GF_FIG_ALL))
            rc = gf_fig_runs_target(runs, lp, targets, n, dir, what & GF_FIG_ALL, format, t0, &written, &err);
        if (rc == GF_OK && (what & GF_FIG_FIELD))
            rc = gf_fig_field(cli.positional[0], dir, format, frame, animate, &written, &err);
        free(grid);
        for (int k = 0; k < nread; k++)
            gf_run_data_release(&runs[k]);
    } else if (rc == GF_OK && (what & GF_FIG_FIELD)) {
        rc = GF_ERROR(&err, GF_EINVAL, "%s: --what field draws a run.h5, not a hydro.h5", cli.positional[0]);
    } else if (rc == GF_OK) {
        gf_hydro *h[8] = {0};
        gf_hydro_irf irf[8];
        const gf_hydro_irf *ip[8];
        memset(irf, 0, sizeof irf);
        for (int k = 0; k < n && rc == GF_OK; k++) {
            rc = gf_hydro_read_h5(cli.positional[k], &h[k], &err);
            if (rc == GF_OK)
                rc = gf_hydro_irf_read(cli.positional[k], h[k], &irf[k], &err);
            ip[k] = &irf[k];
        }
        if (rc == GF_OK)
            rc = gf_fig_hydro_irf((const gf_hydro *const *)h, ip, lp, n, dir, format, &written, &err);
        for (int k = 0; k < n; k++) {
            gf_hydro_free(&h[k]);
            gf_hydro_irf_release(&irf[k]);
        }
    }
    if (rc == GF_OK && kind0 != GF_H5_FIELD)
        rc = path_list_add(&list, &written, &err);
    if (rc) {
        path_list_free(&list);
        return gf_cli_fail(&cli, &err);
    }
    if (cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_array_begin(&j, "figures");
        for (int k = 0; k < list.n; k++)
            gf_json_string(&j, NULL, list.path[k]);
        gf_json_array_end(&j);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (!cli.quiet) {
        for (int k = 0; k < list.n; k++)
            printf("wrote %s\n", list.path[k]);
    }
    path_list_free(&list);
    return 0;
}
