/* gyroflume run: mesh + BEM (cached hydro.h5) + time domain with the gyro off and on in the
 * same sea (same seed), and the anti-roll rate (Li et al. 2022, Eq. 14). */
#include <stdio.h>

#include "cases/case.h"
#include "solver/base/json.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/cli/progress.h"
#include "solver/cli/results.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume run [CASE.cfg] [-o run.h5] [--cache DIR] [--gyro-on-only] [--set key=value]...\n"
    "                     [--json] [--quiet]\n"
    "\n"
    "The whole flume for one case: the mesh and the BEM (hydro.h5, cached in DIR under a hash of\n"
    "every key that feeds them, so a sweep over waves.*, gyro.* or sim.* reuses it), then the\n"
    "time domain twice in the same sea (same seed): with the gyro off (zero spin, the paper's\n"
    "reference) and on. Prints on stdout both summaries and the anti-roll rate\n"
    "(Phi_off - Phi_on) / Phi_off on the mean roll amplitude, beside the paper's figures, then\n"
    "what ours rest on: the 95 % confidence intervals of the roll amplitudes, the roll cycles\n"
    "after sim.transient (a note on stderr below 50), the sea, the durations and the hydro.h5.\n"
    "Writes run.h5 (gyro on) and run_gyro_off.h5 beside it (-o NAME.h5: NAME_gyro_off.h5; and\n"
    "their .xmf with sim.field_every), and DIR/hydro-<hash>.h5 when the cache has no hydro.h5 for\n"
    "the hull yet. Without CASE, the default case cases/tug.cfg. Progress and the cache note go\n"
    "to stderr.\n"
    "\n"
    "  -o, --output PATH     output of the gyro-on run (default ./run.h5)\n"
    "  --cache DIR           folder of the cached hydro.h5 files (default ./gyroflume-cache)\n"
    "  --gyro-on-only        skip the gyro-off run (no anti-roll rate, no run_gyro_off.h5)\n"
    "  --set key=value       override a case key (repeatable)\n"
    "  --json                print {\"gyro_off\": {...}, \"gyro_on\": {...}, \"anti_roll_rate\", \"files\"\n"
    "                        (every file read and written, the hydro.h5 with its cache key), \"sea\",\n"
    "                        \"duration_s\", \"notes\"} as one JSON object on stdout\n"
    "  -q, --quiet           no progress, no notes\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory, 6 unsupported, 7 library failure (HDF5, Gmsh, UMFPACK, LAPACK),\n"
    "            70 internal error\n";

/* One cell of the side-by-side table: the number, or "-" for a run that was not made. */
static const char *table_cell(char buf[32], int ran, const char *format, double value)
{
    if (!ran)
        return "-";
    snprintf(buf, 32, format, value);
    return buf;
}

/* The side-by-side table of both runs beside the paper's figures. */
static void print_table(const gf_pipeline_run_result *r, int on_only)
{
    /* the gyro-off column is "-" when that run was skipped (--gyro-on-only) */
    char b[4][32];
    const int off_ran = !on_only;
    printf("                              gyro off    gyro on   | paper CFD (Sec. 5)  sea trial\n");
    printf("mean roll amplitude (deg)   %9s  %9.3f   |   8.1 / 2.9           7.82 (off)\n",
           table_cell(b[0], off_ran, "%.3f", r->off.roll_mean_amplitude_deg), r->on.roll_mean_amplitude_deg);
    printf("significant roll (deg)      %9s  %9.3f\n",
           table_cell(b[1], off_ran, "%.3f", r->off.roll_significant_amplitude_deg), r->on.roll_significant_amplitude_deg);
    printf("RMS roll (deg)              %9s  %9.3f\n", table_cell(b[2], off_ran, "%.3f", r->off.roll_rms_deg),
           r->on.roll_rms_deg);
    printf("max precession (deg)        %9s  %9.3f\n", "-", r->on.precession_max_deg);
    printf("RMS gimbal torque (N m)     %9s  %9.4g\n", "-", r->on.gimbal_torque_rms);
    printf("measured Hs (m)             %9s  %9.3f\n", table_cell(b[3], off_ran, "%.3f", r->off.wave_hs_measured),
           r->on.wave_hs_measured);
    if (off_ran)
        printf("anti-roll rate              %9.1f %%               |  64.2 %%\n", 100 * r->anti_roll_rate);
    else
        printf("anti-roll rate              %9s                 |  64.2 %%\n", "-");
    printf("(the paper's figures: Li et al. 2022, PM Hs 1.5 m, T 4.0 s, beam seas, 2000 r/min)\n");
    /* what our figures rest on: their intervals, the cycles, the sea, the durations, the hydro.h5 */
    const gf_td_summary *run[2] = {off_ran ? &r->off : NULL, &r->on};
    const char *name[2] = {"gyro off", "gyro on"};
    const char *what[2] = {"mean roll amplitude", "significant roll"};
    for (int q = 0; q < 2; q++) {
        printf("95 %% CI of the %s (deg):", what[q]);
        for (int k = 0; k < 2; k++) {
            if (!run[k])
                continue;
            const double *ci = q ? run[k]->roll_significant_amplitude_ci_deg : run[k]->roll_mean_amplitude_ci_deg;
            printf("%s %.2f to %.2f (%s)", k && run[0] ? "," : "", ci[0], ci[1], name[k]);
        }
        printf("\n");
    }
    printf("roll cycles in the window:");
    for (int k = 0; k < 2; k++)
        if (run[k])
            printf("%s %d (%s)", k && run[0] ? "," : "", run[k]->ncycles, name[k]);
    printf(", in the %.6g s after the %.6g s transient of %.6g s runs\n", r->on.record_s, r->on.transient_s,
           r->duration_s);
    printf("our sea: %s Hs %.6g m, Tp %.6g s, heading %.6g deg; hydro.h5 %s (%s)\n", r->sea.spectrum, r->sea.hs,
           r->sea.tp, r->sea.heading, r->hydro.path, gf_pipeline_hydro_source_name(r->hydro.source));
}

/* The bars of the two runs, and a note on stderr when the hydro.h5 comes from the cache or is
 * computed into it (unless quiet). */
typedef struct run_monitor {
    gf_progress_stages bars; /* first: gf_progress_stage takes this struct as its user */
    int quiet;
} run_monitor;

static void run_stage(void *user, gf_pipeline_stage stage, long total, const char *detail)
{
    run_monitor *m = user;
    if (!m->quiet && stage == GF_PIPELINE_HYDRO_CACHED)
        fprintf(stderr, "gyroflume run: hydro.h5 reused (cache %s)\n", detail);
    if (!m->quiet && stage == GF_PIPELINE_HYDRO_COMPUTE)
        fprintf(stderr, "gyroflume run: BEM for this hull (cache %s)\n", detail);
    gf_progress_stage(&m->bars, stage, total, detail);
}

int gf_cmd_run(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "run", usage);
    gf_pipeline_run_options o;
    gf_pipeline_run_options_init(&o);
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--cache", &o.cache_dir, NULL),
                                     GF_CLI_OPT_FLAG("--gyro-on-only", &o.gyro_on_only), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    gf_error err = {0};
    gf_case *c = NULL;
    int rc_case = gf_cli_open_case(&cli, &c, &err);
    if (rc_case)
        return rc_case;
    if (cli.output)
        o.output = cli.output;
    run_monitor mon = {.quiet = cli.quiet || cli.json};
    gf_progress_stages_init(&mon.bars, cli.quiet || cli.json);
    mon.bars.label[GF_PIPELINE_SIM_GYRO_OFF] = "sim (gyro off)";
    mon.bars.label[GF_PIPELINE_SIM_GYRO_ON] = "sim (gyro on)";
    mon.bars.label[GF_PIPELINE_FIELD_FRAMES] = "field frames";
    o.monitor = (gf_pipeline_monitor){run_stage, gf_progress_stage_update, &mon};
    gf_pipeline_run_result r;
    int rc = gf_pipeline_run(c, &o, &r, &err);
    gf_progress_stages_end(&mon.bars);
    if (rc == GF_OK) {
        gf_result_notes notes;
        gf_result_notes_run(&r, o.gyro_on_only, &notes);
        for (int k = 0; k < notes.n; k++)
            gf_cli_note(&cli, "%s", notes.text[k]);
    }
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_cli_json_run(&j, c, &r, o.output, o.gyro_on_only, 0);
        gf_cli_json_end(&cli, &j);
    } else if (rc == GF_OK && !cli.quiet) {
        print_table(&r, o.gyro_on_only);
    }
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
