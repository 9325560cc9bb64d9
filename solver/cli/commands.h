/* The subcommands of the gyroflume program. Each takes (argc, argv) with argv[0]
 * the subcommand name, prints its own --help, and returns a process exit code
 * (see gf_status_exit_code and README "Exit codes"). To add one: write
 * solver/cmd_NAME.c with gf_cmd_NAME, declare it here and add a row in main.c. */
#ifndef GF_COMMANDS_H
#define GF_COMMANDS_H

typedef struct gf_command {
    const char *name;                  /* as typed: "mesh", "bem", ... */
    const char *summary;               /* one line for `gyroflume --help` */
    int (*run)(int argc, char **argv); /* returns the exit code */
} gf_command;

/* One declaration per subcommand (solver/cmd_NAME.c). */
int gf_cmd_case(int argc, char **argv);
int gf_cmd_bem(int argc, char **argv);
int gf_cmd_mesh(int argc, char **argv);
int gf_cmd_sim(int argc, char **argv);
int gf_cmd_run(int argc, char **argv);
/* gyroflume green: free-surface Green function of lines of stdin (solver/cmd_green.c) */
int gf_cmd_green(int argc, char **argv);
int gf_cmd_run(int argc, char **argv);

int gf_cmd_batch(int argc, char **argv); /* solver/cmd_batch.c: sweeps, batch.jsonl */
int gf_cmd_plot(int argc, char **argv); /* solver/cmd_plot.c: figures via gnuplot */
int gf_cmd_converge(int argc, char **argv); /* solver/cmd_converge.c: mesh convergence */
int gf_cmd_report(int argc, char **argv); /* solver/cmd_report.c: Markdown report of a batch */

#endif
