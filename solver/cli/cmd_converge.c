/* gyroflume converge: mesh-convergence study of a case over panel sizes: hydrostatics of the
 * mesh and, with --what bem, the BEM coefficients; observed order (Richardson) and the
 * relative change between the two finest sizes (postproc/convergence.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "postproc/convergence.h"
#include "postproc/figures.h"
#include "postproc/plot.h"
#include "solver/base/json.h"
#include "solver/base/json_read.h"
#include "solver/cli/cli.h"
#include "solver/cli/commands.h"
#include "solver/cli/progress.h"
#include "solver/io/hydro_h5.h"
#include "solver/setup/mesh_case.h"
#include "solver/setup/pipeline.h"

static const char usage[] =
    "usage: gyroflume converge [FILE_OR_CASE] --sizes s1,s2,s3[,...] [--what mesh|bem|run] [-o DIR]\n"
    "                          [bem's case options] [--set key=value]... [--json] [--quiet]\n"
    "\n"
    "Mesh convergence: the case's mesh at each panel size (mesh.size), coarse to fine.\n"
    "  mesh: wetted panels, volume, waterplane area, KB, BM_T and GM_T. GM_T uses one centre of\n"
    "        gravity for every size (--cog as given, else ship.cog with its height placed by\n"
    "        ship.gm_t on the FINEST mesh), so that it measures the mesh and not the GM_T target.\n"
    "  bem:  also the BEM (as gyroflume bem) per size into DIR/hydro_<size>.h5 and the diagonal\n"
    "        added mass A_ii, damping B_ii and excitation |X_i| (first heading) at the case's\n"
    "        frequencies (bem.omega / bem.periods); with gnuplot, figures DIR/hydro_*.png\n"
    "        overlay the sizes.\n"
    "  run:  the BEM coefficients (at the case's frequencies) and the time-domain headline\n"
    "        figures in the case's sea: the mean roll amplitude with the gyro off and on and the\n"
    "        anti-roll rate (%, as gyroflume run). The sizes run as one gyroflume batch (a sweep\n"
    "        of mesh.size, --command run) in DIR/batch, resumed: sizes whose result is there and\n"
    "        hydro.h5 files in DIR/batch/cache are not computed again, so the same batch run on\n"
    "        Slurm (gyroflume batch CASE --sweep mesh.size=s1,s2,... --command run -o DIR/batch\n"
    "        --slurm [--set ...], sbatch, --collect DIR/batch) is only read. Figure\n"
    "        DIR/converge_run.png.\n"
    "For every quantity: the observed order p from the three finest sizes (Richardson, on the\n"
    "effective panel size sqrt(wetted area / panels) of each mesh; solving\n"
    "(f_c - f_m)/(f_m - f_f) = (h_c^p - h_m^p)/(h_m^p - h_f^p)), the extrapolated value, Roache's\n"
    "GCI of the finest value, and the relative change |f_f - f_m|/|f_f| between the two finest.\n"
    "The table goes to stdout. With gnuplot (for mesh only with -o), figures DIR/converge_mesh.png\n"
    "(with bem also converge_added_mass, _damping, _excitation.png at the middle frequency) draw\n"
    "each quantity against the effective panel size with its Richardson limit (dashed), f0 + C h^p\n"
    "through the three finest (dotted) and the GCI band of the finest value (shaded);\n"
    "DIR/converge.csv holds every quantity. Without FILE_OR_CASE, the default case cases/tug.cfg.\n"
    "\n"
    "  --sizes LIST          panel sizes (m), at least two (three for an order) [mesh.size]\n"
    "  --what W              mesh (default), bem or run\n"
    "options of gyroflume bem, with the same meaning (each the --set of the key in brackets):\n"
    "  --depth H|inf         water depth (m) [environment.depth]\n"
    "  --omega a:b:step      circular frequencies (rad/s) [bem.omega, and bem.periods = []\n"
    "                        so that the case's periods do not win over it]\n"
    "  --periods T1,T2,...   wave periods (s) instead of --omega [bem.periods]\n"
    "  --headings b1,b2,...  wave headings (deg), direction the waves travel [bem.headings]\n"
    "  --cog x,y,z           centre of gravity (m), taken as given, also the reference point\n"
    "                        unless ship.reference_point is set [ship.cog]\n"
    "  --rho R  --g G        water density (kg/m^3), gravity (m/s^2) [environment.rho, .g]\n"
    "  --lid auto|mesh|none|default\n"
    "                        irregular-frequency lid [bem.lid]\n"
    "  --solver auto|lu|gmres|compressed  linear solver [bem.solver]\n"
    "other options:\n"
    "  -o, --output DIR      folder for the bem files, figures and tables (default ./converge)\n"
    "  --set key=value       override a case key (repeatable)\n"
    "  --json                print {\"what\", \"sizes\", \"effective_sizes\", \"zg_fixed\", \"quantities\":\n"
    "                        [{name, unit, omega, values, status, order, extrapolated, gci_fine,\n"
    "                        rel_change_finest}]} as one JSON object on stdout\n"
    "  -q, --quiet           no progress bar, no table\n"
    "  -h, --help            print this text and exit (0)\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 I/O error, 4 numerical failure,\n"
    "            5 out of memory, 6 unsupported (a mesh file variant that is not read, e.g.\n"
    "            binary .msh), 7 library failure, 70 internal error\n";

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

enum { NQ_MESH = 6 }; /* the mesh quantities first: panels, volume, waterplane area, KB, BM_T, GM_T */

/* A study: the sizes coarse to fine and the quantities over them. */
typedef struct study {
    const gf_cli *cli;
    const char *input;           /* case file or NULL */
    const char *dir;             /* folder of the BEM files and figures */
    int bem;                     /* --what bem or run: the BEM coefficients */
    int run;                     /* --what run: also the time-domain headline figures */
    int n;                       /* sizes */
    double h[SIZES_MAX];         /* mesh.size, coarse to fine */
    double heff[SIZES_MAX];      /* effective panel sizes sqrt(wetted area / panels) */
    gf_hydrostatics hs[SIZES_MAX];
    const double *cog;           /* --cog as given, or NULL: the case's rule (ship.cog, ship.gm_t) */
    double zg;                   /* the CoG height from the finest mesh (NaN: none) */
    gf_hydro *hy[SIZES_MAX];     /* the BEM per size (bem) */
    int nf_bem;                  /* BEM frequencies */
    quantity td[3];              /* --what run: mean roll amplitude gyro off, on; anti-roll rate */
    int ntd;                     /* 3 with --what run, else 0 (appended to q after the BEM's) */
    int nq;                      /* quantities */
    quantity *q;                 /* [nq] */
} study;

/* --sizes into s->h, sorted coarse to fine. Returns 0 or the exit code after printing the error. */
static int parse_sizes(const gf_cli *cli, const char *text, study *s)
{
    if (text == NULL)
        return gf_cli_usage_error(cli, "give --sizes s1,s2,s3 (m)");
    gf_error err = {0};
    s->n = gf_cli_parse_doubles(text, s->h, SIZES_MAX, &err);
    if (s->n < 0)
        return gf_cli_value_error(cli, "--sizes: %s", err.message);
    if (s->n < 2)
        return gf_cli_value_error(cli, "--sizes %s: at least two sizes (three for an observed order)", text);
    qsort(s->h, (size_t)s->n, sizeof s->h[0], cmp_desc);
    for (int k = 0; k < s->n; k++)
        if (!(s->h[k] > 0) || (k && s->h[k] == s->h[k - 1]))
            return gf_cli_value_error(cli, "--sizes %s: sizes must be positive and distinct", text);
    return 0;
}

/* Hydrostatics at every size, the CoG height from the finest mesh, the effective sizes
 * (which must decrease), and the mesh quantities. */
static int mesh_quantities(study *s, gf_error *err)
{
    int rc = GF_OK, n = s->n;
    s->zg = NAN;
    for (int k = n - 1; k >= 0 && rc == GF_OK; k--) {
        gf_case *c = case_with_size(s->cli, s->input, s->h[k], err);
        gf_mesh *m = NULL;
        if (c == NULL)
            rc = err->code;
        if (rc == GF_OK)
            rc = gf_mesh_from_case(c, &m, err);
        if (rc == GF_OK)
            rc = gf_hydrostatics_compute(m, &s->hs[k], err);
        if (rc == GF_OK && k == n - 1) {
            int have_cog = 0;
            gf_stability st;
            double rho, g;
            rc = gf_mesh_case_stability(c, &s->hs[k], s->cog, 0, 0, &have_cog, &st, &rho, &g, err);
            if (rc == GF_OK && have_cog)
                s->zg = st.cog[2];
        }
        if (rc)
            gf_error_prefix(err, "mesh size %g m", s->h[k]);
        gf_mesh_free(&m);
        gf_case_free(&c);
    }
    for (int k = 0; k < n && rc == GF_OK; k++) {
        s->heff[k] = sqrt(s->hs[k].wetted_area / s->hs[k].npanel_wetted);
        if (k > 0 && !(s->heff[k] < s->heff[k - 1]))
            rc = GF_ERROR(err, GF_EINVAL,
                          "mesh sizes %g and %g m give effective panel sizes %.4g and %.4g m: not a refinement",
                          s->h[k - 1], s->h[k], s->heff[k - 1], s->heff[k]);
    }
    quantity *q = s->q;
    for (int k = 0; k < n && rc == GF_OK; k++) {
        const gf_hydrostatics *hs = &s->hs[k];
        q[0].value[k] = hs->npanel_wetted;
        q[1].value[k] = hs->volume;
        q[2].value[k] = hs->waterplane_area;
        q[3].value[k] = hs->cob[2] + hs->draft;          /* KB above the keel */
        q[4].value[k] = hs->bm_t;
        q[5].value[k] = hs->cob[2] + hs->bm_t - s->zg; /* GM_T = z_B + BM_T - z_G (KG fixed) */
    }
    return rc;
}

/* The BEM at every size into DIR/hydro_<size>.h5, read back. */
static int bem_sizes(study *s, gf_progress *prog, gf_error *err)
{
    if (mkdir(s->dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", s->dir, strerror(errno));
    int rc = GF_OK;
    for (int k = 0; k < s->n && rc == GF_OK; k++) {
        char out[4200];
        snprintf(out, sizeof out, "%s/hydro_%g.h5", s->dir, s->h[k]);
        gf_case *c = case_with_size(s->cli, s->input, s->h[k], err);
        if (c == NULL)
            rc = err->code ? err->code : GF_EINVAL;
        gf_pipeline_bem_options o;
        gf_pipeline_bem_options_init(&o);
        o.output = out;
        o.cog = s->cog;
        gf_pipeline_bem_result *r = NULL;
        if (rc == GF_OK && (rc = gf_pipeline_bem(c, &o, &r, err)) != GF_OK)
            gf_error_prefix(err, "the BEM at mesh size %g m", s->h[k]);
        gf_pipeline_bem_result_free(&r);
        gf_case_free(&c);
        if (rc == GF_OK)
            rc = gf_hydro_read_h5(out, &s->hy[k], err);
        if (rc == GF_OK && (s->hy[k]->nfreq != s->hy[0]->nfreq || s->hy[k]->nheading != s->hy[0]->nheading))
            rc = GF_ERROR(err, GF_EINTERNAL, "%s: frequencies or headings differ from the first size", out);
        gf_progress_update(prog, k + 1);
    }
    return rc;
}

/* --what run: the sizes as one batch through `gyroflume batch` (a sweep of mesh.size, command
 * run: mesh, BEM cached in DIR/batch/cache, and the case's sea with the gyro off and on) in
 * DIR/batch, resumed, so that finished sizes and cached hydro.h5 files are not computed again,
 * and a batch run elsewhere with the same command line (--slurm, then --collect) is only read.
 * Then each size's hydro.h5 (from its result's files) is read for the BEM quantities. */
static int run_sizes(study *s, gf_progress *prog, gf_error *err)
{
    char bdir[4200], sweep[64 * SIZES_MAX + 16], path[4300];
    snprintf(bdir, sizeof bdir, "%s/batch", s->dir);
    if (mkdir(s->dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create folder %s: %s", s->dir, strerror(errno));
    size_t len = (size_t)snprintf(sweep, sizeof sweep, "mesh.size=");
    for (int k = 0; k < s->n; k++)
        len += (size_t)snprintf(sweep + len, sizeof sweep - len, "%s%.15g", k ? "," : "", s->h[k]);
    enum { ARGS_MAX = 16 + 4 * GF_CLI_SET_MAX };
    char *argv[ARGS_MAX];
    int argc = 0;
    argv[argc++] = "batch";
    if (s->input)
        argv[argc++] = (char *)s->input;
    argv[argc++] = "--sweep", argv[argc++] = sweep;
    argv[argc++] = "--command", argv[argc++] = "run";
    argv[argc++] = "-o", argv[argc++] = bdir;
    argv[argc++] = "--resume";
    argv[argc++] = "--quiet";
    for (int i = 0; i < s->cli->noption_set && argc + 2 < ARGS_MAX; i++)
        argv[argc++] = "--set", argv[argc++] = (char *)s->cli->option_set[i];
    for (int i = 0; i < s->cli->nset && argc + 2 < ARGS_MAX; i++)
        argv[argc++] = "--set", argv[argc++] = (char *)s->cli->set[i];
    argv[argc] = NULL;
    int code = gf_cmd_batch(argc, argv);
    gf_progress_update(prog, s->n);
    snprintf(path, sizeof path, "%s/batch.jsonl", bdir);
    char *text = gf_cli_read_text(path);
    if (text == NULL)
        return GF_ERROR(err, GF_EIO, "the batch of the sizes wrote no %s (exit code %d)", path, code);
    double v[3][SIZES_MAX];
    int found[SIZES_MAX] = {0}, rc = GF_OK;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < SIZES_MAX; i++)
            v[k][i] = NAN;
    for (char *l = text, *nl; rc == GF_OK && l && *l; l = nl ? nl + 1 : NULL) {
        nl = strchr(l, '\n');
        if (nl)
            *nl = '\0';
        gf_jv *j = NULL;
        gf_error e = {0};
        if (gf_jv_parse(l, &j, &e) != GF_OK)
            continue;
        const gf_jv *ok = gf_jv_get(j, "ok");
        double m = gf_jv_number_at(j, "member");
        const char *hydro = gf_jv_string_at(j, "result.files.hydro.path");
        int k = isfinite(m) && m >= 0 && m < s->n ? (int)m : -1;
        if (k >= 0 && ok && ok->type == GF_JV_BOOL && ok->number == 1 && hydro && s->hy[k] == NULL) {
            v[0][k] = gf_jv_number_at(j, "result.gyro_off.roll_mean_amplitude_deg");
            v[1][k] = gf_jv_number_at(j, "result.gyro_on.roll_mean_amplitude_deg");
            v[2][k] = 100 * gf_jv_number_at(j, "result.anti_roll_rate");
            found[k] = 1;
            rc = gf_hydro_read_h5(hydro, &s->hy[k], err);
            if (rc == GF_OK && (s->hy[k]->nfreq != s->hy[0]->nfreq || s->hy[k]->nheading != s->hy[0]->nheading))
                rc = GF_ERROR(err, GF_EINTERNAL, "%s: frequencies or headings differ from the first size", hydro);
        }
        gf_jv_free(&j);
    }
    free(text);
    for (int k = 0; k < s->n && rc == GF_OK; k++)
        if (!found[k])
            rc = GF_ERROR(err, GF_ENUMERIC, "mesh size %g m: its run failed or is missing (%s; exit code %d)",
                          s->h[k], path, code);
    if (rc)
        return rc;
    s->ntd = 3;
    const char *name[3] = {"roll_mean_off", "roll_mean_on", "anti_roll_rate"};
    const char *unit[3] = {"deg", "deg", "%"};
    for (int q = 0; q < 3; q++) {
        quantity *x = &s->td[q];
        memset(x, 0, sizeof *x);
        snprintf(x->name, sizeof x->name, "%s", name[q]);
        snprintf(x->unit, sizeof x->unit, "%s", unit[q]);
        x->omega = NAN;
        memcpy(x->value, v[q], sizeof x->value);
    }
    return GF_OK;
}

/* The diagonal added mass A_ii, damping B_ii and first-heading |X_i| at every frequency, after
 * the mesh quantities. */
static int bem_quantities(study *s, gf_error *err)
{
    int nf = s->nf_bem = s->hy[0]->nfreq;
    quantity *qq = realloc(s->q, sizeof *s->q * (size_t)(NQ_MESH + 18 * nf));
    if (qq == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory");
    s->q = qq;
    gf_hydro *const *hy = s->hy;
    for (int kind = 0; kind < 3; kind++)
        for (int i = 0; i < 6; i++)
            for (int f = 0; f < nf; f++) {
                quantity *x = &s->q[s->nq++];
                memset(x, 0, sizeof *x);
                x->omega = hy[0]->omega[f];
                snprintf(x->name, sizeof x->name, "%s%s", kind == 0 ? "A" : kind == 1 ? "B" : "|X", mode_label[i]);
                if (kind == 2)
                    x->name[3] = '\0', strcat(x->name, "|"); /* "|X1|" */
                snprintf(x->unit, sizeof x->unit, "%s",
                         kind == 0 ? (i < 3 ? "kg" : "kg m^2")
                                   : kind == 1 ? (i < 3 ? "N s/m" : "N m s/rad") : (i < 3 ? "N/m" : "N m/m"));
                for (int k = 0; k < s->n; k++)
                    x->value[k] = kind == 0   ? hy[k]->added_mass[gf_hydro_ij(f, i, i)]
                                  : kind == 1 ? hy[k]->damping[gf_hydro_ij(f, i, i)]
                                  : hy[k]->nheading ? cabs(hy[k]->excitation[gf_hydro_fhm(hy[k], f, 0, i)])
                                                    : NAN;
            }
    return GF_OK;
}

/* The time-domain figures after the BEM quantities. */
static int append_td(study *s, gf_error *err)
{
    if (s->ntd == 0)
        return GF_OK;
    quantity *qq = realloc(s->q, sizeof *s->q * (size_t)(s->nq + s->ntd));
    if (qq == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory");
    s->q = qq;
    memcpy(s->q + s->nq, s->td, sizeof *s->q * (size_t)s->ntd);
    s->nq += s->ntd;
    return GF_OK;
}

/* Figures DIR/hydro_*.png overlaying the sizes, when gnuplot is there; a failure is a note. */
static void bem_figures(const study *s)
{
    if (!gf_plot_available())
        return;
    char labels[SIZES_MAX][48];
    const char *lp[SIZES_MAX];
    for (int k = 0; k < s->n; k++) {
        snprintf(labels[k], sizeof labels[k], "size %g m", s->h[k]);
        lp[k] = labels[k];
    }
    gf_error perr = {0};
    if (gf_fig_hydro((const gf_hydro *const *)s->hy, lp, s->n, s->dir, "png", NULL, &perr) != GF_OK &&
        !s->cli->quiet)
        fprintf(stderr, "gyroflume converge: figures not written: %s\n", perr.message);
}

/* Richardson for every quantity. BEM coefficients that vanish by symmetry (e.g. roll of a body
 * of revolution about its axis) are round-off: negligible against the largest diagonal term of
 * the same kind (rotations scaled by the waterplane area, a length squared). The panel count
 * is the refinement itself, not a result that converges. */
static void estimate_all(study *s)
{
    const int n = s->n, nf = s->nf_bem;
    quantity *q = s->q;
    for (int k = 0; k < s->nq; k++) {
        estimate(&q[k], s->heff, n);
        if (k < NQ_MESH || k >= NQ_MESH + 18 * nf)
            continue; /* the mesh and the time-domain figures */
        int kind = (k - NQ_MESH) / (6 * nf), f = (k - NQ_MESH) % nf;
        double big = 0, awp = s->hs[n - 1].waterplane_area;
        for (int i = 0; i < 6; i++) {
            const quantity *o = &q[NQ_MESH + (kind * 6 + i) * nf + f];
            double sc = i >= 3 ? (kind == 2 ? sqrt(awp) : awp) : 1;
            big = fmax(big, fabs(o->value[n - 1]) / sc);
        }
        int i = ((k - NQ_MESH) / nf) % 6;
        double sc = i >= 3 ? (kind == 2 ? sqrt(awp) : awp) : 1;
        if (!(fabs(q[k].value[n - 1]) / sc > 1e-4 * big)) {
            q[k].rich.status = GF_RICHARDSON_CONVERGED;
            q[k].rich.order = q[k].rich.extrapolated = q[k].rich.gci_fine = q[k].rich.rel_change = NAN;
            q[k].negligible = 1;
        }
    }
    q[0].rich.status = GF_RICHARDSON_BAD_INPUT;
    q[0].rich.order = q[0].rich.extrapolated = q[0].rich.gci_fine = q[0].rich.rel_change = NAN;
}

/* Figures DIR/converge_*.png (and .csv): every mesh quantity against the effective panel size
 * with its Richardson limit and GCI band, and with --what bem the A_ii, B_ii and |X_i| of
 * each mode at the middle frequency of the table (every frequency is in DIR/converge.csv). */
static void convergence_figures(const study *s)
{
    /* the mesh study writes nothing unless a folder is asked for (-o); the BEM one writes there anyway */
    if (!gf_plot_available() || (!s->bem && s->cli->output == NULL))
        return;
    gf_error perr = {0};
    int rc = GF_OK;
    if (mkdir(s->dir, 0777) != 0 && errno != EEXIST)
        rc = GF_ERROR(&perr, GF_EIO, "cannot create folder %s: %s", s->dir, strerror(errno));
    gf_fig_converged fq[6];
    int nf = 0;
    for (int k = 1; k < NQ_MESH && rc == GF_OK; k++) {
        const quantity *q = &s->q[k];
        if (!isfinite(q->value[s->n - 1]))
            continue; /* gm_t without a centre of gravity */
        fq[nf++] = (gf_fig_converged){q->name, q->unit, NAN, q->value, q->rich, q->negligible};
    }
    if (rc == GF_OK && nf)
        rc = gf_fig_convergence(fq, nf, s->heff, s->n, 3, "Mesh convergence: hydrostatics", s->dir, "converge_mesh",
                                "png", NULL, &perr);
    if (rc == GF_OK && s->bem && s->nf_bem > 0) {
        const char *name[3] = {"converge_added_mass", "converge_damping", "converge_excitation"};
        const char *title[3] = {"Mesh convergence: added mass A_{ii}", "Mesh convergence: radiation damping B_{ii}",
                                "Mesh convergence: excitation |X_i|, first heading"};
        int f = s->nf_bem / 2;
        for (int kind = 0; kind < 3 && rc == GF_OK; kind++) {
            for (int i = 0; i < 6; i++) {
                const quantity *q = &s->q[NQ_MESH + (kind * 6 + i) * s->nf_bem + f];
                fq[i] = (gf_fig_converged){q->name, q->unit, q->omega, q->value, q->rich, q->negligible};
            }
            rc = gf_fig_convergence(fq, 6, s->heff, s->n, 3, title[kind], s->dir, name[kind], "png", NULL, &perr);
        }
    }
    if (rc == GF_OK && s->ntd) {
        for (int i = 0; i < s->ntd; i++) {
            const quantity *q = &s->q[s->nq - s->ntd + i];
            fq[i] = (gf_fig_converged){q->name, q->unit, NAN, q->value, q->rich, q->negligible};
        }
        rc = gf_fig_convergence(fq, s->ntd, s->heff, s->n, 3, "Mesh convergence: time domain, the case's sea",
                                s->dir, "converge_run", "png", NULL, &perr);
    }
    if (rc == GF_OK) {
        gf_fig_converged *all = malloc(sizeof *all * (size_t)s->nq);
        char path[4200];
        snprintf(path, sizeof path, "%s/converge.csv", s->dir);
        if (all == NULL) {
            rc = GF_ERROR(&perr, GF_ENOMEM, "no memory");
        } else {
            for (int k = 0; k < s->nq; k++) {
                const quantity *q = &s->q[k];
                all[k] = (gf_fig_converged){q->name, q->unit, q->omega, q->value, q->rich, q->negligible};
            }
            rc = gf_fig_convergence_csv(all, s->nq, s->heff, s->n, path, &perr);
        }
        free(all);
    }
    if (rc != GF_OK && !s->cli->quiet)
        fprintf(stderr, "gyroflume converge: figures not written: %s\n", perr.message);
}

static const char *status_text(const study *s, int k)
{
    const quantity *q = &s->q[k];
    return k == 0            ? NULL
           : q->negligible   ? "negligible"
           : s->n < 3        ? "two sizes: no order"
                             : gf_richardson_status_name(q->rich.status);
}

static void print_json(const study *s, const char *what)
{
    gf_json j;
    gf_json_init(&j, stdout, 1);
    gf_json_object_begin(&j, NULL);
    gf_json_string(&j, "what", what);
    gf_json_numbers(&j, "sizes", s->h, s->n);
    gf_json_numbers(&j, "effective_sizes", s->heff, s->n);
    gf_json_number(&j, "zg_fixed", s->zg);
    gf_json_array_begin(&j, "quantities");
    for (int k = 0; k < s->nq; k++) {
        const quantity *q = &s->q[k];
        const char *status = status_text(s, k);
        gf_json_object_begin(&j, NULL);
        gf_json_string(&j, "name", q->name);
        gf_json_string(&j, "unit", q->unit);
        if (isfinite(q->omega))
            gf_json_number(&j, "omega", q->omega);
        gf_json_numbers(&j, "values", q->value, s->n);
        gf_json_string(&j, "status", status ? status : "n/a");
        gf_json_number(&j, "order", q->rich.order);
        gf_json_number(&j, "extrapolated", q->rich.extrapolated);
        gf_json_number(&j, "gci_fine", q->rich.gci_fine);
        gf_json_number(&j, "rel_change_finest", q->rich.rel_change);
        gf_json_object_end(&j);
    }
    gf_json_array_end(&j);
    gf_json_object_end(&j);
    gf_json_finish(&j);
}

static void print_table(const study *s)
{
    printf("%-16s %-10s", "quantity", "omega");
    for (int k = 0; k < s->n; k++) {
        char hdr[32];
        snprintf(hdr, sizeof hdr, "h=%g (%.3g) m", s->h[k], s->heff[k]);
        printf(" %14s", hdr);
    }
    printf(" %8s %14s %9s %10s  %s\n", "order", "extrapolated", "GCI %", "change %", "status");
    for (int k = 0; k < s->nq; k++) {
        const quantity *q = &s->q[k];
        const char *status = status_text(s, k);
        char w[16] = "";
        if (isfinite(q->omega))
            snprintf(w, sizeof w, "%.4g", q->omega);
        printf("%-16s %-10s", q->name, w);
        for (int i = 0; i < s->n; i++)
            printf(" %14.7g", q->value[i]);
        printf(" %8.3f %14.7g %9.3f %10.4f  %s\n", q->rich.order, q->rich.extrapolated, 100 * q->rich.gci_fine,
               100 * q->rich.rel_change, status ? status : "");
    }
    printf("(h: mesh.size, in brackets the effective size sqrt(wetted area / panels) the order is computed on)\n");
    if (!isfinite(s->zg))
        printf("(gm_t: no centre of gravity in the case: set ship.cog or ship.gm_t)\n");
}

int gf_cmd_converge(int argc, char **argv)
{
    gf_cli cli;
    gf_cli_init(&cli, "converge", usage);
    const char *sizes_text = NULL, *what = "mesh";
    gf_cli_bem_keys k = {0}; /* the options of bem, with the same meaning (no --size: --sizes) */
    const gf_cli_option options[] = {GF_CLI_OPT_TEXT("--sizes", &sizes_text, NULL),
                                     GF_CLI_OPT_TEXT("--what", &what, "mesh|bem|run"),
                                     GF_CLI_OPT_TEXT("--depth", &k.depth, NULL),
                                     GF_CLI_OPT_TEXT("--rho", &k.rho, NULL),
                                     GF_CLI_OPT_TEXT("--g", &k.g, NULL),
                                     GF_CLI_OPT_TEXT("--lid", &k.lid, "auto|mesh|none|default"),
                                     GF_CLI_OPT_TEXT("--solver", &k.solver, "auto|lu|gmres|compressed"),
                                     GF_CLI_OPT_TEXT("--headings", &k.headings, NULL),
                                     GF_CLI_OPT_TEXT("--periods", &k.periods, NULL),
                                     GF_CLI_OPT_TEXT("--cog", &k.cog, NULL),
                                     GF_CLI_OPT_TEXT("--omega", &k.omega, NULL),
                                     GF_CLI_OPT_END};
    int rc_parse = gf_cli_parse(&cli, argc, argv, options);
    if (rc_parse || cli.help)
        return rc_parse;
    int code = gf_cli_bem_keys_apply(&cli, &k);
    if (code)
        return code;
    if (cli.npositional > 1)
        return gf_cli_usage_error(&cli, "one case file at most");
    study s;
    memset(&s, 0, sizeof s);
    code = parse_sizes(&cli, sizes_text, &s);
    if (code)
        return code;
    s.cli = &cli;
    s.cog = k.have_cog ? k.cog_value : NULL;
    s.input = cli.npositional ? cli.positional[0] : NULL;
    s.dir = cli.output ? cli.output : "converge";
    s.run = strcmp(what, "run") == 0;
    s.bem = s.run || strcmp(what, "bem") == 0;
    gf_error err = {0};
    s.nq = NQ_MESH;
    s.q = calloc(NQ_MESH, sizeof *s.q);
    if (s.q == NULL) {
        GF_ERROR(&err, GF_ENOMEM, "no memory");
        return gf_cli_fail(&cli, &err);
    }
    const char *qn[NQ_MESH] = {"panels", "volume", "waterplane_area", "kb", "bm_t", "gm_t"};
    const char *qu[NQ_MESH] = {"", "m^3", "m^2", "m", "m", "m"};
    for (int k = 0; k < NQ_MESH; k++) {
        snprintf(s.q[k].name, sizeof s.q[k].name, "%s", qn[k]);
        snprintf(s.q[k].unit, sizeof s.q[k].unit, "%s", qu[k]);
        s.q[k].omega = NAN;
    }
    gf_progress prog;
    gf_progress_begin(&prog, s.run ? "converge (mesh + run)" : s.bem ? "converge (mesh + bem)" : "converge (mesh)", s.n, cli.quiet || cli.json);
    int rc = mesh_quantities(&s, &err);
    if (rc == GF_OK && s.bem) {
        rc = s.run ? run_sizes(&s, &prog, &err) : bem_sizes(&s, &prog, &err);
        if (rc == GF_OK)
            rc = bem_quantities(&s, &err);
        if (rc == GF_OK)
            rc = append_td(&s, &err);
        if (rc == GF_OK)
            bem_figures(&s);
    }
    gf_progress_end(&prog);
    if (rc == GF_OK) {
        estimate_all(&s);
        convergence_figures(&s);
        if (cli.json)
            print_json(&s, what);
        else if (!cli.quiet)
            print_table(&s);
    }
    for (int k = 0; k < s.n; k++)
        gf_hydro_free(&s.hy[k]);
    free(s.q);
    return rc ? gf_cli_fail(&cli, &err) : 0;
}
