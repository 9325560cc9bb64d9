/* gyroflume bem: radiation and diffraction of a meshed body, written as a BEMIO hydro.h5. */
#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/base/clock.h"
#include "solver/base/json.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/cli/progress.h"
#include "solver/cli/results.h"
#include "solver/mpi/comm.h"
#include "solver/setup/mesh_case.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume bem [FILE_OR_CASE] [options]\n"
    "\n"
    "Frequency-domain radiation and diffraction (added mass, damping, excitation, A(0), A(inf),\n"
    "restoring, RAOs) of the body of a case file (.cfg) or of a mesh file (.gdf .dat .pnl .stl\n"
    ".msh .vtu), written as hydro.h5 in the WEC-Sim BEMIO layout (plus /gyroflume extras).\n"
    "Without FILE_OR_CASE, the default case cases/tug.cfg. A progress bar goes to stderr; stdout\n"
    "stays empty unless --json. Under mpirun -np N the ranks share each solve (each assembles its\n"
    "rows of the matrices, ScaLAPACK factorises them; lu only) and rank 0 writes and reports\n"
    "(docs/MPI.md); --json then has ranks and each rank's planned and peak memory.\n"
    "\n"
    "options (each is the same as --set on the case key in brackets):\n"
    "  --size S              panel size (m) of a generated mesh [mesh.size]\n"
    "  --depth H|inf         water depth (m) [environment.depth]\n"
    "  --omega a:b:step      circular frequencies (rad/s) [bem.omega]\n"
    "  --periods T1,T2,...   wave periods (s) instead of --omega [bem.periods]\n"
    "  --headings b1,b2,...  wave headings (deg), direction the waves travel [bem.headings]\n"
    "  --cog x,y,z           centre of gravity (m), taken as given, also the reference point\n"
    "                        unless ship.reference_point is set [ship.cog]\n"
    "  --rho R  --g G        water density (kg/m^3), gravity (m/s^2) [environment.rho, .g]\n"
    "  --lid auto|mesh|none|default\n"
    "                        irregular-frequency lid (default: the mesh's, else auto) [bem.lid]\n"
    "  --solver auto|lu|gmres|compressed  linear solver [bem.solver]\n"
    "other options:\n"
    "  -o, --output PATH     output file (default ./hydro.h5)\n"
    "  --wamit PREFIX        also write WAMIT PREFIX.1, .3, .3fk, .3sc, .hst\n"
    "  --set key=value       any case key (gyroflume case --keys), repeatable\n"
    "  --json                print a summary as one JSON object on stdout\n"
    "  -q, --quiet           no progress bar\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory (also: will not fit even shared by the MPI ranks), 6 unsupported\n"
    "            (also: MPI ranks with a build without MPI, or --solver gmres across ranks),\n"
    "            7 library failure (HDF5, Gmsh, UMFPACK, LAPACK, MPI), 70 internal error\n";

/* One line naming the frequencies beyond what the mesh resolves. */
static void warn_unresolved(const gf_cli *cli, const gf_bem_resolution *rs, const double *omega)
{
    char list[600] = "";
    size_t at = 0;
    for (int f = 0; f < rs->nfreq && at < sizeof list - 16; f++)
        if (!(rs->panels_per_wavelength[f] >= rs->panels_per_wavelength_min))
            at += (size_t)snprintf(list + at, sizeof list - at, "%s%.3g (%.1f)", at ? ", " : "", omega[f],
                                   rs->panels_per_wavelength[f]);
    gf_cli_warning(cli,
                   "%d of %d frequencies beyond what the mesh resolves (under %g panels of %.3g m a wavelength, "
                   "bem.panels_per_wavelength_min), w in rad/s (panels a wavelength): %s; refine mesh.size or "
                   "leave them out",
                   rs->nunresolved, rs->nfreq, rs->panels_per_wavelength_min, rs->panel_size, list);
}

/* The error of a run, printed once: by rank 0 (every rank holds the same error, joined by
 * gf_comm_join_status); every rank exits with its code. */
static int fail_ranks(gf_cli *cli, gf_comm **comm, gf_error *err)
{
    int rank = gf_comm_rank(*comm);
    gf_comm_world_free(comm);
    return rank == 0 ? gf_cli_fail(cli, err) : gf_status_exit_code(err->code ? err->code : GF_EINTERNAL);
}

int gf_cmd_bem(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "bem", usage);
    gf_cli_bem_keys k = {0}; /* the options that stand for case keys */
    const char *wamit = NULL;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--size", &k.size, NULL),
                                     GF_CLI_OPT_TEXT("--depth", &k.depth, NULL),
                                     GF_CLI_OPT_TEXT("--rho", &k.rho, NULL),
                                     GF_CLI_OPT_TEXT("--g", &k.g, NULL),
                                     GF_CLI_OPT_TEXT("--lid", &k.lid, "auto|mesh|none|default"),
                                     GF_CLI_OPT_TEXT("--solver", &k.solver, "auto|lu|gmres|compressed"),
                                     GF_CLI_OPT_TEXT("--headings", &k.headings, NULL),
                                     GF_CLI_OPT_TEXT("--periods", &k.periods, NULL),
                                     GF_CLI_OPT_TEXT("--cog", &k.cog, NULL),
                                     GF_CLI_OPT_TEXT("--omega", &k.omega, NULL),
                                     GF_CLI_OPT_TEXT("--wamit", &wamit, NULL),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    int code = gf_cli_bem_keys_apply(&cli, &k);
    if (code)
        return code;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case or mesh file at most");
    double t_start = gf_wall_time();
    gf_error err = {0};
    /* under mpirun the ranks share the solve; rank 0 alone writes, prints and reports */
    gf_comm *comm = NULL;
    if (gf_comm_launched() && gf_comm_world_alloc(&comm, &err))
        return gf_cli_fail(&cli, &err);
    if (gf_comm_rank(comm) != 0) {
        cli.quiet = 1;
        cli.json = 0;
    }
    gf_case *c = gf_cli_load_case(&cli, cli.npositional ? cli.positional[0] : NULL, &err);
    int rc_case = gf_comm_join_status(comm, c ? GF_OK : (err.code ? err.code : GF_EINVAL), &err);
    if (rc_case) {
        gf_case_free(&c);
        return fail_ranks(&cli, &comm, &err);
    }
    gf_progress_stages bars;
    gf_progress_stages_init(&bars, cli.quiet || cli.json);
    bars.label[GF_PIPELINE_BEM] = "bem";
    gf_pipeline_bem_options o;
    gf_pipeline_bem_options_init(&o);
    o.output = cli.output ? cli.output : "hydro.h5";
    o.wamit = wamit;
    o.cog = k.have_cog ? k.cog_value : NULL;
    o.monitor = gf_progress_stages_monitor(&bars);
    o.comm = comm;
    gf_pipeline_bem_result *r = NULL;
    int rc = gf_pipeline_bem(c, &o, &r, &err);
    gf_progress_stages_end(&bars);
    if (rc == GF_OK && r->bem->hydro->rao == NULL && r->nfreq > 0 && r->nheading > 0) {
        char missing[400];
        gf_mesh_case_inertia_form(c, missing, sizeof missing);
        gf_cli_note(&cli, "RAOs left out (A, B and X are written): the body's inertia is not given; set %s", missing);
    }
    if (rc == GF_OK && r->resolution.nunresolved > 0)
        warn_unresolved(&cli, &r->resolution, r->bem->hydro->omega);
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_cli_json_bem(&j, r, o.output, gf_wall_time() - t_start);
        gf_cli_json_end(&cli, &j);
    }
    gf_pipeline_bem_result_free(&r);
    gf_case_free(&c);
    if (rc)
        return fail_ranks(&cli, &comm, &err);
    gf_comm_world_free(&comm);
    return 0;
}
