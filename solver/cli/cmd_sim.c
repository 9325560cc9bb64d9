/* gyroflume sim: one time-domain run of a case; writes run.h5 and prints the statistics. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cases/case.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/base/json.h"
#include "solver/cli/progress.h"
#include "solver/io/run_h5.h"
#include "solver/setup/td_case.h"
#include "bodies/paper_model.h"
#include "solver/setup/td_paper.h"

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
    "            6 not supported by this build\n";

void gf_sim_print_summary(gf_json *j, const char *key, const gf_td_summary *s);
void gf_sim_print_summary(gf_json *j, const char *key, const gf_td_summary *s)
{
    gf_json_object_begin(j, key);
    gf_json_number(j, "roll_mean_amplitude_deg", s->roll_mean_amplitude_deg);
    gf_json_number(j, "roll_significant_amplitude_deg", s->roll_significant_amplitude_deg);
    gf_json_number(j, "roll_rms_deg", s->roll_rms_deg);
    gf_json_number(j, "precession_max_deg", s->precession_max_deg);
    gf_json_number(j, "gimbal_torque_rms", s->gimbal_torque_rms);
    gf_json_number(j, "wave_hs_measured", s->wave_hs_measured);
    gf_json_number(j, "wall_s", s->wall_s);
    gf_json_object_end(j);
}

/* sim.model = "paper": the seed paper's roll-only model (bodies/paper_model.h), its series
 * mapped onto the run.h5 layout (roll as mode 4, one gyro); the summary is computed by the
 * same statistics as the Cummins runs, after sim.transient. */
static int run_paper(const gf_cli *cli, const gf_case *c, gf_error *err)
{
    gf_paper_params pp;
    int rc = gf_paper_model_params_from_case(c, &pp, err);
    if (rc)
        return rc;
    /* paper.slope_hydro: the effective wave slope from the hull's BEM roll excitation */
    gf_paper_slope slope;
    int from_bem = 0;
    rc = gf_paper_slope_from_case(c, &pp, &slope, &from_bem, err);
    if (rc)
        return rc;
    if (from_bem && !cli->quiet && !cli->json)
        printf("effective wave slope factor r = |X_4| / (C44 k) = %.6g N m/m / (%.6g N m/rad x %.6g 1/m) = %.4f\n"
               "  (T = %g s, heading %g deg, %s)\n",
               slope.roll_excitation, slope.c44, slope.wavenumber, slope.factor, pp.wave_period, slope.heading,
               slope.hydro);
    gf_paper_result pr;
    memset(&pr, 0, sizeof pr);
    double wall0 = gf_wall_time();
    rc = gf_paper_model_run(&pp, &pr, err);
    double wall = gf_wall_time() - wall0;
    if (rc)
        return rc;
    gf_td_results r;
    memset(&r, 0, sizeof r);
    r.nt = pr.nt;
    r.natt = 1;
    r.t = pr.t;
    r.x = calloc((size_t)pr.nt * 6, sizeof(double));
    r.v = calloc((size_t)pr.nt * 6, sizeof(double));
    r.eta = calloc((size_t)pr.nt, sizeof(double));
    r.att = calloc((size_t)pr.nt * GF_TD_ATT_NOUT, sizeof(double));
    r.force = calloc((size_t)pr.nt * 30, sizeof(double));
    r.energy = calloc((size_t)pr.nt, sizeof(double));
    if (!r.x || !r.v || !r.eta || !r.att || !r.force || !r.energy) {
        rc = GF_ERROR(err, GF_ENOMEM, "paper model: no memory for %d samples", pr.nt);
    } else {
        for (int k = 0; k < pr.nt; k++) {
            r.x[(long)k * 6 + 3] = pr.phi[k];
            r.v[(long)k * 6 + 3] = pr.phi_dot[k];
            /* regular wave of height H: elevation at the origin (sin, as the paper's alpha_m) */
            r.eta[k] = 0.5 * pp.wave_height * sin(2 * M_PI / pp.wave_period * pr.t[k]);
            double *a = r.att + (long)k * GF_TD_ATT_NOUT;
            a[GF_TD_ATT_ANGLE] = pr.beta[k];
            a[GF_TD_ATT_RATE] = pr.beta_dot[k];
            a[GF_TD_ATT_SPIN] = pp.spin_inertia > 0 ? pr.H / pp.spin_inertia : 0.0;
            a[GF_TD_ATT_TORQUE] = 0.0; /* the paper's law is a kinematic precession rate: no gimbal torque */
            a[GF_TD_ATT_GAIN] = pr.level[k];
            r.force[(long)k * 30 + 4 * 6 + 3] = pr.moment[k];
        }
        gf_td_statistics(&r, gf_case_double(c, "sim.transient"), &r.summary);
        r.summary.wall_s = wall;
        gf_run_meta meta = {gf_case_text(c), gf_case_hash(c), "paper model (roll only)", pp.dt, pr.anti_roll, 0.0, {0}, 0.0};
        rc = gf_run_h5_write(cli->output ? cli->output : "run.h5", &r, NULL, &meta, err);
        if (rc == GF_OK && cli->json) {
            gf_json j;
            gf_json_init(&j, stdout, 1);
            gf_sim_print_summary(&j, NULL, &r.summary);
            gf_json_finish(&j);
        } else if (rc == GF_OK && !cli->quiet) {
            printf("paper model: Phi_B %.3f deg (gyro off), Phi_A %.3f deg (gyro on), anti-roll %.1f %%, "
                   "max precession %.2f deg\n",
                   pr.phi_b * 180 / M_PI, pr.phi_a * 180 / M_PI, 100 * pr.anti_roll, pr.beta_max * 180 / M_PI);
        }
    }
    r.t = NULL;
    free(r.x);
    free(r.v);
    free(r.eta);
    free(r.att);
    free(r.force);
    free(r.energy);
    gf_paper_result_free(&pr);
    return rc;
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
    if (strcmp(gf_case_string(c, "sim.model"), "paper") == 0) {
        int rc = run_paper(&cli, c, &err);
        gf_case_free(&c);
        return rc ? gf_cli_fail(&cli, &err) : 0;
    }
    gf_sim s;
    if (gf_sim_setup(c, NULL, 1, &s, &err)) {
        gf_case_free(&c);
        return gf_cli_fail(&cli, &err);
    }
    double outside = gf_td_excitation_outside_fraction(s.td);
    if (outside > 0.01 && !cli.quiet)
        fprintf(stderr, "gyroflume sim: note: %.1f %% of the wave variance lies outside the hydro table's "
                        "frequencies (excitation held at the end values there)\n", 100 * outside);
    gf_progress prog;
    long nsteps = (long)(s.params.duration / s.params.dt + 0.5);
    gf_progress_begin(&prog, "sim", nsteps, cli.quiet);
    int rc = gf_sim_run(&s, gf_progress_callback, &prog, &err);
    gf_progress_end(&prog);
    if (rc == GF_OK) {
        gf_run_meta meta = {gf_case_text(c), gf_case_hash(c), s.radiation, s.params.dt, NAN,
                            gf_case_double(c, "sim.field_every"), {0}, s.params.ramp_s};
        gf_case_doubles(c, "sim.field_grid", meta.field_grid, 6);
        rc = gf_run_h5_write(cli.output ? cli.output : "run.h5", gf_td_get_results(s.td), s.waves, &meta, &err);
    }
    if (rc == GF_OK) {
        const gf_td_summary *u = &gf_td_get_results(s.td)->summary;
        if (cli.json) {
            gf_json j;
            gf_json_init(&j, stdout, 1);
            gf_sim_print_summary(&j, NULL, u);
            gf_json_finish(&j);
        } else if (!cli.quiet) {
            printf("roll: mean amplitude %.3f deg, significant %.3f deg, rms %.3f deg (%d peaks)\n",
                   u->roll_mean_amplitude_deg, u->roll_significant_amplitude_deg, u->roll_rms_deg, u->npeaks);
            printf("gyro: max precession %.2f deg, rms gimbal torque %.4g N m\n", u->precession_max_deg,
                   u->gimbal_torque_rms);
            printf("waves: measured Hs %.3f m (target %.3f m); wall %.3f s\n", u->wave_hs_measured,
                   s.waves->hs_target, u->wall_s);
        }
    }
    gf_sim_release(&s);
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
