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
        else
            return GF_ERROR(err, GF_EINVAL, "--what '%s': expected roll, precession, waves, spectrum or all", text);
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
    if (rc == GF_OK && out && out->n < GF_FIG_WRITTEN_MAX)
        snprintf(out->path[out->n++], sizeof out->path[0], "%s", path);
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
    const char *dir, *format;
    gf_fig_written *out;
} fig_job;

static int fig_roll(const fig_job *j, gf_plot_figure *f, char label[][128], gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 1, f->rows = 1, f->cols = 1, f->width = 1100, f->height = 420;
    gf_plot_panel *p = &f->panel[0];
    snprintf(p->title, sizeof p->title, "Roll");
    snprintf(p->xlabel, sizeof p->xlabel, "time t (s)");
    snprintf(p->ylabel, sizeof p->ylabel, "roll angle φ (deg)");
    for (int k = 0; k < j->n; k++)
        time_series(&p->series[p->nseries++], &j->runs[k], j->scratch[4 * k], 1, label[k]);
    return finish(f, j->dir, "roll", j->format, j->out, err);
}

static int fig_precession(const fig_job *j, gf_plot_figure *f, gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 2, f->rows = 2, f->cols = 1, f->width = 1100, f->height = 720;
    snprintf(f->panel[0].title, sizeof f->panel[0].title, "Precession (gimbal) angle, first gyro");
    snprintf(f->panel[0].xlabel, sizeof f->panel[0].xlabel, "time t (s)");
    snprintf(f->panel[0].ylabel, sizeof f->panel[0].ylabel, "precession angle β (deg)");
    snprintf(f->panel[1].title, sizeof f->panel[1].title, "Gimbal torque (damper + brake + stops + actuator)");
    snprintf(f->panel[1].xlabel, sizeof f->panel[1].xlabel, "time t (s)");
    snprintf(f->panel[1].ylabel, sizeof f->panel[1].ylabel, "gimbal torque (kN m)");
    for (int k = 0; k < j->n; k++) {
        const gf_run_data *r = &j->runs[k];
        if (r->ngyro == 0 || !gf_run_gyro_active(r))
            continue;
        char l[128];
        snprintf(l, sizeof l, "%s: max %.1f°", j->labels[k], r->precession_max_deg);
        time_series(&f->panel[0].series[f->panel[0].nseries++], r, j->scratch[4 * k + 1], 1, l);
        time_series(&f->panel[1].series[f->panel[1].nseries++], r, j->scratch[4 * k + 2], 1, j->labels[k]);
    }
    return finish(f, j->dir, "precession", j->format, j->out, err);
}

static int fig_waves(const fig_job *j, gf_plot_figure *f, gf_error *err)
{
    memset(f, 0, sizeof *f);
    f->npanel = 1, f->rows = 1, f->cols = 1, f->width = 1100, f->height = 420;
    gf_plot_panel *p = &f->panel[0];
    snprintf(p->title, sizeof p->title, "Wave elevation at the origin");
    snprintf(p->xlabel, sizeof p->xlabel, "time t (s)");
    snprintf(p->ylabel, sizeof p->ylabel, "elevation η (m)");
    for (int k = 0; k < j->n; k++) {
        char l[128];
        snprintf(l, sizeof l, "%s: H_s measured %.2f m", j->labels[k], j->runs[k].wave_hs_measured);
        time_series(&p->series[p->nseries++], &j->runs[k], j->runs[k].eta, 1, l);
    }
    return finish(f, j->dir, "waves", j->format, j->out, err);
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
    f->npanel = 2, f->rows = 2, f->cols = 1, f->width = 1100, f->height = 720;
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
        snprintf(s->title, sizeof s->title, "%s", j->labels[k]);
        s->n = m2, s->x = w + 2 * cap, s->y = w + 3 * cap;
    }
    if (rc == GF_OK)
        rc = finish(f, j->dir, "spectrum", j->format, j->out, err);
    return rc;
}

int gf_fig_runs(const gf_run_data *runs, const char *const *labels, int n, const char *dir, int what,
                const char *format, double t0, gf_fig_written *out, gf_error *err)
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
    const fig_job j = {runs, labels, n, scratch, dir, format, out};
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
static const char *am_unit[6] = {"kg", "kg", "kg", "kg m²", "kg m²", "kg m²"};
static const char *b_unit[6] = {"N s/m", "N s/m", "N s/m", "N m s/rad", "N m s/rad", "N m s/rad"};
static const char *x_unit[6] = {"N/m", "N/m", "N/m", "N m/m", "N m/m", "N m/m"};

int gf_fig_hydro(const gf_hydro *const *h, const char *const *labels, int n, const char *dir, const char *format,
                 gf_fig_written *out, gf_error *err)
{
    if (n < 1 || n > GF_PLOT_SERIES_MAX)
        return GF_ERROR(err, GF_EINVAL, "plot: %d hydro tables (1..%d)", n, GF_PLOT_SERIES_MAX);
    int rc = GF_OK;
    gf_plot_figure *f = calloc(1, sizeof *f);
    /* per table: A[6][nf], B[6][nf], |X|[nh][6][nf] */
    double **buf = calloc((size_t)n, sizeof *buf);
    if (f == NULL || buf == NULL) {
        free(f);
        free(buf);
        return GF_ERROR(err, GF_ENOMEM, "plot: no memory");
    }
    int nh_plot = n == 1 ? (h[0]->nheading < GF_PLOT_SERIES_MAX ? h[0]->nheading : GF_PLOT_SERIES_MAX) : 1;
    for (int k = 0; k < n && rc == GF_OK; k++) {
        int nf = h[k]->nfreq, nh = h[k]->nheading;
        buf[k] = malloc(sizeof(double) * (size_t)nf * (12 + 6 * (size_t)(nh ? nh : 1)));
        if (buf[k] == NULL) {
            rc = GF_ERROR(err, GF_ENOMEM, "plot: no memory");
            break;
        }
        for (int i = 0; i < 6; i++)
            for (int q = 0; q < nf; q++) {
                buf[k][i * nf + q] = h[k]->added_mass[gf_hydro_ij(q, i, i)];
                buf[k][(6 + i) * nf + q] = h[k]->damping[gf_hydro_ij(q, i, i)];
                for (int b = 0; b < nh; b++)
                    buf[k][(12 + b * 6 + i) * nf + q] = cabs(h[k]->excitation[gf_hydro_fhm(h[k], q, b, i)]);
            }
    }
    const char *names[3] = {"hydro_added_mass", "hydro_damping", "hydro_excitation"};
    const char *titles[3] = {"Added mass A_{ii}(ω)", "Radiation damping B_{ii}(ω)", "Excitation |X_i(ω)|"};
    for (int fig = 0; fig < 3 && rc == GF_OK; fig++) {
        memset(f, 0, sizeof *f);
        f->npanel = 6, f->rows = 2, f->cols = 3, f->width = 1500, f->height = 820;
        snprintf(f->title, sizeof f->title, "%s", titles[fig]);
        for (int i = 0; i < 6; i++) {
            gf_plot_panel *p = &f->panel[i];
            snprintf(p->title, sizeof p->title, "%d %s", i + 1, mode_name[i]);
            snprintf(p->xlabel, sizeof p->xlabel, "ω (rad/s)");
            snprintf(p->ylabel, sizeof p->ylabel, "%s (%s)", fig == 0 ? "A" : fig == 1 ? "B" : "|X|",
                     fig == 0 ? am_unit[i] : fig == 1 ? b_unit[i] : x_unit[i]);
            for (int k = 0; k < n; k++) {
                int nf = h[k]->nfreq;
                int nser = fig == 2 ? (n == 1 ? nh_plot : (h[k]->nheading > 0 ? 1 : 0)) : 1;
                for (int b = 0; b < nser && p->nseries < GF_PLOT_SERIES_MAX; b++) {
                    gf_plot_series *s = &p->series[p->nseries++];
                    if (fig == 2)
                        snprintf(s->title, sizeof s->title, "%s%sβ = %g°", n > 1 ? labels[k] : "", n > 1 ? ", " : "",
                                 h[k]->heading[b]);
                    else
                        snprintf(s->title, sizeof s->title, "%s", labels[k]);
                    s->n = nf, s->x = h[k]->omega, s->points = nf < 60;
                    s->y = buf[k] + (size_t)(fig == 0 ? i : fig == 1 ? 6 + i : 12 + b * 6 + i) * nf;
                }
            }
        }
        rc = finish(f, dir, names[fig], format, out, err);
    }
    for (int k = 0; k < n; k++)
        free(buf[k]);
    free(buf);
    free(f);
    return rc;
}
