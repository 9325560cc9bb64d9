/* gyroflume mesh: make or read a mesh, check it, print its hydrostatics, write mesh.vtu and mesh.gdf. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_io.h"
#include "mesh/mesh_ops.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/base/json.h"

static const char usage[] =
    "usage: gyroflume mesh [FILE_OR_CASE] [--size S] [--cog x,y,z] [--rho R] [--g G] [--check]\n"
    "                      [-o DIR] [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Makes the mesh a case describes (mesh.source: tug, hemisphere, sphere, cylinder, box, file,\n"
    "cad) or reads a mesh file (.gdf .dat/.nemoh .pnl .stl .msh .vtu, by extension), and prints its\n"
    "hydrostatics for the whole body (symmetric meshes are mirrored): panels per part, volume,\n"
    "centre of buoyancy, waterplane area and centroid, BM_T, BM_L, bounding box, closure; with a\n"
    "centre of gravity (--cog, or the case's ship.cog / ship.gm_t) also GM_T, GM_L and the 6x6\n"
    "hydrostatic + gravitational restoring matrix about the reference point (WAMIT form; N/m,\n"
    "N, N m/rad). Without FILE_OR_CASE, the default case cases/tug.cfg.\n"
    "\n"
    "  --size S      panel size for generated meshes (m), the same as --set mesh.size=S\n"
    "  --cog x,y,z   centre of gravity (m); the mass is ship.mass, or rho V when 0\n"
    "  --rho R       water density (kg/m^3), default environment.rho (1025)\n"
    "  --g G         gravity (m/s^2), default environment.g (9.81)\n"
    "  --check       run the mesh checks (orientation, closure, degenerate, warped, aspect,\n"
    "                intersections, panels above z = 0, panel size against mesh.wavelength_min);\n"
    "                list the panels that fail and exit 1 on any error (then nothing is written)\n"
    "  -o DIR        write DIR/mesh.vtu (ParaView: cell data part, normal, area) and DIR/mesh.gdf\n"
    "  --set k=v     override a case key (repeatable)\n"
    "  --json        print one JSON object on stdout\n"
    "  --quiet       print nothing on success\n"
    "\n"
    "exit codes: 0 success, 1 bad input or failed check, 2 usage error, 3 file not readable or\n"
    "            writable, 6 unsupported (e.g. the tug generator missing from this build)\n";

static int has_suffix(const char *s, const char *suf)
{
    size_t n = strlen(s), m = strlen(suf);
    return n >= m && strcasecmp(s + n - m, suf) == 0;
}

static void print_text(const gf_mesh *m, const gf_hydrostatics *hs, int have_cog, const gf_stability *st,
                       const gf_check_report *cr, double rho, double g)
{
    int counts[GF_PART_COUNT];
    gf_mesh_part_counts(m, counts);
    printf("mesh        %s\n", m->name);
    printf("panels      %d stored (symmetry %s), %d wetted panels in the whole body\n", m->npanel,
           gf_symmetry_name(m->symmetry), hs->npanel_wetted);
    printf("parts      ");
    for (int k = 0; k < GF_PART_COUNT; k++)
        if (counts[k])
            printf(" %s %d", gf_part_name(k), counts[k]);
    printf("\n");
    printf("bbox        x [%.6g, %.6g]  y [%.6g, %.6g]  z [%.6g, %.6g] m\n", hs->bbox[0][0], hs->bbox[1][0],
           hs->bbox[0][1], hs->bbox[1][1], hs->bbox[0][2], hs->bbox[1][2]);
    printf("closed      %s\n", cr->closed ? "yes" : "no");
    printf("dimensions  length overall %.6g m, waterline length %.6g m, breadth %.6g m, draft %.6g m\n",
           hs->bbox[1][0] - hs->bbox[0][0], hs->waterline_box[1][0] - hs->waterline_box[0][0],
           hs->waterline_box[1][1] - hs->waterline_box[0][1], hs->draft);
    printf("volume      %.9g m^3 (displacement %.6g t at rho %g)\n", hs->volume, rho * hs->volume / 1000.0, rho);
    printf("cob         %.6g %.6g %.6g m\n", hs->cob[0], hs->cob[1], hs->cob[2]);
    printf("waterplane  area %.6g m^2, centroid %.6g %.6g m\n", hs->waterplane_area, hs->waterplane_centroid[0],
           hs->waterplane_centroid[1]);
    printf("bm_t        %.6g m\nbm_l        %.6g m\nkb          %.6g m above the keel\n", hs->bm_t, hs->bm_l,
           hs->cob[2] + hs->draft);
    if (have_cog) {
        printf("cog         %.6g %.6g %.6g m, mass %.6g kg, reference point %.6g %.6g %.6g m\n", st->cog[0],
               st->cog[1], st->cog[2], st->mass, st->ref[0], st->ref[1], st->ref[2]);
        printf("gm_t        %.6g m\ngm_l        %.6g m\n", st->gm_t, st->gm_l);
        printf("restoring   (rho %g, g %g; N/m, N, N m/rad)\n", rho, g);
        for (int i = 0; i < 6; i++) {
            printf("           ");
            for (int j = 0; j < 6; j++)
                printf(" %12.5g", st->restoring[6 * i + j]);
            printf("\n");
        }
    }
}

static void print_issues(FILE *f, const gf_mesh *m, const gf_check_report *cr)
{
    char line[512];
    for (int k = 0; k < cr->nissue; k++) {
        gf_check_issue_text(m, &cr->issue[k], line, sizeof line);
        fprintf(f, "%s %s\n", gf_check_kind_is_error(cr->issue[k].kind) ? "error:  " : "warning:", line);
    }
    if (cr->nissue < cr->nerror + cr->nwarning)
        fprintf(f, "... %d more issues not listed\n", cr->nerror + cr->nwarning - cr->nissue);
}

static void print_json(const gf_mesh *m, const gf_hydrostatics *hs, int have_cog, const gf_stability *st,
                       const gf_check_report *cr, int check, double rho, double g, const char *outdir)
{
    gf_json j;
    gf_json_init(&j, stdout, 1);
    gf_json_object_begin(&j, NULL);
    gf_json_string(&j, "name", m->name);
    gf_json_int(&j, "panels", m->npanel);
    gf_json_int(&j, "vertices", m->nvertex);
    gf_json_string(&j, "symmetry", gf_symmetry_name(m->symmetry));
    gf_json_int(&j, "panels_wetted_whole_body", hs->npanel_wetted);
    int counts[GF_PART_COUNT];
    gf_mesh_part_counts(m, counts);
    gf_json_object_begin(&j, "parts");
    for (int k = 0; k < GF_PART_COUNT; k++)
        if (counts[k])
            gf_json_int(&j, gf_part_name(k), counts[k]);
    gf_json_object_end(&j);
    gf_json_number(&j, "rho", rho);
    gf_json_number(&j, "g", g);
    gf_json_number(&j, "volume", hs->volume);
    gf_json_numbers(&j, "volume_xyz", hs->volume_xyz, 3);
    gf_json_numbers(&j, "cob", hs->cob, 3);
    gf_json_number(&j, "wetted_area", hs->wetted_area);
    gf_json_number(&j, "waterplane_area", hs->waterplane_area);
    gf_json_numbers(&j, "waterplane_centroid", hs->waterplane_centroid, 2);
    gf_json_numbers(&j, "waterplane_inertia", hs->waterplane_inertia, 2);
    gf_json_number(&j, "bm_t", hs->bm_t);
    gf_json_number(&j, "bm_l", hs->bm_l);
    gf_json_matrix(&j, "bbox", &hs->bbox[0][0], 2, 3);
    gf_json_number(&j, "length_overall", hs->bbox[1][0] - hs->bbox[0][0]);
    gf_json_number(&j, "draft", hs->draft);
    gf_json_number(&j, "waterline_length", hs->waterline_box[1][0] - hs->waterline_box[0][0]);
    gf_json_number(&j, "waterline_breadth", hs->waterline_box[1][1] - hs->waterline_box[0][1]);
    gf_json_number(&j, "displacement", rho * hs->volume);
    gf_json_number(&j, "kb", hs->cob[2] + hs->draft);
    gf_json_number(&j, "km_t", hs->cob[2] + hs->draft + hs->bm_t);
    gf_json_bool(&j, "closed", cr->closed);
    gf_json_bool(&j, "oriented", cr->oriented);
    if (have_cog) {
        gf_json_numbers(&j, "cog", st->cog, 3);
        gf_json_number(&j, "mass", st->mass);
        gf_json_numbers(&j, "reference_point", st->ref, 3);
        gf_json_number(&j, "gm_t", st->gm_t);
        gf_json_number(&j, "gm_l", st->gm_l);
        gf_json_matrix(&j, "restoring", st->restoring, 6, 6);
    }
    if (check) {
        gf_json_object_begin(&j, "check");
        gf_json_bool(&j, "passed", cr->nerror == 0);
        gf_json_int(&j, "errors", cr->nerror);
        gf_json_int(&j, "warnings", cr->nwarning);
        gf_json_object_begin(&j, "counts");
        for (int k = 0; k < GF_CHECK_KIND_COUNT; k++)
            gf_json_int(&j, gf_check_kind_name(k), cr->count[k]);
        gf_json_object_end(&j);
        gf_json_number(&j, "panel_size_max", cr->panel_size_max);
        gf_json_number(&j, "aspect_max", cr->aspect_max);
        gf_json_number(&j, "warp_max", cr->warp_max);
        gf_json_array_begin(&j, "issues");
        char line[512];
        for (int k = 0; k < cr->nissue; k++) {
            gf_json_object_begin(&j, NULL);
            gf_json_string(&j, "kind", gf_check_kind_name(cr->issue[k].kind));
            gf_json_int(&j, "panel", cr->issue[k].panel >= 0 ? cr->issue[k].panel + 1 : 0);
            if (cr->issue[k].other >= 0)
                gf_json_int(&j, "other", cr->issue[k].other + 1);
            gf_check_issue_text(m, &cr->issue[k], line, sizeof line);
            gf_json_string(&j, "message", line);
            gf_json_object_end(&j);
        }
        gf_json_array_end(&j);
        gf_json_object_end(&j);
    }
    if (outdir) {
        gf_json_object_begin(&j, "files");
        char p[4200];
        snprintf(p, sizeof p, "%s/mesh.vtu", outdir);
        gf_json_string(&j, "vtu", p);
        snprintf(p, sizeof p, "%s/mesh.gdf", outdir);
        gf_json_string(&j, "gdf", p);
        gf_json_object_end(&j);
    }
    gf_json_object_end(&j);
    gf_json_finish(&j);
}

static int write_outputs(const gf_mesh *m, const char *dir, double g, gf_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create output folder %s: %s", dir, strerror(errno));
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return GF_ERROR(err, GF_EIO, "output path %s is not a folder", dir);
    char vtu[4200], gdf[4200];
    snprintf(vtu, sizeof vtu, "%s/mesh.vtu", dir);
    snprintf(gdf, sizeof gdf, "%s/mesh.gdf", dir);
    int rc = gf_mesh_write_vtu(m, vtu, 1, err);
    if (rc == GF_OK) {
        rc = gf_mesh_write_gdf(m, gdf, g, err);
        if (rc != GF_OK)
            unlink(vtu); /* both or neither */
    }
    return rc;
}

int gf_cmd_mesh(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "mesh", usage);
    const char *size = NULL, *cog_text = NULL, *rho_text = NULL, *g_text = NULL;
    int check = 0;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--size", &size, NULL), GF_CLI_OPT_TEXT("--cog", &cog_text, NULL),
                                     GF_CLI_OPT_TEXT("--rho", &rho_text, NULL), GF_CLI_OPT_TEXT("--g", &g_text, NULL),
                                     GF_CLI_OPT_FLAG("--check", &check),  GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case or mesh file at most");
    gf_error err = {0};
    double cog[3], rho = 0, g = 0, v[3];
    if (cog_text && gf_cli_parse_doubles(cog_text, cog, 3, &err) != 3) {
        if (err.code == GF_OK)
            GF_ERROR(&err, GF_EINVAL, "--cog '%s': expected three numbers x,y,z", cog_text);
        return gf_cli_usage_error(&cli, "--cog: %s", err.message);
    }
    if (rho_text && (gf_cli_parse_doubles(rho_text, v, 1, &err) != 1 || !((rho = v[0]) > 0)))
        return gf_cli_usage_error(&cli, "--rho '%s': expected a positive number", rho_text);
    if (g_text && (gf_cli_parse_doubles(g_text, v, 1, &err) != 1 || !((g = v[0]) > 0)))
        return gf_cli_usage_error(&cli, "--g '%s': expected a positive number", g_text);
    const char *input = cli.npositional ? cli.positional[0] : NULL;
    if (input && !has_suffix(input, ".cfg") && gf_mesh_format_from_path(input) == GF_MESH_FORMAT_UNKNOWN) {
        GF_ERROR(&err, GF_EINVAL, "%s: expected a case file (.cfg) or a mesh file (.gdf .dat .nemoh .pnl .stl .msh .vtu)",
                 input);
        return gf_cli_fail(&cli, &err);
    }
    gf_case *c = gf_cli_load_case(&cli, input, &err);
    if (c == NULL)
        return gf_cli_fail(&cli, &err);
    if (size) {
        char set[128];
        snprintf(set, sizeof set, "mesh.size=%s", size);
        if (gf_case_set(c, set, &err) != GF_OK) {
            gf_case_free(&c);
            return gf_cli_fail(&cli, &err);
        }
    }
    gf_mesh *m = NULL;
    gf_hydrostatics hs;
    gf_stability st;
    gf_check_report cr;
    memset(&cr, 0, sizeof cr);
    int have_cog = 0, rc, exit_code = 0;
    if ((rc = gf_mesh_from_case(c, &m, &err)) != GF_OK || (rc = gf_hydrostatics_compute(m, &hs, &err)) != GF_OK ||
        (rc = gf_mesh_case_stability(c, &hs, cog_text ? cog : NULL, rho, g, &have_cog, &st, &rho, &g, &err)) != GF_OK)
        goto done;
    gf_check_options opt;
    gf_check_options_default(&opt);
    opt.wavelength_min = gf_case_double(c, "mesh.wavelength_min");
    opt.panels_per_wavelength = gf_case_double(c, "mesh.panels_per_wavelength");
    if ((rc = gf_mesh_check(m, &opt, &cr, &err)) != GF_OK)
        goto done;
    const int check_failed = check && cr.nerror > 0;
    if (!check_failed && cli.output && (rc = write_outputs(m, cli.output, g, &err)) != GF_OK)
        goto done;
    if (cli.json)
        print_json(m, &hs, have_cog, &st, &cr, check, rho, g, check_failed ? NULL : cli.output);
    else if (!cli.quiet) {
        print_text(m, &hs, have_cog, &st, &cr, rho, g);
        if (check) {
            printf("check       %s: %d errors, %d warnings (largest panel %.4g m, aspect %.3g, warp %.3g)\n",
                   cr.nerror ? "FAILED" : "passed", cr.nerror, cr.nwarning, cr.panel_size_max, cr.aspect_max,
                   cr.warp_max);
            print_issues(stdout, m, &cr);
        }
        if (cli.output && !check_failed)
            printf("wrote       %s/mesh.vtu %s/mesh.gdf\n", cli.output, cli.output);
    }
    if (check_failed) {
        char first[512];
        int k = 0;
        while (k < cr.nissue && !gf_check_kind_is_error(cr.issue[k].kind))
            k++;
        gf_check_issue_text(m, &cr.issue[k < cr.nissue ? k : 0], first, sizeof first);
        fprintf(stderr, "gyroflume mesh: %s: check failed with %d error(s)%s, first: %s\n", m->name, cr.nerror,
                cli.output ? " (no files written)" : "", first);
        exit_code = 1;
    }
done:
    gf_check_report_free(&cr);
    gf_mesh_free(&m);
    gf_case_free(&c);
    if (rc != GF_OK)
        return gf_cli_fail(&cli, &err);
    return exit_code;
}
