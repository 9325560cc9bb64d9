/* gyroflume batch on Slurm: the job-array script, the per-member result files its array tasks
 * write, and --collect, which merges them into the batch's results file.
 *
 * Files in the batch folder DIR:
 *   DIR/batch.sbatch        the job array: task i runs `gyroflume batch ... --member i` with the
 *                           command line that wrote it (less the Slurm options), in the folder
 *                           it was written from
 *   DIR/members.txt         one line per member, "<index> <name> <case hash>": what --collect
 *                           expects (written with the script, so the plan need not be rebuilt)
 *   DIR/<name>/member.jsonl the member's line of batch.jsonl (setup/batch.h), written atomically
 *                           by its array task; a task whose member.jsonl is ok for the same case
 *                           hash does not run again (resumable: resubmit the script)
 *   DIR/batch.jsonl         --collect: the members' lines in member order */
#ifndef GF_CLI_BATCH_SLURM_H
#define GF_CLI_BATCH_SLURM_H

#include <stddef.h>

#include "solver/base/status.h"

/* The #SBATCH settings given on the command line (NULL / 0: not given, Slurm's default). */
typedef struct gf_batch_slurm {
    const char *partition; /* --partition P */
    const char *time;      /* --time T: Slurm's time limit, e.g. "30", "2:00:00", "1-00" */
    int cpus;              /* --cpus C: cpus per task, the member's OpenMP threads */
} gf_batch_slurm;

/* Check the settings (a time of digits, ':' and '-'; a partition name of [A-Za-z0-9_.-]; cpus
 * 1..4096). Returns GF_EINVAL naming the option. */
int gf_batch_slurm_check(const gf_batch_slurm *o, gf_error *err);

/* Write DIR/batch.sbatch and DIR/members.txt for nmember members. argv[1..argc-1] is the
 * batch command line (its --slurm, --partition, --time and --cpus are left out of the tasks'
 * command line); exe the gyroflume program the tasks run; cwd the folder they run in. */
int gf_batch_slurm_write(const char *dir, const gf_batch_slurm *o, const char *exe, const char *cwd, int argc,
                         char **argv, long nmember, char *const *names, char *const *hashes, gf_error *err);

/* DIR/<name>/member.jsonl into buf. */
void gf_batch_member_result_path(const char *dir, const char *name, char *buf, size_t size);

/* What --collect found. */
typedef struct gf_batch_collected {
    long members; /* lines of members.txt */
    long ok;      /* members whose result is ok */
    long failed;  /* members whose result is a failure (their line is kept) */
    long missing; /* members with no result for their case hash (task not run or killed) */
    int first_fail;          /* exit code of the first failed member (0: none) */
    char first_missing[256]; /* the first missing member's name */
} gf_batch_collected;

/* Merge the members' results of DIR (members.txt) into DIR/batch.jsonl (written atomically,
 * in member order; missing members have no line). Returns GF_OK with the counts in *n
 * (missing members are counted, not an error), or an error when members.txt cannot be read. */
int gf_batch_collect(const char *dir, gf_batch_collected *n, gf_error *err);

#endif
