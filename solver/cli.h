/* Options every subcommand shares, parsed one way (the edge of the program: this file
 * prints usage and errors; the library never does).
 *
 *   gf_cli cli;
 *   gf_cli_init(&cli, "mesh", usage_text);
 *   for (int i = 1; i < argc; i++) {
 *       int used = gf_cli_common(&cli, argc, argv, &i);   // --help --quiet --json --set -o
 *       if (used < 0) return GF_EXIT_USAGE; if (used) continue;
 *       ... command-specific options ...
 *   }
 *   if (cli.help) { print usage; return 0; }
 *   gf_case *c = gf_cli_load_case(&cli, input, &err);      // .cfg case, or a mesh file
 */
#ifndef GF_CLI_H
#define GF_CLI_H

#include "cases/case.h"
#include "solver/status.h"

#define GF_CLI_SET_MAX 64

typedef struct gf_cli {
    const char *command;             /* subcommand name for messages */
    const char *usage;               /* full --help text */
    int help;                        /* --help / -h given */
    int quiet;                       /* --quiet / -q: no progress, no chatter on stderr */
    int json;                        /* --json: one JSON object on stdout, nothing else there */
    const char *output;              /* -o / --output PATH, or NULL */
    int nset;                        /* number of --set overrides */
    const char *set[GF_CLI_SET_MAX]; /* "key=value" overrides, applied in order after the case file */
    const char *positional[8];       /* non-option arguments in order */
    int npositional;                 /* their number */
} gf_cli;

void gf_cli_init(gf_cli *cli, const char *command, const char *usage);
/* If argv[*i] is a common option, consume it (and its value, advancing *i) and return 1;
 * a positional argument is stored and 1 returned; return 0 if it is not recognised
 * (the command handles it), -1 after printing a usage error. */
int gf_cli_common(gf_cli *cli, int argc, char **argv, int *i);
/* The value of an option that takes one (argv[*i + 1]); prints an error and returns NULL if missing. */
const char *gf_cli_value(gf_cli *cli, int argc, char **argv, int *i);
/* Parse "a,b,c" into up to max doubles; returns the count or -1 (message in err). */
int gf_cli_parse_doubles(const char *text, double *out, int max, gf_error *err);

/* Load the case named on the command line: a .cfg file is a case file; any other path is
 * taken as a mesh file (mesh.source = "file"); NULL is the default case cases/tug.cfg
 * searched in the current folder and the install prefix. Then apply --set overrides. */
gf_case *gf_cli_load_case(const gf_cli *cli, const char *input, gf_error *err);

/* For an argument the command does not handle itself: a common option or a positional
 * (consumed: returns 0), else print "unknown option" and return GF_EXIT_USAGE (or the usage
 * code of a malformed common option). */
int gf_cli_other(gf_cli *cli, int argc, char **argv, int *i);
/* The usual case argument: at most one positional (the case or mesh file, else the default
 * case) loaded with --set applied. Returns 0 with *out set, or the exit code after printing
 * the error (usage error for more than one positional). */
int gf_cli_open_case(gf_cli *cli, gf_case **out, gf_error *err);

/* Print "gyroflume CMD: message" on stderr (unless err is OK) and return the exit code. */
int gf_cli_fail(const gf_cli *cli, const gf_error *err);
/* Print a usage error and return GF_EXIT_USAGE. */
int gf_cli_usage_error(const gf_cli *cli, const char *format, ...) __attribute__((format(printf, 2, 3)));

#endif
