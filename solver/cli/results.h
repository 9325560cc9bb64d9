/* The --json forms of the pipeline's results (solver/setup/pipeline.h), shared by the commands
 * that print them and by `gyroflume batch`, which stores them in batch.jsonl. Each writes one
 * JSON object (under key, or at the top level for NULL) into j; the caller opens and finishes
 * the document. */
#ifndef GF_CLI_RESULTS_H
#define GF_CLI_RESULTS_H

#include "cases/case.h"
#include "solver/base/json.h"
#include "solver/setup/pipeline.h"
#include "solver/td/td.h"

/* The statistics of a time-domain run: roll, precession, gimbal torque, measured Hs, wall time,
 * and what they rest on: transient_s, record_s, roll_cycles, npeaks, the 95 % intervals
 * roll_mean_amplitude_ci95_deg and roll_significant_amplitude_ci95_deg ([low, high]), their
 * standard errors, peaks_effective and "statistics" (gf_td_stats_flag_name). */
void gf_cli_json_summary(gf_json *j, const char *key, const gf_td_summary *s);

/* The notes of a result, for stderr and for --json's "notes": statistics over fewer than 50
 * cycles or none at all (per run), wave variance outside the hydro table. */
#define GF_CLI_NOTES_MAX 8
typedef struct gf_cli_notes {
    int n;
    char text[GF_CLI_NOTES_MAX][640];
} gf_cli_notes;
void gf_cli_notes_sim(const gf_pipeline_sim_result *r, gf_cli_notes *notes);
void gf_cli_notes_run(const gf_pipeline_run_result *r, int gyro_on_only, gf_cli_notes *notes);
/* Each note as "gyroflume COMMAND: note: ..." on stderr. */
void gf_cli_notes_print(const gf_cli_notes *notes, const char *command);

/* `gyroflume sim`: the summary's keys at the top level, then "files" (case, hydro with its
 * source and cache key, run_h5, run_xmf, and the lists "read" and "written"), "sea"
 * (spectrum, hs, tp, heading), "duration_s" and "notes". output is the run.h5 written (or NULL). */
void gf_cli_json_sim(gf_json *j, const gf_case *c, const gf_pipeline_sim_result *r, const char *output);
/* `gyroflume run`: {"gyro_off": {...}, "gyro_on": {...}, "anti_roll_rate", "files", "sea",
 * "duration_s", "notes"} (no gyro_off with gyro_on_only); output is the gyro-on run.h5. */
void gf_cli_json_run(gf_json *j, const gf_case *c, const gf_pipeline_run_result *r, const char *output,
                     int gyro_on_only);
/* `gyroflume bem`: sizes, solver, timings, memory and the consistency checks of the solve written to output. */
void gf_cli_json_bem(gf_json *j, const gf_pipeline_bem_result *r, const char *output, double wall_s);
/* `gyroflume mesh`: panels, parts, hydrostatics, stability (with a CoG), the checks (with check)
 * and the files written into outdir (NULL: none). */
void gf_cli_json_mesh(gf_json *j, const gf_pipeline_mesh_result *r, int check, const char *outdir);

#endif
