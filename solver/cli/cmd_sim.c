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
    "usage: gyroflume sim [CASE.cfg] [-o run.h5] [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Integrates Cummins' equation for the ship (and its gyros) in the case's sea (waves.*)\n"
    "for sim.duration seconds with step sim.dt, writes the time series and the summary to\n"
    "run.h5 (default ./run.h5) and prints the statistics. The hydrodynamic coefficients come\n"
    "from sim.hydro (a hydro.h5, or \"analytic\" for the closed-form test model).\n"
    "\n"
    "  -o PATH      output file (written to a temporary name and renamed on success)\n"
    "  --set k=v    override a case key (repeatable), e.g. --set sim.duration=100\n"
    "  --json       print {\"roll_mean_amplitude_deg\", \"roll_significant_amplitude_deg\",\n"
    "               \"roll_rms_deg\", \"precession_max_deg\", \"gimbal_torque_rms\",\n"
    "               \"wave_hs_measured\", \"wall_s\"} as one JSON object\n"
    "  --quiet      no progress bar, no notes on stderr\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            6 unsupported (e.g. a hydro.h5 with scaled = 1)\n";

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
}

int gf_cmd_sim(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "sim", usage);
    int rc_parse = gf_cli_parse(&cli, argc, argv, NULL); /* the common options only */
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case file at most");
    gf_error err = {0};
    gf_case *c = gf_cli_load_case(&cli, cli.npositional ? cli.positional[0] : NULL, &err);
    if (c == NULL)
        return gf_cli_fail(&cli, &err);
    gf_progress_stages bars;
    gf_progress_stages_init(&bars, cli.quiet);
    bars.label[GF_PIPELINE_SIM_GYRO_ON] = "sim";
    gf_pipeline_sim_options o;
    gf_pipeline_sim_options_init(&o);
    o.output = cli.output ? cli.output : "run.h5";
    o.monitor = gf_progress_stages_monitor(&bars);
    gf_pipeline_sim_result r;
    int rc = gf_pipeline_sim(c, &o, &r, &err);
    gf_progress_stages_end(&bars);
    if (!r.paper && r.excitation_outside > 0.01)
        gf_cli_note(&cli, "%.1f %% of the wave variance lies outside the hydro table's frequencies (excitation held "
                          "at the end values there)", 100 * r.excitation_outside);
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_cli_json_summary(&j, NULL, &r.summary);
        gf_cli_json_end(&cli, &j);
    } else if (rc == GF_OK && !cli.quiet) {
        print_result(&r);
    }
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
