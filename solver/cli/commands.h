/* The subcommands of the gyroflume program. Each takes (argc, argv) with argv[0]
 * the subcommand name, prints its own --help, and returns a process exit code
 * (see gf_status_exit_code and README "Exit codes"). To add one: write
 * solver/cli/cmd_NAME.c with gf_cmd_NAME, declare it here and add a row in
 * solver/cli/command_table.h. */
#ifndef GF_COMMANDS_H
#define GF_COMMANDS_H

typedef struct gf_command {
    const char *name;                  /* as typed: "mesh", "bem", ... */
    const char *summary;               /* one line for `gyroflume --help` */
    int (*run)(int argc, char **argv); /* returns the exit code */
} gf_command;

int gf_cmd_case(int argc, char **argv);     /* check a case, print its keys and hash */
int gf_cmd_mesh(int argc, char **argv);     /* mesh, checks, hydrostatics, mesh.vtu and mesh.gdf */
int gf_cmd_bem(int argc, char **argv);      /* radiation and diffraction -> hydro.h5 */
int gf_cmd_sim(int argc, char **argv);      /* one time-domain run -> run.h5 */
int gf_cmd_field(int argc, char **argv);    /* wave fields from the stored panel solution -> field.h5 */
int gf_cmd_green(int argc, char **argv);    /* free-surface Green function of lines of stdin */
int gf_cmd_run(int argc, char **argv);      /* mesh, cached BEM, sim with the gyro off and on */
int gf_cmd_batch(int argc, char **argv);    /* sweeps, batch.jsonl */
int gf_cmd_operability(int argc, char **argv); /* a scatter diagram per heading and gyro variant */
int gf_cmd_plot(int argc, char **argv);     /* figures via gnuplot */
int gf_cmd_converge(int argc, char **argv); /* mesh convergence */
int gf_cmd_report(int argc, char **argv);   /* Markdown report of a batch */

#endif
