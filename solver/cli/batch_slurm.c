#include "solver/cli/batch_slurm.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/json_read.h"
#include "solver/base/output_file.h"
#include "solver/cli/cli.h"
#include "solver/setup/batch.h"

int gf_batch_slurm_check(const gf_batch_slurm *o, gf_error *err)
{
    if (o->time) {
        int ok = *o->time != '\0';
        for (const char *c = o->time; *c; c++)
            ok = ok && (isdigit((unsigned char)*c) || *c == ':' || *c == '-');
        if (!ok)
            return GF_ERROR(err, GF_EINVAL,
                            "--time '%s': expected a Slurm time limit of digits, ':' and '-' (30, 2:00:00, 1-00)",
                            o->time);
    }
    if (o->partition) {
        int ok = *o->partition != '\0';
        for (const char *c = o->partition; *c; c++)
            ok = ok && (isalnum((unsigned char)*c) || *c == '_' || *c == '.' || *c == '-');
        if (!ok)
            return GF_ERROR(err, GF_EINVAL, "--partition '%s': expected a partition name of [A-Za-z0-9_.-]",
                            o->partition);
    }
    if (o->cpus < 0 || o->cpus > 4096)
        return GF_ERROR(err, GF_EINVAL, "--cpus %d: expected 1 .. 4096 cpus per task", o->cpus);
    return GF_OK;
}

/* s in single quotes for sh: ' becomes '\''. */
static void put_quoted(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputs("'\\''", f);
        else
            fputc(*s, f);
    }
    fputc('\'', f);
}

/* Options of the writing command line that the array tasks do not take (with their value). */
static int slurm_option(const char *a)
{
    if (strcmp(a, "--slurm") == 0)
        return 1;
    if (strcmp(a, "--partition") == 0 || strcmp(a, "--time") == 0 || strcmp(a, "--cpus") == 0)
        return 2;
    return 0;
}

void gf_batch_member_result_path(const char *dir, const char *name, char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s/member.jsonl", dir, name);
}

int gf_batch_slurm_write(const char *dir, const gf_batch_slurm *o, const char *exe, const char *cwd, int argc,
                         char **argv, long nmember, char *const *names, char *const *hashes, gf_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/members.txt", dir);
    gf_output out;
    FILE *f = gf_output_fopen(path, &out, err);
    if (f == NULL)
        return err->code;
    for (long m = 0; m < nmember; m++)
        fprintf(f, "%ld %s %s\n", m, names[m], hashes[m]);
    int rc = gf_output_fclose(&out, f, err);
    if (rc)
        return rc;
    snprintf(path, sizeof path, "%s/batch.sbatch", dir);
    if ((f = gf_output_fopen(path, &out, err)) == NULL)
        return err->code;
    /* The output path of a task's log is read by slurmd relative to the job's working folder,
     * which the script sets: DIR as given resolves there like the tasks' -o DIR. */
    fprintf(f,
            "#!/bin/sh\n"
            "# gyroflume batch as a Slurm job array: array task i runs member i of %ld (members.txt) and\n"
            "# writes <member>/member.jsonl in its folder; a task whose result is there (ok, same case) returns at\n"
            "# once, so the script can be submitted again. Submit: sbatch %s; then merge the results into\n"
            "# batch.jsonl: gyroflume batch --collect %s\n",
            nmember, path, dir);
    fprintf(f, "#SBATCH --job-name=gyroflume-batch\n");
    fprintf(f, "#SBATCH --array=0-%ld\n", nmember - 1);
    fprintf(f, "#SBATCH --chdir=%s\n", cwd);
    fprintf(f, "#SBATCH --output=%s/slurm-%%A_%%a.out\n", dir);
    fprintf(f, "#SBATCH --ntasks=1\n");
    if (o->cpus > 0)
        fprintf(f, "#SBATCH --cpus-per-task=%d\n", o->cpus);
    if (o->partition)
        fprintf(f, "#SBATCH --partition=%s\n", o->partition);
    if (o->time)
        fprintf(f, "#SBATCH --time=%s\n", o->time);
    fprintf(f, "cd ");
    put_quoted(f, cwd);
    fprintf(f, " || exit 3\n");
    /* one member per task: its OpenMP threads on the task's cpus */
    fprintf(f, "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    fprintf(f, "exec ");
    put_quoted(f, exe);
    fprintf(f, " batch");
    for (int i = 1; i < argc; i++) {
        int skip = slurm_option(argv[i]);
        if (skip) {
            i += skip - 1;
            continue;
        }
        fputc(' ', f);
        put_quoted(f, argv[i]);
    }
    fprintf(f, " --member \"$SLURM_ARRAY_TASK_ID\" --quiet\n");
    return gf_output_fclose(&out, f, err);
}

/* The result line of DIR/<name>/member.jsonl for this case hash: 1 ok, 0 failed (*line the
 * text, to free), -1 none. */
static int member_result(const char *dir, const char *name, const char *hash, char **line)
{
    char path[4400];
    gf_batch_member_result_path(dir, name, path, sizeof path);
    *line = gf_cli_read_text(path);
    if (*line == NULL)
        return -1;
    char *nl = strchr(*line, '\n');
    if (nl)
        *nl = '\0';
    int state = -1;
    gf_jv *v = NULL;
    gf_error e = {0};
    if (gf_jv_parse(*line, &v, &e) == GF_OK) {
        const char *n = gf_jv_string_at(v, "name"), *h = gf_jv_string_at(v, "case_hash");
        const gf_jv *ok = gf_jv_get(v, "ok");
        if (n && h && ok && ok->type == GF_JV_BOOL && strcmp(n, name) == 0 && strcmp(h, hash) == 0)
            state = ok->number == 1 ? 1 : 0;
    }
    gf_jv_free(&v);
    if (state < 0) {
        free(*line);
        *line = NULL;
    }
    return state;
}

int gf_batch_collect(const char *dir, gf_batch_collected *n, gf_error *err)
{
    memset(n, 0, sizeof *n);
    char path[4200];
    snprintf(path, sizeof path, "%s/members.txt", dir);
    char *list = gf_cli_read_text(path);
    if (list == NULL)
        return GF_ERROR(err, GF_EIO, "cannot read %s: not a batch written with --slurm", path);
    snprintf(path, sizeof path, "%s/batch.jsonl", dir);
    gf_output out;
    FILE *f = gf_output_fopen(path, &out, err);
    int rc = f ? GF_OK : err->code;
    int lineno = 0;
    for (char *s = list, *nl; rc == GF_OK && s && *s; s = nl ? nl + 1 : NULL) {
        nl = strchr(s, '\n');
        if (nl)
            *nl = '\0';
        lineno++;
        long m;
        char name[GF_BATCH_NAME_MAX], hash[80];
        if (sscanf(s, "%ld %255s %79s", &m, name, hash) != 3 || m != n->members) {
            rc = GF_ERROR(err, GF_EINVAL, "%s/members.txt line %d: expected \"%ld <name> <case hash>\"", dir, lineno,
                          n->members);
            break;
        }
        n->members++;
        char *line = NULL;
        int state = member_result(dir, name, hash, &line);
        if (state < 0) {
            if (n->missing++ == 0)
                snprintf(n->first_missing, sizeof n->first_missing, "%s", name);
            continue;
        }
        fprintf(f, "%s\n", line);
        if (state == 1) {
            n->ok++;
        } else {
            n->failed++;
            gf_jv *v = NULL;
            gf_error e = {0};
            if (!n->first_fail && gf_jv_parse(line, &v, &e) == GF_OK) {
                const gf_jv *code = gf_jv_get(v, "exit_code");
                n->first_fail = code && code->type == GF_JV_NUMBER && code->number > 0 ? (int)code->number : 1;
            }
            gf_jv_free(&v);
        }
        free(line);
    }
    if (f) {
        if (rc)
            fclose(f), gf_output_abort(&out);
        else
            rc = gf_output_fclose(&out, f, err);
    }
    free(list);
    return rc;
}
