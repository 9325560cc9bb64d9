/* gyroflume: the command-line program. It only dispatches to the subcommands;
 * everything they compute lives in the library (mesh/, solver/, bodies/, cases/). */
#include <stdio.h>
#include <string.h>

#include "solver/cli/commands.h"
#include "solver/base/output_file.h"
#include "solver/base/status.h"
#include "solver/base/version.h"
#include "solver/mpi/comm.h"

static const gf_command commands[] = {
#include "solver/cli/command_table.h"
    {NULL, NULL, NULL}
};

static void print_help(FILE *out)
{
    fprintf(out,
            "gyroflume %s: a numerical wave flume for ships with gyrostabilisers\n"
            "\n"
            "usage: gyroflume <command> [options]     gyroflume <command> --help\n"
            "       gyroflume --version | --help\n"
            "\n"
            "commands:\n",
            gf_version());
    for (const gf_command *c = commands; c->name; c++)
        fprintf(out, "  %-10s %s\n", c->name, c->summary);
    fprintf(out, "\n"
                 "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
                 "            5 out of memory, 6 unsupported, 7 library failure, 70 internal error\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stderr);
        return GF_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        print_help(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("gyroflume %s (%s)\n", gf_version(), gf_source_revision());
        return 0;
    }
    /* SIGINT, SIGTERM, SIGHUP: remove the temporary files of the outputs being written */
    gf_output_install_signal_cleanup();
    /* Across MPI ranks only bem (one solve shared) and batch (members dealt out) make sense; any
     * other command would run N times over the same files */
    int nrank = gf_comm_launched();
    if (nrank > 1 && strcmp(argv[1], "bem") != 0 && strcmp(argv[1], "batch") != 0) {
        fprintf(stderr, "gyroflume %s: started as %d MPI ranks, but only bem and batch run across ranks; run it "
                        "without mpirun\n", argv[1], nrank);
        return gf_status_exit_code(GF_EUNSUPPORTED);
    }
    for (const gf_command *c = commands; c->name; c++)
        if (strcmp(argv[1], c->name) == 0)
            return c->run(argc - 1, argv + 1);
    fprintf(stderr, "gyroflume: unknown command '%s' (try gyroflume --help)\n", argv[1]);
    return GF_EXIT_USAGE;
}
