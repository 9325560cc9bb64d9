/* gyroflume case: check a case file, print its effective text and hash, list the keys. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/base/json.h"

static const char usage[] =
    "usage: gyroflume case [CASE.cfg] [--set key=value]... [--json] [--quiet]\n"
    "       gyroflume case --keys [--markdown]\n"
    "\n"
    "Checks a case file against the schema (unknown keys, types and ranges are errors naming\n"
    "the file, line and key), applies --set overrides, and prints the effective case text\n"
    "(the keys that were set, sorted) and its SHA-256 hash, which every output file records.\n"
    "Without CASE, the default case cases/tug.cfg.\n"
    "\n"
    "  --keys       list every key with its type, default, range and meaning\n"
    "  --markdown   with --keys: as a Markdown table (cases/README.md is made this way)\n"
    "  --set k=v    override a key (repeatable)\n"
    "  --json       print {\"source\", \"hash\", \"text\"} as one JSON object\n"
    "  --quiet      print nothing on success (check only)\n"
    "\n"
    "exit codes: 0 valid, 1 invalid case, 2 usage error, 3 file not readable\n";

static const char *type_name(int t)
{
    switch (t) {
    case GF_KEY_DOUBLE: return "number";
    case GF_KEY_INT: return "integer";
    case GF_KEY_BOOL: return "bool";
    case GF_KEY_STRING: return "string";
    default: return "numbers";
    }
}

static void print_keys(int markdown)
{
    int n;
    const gf_case_key *k = gf_case_schema(&n);
    if (markdown)
        printf("| key | type | default | range or choices | unit | meaning |\n|---|---|---|---|---|---|\n");
    for (int i = 0; i < n; i++) {
        char range[160] = "";
        if (k[i].type == GF_KEY_STRING)
            snprintf(range, sizeof range, "%s", k[i].choices ? k[i].choices : "any");
        else if (k[i].type == GF_KEY_DOUBLES)
            snprintf(range, sizeof range, "%g to %g values", k[i].min, k[i].max);
        else if (k[i].type != GF_KEY_BOOL)
            snprintf(range, sizeof range, "%g .. %g", k[i].min, k[i].max);
        if (markdown)
            printf("| `%s` | %s | `%s` | %s | %s | %s |\n", k[i].name, type_name(k[i].type),
                   k[i].fallback ? k[i].fallback : "(required)", range, k[i].unit, k[i].doc);
        else
            printf("%-28s %-8s %-18s %-24s %-10s %s\n", k[i].name, type_name(k[i].type),
                   k[i].fallback ? k[i].fallback : "(required)", range, k[i].unit, k[i].doc);
    }
}

int gf_cmd_case(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "case", usage);
    int keys = 0, markdown = 0;
    const gf_cli_option options[] = {GF_CLI_OPT_FLAG("--keys", &keys), GF_CLI_OPT_FLAG("--markdown", &markdown), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (keys) {
        print_keys(markdown);
        return 0;
    }
    gf_error err = {0};
    gf_case *c = NULL;
    int rc_case = gf_cli_open_case(&cli, &c, &err);
    if (rc_case)
        return rc_case;
    if (cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_string(&j, "source", gf_case_source(c));
        gf_json_string(&j, "hash", gf_case_hash(c));
        gf_json_string(&j, "text", gf_case_text(c));
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (!cli.quiet) {
        printf("# case %s\n# sha256 %s\n%s", *gf_case_source(c) ? gf_case_source(c) : "(defaults)", gf_case_hash(c),
               gf_case_text(c));
    }
    gf_case_free(&c);
    return 0;
}
