/* gyroflume green: evaluate the free-surface Green function for lines of stdin.
 * Input lines `h K x y z xi eta zeta` (h = inf for deep water); output per line the eight
 * numbers Re, Im of G, dG/dx, dG/dy, dG/dz, each in its shortest exact form (gf_format_double:
 * the digits that read back as the same double, never -0). Blank lines and lines starting with
 * # are copied through. One gf_green is kept while h and K do not change: by default the direct
 * set-up (gf_green_alloc_points for a few points; the integrals evaluated directly, exact to
 * rounding), with --tables the per-frequency tables of the BEM (gf_green_alloc). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/green/green.h"
#include "solver/green/green_line.h"
#include "solver/base/format.h"
#include "solver/base/status.h"

static const char usage[] =
    "usage: gyroflume green [--wave] [--tables] [--quiet] < points > values\n"
    "\n"
    "Reads lines `h K x y z xi eta zeta` on stdin (SI units; h = inf for deep water, K = w^2/g\n"
    "in 1/m, K = 0 and K = inf for the w = 0 and w = inf problems; field point (x, y, z),\n"
    "source (xi, eta, zeta), z up, free surface z = 0, bed z = -h) and writes for each line,\n"
    "on stdout,\n"
    "  Re G  Im G  Re dG/dx  Im dG/dx  Re dG/dy  Im dG/dy  Re dG/dz  Im dG/dz\n"
    "each number in the shortest form that reads back exactly (at most 17 significant digits,\n"
    "never -0); gradients with respect to the field point. Time factor exp(+i w t), no\n"
    "1/(4 pi) factor (definitions: solver/green/green.h). Blank lines and lines starting with\n"
    "# are copied to stdout unchanged. No files are read or written, so green takes no file,\n"
    "-o/--output, --set or --json (each a usage error).\n"
    "\n"
    "options:\n"
    "  --wave        print the wave part (G minus its Rankine terms) instead of G\n"
    "  --tables      evaluate from the per-frequency tables the BEM uses (0.01 to 0.2 s to\n"
    "                build per (h, K) pair, then about 0.1 us a line; within 1e-6 of G and\n"
    "                1e-5 of its gradient) instead of the default direct evaluation of the\n"
    "                integrals (no set-up to speak of, 10 to 50 us a line, exact to rounding)\n"
    "  -q, --quiet   accepted as by the other commands: green prints nothing but the values\n"
    "                and its errors\n"
    "  -h, --help    print this text and exit (0)\n"
    "\n"
    "A line that cannot be read stops the command with an error naming its line number; the\n"
    "lines before it have been written.\n"
    "\n"
    "Valid ranges (solver/green/green.h, \"Extremes\"): finite depth 1e-100 <= h <= 1e100 m,\n"
    "K = 0, K = inf or 1e-100 <= K <= 1e100 1/m. Very long waves (K h < 1e-10) take the K -> 0 form\n"
    "G(0) + c(K); short waves on deep water (K h >= 1e6) the deep-water function near the surface.\n"
    "\n"
    "exit codes: 0 success, 1 bad input (a line that is not 8 numbers, h or K out of range, a point\n"
    "            outside the fluid or at the singularity), 2 usage error, 3 I/O error (stdout not\n"
    "            writable), 4 numerical failure, 5 out of memory\n";

int gf_cmd_green(int argc, char **argv)
{
    int part = GF_GREEN_FULL, wave = 0, tables = 0;
    gf_cli cli;
    gf_cli_init(&cli, "green", usage);
    const gf_cli_option options[] = {GF_CLI_OPT_FLAG("--wave", &wave), GF_CLI_OPT_FLAG("--tables", &tables), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    /* nothing but --wave, --tables and --quiet applies: the points come on stdin, the values go to stdout */
    if (cli.npositional || cli.nset || cli.output || cli.json)
        return gf_cli_usage_error(&cli, "takes no files, --set, -o or --json: points on stdin, values on stdout");
    if (wave)
        part = GF_GREEN_WAVE;
    char line[4096];
    long lineno = 0;
    gf_green_lines st = {.tables = tables};
    int rc = 0;
    while (fgets(line, sizeof line, stdin)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            fprintf(stderr, "gyroflume green: line %ld: longer than %zu characters\n", lineno, sizeof line - 2);
            rc = 1;
            break;
        }
        double out[8];
        gf_error err = {0};
        int st_rc = gf_green_line_eval(&st, line, part, out, &err);
        if (st_rc == GF_GREEN_LINE_COPY) {
            fputs(line, stdout);
            if (len && line[len - 1] != '\n') fputc('\n', stdout);
            continue;
        }
        if (st_rc) {
            fprintf(stderr, "gyroflume green: line %ld: %s\n", lineno, err.message);
            rc = gf_status_exit_code(st_rc);
            break;
        }
        for (int i = 0; i < 8; i++) {
            char num[GF_FORMAT_DOUBLE_MAX];
            gf_format_double(num, sizeof num, out[i]);
            printf("%s%c", num, i < 7 ? ' ' : '\n');
        }
    }
    gf_green_lines_free(&st);
    if (fflush(stdout) != 0) {
        fprintf(stderr, "gyroflume green: cannot write the output\n");
        return gf_status_exit_code(GF_EIO);
    }
    return rc;
}
