#include "postproc/figures.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "postproc/plot.h"
#include "postproc/spectrum.h"

#define RAD2DEG (180.0 / M_PI)
#define POINTS_MAX 20000 /* per time series; longer records are decimated */

/* A CSV table built row by row: ncol numbers per row, and with several sources (files) a
 * first text column naming the row's source. */
typedef struct table {
    int ncol;
    char (*name)[80];   /* [ncol] column names with units */
    long nrow, cap;
    double *v;          /* [nrow][ncol] */
    const char **src;   /* [nrow] source label of each row (borrowed) */
} table;

static int table_init(table *t, int ncol, gf_error *err)
{
    memset(t, 0, sizeof *t);
    t->ncol = ncol;
    t->name = calloc((size_t)(ncol > 0 ? ncol : 1), sizeof *t->name);
    if (t->name == NULL)
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    return GF_OK;
}

static double *table_row(table *t, const char *src, gf_error *err)
{
    if (t->nrow == t->cap) {
        long cap = t->cap ? 2 * t->cap : 256;
        double *v = realloc(t->v, sizeof(double) * (size_t)(cap * t->ncol));
        if (v == NULL) {
            GF_ERROR(err, GF_ENOMEM, "plot: no memory");
            return NULL;
        }
        t->v = v;
        const char **sp = realloc(t->src, sizeof *sp * (size_t)cap);
        if (sp == NULL) {
            GF_ERROR(err, GF_ENOMEM, "plot: no memory");
            return NULL;
        }
        t->src = sp;
        t->cap = cap;
    }
    t->src[t->nrow] = src;
    double *row = t->v + t->nrow++ * t->ncol;
    for (int c = 0; c < t->ncol; c++)
        row[c] = NAN;
    return row;
}

static void table_free(table *t)
{
    free(t->name), free(t->v), free(t->src);
    memset(t, 0, sizeof *t);
}

static void record(gf_fig_written *out, const char *path)
{
    if (out && out->n < GF_FIG_WRITTEN_MAX)
        snprintf(out->path[out->n++], sizeof out->path[0], "%s", path);
}

/* dir/name.csv; with_src: the first column "source" names each row's file. */
static int table_write(const table *t, const char *dir, const char *name, int with_src, gf_fig_written *out,
                       gf_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.csv", dir, name);
    const char **names = malloc(sizeof *names * (size_t)(t->ncol ? t->ncol : 1));
    const double **col = malloc(sizeof *col * (size_t)(t->ncol ? t->ncol : 1));
    long *stride = malloc(sizeof *stride * (size_t)(t->ncol ? t->ncol : 1));
    int rc = GF_OK;
    if (!names || !col || !stride) {
        rc = GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    } else {
        for (int c = 0; c < t->ncol; c++)
            names[c] = t->name[c], col[c] = t->v + c, stride[c] = t->ncol;
        rc = gf_plot_write_csv(path, t->ncol, names, t->nrow, col, stride, "source", with_src ? t->src : NULL, err);
    }
    free(names), free(col), free(stride);
    if (rc == GF_OK)
        record(out, path);
    return rc;
}

int gf_fig_parse_what(const char *text, int *what, gf_error *err)
{
    *what = 0;
    const char *p = text;
    while (*p) {
        const char *c = strchr(p, ',');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        if (n == 4 && strncmp(p, "roll", 4) == 0)
            *what |= GF_FIG_ROLL;
        else if (n == 10 && strncmp(p, "precession", 10) == 0)
            *what |= GF_FIG_PRECESSION;
        else if (n == 5 && strncmp(p, "waves", 5) == 0)
            *what |= GF_FIG_WAVES;
        else if (n == 8 && strncmp(p, "spectrum", 8) == 0)
            *what |= GF_FIG_SPECTRUM;
        else if (n == 3 && strncmp(p, "all", 3) == 0)
            *what |= GF_FIG_ALL;
        else if (n == 5 && strncmp(p, "field", 5) == 0)
            *what |= GF_FIG_FIELD;
        else
            return GF_ERROR(err, GF_EINVAL, "--what '%s': expected roll, precession, waves, spectrum, all or field",
                            text);
        p += n + (c ? 1 : 0);
    }
    if (*what == 0)
        return GF_ERROR(err, GF_EINVAL, "--what: empty");
    return GF_OK;
}

static int finish(const gf_plot_figure *f, const char *dir, const char *name, const char *format,
                  gf_fig_written *out, gf_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.%s", dir, name, format);
    int rc = gf_plot_write(f, path, format, err);
    if (rc == GF_OK)
        record(out, path);
    return rc;
}

static void time_series(gf_plot_series *s, const gf_run_data *r, const double *y, long ystride, const char *label)
{
    long step = r->nt > POINTS_MAX ? (r->nt + POINTS_MAX - 1) / POINTS_MAX : 1;
    snprintf(s->title, sizeof s->title, "%s", label);
    s->n = r->nt / step;
    s->x = r->t;
    s->xstride = step;
    s->y = y;
    s->ystride = ystride * step;
    s->points = 0;
}

/* The table of a figure whose every panel holds series s of source src[s] (s < nsrc), the
 * series of one source sharing their abscissae: a column x and one per panel. */
static int panels_table(const gf_plot_figure *f, int nsrc, const char *const *src, const char *xname,
                        const char *const *ynames, const char *dir, const char *name, gf_fig_written *out,
                        gf_error *err)
{
    table t;
    int rc = table_init(&t, 1 + f->npanel, err);
    if (rc)
        return rc;
    snprintf(t.name[0], sizeof t.name[0], "%s", xname);
    for (int p = 0; p < f->npanel; p++)
        snprintf(t.name[1 + p], sizeof t.name[0], "%s", ynames[p]);
    for (int s = 0; s < nsrc && rc == GF_OK; s++) {
        const gf_plot_series *s0 = &f->panel[0].series[s];
        long xs = s0->xstride > 0 ? s0->xstride : 1;
        for (long k = 0; k < s0->n && rc == GF_OK; k++) {
            double *row = table_row(&t, src[s], err);
            if (row == NULL) {
                rc = err->code;
                break;
            }
            row[0] = s0->x[k * xs];
            for (int p = 0; p < f->npanel; p++) {
                const gf_plot_series *se = &f->panel[p].series[s];
                long ys = se->ystride > 0 ? se->ystride : 1;
                if (s < f->panel[p].nseries && k < se->n)
                    row[1 + p] = se->y[k * ys];
            }
        }
    }
    if (rc == GF_OK)
        rc = table_write(&t, dir, name, nsrc > 1, out, err);
    table_free(&t);
    return rc;
}

/* The series the figures draw in their units, per run k: scratch[4k] roll (deg), with a gyro
 * scratch[4k + 1] the first gyro's precession angle (deg) and scratch[4k + 2] its gimbal
 * torque (kN m); scratch[4k + 3] is left for the spectra. */
static int run_scratch(const gf_run_data *runs, int n, double **scratch, gf_error *err)
{
    for (int k = 0; k < n; k++) {
        const gf_run_data *r = &runs[k];
        scratch[4 * k] = malloc(sizeof(double) * (size_t)(r->nt ? r->nt : 1));
        if (scratch[4 * k] == NULL)
            return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
        for (long i = 0; i < r->nt; i++)
            scratch[4 * k][i] = r->motions[i * 6 + 3] * RAD2DEG;
        if (r->ngyro > 0) {
            scratch[4 * k + 1] = malloc(sizeof(double) * (size_t)r->nt);
            scratch[4 * k + 2] = malloc(sizeof(double) * (size_t)r->nt);
            if (!scratch[4 * k + 1] || !scratch[4 * k + 2])
                return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
            for (long i = 0; i < r->nt; i++) {
                scratch[4 * k + 1][i] = r->gyro_angle[i * r->ngyro] * RAD2DEG;
                scratch[4 * k + 2][i] = r->gimbal_torque[i * r->ngyro] / 1000.0;
            }
        }
    }
    return GF_OK;
}

/* One output of gf_fig_runs: where it goes and what it is drawn from. */
typedef struct fig_job {
    const gf_run_data *runs;
    const char *const *labels;
    int n;
    double **scratch; /* see run_scratch */
    const gf_fig_target *targets; /* [n] or NULL */
    const char *dir, *format;
    gf_fig_written *out;
} fig_job;

static int fig_roll(const fig_job *j, gf_plot_figure *f, char label[][128], gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 1, f->rows = 1, f->cols = 1, f->width = 1100, f->height = 480;
    gf_plot_panel *p = &f->panel[0];
    snprintf(p->title, sizeof p->title, "Roll");
    snprintf(p->xlabel, sizeof p->xlabel, "time t (s)");
    snprintf(p->ylabel, sizeof p->ylabel, "roll angle φ (deg)");
    for (int k = 0; k < j->n; k++)
        time_series(&p->series[p->nseries++], &j->runs[k], j->scratch[4 * k], 1, label[k]);
    const char *yn[1] = {"roll (deg)"};
    int rc = finish(f, j->dir, "roll", j->format, j->out, err);
    return rc ? rc : panels_table(f, j->n, j->labels, "t (s)", yn, j->dir, "roll", j->out, err);
}

static int fig_precession(const fig_job *j, gf_plot_figure *f, gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 2, f->rows = 2, f->cols = 1, f->width = 1100, f->height = 860;
    snprintf(f->panel[0].title, sizeof f->panel[0].title, "Precession (gimbal) angle, first gyro");
    snprintf(f->panel[0].xlabel, sizeof f->panel[0].xlabel, "time t (s)");
    snprintf(f->panel[0].ylabel, sizeof f->panel[0].ylabel, "precession angle β (deg)");
    snprintf(f->panel[1].title, sizeof f->panel[1].title, "Gimbal torque (damper + brake + stops + actuator)");
    snprintf(f->panel[1].xlabel, sizeof f->panel[1].xlabel, "time t (s)");
    snprintf(f->panel[1].ylabel, sizeof f->panel[1].ylabel, "gimbal torque (kN m)");
    const char *src[GF_PLOT_SERIES_MAX];
    int nsrc = 0;
    for (int k = 0; k < j->n; k++) {
        const gf_run_data *r = &j->runs[k];
        if (r->ngyro == 0 || !gf_run_gyro_active(r))
            continue;
        src[nsrc++] = j->labels[k];
        char l[128];
        snprintf(l, sizeof l, "%s: max %.1f°", j->labels[k], r->precession_max_deg);
        time_series(&f->panel[0].series[f->panel[0].nseries++], r, j->scratch[4 * k + 1], 1, l);
        time_series(&f->panel[1].series[f->panel[1].nseries++], r, j->scratch[4 * k + 2], 1, j->labels[k]);
    }
    const char *yn[2] = {"precession (deg)", "gimbal torque (kN m)"};
    int rc = finish(f, j->dir, "precession", j->format, j->out, err);
    return rc || nsrc == 0 ? rc : panels_table(f, nsrc, src, "t (s)", yn, j->dir, "precession", j->out, err);
}

static int fig_waves(const fig_job *j, gf_plot_figure *f, gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 1, f->rows = 1, f->cols = 1, f->width = 1100, f->height = 480;
    gf_plot_panel *p = &f->panel[0];
    snprintf(p->title, sizeof p->title, "Wave elevation at the origin");
    snprintf(p->xlabel, sizeof p->xlabel, "time t (s)");
    snprintf(p->ylabel, sizeof p->ylabel, "elevation η (m)");
    for (int k = 0; k < j->n; k++) {
        char l[128];
        snprintf(l, sizeof l, "%s: H_s measured %.2f m", j->labels[k], j->runs[k].wave_hs_measured);
        time_series(&p->series[p->nseries++], &j->runs[k], j->runs[k].eta, 1, l);
    }
    const char *yn[1] = {"elevation (m)"};
    int rc = finish(f, j->dir, "waves", j->format, j->out, err);
    return rc ? rc : panels_table(f, j->n, j->labels, "t (s)", yn, j->dir, "waves", j->out, err);
}

/* Band-averaged spectral densities from t >= t0 of run r's roll (deg, `roll`) into
 * w[0..*m1) (frequency) and w[cap..cap + *m1) (density), and of its wave elevation into
 * w[2 cap..) and w[3 cap..) (*m2 values). */
static int run_spectra(const gf_run_data *r, const double *roll, double t0, double *w, int cap, int *m1, int *m2,
                       gf_error *err)
{
    double tstart = t0 < r->t[r->nt - 1] - 10 ? t0 : r->t[0];
    long dec = r->nt > 40000 ? r->nt / 40000 + 1 : 1; /* decimate long records (well above 3 rad/s Nyquist) */
    /* decimated copies for the DFT */
    long nd = r->nt / dec;
    double *td = malloc(sizeof(double) * (size_t)(nd ? nd : 1) * 3);
    if (td == NULL)
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    for (long i = 0; i < nd; i++) {
        td[i] = r->t[i * dec];
        td[nd + i] = roll[i * dec];
        td[2 * nd + i] = r->eta[i * dec];
    }
    /* band averaging: about 60 estimates below 4 rad/s whatever the record length */
    double trec = td[nd - 1] - tstart;
    int band = trec > 0 ? (int)(4.0 * trec / (2 * M_PI) / 60.0) : 1;
    if (band < 1)
        band = 1;
    int rc = gf_spectrum_density(td, td + nd, nd, 1, tstart, 4.0, band, w, w + cap, cap, m1, err);
    if (rc == GF_OK)
        rc = gf_spectrum_density(td, td + 2 * nd, nd, 1, tstart, 4.0, band, w + 2 * cap, w + 3 * cap, cap, m2, err);
    free(td);
    return rc;
}

static int fig_spectrum(const fig_job *j, gf_plot_figure *f, double t0, gf_error *err)
{
    int rc = GF_OK;
    memset(f, 0, sizeof *f);
    f->npanel = 2, f->rows = 2, f->cols = 1, f->width = 1100, f->height = 860;
    snprintf(f->panel[0].title, sizeof f->panel[0].title, "Roll spectral density (t ≥ %g s, band-averaged)", t0);
    snprintf(f->panel[0].xlabel, sizeof f->panel[0].xlabel, "frequency ω (rad/s)");
    snprintf(f->panel[0].ylabel, sizeof f->panel[0].ylabel, "S_φ (deg² s/rad)");
    snprintf(f->panel[1].title, sizeof f->panel[1].title, "Wave elevation spectral density at the origin");
    snprintf(f->panel[1].xlabel, sizeof f->panel[1].xlabel, "frequency ω (rad/s)");
    snprintf(f->panel[1].ylabel, sizeof f->panel[1].ylabel, "S_η (m² s/rad)");
    for (int k = 0; k < j->n && rc == GF_OK; k++) {
        int cap = 4096, m1 = 0, m2 = 0;
        double *w = malloc(sizeof(double) * 4 * (size_t)cap);
        if (w == NULL)
            return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
        j->scratch[4 * k + 3] = w;
        rc = run_spectra(&j->runs[k], j->scratch[4 * k], t0, w, cap, &m1, &m2, err);
        if (rc)
            break;
        gf_plot_series *s = &f->panel[0].series[f->panel[0].nseries++];
        snprintf(s->title, sizeof s->title, "%s", j->labels[k]);
        s->n = m1, s->x = w, s->y = w + cap;
        s = &f->panel[1].series[f->panel[1].nseries++];
        snprintf(s->title, sizeof s->title, "%s: measured", j->labels[k]);
        s->n = m2, s->x = w + 2 * cap, s->y = w + 3 * cap;
    }
    /* the spectra of one run share their frequencies (same record, start and band) */
    const char *yn[2] = {"S_roll (deg^2 s/rad)", "S_eta measured (m^2 s/rad)"};
    gf_plot_figure measured = *f;
    /* the target after the measured curves, in the run's colour, dashed */
    int ntarget = 0;
    for (int k = 0; k < j->n && rc == GF_OK && j->targets; k++) {
        const gf_fig_target *tg = &j->targets[k];
        if (tg->n < 2 || f->panel[1].nseries >= GF_PLOT_SERIES_MAX)
            continue;
        gf_plot_series *s = &f->panel[1].series[f->panel[1].nseries++];
        snprintf(s->title, sizeof s->title, "%s: %s", j->labels[k], tg->label);
        s->n = tg->n, s->x = tg->omega, s->y = tg->S, s->dashed = 1, s->color = k + 1;
        ntarget++;
    }
    if (rc == GF_OK)
        rc = finish(f, j->dir, "spectrum", j->format, j->out, err);
    if (rc == GF_OK)
        rc = panels_table(&measured, j->n, j->labels, "omega (rad/s)", yn, j->dir, "spectrum", j->out, err);
    if (rc == GF_OK && ntarget) {
        table t;
        rc = table_init(&t, 2, err);
        if (rc == GF_OK) {
            snprintf(t.name[0], sizeof t.name[0], "omega (rad/s)");
            snprintf(t.name[1], sizeof t.name[1], "S_eta target (m^2 s/rad)");
        }
        for (int k = 0; k < j->n && rc == GF_OK; k++)
            for (int q = 0; q < j->targets[k].n && rc == GF_OK; q++) {
                double *row = table_row(&t, j->labels[k], err);
                if (row == NULL)
                    rc = err->code;
                else
                    row[0] = j->targets[k].omega[q], row[1] = j->targets[k].S[q];
            }
        if (rc == GF_OK)
            rc = table_write(&t, j->dir, "spectrum_target", j->n > 1, j->out, err);
        table_free(&t);
    }
    return rc;
}

int gf_fig_runs(const gf_run_data *runs, const char *const *labels, int n, const char *dir, int what,
                const char *format, double t0, gf_fig_written *out, gf_error *err)
{
    return gf_fig_runs_target(runs, labels, NULL, n, dir, what, format, t0, out, err);
}

int gf_fig_runs_target(const gf_run_data *runs, const char *const *labels, const gf_fig_target *targets, int n,
                       const char *dir, int what, const char *format, double t0, gf_fig_written *out,
                       gf_error *err)
{
    if (n < 1 || n > GF_PLOT_SERIES_MAX)
        return GF_ERROR(err, GF_EINVAL, "plot: %d runs (1..%d)", n, GF_PLOT_SERIES_MAX);
    gf_plot_figure *f = calloc(1, sizeof *f);
    double **scratch = calloc((size_t)n * 4, sizeof *scratch); /* roll deg, angle deg, torque kN m, spectra */
    if (f == NULL || scratch == NULL) {
        free(f);
        free(scratch);
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    }
    int rc = run_scratch(runs, n, scratch, err);
    char label[GF_PLOT_SERIES_MAX][128];
    for (int k = 0; k < n; k++) {
        if (isfinite(runs[k].roll_mean_amplitude_deg))
            snprintf(label[k], sizeof label[k], "%s: mean amplitude %.2f°", labels[k], runs[k].roll_mean_amplitude_deg);
        else
            snprintf(label[k], sizeof label[k], "%s", labels[k]);
    }
    const fig_job j = {runs, labels, n, scratch, targets, dir, format, out};
    if (rc == GF_OK && (what & GF_FIG_ROLL))
        rc = fig_roll(&j, f, label, err);
    if (rc == GF_OK && (what & GF_FIG_PRECESSION))
        rc = fig_precession(&j, f, err);
    if (rc == GF_OK && (what & GF_FIG_WAVES))
        rc = fig_waves(&j, f, err);
    if (rc == GF_OK && (what & GF_FIG_SPECTRUM))
        rc = fig_spectrum(&j, f, t0, err);
    for (int k = 0; k < 4 * n; k++)
        free(scratch[k]);
    free(scratch);
    free(f);
    return rc;
}

static const char *mode_name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

/* Units of a 6 x 6 coefficient (i, j) by how many of the two modes are rotations. */
static const char *am_unit[3] = {"kg", "kg m", "kg m²"};
static const char *b_unit[3] = {"N s/m", "N s", "N m s"};
static const char *k_unit[3] = {"N/m", "N", "N m"};
static const char *am_unit_csv[3] = {"kg", "kg m", "kg m^2"};
static const char *b_unit_csv[3] = {"N s/m", "N s", "N m s"};
static const char *k_unit_csv[3] = {"N/m", "N", "N m"};
static int nrot(int i, int j) { return (i >= 3) + (j >= 3); }

/* The length that makes rotations comparable with translations: V^(1/3) (1 m without a volume). */
static double body_length(const gf_hydro *h)
{
    return h->volume > 0 ? cbrt(h->volume) : 1.0;
}

/* |c| of coefficient (i, j) of kind at frequency f and heading b. */
static double coef_abs(const gf_hydro *h, int kind, int i, int j, int f, int b)
{
    switch (kind) {
    case GF_FIG_KIND_ADDED_MASS: return fabs(h->added_mass[gf_hydro_ij(f, i, j)]);
    case GF_FIG_KIND_DAMPING: return fabs(h->damping[gf_hydro_ij(f, i, j)]);
    case GF_FIG_KIND_EXCITATION: return cabs(h->excitation[gf_hydro_fhm(h, f, b, i)]);
    default: return h->rao ? cabs(h->rao[gf_hydro_fhm(h, f, b, i)]) : 0;
    }
}

/* max over frequencies and headings of |c_ij| L^e, the exponent e bringing every entry to
 * the unit of the translational ones: L^-(rotations) for the matrices and the excitation
 * (moments are forces times a length), L^+1 for a rotation's RAO (rad/m times a length). */
static double scaled_max(const gf_hydro *h, int kind, int i, int j, double L, double *raw)
{
    int vec = kind >= GF_FIG_KIND_EXCITATION;
    int nb = vec ? h->nheading : 1;
    double m = 0;
    for (int f = 0; f < h->nfreq; f++)
        for (int b = 0; b < nb; b++)
            m = fmax(m, coef_abs(h, kind, i, j, f, b));
    if (raw)
        *raw = m;
    int e = kind == GF_FIG_KIND_RAO ? (i >= 3) : -(vec ? (i >= 3) : nrot(i, j));
    return m * pow(L, e);
}

int gf_fig_negligible(const gf_hydro *h, int kind, int i, int j, double *maxabs)
{
    if (maxabs)
        *maxabs = NAN;
    if (kind == GF_FIG_KIND_RAO && h->rao == NULL)
        return 0;
    if ((kind == GF_FIG_KIND_EXCITATION || kind == GF_FIG_KIND_RAO) && h->nheading < 1)
        return 0;
    double L = body_length(h), big = 0;
    int vec = kind >= GF_FIG_KIND_EXCITATION;
    for (int a = 0; a < 6; a++)
        for (int c = 0; c < (vec ? 1 : 6); c++)
            big = fmax(big, scaled_max(h, kind, a, c, L, NULL));
    double mine = scaled_max(h, kind, i, j, L, maxabs);
    return big > 0 && !(mine > GF_FIG_NEGLIGIBLE * big);
}

/* The same rule on an impulse response K[6][6][nt]. */
static int irf_negligible(const gf_hydro_irf *r, double L, int i, int j, double *maxabs)
{
    double big = 0, mine = 0;
    for (int q = 0; q < 36; q++) {
        double m = 0;
        for (int t = 0; t < r->nt; t++)
            m = fmax(m, fabs(r->K[(long)q * r->nt + t]));
        if (q == i * 6 + j) {
            mine = m * pow(L, -nrot(i, j));
            *maxabs = m;
        }
        big = fmax(big, m * pow(L, -nrot(q / 6, q % 6)));
    }
    return big > 0 && !(mine > GF_FIG_NEGLIGIBLE * big);
}

/* The pairs of the coupling figures: sway-roll-yaw and surge-heave-pitch (0-based modes). */
static const int coupling_pair[6][2] = {{1, 3}, {1, 5}, {3, 5}, {0, 2}, {0, 4}, {2, 4}};

/* Everything the hydro figures draw from. */
typedef struct hydro_job {
    const gf_hydro *const *h;
    const gf_hydro_irf *const *irf;
    const char *const *labels;
    int n;
    const char *dir, *format;
    gf_fig_written *out;
    const double *zero;      /* zeros, as long as the longest abscissa */
    double *lim;             /* [n][36][4] A(inf) line {x0, x1, y, y} and [n][36][2] A(0) mark {0, y} */
} hydro_job;

enum { MAT_A = 0, MAT_B = 1, MAT_K = 2 };

/* Abscissa, values (coefficient q = 6 i + j at stride) of matrix kind m of table k. */
static int mat_source(const hydro_job *j, int m, int k, const double **x, long *nx, const double **base,
                      long *qstride, long *sstride)
{
    const gf_hydro *h = j->h[k];
    if (m == MAT_K) {
        const gf_hydro_irf *r = j->irf ? j->irf[k] : NULL;
        if (r == NULL || r->nt < 1)
            return 0;
        *x = r->t, *nx = r->nt, *base = r->K, *qstride = r->nt, *sstride = 1;
        return 1;
    }
    *x = h->omega, *nx = h->nfreq, *base = m == MAT_A ? h->added_mass : h->damping, *qstride = 1, *sstride = 36;
    return 1;
}

static int mat_negligible(const hydro_job *j, int m, int k, int i, int jj, double *maxabs)
{
    if (m == MAT_K)
        return irf_negligible(j->irf[k], body_length(j->h[k]), i, jj, maxabs);
    return gf_fig_negligible(j->h[k], m == MAT_A ? GF_FIG_KIND_ADDED_MASS : GF_FIG_KIND_DAMPING, i, jj, maxabs);
}

/* Panel note when every series of the panel is negligible. */
static void negligible_note(gf_plot_panel *p, const char *what, double maxabs, const char *unit)
{
    snprintf(p->note, sizeof p->note, "negligible, drawn as 0: max |%s| = %.2g %s\n(< %g of the largest of its kind)",
             what, maxabs, unit, GF_FIG_NEGLIGIBLE);
    p->yfixed = 1, p->ymin = -1, p->ymax = 1;
}

/* A 2 x 3 figure of a matrix kind: the diagonal (coupling 0) or the coupling pairs (1), with
 * A(inf) and A(0) on the added mass; and its CSV table. */
static int fig_matrix(const hydro_job *j, gf_plot_figure *f, int m, int coupling, const char *name, gf_error *err)
{
    const char sym = m == MAT_A ? 'A' : m == MAT_B ? 'B' : 'K';
    const char **unit = m == MAT_A ? am_unit : m == MAT_B ? b_unit : k_unit;
    const char **unit_csv = m == MAT_A ? am_unit_csv : m == MAT_B ? b_unit_csv : k_unit_csv;
    memset(f, 0, sizeof *f);
    f->npanel = 6, f->rows = 2, f->cols = 3, f->width = 1500, f->height = 940;
    const char *what = m == MAT_A ? "Added mass" : m == MAT_B ? "Radiation damping" : "Radiation impulse response";
    snprintf(f->title, sizeof f->title, "%s %s", what,
             coupling ? (m == MAT_K ? "K_{ij}(t), K_{ji}(t) dashed: couplings" : "couplings, A_{ij} solid, A_{ji} dashed")
                      : (m == MAT_A ? "A_{ii}(ω), A_{ii}(∞) dashed, A_{ii}(0) ◆ at ω = 0"
                                    : m == MAT_B ? "B_{ii}(ω)" : "K_{ii}(t)"));
    if (coupling && m == MAT_B)
        snprintf(f->title, sizeof f->title, "Radiation damping couplings, B_{ij} solid, B_{ji} dashed");
    int any = 0;
    for (int p = 0; p < 6; p++) {
        gf_plot_panel *pn = &f->panel[p];
        int i = coupling ? coupling_pair[p][0] : p, jj = coupling ? coupling_pair[p][1] : p;
        const char *u = unit[nrot(i, jj)];
        if (coupling)
            snprintf(pn->title, sizeof pn->title, "%c_{%d%d}, %c_{%d%d}: %s–%s", sym, i + 1, jj + 1, sym, jj + 1, i + 1,
                     mode_name[i], mode_name[jj]);
        else
            snprintf(pn->title, sizeof pn->title, "%c_{%d%d}: %s", sym, i + 1, i + 1, mode_name[i]);
        snprintf(pn->xlabel, sizeof pn->xlabel, m == MAT_K ? "time t (s)" : "frequency ω (rad/s)");
        snprintf(pn->ylabel, sizeof pn->ylabel, "%c_{%d%d} (%s)", sym, i + 1, jj + 1, u);
        pn->xzero = m == MAT_A && !coupling;
        int all_negl = 1, nser = 0;
        double negl_max = 0;
        for (int k = 0; k < j->n; k++) {
            const double *x, *base;
            long nx, qs, ss;
            if (!mat_source(j, m, k, &x, &nx, &base, &qs, &ss))
                continue;
            for (int sw = 0; sw < (coupling ? 2 : 1); sw++) {
                int a = sw ? jj : i, b = sw ? i : jj;
                if (pn->nseries >= GF_PLOT_SERIES_MAX)
                    break;
                double mx = 0;
                int negl = mat_negligible(j, m, k, a, b, &mx);
                all_negl &= negl;
                negl_max = fmax(negl_max, mx);
                gf_plot_series *s = &pn->series[pn->nseries++];
                nser++;
                char tag[32];
                snprintf(tag, sizeof tag, "%c%d%d", sym, a + 1, b + 1);
                snprintf(s->title, sizeof s->title, "%s%s%s%s", j->n > 1 ? j->labels[k] : "", j->n > 1 ? " " : "",
                         coupling || j->n == 1 ? tag : "", negl ? " (negligible, drawn as 0)" : "");
                s->n = nx, s->x = x, s->points = m != MAT_K && nx < 60;
                s->y = negl ? j->zero : base + (long)(a * 6 + b) * qs;
                s->ystride = negl ? 1 : ss;
                s->dashed = sw;
                s->color = j->n > 1 ? k + 1 : sw + 1;
                const gf_hydro *h = j->h[k];
                if (m == MAT_A && h->has_limits && !coupling && pn->nseries + 2 <= GF_PLOT_SERIES_MAX) {
                    double *li = j->lim + ((long)k * 36 + a * 6 + b) * 6;
                    li[0] = 0, li[1] = x[nx - 1];
                    li[2] = li[3] = negl ? 0 : h->added_mass_inf[a * 6 + b];
                    li[4] = 0, li[5] = negl ? 0 : h->added_mass_zero[a * 6 + b];
                    gf_plot_series *si = &pn->series[pn->nseries++];
                    snprintf(si->title, sizeof si->title, "%s%sA(∞)", j->n > 1 ? j->labels[k] : "", j->n > 1 ? " " : "");
                    si->n = 2, si->x = li, si->y = li + 2, si->dashed = 1, si->color = s->color;
                    gf_plot_series *s0 = &pn->series[pn->nseries++];
                    snprintf(s0->title, sizeof s0->title, "%s%sA(0)", j->n > 1 ? j->labels[k] : "", j->n > 1 ? " " : "");
                    s0->n = 1, s0->x = li + 4, s0->y = li + 5, s0->marks = 1, s0->color = s->color;
                }
            }
        }
        any |= nser > 0;
        if (nser && all_negl) {
            char w[16];
            snprintf(w, sizeof w, "%c%d%d", sym, i + 1, jj + 1);
            negligible_note(pn, w, negl_max, u);
        }
    }
    if (!any)
        return GF_OK;
    int rc = finish(f, j->dir, name, j->format, j->out, err);
    /* the table: x, then each panel's coefficient(s); rows w = 0 and w = inf hold A(0), A(inf) */
    table t;
    int ncoef = coupling ? 12 : 6;
    if (rc == GF_OK)
        rc = table_init(&t, 1 + ncoef, err);
    if (rc)
        return rc;
    snprintf(t.name[0], sizeof t.name[0], m == MAT_K ? "t (s)" : "omega (rad/s)");
    int qa[12], qb[12];
    for (int c = 0; c < ncoef; c++) {
        int p = coupling ? c / 2 : c, sw = coupling ? c % 2 : 0;
        int i = coupling ? coupling_pair[p][sw] : p, jj = coupling ? coupling_pair[p][1 - sw] : p;
        qa[c] = i, qb[c] = jj;
        snprintf(t.name[1 + c], sizeof t.name[0], "%c%d%d (%s)", sym, i + 1, jj + 1, unit_csv[nrot(i, jj)]);
    }
    for (int k = 0; k < j->n && rc == GF_OK; k++) {
        const double *x, *base;
        long nx, qs, ss;
        if (!mat_source(j, m, k, &x, &nx, &base, &qs, &ss))
            continue;
        const gf_hydro *h = j->h[k];
        int limits = m == MAT_A && h->has_limits;
        for (long r = -limits; r < nx + limits && rc == GF_OK; r++) {
            double *row = table_row(&t, j->labels[k], err);
            if (row == NULL) {
                rc = err->code;
                break;
            }
            row[0] = r < 0 ? 0 : r >= nx ? INFINITY : x[r];
            for (int c = 0; c < ncoef; c++) {
                int q = qa[c] * 6 + qb[c];
                row[1 + c] = r < 0 ? h->added_mass_zero[q] : r >= nx ? h->added_mass_inf[q] : base[q * qs + r * ss];
            }
        }
    }
    if (rc == GF_OK)
        rc = table_write(&t, j->dir, name, j->n > 1, j->out, err);
    table_free(&t);
    return rc;
}

/* Per-mode vector figures against w: |X| per heading (what 0), RAO amplitude (1), RAO phase (2). */
static int fig_vector(const hydro_job *j, gf_plot_figure *f, int what, const char *name, gf_error *err)
{
    static const char *x_unit[2] = {"N/m", "N m/m"}, *rao_unit[2] = {"m/m", "deg/m"};
    int kind = what == 0 ? GF_FIG_KIND_EXCITATION : GF_FIG_KIND_RAO;
    /* values [k][b][6][nf] */
    long total = 0;
    for (int k = 0; k < j->n; k++)
        total += 6L * j->h[k]->nheading * j->h[k]->nfreq;
    double *v = malloc(sizeof(double) * (size_t)(total ? total : 1));
    long *off = malloc(sizeof(long) * (size_t)j->n);
    if (!v || !off) {
        free(v), free(off);
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    }
    int any = 0;
    long o = 0;
    for (int k = 0; k < j->n; k++) {
        const gf_hydro *h = j->h[k];
        int nf = h->nfreq, nh = h->nheading;
        off[k] = o;
        any |= nh > 0 && (what == 0 || h->rao != NULL);
        for (int b = 0; b < nh; b++)
            for (int i = 0; i < 6; i++) {
                double *y = v + o + ((long)b * 6 + i) * nf, prev = 0;
                for (int q = 0; q < nf; q++) {
                    double complex c = what == 0 ? h->excitation[gf_hydro_fhm(h, q, b, i)]
                                       : h->rao ? h->rao[gf_hydro_fhm(h, q, b, i)] : NAN;
                    if (what < 2) {
                        y[q] = cabs(c) * (what == 1 && i >= 3 ? RAD2DEG : 1);
                    } else {
                        /* phase (deg), unwrapped along w: the nearest branch to the previous one */
                        double ph = carg(c) * RAD2DEG;
                        if (q > 0)
                            ph -= 360.0 * round((ph - prev) / 360.0);
                        y[q] = prev = ph;
                    }
                }
            }
        o += 6L * nh * nf;
    }
    int rc = GF_OK;
    memset(f, 0, sizeof *f);
    f->npanel = 6, f->rows = 2, f->cols = 3, f->width = 1500, f->height = 940;
    snprintf(f->title, sizeof f->title, "%s", what == 0 ? "Excitation |X_i(ω)| per wave heading β"
                                              : what == 1 ? "Response amplitude operator |RAO_i(ω)| per wave heading β"
                                                          : "RAO phase ∠RAO_i(ω) per wave heading β (against the crest at the origin)");
    for (int i = 0; i < 6 && any; i++) {
        gf_plot_panel *p = &f->panel[i];
        snprintf(p->title, sizeof p->title, "%d %s", i + 1, mode_name[i]);
        snprintf(p->xlabel, sizeof p->xlabel, "frequency ω (rad/s)");
        if (what == 0)
            snprintf(p->ylabel, sizeof p->ylabel, "|X_%d| (%s)", i + 1, x_unit[i >= 3]);
        else if (what == 1)
            snprintf(p->ylabel, sizeof p->ylabel, "|RAO_%d| (%s)", i + 1, rao_unit[i >= 3]);
        else
            snprintf(p->ylabel, sizeof p->ylabel, "phase of RAO_%d (deg)", i + 1);
        int all_negl = 1, nser = 0;
        double negl_max = 0;
        for (int k = 0; k < j->n; k++) {
            const gf_hydro *h = j->h[k];
            if (what > 0 && h->rao == NULL)
                continue;
            double mx = 0;
            int negl = gf_fig_negligible(h, kind, i, 0, &mx);
            all_negl &= negl;
            negl_max = fmax(negl_max, mx);
            int nb = j->n == 1 ? h->nheading : (h->nheading > 0 ? 1 : 0);
            for (int b = 0; b < nb && p->nseries < GF_PLOT_SERIES_MAX; b++) {
                gf_plot_series *s = &p->series[p->nseries++];
                nser++;
                snprintf(s->title, sizeof s->title, "%s%sβ = %g°%s", j->n > 1 ? j->labels[k] : "", j->n > 1 ? ", " : "",
                         h->heading[b], negl ? " (negligible, drawn as 0)" : "");
                s->n = h->nfreq, s->x = h->omega, s->points = h->nfreq < 60;
                s->y = negl ? j->zero : v + off[k] + ((long)b * 6 + i) * h->nfreq;
            }
        }
        if (nser && all_negl) {
            char w[24];
            snprintf(w, sizeof w, what == 0 ? "X%d" : "RAO%d", i + 1);
            negligible_note(p, w, negl_max * (what == 1 && i >= 3 ? RAD2DEG : 1),
                            what == 0 ? x_unit[i >= 3] : what == 1 ? rao_unit[i >= 3] : "");
            if (what == 2)
                snprintf(p->note, sizeof p->note, "negligible, no phase: max |RAO%d| = %.2g\n(< %g of the largest RAO)", i + 1,
                         negl_max, GF_FIG_NEGLIGIBLE);
        }
    }
    if (any)
        rc = finish(f, j->dir, name, j->format, j->out, err);
    /* the table: omega, then per heading and mode (all headings of every table) */
    int nhmax = 0;
    for (int k = 0; k < j->n; k++)
        if ((what == 0 || j->h[k]->rao) && j->h[k]->nheading > nhmax)
            nhmax = j->h[k]->nheading;
    table t;
    if (any && rc == GF_OK && (rc = table_init(&t, 1 + 6 * nhmax, err)) == GF_OK) {
        snprintf(t.name[0], sizeof t.name[0], "omega (rad/s)");
        const gf_hydro *h0 = j->h[0];
        for (int b = 0; b < nhmax; b++)
            for (int i = 0; i < 6; i++) {
                char hd[32];
                if (j->n == 1)
                    snprintf(hd, sizeof hd, "beta=%g", h0->heading[b]);
                else
                    snprintf(hd, sizeof hd, "heading %d", b + 1);
                const char *u = what == 0 ? x_unit[i >= 3] : what == 1 ? rao_unit[i >= 3] : "deg";
                if (what == 2)
                    snprintf(t.name[1 + b * 6 + i], sizeof t.name[0], "phase RAO%d %s (%s)", i + 1, hd, u);
                else
                    snprintf(t.name[1 + b * 6 + i], sizeof t.name[0], "|%s%d| %s (%s)", what == 0 ? "X" : "RAO", i + 1,
                             hd, u);
            }
        for (int k = 0; k < j->n && rc == GF_OK; k++) {
            const gf_hydro *h = j->h[k];
            if (what > 0 && h->rao == NULL)
                continue;
            for (int q = 0; q < h->nfreq && rc == GF_OK; q++) {
                double *row = table_row(&t, j->labels[k], err);
                if (row == NULL) {
                    rc = err->code;
                    break;
                }
                row[0] = h->omega[q];
                for (int b = 0; b < h->nheading; b++)
                    for (int i = 0; i < 6; i++)
                        row[1 + b * 6 + i] = v[off[k] + ((long)b * 6 + i) * h->nfreq + q];
            }
        }
        if (rc == GF_OK)
            rc = table_write(&t, j->dir, name, j->n > 1, j->out, err);
        table_free(&t);
    }
    free(v), free(off);
    return rc;
}

int gf_fig_hydro(const gf_hydro *const *h, const char *const *labels, int n, const char *dir, const char *format,
                 gf_fig_written *out, gf_error *err)
{
    return gf_fig_hydro_irf(h, NULL, labels, n, dir, format, out, err);
}

int gf_fig_hydro_irf(const gf_hydro *const *h, const gf_hydro_irf *const *irf, const char *const *labels, int n,
                     const char *dir, const char *format, gf_fig_written *out, gf_error *err)
{
    if (n < 1 || n > GF_PLOT_SERIES_MAX)
        return GF_ERROR(err, GF_EINVAL, "plot: %d hydro tables (1..%d)", n, GF_PLOT_SERIES_MAX);
    long nmax = 1;
    int have_irf = 0;
    for (int k = 0; k < n; k++) {
        nmax = h[k]->nfreq > nmax ? h[k]->nfreq : nmax;
        if (irf && irf[k] && irf[k]->nt > 0) {
            have_irf = 1;
            nmax = irf[k]->nt > nmax ? irf[k]->nt : nmax;
        }
    }
    gf_plot_figure *f = calloc(1, sizeof *f);
    double *zero = calloc((size_t)nmax, sizeof(double));
    double *lim = calloc((size_t)n * 36 * 6, sizeof(double));
    if (f == NULL || zero == NULL || lim == NULL) {
        free(f), free(zero), free(lim);
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    }
    hydro_job j = {h, irf, labels, n, dir, format, out, zero, lim};
    int rc = fig_matrix(&j, f, MAT_A, 0, "hydro_added_mass", err);
    if (rc == GF_OK)
        rc = fig_matrix(&j, f, MAT_B, 0, "hydro_damping", err);
    if (rc == GF_OK)
        rc = fig_matrix(&j, f, MAT_A, 1, "hydro_coupling_added_mass", err);
    if (rc == GF_OK)
        rc = fig_matrix(&j, f, MAT_B, 1, "hydro_coupling_damping", err);
    if (rc == GF_OK)
        rc = fig_vector(&j, f, 0, "hydro_excitation", err);
    if (rc == GF_OK)
        rc = fig_vector(&j, f, 1, "hydro_rao_amplitude", err);
    if (rc == GF_OK)
        rc = fig_vector(&j, f, 2, "hydro_rao_phase", err);
    if (rc == GF_OK && have_irf)
        rc = fig_matrix(&j, f, MAT_K, 0, "hydro_irf", err);
    if (rc == GF_OK && have_irf)
        rc = fig_matrix(&j, f, MAT_K, 1, "hydro_irf_coupling", err);
    free(f), free(zero), free(lim);
    return rc;
}

/* "m^3" -> "m³" for the axis labels. */
static void unit_text(const char *u, char *out, size_t n)
{
    size_t w = 0;
    for (const char *c = u; *c && w + 4 < n; c++) {
        if (c[0] == '^' && (c[1] == '2' || c[1] == '3')) {
            const char *sup = c[1] == '2' ? "²" : "³";
            memcpy(out + w, sup, strlen(sup));
            w += strlen(sup);
            c++;
        } else {
            out[w++] = *c;
        }
    }
    out[w] = '\0';
}

int gf_fig_convergence_csv(const gf_fig_converged *q, int nq, const double *h, int n, const char *path,
                           gf_error *err)
{
    int ncol = 1 + n + 6;
    table t;
    int rc = table_init(&t, ncol, err);
    char (*label)[120] = calloc((size_t)(nq > 0 ? nq : 1), sizeof *label);
    if (rc == GF_OK && label == NULL)
        rc = GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    if (rc) {
        table_free(&t);
        return rc;
    }
    snprintf(t.name[0], sizeof t.name[0], "omega (rad/s)");
    for (int k = 0; k < n; k++)
        snprintf(t.name[1 + k], sizeof t.name[0], "h=%.6g m", h[k]);
    const char *tail[6] = {"order", "extrapolated", "gci_fine", "rel_change_finest",
                           "status (0 monotone 1 converged 2 oscillatory 3 divergent 4 none)", "negligible"};
    for (int c = 0; c < 6; c++)
        snprintf(t.name[1 + n + c], sizeof t.name[0], "%s", tail[c]);
    for (int i = 0; i < nq && rc == GF_OK; i++) {
        snprintf(label[i], sizeof label[i], "%s%s%s%s", q[i].name, q[i].unit[0] ? " (" : "", q[i].unit,
                 q[i].unit[0] ? ")" : "");
        double *row = table_row(&t, label[i], err);
        if (row == NULL) {
            rc = err->code;
            break;
        }
        row[0] = q[i].omega;
        for (int k = 0; k < n; k++)
            row[1 + k] = q[i].value[k];
        row[1 + n] = q[i].rich.order, row[2 + n] = q[i].rich.extrapolated, row[3 + n] = q[i].rich.gci_fine;
        row[4 + n] = q[i].rich.rel_change, row[5 + n] = q[i].rich.status, row[6 + n] = q[i].negligible;
    }
    if (rc == GF_OK) {
        const char **names = malloc(sizeof *names * (size_t)ncol);
        const double **col = malloc(sizeof *col * (size_t)ncol);
        long *stride = malloc(sizeof *stride * (size_t)ncol);
        if (!names || !col || !stride) {
            rc = GF_ERROR(err, GF_ENOMEM, "plot: no memory");
        } else {
            for (int c = 0; c < ncol; c++)
                names[c] = t.name[c], col[c] = t.v + c, stride[c] = ncol;
            rc = gf_plot_write_csv(path, ncol, names, t.nrow, col, stride, "quantity", t.src, err);
        }
        free(names), free(col), free(stride);
    }
    free(label);
    table_free(&t);
    return rc;
}

enum { FIT_N = 60 };

/* A quantity's name for the figure (gnuplot enhanced text): the hydrostatic names as a naval
 * architect writes them, otherwise underscores as spaces (an underscore would subscript). */
static void pretty_name(const char *name, char *out, size_t n)
{
    static const char *const map[][2] = {{"volume", "displaced volume ∇"}, {"waterplane_area", "waterplane area A_{wp}"},
                                         {"kb", "KB"}, {"bm_t", "BM_T"}, {"gm_t", "GM_T"}};
    for (size_t k = 0; k < sizeof map / sizeof map[0]; k++)
        if (strcmp(name, map[k][0]) == 0) {
            snprintf(out, n, "%s", map[k][1]);
            return;
        }
    snprintf(out, n, "%s", name);
    for (char *c = out; *c; c++)
        if (*c == '_')
            *c = ' ';
}

int gf_fig_convergence(const gf_fig_converged *q, int nq, const double *h, int n, int cols, const char *title,
                       const char *dir, const char *name, const char *format, gf_fig_written *out, gf_error *err)
{
    if (nq < 1 || nq > GF_PLOT_PANEL_MAX || n < 2)
        return GF_ERROR(err, GF_EINVAL, "convergence figure: %d quantities (1..%d) on %d sizes (>= 2)", nq,
                        GF_PLOT_PANEL_MAX, n);
    gf_plot_figure *f = calloc(1, sizeof *f);
    /* per panel: limit line x[2] y[2], fit x[FIT_N] y[FIT_N], band x[2] lo[2] hi[2], zeros[n] */
    long per = 4 + 2 * FIT_N + 6 + n;
    double *buf = calloc((size_t)(per * nq), sizeof(double));
    if (f == NULL || buf == NULL) {
        free(f), free(buf);
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    }
    if (cols < 1)
        cols = 1;
    f->npanel = nq, f->cols = cols < nq ? cols : nq, f->rows = (nq + f->cols - 1) / f->cols;
    f->width = f->cols > 1 ? 500 * f->cols : 900, f->height = 470 * f->rows + 40;
    snprintf(f->title, sizeof f->title, "%s", title ? title : "");
    double hmax = h[0];
    for (int p = 0; p < nq; p++) {
        const gf_fig_converged *c = &q[p];
        gf_plot_panel *pn = &f->panel[p];
        double *b = buf + per * p;
        double *lx = b, *ly = b + 2, *fx = b + 4, *fy = fx + FIT_N, *bx = fy + FIT_N, *blo = bx + 2, *bhi = blo + 2,
               *zero = bhi + 2;
        char u[48], nm[64];
        unit_text(c->unit, u, sizeof u);
        pretty_name(c->name, nm, sizeof nm);
        if (isfinite(c->omega))
            snprintf(pn->title, sizeof pn->title, "%s at ω = %.4g rad/s", nm, c->omega);
        else
            snprintf(pn->title, sizeof pn->title, "%s", nm);
        snprintf(pn->xlabel, sizeof pn->xlabel, "effective panel size h (m)");
        snprintf(pn->ylabel, sizeof pn->ylabel, "%s%s%s%s", nm, u[0] ? " (" : "", u, u[0] ? ")" : " (-)");
        pn->xzero = 1;
        const gf_richardson *r = &c->rich;
        double ff = c->value[n - 1];
        if (r->status == GF_RICHARDSON_MONOTONE && !c->negligible) {
            /* GCI band of the finest value, shaded over the whole axis */
            bx[0] = 0, bx[1] = hmax * 1.05;
            blo[0] = blo[1] = ff - r->gci_fine * fabs(ff);
            bhi[0] = bhi[1] = ff + r->gci_fine * fabs(ff);
            gf_plot_series *s = &pn->series[pn->nseries++];
            snprintf(s->title, sizeof s->title, "GCI band f_fine ± %.3g %%", 100 * r->gci_fine);
            s->n = 2, s->x = bx, s->y = blo, s->y2 = bhi, s->color = 2;
        }
        gf_plot_series *s = &pn->series[pn->nseries++];
        snprintf(s->title, sizeof s->title, "%s%s", c->name, c->negligible ? " (negligible, drawn as 0)" : "");
        s->n = n, s->x = h, s->y = c->negligible ? zero : c->value, s->points = 1, s->color = 1;
        if (r->status == GF_RICHARDSON_MONOTONE && !c->negligible) {
            lx[0] = 0, lx[1] = hmax * 1.05, ly[0] = ly[1] = r->extrapolated;
            s = &pn->series[pn->nseries++];
            snprintf(s->title, sizeof s->title, "Richardson limit %.6g (order p = %.2f)", r->extrapolated, r->order);
            s->n = 2, s->x = lx, s->y = ly, s->dashed = 1, s->color = 3;
            /* f0 + C h^p through the finest value */
            double C = (ff - r->extrapolated) / pow(h[n - 1], r->order);
            for (int k = 0; k < FIT_N; k++) {
                fx[k] = hmax * 1.05 * k / (FIT_N - 1);
                fy[k] = r->extrapolated + C * pow(fx[k], r->order);
            }
            s = &pn->series[pn->nseries++];
            snprintf(s->title, sizeof s->title, "f_0 + C h^p");
            s->n = FIT_N, s->x = fx, s->y = fy, s->dashed = 1, s->color = 4;
        } else if (c->negligible) {
            negligible_note(pn, c->name, fabs(ff), u);
        } else {
            snprintf(pn->note, sizeof pn->note, "%s: no Richardson limit", n < 3 ? "two sizes"
                     : gf_richardson_status_name(r->status));
        }
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.%s", dir, name, format);
    int rc = gf_plot_write(f, path, format, err);
    if (rc == GF_OK) {
        record(out, path);
        snprintf(path, sizeof path, "%s/%s.csv", dir, name);
        rc = gf_fig_convergence_csv(q, nq, h, n, path, err);
        if (rc == GF_OK)
            record(out, path);
    }
    free(f), free(buf);
    return rc;
}

/* The hull's waterline of frame pts[nvertex][3]: the panel edges whose both ends lie at z = 0
 * at rest, as segments (x0, y0, x1, y1) into seg (room for 4 per panel); their number. */
static long waterline(const gf_run_field *f, const double *pts, double *seg)
{
    double zmax = 0.0;
    for (int v = 0; v < f->nvertex; v++)
        zmax = fmax(zmax, fabs(f->vertex[3 * v + 2]));
    double tol = 1e-9 * fmax(zmax, 1.0);
    long n = 0;
    for (int q = 0; q < f->npanel; q++) {
        const int *pv = f->panel + 4 * q;
        for (int e = 0; e < 4; e++) {
            int a = pv[e], b = pv[(e + 1) % 4];
            if (a == b || fabs(f->vertex[3 * a + 2]) > tol || fabs(f->vertex[3 * b + 2]) > tol)
                continue;
            seg[4 * n] = pts[3 * a], seg[4 * n + 1] = pts[3 * a + 1];
            seg[4 * n + 2] = pts[3 * b], seg[4 * n + 3] = pts[3 * b + 1];
            n++;
        }
    }
    return n;
}

/* One frame k as the map name (.png or .svg) in dir, with the colour limit zlim (<= 0: its own). */
static int field_map(const char *path, const gf_run_field *f, int k, const char *dir, const char *name,
                     const char *format, double zlim, double *elev, double *pts, double *seg, gf_fig_written *out,
                     gf_error *err)
{
    int rc = gf_run_field_frame(path, f, k, elev, f->npanel ? pts : NULL, NULL, err);
    if (rc)
        return rc;
    gf_plot_map m = {.nx = f->nx, .ny = f->ny, .x = f->x, .y = f->y, .z = elev, .zlim = zlim};
    m.nseg = f->npanel ? waterline(f, pts, seg) : 0;
    m.seg = seg;
    snprintf(m.title, sizeof m.title, "free-surface elevation at t = %.2f s%s", f->time[k],
             f->npanel ? ", hull waterline" : "");
    snprintf(m.xlabel, sizeof m.xlabel, "x (m)");
    snprintf(m.ylabel, sizeof m.ylabel, "y (m)");
    snprintf(m.cblabel, sizeof m.cblabel, "elevation (m)");
    char file[4200];
    snprintf(file, sizeof file, "%s/%s.%s", dir, name, format && strcmp(format, "svg") == 0 ? "svg" : "png");
    rc = gf_plot_write_map(&m, file, format, err);
    if (rc == GF_OK)
        record(out, file);
    return rc;
}

int gf_fig_field(const char *path, const char *dir, const char *format, double t, int animate,
                 gf_fig_written *out, gf_error *err)
{
    gf_run_field f;
    int rc = gf_run_field_read(path, &f, err);
    if (rc)
        return rc;
    long ng = (long)f.nx * f.ny;
    double *elev = gf_malloc((size_t)ng, sizeof *elev, err);
    double *pts = gf_malloc((size_t)f.nvertex * 3 + 1, sizeof *pts, err);
    double *seg = gf_malloc((size_t)f.npanel * 16 + 1, sizeof *seg, err);
    double *xs = gf_malloc((size_t)ng, sizeof *xs, err), *ys = gf_malloc((size_t)ng, sizeof *ys, err);
    if (!elev || !pts || !seg || !xs || !ys)
        rc = GF_ENOMEM;
    int k = f.nframe - 1;
    if (rc == GF_OK && !isnan(t))
        for (int q = 0; q < f.nframe; q++)
            if (fabs(f.time[q] - t) < fabs(f.time[k] - t))
                k = q;
    if (rc == GF_OK)
        rc = field_map(path, &f, k, dir, "field", format, 0.0, elev, pts, seg, out, err);
    if (rc == GF_OK) {
        for (long q = 0; q < ng; q++) {
            xs[q] = f.x[q % f.nx];
            ys[q] = f.y[q / f.nx];
        }
        char file[4200];
        snprintf(file, sizeof file, "%s/field.csv", dir);
        const char *names[3] = {"x_m", "y_m", "elevation_m"};
        const double *cols[3] = {xs, ys, elev};
        rc = gf_plot_write_csv(file, 3, names, ng, cols, NULL, NULL, NULL, err);
        if (rc == GF_OK)
            record(out, file);
    }
    if (rc == GF_OK && animate) {
        double zlim = 0.0;
        for (int q = 0; q < f.nframe && rc == GF_OK; q++) {
            rc = gf_run_field_frame(path, &f, q, elev, NULL, NULL, err);
            for (long i = 0; rc == GF_OK && i < ng; i++)
                zlim = fmax(zlim, fabs(elev[i]));
        }
        for (int q = 0; q < f.nframe && rc == GF_OK; q++) {
            char name[32];
            snprintf(name, sizeof name, "field_%04d", q);
            rc = field_map(path, &f, q, dir, name, format, zlim, elev, pts, seg, out, err);
        }
    }
    free(elev);
    free(pts);
    free(seg);
    free(xs);
    free(ys);
    gf_run_field_release(&f);
    return rc;
}

/* ---- maps of a field.h5 ------------------------------------------------------------------------ */

static const char *fieldmap_wave[3] = {"total", "diffraction", "radiation"};

int gf_fig_fieldmap_values(const char *path, const gf_field_file *f, const char *quantity, int wave, int ifreq,
                           int index, double *amp, double *phase, gf_error *err)
{
    if (wave < GF_FIG_WAVE_TOTAL || wave > GF_FIG_WAVE_RADIATION)
        return GF_ERROR(err, GF_EINVAL, "field map: wave %d", wave);
    long n = f->npoint;
    double *re = gf_malloc((size_t)(2 * n), sizeof *re, err);
    if (re == NULL)
        return GF_ENOMEM;
    double *im = re + n;
    const char *src = wave == GF_FIG_WAVE_RADIATION ? "radiation" : "diffraction";
    int rc = gf_field_file_values(path, f, src, quantity, ifreq, index, re, im, err);
    for (long q = 0; rc == GF_OK && q < n; q++)
        amp[q] = re[q], phase[q] = im[q];
    if (rc == GF_OK && wave == GF_FIG_WAVE_TOTAL) { /* v = v_I + v_D */
        rc = gf_field_file_values(path, f, "incident", quantity, ifreq, index, re, im, err);
        for (long q = 0; rc == GF_OK && q < n; q++)
            amp[q] += re[q], phase[q] += im[q];
    }
    for (long q = 0; rc == GF_OK && q < n; q++) {
        double complex v = amp[q] + I * phase[q];
        amp[q] = cabs(v);
        phase[q] = carg(v) * RAD2DEG;
    }
    free(re);
    return rc;
}

void gf_fig_fieldmap_name(const gf_field_file *f, const char *quantity, int wave, int ifreq, int index, char *name,
                          size_t n)
{
    if (wave == GF_FIG_WAVE_RADIATION)
        snprintf(name, n, "field_%s_radiation_%s_w%g", quantity, mode_name[index % 6], f->w[ifreq]);
    else
        snprintf(name, n, "field_%s_%s_w%g_h%g", quantity, fieldmap_wave[wave % 3], f->w[ifreq], f->wave_dir[index]);
}

int gf_fig_fieldmap(const char *path, const gf_field_file *f, const char *quantity, int wave, int ifreq, int index,
                    const char *dir, const char *format, gf_fig_written *out, gf_error *err)
{
    int pressure = strcmp(quantity, "pressure") == 0;
    if (!pressure && strcmp(quantity, "elevation") != 0)
        return GF_ERROR(err, GF_EINVAL, "field map: quantity '%s' (elevation or pressure)", quantity);
    if (f->kind != GF_FIELD_SET_GRID)
        return GF_ERROR(err, GF_EINVAL, "%s: the maps draw a z = 0 grid (this field.h5 holds points of a file)", path);
    long n = f->npoint;
    double *amp = gf_malloc((size_t)(2 * n), sizeof *amp, err);
    if (amp == NULL)
        return GF_ENOMEM;
    int rc = gf_fig_fieldmap_values(path, f, quantity, wave, ifreq, index, amp, amp + n, err);
    /* units: per m of wave amplitude, or per unit velocity amplitude of the mode */
    const char *num = pressure ? "Pa" : "m";
    const char *per = wave != GF_FIG_WAVE_RADIATION ? "m" : index < 3 ? "(m/s)" : "(rad/s)";
    const char *sym = pressure ? "p" : "η";
    char what[160];
    double w = f->w[ifreq];
    if (wave == GF_FIG_WAVE_RADIATION)
        snprintf(what, sizeof what, "radiated %s, %s (mode %d), ω = %g rad/s (T = %.3g s)", quantity,
                 mode_name[index], index + 1, w, 2.0 * M_PI / w);
    else
        snprintf(what, sizeof what, "%s %s, ω = %g rad/s (T = %.3g s), heading %g°",
                 wave == GF_FIG_WAVE_TOTAL ? "incident + diffracted" : "diffracted", quantity, w, 2.0 * M_PI / w,
                 f->wave_dir[index]);
    gf_plot_map m[2];
    memset(m, 0, sizeof m);
    for (int k = 0; k < 2; k++) {
        m[k].nx = f->nx, m[k].ny = f->ny, m[k].x = f->x, m[k].y = f->y, m[k].z = amp + k * n;
        m[k].width = 1000, m[k].height = 520;
        snprintf(m[k].xlabel, sizeof m[k].xlabel, "x (m)");
        snprintf(m[k].ylabel, sizeof m[k].ylabel, "y (m)");
    }
    m[0].palette = GF_PLOT_PALETTE_SEQUENTIAL;
    snprintf(m[0].title, sizeof m[0].title, "amplitude |%s|: %s", sym, what);
    snprintf(m[0].cblabel, sizeof m[0].cblabel, "|%s| (%s/%s)", sym, num, per);
    m[1].palette = GF_PLOT_PALETTE_CYCLIC;
    m[1].zlim = 180.0;
    snprintf(m[1].title, sizeof m[1].title, "phase arg %s (exp(+iωt)): %s", sym, what);
    snprintf(m[1].cblabel, sizeof m[1].cblabel, "arg %s (deg)", sym);
    char name[256], file[4200];
    gf_fig_fieldmap_name(f, quantity, wave, ifreq, index, name, sizeof name);
    snprintf(file, sizeof file, "%s/%s.%s", dir, name, format && strcmp(format, "svg") == 0 ? "svg" : "png");
    if (rc == GF_OK)
        rc = gf_plot_write_maps(m, 2, "", file, format, err);
    if (rc == GF_OK)
        record(out, file);
    free(amp);
    return rc;
}

int gf_fig_field_omega(const gf_field_file *f, double w, int *ifreq, gf_error *err)
{
    double lo = INFINITY, hi = -INFINITY;
    int best = 0;
    for (int k = 0; k < f->nf; k++) {
        lo = fmin(lo, f->w[k]), hi = fmax(hi, f->w[k]);
        if (fabs(f->w[k] - w) < fabs(f->w[best] - w))
            best = k;
    }
    double tol = 1e-9 * fmax(fabs(hi), 1.0);
    if (!(w >= lo - tol && w <= hi + tol))
        return GF_ERROR(err, GF_EINVAL, "--omega %g rad/s is outside the field's frequencies %g .. %g rad/s", w, lo,
                        hi);
    *ifreq = best;
    return GF_OK;
}

int gf_fig_field_heading(const gf_field_file *f, double b, int *ih, gf_error *err)
{
    for (int k = 0; k < f->nh; k++) {
        double d = fmod(fabs(f->wave_dir[k] - b), 360.0);
        if (fmin(d, 360.0 - d) < 1e-6) {
            *ih = k;
            return GF_OK;
        }
    }
    char list[256] = "";
    for (int k = 0; k < f->nh; k++) {
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s%g", k ? ", " : "", f->wave_dir[k]);
    }
    return GF_ERROR(err, GF_EINVAL, "--heading %g deg is not a heading of the field (%s deg)", b, list);
}
