/* gyroflume sim: one time-domain run of a case; writes run.h5 and prints the statistics. */
#include <math.h>
#include <stdio.h>

#include "cases/case.h"
#include "solver/base/json.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/cli/progress.h"
#include "solver/cli/results.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume sim [CASE.cfg] [-o run.h5] [--cache DIR] [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Integrates Cummins' equation for the ship (and its gyros) in the case's sea (waves.*) for\n"
    "sim.duration seconds with step sim.dt, writes the time series and the summary to run.h5\n"
    "(default ./run.h5; run.xmf beside it when sim.field_every > 0) and prints the statistics on\n"
    "stdout. The hydrodynamic coefficients come from sim.hydro (a hydro.h5, a WAMIT .out, or\n"
    "\"analytic\" for the closed-form test model); without it, from the case's hydro.h5 in the\n"
    "cache, as `gyroflume run` finds it (computed there by the mesh and the BEM when missing).\n"
    "The statistics are over t >= sim.transient, with their 95 % confidence intervals and the\n"
    "roll cycles they rest on (a note on stderr below 50). Without CASE, the default case\n"
    "cases/tug.cfg. A progress bar and notes go to stderr.\n"
    "\n"
    "  -o, --output PATH     output file (written to a temporary name and renamed on success)\n"
    "  --cache DIR           folder of the cached hydro.h5 files (default ./gyroflume-cache, as run's)\n"
    "  --set key=value       override a case key (repeatable), e.g. --set sim.duration=100\n"
    "  --json                print {\"roll_mean_amplitude_deg\", \"roll_significant_amplitude_deg\",\n"
    "                        \"roll_rms_deg\", \"precession_max_deg\", \"gimbal_torque_rms\",\n"
    "                        \"wave_hs_measured\", \"wall_s\", \"transient_s\", \"record_s\", \"roll_cycles\",\n"
    "                        \"npeaks\", \"roll_mean_amplitude_ci95_deg\", ..., \"statistics\", \"files\"\n"
    "                        (every file read and written, the hydro.h5 with its cache key), \"sea\",\n"
    "                        \"duration_s\", \"notes\"} as one JSON object on stdout\n"
    "  -q, --quiet           no progress bar, no notes on stderr\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory, 6 unsupported, 7 library failure (HDF5, LAPACK), 70 internal error\n";

/* The statistics as text: the paper model's figures, or the Cummins run's roll, gyro and waves. */
static void print_result(const gf_pipeline_sim_result *r)
{
    if (r->paper) {
        const gf_paper_slope *slope = &r->slope;
        if (r->slope_from_bem)
            printf("effective wave slope factor r = |X_4| / (C44 k) = %.6g N m/m / (%.6g N m/rad x %.6g 1/m) = %.4f\n"
                   "  (T = %g s, heading %g deg, %s)\n",
                   slope->roll_excitation, slope->c44, slope->wavenumber, slope->factor, r->wave_period,
                   slope->heading, slope->hydro);
        printf("paper model: Phi_B %.3f deg (gyro off), Phi_A %.3f deg (gyro on), anti-roll %.1f %%, "
               "max precession %.2f deg\n",
               r->phi_b * 180 / M_PI, r->phi_a * 180 / M_PI, 100 * r->anti_roll, r->beta_max * 180 / M_PI);
        return;
    }
    const gf_td_summary *u = &r->summary;
    printf("roll: mean amplitude %.3f deg, significant %.3f deg, rms %.3f deg (%d peaks)\n",
           u->roll_mean_amplitude_deg, u->roll_significant_amplitude_deg, u->roll_rms_deg, u->npeaks);
    printf("gyro: max precession %.2f deg, rms gimbal torque %.4g N m\n", u->precession_max_deg,
           u->gimbal_torque_rms);
    printf("waves: measured Hs %.3f m (target %.3f m); wall %.3f s\n", u->wave_hs_measured, r->hs_target,
           u->wall_s);
    printf("95 %% CI: mean amplitude %.3f to %.3f deg, significant %.3f to %.3f deg; %d roll cycles in the %.6g s "
           "after the %.6g s transient\n",
           u->roll_mean_amplitude_ci_deg[0], u->roll_mean_amplitude_ci_deg[1], u->roll_significant_amplitude_ci_deg[0],
           u->roll_significant_amplitude_ci_deg[1], u->ncycles, u->record_s, u->transient_s);
    if (u->decay.analysed)
        printf("free decay (Froude): %d extremes from %.3f deg, period %.4f s; delta_phi = %.5g phi_m + %.5g phi_m^2 "
               "(rad): B1 %.5g N m s/rad, B2 %.5g N m s^2/rad^2 (C44 %.5g N m/rad)\n",
               u->decay.npeaks, u->decay.phi0_deg, u->decay.period_s, u->decay.a, u->decay.b, u->decay.b1,
               u->decay.b2, u->decay.restoring);
    printf("sea: %s Hs %.6g m, Tp %.6g s, heading %.6g deg; %.6g s run; hydro.h5 %s (%s)\n", r->sea.spectrum,
           r->sea.hs, r->sea.tp, r->sea.heading, r->duration_s, r->hydro.path,
           gf_pipeline_hydro_source_name(r->hydro.source));
}

/* The bars of the run (and of a BEM into the cache), and a note on stderr when the hydro.h5
 * comes from the cache or is computed into it (unless quiet). */
typedef struct sim_monitor {
    gf_progress_stages bars; /* first: gf_progress_stage takes this struct as its user */
    int quiet;
} sim_monitor;

static void sim_stage(void *user, gf_pipeline_stage stage, long total, const char *detail)
{
    sim_monitor *m = user;
    if (!m->quiet && stage == GF_PIPELINE_HYDRO_CACHED)
        fprintf(stderr, "gyroflume sim: hydro.h5 reused (cache %s)\n", detail);
    if (!m->quiet && stage == GF_PIPELINE_HYDRO_COMPUTE)
        fprintf(stderr, "gyroflume sim: BEM for this hull (cache %s)\n", detail);
    gf_progress_stage(&m->bars, stage, total, detail);
}

int gf_cmd_sim(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "sim", usage);
    gf_pipeline_sim_options o;
    gf_pipeline_sim_options_init(&o);
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--cache", &o.cache_dir, NULL), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case file at most");
    gf_error err = {0};
    gf_case *c = gf_cli_load_case(&cli, cli.npositional ? cli.positional[0] : NULL, &err);
    if (c == NULL)
        return gf_cli_fail(&cli, &err);
    sim_monitor mon = {.quiet = cli.quiet || cli.json};
    gf_progress_stages_init(&mon.bars, cli.quiet);
    mon.bars.label[GF_PIPELINE_SIM_GYRO_ON] = "sim";
    mon.bars.label[GF_PIPELINE_FIELD_FRAMES] = "field frames";
    o.output = cli.output ? cli.output : "run.h5";
    o.monitor = (gf_pipeline_monitor){sim_stage, gf_progress_stage_update, &mon};
    gf_pipeline_sim_result r;
    int rc = gf_pipeline_sim(c, &o, &r, &err);
    gf_progress_stages_end(&mon.bars);
    if (rc == GF_OK) {
        gf_result_notes notes;
        gf_result_notes_sim(&r, &notes);
        for (int k = 0; k < notes.n; k++)
            gf_cli_note(&cli, "%s", notes.text[k]);
    }
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_cli_json_sim(&j, c, &r, o.output, 0);
        gf_cli_json_end(&cli, &j);
    } else if (rc == GF_OK && !cli.quiet) {
        print_result(&r);
    }
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
