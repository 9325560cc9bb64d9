/* gyroflume converge: mesh-convergence study of a case over panel sizes: hydrostatics of the
 * mesh and, with --what bem, the BEM coefficients; observed order (Richardson) and the
 * relative change between the two finest sizes (postproc/convergence.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "postproc/convergence.h"
#include "postproc/figures.h"
#include "postproc/plot.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/io/hydro_h5.h"
#include "solver/base/json.h"
#include "solver/cli/progress.h"

/* The BEM lands from another branch: `gyroflume bem` is called only in a build that has it. */
#if defined(__has_include)
#if __has_include("solver/bem/bem.h")
#define GF_HAVE_BEM 1
#endif
#endif

static const char usage[] =
    "usage: gyroflume converge [CASE.cfg] --sizes s1,s2,s3[,...] [--what mesh|bem] [-o DIR]\n"
    "                          [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Mesh convergence: the case's mesh at each panel size (mesh.size), coarse to fine.\n"
    "  mesh: wetted panels, volume, waterplane area, KB, BM_T and GM_T. GM_T uses one centre of\n"
    "        gravity for every size (ship.cog, or KG placed by ship.gm_t on the FINEST mesh), so\n"
    "        that it measures the mesh and not the GM_T target.\n"
    "  bem:  also the BEM (gyroflume bem per size into DIR/hydro_<size>.h5) and the diagonal\n"
    "        added mass A_ii, damping B_ii and excitation |X_i| (first heading) at the case's\n"
    "        frequencies (bem.omega / bem.periods); figures DIR/hydro_*.png overlay the sizes.\n"
    "For every quantity: the observed order p from the three finest sizes (Richardson, on the\n"
    "effective panel size sqrt(wetted area / panels) of each mesh; solving\n"
    "(f_c - f_m)/(f_m - f_f) = (h_c^p - h_m^p)/(h_m^p - h_f^p)), the extrapolated value, Roache's\n"
    "GCI of the finest value, and the relative change |f_f - f_m|/|f_f| between the two finest.\n"
    "\n"
    "  --sizes LIST   panel sizes (m), at least two (three for an order)\n"
    "  --what W       mesh (default) or bem\n"
    "  -o DIR         folder for the bem files and figures (default ./converge)\n"
    "  --set k=v      override a case key (repeatable)\n"
    "  --json         print {\"sizes\", \"quantities\": [{name, unit, values, order, ...}]}\n"
    "  --quiet        no progress bar, no table\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 6 unsupported (no BEM or\n"
    "            no generator for mesh.source in this build)\n";

#define SIZES_MAX 8

typedef struct quantity {
    char name[64];           /* e.g. "volume", "A33(w=1.2)" */
    char unit[24];
    double value[SIZES_MAX]; /* per size, in the order of sizes (coarse to fine) */
    double omega;            /* rad/s for BEM quantities, NaN otherwise */
    int negligible;          /* 1: zero to round-off against its kind (no estimate) */
    gf_richardson rich;
} quantity;

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? 1 : x > y ? -1 : 0;
}

static gf_case *case_with_size(const gf_cli *cli, const char *input, double size, gf_error *err)
{
    gf_case *c = gf_cli_load_case(cli, input, err);
    char set[64];
    snprintf(set, sizeof set, "mesh.size=%.17g", size);
    if (c && gf_case_set(c, set, err) != GF_OK)
        gf_case_free(&c);
    return c;
}

/* Richardson on the effective panel size h = sqrt(wetted area / panels) of each mesh (Celik et
 * al. 2008, J. Fluids Eng. 130: the representative cell size), not the nominal mesh.size, which
 * generators round to whole numbers of panels. */
static void estimate(quantity *q, const double *h, int n)
{
    memset(&q->rich, 0, sizeof q->rich);
    if (n >= 3) {
        gf_richardson_estimate(h + n - 3, q->value + n - 3, &q->rich);
    } else {
        q->rich.status = GF_RICHARDSON_BAD_INPUT;
        q->rich.order = q->rich.extrapolated = q->rich.gci_fine = NAN;
        q->rich.rel_change = q->value[n - 1] != 0 ? fabs(q->value[n - 1] - q->value[n - 2]) / fabs(q->value[n - 1])
                                                  : NAN;
    }
}

static const char *mode_label[6] = {"11", "22", "33", "44", "55", "66"};

int gf_cmd_converge(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "converge", usage);
    const char *sizes_text = NULL, *what = "mesh";
    const gf_cli_option options[] = {
        GF_CLI_OPT_TEXT("--sizes", &sizes_text, NULL), GF_CLI_OPT_TEXT("--what", &what, "mesh|bem"), GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case file at most");
    if (sizes_text == NULL)
        return gf_cli_usage_error(&cli, "give --sizes s1,s2,s3 (m)");
    gf_error err = {0};
    double h[SIZES_MAX];
    int n = gf_cli_parse_doubles(sizes_text, h, SIZES_MAX, &err);
    if (n < 0)
        return gf_cli_usage_error(&cli, "--sizes: %s", err.message);
    if (n < 2)
        return gf_cli_usage_error(&cli, "--sizes: at least two sizes (three for an observed order)");
    qsort(h, (size_t)n, sizeof h[0], cmp_desc);
    for (int k = 0; k < n; k++)
        if (!(h[k] > 0) || (k && h[k] == h[k - 1]))
            return gf_cli_usage_error(&cli, "--sizes: sizes must be positive and distinct");
    int bem = strcmp(what, "bem") == 0;
#ifndef GF_HAVE_BEM
    if (bem) {
        GF_ERROR(&err, GF_EUNSUPPORTED, "--what bem: this build has no BEM (gyroflume bem); use --what mesh");
        return gf_cli_fail(&cli, &err);
    }
#endif
    const char *input = cli.npositional ? cli.positional[0] : NULL;
    const char *dir = cli.output ? cli.output : "converge";
    int rc = GF_OK;
    enum { NQ_MESH = 6 };
    int nq = NQ_MESH, qcap = NQ_MESH;
    quantity *q = calloc((size_t)qcap, sizeof *q);
    if (q == NULL)
        return gf_cli_fail(&cli, &err);
    const char *qn[NQ_MESH] = {"panels", "volume", "waterplane_area", "kb", "bm_t", "gm_t"};
    const char *qu[NQ_MESH] = {"", "m^3", "m^2", "m", "m", "m"};
    for (int k = 0; k < NQ_MESH; k++) {
        snprintf(q[k].name, sizeof q[k].name, "%s", qn[k]);
        snprintf(q[k].unit, sizeof q[k].unit, "%s", qu[k]);
        q[k].omega = NAN;
    }
    /* hydrostatics at every size; the CoG from the finest mesh */
    gf_hydrostatics hs[SIZES_MAX];
    double zg = NAN;
    gf_progress prog;
    gf_progress_begin(&prog, bem ? "converge (mesh + bem)" : "converge (mesh)", n, cli.quiet || cli.json);
    for (int k = n - 1; k >= 0 && rc == GF_OK; k--) {
        gf_case *c = case_with_size(&cli, input, h[k], &err);
        gf_mesh *m = NULL;
        if (c == NULL)
            rc = err.code;
        if (rc == GF_OK)
            rc = gf_mesh_from_case(c, &m, &err);
        if (rc == GF_OK)
            rc = gf_hydrostatics_compute(m, &hs[k], &err);
        if (rc == GF_OK && k == n - 1) {
            int have_cog = 0;
            gf_stability st;
            double rho, g;
            rc = gf_mesh_case_stability(c, &hs[k], NULL, 0, 0, &have_cog, &st, &rho, &g, &err);
            if (rc == GF_OK && have_cog)
                zg = st.cog[2];
        }
        if (rc)
            gf_error_prefix(&err, "mesh size %g m", h[k]);
        gf_mesh_free(&m);
        gf_case_free(&c);
    }
    double heff[SIZES_MAX];
    for (int k = 0; k < n && rc == GF_OK; k++) {
        heff[k] = sqrt(hs[k].wetted_area / hs[k].npanel_wetted);
        if (k > 0 && !(heff[k] < heff[k - 1]))
            rc = GF_ERROR(&err, GF_EINVAL,
                          "mesh sizes %g and %g m give effective panel sizes %.4g and %.4g m: not a refinement",
                          h[k - 1], h[k], heff[k - 1], heff[k]);
    }
    for (int k = 0; k < n && rc == GF_OK; k++) {
        q[0].value[k] = hs[k].npanel_wetted;
        q[1].value[k] = hs[k].volume;
        q[2].value[k] = hs[k].waterplane_area;
        q[3].value[k] = hs[k].cob[2] + hs[k].draft; /* KB above the keel */
        q[4].value[k] = hs[k].bm_t;
        q[5].value[k] = hs[k].cob[2] + hs[k].bm_t - zg; /* GM_T = z_B + BM_T - z_G (KG fixed) */
    }
    /* BEM at every size */
    gf_hydro *hy[SIZES_MAX] = {0};
    int nf_bem = 0;
    char labels[SIZES_MAX][48];
    if (rc == GF_OK && bem) {
        if (mkdir(dir, 0777) != 0 && errno != EEXIST)
            rc = GF_ERROR(&err, GF_EIO, "cannot create folder %s: %s", dir, strerror(errno));
        for (int k = 0; k < n && rc == GF_OK; k++) {
            char out[4200], size_set[64];
            snprintf(out, sizeof out, "%s/hydro_%g.h5", dir, h[k]);
            snprintf(size_set, sizeof size_set, "mesh.size=%.17g", h[k]);
            snprintf(labels[k], sizeof labels[k], "size %g m", h[k]);
            char *bargv[8 + 2 * GF_CLI_SET_MAX];
            int na = 0;
            bargv[na++] = "bem";
            if (input)
                bargv[na++] = (char *)input;
            bargv[na++] = "-o";
            bargv[na++] = out;
            bargv[na++] = "--quiet";
            for (int s = 0; s < cli.nset && s < GF_CLI_SET_MAX - 1; s++) {
                bargv[na++] = "--set";
                bargv[na++] = (char *)cli.set[s];
            }
            bargv[na++] = "--set";
            bargv[na++] = size_set;
            bargv[na] = NULL;
            fflush(stdout);
#ifdef GF_HAVE_BEM
            int code = gf_cmd_bem(na, bargv);
#else
            (void)bargv;
            int code = 6; /* not reached: refused above */
#endif
            if (code != 0)
                rc = GF_ERROR(&err, GF_EINVAL, "gyroflume bem failed at mesh size %g m (exit code %d, message above)",
                              h[k], code);
            if (rc == GF_OK)
                rc = gf_hydro_read_h5(out, &hy[k], &err);
            if (rc == GF_OK && (hy[k]->nfreq != hy[0]->nfreq || hy[k]->nheading != hy[0]->nheading))
                rc = GF_ERROR(&err, GF_EINTERNAL, "%s: frequencies or headings differ from the first size", out);
            gf_progress_update(&prog, k + 1);
        }
        if (rc == GF_OK) {
            int nf = nf_bem = hy[0]->nfreq;
            qcap = NQ_MESH + 18 * nf;
            quantity *qq = realloc(q, sizeof *q * (size_t)qcap);
            if (qq == NULL)
                rc = GF_ERROR(&err, GF_ENOMEM, "no memory");
            else
                q = qq;
            for (int kind = 0; kind < 3 && rc == GF_OK; kind++)
                for (int i = 0; i < 6; i++)
                    for (int f = 0; f < nf; f++) {
                        quantity *x = &q[nq++];
                        memset(x, 0, sizeof *x);
                        x->omega = hy[0]->omega[f];
                        snprintf(x->name, sizeof x->name, "%s%s", kind == 0 ? "A" : kind == 1 ? "B" : "|X", mode_label[i]);
                        if (kind == 2)
                            x->name[3] = '\0', strcat(x->name, "|"); /* "|X1|" */
                        snprintf(x->unit, sizeof x->unit, "%s",
                                 kind == 0 ? (i < 3 ? "kg" : "kg m^2")
                                           : kind == 1 ? (i < 3 ? "N s/m" : "N m s/rad") : (i < 3 ? "N/m" : "N m/m"));
                        for (int k = 0; k < n; k++)
                            x->value[k] = kind == 0   ? hy[k]->added_mass[gf_hydro_ij(f, i, i)]
                                          : kind == 1 ? hy[k]->damping[gf_hydro_ij(f, i, i)]
                                          : hy[k]->nheading ? cabs(hy[k]->excitation[gf_hydro_fhm(hy[k], f, 0, i)])
                                                            : NAN;
                    }
        }
        if (rc == GF_OK && gf_plot_available()) {
            const char *lp[SIZES_MAX];
            for (int k = 0; k < n; k++)
                lp[k] = labels[k];
            gf_error perr = {0};
            if (gf_fig_hydro((const gf_hydro *const *)hy, lp, n, dir, "png", NULL, &perr) != GF_OK && !cli.quiet)
                fprintf(stderr, "gyroflume converge: figures not written: %s\n", perr.message);
        }
    }
    gf_progress_end(&prog);
    for (int k = 0; k < nq && rc == GF_OK; k++) {
        estimate(&q[k], heff, n);
        /* BEM coefficients that vanish by symmetry (e.g. roll of a body of revolution about its
         * axis) are round-off: negligible against the largest diagonal term of the same kind
         * (rotations scaled by the waterplane area, a length squared) */
        if (k >= NQ_MESH) {
            int kind = (k - NQ_MESH) / (6 * nf_bem), f = (k - NQ_MESH) % nf_bem;
            double big = 0, awp = hs[n - 1].waterplane_area;
            for (int i = 0; i < 6; i++) {
                const quantity *o = &q[NQ_MESH + (kind * 6 + i) * nf_bem + f];
                double sc = i >= 3 ? (kind == 2 ? sqrt(awp) : awp) : 1;
                big = fmax(big, fabs(o->value[n - 1]) / sc);
            }
            int i = ((k - NQ_MESH) / nf_bem) % 6;
            double sc = i >= 3 ? (kind == 2 ? sqrt(awp) : awp) : 1;
            if (!(fabs(q[k].value[n - 1]) / sc > 1e-4 * big)) {
                q[k].rich.status = GF_RICHARDSON_CONVERGED;
                q[k].rich.order = q[k].rich.extrapolated = q[k].rich.gci_fine = q[k].rich.rel_change = NAN;
                q[k].negligible = 1;
            }
        }
    }
    /* the panel count is the refinement itself, not a result that converges */
    q[0].rich.status = GF_RICHARDSON_BAD_INPUT;
    q[0].rich.order = q[0].rich.extrapolated = q[0].rich.gci_fine = q[0].rich.rel_change = NAN;
    if (rc == GF_OK && cli.json) {
        gf_json j;
        gf_json_init(&j, stdout, 1);
        gf_json_object_begin(&j, NULL);
        gf_json_string(&j, "what", what);
        gf_json_numbers(&j, "sizes", h, n);
        gf_json_numbers(&j, "effective_sizes", heff, n);
        gf_json_number(&j, "zg_fixed", zg);
        gf_json_array_begin(&j, "quantities");
        for (int k = 0; k < nq; k++) {
            gf_json_object_begin(&j, NULL);
            gf_json_string(&j, "name", q[k].name);
            gf_json_string(&j, "unit", q[k].unit);
            if (isfinite(q[k].omega))
                gf_json_number(&j, "omega", q[k].omega);
            gf_json_numbers(&j, "values", q[k].value, n);
            gf_json_string(&j, "status", k == 0             ? "n/a"
                                         : q[k].negligible ? "negligible"
                                         : n < 3           ? "two sizes: no order"
                                                           : gf_richardson_status_name(q[k].rich.status));
            gf_json_number(&j, "order", q[k].rich.order);
            gf_json_number(&j, "extrapolated", q[k].rich.extrapolated);
            gf_json_number(&j, "gci_fine", q[k].rich.gci_fine);
            gf_json_number(&j, "rel_change_finest", q[k].rich.rel_change);
            gf_json_object_end(&j);
        }
        gf_json_array_end(&j);
        gf_json_object_end(&j);
        gf_json_finish(&j);
    } else if (rc == GF_OK && !cli.quiet) {
        printf("%-16s %-10s", "quantity", "omega");
        for (int k = 0; k < n; k++) {
            char hdr[32];
            snprintf(hdr, sizeof hdr, "h=%g (%.3g) m", h[k], heff[k]);
            printf(" %14s", hdr);
        }
        printf(" %8s %14s %9s %10s  %s\n", "order", "extrapolated", "GCI %", "change %", "status");
        for (int k = 0; k < nq; k++) {
            char w[16] = "";
            if (isfinite(q[k].omega))
                snprintf(w, sizeof w, "%.4g", q[k].omega);
            printf("%-16s %-10s", q[k].name, w);
            for (int s = 0; s < n; s++)
                printf(" %14.7g", q[k].value[s]);
            printf(" %8.3f %14.7g %9.3f %10.4f  %s\n", q[k].rich.order, q[k].rich.extrapolated,
                   100 * q[k].rich.gci_fine, 100 * q[k].rich.rel_change,
                   k == 0            ? ""
                   : q[k].negligible ? "negligible"
                   : n < 3           ? "two sizes: no order"
                                     : gf_richardson_status_name(q[k].rich.status));
        }
        printf("(h: mesh.size, in brackets the effective size sqrt(wetted area / panels) the order is computed on)\n");
        if (!isfinite(zg))
            printf("(gm_t: no centre of gravity in the case: set ship.cog or ship.gm_t)\n");
    }
    for (int k = 0; k < n; k++)
        gf_hydro_free(&hy[k]);
    free(q);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
