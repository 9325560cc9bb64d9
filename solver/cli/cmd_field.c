/* gyroflume field: frequency-domain wave fields (incident, scattered, radiated elevation, pressure
 * and velocity) on a z = 0 grid, on a vertical slice or at points of a file, from the panel
 * solution stored in a hydro.h5 (solver/bem/field.h), written to field.h5 (solver/io/field_h5.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "solver/base/clock.h"
#include "solver/base/json.h"
#include "solver/base/sha256.h"
#include "solver/base/status.h"
#include "solver/bem/field.h"
#include "solver/bem/linear_solver.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"

static const char usage[] =
    "usage: gyroflume field HYDRO.h5 [--grid x0,x1,nx,y0,y1,ny] [--slice x=X0|y=Y0 [--nz N]]\n"
    "                       [--points FILE] [--no-velocity] [--direct] [-o field.h5] [--json]\n"
    "                       [--quiet]\n"
    "\n"
    "Frequency-domain wave fields at every frequency of HYDRO.h5, from the panel potentials it\n"
    "stores (bem with bem.keep_solution = true, the default): the complex free-surface elevation,\n"
    "dynamic pressure and velocity of the incident wave and of the scattered (diffracted) wave of\n"
    "each heading, and of the radiated wave of each of the six modes per unit velocity amplitude.\n"
    "Conventions of hydro.h5: exp(+i w t), heading = direction the waves travel, radiation about\n"
    "its reference point. Layout and equations: docs/FIELDS.md.\n"
    "\n"
    "  --grid x0,x1,nx,y0,y1,ny  the z = 0 grid (m; default -100,100,201,-50,50,101: the 200 m x\n"
    "                        100 m flume at 1 m spacing)\n"
    "  --slice x=X0|y=Y0     also a vertical slice in the plane x = X0 (along y over the grid's y)\n"
    "                        or y = Y0 (along x), from z = 0 down to the sea bed (deep water: one\n"
    "                        longest wavelength of the table)\n"
    "  --nz N                rows of the slice (default: 1 m spacing, at least 2)\n"
    "  --points FILE         instead of the grid, the points of FILE: lines `x y z` (m), blank\n"
    "                        lines and lines starting with # skipped\n"
    "  --no-velocity         elevation and pressure only: the velocity of the scattered and\n"
    "                        radiated waves takes four (z = 0) or six more evaluations per point\n"
    "  --direct              every point by the sum over the panels (finite depth: the points\n"
    "                        beyond 1.25 radii of the hull take its multipole expansion, to 1e-6\n"
    "                        of the field; docs/FIELDS.md)\n"
    "  -o, --output PATH     output file (default ./field.h5)\n"
    "  --json                print a summary as one JSON object on stdout\n"
    "  -q, --quiet           print nothing on success\n"
    "  -h, --help            print this text and exit (0)\n"
    "  --set                 not taken: field reads a result file, not a case (a usage error)\n"
    "\n"
    "Points inside the hull, on its surface, or on z = 0 within its waterline are not in the water:\n"
    "their values are NaN and /class says why. A point above z = 0 or below the bed, a hydro.h5\n"
    "without its mesh or potentials, or a request whose file would not fit in memory is refused\n"
    "before any work; the output is written to a temporary name and renamed when complete.\n"
    "\n"
    "exit codes: 0 success, 1 bad input (a value, a point outside the water, a hydro.h5 without\n"
    "            potentials), 2 usage error, 3 I/O error, 4 numerical failure, 5 out of memory,\n"
    "            7 library failure (HDF5)\n";

/* Largest count of one grid axis and of all points (beyond, the memory plan refuses anyway;
 * these keep the products in range). */
#define FIELD_AXIS_MAX 1000000
#define FIELD_POINTS_MAX 100000000L

typedef struct point_set {
    gf_field_set set;
    double (*xyz)[3];
    unsigned char *cls;
    double *axis0, *axis1;
    char plane[64];
} point_set;

static void point_set_free(point_set *p)
{
    free(p->xyz);
    free(p->cls);
    free(p->axis0);
    free(p->axis1);
    memset(p, 0, sizeof *p);
}

static int alloc_points(point_set *p, long n, gf_error *err)
{
    p->xyz = gf_malloc((size_t)n, sizeof *p->xyz, err);
    p->cls = p->xyz ? gf_malloc((size_t)n, 1, err) : NULL;
    return p->cls ? GF_OK : err->code;
}

static int parse_grid(const gf_cli *cli, const char *text, double g[6])
{
    gf_error err = {0};
    int n = gf_cli_parse_doubles(text, g, 6, &err);
    if (n != 6)
        return gf_cli_value_error(cli, "--grid '%s': expected x0,x1,nx,y0,y1,ny (six numbers)%s%s", text,
                                  n < 0 ? ": " : "", n < 0 ? err.message : "");
    for (int a = 0; a < 2; a++) {
        double lo = g[3 * a], hi = g[3 * a + 1], cnt = g[3 * a + 2];
        if (cnt != floor(cnt) || cnt < 1 || cnt > FIELD_AXIS_MAX)
            return gf_cli_value_error(cli, "--grid '%s': n%c = %g must be a whole number from 1 to %d", text,
                                      a ? 'y' : 'x', cnt, FIELD_AXIS_MAX);
        if (hi < lo || (cnt == 1 && hi != lo) || (cnt > 1 && hi == lo))
            return gf_cli_value_error(cli, "--grid '%s': %c0 = %g, %c1 = %g: need %c0 < %c1 (or equal with n%c = 1)",
                                      text, a ? 'y' : 'x', lo, a ? 'y' : 'x', hi, a ? 'y' : 'x', a ? 'y' : 'x',
                                      a ? 'y' : 'x');
    }
    return 0;
}

static double axis_value(double lo, double hi, int n, int i) { return n == 1 ? lo : lo + (hi - lo) * i / (n - 1); }

static int make_grid(point_set *p, const double g[6], gf_error *err)
{
    int nx = (int)g[2], ny = (int)g[5];
    long n = (long)nx * ny;
    if (alloc_points(p, n, err))
        return err->code;
    p->axis0 = gf_malloc((size_t)nx, sizeof *p->axis0, err);
    p->axis1 = p->axis0 ? gf_malloc((size_t)ny, sizeof *p->axis1, err) : NULL;
    if (!p->axis1)
        return err->code;
    for (int i = 0; i < nx; i++)
        p->axis0[i] = axis_value(g[0], g[1], nx, i);
    for (int j = 0; j < ny; j++)
        p->axis1[j] = axis_value(g[3], g[4], ny, j);
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            double *x = p->xyz[(long)j * nx + i];
            x[0] = p->axis0[i];
            x[1] = p->axis1[j];
            x[2] = 0;
        }
    p->set = (gf_field_set){.kind = GF_FIELD_SET_GRID, .n = n, .n0 = nx, .n1 = ny, .axis0 = p->axis0,
                            .axis1 = p->axis1};
    return GF_OK;
}

static int make_slice(point_set *p, const double g[6], int along_y, double at, int nz, double bottom, gf_error *err)
{
    int ns = along_y ? (int)g[5] : (int)g[2];
    double lo = along_y ? g[3] : g[0], hi = along_y ? g[4] : g[1];
    long n = (long)ns * nz;
    if (alloc_points(p, n, err))
        return err->code;
    p->axis0 = gf_malloc((size_t)ns, sizeof *p->axis0, err);
    p->axis1 = p->axis0 ? gf_malloc((size_t)nz, sizeof *p->axis1, err) : NULL;
    if (!p->axis1)
        return err->code;
    for (int i = 0; i < ns; i++)
        p->axis0[i] = axis_value(lo, hi, ns, i);
    for (int k = 0; k < nz; k++)
        p->axis1[k] = -bottom * k / (nz - 1);
    for (int k = 0; k < nz; k++)
        for (int i = 0; i < ns; i++) {
            double *x = p->xyz[(long)k * ns + i];
            x[0] = along_y ? at : p->axis0[i];
            x[1] = along_y ? p->axis0[i] : at;
            x[2] = p->axis1[k];
        }
    snprintf(p->plane, sizeof p->plane, "%c = %.17g", along_y ? 'x' : 'y', at);
    p->set = (gf_field_set){.kind = GF_FIELD_SET_SLICE, .n = n, .n0 = ns, .n1 = nz, .axis0 = p->axis0,
                            .axis1 = p->axis1, .plane = p->plane};
    return GF_OK;
}

static int read_points(point_set *p, const char *path, gf_error *err)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return GF_ERROR(err, GF_EIO, "%s: cannot open the points file", path);
    long n = 0, cap = 0, lineno = 0;
    char line[1024];
    int rc = GF_OK;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *s = line;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '#' || *s == '\n' || *s == '\r' || *s == 0)
            continue;
        double x, y, z;
        char extra;
        if (sscanf(s, "%lf %lf %lf %c", &x, &y, &z, &extra) != 3 || !isfinite(x) || !isfinite(y) || !isfinite(z)) {
            rc = GF_ERROR(err, GF_EPARSE, "%s:%ld: expected three finite numbers `x y z` (m)", path, lineno);
            break;
        }
        if (n >= FIELD_POINTS_MAX) {
            rc = GF_ERROR(err, GF_EINVAL, "%s:%ld: more than %ld points", path, lineno, FIELD_POINTS_MAX);
            break;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 1024;
            void *q = realloc(p->xyz, (size_t)cap * sizeof *p->xyz);
            if (!q) {
                rc = GF_ERROR(err, GF_ENOMEM, "%s: no memory for %ld points", path, cap);
                break;
            }
            p->xyz = q;
        }
        p->xyz[n][0] = x;
        p->xyz[n][1] = y;
        p->xyz[n][2] = z;
        n++;
    }
    fclose(f);
    if (rc == GF_OK && n == 0)
        rc = GF_ERROR(err, GF_EPARSE, "%s: no points (lines `x y z`)", path);
    if (rc == GF_OK) {
        p->cls = gf_malloc((size_t)n, 1, err);
        if (!p->cls)
            rc = err->code;
    }
    p->set = (gf_field_set){.kind = GF_FIELD_SET_POINTS, .n = n, .n0 = (int)(n < 2147483647L ? n : 0), .n1 = 1};
    return rc;
}

static int file_sha256(const char *path, char hex[65])
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    gf_sha256 s;
    gf_sha256_init(&s);
    unsigned char buf[1 << 16];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, f)) > 0)
        gf_sha256_update(&s, buf, k);
    int bad = ferror(f);
    fclose(f);
    unsigned char d[32];
    gf_sha256_final(&s, d);
    for (int i = 0; i < 32; i++)
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    return bad ? -1 : 0;
}

/* The per-frequency value arrays of a set (one block, pointers into it). */
typedef struct set_values {
    gf_field_values v;
    double complex *block;
} set_values;

static size_t values_count(long n, int nh, int elevation)
{
    return (size_t)n * ((size_t)(2 * nh + 6) * (elevation ? 5 : 4));
}

static int values_alloc(set_values *s, long n, int nh, int elevation, int velocity, gf_error *err)
{
    memset(s, 0, sizeof *s);
    s->block = gf_malloc(values_count(n, nh, elevation), sizeof *s->block, err);
    if (!s->block)
        return err->code;
    double complex *q = s->block;
    size_t hn = (size_t)nh * (size_t)n, mn = 6 * (size_t)n;
    if (elevation) {
        s->v.incident_elevation = q, q += hn;
        s->v.diffraction_elevation = q, q += hn;
        s->v.radiation_elevation = q, q += mn;
    }
    s->v.incident_pressure = q, q += hn;
    s->v.diffraction_pressure = q, q += hn;
    s->v.radiation_pressure = q, q += mn;
    if (velocity) {
        s->v.incident_velocity = q, q += 3 * hn;
        s->v.diffraction_velocity = q, q += 3 * hn;
        s->v.radiation_velocity = q;
    }
    return GF_OK;
}

typedef struct field_job {
    gf_hydro *hydro;
    gf_mesh *mesh;
    double complex *rad, *dif;
    gf_field *field;
    point_set sets[2];
    int nset;
    set_values val[2];
    gf_field_h5 *w;
} field_job;

static void job_free(field_job *j)
{
    gf_field_h5_abort(&j->w);
    for (int s = 0; s < 2; s++) {
        point_set_free(&j->sets[s]);
        free(j->val[s].block);
    }
    gf_field_free(&j->field);
    free(j->rad);
    free(j->dif);
    gf_mesh_free(&j->mesh);
    gf_hydro_free(&j->hydro);
}

int gf_cmd_field(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "field", usage);
    const char *grid_text = NULL, *slice_text = NULL, *points_path = NULL;
    double nz_value = 0;
    int no_velocity = 0, direct = 0;
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--grid", &grid_text, NULL),
                                     GF_CLI_OPT_TEXT("--slice", &slice_text, NULL),
                                     GF_CLI_OPT_NUMBER("--nz", &nz_value),
                                     GF_CLI_OPT_TEXT("--points", &points_path, NULL),
                                     GF_CLI_OPT_FLAG("--no-velocity", &no_velocity),
                                     GF_CLI_OPT_FLAG("--direct", &direct), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.nset)
        return gf_cli_usage_error(&cli, "takes no --set: it reads a hydro.h5, not a case");
    if (cli.npositional != 1)
        return gf_cli_usage_error(&cli, "needs exactly one HYDRO.h5 (%d given)", cli.npositional);
    if (points_path && (grid_text || slice_text))
        return gf_cli_usage_error(&cli, "--points replaces the grid: it takes no --grid or --slice");
    if (nz_value != 0 && !slice_text)
        return gf_cli_usage_error(&cli, "--nz applies to --slice only");
    double g[6] = {-100, 100, 201, -50, 50, 101};
    if (grid_text && parse_grid(&cli, grid_text, g))
        return 1;
    int along_y = 0;
    double at = 0;
    if (slice_text) {
        gf_error e = {0};
        if ((slice_text[0] != 'x' && slice_text[0] != 'y') || slice_text[1] != '=' ||
            gf_cli_parse_number("--slice", slice_text + 2, 0, &at, &e))
            return gf_cli_value_error(&cli, "--slice '%s': expected x=X0 or y=Y0 (m)", slice_text);
        along_y = slice_text[0] == 'x';
    }
    if (nz_value != 0 && (nz_value != floor(nz_value) || nz_value < 2 || nz_value > FIELD_AXIS_MAX))
        return gf_cli_value_error(&cli, "--nz %g: expected a whole number from 2 to %d", nz_value, FIELD_AXIS_MAX);
    const char *hydro_path = cli.positional[0], *out_path = cli.output ? cli.output : "field.h5";
    double t0 = gf_wall_time();
    gf_error err = {0};
    field_job J = {0};
    int rc = gf_output_check(out_path, NULL, &err);
    if (!rc)
        rc = gf_hydro_read_h5(hydro_path, &J.hydro, &err);
    if (!rc)
        rc = gf_hydro_read_mesh_h5(hydro_path, &J.mesh, &err);
    if (!rc && !J.mesh)
        rc = GF_ERROR(&err, GF_EPARSE, "%s: no /gyroflume/mesh: the fields need the panels of a gyroflume hydro.h5",
                      hydro_path);
    if (!rc && (J.hydro->nfreq < 1))
        rc = GF_ERROR(&err, GF_EPARSE, "%s: no frequencies", hydro_path);
    if (!rc)
        rc = gf_field_read_solution_h5(hydro_path, J.mesh, J.hydro, &J.rad, &J.dif, &err);
    if (!rc) {
        gf_field_input in = {.mesh = J.mesh, .hydro = J.hydro, .radiation_potential = J.rad,
                             .diffraction_potential = J.dif};
        gf_field_options fo;
        gf_field_options_init(&fo);
        fo.expansion = !direct;
        rc = gf_field_alloc(&in, &fo, &J.field, &err);
    }
    /* the points: counted first, so that the memory plan sees them before anything is allocated */
    double bottom = J.hydro ? J.hydro->depth : 0;
    int nz = 0;
    long ngrid = (long)g[2] * (long)g[5], nslice = 0;
    if (!rc && slice_text) {
        if (isinf(bottom)) /* deep water: one longest wavelength of the table */
            bottom = 2 * M_PI * J.hydro->g / (J.hydro->omega[0] * J.hydro->omega[0]);
        nz = nz_value ? (int)nz_value : (int)fmax(2, floor(bottom) + 1);
        nslice = (long)(along_y ? g[5] : g[2]) * nz;
    }
    if (!rc && points_path) {
        rc = read_points(&J.sets[0], points_path, &err);
        ngrid = J.sets[0].set.n;
    }
    if (!rc) {
        size_t need = 0, nh = (size_t)J.hydro->nheading, nf = (size_t)J.hydro->nfreq;
        long counts[2] = {ngrid, nslice};
        for (int s = 0; s < 2; s++) {
            size_t n = (size_t)counts[s];
            /* the file image, one frequency's values, the points and the field's work */
            need += nf * n * (2 * nh + 6) * 5 * 2 * sizeof(double) + values_count(counts[s], (int)nh, 1) *
                    sizeof(double complex) + n * (3 * sizeof(double) + 1);
        }
        need += gf_field_work_bytes(J.field, 0);
        size_t avail = gf_memory_available();
        if (avail && need > avail)
            rc = GF_ERROR(&err, GF_ENOMEM,
                          "the fields of %ld points x %d frequencies x (%d headings x 2 + 6 modes) need %.3g GB in "
                          "memory; %.3g GB are available: fewer points or a hydro.h5 with fewer frequencies",
                          ngrid + nslice, J.hydro->nfreq, J.hydro->nheading, need / 1e9, avail / 1e9);
    }
    if (!rc && !points_path) {
        rc = make_grid(&J.sets[0], g, &err);
        if (!rc && slice_text) {
            rc = make_slice(&J.sets[1], g, along_y, at, nz, bottom, &err);
            J.nset = 2;
        }
    }
    if (J.nset == 0)
        J.nset = 1;
    for (int s = 0; !rc && s < J.nset; s++) {
        J.sets[s].set.xyz = (const double(*)[3])J.sets[s].xyz;
        J.sets[s].set.cls = J.sets[s].cls;
        rc = gf_field_classify(J.field, J.sets[s].set.n, J.sets[s].set.xyz, J.sets[s].cls, &err);
        if (rc)
            gf_error_prefix(&err, "%s", s ? "the slice" : points_path ? points_path : "the grid");
    }
    long nwater = 0, ntotal = 0;
    for (int s = 0; !rc && s < J.nset; s++)
        for (long i = 0; i < J.sets[s].set.n; i++, ntotal++)
            nwater += J.sets[s].cls[i] == GF_FIELD_WATER;
    if (!rc && nwater == 0)
        rc = GF_ERROR(&err, GF_EINVAL, "no point of the %s is in the water (all inside or under the hull)",
                      points_path ? "points file" : "grid");
    /* the provenance of field.h5 */
    char hydro_hash[65] = "", case_hash[65] = "", command[512];
    gf_field_set sets[2];
    gf_field_h5_info info = {0};
    if (!rc) {
        for (int s = 0; s < J.nset; s++)
            sets[s] = J.sets[s].set;
        if (file_sha256(hydro_path, hydro_hash))
            rc = GF_ERROR(&err, GF_EIO, "%s: cannot read it to hash it", hydro_path);
        int have_case = gf_field_read_case_hash_h5(hydro_path, case_hash);
        char nzt[32] = "";
        if (slice_text)
            snprintf(nzt, sizeof nzt, " --nz %d", nz);
        snprintf(command, sizeof command, "%s%s%s%s%s%s%s", points_path ? "--points " : "--grid ",
                 points_path ? points_path : grid_text ? grid_text : "-100,100,201,-50,50,101",
                 slice_text ? " --slice " : "", slice_text ? slice_text : "", nzt,
                 no_velocity ? " --no-velocity" : "", direct ? " --direct" : "");
        info = (gf_field_h5_info){.hydro = J.hydro, .nset = J.nset, .set = sets, .hydro_path = hydro_path,
                                  .hydro_sha256 = hydro_hash, .case_hash = have_case ? case_hash : NULL,
                                  .command = command, .no_velocity = no_velocity};
    }
    for (int s = 0; !rc && s < J.nset; s++)
        rc = values_alloc(&J.val[s], sets[s].n, J.hydro->nheading, sets[s].kind != GF_FIELD_SET_SLICE, !no_velocity,
                          &err);
    if (!rc)
        rc = gf_field_h5_begin(out_path, &info, &J.w, &err);
    for (int f = 0; !rc && f < J.hydro->nfreq; f++) {
        for (int s = 0; !rc && s < J.nset; s++) {
            rc = gf_field_frequency(J.field, f, sets[s].n, sets[s].xyz, sets[s].cls, &J.val[s].v, &err);
            if (!rc)
                rc = gf_field_h5_write(J.w, s, f, &J.val[s].v, &err);
        }
        if (!rc && !cli.quiet && !cli.json)
            fprintf(stderr, "gyroflume field: frequency %d of %d (w = %g rad/s) done, %.1f s\n", f + 1,
                    J.hydro->nfreq, J.hydro->omega[f], gf_wall_time() - t0);
    }
    if (!rc)
        rc = gf_field_h5_commit(&J.w, &err);
    double elapsed = gf_wall_time() - t0;
    if (rc) {
        job_free(&J);
        return gf_cli_fail(&cli, &err);
    }
    long nclass[4] = {0};
    for (int s = 0; s < J.nset; s++)
        for (long i = 0; i < sets[s].n; i++)
            nclass[sets[s].cls[i] < 4 ? sets[s].cls[i] : 0]++;
    if (cli.json) {
        gf_json j;
        gf_cli_json_begin(&cli, &j);
        gf_json_object_begin(&j, NULL);
        gf_json_string(&j, "output", out_path);
        gf_json_string(&j, "hydro", hydro_path);
        gf_json_int(&j, "frequencies", J.hydro->nfreq);
        gf_json_int(&j, "headings", J.hydro->nheading);
        gf_json_int(&j, "panels", J.mesh->npanel);
        gf_json_int(&j, "points", ntotal);
        gf_json_int(&j, "points_water", nclass[GF_FIELD_WATER]);
        gf_json_int(&j, "points_inside", nclass[GF_FIELD_INSIDE]);
        gf_json_int(&j, "points_under", nclass[GF_FIELD_UNDER]);
        gf_json_int(&j, "points_surface", nclass[GF_FIELD_SURFACE]);
        gf_json_number(&j, "seconds", elapsed);
        gf_json_object_end(&j);
        gf_cli_json_end(&cli, &j);
    } else if (!cli.quiet) {
        printf("%s: %ld points (%ld in the water, %ld inside, %ld under, %ld on the hull), %d frequencies, "
               "%d headings, %d panels, %.1f s\n",
               out_path, ntotal, nclass[0], nclass[1], nclass[2], nclass[3], J.hydro->nfreq, J.hydro->nheading,
               J.mesh->npanel, elapsed);
    }
    job_free(&J);
    return 0;
}
