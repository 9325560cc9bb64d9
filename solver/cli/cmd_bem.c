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
#include "solver/setup/mesh_case.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume bem [FILE_OR_CASE] [options]\n"
    "\n"
    "Frequency-domain radiation and diffraction (added mass, damping, excitation, A(0), A(inf),\n"
    "restoring, RAOs) of the body of a case file (.cfg) or of a mesh file (.gdf .dat .pnl .stl\n"
    ".msh .vtu), written as hydro.h5 in the WEC-Sim BEMIO layout (plus /gyroflume extras).\n"
    "Without FILE_OR_CASE, the default case cases/tug.cfg. A progress bar goes to stderr; stdout\n"
    "stays empty unless --json.\n"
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
    "  --solver auto|lu|gmres  linear solver [bem.solver]\n"
    "other options:\n"
    "  -o, --output PATH     output file (default ./hydro.h5)\n"
    "  --wamit PREFIX        also write WAMIT PREFIX.1, .3, .3fk, .3sc, .hst\n"
    "  --set key=value       any case key (gyroflume case --keys), repeatable\n"
    "  --json                print a summary as one JSON object on stdout\n"
    "  -q, --quiet           no progress bar\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory, 6 unsupported, 7 library failure (HDF5, Gmsh, UMFPACK, LAPACK),\n"
    "            70 internal error\n";

/* The command's options, each the assignment of its case key (gf_cli_option_set: applied after
 * the case file, before the user's --set ones, so that both win over the file and a later
 * --set wins over an option); --cog is also kept as given in cog (taken as it is, not moved
 * by ship.gm_t) with *have_cog = 1. setbuf holds the texts. Returns 0, or the exit code after
 * a usage error. */
typedef struct bem_key_options {
    const char *size, *depth, *rho, *g, *lid, *solver, *headings, *periods, *cog, *omega;
} bem_key_options;

enum { BEM_NKEY = 10, BEM_SET_LEN = 16384 };

/* One option's "key=value" text: numbers and strings as given, a range a:b:step as three
 * floats, a list re-printed as floats (libconfig arrays hold one element type). */
static int key_option_set(gf_cli *cli, const char *key, const char *form, const char *v, char *set, double cog[3],
                          int *have_cog)
{
    if (!strcmp(form, "number") || !strcmp(form, "string")) {
        snprintf(set, BEM_SET_LEN, !strcmp(form, "string") ? "%s=\"%s\"" : "%s=%s", key, v);
        return 0;
    }
    if (!strcmp(form, "range")) {
        double x[3];
        char tail;
        if (sscanf(v, "%lf:%lf:%lf%c", &x[0], &x[1], &x[2], &tail) != 3)
            return gf_cli_usage_error(cli, "--omega needs first:last:step (rad/s), got '%s'", v);
        snprintf(set, BEM_SET_LEN, "%s=[%.17e, %.17e, %.17e]", key, x[0], x[1], x[2]);
        return 0;
    }
    double x[360];
    gf_error e = {0};
    int n = gf_cli_parse_doubles(v, x, 360, &e);
    if (n < 0)
        return gf_cli_usage_error(cli, "%s: %s", key, e.message);
    if (!strcmp(key, "ship.cog")) {
        if (n != 3)
            return gf_cli_usage_error(cli, "--cog needs x,y,z (got %d numbers)", n);
        *have_cog = 1;
        memcpy(cog, x, sizeof(double) * 3);
    }
    char val[16000];
    val[0] = '\0';
    for (int m = 0; m < n; m++) {
        char one[40];
        snprintf(one, sizeof one, "%s%.17e", m ? ", " : "", x[m]);
        strncat(val, one, sizeof val - strlen(val) - 1);
    }
    snprintf(set, BEM_SET_LEN, "%s=[%s]", key, val);
    return 0;
}

static int key_options_to_sets(gf_cli *cli, const bem_key_options *k, char setbuf[BEM_NKEY][BEM_SET_LEN],
                               double cog[3], int *have_cog)
{
    const struct {
        const char *text, *option, *key, *form; /* form: "number" as given, "string", "list" of numbers, "range" a:b:step */
    } to_key[BEM_NKEY] = {{k->size, "--size", "mesh.size", "number"},
                          {k->depth, "--depth", "environment.depth", "number"},
                          {k->rho, "--rho", "environment.rho", "number"},
                          {k->g, "--g", "environment.g", "number"},
                          {k->lid, "--lid", "bem.lid", "string"},
                          {k->solver, "--solver", "bem.solver", "string"},
                          {k->headings, "--headings", "bem.headings", "list"},
                          {k->periods, "--periods", "bem.periods", "list"},
                          {k->cog, "--cog", "ship.cog", "list"},
                          {k->omega, "--omega", "bem.omega", "range"}};
    *have_cog = 0;
    for (int i = 0; i < BEM_NKEY; i++) {
        if (!to_key[i].text)
            continue;
        int code = key_option_set(cli, to_key[i].key, to_key[i].form, to_key[i].text, setbuf[i], cog, have_cog);
        char from[128];
        snprintf(from, sizeof from, "%s %s", to_key[i].option, to_key[i].text);
        if (code == 0)
            code = gf_cli_option_set(cli, from, setbuf[i]);
        if (code)
            return code;
    }
    return 0;
}

int gf_cmd_bem(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "bem", usage);
    bem_key_options k = {0};
    const char *wamit = NULL;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--size", &k.size, NULL),
                                     GF_CLI_OPT_TEXT("--depth", &k.depth, NULL),
                                     GF_CLI_OPT_TEXT("--rho", &k.rho, NULL),
                                     GF_CLI_OPT_TEXT("--g", &k.g, NULL),
                                     GF_CLI_OPT_TEXT("--lid", &k.lid, "auto|mesh|none|default"),
                                     GF_CLI_OPT_TEXT("--solver", &k.solver, "auto|lu|gmres"),
                                     GF_CLI_OPT_TEXT("--headings", &k.headings, NULL),
                                     GF_CLI_OPT_TEXT("--periods", &k.periods, NULL),
                                     GF_CLI_OPT_TEXT("--cog", &k.cog, NULL),
                                     GF_CLI_OPT_TEXT("--omega", &k.omega, NULL),
                                     GF_CLI_OPT_TEXT("--wamit", &wamit, NULL),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    char setbuf[BEM_NKEY][BEM_SET_LEN];
    double cog[3] = {0.0, 0.0, 0.0};
    int have_cog = 0;
    int code = key_options_to_sets(&cli, &k, setbuf, cog, &have_cog);
    if (code)
        return code;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case or mesh file at most");
    double t_start = gf_wall_time();
    gf_error err = {0};
    gf_case *c = gf_cli_load_case(&cli, cli.npositional ? cli.positional[0] : NULL, &err);
    if (!c)
        return gf_cli_fail(&cli, &err);
    gf_progress_stages bars;
    gf_progress_stages_init(&bars, cli.quiet || cli.json);
    bars.label[GF_PIPELINE_BEM] = "bem";
    gf_pipeline_bem_options o;
    gf_pipeline_bem_options_init(&o);
    o.output = cli.output ? cli.output : "hydro.h5";
    o.wamit = wamit;
    o.cog = have_cog ? cog : NULL;
    o.monitor = gf_progress_stages_monitor(&bars);
    gf_pipeline_bem_result *r = NULL;
    int rc = gf_pipeline_bem(c, &o, &r, &err);
    gf_progress_stages_end(&bars);
    if (rc == GF_OK && r->bem->hydro->rao == NULL && r->nfreq > 0 && r->nheading > 0) {
        char missing[400];
        gf_mesh_case_inertia_form(c, missing, sizeof missing);
        gf_cli_note(&cli, "RAOs left out (A, B and X are written): the body's inertia is not given; set %s", missing);
    }
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_cli_json_bem(&j, r, o.output, gf_wall_time() - t_start);
        gf_cli_json_end(&cli, &j);
    }
    gf_pipeline_bem_result_free(&r);
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
