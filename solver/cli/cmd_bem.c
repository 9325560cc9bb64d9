/* gyroflume bem: radiation and diffraction of a meshed body, written as a BEMIO hydro.h5. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh_io.h"
#include "solver/bem/bem.h"
#include "solver/bem/bem_checks.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/io/hydro_h5.h"
#include "solver/base/json.h"
#include "solver/cli/progress.h"

#if defined(__has_include)
#if __has_include("solver/setup/mesh_case.h")
#include "solver/setup/mesh_case.h"
#define GF_HAVE_MESH_CASE 1
#endif
#endif

static const char usage[] =
    "usage: gyroflume bem [FILE_OR_CASE] [options]\n"
    "\n"
    "Frequency-domain radiation and diffraction (added mass, damping, excitation, A(0), A(inf),\n"
    "restoring, RAOs) of the body of a case file (.cfg) or of a mesh file (.gdf .dat .stl .msh\n"
    ".vtu), written as hydro.h5 in the WEC-Sim BEMIO layout (plus /gyroflume extras).\n"
    "\n"
    "options (each is the same as --set on the case key in brackets):\n"
    "  --size S              panel size (m) of a generated mesh [mesh.size]\n"
    "  --depth H|inf         water depth (m) [environment.depth]\n"
    "  --omega a:b:step      circular frequencies (rad/s) [bem.omega]\n"
    "  --periods T1,T2,...   wave periods (s) instead of --omega [bem.periods]\n"
    "  --headings b1,b2,...  wave headings (deg), direction the waves travel [bem.headings]\n"
    "  --cog x,y,z           centre of gravity (m), also the reference point unless\n"
    "                        ship.reference_point is set [ship.cog]\n"
    "  --rho R  --g G        water density (kg/m^3), gravity (m/s^2) [environment.rho, .g]\n"
    "  --lid auto|mesh|none  irregular-frequency lid (default: the mesh's if any, else auto) [bem.lid]\n"
    "  --solver auto|lu|gmres  linear solver [bem.solver]\n"
    "  -o PATH               output file (default hydro.h5)\n"
    "  --wamit PREFIX        also write WAMIT PREFIX.1, .3, .3fk, .3sc, .hst\n"
    "  --set key=value       any case key (gyroflume case --keys)\n"
    "  --json                print a summary as one JSON object on stdout\n"
    "  --quiet               no progress bar\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory, 6 unsupported, 7 library failure\n";

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The mesh of the case. */
static int load_mesh(const gf_case *c, gf_mesh **out, gf_error *err)
{
#ifdef GF_HAVE_MESH_CASE
    return gf_mesh_from_case(c, out, err);
#else
    const char *src = gf_case_string(c, "mesh.source");
    if (strcmp(src, "file") != 0)
        return GF_ERROR(err, GF_EUNSUPPORTED,
                        "mesh.source = \"%s\" needs mesh/mesh_case.h, not in this build; give a mesh file", src);
    return gf_mesh_read(gf_case_string(c, "mesh.file"), out, err);
#endif
}

/* Rigid-body mass matrix about ref from mass m, CoG and inertias about the CoG (diagonal). */
static void mass_matrix(double m, const double cog[3], const double ref[3], const double inertia[3], double M[36])
{
    memset(M, 0, sizeof(double) * 36);
    double r[3] = {cog[0] - ref[0], cog[1] - ref[1], cog[2] - ref[2]};
    for (int k = 0; k < 3; k++)
        M[k * 6 + k] = m;
    /* translation-rotation coupling m [r]x^T and its transpose (force = m (a + alpha x r)) */
    double X[9] = {0, -r[2], r[1], r[2], 0, -r[0], -r[1], r[0], 0}; /* [r]x */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            M[i * 6 + 3 + j] = -m * X[i * 3 + j];
            M[(3 + i) * 6 + j] = m * X[i * 3 + j];
        }
    /* rotation: I_cog + m (|r|^2 1 - r r^T) */
    double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            M[(3 + i) * 6 + 3 + j] = (i == j ? inertia[i] + m * r2 : 0) - m * r[i] * r[j];
}

int gf_cmd_bem(int argc, char **argv)
{
    /* the OpenMP thread count before any meshing: Gmsh sets it to its own General.NumThreads (1)
     * when it initialises, which would leave the BEM on one thread */
    int threads_at_start = omp_get_max_threads();
    gf_cli cli;
    gf_cli_init(&cli, "bem", usage);
    const char *size = NULL, *depth = NULL, *rho_text = NULL, *g_text = NULL, *lid_text = NULL, *solver = NULL,
               *headings = NULL, *periods = NULL, *cog_text = NULL, *omega_text = NULL, *wamit = NULL;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--size", &size, NULL),
                                     GF_CLI_OPT_TEXT("--depth", &depth, NULL),
                                     GF_CLI_OPT_TEXT("--rho", &rho_text, NULL),
                                     GF_CLI_OPT_TEXT("--g", &g_text, NULL),
                                     GF_CLI_OPT_TEXT("--lid", &lid_text, "auto|mesh|none|default"),
                                     GF_CLI_OPT_TEXT("--solver", &solver, "auto|lu|gmres"),
                                     GF_CLI_OPT_TEXT("--headings", &headings, NULL),
                                     GF_CLI_OPT_TEXT("--periods", &periods, NULL),
                                     GF_CLI_OPT_TEXT("--cog", &cog_text, NULL),
                                     GF_CLI_OPT_TEXT("--omega", &omega_text, NULL),
                                     GF_CLI_OPT_TEXT("--wamit", &wamit, NULL),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    /* Each option is the --set of its case key, placed before the user's own --set ones
     * (which therefore win, as they come later). */
    const struct {
        const char *text, *key, *form; /* form: "number" as given, "string", "list" of numbers, "range" a:b:step */
    } to_key[] = {{size, "mesh.size", "number"},        {depth, "environment.depth", "number"},
                  {rho_text, "environment.rho", "number"}, {g_text, "environment.g", "number"},
                  {lid_text, "bem.lid", "string"},       {solver, "bem.solver", "string"},
                  {headings, "bem.headings", "list"},    {periods, "bem.periods", "list"},
                  {cog_text, "ship.cog", "list"},        {omega_text, "bem.omega", "range"}};
    enum { NKEY = (int)(sizeof to_key / sizeof to_key[0]) };
    char setbuf[NKEY][16384];
    const char *user_set[GF_CLI_SET_MAX];
    int nuser = cli.nset;
    memcpy(user_set, cli.set, sizeof(const char *) * (size_t)nuser);
    cli.nset = 0;
    const char *cog_option = NULL;
    double cog_given[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < NKEY; k++) {
        const char *v = to_key[k].text;
        if (!v)
            continue;
        char val[16000];
        if (!strcmp(to_key[k].form, "number") || !strcmp(to_key[k].form, "string")) {
            snprintf(setbuf[k], sizeof setbuf[k], !strcmp(to_key[k].form, "string") ? "%s=\"%s\"" : "%s=%s",
                     to_key[k].key, v);
        } else if (!strcmp(to_key[k].form, "range")) {
            double x[3];
            char tail;
            if (sscanf(v, "%lf:%lf:%lf%c", &x[0], &x[1], &x[2], &tail) != 3)
                return gf_cli_usage_error(&cli, "--omega needs first:last:step (rad/s), got '%s'", v);
            snprintf(setbuf[k], sizeof setbuf[k], "%s=[%.17e, %.17e, %.17e]", to_key[k].key, x[0], x[1], x[2]);
        } else {
            /* re-print as floats: libconfig arrays hold one element type */
            double x[360];
            gf_error e = {0};
            int n = gf_cli_parse_doubles(v, x, 360, &e);
            if (n < 0)
                return gf_cli_usage_error(&cli, "%s: %s", to_key[k].key, e.message);
            if (!strcmp(to_key[k].key, "ship.cog")) { /* taken as it is, not moved by ship.gm_t */
                if (n != 3)
                    return gf_cli_usage_error(&cli, "--cog needs x,y,z (got %d numbers)", n);
                cog_option = "--cog";
                memcpy(cog_given, x, sizeof cog_given);
            }
            val[0] = '\0';
            for (int m = 0; m < n; m++) {
                char one[40];
                snprintf(one, sizeof one, "%s%.17e", m ? ", " : "", x[m]);
                strncat(val, one, sizeof val - strlen(val) - 1);
            }
            snprintf(setbuf[k], sizeof setbuf[k], "%s=[%s]", to_key[k].key, val);
        }
        cli.set[cli.nset++] = setbuf[k];
    }
    if (cli.nset + nuser > GF_CLI_SET_MAX)
        return gf_cli_usage_error(&cli, "too many options (at most %d --set and key options)", GF_CLI_SET_MAX);
    memcpy(cli.set + cli.nset, user_set, sizeof(const char *) * (size_t)nuser);
    cli.nset += nuser;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case or mesh file at most");
    double t_start = gf_wall_time();
    gf_error err = {0};
    gf_case *c = gf_cli_load_case(&cli, cli.npositional ? cli.positional[0] : NULL, &err);
    if (!c)
        return gf_cli_fail(&cli, &err);
    gf_mesh *mesh = NULL;
    gf_bem_result *res = NULL;
    double *omega = NULL, *heading = NULL;
    int rc = GF_OK;

    /* Frequencies and headings */
    int nf = 0, nh = 0;
    double per[1000], hd[360], om[3];
    int np = gf_case_doubles(c, "bem.periods", per, 1000);
    if (np > 0) {
        omega = malloc(sizeof(double) * (size_t)np);
        for (int k = 0; k < np; k++) {
            if (!(per[k] > 0) || !isfinite(per[k])) {
                rc = GF_ERROR(&err, GF_EINVAL, "bem.periods: period %d is %g s; periods must be finite and > 0", k + 1,
                              per[k]);
                goto done;
            }
            omega[nf++] = 2 * M_PI / per[k];
        }
        qsort(omega, (size_t)nf, sizeof(double), cmp_double);
    } else {
        gf_case_doubles(c, "bem.omega", om, 3);
        if (!(om[0] > 0) || !(om[1] >= om[0]) || !(om[2] > 0)) {
            rc = GF_ERROR(&err, GF_EINVAL,
                          "bem.omega = [%g, %g, %g]: need first > 0, last >= first, step > 0 (rad/s); the limits "
                          "w = 0 and w = inf are solved separately (bem.limits)",
                          om[0], om[1], om[2]);
            goto done;
        }
        int n = (int)floor((om[1] - om[0]) / om[2] + 1e-9) + 1;
        if (n > 100000) {
            rc = GF_ERROR(&err, GF_EINVAL, "bem.omega gives %d frequencies (at most 100000)", n);
            goto done;
        }
        omega = malloc(sizeof(double) * (size_t)n);
        for (int k = 0; k < n; k++)
            omega[nf++] = om[0] + k * om[2];
    }
    for (int k = 1; k < nf; k++)
        if (!(omega[k] > omega[k - 1])) {
            rc = GF_ERROR(&err, GF_EINVAL, "bem: frequencies repeat (%g rad/s twice)", omega[k]);
            goto done;
        }
    nh = gf_case_doubles(c, "bem.headings", hd, 360);
    heading = malloc(sizeof(double) * (size_t)(nh > 0 ? nh : 1));
    memcpy(heading, hd, sizeof(double) * (size_t)nh);

    /* Mesh and hydrostatics */
    if ((rc = load_mesh(c, &mesh, &err)))
        goto done;
    gf_hydrostatics hs;
    if ((rc = gf_hydrostatics_compute(mesh, &hs, &err)))
        goto done;
    /* The CoG by the rule of `gyroflume mesh` (gf_mesh_case_stability): --cog as given; else
     * ship.cog with its height from ship.gm_t when that is set (the paper gives GM, not KG),
     * on the vertical through the centre of buoyancy; else ship.cog (default the origin). */
    double rho, g, cog[3], ref[3];
    int have_cog = 0;
    gf_stability st;
    if ((rc = gf_mesh_case_stability(c, &hs, cog_option ? cog_given : NULL, 0.0, 0.0, &have_cog, &st, &rho, &g,
                                     &err)))
        goto done;
    if (!have_cog) {
        gf_case_doubles(c, "ship.cog", cog, 3);
        if (gf_case_doubles(c, "ship.reference_point", ref, 3) != 3)
            memcpy(ref, cog, sizeof ref);
        if ((rc = gf_hydrostatics_stability(&hs, rho, g, gf_case_double(c, "ship.mass"), cog, ref, &st, &err)))
            goto done;
    }
    memcpy(cog, st.cog, sizeof cog);
    memcpy(ref, st.ref, sizeof ref);

    gf_bem_options o;
    gf_bem_options_init(&o);
    o.rho = rho;
    o.g = g;
    o.depth = gf_case_double(c, "environment.depth");
    memcpy(o.ref, ref, sizeof o.ref);
    o.nfreq = nf;
    o.omega = omega;
    o.nheading = nh;
    o.heading = heading;
    o.limits = gf_case_bool(c, "bem.limits");
    const char *lid = gf_case_string(c, "bem.lid");
    o.lid = !strcmp(lid, "auto") ? GF_BEM_LID_AUTO : !strcmp(lid, "mesh") ? GF_BEM_LID_MESH
          : !strcmp(lid, "none") ? GF_BEM_LID_NONE : GF_BEM_LID_DEFAULT;
    o.lid_size = gf_case_double(c, "bem.lid_size");
    o.lid_gap = gf_case_double(c, "bem.lid_gap");
    const char *sol = gf_case_string(c, "bem.solver");
    o.linear.method = !strcmp(sol, "lu") ? GF_LINEAR_LU : !strcmp(sol, "gmres") ? GF_LINEAR_GMRES : GF_LINEAR_AUTO;
    o.linear.tol = gf_case_double(c, "bem.gmres_tol");
    o.threads = gf_case_int(c, "bem.threads");
    if (o.threads <= 0)
        o.threads = threads_at_start;
    o.keep_solution = gf_case_bool(c, "bem.keep_solution");
    /* every check before any work */
    if ((rc = gf_bem_check(mesh, &o, &err)))
        goto done;
    gf_progress prog;
    gf_progress_begin(&prog, "bem", nf + (o.limits ? 2 : 0), cli.quiet || cli.json);
    o.progress = gf_progress_callback;
    o.progress_user = &prog;
    rc = gf_bem_solve(mesh, &o, &res, &err);
    gf_progress_end(&prog);
    if (rc)
        goto done;

    /* Body properties, restoring, mass and RAOs */
    gf_hydro *h = res->hydro;
    memcpy(h->cg, st.cog, sizeof h->cg);
    memcpy(h->cb, hs.cob, sizeof h->cb);
    h->volume = hs.volume;
    memcpy(h->restoring, st.restoring, sizeof h->restoring);
    double L = gf_case_double(c, "ship.length");
    double inertia[3] = {gf_case_double(c, "ship.roll_inertia"),
                         st.mass * pow(gf_case_double(c, "ship.pitch_gyradius") * L, 2),
                         st.mass * pow(gf_case_double(c, "ship.yaw_gyradius") * L, 2)};
    mass_matrix(st.mass, st.cog, ref, inertia, h->mass);
    memset(h->external_damping, 0, sizeof h->external_damping);
    h->external_damping[3 * 6 + 3] = gf_case_double(c, "ship.roll_damping_linear");
    if (nf > 0 && nh > 0 && (rc = gf_bem_rao(h, &err)))
        goto done;

    /* Output */
    const char *out = cli.output ? cli.output : "hydro.h5";
    const char *tnames[3] = {"assembly", "solve", "total"};
    double tsec[3] = {res->time_assembly, res->time_solve, res->time_total};
    char opts[512];
    snprintf(opts, sizeof opts,
             "{\"formulation\":\"direct, constant panels\",\"solver\":\"%s\",\"gmres_tol\":%g,\"lid\":\"%s\","
             "\"lid_panels\":%d,\"lid_gap\":%g,\"blocks\":%d,\"unknowns_per_block\":%d,\"threads\":%d,\"limits\":%s}",
             res->solver, o.linear.tol, lid, res->nlid, res->lid_gap, res->nblock, res->nunknown, res->threads,
             o.limits ? "true" : "false");
    gf_hydro_h5_extras ex = {.body_name = gf_case_string(c, "ship.name"),
                             .mesh = res->mesh,
                             .radiation_potential = res->radiation_potential,
                             .diffraction_potential = res->diffraction_potential,
                             .solver_options = opts,
                             .ntiming = 3,
                             .timing_name = tnames,
                             .timing_seconds = tsec,
                             .case_text = gf_case_text(c),
                             .case_hash = gf_case_hash(c)};
    if ((rc = gf_hydro_write_h5(out, h, &ex, &err)))
        goto done;
    if (wamit && (rc = gf_hydro_write_wamit(wamit, h, &err)))
        goto done;
    if (cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_string(&j, "output", out);
        gf_json_int(&j, "panels", res->npanel_wetted);
        gf_json_int(&j, "lid_panels", res->nlid);
        gf_json_int(&j, "lid_panels_dropped", res->nlid_dropped);
        gf_json_number(&j, "omega_irregular_estimate", res->omega_irregular);
        gf_json_int(&j, "blocks", res->nblock);
        gf_json_int(&j, "unknowns", res->nunknown);
        gf_json_int(&j, "frequencies", nf);
        gf_json_int(&j, "headings", nh);
        gf_json_string(&j, "solver", res->solver);
        gf_json_int(&j, "gmres_iterations", res->gmres_iterations);
        gf_json_int(&j, "threads", res->threads);
        gf_json_number(&j, "wall_time_s", gf_wall_time() - t_start);
        gf_json_number(&j, "bem_time_s", res->time_total);
        gf_json_number(&j, "assembly_time_s", res->time_assembly);
        gf_json_number(&j, "solve_time_s", res->time_solve);
        gf_json_number(&j, "assembly_cpu_s", res->cpu_assembly);
        gf_json_number(&j, "rankine_cpu_s", res->cpu_rankine);
        gf_json_number(&j, "solve_cpu_s", res->cpu_solve);
        gf_json_bool(&j, "rankine_cached", res->rankine_cached);
        gf_json_number(&j, "rankine_cache_bytes", (double)res->memory_rankine);
        int nj = nf + (o.limits ? 2 : 0);
        gf_json_number(&j, "time_per_frequency_s", nj ? res->time_total / nj : 0);
        gf_json_number(&j, "memory_planned_bytes", (double)res->memory_planned);
        gf_json_number(&j, "peak_memory_bytes", gf_memory_peak());
        gf_json_number(&j, "volume_m3", hs.volume);
        gf_error cerr = {0}; /* consistency checks of issue 4 (solver/bem_checks.h) */
        if (gf_bem_consistency_json(&j, res, 72, &cerr))
            gf_json_string(&j, "consistency_error", cerr.message);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    }
done:
    gf_bem_result_free(&res);
    gf_mesh_free(&mesh);
    free(omega);
    free(heading);
    gf_case_free(&c);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
