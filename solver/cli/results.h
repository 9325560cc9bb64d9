/* The --json forms of the pipeline's results (solver/setup/pipeline.h), shared by the commands
 * that print them and by `gyroflume batch`, which stores them in batch.jsonl. Each writes one
 * JSON object (under key, or at the top level for NULL) into j; the caller opens and finishes
 * the document. */
#ifndef GF_CLI_RESULTS_H
#define GF_CLI_RESULTS_H

#include "solver/base/json.h"
#include "solver/setup/pipeline.h"
#include "solver/td/td.h"

/* The statistics of a time-domain run: roll, precession, gimbal torque, measured Hs, wall time. */
void gf_cli_json_summary(gf_json *j, const char *key, const gf_td_summary *s);
/* `gyroflume run`: {"gyro_off": {...}, "gyro_on": {...}, "anti_roll_rate"} (no gyro_off with gyro_on_only). */
void gf_cli_json_run(gf_json *j, const gf_pipeline_run_result *r, int gyro_on_only);
/* `gyroflume bem`: sizes, solver, timings, memory and the consistency checks of the solve written to output. */
void gf_cli_json_bem(gf_json *j, const gf_pipeline_bem_result *r, const char *output, double wall_s);
/* `gyroflume mesh`: panels, parts, hydrostatics, stability (with a CoG), the checks (with check)
 * and the files written into outdir (NULL: none). */
void gf_cli_json_mesh(gf_json *j, const gf_pipeline_mesh_result *r, int check, const char *outdir);

#endif
