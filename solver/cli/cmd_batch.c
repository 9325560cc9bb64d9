/* gyroflume batch: the cartesian product of sweeps over case keys, each member run in this
 * process in sequence through the pipeline (solver/setup/pipeline.h), one JSON result line per
 * member in DIR/batch.jsonl, resumable. Under mpirun the ranks take the members from one work
 * queue (gf_batch_queue), each member on one rank, and append their lines to the same file. */
#include <errno.h>
#include <math.h>
#include <sys/file.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cases/case.h"
#include "solver/base/clock.h"
#include "solver/base/json.h"
#include "solver/base/json_read.h"
#include "solver/base/output_file.h"
#include "solver/cli/batch_slurm.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/cli/progress.h"
#include "solver/cli/results.h"
#include "solver/mpi/comm.h"
#include "solver/setup/batch.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume batch [CASE.cfg] --sweep key=v1,v2,... [--sweep key2=...]... [-o DIR]\n"
    "                       [--command sim|run|bem|mesh] [--resume] [--set key=value]... [--json] [--quiet]\n"
    "                       [--slurm [--partition P] [--time T] [--cpus C]] [--member M]\n"
    "       gyroflume batch --collect DIR [--json] [--quiet]\n"
    "\n"
    "Runs the cartesian product of the sweeps (the last sweep varies fastest), each member the\n"
    "case with its values as --set overrides, one after another in this process. Sweeps come\n"
    "from --sweep and from the case key study.sweep (\"key=a,b; key2=c,d\"). Each member writes\n"
    "DIR/<member>/run.h5 (run also run_gyro_off.h5; bem hydro.h5; mesh mesh.vtu and mesh.gdf) and\n"
    "one JSON line in DIR/batch.jsonl: member, name, command, overrides, case_hash, ok,\n"
    "exit_code, status, status_code, output, wall_s, statistics (sim and run: \"ok\", or the flag\n"
    "of a run whose statistics rest on fewer than 50 cycles or are missing) and the command's\n"
    "--json result (for sim and run with its files, hydro.h5, sea and duration). A member\n"
    "that fails is recorded (ok false, its status and the error message, also on stderr) and the\n"
    "batch goes on. `gyroflume report DIR` turns the results into report.md. Without CASE, the\n"
    "default case cases/tug.cfg. Under mpirun -np N the N ranks take the members from one queue\n"
    "(each member runs once, on the first rank free) and rank 0 prints the summary.\n"
    "\n"
    "  --sweep key=v1,v2,..  a key of the case schema and its values (repeatable)\n"
    "  -o, --output DIR      results folder (default ./batch); created if missing\n"
    "  --command C           sim (default, or study.command): one time-domain run per member;\n"
    "                        run: mesh, cached BEM (DIR/cache) and sim with the gyro off and on;\n"
    "                        bem: hydro.h5 per member; mesh: mesh and hydrostatics per member\n"
    "  --resume              keep the members of DIR/batch.jsonl that finished (same name and\n"
    "                        case hash) and run the others; without it an existing batch.jsonl\n"
    "                        is an error\n"
    "  --set key=value       override a case key for every member (before the sweep values)\n"
    "  --slurm               run nothing: write DIR/batch.sbatch, a Slurm job array of one task per\n"
    "                        member (task M runs this command line with --member M, in this folder),\n"
    "                        and DIR/members.txt (index, name, case hash per member); submit it with\n"
    "                        sbatch (Slurm's MaxArraySize, 1001 by default, bounds the members)\n"
    "  --partition P  --time T  --cpus C\n"
    "                        the job's #SBATCH --partition, --time (Slurm's syntax: 30, 2:00:00, 1-00)\n"
    "                        and --cpus-per-task (each member's OpenMP threads); Slurm's defaults else\n"
    "  --member M            run member M alone (0-based) and write its result line into\n"
    "                        DIR/<member>/member.jsonl; a member whose file holds an ok result for the\n"
    "                        same case hash returns at once (what a resubmitted array task does)\n"
    "  --collect DIR         merge the member.jsonl files of the members in DIR/members.txt into\n"
    "                        DIR/batch.jsonl (member order), for `gyroflume report DIR`; members with\n"
    "                        no result are counted as missing\n"
    "  --json                print {\"members\", \"ran\", \"skipped\", \"failed\", \"command\", \"results\"}\n"
    "                        as one JSON object on stdout (--slurm: {\"members\", \"script\"};\n"
    "                        --collect: {\"members\", \"ok\", \"failed\", \"missing\", \"results\"})\n"
    "  -q, --quiet           no progress bar, no notes\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success (every member succeeded), 1 bad input, 2 usage error, 3 I/O error,\n"
    "            4 numerical failure, 5 out of memory, 6 unsupported, 7 library failure,\n"
    "            70 internal error; when members fail, the exit code is that of the first member\n"
    "            that failed (batch.jsonl holds each member's); --collect with members missing: 1\n"
    "            (unless one failed)\n";

#define MAX_LINES 100000

typedef struct batch_ctx {
    const gf_cli *cli;
    const char *input;   /* case file or NULL */
    const char *dir;     /* results folder */
    const char *command; /* sim | run | bem | mesh */
} batch_ctx;

static int mkdir_p(const char *path, gf_error *err)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return GF_ERROR(err, GF_EINVAL, "path too long: %s", path);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", buf, strerror(errno));
    return GF_OK;
}

/* Pretty JSON -> one line (raw newlines never occur inside JSON strings). */
static void compact(char *s)
{
    char *w = s;
    for (char *r = s; *r; r++) {
        if (*r == '\n' || *r == '\r') {
            while (r[1] == ' ')
                r++;
            continue;
        }
        *w++ = *r;
    }
    *w = '\0';
    while (w > s && (w[-1] == ' ')) /* trailing blanks */
        *--w = '\0';
}

/* The member's command through the pipeline, its --json object written into j. */
static int member_command(const batch_ctx *b, const gf_case *c, const char *mdir, const char *path, gf_json *j,
                          gf_error *err)
{
    int rc;
    if (strcmp(b->command, "run") == 0) {
        char cache[4200];
        snprintf(cache, sizeof cache, "%s/cache", b->dir);
        gf_pipeline_run_options o;
        gf_pipeline_run_options_init(&o);
        o.cache_dir = cache;
        o.output = path;
        gf_pipeline_run_result r;
        if ((rc = gf_pipeline_run(c, &o, &r, err)) == GF_OK)
            gf_cli_json_run(j, c, &r, path, 0, 1);
    } else if (strcmp(b->command, "bem") == 0) {
        double t0 = gf_wall_time();
        gf_pipeline_bem_options o;
        gf_pipeline_bem_options_init(&o);
        o.output = path;
        gf_pipeline_bem_result *r = NULL;
        if ((rc = gf_pipeline_bem(c, &o, &r, err)) == GF_OK)
            gf_cli_json_bem(j, r, path, gf_wall_time() - t0);
        gf_pipeline_bem_result_free(&r);
    } else if (strcmp(b->command, "mesh") == 0) {
        gf_pipeline_mesh_options o;
        gf_pipeline_mesh_options_init(&o);
        o.outdir = mdir;
        gf_pipeline_mesh_result *r = NULL;
        if ((rc = gf_pipeline_mesh(c, &o, &r, err)) == GF_OK)
            gf_cli_json_mesh(j, r, 0, mdir);
        gf_pipeline_mesh_result_free(&r);
    } else {
        /* sim: run.h5 without the free-surface frames; without sim.hydro the case's hydro.h5
         * in DIR/cache, as for run */
        char cache[4200];
        snprintf(cache, sizeof cache, "%s/cache", b->dir);
        gf_pipeline_sim_options o;
        gf_pipeline_sim_options_init(&o);
        o.output = path;
        o.fields = 0;
        o.cache_dir = cache;
        gf_pipeline_sim_result r;
        if ((rc = gf_pipeline_sim(c, &o, &r, err)) == GF_OK)
            gf_cli_json_sim(j, c, &r, path, 1);
    }
    return rc;
}

/* Run member m in DIR/<name>/: *json its result object on one line (malloc'ed, NULL on
 * failure), output the path of its main file relative to DIR. Returns its gf_status. */
static int run_member(const batch_ctx *b, const gf_case *c, const char *name, char **json, char *output,
                      size_t outsize, gf_error *err)
{
    *json = NULL;
    char mdir[4200], path[4400];
    snprintf(mdir, sizeof mdir, "%s/%s", b->dir, name);
    int rc = mkdir_p(mdir, err);
    if (rc)
        return rc;
    const char *file = strcmp(b->command, "bem") == 0 ? "hydro.h5" : strcmp(b->command, "mesh") == 0 ? "mesh.vtu"
                                                                                                       : "run.h5";
    snprintf(output, outsize, "%s/%s", name, file);
    snprintf(path, sizeof path, "%s/%s", mdir, file);
    size_t len = 0;
    FILE *m = open_memstream(json, &len);
    if (m == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for the result text");
    /* the Cummins sim's object as one line; the others as the command prints it, compacted */
    const int one_line = strcmp(b->command, "sim") == 0 && strcmp(gf_case_string(c, "sim.model"), "paper") != 0;
    gf_json j;
    gf_json_init(&j, m, !one_line);
    rc = member_command(b, c, mdir, path, &j, err);
    if (rc == GF_OK && !one_line)
        gf_json_finish(&j);
    fclose(m);
    if (rc) {
        free(*json);
        *json = NULL;
        return rc;
    }
    compact(*json);
    return GF_OK;
}

/* Build member m's case: the base case (file + common --set) plus the sweep values. */
static gf_case *member_case(const gf_cli *cli, const char *input, const gf_batch_plan *p, long m, gf_error *err)
{
    gf_case *c = gf_cli_load_case(cli, input, err);
    for (int k = 0; c && k < p->nsweep; k++) {
        char o[4096];
        gf_batch_member_override(p, m, k, o, sizeof o);
        if (gf_case_set(c, o, err) != GF_OK) {
            gf_error_prefix(err, "sweep of %s", p->sweep[k].key);
            gf_case_free(&c);
        }
    }
    return c;
}

static void write_line(FILE *f, const batch_ctx *b, const gf_batch_plan *p, long m, const char *name,
                       const char *hash, int status, const char *output, double wall, const char *json,
                       const char *statistics, const char *message)
{
    /* one line at a time in the file that the ranks of an MPI batch share (a long line is more
     * than one write) */
    fflush(f);
    flock(fileno(f), LOCK_EX);
    gf_json j;
    gf_json_init(&j, f, 0);
    gf_json_object_begin(&j, NULL);
    gf_json_int(&j, "member", m);
    gf_json_string(&j, "name", name);
    gf_json_string(&j, "command", b->command);
    gf_json_object_begin(&j, "overrides");
    int idx[GF_BATCH_SWEEP_MAX];
    gf_batch_member_indices(p, m, idx);
    for (int k = 0; k < p->nsweep; k++)
        gf_json_string(&j, p->sweep[k].key, p->sweep[k].value[idx[k]]);
    gf_json_object_end(&j);
    gf_json_string(&j, "case_hash", hash);
    gf_json_bool(&j, "ok", status == GF_OK);
    gf_json_int(&j, "exit_code", gf_status_exit_code(status));
    gf_json_string(&j, "status", gf_status_name(status));
    gf_json_int(&j, "status_code", status);
    gf_json_string(&j, "output", output);
    gf_json_number(&j, "wall_s", wall);
    if (statistics)
        gf_json_string(&j, "statistics", statistics);
    if (message && *message)
        gf_json_string(&j, "error", message);
    /* the command's own JSON object, verbatim (it was checked to parse) */
    fprintf(f, ",\"result\":%s}\n", json && *json ? json : "null");
    fflush(f);
    fsync(fileno(f));
    flock(fileno(f), LOCK_UN);
}

/* The options of the command line: the sweeps (study.sweep of the case, then --sweep) and the
 * command (--command, else study.command into command_buf). Returns 0, or the exit code after
 * printing the error. */
static int batch_plan(gf_cli *cli, int nsweep, const char *const *sweeps, const char **command, char command_buf[16],
                      gf_batch_plan *plan)
{
    gf_error err = {0};
    gf_case *base = NULL;
    int rc_case = gf_cli_open_case(cli, &base, &err);
    if (rc_case)
        return rc_case;
    gf_batch_plan_init(plan);
    int rc = gf_batch_plan_add_list(plan, gf_case_string(base, "study.sweep"), &err);
    for (int k = 0; rc == GF_OK && k < nsweep; k++)
        rc = gf_batch_plan_add(plan, sweeps[k], &err);
    if (rc == GF_OK && plan->nsweep == 0)
        rc = GF_ERROR(&err, GF_EINVAL, "nothing to sweep: give --sweep key=v1,v2,... or study.sweep in the case");
    if (*command == NULL) {
        snprintf(command_buf, 16, "%s", gf_case_string(base, "study.command"));
        *command = command_buf;
    }
    gf_case_free(&base);
    if (rc) {
        gf_batch_plan_release(plan);
        return gf_cli_fail(cli, &err);
    }
    return 0;
}

/* Every member's name and case hash, from its case: a bad value fails before anything runs. */
static int member_names(const batch_ctx *b, const gf_batch_plan *plan, char ***names, char ***hashes, gf_error *err)
{
    *names = calloc((size_t)plan->nmember, sizeof **names);
    *hashes = calloc((size_t)plan->nmember, sizeof **hashes);
    if (*names == NULL || *hashes == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for %ld members", plan->nmember);
    for (long m = 0; m < plan->nmember; m++) {
        gf_case *c = member_case(b->cli, b->input, plan, m, err);
        if (c == NULL)
            return err->code ? err->code : GF_EINVAL;
        (*names)[m] = malloc(GF_BATCH_NAME_MAX);
        (*hashes)[m] = strdup(gf_case_hash(c));
        if ((*names)[m])
            gf_batch_member_name(plan, m, (*names)[m], GF_BATCH_NAME_MAX);
        gf_case_free(&c);
        if ((*names)[m] == NULL || (*hashes)[m] == NULL)
            return GF_ERROR(err, GF_ENOMEM, "no memory");
    }
    return GF_OK;
}

/* The results file: an existing one is an error without --resume; with it, the lines of the
 * members that finished (same name and case hash, gf_batch_done) are kept (rewritten
 * atomically, dropping the others and any broken line) and done[m] = 1 for those members. */
static int resume_results(const char *results, int resume, const gf_batch_plan *plan, char *const *names,
                          char *const *hashes, unsigned char *done, gf_error *err)
{
    char *old = gf_cli_read_text(results);
    if (old == NULL)
        return GF_OK;
    int rc = GF_OK;
    if (*old && !resume)
        rc = GF_ERROR(err, GF_EINVAL, "%s exists: give --resume to continue that batch, or another -o folder",
                      results);
    char **lines = NULL;
    int nlines = 0;
    if (rc == GF_OK) {
        lines = calloc(MAX_LINES, sizeof *lines);
        for (char *s = old, *nl; lines && s && *s && nlines < MAX_LINES; s = nl ? nl + 1 : NULL) {
            nl = strchr(s, '\n');
            if (nl)
                *nl = '\0';
            lines[nlines++] = s;
        }
        FILE *f = NULL;
        gf_output out;
        if (lines == NULL)
            rc = GF_ERROR(err, GF_ENOMEM, "no memory to rewrite %s", results);
        else if ((f = gf_output_fopen(results, &out, err)) == NULL)
            rc = err->code;
        for (long m = 0; rc == GF_OK && m < plan->nmember; m++) {
            for (int i = 0; i < nlines && !done[m]; i++) {
                const char *one[1] = {lines[i]};
                if (gf_batch_done(one, 1, names[m], hashes[m])) {
                    fprintf(f, "%s\n", lines[i]);
                    done[m] = 1;
                }
            }
        }
        if (f)
            rc = gf_output_fclose(&out, f, err);
    }
    free(lines);
    free(old);
    return rc;
}

/* Counts of a batch's members. */
typedef struct batch_counts {
    long ran, skipped, failed;
    long first_fail_member; /* the first member that failed (nmember: none) */
    int first_fail;         /* its exit code (0: none) */
} batch_counts;

/* Run member m and append its result line to out. Returns the member's gf_status (its message
 * in merr); *statistics its statistics flag ("" when none). */
static int member_line(const batch_ctx *b, const gf_batch_plan *plan, long m, const char *name, const char *hash,
                       FILE *out, char statistics[40], gf_error *merr)
{
    gf_case *c = member_case(b->cli, b->input, plan, m, merr);
    char *json = NULL, output[4400] = "";
    double t0 = gf_wall_time();
    int status = c ? run_member(b, c, name, &json, output, sizeof output, merr) : (merr->code ? merr->code : GF_EINVAL);
    double wall = gf_wall_time() - t0;
    statistics[0] = '\0';
    if (json) {
        gf_jv *v = NULL;
        gf_error perr = {0};
        if (*json && gf_jv_parse(json, &v, &perr) != GF_OK) {
            status = GF_ERROR(merr, GF_EINTERNAL, "the member's output is not JSON: %s", perr.message);
            free(json);
            json = NULL;
        }
        const char *flag = v ? gf_batch_result_statistics(v) : NULL;
        if (flag)
            snprintf(statistics, 40, "%s", flag);
        gf_jv_free(&v);
    }
    write_line(out, b, plan, m, name, hash, status, output, wall, json, statistics[0] ? statistics : NULL,
               status ? merr->message : NULL);
    free(json);
    gf_case_free(&c);
    return status;
}

/* Run every member not done, appending its line to out; a member that fails is recorded with
 * its status and message, and the next one runs. */
static void run_members(const batch_ctx *b, const gf_batch_plan *plan, char *const *names, char *const *hashes,
                        const unsigned char *done, gf_batch_queue *queue, FILE *out, batch_counts *n)
{
    gf_progress prog;
    gf_progress_begin(&prog, "batch", plan->nmember, b->cli->quiet);
    long finished = 0;
    for (long m = 0; m < plan->nmember; m++)
        finished += done[m];
    n->skipped = finished;
    gf_progress_update(&prog, finished);
    for (long m; (m = gf_batch_queue_next(queue)) >= 0;) {
        gf_error merr = {0};
        char statistics[40];
        int status = member_line(b, plan, m, names[m], hashes[m], out, statistics, &merr);
        if (!b->cli->quiet && statistics[0] && strcmp(statistics, "ok") != 0)
            fprintf(stderr, "gyroflume batch: member %s: note: statistics %s\n", names[m], statistics);
        if (status) {
            n->failed++;
            if (m < n->first_fail_member) {
                n->first_fail_member = m;
                n->first_fail = gf_status_exit_code(status);
            }
            if (!b->cli->quiet && merr.message[0])
                fprintf(stderr, "gyroflume batch: member %s: %s\n", names[m], merr.message);
        }
        n->ran++;
        gf_progress_update(&prog, ++finished);
    }
    gf_progress_end(&prog);
}

/* The counts of every rank summed on every rank (the skipped members counted once), and the
 * exit code of the first member that failed in member order. */
static int join_counts(const gf_comm *comm, batch_counts *n, gf_error *err)
{
    long v[3] = {n->ran, n->failed, n->first_fail_member};
    long sum[2] = {v[0], v[1]};
    int rc = gf_comm_allreduce_long(comm, sum, 2, GF_COMM_SUM, err);
    long first = v[2];
    if (rc == GF_OK)
        rc = gf_comm_allreduce_long(comm, &first, 1, GF_COMM_MIN, err);
    long code = first == n->first_fail_member ? n->first_fail : 0; /* the rank that ran it */
    if (rc == GF_OK)
        rc = gf_comm_allreduce_long(comm, &code, 1, GF_COMM_MAX, err);
    if (rc == GF_OK) {
        n->ran = sum[0];
        n->failed = sum[1];
        n->first_fail_member = first;
        n->first_fail = (int)code;
    }
    return rc;
}

/* --member M (a Slurm array task): member M alone, its line into DIR/<name>/member.jsonl
 * (batch_slurm.h), unless that holds an ok result for the same case. Returns the exit code. */
static int run_array_task(const batch_ctx *b, const gf_batch_plan *plan, long m, char *const *names,
                          char *const *hashes)
{
    char path[4400];
    gf_batch_member_result_path(b->dir, names[m], path, sizeof path);
    char *old = gf_cli_read_text(path);
    const char *one[1] = {old};
    int done = old && gf_batch_done(one, 1, names[m], hashes[m]);
    free(old);
    if (done) {
        if (!b->cli->quiet)
            printf("batch: member %s done already (%s)\n", names[m], path);
        return 0;
    }
    gf_error err = {0}, merr = {0};
    char mdir[4200];
    snprintf(mdir, sizeof mdir, "%s/%s", b->dir, names[m]);
    int rc = mkdir_p(mdir, &err);
    gf_output out;
    FILE *f = rc ? NULL : gf_output_fopen(path, &out, &err);
    if (rc == GF_OK && f == NULL)
        rc = err.code;
    if (rc)
        return gf_cli_fail(b->cli, &err);
    char statistics[40];
    int status = member_line(b, plan, m, names[m], hashes[m], f, statistics, &merr);
    if ((rc = gf_output_fclose(&out, f, &err)) != GF_OK)
        return gf_cli_fail(b->cli, &err);
    if (status) {
        fprintf(stderr, "gyroflume batch: member %s: %s\n", names[m], merr.message);
        return gf_status_exit_code(status);
    }
    if (!b->cli->quiet)
        printf("batch: member %s ran; result in %s\n", names[m], path);
    return 0;
}

/* --collect DIR: the members' results of a Slurm batch into DIR/batch.jsonl. */
static int collect(const gf_cli *cli, const char *dir)
{
    gf_error err = {0};
    gf_batch_collected n;
    int rc = gf_batch_collect(dir, &n, &err);
    if (rc)
        return gf_cli_fail(cli, &err);
    if (cli->json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_int(&j, "members", n.members);
        gf_json_int(&j, "ok", n.ok);
        gf_json_int(&j, "failed", n.failed);
        gf_json_int(&j, "missing", n.missing);
        gf_json_string(&j, "results", dir);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (!cli->quiet) {
        printf("batch: collected %ld members (%ld ok, %ld failed, %ld missing) into %s/batch.jsonl\n", n.members,
               n.ok, n.failed, n.missing, dir);
    }
    if (n.missing) {
        fprintf(stderr, "gyroflume batch: %ld member(s) without a result, first %s (%s/%s/member.jsonl): its array "
                        "task has not run or did not finish (see %s/slurm-*.out; submitting the script again runs "
                        "only those)\n",
                n.missing, n.first_missing, dir, n.first_missing, dir);
        return n.first_fail ? n.first_fail : gf_status_exit_code(GF_EINVAL);
    }
    return n.first_fail;
}

/* --slurm: DIR/batch.sbatch and DIR/members.txt. */
static int write_slurm(const batch_ctx *b, const gf_batch_slurm *o, int argc, char **argv, long nmember,
                       char *const *names, char *const *hashes, gf_error *err)
{
    char exe[4096], cwd[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0)
        return GF_ERROR(err, GF_EIO, "cannot find the running program (/proc/self/exe): %s", strerror(errno));
    exe[len] = '\0';
    if (getcwd(cwd, sizeof cwd) == NULL)
        return GF_ERROR(err, GF_EIO, "cannot read the working folder: %s", strerror(errno));
    int rc = gf_batch_slurm_write(b->dir, o, exe, cwd, argc, argv, nmember, names, hashes, err);
    if (rc == GF_OK && b->cli->json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_int(&j, "members", nmember);
        char script[4200];
        snprintf(script, sizeof script, "%s/batch.sbatch", b->dir);
        gf_json_string(&j, "script", script);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (rc == GF_OK && !b->cli->quiet) {
        printf("batch: %ld members as a Slurm job array: sbatch %s/batch.sbatch, then gyroflume batch --collect %s\n",
               nmember, b->dir, b->dir);
    }
    return rc;
}

int gf_cmd_batch(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "batch", usage);
    const char *sweeps[GF_BATCH_SWEEP_MAX + 1];
    int nsweep = 0, resume = 0;
    const char *command = NULL, *collect_dir = NULL;
    int slurm = 0;
    double member = NAN, cpus = 0;
    gf_batch_slurm so = {0};
    const gf_cli_option options[] = {GF_CLI_OPT_REPEAT("--sweep", sweeps, &nsweep, GF_BATCH_SWEEP_MAX),
                                     GF_CLI_OPT_TEXT("--command", &command, "sim|run|bem|mesh"),
                                     GF_CLI_OPT_FLAG("--resume", &resume),
                                     GF_CLI_OPT_FLAG("--slurm", &slurm),
                                     GF_CLI_OPT_TEXT("--partition", &so.partition, NULL),
                                     GF_CLI_OPT_TEXT("--time", &so.time, NULL),
                                     GF_CLI_OPT_NUMBER("--cpus", &cpus),
                                     GF_CLI_OPT_NUMBER("--member", &member),
                                     GF_CLI_OPT_TEXT("--collect", &collect_dir, NULL),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (collect_dir) {
        if (nsweep || slurm || cli.npositional || isfinite(member))
            return gf_cli_usage_error(&cli, "--collect DIR takes no case, sweep, --slurm or --member");
        return collect(&cli, collect_dir);
    }
    if (!slurm && (so.partition || so.time || cpus != 0))
        return gf_cli_usage_error(&cli, "--partition, --time and --cpus go with --slurm");
    if (slurm && isfinite(member))
        return gf_cli_usage_error(&cli, "--member runs one array task of a --slurm batch; give one of them");
    if (!(cpus == 0 || (cpus >= 1 && cpus <= 4096 && cpus == floor(cpus))))
        return gf_cli_value_error(&cli, "--cpus %g: expected a whole number of cpus per task, 1 .. 4096", cpus);
    so.cpus = (int)cpus;
    gf_error serr = {0};
    if (gf_batch_slurm_check(&so, &serr) != GF_OK)
        return gf_cli_value_error(&cli, "%s", serr.message);
    gf_comm *comm = NULL; /* under mpirun: the ranks share the queue; rank 0 reports */
    {
        gf_error cerr = {0};
        if (gf_comm_launched() && gf_comm_world_alloc(&comm, &cerr))
            return gf_cli_fail(&cli, &cerr);
    }
    if (gf_comm_size(comm) > 1 && (slurm || isfinite(member))) {
        gf_comm_world_free(&comm);
        return gf_cli_usage_error(&cli, "--slurm and --member run without mpirun (a Slurm array task is one process)");
    }
    int rank = gf_comm_rank(comm);
    if (rank != 0) {
        cli.quiet = 1;
        cli.json = 0;
    }
    gf_batch_plan plan;
    char command_buf[16];
    int code = batch_plan(&cli, nsweep, sweeps, &command, command_buf, &plan);
    if (code) {
        gf_comm_world_free(&comm);
        return code;
    }
    const char *input = cli.npositional ? cli.positional[0] : NULL; /* the case as given, for members */
    batch_ctx b = {&cli, input, cli.output ? cli.output : "batch", command};
    gf_error err = {0};
    char **names = NULL, **hashes = NULL;
    int rc = member_names(&b, &plan, &names, &hashes, &err);
    if (rc == GF_OK)
        rc = mkdir_p(b.dir, &err);
    if (rc == GF_OK && isfinite(member) && !(member >= 0 && member < plan.nmember && member == floor(member)))
        rc = GF_ERROR(&err, GF_EINVAL, "--member %g: the batch has members 0 .. %ld", member, plan.nmember - 1);
    if (rc == GF_OK && (slurm || isfinite(member))) {
        code = slurm ? (write_slurm(&b, &so, argc, argv, plan.nmember, names, hashes, &err) ? -1 : 0)
                     : run_array_task(&b, &plan, (long)member, names, hashes);
        if (code < 0)
            rc = err.code;
        else {
            for (long m = 0; m < plan.nmember; m++)
                free(names[m]), free(hashes[m]);
            free(names);
            free(hashes);
            gf_batch_plan_release(&plan);
            gf_comm_world_free(&comm);
            return code;
        }
    }
    char results[4200];
    snprintf(results, sizeof results, "%s/batch.jsonl", b.dir);
    unsigned char *done = calloc((size_t)plan.nmember + 1, 1);
    if (rc == GF_OK && done == NULL)
        rc = GF_ERROR(&err, GF_ENOMEM, "no memory for %ld members", plan.nmember);
    /* rank 0 alone reads and rewrites the results file; the others take its done[] */
    if (rc == GF_OK && rank == 0)
        rc = resume_results(results, resume, &plan, names, hashes, done, &err);
    if ((rc = gf_comm_join_status(comm, rc, &err)) == GF_OK)
        rc = gf_comm_bcast(comm, done, (size_t)plan.nmember, 0, &err);
    FILE *out = NULL;
    if (rc == GF_OK && (out = fopen(results, "a")) == NULL)
        rc = GF_ERROR(&err, GF_EIO, "cannot open %s for appending: %s", results, strerror(errno));
    gf_batch_queue *queue = NULL;
    if ((rc = gf_comm_join_status(comm, rc, &err)) == GF_OK && !(queue = gf_batch_queue_alloc(comm, done, plan.nmember, &err)))
        rc = err.code;
    batch_counts n = {.first_fail_member = plan.nmember};
    if ((rc = gf_comm_join_status(comm, rc, &err)) == GF_OK) {
        run_members(&b, &plan, names, hashes, done, queue, out, &n);
        if (fclose(out) != 0)
            rc = GF_ERROR(&err, GF_EIO, "closing %s failed", results);
        out = NULL;
        rc = gf_comm_join_status(comm, rc, &err);
        if (rc == GF_OK)
            rc = join_counts(comm, &n, &err);
    }
    if (out)
        fclose(out);
    gf_batch_queue_free(&queue);
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_int(&j, "members", plan.nmember);
        gf_json_int(&j, "ran", n.ran);
        gf_json_int(&j, "skipped", n.skipped);
        gf_json_int(&j, "failed", n.failed);
        gf_json_string(&j, "command", command);
        gf_json_string(&j, "results", results);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (rc == GF_OK && !cli.quiet) {
        printf("batch: %ld members (%ld ran, %ld skipped as done, %ld failed); results in %s\n", plan.nmember, n.ran,
               n.skipped, n.failed, results);
    }
    for (long m = 0; names && m < plan.nmember; m++)
        free(names[m]);
    for (long m = 0; hashes && m < plan.nmember; m++)
        free(hashes[m]);
    free(names);
    free(hashes);
    free(done);
    gf_batch_plan_release(&plan);
    gf_comm_world_free(&comm);
    if (rc) /* (joined: every rank holds the same error; rank 0 prints it) */
        return rank == 0 ? gf_cli_fail(&cli, &err) : gf_status_exit_code(err.code ? err.code : GF_EINTERNAL);
    return n.first_fail;
}
