/* gyroflume batch: the cartesian product of sweeps over case keys, each member run in this
 * process in sequence, one JSON result line per member in DIR/batch.jsonl, resumable. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cases/case.h"
#include "solver/setup/batch.h"
#include "solver/base/json_read.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/base/json.h"
#include "solver/cli/progress.h"
#include "solver/io/run_h5.h"
#include "solver/setup/td_case.h"

/* The BEM lands from another branch: `gyroflume bem` is called only in a build that has it. */
#if defined(__has_include)
#if __has_include("solver/bem/bem.h")
#define GF_HAVE_BEM 1
#endif
#endif
void gf_sim_print_summary(gf_json *j, const char *key, const gf_td_summary *s); /* solver/cmd_sim.c */

static const char usage[] =
    "usage: gyroflume batch [CASE.cfg] --sweep key=v1,v2,... [--sweep key2=...]... [-o DIR]\n"
    "                       [--command sim|run|bem|mesh] [--resume] [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Runs the cartesian product of the sweeps (the last sweep varies fastest), each member the\n"
    "case with its values as --set overrides, one after another in this process. Sweeps come\n"
    "from --sweep and from the case key study.sweep (\"key=a,b; key2=c,d\"). Each member writes\n"
    "DIR/<member>/run.h5 (run also run_gyro_off.h5; bem hydro.h5; mesh mesh.vtu and mesh.gdf) and\n"
    "one JSON line in DIR/batch.jsonl: member, name, command, overrides, case_hash, ok,\n"
    "exit_code, output, wall_s and the command's --json result. A member that fails is recorded\n"
    "(ok false) and the batch goes on. `gyroflume report DIR` turns the results into report.md.\n"
    "\n"
    "  --sweep k=v,..  a key of the case schema and its values (repeatable)\n"
    "  -o DIR          results folder (default ./batch); created if missing\n"
    "  --command C     sim (default, or study.command): one time-domain run per member;\n"
    "                  run: mesh, cached BEM (DIR/cache) and sim with the gyro off and on;\n"
    "                  bem: hydro.h5 per member; mesh: mesh and hydrostatics per member\n"
    "  --resume        keep the members of DIR/batch.jsonl that finished (same name and case\n"
    "                  hash) and run the others; without it an existing batch.jsonl is an error\n"
    "  --set k=v       override a case key for every member (before the sweep values)\n"
    "  --json          print {\"members\", \"ran\", \"skipped\", \"failed\", \"results\"}\n"
    "  --quiet         no progress bar, no notes\n"
    "\n"
    "exit codes: 0 every member succeeded, 1 bad input or a member failed, 2 usage error, 3 I/O\n";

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

/* Call a subcommand in this process with stdout and stderr going to temporary files; returns
 * its exit code, its stdout in *out (malloc'ed) and the last line of its stderr in msg (the
 * error message, which is also passed on to our stderr unless quiet). */
static int call_captured(int (*fn)(int, char **), int argc, char **argv, const char *dir, int quiet, char **out,
                         char *msg, size_t msgsize)
{
    *out = NULL;
    msg[0] = '\0';
    char tout[4200], terr[4200];
    snprintf(tout, sizeof tout, "%s/.stdout.XXXXXX", dir);
    snprintf(terr, sizeof terr, "%s/.stderr.XXXXXX", dir);
    int fd = mkstemp(tout);
    if (fd < 0)
        return -1;
    int fe = mkstemp(terr);
    if (fe < 0) {
        close(fd);
        unlink(tout);
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    int saved = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
    dup2(fd, STDOUT_FILENO);
    dup2(fe, STDERR_FILENO);
    close(fd);
    close(fe);
    int code = fn(argc, argv);
    fflush(stdout);
    fflush(stderr);
    dup2(saved, STDOUT_FILENO);
    dup2(saved_err, STDERR_FILENO);
    close(saved);
    close(saved_err);
    *out = gf_cli_read_text(tout);
    unlink(tout);
    char *e = gf_cli_read_text(terr);
    unlink(terr);
    if (e) {
        if (!quiet)
            fputs(e, stderr);
        size_t n = strlen(e);
        while (n && (e[n - 1] == '\n' || e[n - 1] == '\r'))
            e[--n] = '\0';
        const char *last = strrchr(e, '\n');
        snprintf(msg, msgsize, "%s", last ? last + 1 : e);
        free(e);
    }
    return code;
}

/* One time-domain run through the library (sim.model = cummins). */
static int run_sim_library(const gf_case *c, const char *out_path, char **json, gf_error *err)
{
    gf_sim s;
    int rc = gf_sim_setup(c, NULL, 1, &s, err);
    if (rc)
        return rc;
    rc = gf_sim_run(&s, NULL, NULL, err);
    if (rc == GF_OK) {
        gf_run_meta meta = {.case_text = gf_case_text(c), .case_hash = gf_case_hash(c), .radiation = s.radiation,
                            .dt = s.params.dt, .anti_roll_rate = NAN};
        rc = gf_run_h5_write(out_path, gf_td_get_results(s.td), s.waves, &meta, err);
    }
    if (rc == GF_OK) {
        size_t len = 0;
        FILE *m = open_memstream(json, &len);
        if (m == NULL) {
            rc = GF_ERROR(err, GF_ENOMEM, "no memory for the result text");
        } else {
            gf_json j;
            gf_json_init(&j, m, 0);
            gf_sim_print_summary(&j, NULL, &gf_td_get_results(s.td)->summary);
            fclose(m);
        }
    }
    gf_sim_release(&s);
    return rc;
}

/* Run member m; fills *json (the command's result or NULL), *output (relative path) and
 * returns the process-style exit code (0 = success). */
static int run_member(const batch_ctx *b, const gf_batch_plan *p, long m, const gf_case *c, const char *name,
                      char **json, char *output, size_t outsize, gf_error *err)
{
    char mdir[4200], path[4400];
    snprintf(mdir, sizeof mdir, "%s/%s", b->dir, name);
    int rc = mkdir_p(mdir, err);
    if (rc)
        return gf_status_exit_code(rc);
    const char *file = strcmp(b->command, "bem") == 0 ? "hydro.h5" : strcmp(b->command, "mesh") == 0 ? "mesh.vtu"
                                                                                                       : "run.h5";
    snprintf(output, outsize, "%s/%s", name, file);
    snprintf(path, sizeof path, "%s/%s", mdir, file);
    if (strcmp(b->command, "sim") == 0 && strcmp(gf_case_string(c, "sim.model"), "cummins") == 0) {
        rc = run_sim_library(c, path, json, err);
        return rc ? gf_status_exit_code(rc) : 0;
    }
    int (*fn)(int, char **) = NULL;
    if (strcmp(b->command, "sim") == 0)
        fn = gf_cmd_sim;
    else if (strcmp(b->command, "mesh") == 0)
        fn = gf_cmd_mesh;
    else if (strcmp(b->command, "run") == 0)
        fn = gf_cmd_run;
#ifdef GF_HAVE_BEM
    else if (strcmp(b->command, "bem") == 0)
        fn = gf_cmd_bem;
#endif
    if (fn == NULL) {
        GF_ERROR(err, GF_EUNSUPPORTED, "this build has no `gyroflume %s` command", b->command);
        return gf_status_exit_code(GF_EUNSUPPORTED);
    }
    /* argv: NAME [CASE] -o PATH [--cache DIR] --json --quiet --set (common) --set (member) */
    char *argv[16 + 2 * (GF_CLI_SET_MAX + GF_BATCH_SWEEP_MAX)];
    char overrides[GF_BATCH_SWEEP_MAX][4096], cache[4200];
    int n = 0;
    argv[n++] = (char *)b->command;
    if (b->input)
        argv[n++] = (char *)b->input;
    argv[n++] = "-o";
    argv[n++] = strcmp(b->command, "mesh") == 0 ? mdir : path;
    if (strcmp(b->command, "run") == 0) {
        snprintf(cache, sizeof cache, "%s/cache", b->dir);
        argv[n++] = "--cache";
        argv[n++] = cache;
    }
    argv[n++] = "--json";
    argv[n++] = "--quiet";
    for (int k = 0; k < b->cli->nset; k++) {
        argv[n++] = "--set";
        argv[n++] = (char *)b->cli->set[k];
    }
    for (int k = 0; k < p->nsweep; k++) {
        gf_batch_member_override(p, m, k, overrides[k], sizeof overrides[k]);
        argv[n++] = "--set";
        argv[n++] = overrides[k];
    }
    argv[n] = NULL;
    char msg[GF_ERROR_MESSAGE_MAX / 2];
    int code = call_captured(fn, n, argv, mdir, b->cli->quiet, json, msg, sizeof msg);
    if (code < 0) {
        GF_ERROR(err, GF_EIO, "cannot create a temporary file in %s", mdir);
        return gf_status_exit_code(GF_EIO);
    }
    if (code != 0)
        GF_ERROR(err, GF_EINVAL, "exit code %d: %s", code, msg[0] ? msg : "(no message)");
    return code;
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
                       const char *hash, int code, const char *output, double wall, const char *json,
                       const char *message)
{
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
    gf_json_bool(&j, "ok", code == 0);
    gf_json_int(&j, "exit_code", code);
    gf_json_string(&j, "output", output);
    gf_json_number(&j, "wall_s", wall);
    if (message && *message)
        gf_json_string(&j, "error", message);
    /* the command's own JSON object, verbatim (it was checked to parse) */
    fprintf(f, ",\"result\":%s}\n", json && *json ? json : "null");
    fflush(f);
    fsync(fileno(f));
}

int gf_cmd_batch(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "batch", usage);
    const char *sweeps[GF_BATCH_SWEEP_MAX + 1];
    int nsweep = 0, resume = 0;
    const char *command = NULL;
    const gf_cli_option options[] = {GF_CLI_OPT_REPEAT("--sweep", sweeps, &nsweep, GF_BATCH_SWEEP_MAX),
                                     GF_CLI_OPT_TEXT("--command", &command, "sim|run|bem|mesh"),
                                     GF_CLI_OPT_FLAG("--resume", &resume),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    gf_error err = {0};
    gf_case *base = NULL;
    const char *input = cli.npositional ? cli.positional[0] : NULL; /* the case as given, for members */
    int rc_case = gf_cli_open_case(&cli, &base, &err);
    if (rc_case)
        return rc_case;
    gf_batch_plan plan;
    gf_batch_plan_init(&plan);
    int rc = gf_batch_plan_add_list(&plan, gf_case_string(base, "study.sweep"), &err);
    for (int k = 0; rc == GF_OK && k < nsweep; k++)
        rc = gf_batch_plan_add(&plan, sweeps[k], &err);
    if (rc == GF_OK && plan.nsweep == 0)
        rc = GF_ERROR(&err, GF_EINVAL, "nothing to sweep: give --sweep key=v1,v2,... or study.sweep in the case");
    char command_buf[16];
    if (command == NULL) {
        snprintf(command_buf, sizeof command_buf, "%s", gf_case_string(base, "study.command"));
        command = command_buf;
    }
    gf_case_free(&base);
    if (rc) {
        gf_batch_plan_release(&plan);
        return gf_cli_fail(&cli, &err);
    }
    batch_ctx b = {&cli, input, cli.output ? cli.output : "batch", command};

    /* Every member's case first: a bad value fails before anything runs. */
    char **names = calloc((size_t)plan.nmember, sizeof *names);
    char **hashes = calloc((size_t)plan.nmember, sizeof *hashes);
    if (names == NULL || hashes == NULL)
        rc = GF_ERROR(&err, GF_ENOMEM, "no memory for %ld members", plan.nmember);
    for (long m = 0; rc == GF_OK && m < plan.nmember; m++) {
        gf_case *c = member_case(&cli, input, &plan, m, &err);
        if (c == NULL) {
            rc = err.code ? err.code : GF_EINVAL;
            break;
        }
        names[m] = malloc(GF_BATCH_NAME_MAX);
        hashes[m] = strdup(gf_case_hash(c));
        if (names[m])
            gf_batch_member_name(&plan, m, names[m], GF_BATCH_NAME_MAX);
        gf_case_free(&c);
        if (names[m] == NULL || hashes[m] == NULL)
            rc = GF_ERROR(&err, GF_ENOMEM, "no memory");
    }
    if (rc == GF_OK)
        rc = mkdir_p(b.dir, &err);

    /* The results file: on --resume keep the finished members' lines (rewritten atomically). */
    char results[4200], tmp[4300];
    snprintf(results, sizeof results, "%s/batch.jsonl", b.dir);
    char *old = NULL;
    char **lines = NULL;
    int nlines = 0;
    if (rc == GF_OK && (old = gf_cli_read_text(results)) != NULL && *old && !resume)
        rc = GF_ERROR(&err, GF_EINVAL, "%s exists: give --resume to continue that batch, or another -o folder",
                      results);
    unsigned char *done = calloc((size_t)plan.nmember + 1, 1);
    if (rc == GF_OK && old) {
        lines = calloc(MAX_LINES, sizeof *lines);
        for (char *s = old, *nl; lines && s && *s && nlines < MAX_LINES; s = nl ? nl + 1 : NULL) {
            nl = strchr(s, '\n');
            if (nl)
                *nl = '\0';
            lines[nlines++] = s;
        }
        FILE *f = NULL;
        snprintf(tmp, sizeof tmp, "%s.tmp.%ld", results, (long)getpid());
        if (lines == NULL || done == NULL || (f = fopen(tmp, "w")) == NULL)
            rc = GF_ERROR(&err, GF_EIO, "cannot rewrite %s", results);
        for (long m = 0; rc == GF_OK && m < plan.nmember; m++) {
            for (int i = 0; i < nlines && !done[m]; i++) {
                const char *one[1] = {lines[i]};
                if (gf_batch_done(one, 1, names[m], hashes[m])) {
                    fprintf(f, "%s\n", lines[i]);
                    done[m] = 1;
                }
            }
        }
        if (f) {
            if (fclose(f) != 0 && rc == GF_OK)
                rc = GF_ERROR(&err, GF_EIO, "writing %s failed", tmp);
            if (rc == GF_OK && rename(tmp, results) != 0)
                rc = GF_ERROR(&err, GF_EIO, "cannot rename %s to %s", tmp, results);
            if (rc)
                remove(tmp);
        }
    }
    free(lines);
    free(old);
    FILE *out = NULL;
    if (rc == GF_OK && (out = fopen(results, "a")) == NULL)
        rc = GF_ERROR(&err, GF_EIO, "cannot open %s for appending: %s", results, strerror(errno));
    long ran = 0, skipped = 0, failed = 0;
    int first_fail = 0;
    if (rc == GF_OK) {
        gf_progress prog;
        gf_progress_begin(&prog, "batch", plan.nmember, cli.quiet);
        for (long m = 0; m < plan.nmember; m++) {
            if (done[m]) {
                skipped++;
                gf_progress_update(&prog, m + 1);
                continue;
            }
            gf_error merr = {0};
            gf_case *c = member_case(&cli, input, &plan, m, &merr);
            char *json = NULL, output[4400] = "";
            double t0 = gf_wall_time();
            int code = c ? run_member(&b, &plan, m, c, names[m], &json, output, sizeof output, &merr)
                         : gf_status_exit_code(merr.code);
            double wall = gf_wall_time() - t0;
            if (json) {
                compact(json);
                gf_jv *v = NULL;
                gf_error perr = {0};
                if (*json && gf_jv_parse(json, &v, &perr) != GF_OK) {
                    if (code == 0)
                        GF_ERROR(&merr, GF_EINTERNAL, "the member's output is not JSON: %s", perr.message);
                    code = code ? code : gf_status_exit_code(GF_EINTERNAL);
                    free(json);
                    json = NULL;
                }
                gf_jv_free(&v);
            }
            write_line(out, &b, &plan, m, names[m], hashes[m], code, output, wall, json, code ? merr.message : NULL);
            if (code) {
                failed++;
                if (!first_fail)
                    first_fail = code;
                if (!cli.quiet && merr.message[0])
                    fprintf(stderr, "gyroflume batch: member %s: %s\n", names[m], merr.message);
            }
            ran++;
            free(json);
            gf_case_free(&c);
            gf_progress_update(&prog, m + 1);
        }
        gf_progress_end(&prog);
        if (fclose(out) != 0)
            rc = GF_ERROR(&err, GF_EIO, "closing %s failed", results);
    }
    if (rc == GF_OK) {
        if (cli.json) {
            gf_json j;
            gf_json_init(&j, stdout, 1);
            gf_json_object_begin(&j, NULL);
            gf_json_int(&j, "members", plan.nmember);
            gf_json_int(&j, "ran", ran);
            gf_json_int(&j, "skipped", skipped);
            gf_json_int(&j, "failed", failed);
            gf_json_string(&j, "command", command);
            gf_json_string(&j, "results", results);
            gf_json_object_end(&j);
            gf_json_finish(&j);
        } else if (!cli.quiet) {
            printf("batch: %ld members (%ld ran, %ld skipped as done, %ld failed); results in %s\n", plan.nmember,
                   ran, skipped, failed, results);
        }
    }
    for (long m = 0; names && m < plan.nmember; m++)
        free(names[m]);
    for (long m = 0; hashes && m < plan.nmember; m++)
        free(hashes[m]);
    free(names);
    free(hashes);
    free(done);
    gf_batch_plan_release(&plan);
    if (rc)
        return gf_cli_fail(&cli, &err);
    return first_fail ? first_fail : 0;
}
