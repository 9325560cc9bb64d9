/* gyroflume run: mesh + BEM (cached hydro.h5) + time domain with the gyro off and on in the
 * same sea (same seed), and the anti-roll rate (Li et al. 2022, Eq. 14). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cases/case.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/base/json.h"
#include "solver/cli/progress.h"
#include "solver/io/run_h5.h"
#include "solver/setup/td_case.h"

#if defined(__has_include)
#if __has_include("solver/bem/bem.h")
#define GF_HAVE_BEM 1
#endif
#endif

static const char usage[] =
    "usage: gyroflume run [CASE.cfg] [-o run.h5] [--cache DIR] [--gyro-on-only] [--set key=value]...\n"
    "                     [--json] [--quiet]\n"
    "\n"
    "The whole flume for one case: the mesh and the BEM (hydro.h5, cached in DIR under a hash of\n"
    "every key that feeds them, so a sweep over waves.*, gyro.* or sim.* reuses it), then the\n"
    "time domain twice in the same sea (same seed): with the gyro off (zero spin, the paper's\n"
    "reference) and on. Prints both summaries and the anti-roll rate\n"
    "(Phi_off - Phi_on) / Phi_off on the mean roll amplitude, beside the paper's figures.\n"
    "Writes run.h5 (gyro on) and run_gyro_off.h5.\n"
    "\n"
    "  -o PATH          output of the gyro-on run (default run.h5)\n"
    "  --cache DIR      folder of the cached hydro.h5 files (default gyroflume-cache)\n"
    "  --gyro-on-only   skip the gyro-off run (no anti-roll rate)\n"
    "  --set k=v        override a case key (repeatable)\n"
    "  --json           print {\"gyro_off\": {...}, \"gyro_on\": {...}, \"anti_roll_rate\"}\n"
    "  --quiet          no progress, no notes\n";

void gf_sim_print_summary(gf_json *j, const char *key, const gf_td_summary *s);

static int run_one(const gf_cli *cli, const gf_case *c, const char *hydro, int gyro_on, const char *out,
                   double anti, gf_td_summary *sum, gf_error *err)
{
    gf_sim s;
    int rc = gf_sim_setup(c, hydro, gyro_on, &s, err);
    if (rc)
        return rc;
    gf_progress prog;
    gf_progress_begin(&prog, gyro_on ? "sim (gyro on)" : "sim (gyro off)",
                      (long)(s.params.duration / s.params.dt + 0.5), cli->quiet || cli->json);
    rc = gf_sim_run(&s, gf_progress_callback, &prog, err);
    gf_progress_end(&prog);
    if (rc == GF_OK) {
        *sum = gf_td_get_results(s.td)->summary;
        gf_run_meta meta = {gf_case_text(c), gf_case_hash(c), s.radiation, s.params.dt, anti,
                            gf_case_double(c, "sim.field_every"), {0}, s.params.ramp_s};
        gf_case_doubles(c, "sim.field_grid", meta.field_grid, 6);
        rc = gf_run_h5_write(out, gf_td_get_results(s.td), s.waves, &meta, err);
    }
    gf_sim_release(&s);
    return rc;
}

/* One cell of the side-by-side table: the number, or "-" for a run that was not made. */
static const char *table_cell(char buf[32], int ran, const char *format, double value)
{
    if (!ran)
        return "-";
    snprintf(buf, 32, format, value);
    return buf;
}

int gf_cmd_run(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "run", usage);
    const char *cache = "gyroflume-cache";
    int on_only = 0;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--cache", &cache, NULL),
                                     GF_CLI_OPT_FLAG("--gyro-on-only", &on_only), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    gf_error err = {0};
    gf_case *c = NULL;
    const char *input = cli.npositional ? cli.positional[0] : NULL; /* the case as given, for members */
    int rc_case = gf_cli_open_case(&cli, &c, &err);
    if (rc_case)
        return rc_case;
    int rc = GF_OK;
    char key[65], hydro[4096];
    const char *given = gf_case_string(c, "sim.hydro");
    if (*given) {
        /* The case names its hydro.h5 (or the analytic model): no mesh, no BEM. */
        snprintf(hydro, sizeof hydro, "%s", given);
    } else {
        rc = gf_hydro_cache_key(c, key, &err);
        if (rc == GF_OK) {
            if (mkdir(cache, 0777) != 0 && errno != EEXIST)
                rc = GF_ERROR(&err, GF_EIO, "cannot create the cache folder %s", cache);
            snprintf(hydro, sizeof hydro, "%s/hydro-%.16s.h5", cache, key);
        }
        if (rc == GF_OK && access(hydro, R_OK) == 0) {
            if (!cli.quiet && !cli.json)
                fprintf(stderr, "gyroflume run: hydro.h5 reused (cache %s)\n", hydro);
        } else if (rc == GF_OK) {
#ifdef GF_HAVE_BEM
            /* gyroflume bem with the same case and overrides, into the cache. */
            char *bargv[10 + 2 * GF_CLI_SET_MAX];
            /* gyroflume bem places the CoG by the case's ship.gm_t as gyroflume mesh does */
            int n = 0;
            bargv[n++] = "bem";
            if (input)
                bargv[n++] = (char *)input;
            bargv[n++] = "-o";
            bargv[n++] = hydro;
            bargv[n++] = "--quiet";
            for (int k = 0; k < cli.nset; k++) {
                bargv[n++] = "--set";
                bargv[n++] = (char *)cli.set[k];
            }
            bargv[n] = NULL;
            if (rc == GF_OK) {
                if (!cli.quiet && !cli.json)
                    fprintf(stderr, "gyroflume run: BEM for this hull (cache %s)\n", hydro);
                int code = gf_cmd_bem(n, bargv);
                if (code != 0)
                    rc = GF_ERROR(&err, GF_EINVAL, "the BEM stage failed (gyroflume bem exit code %d, message above)",
                                  code);
            }
#else
            rc = GF_ERROR(&err, GF_EUNSUPPORTED,
                          "no cached %s and this build has no BEM (solver/bem.h); give sim.hydro = a hydro.h5", hydro);
#endif
        }
    }
    const char *out = cli.output ? cli.output : "run.h5";
    char out_off[4200];
    size_t len = strlen(out);
    if (len > 3 && strcmp(out + len - 3, ".h5") == 0)
        snprintf(out_off, sizeof out_off, "%.*s_gyro_off.h5", (int)(len - 3), out);
    else
        snprintf(out_off, sizeof out_off, "%s_gyro_off", out);
    gf_td_summary off = {0}, on = {0};
    if (rc == GF_OK && !on_only)
        rc = run_one(&cli, c, hydro, 0, out_off, NAN, &off, &err);
    double anti = NAN;
    if (rc == GF_OK) {
        /* anti-roll rate of the pair goes into the gyro-on file's summary */
        rc = run_one(&cli, c, hydro, 1, out, NAN, &on, &err);
        if (rc == GF_OK && !on_only && off.roll_mean_amplitude_deg > 0.0) {
            anti = (off.roll_mean_amplitude_deg - on.roll_mean_amplitude_deg) / off.roll_mean_amplitude_deg;
            gf_case *cc = c;
            (void)cc;
        }
    }
    if (rc == GF_OK) {
        if (cli.json) {
            gf_json j;
            gf_json_init(&j, stdout, 1);
            gf_json_object_begin(&j, NULL);
            if (!on_only)
                gf_sim_print_summary(&j, "gyro_off", &off);
            gf_sim_print_summary(&j, "gyro_on", &on);
            gf_json_number(&j, "anti_roll_rate", anti);
            gf_json_object_end(&j);
            gf_json_finish(&j);
        } else if (!cli.quiet) {
            /* the gyro-off column is "-" when that run was skipped (--gyro-on-only) */
            char b[4][32];
            const int off_ran = !on_only;
            printf("                              gyro off    gyro on   | paper CFD (Sec. 5)  sea trial\n");
            printf("mean roll amplitude (deg)   %9s  %9.3f   |   8.1 / 2.9           7.82 (off)\n",
                   table_cell(b[0], off_ran, "%.3f", off.roll_mean_amplitude_deg), on.roll_mean_amplitude_deg);
            printf("significant roll (deg)      %9s  %9.3f\n",
                   table_cell(b[1], off_ran, "%.3f", off.roll_significant_amplitude_deg), on.roll_significant_amplitude_deg);
            printf("RMS roll (deg)              %9s  %9.3f\n", table_cell(b[2], off_ran, "%.3f", off.roll_rms_deg),
                   on.roll_rms_deg);
            printf("max precession (deg)        %9s  %9.3f\n", "-", on.precession_max_deg);
            printf("RMS gimbal torque (N m)     %9s  %9.4g\n", "-", on.gimbal_torque_rms);
            printf("measured Hs (m)             %9s  %9.3f\n", table_cell(b[3], off_ran, "%.3f", off.wave_hs_measured),
                   on.wave_hs_measured);
            if (off_ran)
                printf("anti-roll rate              %9.1f %%               |  64.2 %%\n", 100 * anti);
            else
                printf("anti-roll rate              %9s                 |  64.2 %%\n", "-");
            printf("(the paper's figures: Li et al. 2022, PM Hs 1.5 m, T 4.0 s, beam seas, 2000 r/min)\n");
        }
    }
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
