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

/* The notes of a result: statistics over fewer than 50 cycles or none at all (per run), wave
 * variance outside the hydro table. A command passes them to gf_cli_note (stderr and its
 * --json "notes"); a batch member's JSON line holds them in its own "notes". */
#define GF_RESULT_NOTES_MAX 8
typedef struct gf_result_notes {
    int n;                                 /* notes stored */
    char text[GF_RESULT_NOTES_MAX][640];   /* their texts */
} gf_result_notes;
void gf_result_notes_sim(const gf_pipeline_sim_result *r, gf_result_notes *notes);
void gf_result_notes_run(const gf_pipeline_run_result *r, int gyro_on_only, gf_result_notes *notes);

/* `gyroflume sim`: the summary's keys at the top level, then "files" (case, hydro with its
 * source and cache key, run_h5, run_xmf, and the lists "read" and "written"), "sea"
 * (spectrum, hs, tp, heading), "duration_s" and, with with_notes, the result's "notes" (a
 * command leaves them to gf_cli_json_end). output is the run.h5 written (or NULL). */
void gf_cli_json_sim(gf_json *j, const gf_case *c, const gf_pipeline_sim_result *r, const char *output,
                     int with_notes);
/* `gyroflume run`: {"gyro_off": {...}, "gyro_on": {...}, "anti_roll_rate", "files", "sea",
 * "duration_s"} and, with with_notes, "notes" (no gyro_off with gyro_on_only); output is the
 * gyro-on run.h5. */
void gf_cli_json_run(gf_json *j, const gf_case *c, const gf_pipeline_run_result *r, const char *output,
                     int gyro_on_only, int with_notes);
/* `gyroflume bem`: sizes, solver, timings, memory and the consistency checks of the solve written to output. */
void gf_cli_json_bem(gf_json *j, const gf_pipeline_bem_result *r, const char *output, double wall_s);
/* `gyroflume mesh`: panels, parts, hydrostatics, stability (with a CoG), the checks (with check)
 * and the files written into outdir (NULL: none). */
void gf_cli_json_mesh(gf_json *j, const gf_pipeline_mesh_result *r, int check, const char *outdir);

#endif
