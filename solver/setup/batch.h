/* Batches: the cartesian product of sweeps over case keys (../shared/DESIGN.md "Case files":
 * a sweep names one or more keys and lists of values; the expansion is a batch), and the
 * results file batch.jsonl that makes a batch resumable. No I/O except the jsonl reader.
 *
 * Order: nested loops in the order the sweeps were given, the LAST sweep varying fastest
 * (like `for a in A: for b in B:`). Member m has value index
 *     i_k = (m / prod_{j > k} n_j) mod n_k   for sweep k.
 * Member names are "NNN" (zero-based, three digits or more) followed by "_<key>-<value>" per
 * sweep with the section of the key dropped and characters outside [A-Za-z0-9.+-] turned into
 * '_', e.g. "002_spin_rpm-2000_hs-1.5": a folder name that sorts in member order. */
#ifndef GF_BATCH_H
#define GF_BATCH_H

#include "solver/base/json_read.h"
#include "solver/base/status.h"
#include "solver/mpi/comm.h"

#define GF_BATCH_SWEEP_MAX 8   /* sweeps per batch */
#define GF_BATCH_VALUE_MAX 256 /* values per sweep */
#define GF_BATCH_NAME_MAX 256  /* member name length */

typedef struct gf_sweep {
    char key[128];                        /* dotted case key, e.g. "gyro.spin_rpm" */
    int nvalue;                           /* number of values */
    char *value[GF_BATCH_VALUE_MAX];      /* [nvalue] values as text (owned), libconfig syntax */
} gf_sweep;

typedef struct gf_batch_plan {
    int nsweep;                           /* number of sweeps */
    gf_sweep sweep[GF_BATCH_SWEEP_MAX];   /* in the order given */
    long nmember;                         /* product of the value counts (1 with no sweep) */
} gf_batch_plan;

void gf_batch_plan_init(gf_batch_plan *p);
void gf_batch_plan_release(gf_batch_plan *p);
/* Add one sweep "key=v1,v2,..." (values separated by commas; strings with or without quotes).
 * The key must be in the case schema (the message names it otherwise) and may not be swept
 * twice; empty values are errors. */
int gf_batch_plan_add(gf_batch_plan *p, const char *spec, gf_error *err);
/* Add every sweep of a list "k1=a,b; k2=c,d" (';' separates sweeps: the study.sweep key). */
int gf_batch_plan_add_list(gf_batch_plan *p, const char *list, gf_error *err);
/* Value indices of member m (0 <= m < nmember) into idx[nsweep]. */
void gf_batch_member_indices(const gf_batch_plan *p, long m, int *idx);
/* "key=value" override of sweep k for member m into buf. */
int gf_batch_member_override(const gf_batch_plan *p, long m, int k, char *buf, size_t size);
/* The member's folder name (see above) into buf. */
void gf_batch_member_name(const gf_batch_plan *p, long m, char *buf, size_t size);

/* The results file: one JSON object per line,
 *   {"member": m, "name": "...", "command": "sim", "overrides": {"key": "value", ...},
 *    "case_hash": "<64 hex>", "ok": true|false, "exit_code": n, "status": "ok" | the
 *    gf_status_name of the member's failure, "status_code": its gf_status number,
 *    "output": "NAME/run.h5", "wall_s": s, "statistics": the flag of gf_batch_result_statistics
 *    (sim and run only), "error": "message" (failures only),
 *    "result": {...the command's --json object...} or null}
 * The result of sim and run holds, besides the statistics, "files" (the case, the hydro.h5 used
 * with its source and cache key, the files written), "sea" (spectrum, hs, tp, heading) and
 * "duration_s", which `gyroflume report` states beside its comparisons.
 * Lines that do not parse (a crash in the middle of writing one) are ignored.
 * gf_batch_done: 1 if lines hold one with ok = true for this name and case hash. */
int gf_batch_done(const char *const *lines, int nlines, const char *name, const char *case_hash);

/* The work queue of a batch: the members not done, dealt out one at a time to whoever asks
 * next. With a communicator of several ranks (mpirun -np N gyroflume batch) the queue is one
 * for all of them (a shared counter, solver/mpi/comm.h): each member goes to exactly one rank,
 * the first to be free, so that long and short members balance. Every rank must give the same
 * done[] (rank 0's, broadcast). alloc and free are collective. */
typedef struct gf_batch_queue gf_batch_queue; /* opaque */
gf_batch_queue *gf_batch_queue_alloc(const gf_comm *comm, const unsigned char *done, long nmember, gf_error *err);
/* The next member to run (ascending member order as handed out), -1 when none is left. */
long gf_batch_queue_next(gf_batch_queue *q);
void gf_batch_queue_free(gf_batch_queue **q);

/* The statistics flag of a member's result (the --json object of sim or run): "ok" when every
 * run's "statistics" is "ok", else the first other flag ("few_cycles",
 * "record_shorter_than_transient", "fewer_than_2_peaks"; solver/td/statistics.h); NULL when
 * the result has none (bem, mesh). */
const char *gf_batch_result_statistics(const gf_jv *result);

#endif
