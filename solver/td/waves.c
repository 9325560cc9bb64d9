#include "solver/td/waves.h"
#include "solver/base/table_search.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- random numbers -------------------------------------------------------------------- */

/* splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
 * OOPSLA 2014): Weyl sequence with the golden-ratio increment, then a 64-bit mix. */
uint64_t gf_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double gf_random_uniform(uint64_t *state)
{
    return (double)(gf_splitmix64(state) >> 11) * 0x1.0p-53;
}

/* ---- spectra --------------------------------------------------------------------------- */

/* Pierson-Moskowitz (ITTC 1978 two-parameter form, DNV-RP-C205 eq. 3.5.5). */
static double pm_density(const gf_spectrum_params *p, double w)
{
    if (!(w > 0.0))
        return 0.0;
    double wp = 2.0 * M_PI / p->tp;
    double r = wp / w, r4 = r * r * r * r;
    return 5.0 / 16.0 * p->hs * p->hs * r4 / w * exp(-1.25 * r4);
}

/* JONSWAP shape without normalisation (DNV-RP-C205 eq. 3.5.6 with A_gamma = 1). */
static double jonswap_shape(double hs, double tp, double gamma, double w)
{
    gf_spectrum_params pm = {hs, tp, 0.0, 1.0};
    double wp = 2.0 * M_PI / tp;
    double sigma = w <= wp ? 0.07 : 0.09;
    double d = (w - wp) / (sigma * wp);
    return pm_density(&pm, w) * pow(gamma, exp(-0.5 * d * d));
}

/* int_0^inf w^n f(w) dw for a spectrum shape peaked at wp by composite Simpson in
 * u = wp / w on (0, u_max] (the w -> infinity tail maps to u -> 0 where the integrand
 * w^(n-5) dw -> u^(3-n) du is smooth for n <= 2) plus w in (0, wp / u_max] where the
 * spectrum is below exp(-1.25 u_max^4) (negligible). */
static double shape_moment(double (*f)(const void *, double), const void *ctx, double wp, int n)
{
    /* Substitute w = wp / u, dw = -wp / u^2 du. */
    const int N = 4000; /* even */
    const double umax = 3.0;
    double h = umax / N, s = 0.0;
    for (int i = 0; i <= N; i++) {
        double u = i * h;
        double val;
        if (u == 0.0) {
            val = 0.0; /* the integrand vanishes at u = 0 for n <= 2 (w^n S ~ w^(n-5)) times wp/u^2 -> u^(3-n) */
        } else {
            double w = wp / u;
            val = pow(w, n) * f(ctx, w) * wp / (u * u);
        }
        double wgt = (i == 0 || i == N) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += wgt * val;
    }
    return s * h / 3.0;
}

typedef struct jonswap_ctx {
    double hs, tp, gamma;
} jonswap_ctx;

static double jonswap_shape_cb(const void *ctx, double w)
{
    const jonswap_ctx *c = ctx;
    return jonswap_shape(c->hs, c->tp, c->gamma, w);
}

/* A_gamma so that m0 = Hs^2 / 16 (the shape scales as Hs^2: normalise on Hs = 1). */
static double jonswap_norm(double tp, double gamma)
{
    jonswap_ctx c = {1.0, tp, gamma};
    return (1.0 / 16.0) / shape_moment(jonswap_shape_cb, &c, 2.0 * M_PI / tp, 0);
}

static double jonswap_density(const gf_spectrum_params *p, double w)
{
    if (!(w > 0.0))
        return 0.0;
    double gamma = p->gamma > 0.0 ? p->gamma : 3.3;
    return jonswap_shape(p->hs, p->tp, gamma, w) * (p->norm > 0.0 ? p->norm : jonswap_norm(p->tp, gamma));
}

void gf_spectrum_prepare(const gf_wave_spectrum *s, gf_spectrum_params *p)
{
    if (s == &gf_spectrum_jonswap)
        p->norm = jonswap_norm(p->tp, p->gamma > 0.0 ? p->gamma : 3.3);
    else
        p->norm = 1.0;
}

const gf_wave_spectrum gf_spectrum_pierson_moskowitz = {
    "pm", "Pierson-Moskowitz, ITTC 1978 (Hs, Tp) form, DNV-RP-C205 eq. 3.5.5", pm_density};
const gf_wave_spectrum gf_spectrum_jonswap = {
    "jonswap", "JONSWAP (Hasselmann et al. 1973), sigma 0.07/0.09, normalised to Hs exactly", jonswap_density};

const gf_wave_spectrum *gf_wave_spectrum_find(const char *name)
{
    if (name == NULL)
        return NULL;
    if (strcmp(name, "pm") == 0)
        return &gf_spectrum_pierson_moskowitz;
    if (strcmp(name, "jonswap") == 0)
        return &gf_spectrum_jonswap;
    return NULL;
}

int gf_period_type_from_name(const char *name)
{
    if (name == NULL)
        return -1;
    if (strcmp(name, "peak") == 0)
        return GF_PERIOD_PEAK;
    if (strcmp(name, "mean") == 0)
        return GF_PERIOD_MEAN;
    if (strcmp(name, "zero") == 0)
        return GF_PERIOD_ZERO;
    return -1;
}

typedef struct spectrum_ctx {
    const gf_wave_spectrum *s;
    const gf_spectrum_params *p;
} spectrum_ctx;

static double spectrum_cb(const void *ctx, double w)
{
    const spectrum_ctx *c = ctx;
    return c->s->density(c->p, w);
}

double gf_spectrum_moment(const gf_wave_spectrum *s, const gf_spectrum_params *p, int n)
{
    spectrum_ctx c = {s, p};
    return shape_moment(spectrum_cb, &c, 2.0 * M_PI / p->tp, n);
}

int gf_spectrum_peak_period(const gf_wave_spectrum *s, double gamma, double period, int period_type,
                            double *tp, gf_error *err)
{
    if (!(period > 0.0))
        return GF_ERROR(err, GF_EINVAL, "wave period must be > 0 s (got %g)", period);
    if (period_type == GF_PERIOD_PEAK) {
        *tp = period;
        return GF_OK;
    }
    /* Periods of either type are proportional to Tp for a fixed shape: compute the ratio at Tp = 1. */
    gf_spectrum_params p = {1.0, 1.0, gamma, 0.0};
    gf_spectrum_prepare(s, &p);
    double m0 = gf_spectrum_moment(s, &p, 0);
    double ratio;
    if (period_type == GF_PERIOD_MEAN)
        ratio = 2.0 * M_PI * m0 / gf_spectrum_moment(s, &p, 1);
    else if (period_type == GF_PERIOD_ZERO)
        ratio = 2.0 * M_PI * sqrt(m0 / gf_spectrum_moment(s, &p, 2));
    else
        return GF_ERROR(err, GF_EINVAL, "unknown period type %d (expected peak, mean or zero)", period_type);
    *tp = period / ratio;
    return GF_OK;
}

/* ---- dispersion ------------------------------------------------------------------------ */

/* ---- synthesis ------------------------------------------------------------------------- */

static gf_waves *waves_alloc(int n, gf_error *err)
{
    gf_waves *w = gf_calloc(1, sizeof *w, err);
    if (w == NULL)
        return NULL;
    w->n = n;
    w->amplitude = gf_calloc((size_t)n, sizeof(double), err);
    w->omega = gf_calloc((size_t)n, sizeof(double), err);
    w->wavenumber = gf_calloc((size_t)n, sizeof(double), err);
    w->phase = gf_calloc((size_t)n, sizeof(double), err);
    if (!w->amplitude || !w->omega || !w->wavenumber || !w->phase)
        gf_waves_free(&w);
    return w;
}

void gf_waves_free(gf_waves **pw)
{
    if (pw == NULL || *pw == NULL)
        return;
    gf_waves *w = *pw;
    free(w->amplitude);
    free(w->omega);
    free(w->wavenumber);
    free(w->phase);
    free(w);
    *pw = NULL;
}

/* Frequency where the cumulative energy of the spectrum reaches fraction q of m0, by
 * bisection on the cumulative integral evaluated with the same substitution as the moments. */
static double energy_quantile(const gf_wave_spectrum *s, const gf_spectrum_params *p, double q)
{
    double wp = 2.0 * M_PI / p->tp;
    /* Tabulate the cumulative energy on a geometric grid from 0.05 wp to 40 wp. */
    const int N = 8000;
    double lo = log(0.05 * wp), hi = log(40.0 * wp), h = (hi - lo) / N;
    double m0 = gf_spectrum_moment(s, p, 0), cum = 0.0;
    double wprev = exp(lo), fprev = s->density(p, wprev) * wprev;
    for (int i = 1; i <= N; i++) {
        double w = exp(lo + i * h);
        double f = s->density(p, w) * w; /* dw = w d(ln w) */
        double add = 0.5 * (f + fprev) * h;
        if (cum + add >= q * m0) {
            double frac = add > 0.0 ? (q * m0 - cum) / add : 0.0;
            return wprev + frac * (w - wprev);
        }
        cum += add;
        wprev = w;
        fprev = f;
    }
    return exp(hi);
}

int gf_waves_synthesise(const gf_wave_params *p, gf_waves **out, gf_error *err)
{
    *out = NULL;
    if (p->spectrum == NULL)
        return GF_ERROR(err, GF_EINVAL, "waves.spectrum not given (expected regular, pm or jonswap)");
    if (!(p->hs >= 0.0) || !isfinite(p->hs))
        return GF_ERROR(err, GF_EINVAL, "waves.hs must be >= 0 m (got %g)", p->hs);
    if (!(p->period > 0.0) || !isfinite(p->period))
        return GF_ERROR(err, GF_EINVAL, "waves.period must be > 0 s (got %g)", p->period);
    if (!(p->g > 0.0))
        return GF_ERROR(err, GF_EINVAL, "gravity must be > 0 (got %g)", p->g);
    if (!(p->depth > 0.0))
        return GF_ERROR(err, GF_EINVAL, "water depth must be > 0 m or infinite (got %g)", p->depth);

    if (strcmp(p->spectrum, "regular") == 0) {
        gf_waves *w = waves_alloc(1, err);
        if (w == NULL)
            return err ? err->code : GF_ENOMEM;
        w->regular = 1;
        w->amplitude[0] = 0.5 * p->hs;
        w->omega[0] = 2.0 * M_PI / p->period;
        w->wavenumber[0] = gf_wavenumber(w->omega[0], p->depth, p->g);
        w->phase[0] = 0.0;
        w->heading = p->heading;
        w->hs_target = p->hs;
        w->tp = p->period;
        w->hs_discrete = p->hs;
        w->domega = 0.0;
        w->repeat_period = INFINITY;
        snprintf(w->spectrum, sizeof w->spectrum, "regular");
        *out = w;
        return GF_OK;
    }

    const gf_wave_spectrum *s = gf_wave_spectrum_find(p->spectrum);
    if (s == NULL)
        return GF_ERROR(err, GF_EINVAL, "waves.spectrum '%s' unknown (expected regular, pm or jonswap)",
                        p->spectrum);
    if (p->ncomponents < 1 || p->ncomponents > 100000)
        return GF_ERROR(err, GF_EINVAL, "waves.components must be in 1..100000 (got %d)", p->ncomponents);
    if (strcmp(s->name, "jonswap") == 0 && !(p->gamma >= 1.0 && p->gamma <= 20.0))
        return GF_ERROR(err, GF_EINVAL, "waves.gamma must be in [1, 20] (got %g)", p->gamma);
    double tp;
    int rc = gf_spectrum_peak_period(s, p->gamma, p->period, p->period_type, &tp, err);
    if (rc)
        return rc;
    gf_spectrum_params sp = {p->hs, tp, p->gamma, 0.0};
    gf_spectrum_prepare(s, &sp);
    gf_spectrum_params unit = sp; /* band limits do not depend on Hs (and Hs may be 0) */
    unit.hs = 1.0;
    double wlo = p->omega_min > 0.0 ? p->omega_min : energy_quantile(s, &unit, 0.005);
    double whi = p->omega_max > 0.0 ? p->omega_max : energy_quantile(s, &unit, 0.995);
    if (!(whi > wlo))
        return GF_ERROR(err, GF_EINVAL, "wave band [%g, %g] rad/s is empty (waves.omega_min < waves.omega_max expected)",
                        wlo, whi);

    int n = p->ncomponents;
    gf_waves *w = waves_alloc(n, err);
    if (w == NULL)
        return err ? err->code : GF_ENOMEM;
    uint64_t state = p->seed;
    double dw = (whi - wlo) / n, var = 0.0;
    for (int k = 0; k < n; k++) {
        double u = gf_random_uniform(&state);
        double om = wlo + (k + u) * dw;
        w->omega[k] = om;
        w->amplitude[k] = sqrt(2.0 * s->density(&sp, om) * dw);
        w->phase[k] = 2.0 * M_PI * gf_random_uniform(&state);
        w->wavenumber[k] = gf_wavenumber(om, p->depth, p->g);
        var += 0.5 * w->amplitude[k] * w->amplitude[k];
    }
    w->regular = 0;
    w->heading = p->heading;
    w->hs_target = p->hs;
    w->tp = tp;
    w->hs_discrete = 4.0 * sqrt(var);
    w->domega = dw;
    w->repeat_period = 2.0 * M_PI / dw;
    snprintf(w->spectrum, sizeof w->spectrum, "%s", s->name);
    *out = w;
    return GF_OK;
}

double gf_waves_elevation(const gf_waves *w, double x, double y, double t)
{
    double b = w->heading * M_PI / 180.0, d = x * cos(b) + y * sin(b), eta = 0.0;
    for (int k = 0; k < w->n; k++)
        eta += w->amplitude[k] * cos(w->omega[k] * t - w->wavenumber[k] * d + w->phase[k]);
    return eta;
}

struct gf_waves_grid {
    int n, nx, ny;
    double *amp, *omega, *phase; /* [n] */
    double *xr, *xi;             /* [n][nx] exp(-i k x cos b), real and imaginary parts */
    double *yr, *yi;             /* [n][ny] exp(-i k y sin b) */
    double *er, *ei;             /* [nx] work: a_k(t) times the x phasors */
};

gf_waves_grid *gf_waves_grid_alloc(const gf_waves *w, const double *x, int nx, const double *y, int ny, gf_error *err)
{
    gf_waves_grid *g = gf_calloc(1, sizeof *g, err);
    if (g == NULL)
        return NULL;
    int n = w->n;
    g->n = n, g->nx = nx, g->ny = ny;
    size_t nn = (size_t)(n > 0 ? n : 1), sx = nn * (size_t)(nx > 0 ? nx : 1), sy = nn * (size_t)(ny > 0 ? ny : 1);
    g->amp = gf_malloc(3 * nn, sizeof(double), err);
    g->xr = gf_malloc(2 * sx, sizeof(double), err);
    g->yr = gf_malloc(2 * sy, sizeof(double), err);
    g->er = gf_malloc(2 * (size_t)(nx > 0 ? nx : 1), sizeof(double), err);
    if (!g->amp || !g->xr || !g->yr || !g->er) {
        gf_waves_grid_free(&g);
        return NULL;
    }
    g->omega = g->amp + nn, g->phase = g->amp + 2 * nn;
    g->xi = g->xr + sx, g->yi = g->yr + sy, g->ei = g->er + (nx > 0 ? nx : 1);
    double b = w->heading * M_PI / 180.0, cb = cos(b), sb = sin(b);
    for (int k = 0; k < n; k++) {
        g->amp[k] = w->amplitude[k], g->omega[k] = w->omega[k], g->phase[k] = w->phase[k];
        for (int ix = 0; ix < nx; ix++) {
            double complex e = cexp(-I * w->wavenumber[k] * x[ix] * cb);
            g->xr[(long)k * nx + ix] = creal(e), g->xi[(long)k * nx + ix] = cimag(e);
        }
        for (int iy = 0; iy < ny; iy++) {
            double complex e = cexp(-I * w->wavenumber[k] * y[iy] * sb);
            g->yr[(long)k * ny + iy] = creal(e), g->yi[(long)k * ny + iy] = cimag(e);
        }
    }
    return g;
}

void gf_waves_grid_eval(gf_waves_grid *g, double t, double *out)
{
    const int nx = g->nx, ny = g->ny;
    for (long q = 0; q < (long)nx * ny; q++)
        out[q] = 0.0;
    for (int k = 0; k < g->n; k++) {
        double complex a = g->amp[k] * cexp(I * (g->omega[k] * t + g->phase[k]));
        double ar = creal(a), ai = cimag(a);
        const double *xr = g->xr + (long)k * nx, *xi = g->xi + (long)k * nx;
        for (int ix = 0; ix < nx; ix++) {
            g->er[ix] = ar * xr[ix] - ai * xi[ix];
            g->ei[ix] = ar * xi[ix] + ai * xr[ix];
        }
        /* Re(e_x e_y) = Re e_x Re e_y - Im e_x Im e_y: a plain multiply-add the compiler vectorises */
        for (int iy = 0; iy < ny; iy++) {
            double yr = g->yr[(long)k * ny + iy], yi = g->yi[(long)k * ny + iy];
            double *row = out + (long)iy * nx;
            for (int ix = 0; ix < nx; ix++)
                row[ix] += g->er[ix] * yr - g->ei[ix] * yi;
        }
    }
}

void gf_waves_grid_free(gf_waves_grid **pg)
{
    if (pg == NULL || *pg == NULL)
        return;
    free((*pg)->amp);
    free((*pg)->xr);
    free((*pg)->yr);
    free((*pg)->er);
    free(*pg);
    *pg = NULL;
}

void gf_waves_elevation_grid(const gf_waves *w, double t, const double *x, int nx, const double *y, int ny,
                             double *out)
{
    gf_waves_grid *g = gf_waves_grid_alloc(w, x, nx, y, ny, NULL);
    if (g == NULL) {
        for (long q = 0; q < (long)nx * ny; q++)
            out[q] = NAN;
        return;
    }
    gf_waves_grid_eval(g, t, out);
    gf_waves_grid_free(&g);
}

/* ---- excitation interpolation ---------------------------------------------------------- */

double complex gf_interp_magphase(double complex a, double complex b, double t)
{
    double ma = cabs(a), mb = cabs(b);
    if (ma == 0.0 && mb == 0.0)
        return 0.0;
    double pa = carg(a), pb = carg(b);
    if (ma == 0.0)
        pa = pb;
    if (mb == 0.0)
        pb = pa;
    double dp = remainder(pb - pa, 2.0 * M_PI);
    double m = ma + t * (mb - ma), ph = pa + t * dp;
    return m * cexp(I * ph);
}

/* gf_hydro_heading_weights (waves.h): X = (1 - t) X[i0] + t X[i1] (magnitude/phase).
 * Headings are matched modulo 360; a table that closes the circle (its gap from the last
 * heading to the first + 360 no wider than its widest interior step) interpolates across
 * 360. A heading outside the table is an error, not the nearest one. */
int gf_hydro_heading_weights(const gf_hydro *h, double b, int *i0, int *i1, double *t, gf_error *err)
{
    int nh = h->nheading;
    const double eps = 1e-6;
    for (int k = -2; k <= 2; k++) {
        double c = b + 360.0 * k;
        if (nh == 1) {
            if (fabs(c - h->heading[0]) <= eps) {
                *i0 = *i1 = 0;
                *t = 0.0;
                return GF_OK;
            }
            continue;
        }
        for (int i = 0; i + 1 < nh; i++) {
            if (c >= h->heading[i] - eps && c <= h->heading[i + 1] + eps) {
                double span = h->heading[i + 1] - h->heading[i];
                *i0 = i;
                *i1 = i + 1;
                *t = span > 0.0 ? fmin(1.0, fmax(0.0, (c - h->heading[i]) / span)) : 0.0;
                return GF_OK;
            }
        }
    }
    if (nh > 1) {
        double widest = 0.0;
        for (int i = 0; i + 1 < nh; i++)
            widest = fmax(widest, h->heading[i + 1] - h->heading[i]);
        double lo = h->heading[0], hi = h->heading[nh - 1], gap = lo + 360.0 - hi;
        if (gap > 0.0 && gap <= widest + eps) {
            double c = fmod(b - hi, 360.0);
            if (c < 0.0)
                c += 360.0;
            if (c <= gap + eps) {
                *i0 = nh - 1;
                *i1 = 0;
                *t = fmin(1.0, c / gap);
                return GF_OK;
            }
        }
    }
    return GF_ERROR(err, GF_EINVAL,
                    "wave heading %g deg is not covered by the hydro table's headings (%g .. %g deg, %d of them)", b,
                    h->heading[0], h->heading[nh - 1], nh);
}

static void excitation_heading(const gf_hydro *h, int f, int i0, int i1, double t, double complex out[6])
{
    for (int m = 0; m < 6; m++)
        out[m] = gf_interp_magphase(h->excitation[gf_hydro_fhm(h, f, i0, m)], h->excitation[gf_hydro_fhm(h, f, i1, m)], t);
}

int gf_hydro_excitation_at(const gf_hydro *h, double omega, double heading_deg, double complex out[6],
                           gf_error *err)
{
    if (h == NULL || h->nfreq < 1 || h->nheading < 1)
        return GF_ERROR(err, GF_EINVAL, "hydro table has no frequencies or headings for the excitation");
    int i0, i1;
    double tb;
    int rc = gf_hydro_heading_weights(h, heading_deg, &i0, &i1, &tb, err);
    if (rc)
        return rc;
    int nf = h->nfreq;
    if (omega <= h->omega[0] || nf == 1) {
        excitation_heading(h, 0, i0, i1, tb, out);
        return GF_OK;
    }
    if (omega >= h->omega[nf - 1]) {
        excitation_heading(h, nf - 1, i0, i1, tb, out);
        return GF_OK;
    }
    int lo = gf_table_interval(h->omega, nf, omega), hi = lo + 1;
    double t = (omega - h->omega[lo]) / (h->omega[hi] - h->omega[lo]);
    double complex a[6], c[6];
    excitation_heading(h, lo, i0, i1, tb, a);
    excitation_heading(h, hi, i0, i1, tb, c);
    for (int m = 0; m < 6; m++)
        out[m] = gf_interp_magphase(a[m], c[m], t);
    return GF_OK;
}

int gf_waves_excitation(const gf_waves *w, const gf_hydro *h, double complex *c, double *outside_fraction,
                        gf_error *err)
{
    double tot = 0.0, outside = 0.0;
    for (int k = 0; k < w->n; k++) {
        double complex x[6];
        int rc = gf_hydro_excitation_at(h, w->omega[k], w->heading, x, err);
        if (rc)
            return rc;
        double complex ph = w->amplitude[k] * cexp(I * w->phase[k]);
        for (int m = 0; m < 6; m++)
            c[(long)k * 6 + m] = ph * x[m];
        double a2 = w->amplitude[k] * w->amplitude[k];
        tot += a2;
        if (w->omega[k] < h->omega[0] || w->omega[k] > h->omega[h->nfreq - 1])
            outside += a2;
    }
    if (outside_fraction)
        *outside_fraction = tot > 0.0 ? outside / tot : 0.0;
    return GF_OK;
}

/* ---- sums of sinusoids on a uniform grid (gf_wave_series) ------------------------------ */

/* Where the compiler and the C library support it (GCC or Clang on x86-64 Linux, through an
 * ifunc), the block kernel is compiled a second time for AVX2 and the variant is picked at run
 * time; the default build stays portable (x86-64-v2). Element-wise arithmetic in the same
 * order and no FMA (AVX2 alone does not enable it; ISO C mode does not contract), so both give
 * the same numbers. Off under the sanitizers. */
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_UNDEFINED__)
#define GF_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GF_SIMD_CLONES
#endif

struct gf_wave_series {
    int n, nout;     /* components, outputs */
    double delta;    /* grid step (s) */
    double *omega;   /* [n] */
    double *cr, *ci; /* [n][nout] coefficients */
    int L;           /* samples per block */
    int N;           /* Chebyshev degree; -1: direct */
    int P;           /* columns of M: N + 1, or L when direct */
    double *Mr, *Mi; /* [n][P] Chebyshev coefficients of exp(i w_k tau) on the block, or exp(i w_k l delta) */
    double *T;       /* [N + 1][L] T_n(x_l) at the block's samples (Chebyshev only) */
    double *coef;    /* [nout][P] scratch */
    double *ar, *ai; /* [nout][n] scratch: c[k][m] exp(i w_k t_b) */
    double *buf;     /* [nout][L] the current block's samples */
    long block;      /* index of the block in buf; -1 none */
};

void gf_wave_series_free(gf_wave_series **ps)
{
    if (ps == NULL || *ps == NULL)
        return;
    gf_wave_series *s = *ps;
    free(s->omega);
    free(s->cr);
    free(s->ci);
    free(s->Mr);
    free(s->Mi);
    free(s->T);
    free(s->coef);
    free(s->ar);
    free(s->ai);
    free(s->buf);
    free(s);
    *ps = NULL;
}

/* Smallest degree N with 4 sum_{n > N} (x/2)^n / n! <= 2^-53; -1 if that needs more than 256. */
static int chebyshev_degree(double x)
{
    const double eps = 0x1.0p-53;
    double h = 0.5 * x;
    for (int N = 0; N <= 256; N++) {
        /* tail from N + 1: terms t_{n+1} = t_n h / (n + 1); once they fall by at least half each,
           the rest is below the current term. */
        double t = 1.0;
        for (int k = 1; k <= N + 1; k++)
            t *= h / k;
        double tail = 0.0;
        for (int k = N + 1; k < N + 400; k++) {
            tail += t;
            double next = t * h / (k + 1);
            if (next < 0.5 * t && next < 1e-30 * tail) {
                tail += next; /* the remaining geometric tail is below next */
                break;
            }
            t = next;
        }
        if (4.0 * tail <= eps)
            return N;
    }
    return -1;
}

gf_wave_series *gf_wave_series_alloc(int n, const double *omega, int nout, const double complex *c, double delta,
                                     gf_error *err)
{
    if (n < 1 || nout < 1 || !(delta > 0.0) || !isfinite(delta)) {
        GF_ERROR(err, GF_EINVAL, "wave series: need components (%d), outputs (%d) and a step > 0 (%g s)", n, nout,
                 delta);
        return NULL;
    }
    double wmax = 0.0;
    for (int k = 0; k < n; k++) {
        if (!(omega[k] >= 0.0) || !isfinite(omega[k])) {
            GF_ERROR(err, GF_EINVAL, "wave series: component %d has frequency %g rad/s (expected >= 0)", k, omega[k]);
            return NULL;
        }
        wmax = fmax(wmax, omega[k]);
    }
    gf_wave_series *s = gf_calloc(1, sizeof *s, err);
    if (s == NULL)
        return NULL;
    s->n = n;
    s->nout = nout;
    s->delta = delta;
    s->block = -1;
    /* Operation counts per sample (multiply-adds; a phasor with its cos and sin ~ 20). */
    const double direct_L = 16.0;
    double best = (n * (20.0 + 4.0 * nout)) / direct_L + 2.0 * nout * n;
    int bestL = (int)direct_L, bestN = -1;
    for (double Lf = 8.0; Lf <= 4096.0; Lf *= 1.1) {
        int L = (int)Lf;
        int N = chebyshev_degree(wmax * (L - 1) * delta * 0.5);
        if (N < 0)
            break; /* longer blocks need still higher degrees */
        if (N + 1 >= L)
            continue;
        double cost = (n * (20.0 + 4.0 * nout) + 2.0 * nout * n * (N + 1.0)) / L + nout * (N + 1.0);
        if (cost < best) {
            best = cost;
            bestL = L;
            bestN = N;
        }
    }
    s->L = bestL;
    s->N = bestN;
    s->P = bestN >= 0 ? bestN + 1 : bestL;
    int L = s->L, P = s->P;
    s->omega = gf_malloc((size_t)n, sizeof(double), err);
    s->cr = gf_malloc((size_t)n * nout, sizeof(double), err);
    s->ci = gf_malloc((size_t)n * nout, sizeof(double), err);
    s->Mr = gf_malloc((size_t)n * P, sizeof(double), err);
    s->Mi = gf_malloc((size_t)n * P, sizeof(double), err);
    s->coef = gf_malloc((size_t)nout * P, sizeof(double), err);
    s->ar = gf_malloc((size_t)nout * n, sizeof(double), err);
    s->ai = gf_malloc((size_t)nout * n, sizeof(double), err);
    s->buf = gf_malloc((size_t)nout * L, sizeof(double), err);
    if (s->N >= 0)
        s->T = gf_malloc((size_t)P * L, sizeof(double), err);
    if (!s->omega || !s->cr || !s->ci || !s->Mr || !s->Mi || !s->coef || !s->ar || !s->ai || !s->buf ||
        (s->N >= 0 && !s->T)) {
        gf_wave_series_free(&s);
        return NULL;
    }
    for (int k = 0; k < n; k++) {
        s->omega[k] = omega[k];
        for (int m = 0; m < nout; m++) {
            s->cr[(long)k * nout + m] = creal(c[(long)k * nout + m]);
            s->ci[(long)k * nout + m] = cimag(c[(long)k * nout + m]);
        }
    }
    if (s->N < 0) {
        for (int k = 0; k < n; k++)
            for (int l = 0; l < L; l++) {
                double a = omega[k] * (l * delta);
                s->Mr[(long)k * P + l] = cos(a);
                s->Mi[(long)k * P + l] = sin(a);
            }
        return s;
    }
    /* Chebyshev interpolation of exp(i w tau) on tau in [0, 2 r], r = (L-1) delta / 2:
       f(tau) = sum_n a_n T_n(u), u = tau / r - 1, from the values at the first-kind points
       u_j = cos(pi (j + 1/2) / (N + 1)): a_n = (2 - [n = 0]) / (N + 1) sum_j f(u_j) T_n(u_j). */
    int N = s->N;
    double r = 0.5 * (L - 1) * delta;
    double *wq = gf_malloc((size_t)(N + 1) * (N + 1), sizeof(double), err); /* [j][q] weights */
    if (wq == NULL) {
        gf_wave_series_free(&s);
        return NULL;
    }
    for (int j = 0; j <= N; j++)
        for (int q = 0; q <= N; q++)
            wq[j * (N + 1) + q] = (q == 0 ? 1.0 : 2.0) / (N + 1) * cos(q * M_PI * (j + 0.5) / (N + 1));
    for (int k = 0; k < n; k++) {
        double *Mr = s->Mr + (long)k * P, *Mi = s->Mi + (long)k * P;
        for (int q = 0; q <= N; q++)
            Mr[q] = Mi[q] = 0.0;
        for (int j = 0; j <= N; j++) {
            double a = omega[k] * r * (1.0 + cos(M_PI * (j + 0.5) / (N + 1)));
            double fr = cos(a), fi = sin(a);
            for (int q = 0; q <= N; q++) {
                Mr[q] += wq[j * (N + 1) + q] * fr;
                Mi[q] += wq[j * (N + 1) + q] * fi;
            }
        }
    }
    free(wq);
    for (int l = 0; l < L; l++) {
        double u = 2.0 * l / (L - 1) - 1.0, t0 = 1.0, t1 = u;
        s->T[l] = 1.0;
        if (N >= 1)
            s->T[(long)L + l] = u;
        for (int q = 2; q <= N; q++) {
            double t2 = 2.0 * u * t1 - t0;
            s->T[(long)q * L + l] = t2;
            t0 = t1;
            t1 = t2;
        }
    }
    return s;
}

/* The samples of block b into buf: coef[m][.] = Re sum_k c[k][m] exp(i w_k t_b) M[k][.], then
 * (Chebyshev) buf[m][l] = sum_n coef[m][n] T_n(u_l). Fixed summation order (deterministic);
 * the inner loops run over contiguous columns and are marked for vectorisation (omp simd:
 * element-wise, no reduction, so the same numbers as scalar code). */
GF_SIMD_CLONES static void wave_series_block(gf_wave_series *s, long b)
{
    const int n = s->n, nout = s->nout, P = s->P, L = s->L;
    const double tb = (double)b * L * s->delta;
    /* a[m][k] = c[k][m] exp(i w_k t_b) */
    double *ar = s->ar, *ai = s->ai;
    for (int k = 0; k < n; k++) {
        double a = s->omega[k] * tb, zr = cos(a), zi = sin(a);
        for (int m = 0; m < nout; m++) {
            double cr = s->cr[(long)k * nout + m], ci = s->ci[(long)k * nout + m];
            ar[(long)m * n + k] = cr * zr - ci * zi;
            ai[(long)m * n + k] = cr * zi + ci * zr;
        }
    }
    /* coef[m][q] = (((0 + t_0) + t_1) + ...) + t_{n-1}, t_k = ar Mr[k][q] - ai Mi[k][q]; four
       components per pass over coef (the same order of additions) */
    for (int m = 0; m < nout; m++) {
        double *co = s->coef + (long)m * P;
        const double *a_r = ar + (long)m * n, *a_i = ai + (long)m * n;
        for (int q = 0; q < P; q++)
            co[q] = 0.0;
        int k = 0;
        for (; k + 3 < n; k += 4) {
            const double r0 = a_r[k], r1 = a_r[k + 1], r2 = a_r[k + 2], r3 = a_r[k + 3];
            const double i0 = a_i[k], i1 = a_i[k + 1], i2 = a_i[k + 2], i3 = a_i[k + 3];
            const double *R0 = s->Mr + (long)k * P, *R1 = R0 + P, *R2 = R1 + P, *R3 = R2 + P;
            const double *I0 = s->Mi + (long)k * P, *I1 = I0 + P, *I2 = I1 + P, *I3 = I2 + P;
#pragma omp simd
            for (int q = 0; q < P; q++)
                co[q] = (((co[q] + (r0 * R0[q] - i0 * I0[q])) + (r1 * R1[q] - i1 * I1[q])) +
                         (r2 * R2[q] - i2 * I2[q])) +
                        (r3 * R3[q] - i3 * I3[q]);
        }
        for (; k < n; k++) {
            const double rk = a_r[k], ik = a_i[k], *Rk = s->Mr + (long)k * P, *Ik = s->Mi + (long)k * P;
#pragma omp simd
            for (int q = 0; q < P; q++)
                co[q] += rk * Rk[q] - ik * Ik[q];
        }
    }
    if (s->N < 0) {
        memcpy(s->buf, s->coef, sizeof(double) * (size_t)nout * L);
    } else {
        /* out[l] = ((co0 + co1 T1[l]) + co2 T2[l]) + ..., four terms per pass over out (the
           same order of additions as one term per pass, fewer loads and stores) */
        for (int m = 0; m < nout; m++) {
            double *out = s->buf + (long)m * L;
            const double *co = s->coef + (long)m * P;
            for (int l = 0; l < L; l++)
                out[l] = co[0];
            int q = 1;
            for (; q + 3 < P; q += 4) {
                const double c0 = co[q], c1 = co[q + 1], c2 = co[q + 2], c3 = co[q + 3];
                const double *T0 = s->T + (long)q * L, *T1 = T0 + L, *T2 = T1 + L, *T3 = T2 + L;
#pragma omp simd
                for (int l = 0; l < L; l++)
                    out[l] = (((out[l] + c0 * T0[l]) + c1 * T1[l]) + c2 * T2[l]) + c3 * T3[l];
            }
            for (; q < P; q++) {
                const double cq = co[q], *Tq = s->T + (long)q * L;
#pragma omp simd
                for (int l = 0; l < L; l++)
                    out[l] += cq * Tq[l];
            }
        }
    }
    s->block = b;
}

void gf_wave_series_eval(gf_wave_series *s, long q, double *out)
{
    long b = q / s->L;
    if (b != s->block)
        wave_series_block(s, b);
    long l = q - b * s->L;
    for (int m = 0; m < s->nout; m++)
        out[m] = s->buf[(long)m * s->L + l];
}

void gf_wave_series_layout(const gf_wave_series *s, int *block, int *degree)
{
    if (block)
        *block = s->L;
    if (degree)
        *degree = s->N;
}
