/* The radiation state space by relaxed vector fitting of each pair's K^(jw)
 * (radiation_memory.h): the pole basis, least squares, the fit, the order selection and the
 * packing into gf_radiation_ss. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/lapack.h"
#include "solver/td/radiation_internal.h"
#include "solver/td/radiation_memory.h"

/* ---- vector fitting -------------------------------------------------------------------- */


/* Basis values at s for the pole set: phi[col] (complex), n columns. */
void gf_rm_basis(const pole *p, int np, double complex s, double complex *phi)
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

/* A = Q R (rows x cols, column-major, overwritten: R in its upper triangle, Q's Householder
 * reflectors below it and in tau[min(rows, cols)]) by LAPACK's dgeqrf. Returns 0, or -1 (no
 * memory, LAPACK error). */
static int qr_factor(double *a, int rows, int cols, double *tau)
{
    int info = 0, lwork = -1;
    double wq;
    dgeqrf_(&rows, &cols, a, &rows, tau, &wq, &lwork, &info);
    if (info)
        return -1;
    lwork = (int)wq > cols ? (int)wq : (cols > 1 ? cols : 1);
    double *work = malloc(sizeof(double) * (size_t)lwork);
    if (work == NULL)
        return -1;
    dgeqrf_(&rows, &cols, a, &rows, tau, work, &lwork, &info);
    free(work);
    return info ? -1 : 0;
}

/* Least squares min |M x - y| (M rows x cols, row-major) with the columns scaled to unit norm:
 * [M D, y] = Q [R, z] (qr_factor on the matrix with y as one more column, so that its first
 * min(rows, cols) entries are z = Q^T y), R x' = z, x = D x'. Columns whose pivot |R_kk| falls
 * below 1e-13 of the largest are dropped (x = 0 there): the triangular system of the other rows
 * and columns of R is solved (dtrtrs). */
int gf_rm_least_squares(const double *M, const double *y, int rows, int cols, double *x)
{
    const int n = cols < rows ? cols : rows, ncol = cols + 1, nt = ncol < rows ? ncol : rows;
    double *a = malloc(sizeof(double) * (size_t)rows * ncol), *scale = malloc(sizeof(double) * (size_t)cols);
    double *tau = malloc(sizeof(double) * (size_t)nt), *r = malloc(sizeof(double) * ((size_t)n * n + 1));
    double *z = malloc(sizeof(double) * ((size_t)n + 1));
    int *keep = malloc(sizeof(int) * ((size_t)n + 1));
    int rc = -1;
    if (a == NULL || scale == NULL || tau == NULL || r == NULL || z == NULL || keep == NULL)
        goto done;
    for (int c = 0; c < cols; c++) {
        double s = 0.0;
        for (int q = 0; q < rows; q++)
            s += M[(long)q * cols + c] * M[(long)q * cols + c];
        scale[c] = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
        for (int q = 0; q < rows; q++)
            a[(long)c * rows + q] = M[(long)q * cols + c] * scale[c];
    }
    memcpy(a + (long)cols * rows, y, sizeof(double) * rows);
    if (qr_factor(a, rows, ncol, tau))
        goto done;
    double dmax = 0.0;
    for (int k = 0; k < n; k++)
        dmax = fmax(dmax, fabs(a[(long)k * rows + k]));
    int nk = 0;
    for (int k = 0; k < n; k++)
        if (fabs(a[(long)k * rows + k]) > 1e-13 * dmax)
            keep[nk++] = k;
    /* the kept rows and columns of R (column-major nk x nk) and of z */
    for (int c = 0; c < nk; c++) {
        for (int q = 0; q < nk; q++)
            r[(long)c * nk + q] = q <= c ? a[(long)keep[c] * rows + keep[q]] : 0.0;
        z[c] = a[(long)cols * rows + keep[c]];
    }
    if (nk > 0) {
        int one = 1, info = 0;
        dtrtrs_("U", "N", "N", &nk, &one, r, &nk, z, &nk, &info, 1, 1, 1);
        if (info)
            goto done;
    }
    for (int c = 0; c < cols; c++)
        x[c] = 0.0;
    for (int c = 0; c < nk; c++)
        x[keep[c]] = z[c] * scale[keep[c]];
    rc = 0;
done:
    free(a);
    free(scale);
    free(tau);
    free(r);
    free(z);
    free(keep);
    return rc;
}

/* R (cols x cols, column-major, upper triangular) of M = QR (M rows x cols, row-major, rows >= cols):
 * ||M x||^2 = ||R x||^2, the minimal-perturbation norm of the passivity step. */
int gf_rm_qr_triangle(const double *M, int rows, int cols, double *R)
{
    double *a = malloc(sizeof(double) * (size_t)rows * cols), *tau = malloc(sizeof(double) * (size_t)cols);
    int rc = -1;
    if (a != NULL && tau != NULL) {
        for (int c = 0; c < cols; c++)
            for (int q = 0; q < rows; q++)
                a[(long)c * rows + q] = M[(long)q * cols + c];
        rc = qr_factor(a, rows, cols, tau);
    }
    if (rc == 0)
        for (int c = 0; c < cols; c++)
            for (int q = 0; q < cols; q++)
                R[c * cols + q] = q <= c ? a[(long)c * rows + q] : 0.0;
    free(a);
    free(tau);
    return rc;
}


static double complex model_eval(const pair_fit *m, double x)
{
    double complex phi[MAX_ORDER_LIMIT], s = 0.0;
    gf_rm_basis(m->p, m->np, I * x, phi);
    for (int k = 0; k < m->n; k++)
        s += m->c[k] * phi[k];
    return s;
}

/* Residues for fixed poles: least squares on the samples with the exact condition
 * K^(0) = 0 (B(0) = 0 and no static memory force) as a heavily weighted row. */
static int fit_residues(const fit_data *d, pair_fit *m)
{
    int n = m->n, rows = 2 * d->nd + 1;
    double *M = calloc((size_t)rows * n, sizeof(double)), *y = calloc((size_t)rows, sizeof(double));
    double complex phi[MAX_ORDER_LIMIT];
    if (!M || !y) {
        free(M);
        free(y);
        return -1;
    }
    double fnorm = 0.0;
    for (int k = 0; k < d->nd; k++) {
        gf_rm_basis(m->p, m->np, I * d->x[k], phi);
        double sw = sqrt(d->wt[k]);
        for (int q = 0; q < n; q++) {
            M[(long)(2 * k) * n + q] = sw * creal(phi[q]);
            M[(long)(2 * k + 1) * n + q] = sw * cimag(phi[q]);
        }
        y[2 * k] = sw * creal(d->f[k]);
        y[2 * k + 1] = sw * cimag(d->f[k]);
        fnorm += d->wt[k] * creal(d->f[k] * conj(d->f[k]));
    }
    gf_rm_basis(m->p, m->np, 0.0, phi);
    double wz = 1e4 * sqrt(fnorm + 1.0);
    for (int q = 0; q < n; q++)
        M[(long)(2 * d->nd) * n + q] = wz * creal(phi[q]);
    int info = gf_rm_least_squares(M, y, rows, n, m->c);
    free(M);
    free(y);
    return info;
}

/* Relative RMS error of a model on the samples, relative to ref (the RMS the error is judged
 * against: the pair's own for a diagonal pair, see gf_radiation_ss_identify_modes). */
static double fit_rms(const fit_data *d, const pair_fit *m, double ref2)
{
    double num = 0.0;
    for (int k = 0; k < d->nd; k++) {
        double complex e = model_eval(m, d->x[k]) - d->f[k];
        num += d->wt[k] * creal(e * conj(e));
    }
    return ref2 > 0.0 ? sqrt(num / ref2) : 0.0;
}

/* Relaxed vector fitting (Gustavsen & Semlyen 1999; Gustavsen 2006) of order n on the samples:
 * sigma(s) = sum_m ct_m phi_m(s) + dt and sigma K^ = sum_m cs_m phi_m(s) in the least-squares
 * sense, with the relaxed non-triviality condition Re sum_k sigma(j x_k) = nd instead of dt = 1;
 * the zeros of sigma, eig(A - b ct^T / dt), are the next poles, unstable ones flipped into the
 * left half plane. VF_ITER iterations from the same starting poles every time (complex pairs
 * spread logarithmically from the table's first frequency to FIT_BAND w_N, Re = -Im / 100), so that the result is a smooth
 * function of the samples; then the residues (fit_residues). */
#define VF_ITER 20
#define ZETA_MIN 0.05
static int vector_fit(const fit_data *d, int n, double xlo, double xband, pair_fit *m)
{
    int np = n / 2;
    m->n = n;
    for (int k = 0; k < np; k++) {
        double beta = np > 1 ? xlo * pow(xband / xlo, (double)k / (np - 1)) : sqrt(xlo * xband);
        m->p[k].re = -beta / 100.0;
        m->p[k].im = beta;
    }
    int rows = 2 * d->nd + 1, cols = 2 * n + 1;
    double *M = malloc(sizeof(double) * (size_t)rows * cols), *y = malloc(sizeof(double) * rows);
    double *x = malloc(sizeof(double) * cols);
    double *Ap = malloc(sizeof(double) * n * n), *At = malloc(sizeof(double) * n * n), *b = malloc(sizeof(double) * n);
    double *wr = malloc(sizeof(double) * n), *wi = malloc(sizeof(double) * n);
    int lwork = 8 * n + 16;
    double *work = malloc(sizeof(double) * lwork);
    double complex phi[MAX_ORDER_LIMIT];
    int info = 0;
    if (!M || !y || !x || !Ap || !At || !b || !wr || !wi || !work) {
        info = -1;
        goto done;
    }
    double fnorm = 0.0;
    for (int k = 0; k < d->nd; k++)
        fnorm += d->wt[k] * creal(d->f[k] * conj(d->f[k]));
    double beta_row = sqrt(fnorm) / d->nd; /* weight of the relaxation row (Gustavsen 2006) */
    for (int iter = 0; iter < VF_ITER; iter++) {
        memset(M, 0, sizeof(double) * (size_t)rows * cols);
        memset(y, 0, sizeof(double) * rows);
        double *last = M + (long)(2 * d->nd) * cols;
        for (int k = 0; k < d->nd; k++) {
            gf_rm_basis(m->p, m->np = np, I * d->x[k], phi);
            double *r0 = M + (long)(2 * k) * cols, *r1 = r0 + cols, sw = sqrt(d->wt[k]);
            for (int q = 0; q < n; q++) {
                double complex fp = -d->f[k] * phi[q];
                r0[q] = sw * creal(phi[q]);
                r1[q] = sw * cimag(phi[q]);
                r0[n + q] = sw * creal(fp);
                r1[n + q] = sw * cimag(fp);
                last[n + q] += beta_row * creal(phi[q]);
            }
            r0[2 * n] = -sw * creal(d->f[k]);
            r1[2 * n] = -sw * cimag(d->f[k]);
        }
        last[2 * n] = beta_row * d->nd;
        y[2 * d->nd] = beta_row * d->nd;
        info = gf_rm_least_squares(M, y, rows, cols, x);
        if (info)
            goto done;
        double dt = x[2 * n];
        if (fabs(dt) < 1e-8)
            dt = dt < 0.0 ? -1e-8 : 1e-8;
        /* Zeros of sigma = eigenvalues of A - b ct^T / dt. */
        pole_matrix(m->p, np, n, Ap, b);
        for (int r = 0; r < n; r++)
            for (int q = 0; q < n; q++)
                At[q * n + r] = Ap[r * n + q] - b[r] * x[n + q] / dt; /* column-major for dgeev */
        int ldv = 1;
        double dummy;
        dgeev_("N", "N", &n, At, &n, wr, wi, &dummy, &ldv, &dummy, &ldv, work, &lwork, &info, 1, 1);
        if (info)
            goto done;
        /* Complex pairs first (in the order dgeev gives them), then real poles. */
        int q = 0;
        for (int k = 0; k < n; k++) {
            if (wi[k] < 0.0)
                continue;
            /* flip unstable poles into the left half plane, and keep every pole's damping ratio
               at least ZETA_MIN: a lighter one rings longer than the memory of a radiation
               problem lasts (a time-domain run would never reach its steady state) */
            double re = -fabs(wr[k]), mag = hypot(wr[k], wi[k]);
            if (re > -ZETA_MIN * mag)
                re = -ZETA_MIN * mag;
            if (re > -1e-6)
                re = -1e-6;
            m->p[q].re = re;
            m->p[q].im = wi[k] > 0.0 ? wi[k] : 0.0;
            q++;
        }
        np = q;
    }
    m->np = np;
    info = fit_residues(d, m);
done:
    free(M);
    free(y);
    free(x);
    free(Ap);
    free(At);
    free(b);
    free(wr);
    free(wi);
    free(work);
    return info;
}

/* ---- identification -------------------------------------------------------------------- */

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

int gf_radiation_ss_identify(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                             gf_radiation_ss **out, gf_error *err)
{
    return gf_radiation_ss_identify_modes(h, added_mass_inf, tolerance, max_order, 63, out, err);
}

/* The fit grid (normalised x = w / w_N): 0 and the table's frequencies (B's kinks), each
 * interval cut into sub = ceil(FIT_POINTS / nf) equal parts (so the grid is dense where the table
 * is), then FIT_LOG log-spaced points on (1, FIT_FAR], where B is the tail. At the table's
 * frequencies the samples are the table's own K^ = B + j w (A - A_inf), weighted TABLE_WEIGHT x
 * sub (as much as TABLE_WEIGHT intervals of the others), elsewhere the Kramers-Kronig
 * completion of B (ident_alloc): the fit goes through the table, the completion shapes it
 * between the table's points. */
#define FIT_POINTS 160
#define FIT_LOG 30
#define FIT_FAR 20.0
#define TABLE_WEIGHT 3.0 /* weight of a table frequency: this many intervals' worth of the grid's points */
#define FIT_BAND 2.0 /* starting poles of the vector fitting spread over (0, FIT_BAND] */

/* What the identification's steps share: the fit grid, every selected pair's K^ on it and its
 * scale (max |K^_p| on the grid), the B(w) model and the pairs' fits (normalised units until
 * pack_errors). */
typedef struct ident {
    const gf_hydro *h;
    int modes, nd;
    double wmax;             /* w_N, the table's last frequency */
    double *x;               /* [nd] fit grid (x = w / w_N) */
    double complex *F;       /* [36][nd] K^ of each selected pair (physical units) */
    double complex *f;       /* [nd] one pair's K^ / scale (fit_data's samples) */
    double *wt;              /* [nd] weights of the samples: TABLE_WEIGHT x sub at the table's frequencies, else 1 */
    double scale[36];
    b_model bm;
    pair_fit *fits;          /* [36] */
} ident;

/* The fit grid into x (room for ident_alloc's ndmax); returns its size. */
static int fit_grid(const gf_hydro *h, double *x)
{
    int nf = h->nfreq, nd = 0, sub = (FIT_POINTS + nf - 1) / nf;
    double wmax = h->omega[nf - 1];
    for (int f = 0; f < nf; f++) {
        double a = f > 0 ? h->omega[f - 1] / wmax : 0.0, b = h->omega[f] / wmax;
        for (int k = 0; k < sub; k++)
            x[nd++] = a + (b - a) * k / sub;
    }
    x[nd++] = 1.0;
    for (int k = 1; k <= FIT_LOG; k++)
        x[nd++] = pow(FIT_FAR, (double)k / FIT_LOG);
    return nd;
}

static void ident_free(ident *id)
{
    free(id->x);
    free(id->F);
    free(id->f);
    free(id->wt);
    free(id->fits);
    gf_rm_b_model_free(&id->bm);
}

/* The grid, the B(w) model and the physical K^ of every pair of the selected modes on the grid,
 * with the scales. */
static int ident_alloc(ident *id, const gf_hydro *h, int modes, gf_error *err)
{
    memset(id, 0, sizeof *id);
    int nf = h->nfreq;
    id->h = h;
    id->modes = modes;
    id->wmax = h->omega[nf - 1];
    int sub = (FIT_POINTS + nf - 1) / nf, ndmax = sub * nf + 1 + FIT_LOG;
    id->x = gf_malloc((size_t)ndmax, sizeof(double), err);
    id->F = gf_malloc((size_t)ndmax * 36, sizeof(double complex), err);
    id->fits = gf_calloc(36, sizeof *id->fits, err);
    if (!id->x || !id->F || !id->fits || gf_rm_b_model_build(h, &id->bm, 0, err)) {
        ident_free(id);
        return err ? err->code : GF_ENOMEM;
    }
    const int nd = id->nd = fit_grid(h, id->x);
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6;
        if (!(modes & (1 << i)) || !(modes & (1 << j)))
            continue;
        for (int k = 0; k < nd; k++) {
            int f = k % sub == 0 ? k / sub - 1 : -1; /* the grid point of table frequency f */
            if (f >= 0 && f < nf) { /* the table's own K^ (its B made passive: the model's at w_f) */
                double w = h->omega[f];
                id->F[(long)p * nd + k] = creal(gf_rm_b_model_response(&id->bm, p, w)) +
                                          I * w * (h->added_mass[gf_hydro_ij(f, i, j)] - id->bm.ainf[p]);
            } else
                id->F[(long)p * nd + k] = gf_rm_b_model_response(&id->bm, p, id->x[k] * id->wmax);
            id->scale[p] = fmax(id->scale[p], cabs(id->F[(long)p * nd + k]));
        }
    }
    id->f = gf_malloc((size_t)nd, sizeof(double complex), err);
    id->wt = gf_malloc((size_t)nd, sizeof(double), err);
    if (id->f == NULL || id->wt == NULL) {
        ident_free(id);
        return GF_ENOMEM;
    }
    for (int k = 0; k < nd; k++)
        id->wt[k] = k % sub == 0 && k / sub >= 1 && k / sub <= nf ? TABLE_WEIGHT * sub : 1.0;
    return GF_OK;
}

/* The order of one pair and its fit (id->fits[pair], order 0 when there is no memory or the
 * pair is within the tolerance of the matrix): the smallest even order up to max_order whose
 * error is within the tolerance and, for a diagonal pair, passive after the residue
 * perturbation; else the best one seen. */
static int fit_pair(ident *id, int pair, double tolerance, int max_order, gf_error *err)
{
    const int i = pair / 6, j = pair % 6, nd = id->nd;
    const double *scale = id->scale;
    double sd = sqrt(scale[i * 7] * scale[j * 7]);
    if (!(scale[pair] > 0.0) || !(sd > 0.0))
        return GF_OK; /* a mode not solved, or no memory for the pair */
    /* The error is judged against ref2 = sum_k |K^_ii||K^_jj| (normalised by this pair's
     * scale): for a diagonal pair its own RMS, for a coupling the geometric mean of its two
     * diagonal responses, i.e. relative to what it adds to the 6x6 matrix. */
    double ref2 = 0.0, own2 = 0.0;
    for (int k = 0; k < nd; k++) {
        id->f[k] = id->F[(long)pair * nd + k] / scale[pair];
        own2 += id->wt[k] * creal(id->f[k] * conj(id->f[k]));
        ref2 += id->wt[k] * cabs(id->F[(long)(i * 7) * nd + k]) * cabs(id->F[(long)(j * 7) * nd + k]) /
                (scale[pair] * scale[pair]);
    }
    fit_data d = {nd, id->x, id->f, id->wt};
    /* order 0 when the pair itself is within the tolerance of the matrix */
    if (sqrt(own2 / ref2) <= tolerance)
        return GF_OK;
    pair_fit best = {0};
    double best_e = INFINITY;
    int best_passive = 0;
    for (int n = 2; n <= max_order; n += 2) {
        pair_fit cand = {0};
        if (vector_fit(&d, n, fmax(id->h->omega[0] / id->wmax, 1e-3), FIT_BAND, &cand))
            continue;
        int passive = 1;
        if (i == j) {
            block_pair bp = {0};
            int prc = gf_rm_block_pair_init(&bp, 0, 0, &cand, 1.0, &d);
            if (prc == 0) {
                double lm = gf_rm_enforce_diagonal_passivity(&bp, 1, 1, &prc);
                passive = lm >= -1e-9;
            }
            gf_rm_block_pair_free(&bp);
            if (prc)
                continue;
        }
        double e = fit_rms(&d, &cand, ref2);
        /* the smallest order within the tolerance (passive); else the best one seen */
        if (best.n == 0 || (passive && !best_passive) || (passive == best_passive && e < best_e)) {
            best = cand;
            best_e = e;
            best_passive = passive;
        }
        if (e <= tolerance && passive)
            break;
    }
    if (best.n == 0)
        return GF_ERROR(err, GF_ENUMERIC, "state-space fit of radiation pair (%d, %d) failed (LAPACK)", i + 1, j + 1);
    id->fits[pair] = best;
    return GF_OK;
}

/* Matrix passivity, per block of coupled modes (the connected components of the pairs with
 * memory among the selected modes that have damping): an uncoupled mode is a block of its
 * own, already passive, and is not perturbed for its neighbours' sake. Sets
 * ss->matrix_min_eig. */
static int block_passivity(ident *id, gf_radiation_ss *ss, gf_error *err)
{
    const pair_fit *fits = id->fits;
    const int nd = id->nd;
    int comp[6], ncomp = 0, rc = GF_OK;
    for (int i = 0; i < 6; i++)
        comp[i] = (id->modes & (1 << i)) && fits[i * 7].n > 0 && id->bm.present[i] ? -1 : -2;
    for (int i = 0; i < 6; i++) {
        if (comp[i] != -1)
            continue;
        comp[i] = ncomp;
        for (int changed = 1; changed;) {
            changed = 0;
            for (int a = 0; a < 6; a++)
                for (int b = 0; b < 6; b++)
                    if (comp[a] == ncomp && comp[b] == -1 && (fits[a * 6 + b].n > 0 || fits[b * 6 + a].n > 0)) {
                        comp[b] = ncomp;
                        changed = 1;
                    }
        }
        ncomp++;
    }
    ss->matrix_min_eig = INFINITY;
    for (int cblk = 0; cblk < ncomp && rc == GF_OK; cblk++) {
        int idx[6], nm = 0;
        for (int i = 0; i < 6; i++)
            if (comp[i] == cblk)
                idx[nm++] = i;
        block_pair bp[36];
        int npair = 0, prc = 0;
        memset(bp, 0, sizeof bp);
        for (int a = 0; a < nm && prc == 0; a++)
            for (int b = 0; b < nm && prc == 0; b++) {
                int p = idx[a] * 6 + idx[b];
                if (fits[p].n == 0)
                    continue;
                for (int k = 0; k < nd; k++)
                    id->f[k] = id->F[(long)p * nd + k] / id->scale[p];
                fit_data d = {nd, id->x, id->f, id->wt};
                prc = gf_rm_block_pair_init(&bp[npair], a, b, &id->fits[p],
                                            id->scale[p] / sqrt(id->scale[idx[a] * 7] * id->scale[idx[b] * 7]), &d);
                npair++;
            }
        double lm = prc ? NAN : gf_rm_enforce_block_passivity(bp, npair, nm, &prc);
        for (int q = 0; q < npair; q++)
            gf_rm_block_pair_free(&bp[q]);
        if (prc)
            rc = GF_ERROR(err, GF_ENOMEM, "state-space passivity of the radiation matrix: out of memory");
        ss->matrix_min_eig = fmin(ss->matrix_min_eig, lm);
    }
    if (ncomp == 0)
        ss->matrix_min_eig = 0.0;
    return rc;
}

/* One pair's order and errors into ss (fit_error on the grid, table_error against the table's
 * own A and B, min_real and passive for a diagonal pair), then its fit in physical units
 * (poles x w_N, residues x w_N x scale). */
static void pair_errors(ident *id, const double *added_mass_inf, int pair, gf_radiation_ss *ss)
{
    const gf_hydro *h = id->h;
    const int i = pair / 6, j = pair % 6, nd = id->nd;
    const double wmax = id->wmax, scale = id->scale[pair];
    const double complex *F = id->F;
    pair_fit *pf = &id->fits[pair];
    ss->order[pair] = pf->n;
    if (pf->n == 0) {
        ss->fit_error[pair] = 0.0;
        return;
    }
    double num = 0.0, ref2 = 0.0;
    for (int k = 0; k < nd; k++) {
        double complex e = scale * model_eval(pf, id->x[k]) - F[(long)pair * nd + k];
        num += id->wt[k] * creal(e * conj(e));
        ref2 += id->wt[k] * cabs(F[(long)(i * 7) * nd + k]) * cabs(F[(long)(j * 7) * nd + k]);
    }
    ss->fit_error[pair] = sqrt(num / ref2);
    /* against the table's own A and B at its frequencies */
    double tn = 0.0, td = 0.0;
    for (int q = 0; q < h->nfreq; q++) {
        double wq = h->omega[q];
        double complex kt = h->damping[gf_hydro_ij(q, i, j)] +
                            I * wq * (h->added_mass[gf_hydro_ij(q, i, j)] - added_mass_inf[pair]);
        double complex ki = h->damping[gf_hydro_ij(q, i, i)] +
                            I * wq * (h->added_mass[gf_hydro_ij(q, i, i)] - added_mass_inf[i * 7]);
        double complex kj = h->damping[gf_hydro_ij(q, j, j)] +
                            I * wq * (h->added_mass[gf_hydro_ij(q, j, j)] - added_mass_inf[j * 7]);
        double complex e = scale * model_eval(pf, wq / wmax) - kt;
        tn += creal(e * conj(e));
        td += cabs(ki) * cabs(kj);
    }
    ss->table_error[pair] = td > 0.0 ? sqrt(tn / td) : 0.0;
    if (i == j) {
        double mr = INFINITY;
        for (int v = 0; v < NGRID; v++)
            mr = fmin(mr, creal(model_eval(pf, check_x(v))));
        ss->min_real[pair] = mr;
        if (mr < -1e-9)
            ss->passive = 0;
    }
    for (int k = 0; k < pf->np; k++) {
        pf->p[k].re *= wmax;
        pf->p[k].im *= wmax;
    }
    for (int k = 0; k < pf->n; k++)
        pf->c[k] *= wmax * scale;
}

/* The fits (physical units, ss->order set) as the state space's A, B, C. */
static int pack_state_space(const pair_fit *fits, gf_radiation_ss *ss, gf_error *err)
{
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
        return GF_ENOMEM;
    for (int p = 0; p < 36; p++) {
        int n = ss->order[p];
        if (n == 0)
            continue;
        pole_matrix(fits[p].p, fits[p].np, n, ss->A + ss->a_offset[p], ss->B + ss->offset[p]);
        memcpy(ss->C + ss->offset[p], fits[p].c, sizeof(double) * n);
    }
    return GF_OK;
}

int gf_radiation_ss_identify_modes(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                                   int modes, gf_radiation_ss **out, gf_error *err)
{
    *out = NULL;
    int rc = gf_rm_check_table(h, err);
    if (rc)
        return rc;
    if (!(tolerance > 0.0 && tolerance < 1.0))
        return GF_ERROR(err, GF_EINVAL, "state-space fit tolerance must be in (0, 1) (got %g)", tolerance);
    if (max_order < 2 || max_order > MAX_ORDER_LIMIT)
        return GF_ERROR(err, GF_EINVAL, "state-space max order must be in 2..%d (got %d)", MAX_ORDER_LIMIT,
                        max_order);
    gf_radiation_ss *ss = gf_calloc(1, sizeof *ss, err);
    if (ss == NULL)
        return GF_ENOMEM;
    ident id;
    rc = ident_alloc(&id, h, modes, err);
    if (rc) {
        free(ss);
        return rc;
    }
    ss->tolerance = tolerance;
    ss->passive = 1;
    ss->table_min_eig = id.bm.table_min_eig;
    ss->table_min_eig_omega = id.bm.table_min_eig_omega;
    for (int pair = 0; pair < 36 && rc == GF_OK; pair++)
        rc = fit_pair(&id, pair, tolerance, max_order, err);
    if (rc == GF_OK)
        rc = block_passivity(&id, ss, err);
    for (int pair = 0; pair < 36 && rc == GF_OK; pair++)
        pair_errors(&id, added_mass_inf, pair, ss);
    if (rc == GF_OK)
        rc = pack_state_space(id.fits, ss, err);
    ident_free(&id);
    if (rc) {
        gf_radiation_ss_free(&ss);
        return rc;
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
