#include "solver/cli/cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void gf_cli_init(gf_cli *cli, const char *command, const char *usage)
{
    memset(cli, 0, sizeof *cli);
    cli->command = command;
    cli->usage = usage;
}

int gf_cli_usage_error(const gf_cli *cli, const char *format, ...)
{
    fprintf(stderr, "gyroflume %s: ", cli->command);
    va_list ap;
    va_start(ap, format);
    vfprintf(stderr, format, ap);
    va_end(ap);
    fprintf(stderr, " (try gyroflume %s --help)\n", cli->command);
    return GF_EXIT_USAGE;
}

/* The value of an option that takes one (argv[*i + 1]); prints an error and returns NULL if missing. */
static const char *option_value(gf_cli *cli, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        gf_cli_usage_error(cli, "option %s needs a value", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

/* If argv[*i] is a common option, consume it (and its value, advancing *i) and return 1;
 * a positional argument is stored and 1 returned; return 0 if it is not recognised
 * (the command handles it), -1 after printing a usage error. */
static int common_option(gf_cli *cli, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0)
        return cli->help = 1;
    if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)
        return cli->quiet = 1;
    if (strcmp(a, "--json") == 0)
        return cli->json = 1;
    if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
        cli->output = option_value(cli, argc, argv, i);
        return cli->output ? 1 : -1;
    }
    if (strcmp(a, "--set") == 0) {
        const char *v = option_value(cli, argc, argv, i);
        if (v == NULL)
            return -1;
        if (cli->nset >= GF_CLI_SET_MAX) {
            gf_cli_usage_error(cli, "at most %d --set options", GF_CLI_SET_MAX);
            return -1;
        }
        cli->set[cli->nset++] = v;
        return 1;
    }
    if (strncmp(a, "--set=", 6) == 0 && cli->nset < GF_CLI_SET_MAX) {
        cli->set[cli->nset++] = a + 6;
        return 1;
    }
    if (a[0] != '-' || strcmp(a, "-") == 0) {
        if (cli->npositional >= 8) {
            gf_cli_usage_error(cli, "too many arguments ('%s')", a);
            return -1;
        }
        cli->positional[cli->npositional++] = a;
        return 1;
    }
    return 0;
}

/* For an argument the command does not handle itself: a common option or a positional
 * (consumed: returns 0), else print "unknown option" and return GF_EXIT_USAGE (or the usage
 * code of a malformed common option). */
static int other_argument(gf_cli *cli, int argc, char **argv, int *i)
{
    int used = common_option(cli, argc, argv, i);
    if (used < 0)
        return GF_EXIT_USAGE;
    if (!used)
        return gf_cli_usage_error(cli, "unknown option '%s'", argv[*i]);
    return 0;
}

/* Is value one of the '|'-separated words of choices? */
static int is_choice(const char *value, const char *choices)
{
    size_t n = strlen(value);
    for (const char *p = choices; *p;) {
        const char *bar = strchr(p, '|');
        size_t m = bar ? (size_t)(bar - p) : strlen(p);
        if (m == n && strncmp(p, value, n) == 0)
            return 1;
        p += m + (bar != NULL);
    }
    return 0;
}

/* Consume argv[*i], an option of the table: 0, or the exit code after a usage error. */
static int parse_option(gf_cli *cli, int argc, char **argv, int *i, const gf_cli_option *o)
{
    if (o->kind == GF_CLI_FLAG) {
        *(int *)o->value = 1;
        return 0;
    }
    const char *v = option_value(cli, argc, argv, i);
    if (v == NULL)
        return GF_EXIT_USAGE;
    switch (o->kind) {
    case GF_CLI_TEXT:
        if (o->choices && !is_choice(v, o->choices))
            return gf_cli_usage_error(cli, "%s %s: expected one of %s", o->name, v, o->choices);
        *(const char **)o->value = v;
        return 0;
    case GF_CLI_NUMBER: {
        char *end;
        double x = strtod(v, &end);
        if (end == v || *end || !isfinite(x))
            return gf_cli_usage_error(cli, "%s %s: expected a number", o->name, v);
        *(double *)o->value = x;
        return 0;
    }
    case GF_CLI_REPEAT:
        if (*o->count >= o->max)
            return gf_cli_usage_error(cli, "%s given more than %d time(s)", o->name, o->max);
        ((const char **)o->value)[(*o->count)++] = v;
        return 0;
    default:
        return gf_cli_usage_error(cli, "%s: option kind %d unknown (a bug)", o->name, (int)o->kind);
    }
}

int gf_cli_parse(gf_cli *cli, int argc, char **argv, const gf_cli_option *options)
{
    for (int i = 1; i < argc; i++) {
        const gf_cli_option *o = options;
        while (o && o->name && strcmp(o->name, argv[i]) != 0)
            o++;
        int rc = (o && o->name) ? parse_option(cli, argc, argv, &i, o) : other_argument(cli, argc, argv, &i);
        if (rc)
            return rc;
    }
    if (cli->help)
        fputs(cli->usage, stdout);
    return 0;
}

int gf_cli_parse_doubles(const char *text, double *out, int max, gf_error *err)
{
    int n = 0;
    const char *p = text;
    while (*p) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v))
            return GF_ERROR(err, GF_EINVAL, "'%s': expected comma-separated numbers", text), -1;
        if (n >= max)
            return GF_ERROR(err, GF_EINVAL, "'%s': at most %d numbers", text, max), -1;
        out[n++] = v;
        p = end;
        if (*p == ',')
            p++;
        else if (*p)
            return GF_ERROR(err, GF_EINVAL, "'%s': unexpected '%c'", text, *p), -1;
    }
    return n;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcasecmp(s + n - m, suffix) == 0;
}

int gf_cli_data_file(const char *rel, char *out, size_t n)
{
    /* PREFIX of an installed PREFIX/bin/gyroflume: the running executable's path without its
     * last two components (/proc/self/exe has the symbolic links resolved). */
    char share[4096];
    ssize_t len = readlink("/proc/self/exe", share, sizeof share - 1);
    share[len > 0 ? len : 0] = '\0';
    for (int up = 0; up < 2; up++) {
        char *slash = strrchr(share, '/');
        if (slash == NULL) {
            share[0] = '\0';
            break;
        }
        *slash = '\0';
    }
    if (len > 0 && strlen(share) + sizeof "/share/gyroflume" <= sizeof share)
        strcat(share, "/share/gyroflume");
    else
        share[0] = '\0';
    const char *env = getenv("GYROFLUME_DATA");
    const char *roots[] = {NULL, env && *env ? env : NULL, *share ? share : NULL, GF_SOURCE_DIR};
    for (size_t i = 0; i < sizeof roots / sizeof *roots; i++) {
        if (i > 0 && roots[i] == NULL)
            continue;
        if (i == 0)
            snprintf(out, n, "%s", rel);
        else
            snprintf(out, n, "%s/%s", roots[i], rel);
        if (access(out, R_OK) == 0)
            return 0;
    }
    snprintf(out, n, "the working directory, $GYROFLUME_DATA (%s), %s, %s", env && *env ? env : "unset",
             *share ? share : "(no executable path)", GF_SOURCE_DIR);
    return -1;
}

gf_case *gf_cli_load_case(const gf_cli *cli, const char *input, gf_error *err)
{
    gf_case *c = gf_case_alloc(err);
    if (c == NULL)
        return NULL;
    int rc = GF_OK;
    char path[8192];
    if (input == NULL) {
        if (gf_cli_data_file("cases/tug.cfg", path, sizeof path) != 0)
            rc = GF_ERROR(err, GF_EIO, "no case given and the default cases/tug.cfg was not found in %s", path);
        else
            rc = gf_case_load_file(c, path, err);
    } else if (ends_with(input, ".cfg") && input[0] != '/' && access(input, F_OK) != 0 &&
               gf_cli_data_file(input, path, sizeof path) == 0) {
        rc = gf_case_load_file(c, path, err);
    } else if (ends_with(input, ".cfg")) {
        rc = gf_case_load_file(c, input, err);
    } else {
        char set[4200];
        snprintf(set, sizeof set, "mesh.file=\"%s\"", input);
        rc = gf_case_set(c, "mesh.source=file", err);
        if (rc == GF_OK)
            rc = gf_case_set(c, set, err);
    }
    for (int i = 0; rc == GF_OK && i < cli->nset; i++)
        rc = gf_case_set(c, cli->set[i], err);
    if (rc != GF_OK)
        gf_case_free(&c);
    return c;
}

char *gf_cli_read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *s = malloc(cap);
    while (s) {
        if (n + 1 >= cap) {
            char *t = realloc(s, cap *= 2);
            if (t == NULL) {
                free(s);
                s = NULL;
                break;
            }
            s = t;
        }
        size_t got = fread(s + n, 1, cap - n - 1, f);
        if (got == 0)
            break;
        n += got;
    }
    fclose(f);
    if (s)
        s[n] = '\0';
    return s;
}

int gf_cli_fail(const gf_cli *cli, const gf_error *err)
{
    if (err->code == GF_OK)
        return 0;
    fprintf(stderr, "gyroflume %s: %s\n", cli->command, err->message);
    return gf_status_exit_code(err->code);
}

int gf_cli_open_case(gf_cli *cli, gf_case **out, gf_error *err)
{
    *out = NULL;
    if (cli->npositional > 1)
        return gf_cli_usage_error(cli, "one case file at most");
    *out = gf_cli_load_case(cli, cli->npositional ? cli->positional[0] : NULL, err);
    return *out ? 0 : gf_cli_fail(cli, err);
}
