#include "solver/radiation_memory.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

/* LAPACK (gfortran ABI: hidden character lengths last). */
void dgels_(const char *trans, const int *m, const int *n, const int *nrhs, double *a, const int *lda, double *b,
            const int *ldb, double *work, const int *lwork, int *info, size_t trans_len);
void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w, double *work,
            const int *lwork, int *info, size_t jobz_len, size_t uplo_len);
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr, double *wi,
            double *vl, const int *ldvl, double *vr, const int *ldvr, double *work, const int *lwork, int *info,
            size_t jobvl_len, size_t jobvr_len);

/* ---- exact integrals of piecewise-linear functions times cos / sin ------------------------ */

/* int_a^b (fa + (fb - fa)(w - a)/(b - a)) cos(w t) dw, exact. */
static double lin_cos(double a, double b, double fa, double fb, double t, double ca, double sa, double cb,
                      double sb)
{
    if (fabs(t) * (b - a) < 1e-4) {
        /* Short interval in phase: 2-point Gauss of the product (error O((t (b-a))^4)). */
        double h = 0.5 * (b - a), m = 0.5 * (a + b), r = h / sqrt(3.0);
        double w1 = m - r, w2 = m + r;
        double f1 = fa + (fb - fa) * (w1 - a) / (b - a), f2 = fa + (fb - fa) * (w2 - a) / (b - a);
        return h * (f1 * cos(w1 * t) + f2 * cos(w2 * t));
    }
    double s = (fb - fa) / (b - a);
    /* int f cos = f sin/t + s cos/t^2 */
    return (fb * sb - fa * sa) / t + s * (cb - ca) / (t * t);
}

/* int_a^b (linear f) sin(w t) dw, exact: -f cos/t + s sin/t^2. */
static double lin_sin(double a, double b, double fa, double fb, double w, double ca, double sa, double cb,
                      double sb)
{
    if (fabs(w) * (b - a) < 1e-4) {
        double h = 0.5 * (b - a), m = 0.5 * (a + b), r = h / sqrt(3.0);
        double t1 = m - r, t2 = m + r;
        double f1 = fa + (fb - fa) * (t1 - a) / (b - a), f2 = fa + (fb - fa) * (t2 - a) / (b - a);
        return h * (f1 * sin(t1 * w) + f2 * sin(t2 * w));
    }
    double s = (fb - fa) / (b - a);
    return -(fb * cb - fa * ca) / w + s * (sb - sa) / (w * w);
}

/* ---- retardation functions ------------------------------------------------------------- */

void gf_retardation_free(gf_retardation **pr)
{
    if (pr == NULL || *pr == NULL)
        return;
    free((*pr)->K);
    free(*pr);
    *pr = NULL;
}

/* Tail exponent from the last three table points of B_ij (0: no tail). */
static double tail_exponent(const gf_hydro *h, int p)
{
    int nf = h->nfreq;
    if (nf < 3)
        return 0.0;
    double b[3], w[3];
    for (int q = 0; q < 3; q++) {
        w[q] = h->omega[nf - 3 + q];
        b[q] = h->damping[gf_hydro_ij(nf - 3 + q, 0, 0) + p];
    }
    if (!(b[0] * b[1] > 0.0 && b[1] * b[2] > 0.0))
        return 0.0;
    /* Least-squares slope of log|B| against log w. */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int q = 0; q < 3; q++) {
        double x = log(w[q]), y = log(fabs(b[q]));
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
    double n = -slope;
    if (n < 2.0)
        n = 2.0;
    if (n > 8.0)
        n = 8.0;
    return n;
}

/* The frequency grid of the integrals: 0, the table, then the tail's geometric grid. */
#define TAIL_RATIO 1.02
#define TAIL_EXTENT 200.0

static int build_grid(const gf_hydro *h, double **wgrid, int *nw, int *ntab, gf_error *err)
{
    int nf = h->nfreq;
    int ntail = (int)ceil(log(TAIL_EXTENT) / log(TAIL_RATIO));
    int n = 1 + nf + ntail;
    double *w = gf_malloc((size_t)n, sizeof(double), err);
    if (w == NULL)
        return GF_ENOMEM;
    w[0] = 0.0;
    for (int f = 0; f < nf; f++)
        w[1 + f] = h->omega[f];
    double wn = h->omega[nf - 1];
    for (int q = 1; q <= ntail; q++)
        w[nf + q] = wn * pow(TAIL_RATIO, q);
    *wgrid = w;
    *nw = n;
    *ntab = 1 + nf;
    return GF_OK;
}

/* B of pair p at grid point q (q < ntab: table, with B(0) = 0; q >= ntab: tail). */
static double grid_B(const gf_hydro *h, const double *w, int ntab, int q, int p, const double *tail_n)
{
    if (q == 0)
        return 0.0;
    int nf = h->nfreq;
    if (q < ntab)
        return h->damping[gf_hydro_ij(q - 1, 0, 0) + p];
    if (tail_n[p] == 0.0)
        return 0.0;
    double bn = h->damping[gf_hydro_ij(nf - 1, 0, 0) + p];
    return bn * pow(h->omega[nf - 1] / w[q], tail_n[p]);
}

static int check_table(const gf_hydro *h, gf_error *err)
{
    if (h == NULL || h->nfreq < 2)
        return GF_ERROR(err, GF_EINVAL, "radiation memory needs a hydro table with >= 2 frequencies (got %d)",
                        h ? h->nfreq : 0);
    for (int f = 0; f < h->nfreq; f++)
        if (!(h->omega[f] > 0.0) || (f > 0 && !(h->omega[f] > h->omega[f - 1])))
            return GF_ERROR(err, GF_EINVAL,
                            "hydro frequencies must be positive and increasing (omega[%d] = %g after %g)", f,
                            h->omega[f], f ? h->omega[f - 1] : 0.0);
    return GF_OK;
}

/* Ogilvie estimate of A_inf: A(w) + (1/w) int K sin(w t) dt, averaged over the upper half. */
static void estimate_inf(gf_retardation *r, const gf_hydro *h)
{
    int nf = h->nfreq, f0 = nf / 2;
    double *Arec = calloc((size_t)nf * 36, sizeof(double));
    if (Arec == NULL)
        return;
    memset(r->added_mass_inf, 0, sizeof r->added_mass_inf);
    gf_retardation_ogilvie(r, h, Arec, NULL, NULL, NULL, NULL); /* with A_inf = 0: Arec = -(1/w) int K sin */
    for (int p = 0; p < 36; p++) {
        double s = 0.0;
        for (int f = f0; f < nf; f++)
            s += h->added_mass[gf_hydro_ij(f, 0, 0) + p] - Arec[(long)f * 36 + p];
        r->added_mass_inf[p] = s / (nf - f0);
    }
    free(Arec);
}

int gf_retardation_compute(const gf_hydro *h, double t_max, double dt, gf_retardation **out, gf_error *err)
{
    *out = NULL;
    int rc = check_table(h, err);
    if (rc)
        return rc;
    if (!(dt > 0.0) || !(t_max > dt))
        return GF_ERROR(err, GF_EINVAL, "retardation grid needs 0 < dt < t_max (got dt %g, t_max %g)", dt, t_max);
    int nt = (int)floor(t_max / dt + 0.5) + 1;
    gf_retardation *r = gf_calloc(1, sizeof *r, err);
    if (r == NULL)
        return GF_ENOMEM;
    r->nt = nt;
    r->dt = dt;
    r->K = gf_calloc((size_t)nt * 36, sizeof(double), err);
    double *w = NULL;
    int nw = 0, ntab = 0;
    if (r->K == NULL || build_grid(h, &w, &nw, &ntab, err)) {
        gf_retardation_free(&r);
        return err ? err->code : GF_ENOMEM;
    }
    for (int p = 0; p < 36; p++)
        r->tail_n[p] = tail_exponent(h, p);
    double *Bg = gf_malloc((size_t)nw * 36, sizeof(double), err);
    double *cs = gf_malloc((size_t)nw * 2, sizeof(double), err);
    if (Bg == NULL || cs == NULL) {
        free(Bg);
        free(cs);
        free(w);
        gf_retardation_free(&r);
        return GF_ENOMEM;
    }
    for (int q = 0; q < nw; q++)
        for (int p = 0; p < 36; p++)
            Bg[(long)q * 36 + p] = grid_B(h, w, ntab, q, p, r->tail_n);
    for (int it = 0; it < nt; it++) {
        double t = it * dt;
        for (int q = 0; q < nw; q++) {
            cs[2 * q] = cos(w[q] * t);
            cs[2 * q + 1] = sin(w[q] * t);
        }
        double *K = r->K + (long)it * 36;
        for (int q = 0; q + 1 < nw; q++) {
            for (int p = 0; p < 36; p++) {
                double fa = Bg[(long)q * 36 + p], fb = Bg[(long)(q + 1) * 36 + p];
                if (fa == 0.0 && fb == 0.0)
                    continue;
                K[p] += lin_cos(w[q], w[q + 1], fa, fb, t, cs[2 * q], cs[2 * q + 1], cs[2 * q + 2], cs[2 * q + 3]);
            }
        }
        for (int p = 0; p < 36; p++)
            K[p] *= 2.0 / M_PI;
    }
    free(Bg);
    free(cs);
    free(w);
    if (h->has_limits) {
        memcpy(r->added_mass_inf, h->added_mass_inf, sizeof r->added_mass_inf);
        r->inf_estimated = 0;
    } else {
        estimate_inf(r, h);
        r->inf_estimated = 1;
    }
    *out = r;
    return GF_OK;
}

int gf_retardation_ogilvie(const gf_retardation *r, const gf_hydro *h, double *A_rec, double *B_rec,
                           double *max_err_A, double *max_err_B, gf_error *err)
{
    if (r == NULL || h == NULL)
        return GF_ERROR(err, GF_EINVAL, "Ogilvie check needs a retardation and a hydro table");
    int nf = h->nfreq, nt = r->nt;
    double *tc = malloc(sizeof(double) * 2 * (size_t)nt);
    if (tc == NULL)
        return GF_ERROR(err, GF_ENOMEM, "Ogilvie check: no memory for %d samples", nt);
    double errA = 0.0, errB = 0.0, scaleA[36] = {0}, scaleB[36] = {0}, dA[36] = {0}, dB[36] = {0};
    for (int f = 0; f < nf; f++) {
        double w = h->omega[f];
        for (int it = 0; it < nt; it++) {
            tc[2 * it] = cos(w * it * r->dt);
            tc[2 * it + 1] = sin(w * it * r->dt);
        }
        for (int p = 0; p < 36; p++) {
            double ic = 0.0, is = 0.0;
            for (int it = 0; it + 1 < nt; it++) {
                double ka = r->K[(long)it * 36 + p], kb = r->K[(long)(it + 1) * 36 + p];
                double a = it * r->dt, b = (it + 1) * r->dt;
                ic += lin_cos(a, b, ka, kb, w, tc[2 * it], tc[2 * it + 1], tc[2 * it + 2], tc[2 * it + 3]);
                is += lin_sin(a, b, ka, kb, w, tc[2 * it], tc[2 * it + 1], tc[2 * it + 2], tc[2 * it + 3]);
            }
            double arec = r->added_mass_inf[p] - is / w, brec = ic;
            if (A_rec)
                A_rec[(long)f * 36 + p] = arec;
            if (B_rec)
                B_rec[(long)f * 36 + p] = brec;
            double at = h->added_mass[gf_hydro_ij(f, 0, 0) + p], bt = h->damping[gf_hydro_ij(f, 0, 0) + p];
            scaleA[p] = fmax(scaleA[p], fabs(at));
            scaleB[p] = fmax(scaleB[p], fabs(bt));
            dA[p] = fmax(dA[p], fabs(arec - at));
            dB[p] = fmax(dB[p], fabs(brec - bt));
        }
    }
    for (int i = 0; i < 6; i++) {
        int p = i * 6 + i;
        if (scaleA[p] > 0.0)
            errA = fmax(errA, dA[p] / scaleA[p]);
        if (scaleB[p] > 0.0)
            errB = fmax(errB, dB[p] / scaleB[p]);
    }
    if (max_err_A)
        *max_err_A = errA;
    if (max_err_B)
        *max_err_B = errB;
    free(tc);
    return GF_OK;
}

/* ---- vector fitting -------------------------------------------------------------------- */

/* A pole set: real poles (im == 0, one column) and complex pairs (im > 0, two columns). */
typedef struct pole {
    double re, im;
} pole;

/* Basis values at s for the pole set: phi[col] (complex), n columns. */
static void basis(const pole *p, int np, double complex s, double complex *phi)
{
    int col = 0;
    for (int k = 0; k < np; k++) {
        double complex a = p[k].re + I * p[k].im;
        if (p[k].im == 0.0) {
            phi[col++] = 1.0 / (s - a);
        } else {
            double complex u = 1.0 / (s - a), v = 1.0 / (s - conj(a));
            phi[col++] = u + v;
            phi[col++] = I * u - I * v;
        }
    }
}

/* Real state-space block of the pole set: A (n x n, row-major), b (n). */
static void pole_matrix(const pole *p, int np, int n, double *A, double *b)
{
    memset(A, 0, sizeof(double) * n * n);
    int col = 0;
    for (int k = 0; k < np; k++) {
        if (p[k].im == 0.0) {
            A[col * n + col] = p[k].re;
            b[col] = 1.0;
            col++;
        } else {
            A[col * n + col] = p[k].re;
            A[col * n + col + 1] = p[k].im;
            A[(col + 1) * n + col] = -p[k].im;
            A[(col + 1) * n + col + 1] = p[k].re;
            b[col] = 2.0;
            b[col + 1] = 0.0;
            col += 2;
        }
    }
}

/* Least squares min |M x - y| (M rows x cols, row-major given; copied to column-major). */
static int least_squares(const double *M, const double *y, int rows, int cols, double *x)
{
    double *a = malloc(sizeof(double) * (size_t)rows * cols), *b = malloc(sizeof(double) * (size_t)rows);
    if (a == NULL || b == NULL) {
        free(a);
        free(b);
        return -1;
    }
    /* Column scaling for conditioning. */
    double *scale = malloc(sizeof(double) * (size_t)cols);
    for (int c = 0; c < cols; c++) {
        double s = 0.0;
        for (int r = 0; r < rows; r++)
            s += M[(long)r * cols + c] * M[(long)r * cols + c];
        scale[c] = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
        for (int r = 0; r < rows; r++)
            a[(long)c * rows + r] = M[(long)r * cols + c] * scale[c];
    }
    memcpy(b, y, sizeof(double) * rows);
    int nrhs = 1, info = 0, lwork = -1;
    double wq;
    dgels_("N", &rows, &cols, &nrhs, a, &rows, b, &rows, &wq, &lwork, &info, 1);
    lwork = (int)wq;
    double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
    dgels_("N", &rows, &cols, &nrhs, a, &rows, b, &rows, work, &lwork, &info, 1);
    for (int c = 0; c < cols; c++)
        x[c] = b[c] * scale[c];
    free(work);
    free(scale);
    free(a);
    free(b);
    return info;
}

typedef struct fit_data {
    int nd;                /* number of samples */
    const double *w;       /* [nd] normalised frequencies */
    const double complex *f; /* [nd] normalised values */
} fit_data;

/* Residues for fixed poles, with extra weighted rows Re fit(j wv) = 0 (passivity). */
/* Residues for fixed poles, with extra rows wgt_v Re fit(j wv) = wgt_v target (passivity),
 * each constraint row scaled to unit norm before its weight (so far-off frequencies, where
 * the basis is small, count as much as near ones). */
static int fit_residues(const fit_data *d, const pole *p, int np, int n, const double *wv, const double *wgt, int nv,
                        double target, double *c)
{
    int rows = 2 * d->nd + nv;
    double *M = calloc((size_t)rows * n, sizeof(double)), *y = calloc((size_t)rows, sizeof(double));
    double complex *phi = malloc(sizeof(double complex) * n);
    if (!M || !y || !phi) {
        free(M);
        free(y);
        free(phi);
        return -1;
    }
    for (int k = 0; k < d->nd; k++) {
        basis(p, np, I * d->w[k], phi);
        for (int m = 0; m < n; m++) {
            M[(long)(2 * k) * n + m] = creal(phi[m]);
            M[(long)(2 * k + 1) * n + m] = cimag(phi[m]);
        }
        y[2 * k] = creal(d->f[k]);
        y[2 * k + 1] = cimag(d->f[k]);
    }
    for (int v = 0; v < nv; v++) {
        basis(p, np, I * wv[v], phi);
        double norm = 0.0;
        for (int m = 0; m < n; m++)
            norm += creal(phi[m]) * creal(phi[m]);
        norm = norm > 0.0 ? 1.0 / sqrt(norm) : 1.0;
        for (int m = 0; m < n; m++)
            M[(long)(2 * d->nd + v) * n + m] = wgt[v] * norm * creal(phi[m]);
        y[2 * d->nd + v] = wgt[v] * norm * target;
    }
    int info = least_squares(M, y, rows, n, c);
    free(M);
    free(y);
    free(phi);
    return info;
}

static double complex model_eval(const pole *p, int np, int n, const double *c, double w)
{
    double complex phi[64], s = 0.0;
    basis(p, np, I * w, phi);
    for (int m = 0; m < n; m++)
        s += c[m] * phi[m];
    return s;
}

static double fit_rms(const fit_data *d, const pole *p, int np, int n, const double *c)
{
    double num = 0.0, den = 0.0;
    for (int k = 0; k < d->nd; k++) {
        double complex e = model_eval(p, np, n, c, d->w[k]) - d->f[k];
        num += creal(e * conj(e));
        den += creal(d->f[k] * conj(d->f[k]));
    }
    return den > 0.0 ? sqrt(num / den) : 0.0;
}

/* Vector fitting of order n (even) with pole relocation; fills poles (np) and residues c. */
static int vector_fit(const fit_data *d, int n, double wmax, pole *p, int *npoles, double *c)
{
    int np = n / 2;
    /* Starting poles (Gustavsen & Semlyen 1999): complex pairs with Re = -Im/100, Im spread
     * logarithmically over the data band (tables often span two or three decades). */
    double wlo = wmax;
    for (int k = 0; k < d->nd; k++)
        if (d->w[k] > 0.0 && d->w[k] < wlo)
            wlo = d->w[k];
    wlo = fmax(wlo, 1e-3 * wmax);
    for (int k = 0; k < np; k++) {
        double beta = np > 1 ? wlo * pow(wmax / wlo, (double)k / (np - 1)) : sqrt(wlo * wmax);
        p[k].re = -beta / 100.0;
        p[k].im = beta;
    }
    int rows = 2 * d->nd, cols = 2 * n;
    double *M = malloc(sizeof(double) * (size_t)rows * cols), *y = malloc(sizeof(double) * rows);
    double *x = malloc(sizeof(double) * cols);
    double *Ap = malloc(sizeof(double) * n * n), *b = malloc(sizeof(double) * n);
    double *wr = malloc(sizeof(double) * n), *wi = malloc(sizeof(double) * n);
    double complex *phi = malloc(sizeof(double complex) * n);
    int info = 0;
    if (!M || !y || !x || !Ap || !b || !wr || !wi || !phi) {
        info = -1;
        goto done;
    }
    for (int iter = 0; iter < 20; iter++) {
        for (int k = 0; k < d->nd; k++) {
            basis(p, np, I * d->w[k], phi);
            for (int m = 0; m < n; m++) {
                double complex fp = -d->f[k] * phi[m];
                M[(long)(2 * k) * cols + m] = creal(phi[m]);
                M[(long)(2 * k + 1) * cols + m] = cimag(phi[m]);
                M[(long)(2 * k) * cols + n + m] = creal(fp);
                M[(long)(2 * k + 1) * cols + n + m] = cimag(fp);
            }
            y[2 * k] = creal(d->f[k]);
            y[2 * k + 1] = cimag(d->f[k]);
        }
        info = least_squares(M, y, rows, cols, x);
        if (info)
            goto done;
        /* Zeros of sigma = eigenvalues of A - b ctilde^T. */
        pole_matrix(p, np, n, Ap, b);
        for (int r = 0; r < n; r++)
            for (int q = 0; q < n; q++)
                Ap[r * n + q] -= b[r] * x[n + q];
        /* dgeev wants column-major: transpose (eigenvalues unchanged). */
        double *At = malloc(sizeof(double) * n * n);
        for (int r = 0; r < n; r++)
            for (int q = 0; q < n; q++)
                At[q * n + r] = Ap[r * n + q];
        int lwork = 8 * n + 16, ldv = 1;
        double *work = malloc(sizeof(double) * lwork), dummy;
        dgeev_("N", "N", &n, At, &n, wr, wi, &dummy, &ldv, &dummy, &ldv, work, &lwork, &info, 1, 1);
        free(work);
        free(At);
        if (info)
            goto done;
        int q = 0;
        for (int k = 0; k < n; k++) {
            if (wi[k] < 0.0)
                continue;
            double re = -fabs(wr[k]); /* flip unstable poles into the left half plane */
            if (re > -1e-6 * wmax)
                re = -1e-6 * wmax;
            p[q].re = re;
            p[q].im = wi[k] > 0.0 ? wi[k] : 0.0;
            q++;
        }
        np = q;
    }
    info = fit_residues(d, p, np, n, NULL, NULL, 0, 0.0, c);
done:
    *npoles = np;
    free(M);
    free(y);
    free(x);
    free(Ap);
    free(b);
    free(wr);
    free(wi);
    free(phi);
    return info;
}

/* Passivity of a diagonal pair: Re K^(jw) >= 0 on a check grid (normalised w: 800 points on
 * 0..4 and 60 log-spaced on 4..1000), enforced by refitting the residues with the poles fixed
 * and constraint rows Re K^(jw_v) = 1e-6 at the deepest point of each violating interval;
 * a point still violating gets 4x its weight on the next pass (at most 60 passes). Returns 1 if
 * passive at the end; *minre gets the smallest Re K^ on the grid (normalised units). */
enum { NCHECK = 800, NFAR = 60, NGRID = NCHECK + NFAR, NCONS = 400 };
static int enforce_passivity(const fit_data *d, const pole *p, int np, int n, double *c, double *minre)
{
    double grid[NGRID], re[NGRID], wv[NCONS], wg[NCONS];
    for (int v = 0; v < NCHECK; v++)
        grid[v] = 4.0 * v / (NCHECK - 1);
    for (int v = 0; v < NFAR; v++)
        grid[NCHECK + v] = 4.0 * pow(250.0, (v + 1.0) / NFAR);
    int nv = 0;
    double m = 0.0;
    const double tol = -1e-9;
    for (int pass = 0; pass < 60; pass++) {
        m = INFINITY;
        for (int v = 0; v < NGRID; v++) {
            re[v] = creal(model_eval(p, np, n, c, grid[v]));
            m = fmin(m, re[v]);
        }
        if (m >= tol)
            break;
        for (int v = 0; v < NGRID;) {
            if (re[v] >= tol) {
                v++;
                continue;
            }
            int best = v;
            while (v < NGRID && re[v] < tol) {
                if (re[v] < re[best])
                    best = v;
                v++;
            }
            /* the same point again (within one grid step): heavier; otherwise a new row */
            int found = -1;
            double step = best + 1 < NGRID ? grid[best + 1] - grid[best] : grid[best] - grid[best - 1];
            for (int q = 0; q < nv; q++)
                if (fabs(wv[q] - grid[best]) <= 1.5 * step)
                    found = q;
            if (found >= 0)
                wg[found] *= 4.0;
            else if (nv < NCONS) {
                wv[nv] = grid[best];
                wg[nv] = 1.0;
                nv++;
            }
        }
        fit_residues(d, p, np, n, wv, wg, nv, 1e-6, c);
    }
    *minre = m;
    return m >= tol;
}

void gf_radiation_ss_free(gf_radiation_ss **pss)
{
    if (pss == NULL || *pss == NULL)
        return;
    free((*pss)->A);
    free((*pss)->B);
    free((*pss)->C);
    free(*pss);
    *pss = NULL;
}

#define MAX_ORDER_LIMIT 20

int gf_radiation_ss_identify(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                             gf_radiation_ss **out, gf_error *err)
{
    *out = NULL;
    int rc = check_table(h, err);
    if (rc)
        return rc;
    if (!(tolerance > 0.0 && tolerance < 1.0))
        return GF_ERROR(err, GF_EINVAL, "state-space fit tolerance must be in (0, 1) (got %g)", tolerance);
    if (max_order < 2 || max_order > MAX_ORDER_LIMIT)
        return GF_ERROR(err, GF_EINVAL, "state-space max order must be in 2..%d (got %d)", MAX_ORDER_LIMIT,
                        max_order);
    int nf = h->nfreq, nd = nf + 1;
    double wmax = h->omega[nf - 1];
    gf_radiation_ss *ss = gf_calloc(1, sizeof *ss, err);
    double *w = gf_malloc((size_t)nd, sizeof(double), err);
    double complex *f = gf_malloc((size_t)nd, sizeof(double complex), err);
    /* Per pair results before packing. */
    pole(*P)[MAX_ORDER_LIMIT] = gf_calloc(36, sizeof *P, err);
    double(*Cres)[MAX_ORDER_LIMIT] = gf_calloc(36, sizeof *Cres, err);
    int np_pair[36] = {0};
    if (!ss || !w || !f || !P || !Cres) {
        free(ss);
        free(w);
        free(f);
        free(P);
        free(Cres);
        return GF_ENOMEM;
    }
    ss->tolerance = tolerance;
    ss->passive = 1;
    double diag_scale[6];
    for (int i = 0; i < 6; i++) {
        double s = 0.0;
        for (int q = 0; q < nf; q++) {
            double wq = h->omega[q];
            double complex v = h->damping[gf_hydro_ij(q, i, i)] +
                               I * wq * (h->added_mass[gf_hydro_ij(q, i, i)] - added_mass_inf[i * 6 + i]);
            s = fmax(s, cabs(v));
        }
        diag_scale[i] = s;
    }
    w[0] = 0.0;
    for (int q = 0; q < nf; q++)
        w[q + 1] = h->omega[q] / wmax;
    for (int pair = 0; pair < 36 && rc == GF_OK; pair++) {
        int i = pair / 6, j = pair % 6;
        double scale = 0.0;
        f[0] = 0.0;
        for (int q = 0; q < nf; q++) {
            double wq = h->omega[q];
            f[q + 1] = h->damping[gf_hydro_ij(q, i, j)] +
                       I * wq * (h->added_mass[gf_hydro_ij(q, i, j)] - added_mass_inf[pair]);
            scale = fmax(scale, cabs(f[q + 1]));
        }
        double ref = sqrt(diag_scale[i] * diag_scale[j]);
        if (!(scale > 1e-9 * ref) || scale == 0.0) {
            ss->order[pair] = 0;
            continue;
        }
        for (int q = 0; q < nd; q++)
            f[q] /= scale;
        fit_data d = {nd, w, f};
        double best = INFINITY, best_minre = 0.0;
        int best_n = 0, best_np = 0, best_passive = 0;
        pole pp[MAX_ORDER_LIMIT];
        double cc[MAX_ORDER_LIMIT];
        for (int n = 2; n <= max_order; n += 2) {
            int np = 0;
            if (vector_fit(&d, n, 1.0, pp, &np, cc))
                continue;
            double minre = 0.0;
            int passive = 1;
            if (i == j)
                passive = enforce_passivity(&d, pp, np, n, cc, &minre);
            double e = fit_rms(&d, pp, np, n, cc);
            /* Prefer passive fits; among equals the smaller error. */
            int better = best_n == 0 || (passive && !best_passive) || (passive == best_passive && e < best);
            if (better) {
                best = e;
                best_n = n;
                best_np = np;
                best_passive = passive;
                best_minre = minre;
                memcpy(P[pair], pp, sizeof pp);
                memcpy(Cres[pair], cc, sizeof cc);
            }
            if (e < tolerance && passive)
                break;
        }
        if (best_n == 0) {
            rc = GF_ERROR(err, GF_ENUMERIC, "state-space fit of radiation pair (%d, %d) failed (LAPACK)", i + 1,
                          j + 1);
            break;
        }
        if (!best_passive)
            ss->passive = 0;
        double minre = best_minre;
        ss->order[pair] = best_n;
        ss->fit_error[pair] = best;
        ss->min_real[pair] = minre;
        np_pair[pair] = best_np;
        /* Undo the normalisation: poles x wmax, residues x wmax x scale. */
        for (int k = 0; k < best_np; k++) {
            P[pair][k].re *= wmax;
            P[pair][k].im *= wmax;
        }
        for (int m = 0; m < best_n; m++)
            Cres[pair][m] *= wmax * scale;
    }
    if (rc == GF_OK) {
        int ns = 0, na = 0;
        for (int p = 0; p < 36; p++) {
            ss->offset[p] = ns;
            ss->a_offset[p] = na;
            ns += ss->order[p];
            na += ss->order[p] * ss->order[p];
        }
        ss->nstates = ns;
        ss->A = gf_calloc((size_t)(na > 0 ? na : 1), sizeof(double), err);
        ss->B = gf_calloc((size_t)(ns > 0 ? ns : 1), sizeof(double), err);
        ss->C = gf_calloc((size_t)(ns > 0 ? ns : 1), sizeof(double), err);
        if (!ss->A || !ss->B || !ss->C)
            rc = GF_ENOMEM;
        for (int p = 0; p < 36 && rc == GF_OK; p++) {
            int n = ss->order[p];
            if (n == 0)
                continue;
            pole_matrix(P[p], np_pair[p], n, ss->A + ss->a_offset[p], ss->B + ss->offset[p]);
            memcpy(ss->C + ss->offset[p], Cres[p], sizeof(double) * n);
        }
    }
    free(w);
    free(f);
    free(P);
    free(Cres);
    if (rc) {
        gf_radiation_ss_free(&ss);
        return rc;
    }
    /* Matrix passivity: the symmetric part of Re K^(jw) (6x6) positive semi-definite. Checked
     * (not enforced) on 0..4 w_N and log-spaced to 1000 w_N; the smallest eigenvalue relative
     * to the largest diagonal entry is reported. */
    ss->matrix_min_eig = INFINITY;
    for (int v = 0; v < 460; v++) {
        double wv = v < 400 ? 4.0 * wmax * v / 399.0 : 4.0 * wmax * pow(250.0, (v - 399) / 60.0);
        double S[36], dmax = 0.0, ev[6], work[64];
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                S[i * 6 + j] = 0.5 * (creal(gf_radiation_ss_eval(ss, i, j, wv)) + creal(gf_radiation_ss_eval(ss, j, i, wv)));
        for (int i = 0; i < 6; i++)
            dmax = fmax(dmax, S[i * 7]);
        if (!(dmax > 0.0))
            continue;
        int six = 6, lwork = 64, info = 0;
        dsyev_("N", "U", &six, S, &six, ev, work, &lwork, &info, 1, 1);
        if (info == 0)
            ss->matrix_min_eig = fmin(ss->matrix_min_eig, ev[0] / dmax);
    }
    *out = ss;
    return GF_OK;
}

double complex gf_radiation_ss_eval(const gf_radiation_ss *ss, int i, int j, double omega)
{
    int p = i * 6 + j, n = ss->order[p];
    if (n == 0)
        return 0.0;
    const double *A = ss->A + ss->a_offset[p], *B = ss->B + ss->offset[p], *C = ss->C + ss->offset[p];
    /* Block-diagonal: 1x1 real poles and 2x2 pairs [[a, b], [-b, a]]. */
    double complex s = I * omega, sum = 0.0;
    for (int k = 0; k < n;) {
        if (k + 1 < n && A[k * n + k + 1] != 0.0) {
            double a = A[k * n + k], b = A[k * n + k + 1];
            double complex det = (s - a) * (s - a) + b * b;
            /* (sI - A)^-1 [B_k, B_k+1] with (sI - A)^-1 = [[s-a, b], [-b, s-a]] / det */
            double complex x0 = ((s - a) * B[k] + b * B[k + 1]) / det;
            double complex x1 = (-b * B[k] + (s - a) * B[k + 1]) / det;
            sum += C[k] * x0 + C[k + 1] * x1;
            k += 2;
        } else {
            sum += C[k] * B[k] / (s - A[k * n + k]);
            k += 1;
        }
    }
    return sum;
}

double gf_radiation_ss_impulse(const gf_radiation_ss *ss, int i, int j, double t)
{
    int p = i * 6 + j, n = ss->order[p];
    if (n == 0)
        return 0.0;
    const double *A = ss->A + ss->a_offset[p], *B = ss->B + ss->offset[p], *C = ss->C + ss->offset[p];
    double sum = 0.0;
    for (int k = 0; k < n;) {
        if (k + 1 < n && A[k * n + k + 1] != 0.0) {
            double a = A[k * n + k], b = A[k * n + k + 1], e = exp(a * t);
            /* exp(A t) = e^(a t) [[cos bt, sin bt], [-sin bt, cos bt]] */
            double c = cos(b * t), s = sin(b * t);
            double x0 = e * (c * B[k] + s * B[k + 1]), x1 = e * (-s * B[k] + c * B[k + 1]);
            sum += C[k] * x0 + C[k + 1] * x1;
            k += 2;
        } else {
            sum += C[k] * B[k] * exp(A[k * n + k] * t);
            k += 1;
        }
    }
    return sum;
}

/* ---- hydro.h5 -------------------------------------------------------------------------- */

static int write_dataset(hid_t loc, const char *name, int rank, const hsize_t *dims, const double *data,
                         const char *units, const char *desc)
{
    if (H5Lexists(loc, name, H5P_DEFAULT) > 0)
        H5Ldelete(loc, name, H5P_DEFAULT);
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t ds = H5Dcreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (ds < 0) {
        H5Sclose(sp);
        return -1;
    }
    herr_t st = H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    const char *names[2] = {"units", "description"}, *vals[2] = {units, desc};
    for (int a = 0; a < 2; a++) {
        hid_t ty = H5Tcopy(H5T_C_S1);
        H5Tset_size(ty, strlen(vals[a]) + 1);
        hid_t as = H5Screate(H5S_SCALAR);
        hid_t at = H5Acreate2(ds, names[a], ty, as, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(at, ty, vals[a]);
        H5Aclose(at);
        H5Sclose(as);
        H5Tclose(ty);
    }
    H5Dclose(ds);
    H5Sclose(sp);
    return st < 0 ? -1 : 0;
}

static hid_t open_or_create_group(hid_t loc, const char *path)
{
    /* Create intermediate groups as needed. */
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g;
    if (H5Lexists(loc, path, H5P_DEFAULT) > 0)
        g = H5Gopen2(loc, path, H5P_DEFAULT);
    else
        g = H5Gcreate2(loc, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    return g;
}

int gf_radiation_write_h5(const char *path, const gf_hydro *h, const gf_retardation *r,
                          const gf_radiation_ss *ss, gf_error *err)
{
    H5E_auto2_t func;
    void *data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    int rc = GF_OK;
    hid_t file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0) {
        rc = GF_ERROR(err, GF_EIO, "cannot open hydro file %s for writing the radiation memory", path);
        goto out;
    }
    const char *base = "/body1/hydro_coeffs/radiation_damping";
    if (r) {
        char p[256];
        snprintf(p, sizeof p, "%s/impulse_response_fun", base);
        hid_t g = open_or_create_group(file, p);
        double *K = malloc(sizeof(double) * 36 * (size_t)r->nt), *t = malloc(sizeof(double) * (size_t)r->nt);
        if (g < 0 || !K || !t) {
            free(K);
            free(t);
            if (g >= 0)
                H5Gclose(g);
            rc = GF_ERROR(err, GF_EIO, "cannot create %s in %s", p, path);
            goto close;
        }
        for (int it = 0; it < r->nt; it++) {
            t[it] = it * r->dt;
            for (int q = 0; q < 36; q++)
                K[(long)q * r->nt + it] = r->K[(long)it * 36 + q];
        }
        hsize_t dk[3] = {6, 6, (hsize_t)r->nt}, dt[1] = {(hsize_t)r->nt}, dw[1] = {(hsize_t)h->nfreq};
        int bad = write_dataset(g, "K", 3, dk, K, "N/m/s, N/rad/s, N m/m/s, N m/rad/s",
                                "retardation functions K(t) = (2/pi) int B(w) cos(w t) dw, [6][6][Nt]");
        bad |= write_dataset(g, "t", 1, dt, t, "s", "time of the retardation samples");
        bad |= write_dataset(g, "w", 1, dw, h->omega, "rad/s", "frequencies of the B(w) used");
        free(K);
        free(t);
        H5Gclose(g);
        if (bad) {
            rc = GF_ERROR(err, GF_EIO, "cannot write impulse_response_fun into %s", path);
            goto close;
        }
    }
    if (ss) {
        char p[256];
        snprintf(p, sizeof p, "%s/state_space", base);
        hid_t g = open_or_create_group(file, p);
        int n = 1;
        for (int q = 0; q < 36; q++)
            n = ss->order[q] > n ? ss->order[q] : n;
        double *A = calloc((size_t)36 * n * n, sizeof(double)), *B = calloc((size_t)36 * n, sizeof(double));
        double *C = calloc((size_t)36 * n, sizeof(double)), D[36] = {0}, it[36], r2t[36];
        if (g < 0 || !A || !B || !C) {
            free(A);
            free(B);
            free(C);
            if (g >= 0)
                H5Gclose(g);
            rc = GF_ERROR(err, GF_EIO, "cannot create %s in %s", p, path);
            goto close;
        }
        for (int q = 0; q < 36; q++) {
            int o = ss->order[q];
            it[q] = o;
            r2t[q] = 1.0 - ss->fit_error[q] * ss->fit_error[q];
            for (int a = 0; a < o; a++) {
                B[(long)q * n + a] = ss->B[ss->offset[q] + a];
                C[(long)q * n + a] = ss->C[ss->offset[q] + a];
                for (int b = 0; b < o; b++)
                    A[((long)q * n + a) * n + b] = ss->A[ss->a_offset[q] + a * o + b];
            }
        }
        const char *sub[4] = {"A", "B", "C", "D"};
        int bad = 0;
        for (int s = 0; s < 4; s++) {
            hid_t gs = open_or_create_group(g, sub[s]);
            hsize_t d4[4] = {6, 6, (hsize_t)n, (hsize_t)n};
            if (s == 1)
                d4[3] = 1;
            if (s == 2) {
                d4[2] = 1;
                d4[3] = (hsize_t)n;
            }
            const double *data = s == 0 ? A : s == 1 ? B : s == 2 ? C : D;
            bad |= write_dataset(gs, "all", s == 3 ? 2 : 4, d4, data, "SI",
                                 "radiation state space per mode pair (BEMIO layout), zero padded to max order");
            H5Gclose(gs);
        }
        hsize_t d2[2] = {6, 6};
        bad |= write_dataset(g, "it", 2, d2, it, "", "state-space order of each mode pair");
        bad |= write_dataset(g, "r2t", 2, d2, r2t, "", "1 - (relative RMS fit error)^2 of each pair");
        free(A);
        free(B);
        free(C);
        H5Gclose(g);
        if (bad) {
            rc = GF_ERROR(err, GF_EIO, "cannot write state_space into %s", path);
            goto close;
        }
    }
close:
    if (H5Fclose(file) < 0 && rc == GF_OK)
        rc = GF_ERROR(err, GF_EIO, "closing %s failed", path);
out:
    H5Eset_auto2(H5E_DEFAULT, func, data);
    return rc;
}
