#include "solver/td/radiation_memory.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/lapack.h"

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

/* ---- the B(w) both radiation memories use ------------------------------------------------ */

void gf_retardation_free(gf_retardation **pr)
{
    if (pr == NULL || *pr == NULL)
        return;
    free((*pr)->K);
    free(*pr);
    *pr = NULL;
}

/* Tail exponent of a diagonal pair p from its last three table points (0: no tail). */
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
    if (!(b[0] > 0.0 && b[1] > 0.0 && b[2] > 0.0))
        return 0.0;
    /* Least-squares slope of log B against log w. */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int q = 0; q < 3; q++) {
        double x = log(w[q]), y = log(b[q]);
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

/* The nodes of B(w): 0, the table, then the tail's geometric grid up to TAIL_EXTENT w_N. */
#define TAIL_RATIO 1.02
#define TAIL_EXTENT 200.0

typedef struct b_model {
    int nw;            /* number of nodes */
    double *w;         /* [nw] node frequencies (rad/s): 0, the table, the tail */
    double *B;         /* [nw][36] B_ij at the nodes (piecewise linear between them, 0 beyond) */
    double *slope;     /* [nw][36] slope of the segment starting at each node (0 for the last) */
    double tail_n[36]; /* [6][6] tail exponents */
    int present[6];    /* mode has radiation damping (see passive_damping) */
} b_model;

static void b_model_free(b_model *m)
{
    free(m->w);
    free(m->B);
    free(m->slope);
    memset(m, 0, sizeof *m);
}

/* B_ij(w): the table, B(0) = 0 below its first frequency, and beyond w_N the tail
 *     B_ij(w) = B_ij(w_N) (w_N / w)^((n_i + n_j) / 2)
 * with n_i the diagonal exponents (tail_exponent): B(w) = D(w) B(w_N) D(w), D = diag((w_N / w)^(n_i / 2)),
 * a congruence, so the tail of a positive semi-definite B(w_N) stays positive semi-definite
 * (the 6x6 radiation damping stays passive). A mode without a diagonal tail gives its
 * couplings none. */
/* A table's B(w) is positive semi-definite in exact theory (the energy radiated, Newman 1977
 * sec. 6.18); a BEM table can miss that by its discretisation error (the tug's 11-period
 * table: smallest eigenvalue -1.8 % of the diagonal at 3.31 rad/s). The symmetric part of
 * D B D (D = diag(1 / sqrt(B_ii)), the unit-free matrix) is projected onto the positive
 * semi-definite cone (negative eigenvalues set to zero: the nearest such matrix in the
 * Frobenius norm), the antisymmetric part kept; a table that is passive is left unchanged
 * (to rounding). Modes without damping (B_ii <= 0 here, or a table-wide B_ii below 1e-6 of the
 * largest mode's in units made comparable by L = volume^(1/3): yaw of an axisymmetric body,
 * whose 1e-17 is rounding) are left out of the projection. */
static void passive_damping(double *B, const int *present)
{
    int idx[6], n = 0;
    for (int i = 0; i < 6; i++)
        if (present[i] && B[i * 7] > 0.0)
            idx[n++] = i;
    if (n < 2)
        return;
    double S[36], d[6], ev[6], work[128];
    for (int a = 0; a < n; a++)
        d[a] = 1.0 / sqrt(B[idx[a] * 7]);
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            S[b * n + a] = 0.5 * (B[idx[a] * 6 + idx[b]] + B[idx[b] * 6 + idx[a]]) * d[a] * d[b];
    int lwork = 128, info = 0;
    dsyev_("V", "U", &n, S, &n, ev, work, &lwork, &info, 1, 1);
    if (info != 0 || ev[0] >= 0.0)
        return;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            double corr = 0.0; /* - sum over negative eigenvalues of ev v v^T */
            for (int k = 0; k < n && ev[k] < 0.0; k++)
                corr -= ev[k] * S[k * n + a] * S[k * n + b];
            B[idx[a] * 6 + idx[b]] += corr / (d[a] * d[b]);
        }
}

static int b_model_build(const gf_hydro *h, b_model *m, gf_error *err)
{
    memset(m, 0, sizeof *m);
    int nf = h->nfreq;
    int ntail = (int)ceil(log(TAIL_EXTENT) / log(TAIL_RATIO));
    int n = 1 + nf + ntail;
    m->nw = n;
    m->w = gf_malloc((size_t)n, sizeof(double), err);
    m->B = gf_calloc((size_t)n * 36, sizeof(double), err);
    m->slope = gf_calloc((size_t)n * 36, sizeof(double), err);
    if (!m->w || !m->B || !m->slope) {
        b_model_free(m);
        return GF_ENOMEM;
    }
    double ndiag[6];
    for (int i = 0; i < 6; i++)
        ndiag[i] = tail_exponent(h, i * 7);
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6;
        m->tail_n[p] = ndiag[i] > 0.0 && ndiag[j] > 0.0 ? 0.5 * (ndiag[i] + ndiag[j]) : 0.0;
    }
    double L = h->volume > 0.0 ? cbrt(h->volume) : 1.0, bmax[6] = {0}, ball = 0.0;
    for (int i = 0; i < 6; i++) {
        for (int f = 0; f < nf; f++)
            bmax[i] = fmax(bmax[i], h->damping[gf_hydro_ij(f, i, i)]);
        bmax[i] /= i < 3 ? 1.0 : L * L;
        ball = fmax(ball, bmax[i]);
    }
    for (int i = 0; i < 6; i++)
        m->present[i] = bmax[i] > 1e-6 * ball;
    double wn = h->omega[nf - 1];
    m->w[0] = 0.0;
    for (int f = 0; f < nf; f++) {
        m->w[1 + f] = h->omega[f];
        memcpy(m->B + (long)(1 + f) * 36, h->damping + gf_hydro_ij(f, 0, 0), sizeof(double) * 36);
        passive_damping(m->B + (long)(1 + f) * 36, m->present);
    }
    for (int q = 1; q <= ntail; q++) {
        double wq = wn * pow(TAIL_RATIO, q);
        m->w[nf + q] = wq;
        for (int p = 0; p < 36; p++)
            m->B[(long)(nf + q) * 36 + p] =
                m->tail_n[p] > 0.0 ? m->B[(long)nf * 36 + p] * pow(wn / wq, m->tail_n[p]) : 0.0;
    }
    for (int q = 0; q + 1 < n; q++)
        for (int p = 0; p < 36; p++)
            m->slope[(long)q * 36 + p] =
                (m->B[(long)(q + 1) * 36 + p] - m->B[(long)q * 36 + p]) / (m->w[q + 1] - m->w[q]);
    return GF_OK;
}

/* K^_p(jw) = B(w) + j w (A(w) - A_inf) of the model's B, with A from Kramers-Kronig
 * (exp(+i w t)):  A(w) - A_inf = (2/pi) PV int_0^inf B(u) / (u^2 - w^2) du,
 * the causal completion of B that K(t) of (1) also is. For B linear on each segment
 * [u_m, u_m+1] the integral is exact: with c(w) the segment's line,
 *     w int B / (u^2 - w^2) du = (1/2) [c(w) ln|u - w| - c(-w) ln(u + w)]
 * summed by nodes, where the logarithm at a node u_m = w cancels between its two segments
 * (continuity of B): the node's coefficient is (s_m-1 - s_m)(w - u_m) + jump, which
 * vanishes there. */
static double complex b_model_response(const b_model *m, int p, double w)
{
    int L = m->nw - 1;
    const double *u = m->w;
    double re = 0.0;
    if (w <= u[L]) {
        int lo = 0, hi = L;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (u[mid] <= w)
                lo = mid;
            else
                hi = mid;
        }
        re = m->B[(long)lo * 36 + p] + m->slope[(long)lo * 36 + p] * (w - u[lo]);
    }
    if (w == 0.0)
        return re;
    double im = 0.0;
    for (int q = 0; q <= L; q++) {
        double sl = q > 0 ? m->slope[(long)(q - 1) * 36 + p] : 0.0, sr = q < L ? m->slope[(long)q * 36 + p] : 0.0;
        double bq = m->B[(long)q * 36 + p];
        double jump = (q > 0 ? bq : 0.0) - (q < L ? bq : 0.0); /* B(u_q-) - B(u_q+) */
        double P = (sl - sr) * (w - u[q]) + jump, Q = (sl - sr) * (w + u[q]) - jump;
        double d = fabs(u[q] - w);
        if (P != 0.0 && d > 0.0)
            im += P * log(d);
        if (Q != 0.0)
            im += Q * log(u[q] + w);
    }
    return re + I * im / M_PI;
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

int gf_radiation_response(const gf_hydro *h, int i, int j, int n, const double *omega, double complex *K,
                          gf_error *err)
{
    int rc = check_table(h, err);
    if (rc)
        return rc;
    if (i < 0 || i > 5 || j < 0 || j > 5 || n < 0 || (n > 0 && (omega == NULL || K == NULL)))
        return GF_ERROR(err, GF_EINVAL, "radiation response: modes (%d, %d) must be in 1..6 and the arrays given",
                        i + 1, j + 1);
    b_model m;
    if (b_model_build(h, &m, err))
        return err ? err->code : GF_ENOMEM;
    for (int k = 0; k < n; k++)
        K[k] = b_model_response(&m, i * 6 + j, fabs(omega[k]));
    b_model_free(&m);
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
    b_model m = {0};
    if (r->K == NULL || b_model_build(h, &m, err)) {
        gf_retardation_free(&r);
        return err ? err->code : GF_ENOMEM;
    }
    memcpy(r->tail_n, m.tail_n, sizeof r->tail_n);
    int nw = m.nw;
    const double *w = m.w, *Bg = m.B;
    double *cs = gf_malloc((size_t)nw * 2, sizeof(double), err);
    if (cs == NULL) {
        b_model_free(&m);
        gf_retardation_free(&r);
        return GF_ENOMEM;
    }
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
    free(cs);
    b_model_free(&m);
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
static int least_squares(const double *M, const double *y, int rows, int cols, double *x)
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
static int qr_triangle(const double *M, int rows, int cols, double *R)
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

/* Samples of one pair's K^ in normalised units: frequency x = w / w_N, value K^ / scale. */
typedef struct fit_data {
    int nd;                  /* number of samples */
    const double *x;         /* [nd] normalised frequencies */
    const double complex *f; /* [nd] normalised values */
} fit_data;

/* One pair's rational model in normalised units: K^(j x) = sum_m c_m phi_m(j x). */
#define MAX_ORDER_LIMIT 20
typedef struct pair_fit {
    int n, np;                   /* states; poles (real ones and complex pairs) */
    pole p[MAX_ORDER_LIMIT];     /* [np] poles (normalised by w_N) */
    double c[MAX_ORDER_LIMIT];   /* [n] residues of the real basis */
} pair_fit;

static double complex model_eval(const pair_fit *m, double x)
{
    double complex phi[MAX_ORDER_LIMIT], s = 0.0;
    basis(m->p, m->np, I * x, phi);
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
        basis(m->p, m->np, I * d->x[k], phi);
        for (int q = 0; q < n; q++) {
            M[(long)(2 * k) * n + q] = creal(phi[q]);
            M[(long)(2 * k + 1) * n + q] = cimag(phi[q]);
        }
        y[2 * k] = creal(d->f[k]);
        y[2 * k + 1] = cimag(d->f[k]);
        fnorm += creal(d->f[k] * conj(d->f[k]));
    }
    basis(m->p, m->np, 0.0, phi);
    double wz = 1e4 * sqrt(fnorm + 1.0);
    for (int q = 0; q < n; q++)
        M[(long)(2 * d->nd) * n + q] = wz * creal(phi[q]);
    int info = least_squares(M, y, rows, n, m->c);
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
        num += creal(e * conj(e));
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
        fnorm += creal(d->f[k] * conj(d->f[k]));
    double beta_row = sqrt(fnorm) / d->nd; /* weight of the relaxation row (Gustavsen 2006) */
    for (int iter = 0; iter < VF_ITER; iter++) {
        memset(M, 0, sizeof(double) * (size_t)rows * cols);
        memset(y, 0, sizeof(double) * rows);
        double *last = M + (long)(2 * d->nd) * cols;
        for (int k = 0; k < d->nd; k++) {
            basis(m->p, m->np = np, I * d->x[k], phi);
            double *r0 = M + (long)(2 * k) * cols, *r1 = r0 + cols;
            for (int q = 0; q < n; q++) {
                double complex fp = -d->f[k] * phi[q];
                r0[q] = creal(phi[q]);
                r1[q] = cimag(phi[q]);
                r0[n + q] = creal(fp);
                r1[n + q] = cimag(fp);
                last[n + q] += beta_row * creal(phi[q]);
            }
            r0[2 * n] = -creal(d->f[k]);
            r1[2 * n] = -cimag(d->f[k]);
        }
        last[2 * n] = beta_row * d->nd;
        y[2 * d->nd] = beta_row * d->nd;
        info = least_squares(M, y, rows, cols, x);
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
            double re = -fabs(wr[k]); /* flip unstable poles into the left half plane */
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

/* ---- passivity of the 6x6 matrix ------------------------------------------------------- */

/* Check grid (normalised x = w / w_N): 4000 points on 0..4 and 200 log-spaced on 4..1000 (fine
 * enough for the lightly damped poles of the fits, width |Re p| down to about 1e-3). */
enum { NCHECK = 4000, NFAR = 200, NGRID = NCHECK + NFAR, NCONS = NGRID, NPASS = 30 };
#define WMAX 1e6 /* largest weight of a constraint row in enforce_diagonal_passivity */

static double check_x(int v) { return v < NCHECK ? 4.0 * v / (NCHECK - 1) : 4.0 * pow(250.0, (v - NCHECK + 1.0) / NFAR); }

/* The pairs of a block of modes and what the passivity step needs of each. */
typedef struct block_pair {
    int i, j;            /* row and column of the pair in the block (0..nm-1) */
    pair_fit *m;         /* its model (residues changed in place) */
    double g;            /* scale_ij / sqrt(scale_ii scale_jj): entry of the normalised matrix */
    double *R;           /* [n x n] triangle of the samples' basis matrix, column-major (||R dc|| = ||dK^|| on the samples) */
    double *reb;         /* [NGRID][n] Re phi_m(j x_v) on the check grid */
    int col;             /* first unknown of the pair in the stacked least-squares problem */
} block_pair;

/* Normalised, symmetrised Re K^ of the block at check point v: S_ab = (g Re K^_ab + g Re K^_ba) / 2. */
static void block_matrix(const block_pair *bp, int npair, int nm, int v, double *S)
{
    memset(S, 0, sizeof(double) * nm * nm);
    for (int q = 0; q < npair; q++) {
        const block_pair *b = bp + q;
        double re = 0.0;
        for (int k = 0; k < b->m->n; k++)
            re += b->m->c[k] * b->reb[(long)v * b->m->n + k];
        S[b->i * nm + b->j] += 0.5 * b->g * re;
        S[b->j * nm + b->i] += 0.5 * b->g * re;
    }
}

/* Smallest eigenvalue (and its vector u, may be NULL) of the symmetric nm x nm matrix S. */
static double min_eig(const double *S, int nm, double *u)
{
    double a[36], ev[6], work[128];
    memcpy(a, S, sizeof(double) * nm * nm);
    int lwork = 128, info = 0;
    dsyev_(u ? "V" : "N", "U", &nm, a, &nm, ev, work, &lwork, &info, 1, 1);
    if (info)
        return NAN;
    if (u)
        for (int k = 0; k < nm; k++)
            u[k] = a[k]; /* first column (column-major) */
    return ev[0];
}

/* Residue perturbation (Gustavsen & Semlyen 2001, linearised): with the poles fixed, the
 * residues c of the block's pairs change as little as possible in the samples' norm,
 * sum_pairs ||R (c - c0)||^2, subject to u_v^T S(x_v; c) u_v = 1e-6 at every check
 * point x_v where the smallest eigenvalue of S (block_matrix) is negative, u_v its
 * eigenvector (rows linear in c, scaled to unit norm before their weight); a point still violating on the next pass gets twice its weight (at most WMAX); K^(0) = 0 is
 * kept by a heavy row per pair. The least violating residues of at most NPASS passes are
 * kept. Returns the smallest eigenvalue on the grid (>= -1e-9: done). Used on one-mode
 * blocks (the diagonal condition Re K^_ii >= 0) in the order selection, where it is robust and
 * fast; the matrix of coupled modes is done by enforce_block_passivity below. */
static double enforce_diagonal_passivity(block_pair *bp, int npair, int nm, int *rc)
{
    int ncol = 0;
    for (int q = 0; q < npair; q++) {
        bp[q].col = ncol;
        ncol += bp[q].m->n;
    }
    double *c0 = malloc(sizeof(double) * ncol);
    double *wg = malloc(sizeof(double) * NCONS), *lam = malloc(sizeof(double) * NGRID);
    int *iv = malloc(sizeof(int) * NCONS);
    int rows_max = ncol + npair + NCONS;
    double *M = malloc(sizeof(double) * (size_t)rows_max * ncol), *y = malloc(sizeof(double) * rows_max);
    double *sol = malloc(sizeof(double) * ncol), *cbest = malloc(sizeof(double) * ncol);
    double S[36], u[6];
    double lmin = NAN;
    *rc = 0;
    if (!c0 || !wg || !lam || !iv || !M || !y || !sol || !cbest) {
        *rc = -1;
        goto done;
    }
    for (int q = 0; q < npair; q++)
        memcpy(c0 + bp[q].col, bp[q].m->c, sizeof(double) * bp[q].m->n);
    int nv = 0;
    const double tol = -1e-9;
    double lbest = -INFINITY;
    int pbest = 0;
    for (int pass = 0; pass <= NPASS; pass++) {
        lmin = INFINITY;
        for (int v = 0; v < NGRID; v++) {
            block_matrix(bp, npair, nm, v, S);
            lam[v] = min_eig(S, nm, NULL);
            lmin = fmin(lmin, lam[v]);
        }
        /* keep the least violating residues; stop when passive, out of passes, or when the best
         * has not improved for 12 passes */
        if (lmin > lbest) {
            lbest = lmin;
            pbest = pass;
            for (int q = 0; q < npair; q++)
                memcpy(cbest + bp[q].col, bp[q].m->c, sizeof(double) * bp[q].m->n);
        }
        if (lmin >= tol || pass == NPASS || pass - pbest >= 12)
            break;
        /* every violating point: a new row, or twice the weight of the row already there */
        for (int v = 0; v < NGRID; v++) {
            if (!(lam[v] < tol))
                continue;
            int found = -1;
            for (int k = 0; k < nv; k++)
                if (iv[k] == v)
                    found = k;
            if (found >= 0)
                wg[found] = fmin(2.0 * wg[found], WMAX);
            else if (nv < NCONS) {
                iv[nv] = v;
                wg[nv] = 1.0;
                nv++;
            }
        }
        /* Stacked problem: [R blocks; K^(0) rows; constraint rows] c = [R c0; 0; w 1e-6]. */
        int rows = 0;
        memset(M, 0, sizeof(double) * (size_t)rows_max * ncol);
        for (int q = 0; q < npair; q++) {
            int n = bp[q].m->n, c = bp[q].col;
            for (int r = 0; r < n; r++, rows++) {
                double t = 0.0;
                for (int k = 0; k < n; k++) {
                    M[(long)rows * ncol + c + k] = bp[q].R[k * n + r];
                    t += bp[q].R[k * n + r] * c0[c + k];
                }
                y[rows] = t;
            }
        }
        for (int q = 0; q < npair; q++, rows++) {
            pair_fit *m = bp[q].m;
            double complex phi[MAX_ORDER_LIMIT];
            basis(m->p, m->np, 0.0, phi);
            double rn = 0.0;
            for (int r = 0; r < m->n; r++)
                rn += bp[q].R[r * m->n + r] * bp[q].R[r * m->n + r];
            double wz = 1e4 * sqrt(rn);
            for (int k = 0; k < m->n; k++)
                M[(long)rows * ncol + bp[q].col + k] = wz * creal(phi[k]);
            y[rows] = 0.0;
        }
        for (int k = 0; k < nv; k++, rows++) {
            int v = iv[k];
            block_matrix(bp, npair, nm, v, S);
            min_eig(S, nm, u);
            double *row = M + (long)rows * ncol, norm = 0.0;
            for (int q = 0; q < npair; q++) {
                double f = u[bp[q].i] * u[bp[q].j] * bp[q].g;
                for (int m = 0; m < bp[q].m->n; m++) {
                    row[bp[q].col + m] = f * bp[q].reb[(long)v * bp[q].m->n + m];
                    norm += row[bp[q].col + m] * row[bp[q].col + m];
                }
            }
            norm = norm > 0.0 ? wg[k] / sqrt(norm) : 0.0;
            for (int m = 0; m < ncol; m++)
                row[m] *= norm;
            y[rows] = norm * 1e-6;
        }
        if (least_squares(M, y, rows, ncol, sol)) {
            *rc = -1;
            goto done;
        }
        for (int q = 0; q < npair; q++)
            memcpy(bp[q].m->c, sol + bp[q].col, sizeof(double) * bp[q].m->n);
    }
    if (lbest > lmin) {
        lmin = lbest;
        for (int q = 0; q < npair; q++)
            memcpy(bp[q].m->c, cbest + bp[q].col, sizeof(double) * bp[q].m->n);
    }
done:
    free(c0);
    free(wg);
    free(lam);
    free(iv);
    free(M);
    free(y);
    free(sol);
    free(cbest);
    return lmin;
}

/* The smallest change of the block's residues, in the samples' norm, that meets linear
 * conditions on them:  min sum_pairs ||R (c - c0)||^2  s.t.  a_k^T c >= b_k (or = b_k when
 * eq[k]). In z = R (c - c0) it is the projection of 0 onto a polyhedron, solved by Hildreth's
 * dual coordinate ascent (Hildreth 1957; Luenberger, Linear and Nonlinear Programming,
 * sec. 14.6), which converges for any feasible set; at most QP_SWEEPS sweeps. A is
 * [ncons][ncol] (overwritten by R^-T a_k). */
#define QP_SWEEPS 3000
/* g <- R^-T g and z <- R^-1 z, pair by pair (each pair's R of its own unknowns). */
static void block_solve_rt(const block_pair *bp, int npair, double *g)
{
    const int one = 1;
    for (int q = 0; q < npair; q++)
        dtrsv_("U", "T", "N", &bp[q].m->n, bp[q].R, &bp[q].m->n, g + bp[q].col, &one, 1, 1, 1);
}

static void block_solve_r(const block_pair *bp, int npair, double *z)
{
    const int one = 1;
    for (int q = 0; q < npair; q++)
        dtrsv_("U", "N", "N", &bp[q].m->n, bp[q].R, &bp[q].m->n, z + bp[q].col, &one, 1, 1, 1);
}

static void constrained_residues(const block_pair *bp, int npair, int ncol, const double *c0, double *A,
                                 const double *b, const int *eq, int ncons, double *c, double *work)
{
    double *z = work, *mu = work + ncol, *r = mu + ncons, *gg = r + ncons;
    memset(z, 0, sizeof(double) * ncol);
    for (int k = 0; k < ncons; k++) {
        double *g = A + (long)k * ncol, t = 0.0;
        for (int m = 0; m < ncol; m++)
            t += g[m] * c0[m];
        r[k] = b[k] - t;
        block_solve_rt(bp, npair, g);
        t = 0.0;
        for (int m = 0; m < ncol; m++)
            t += g[m] * g[m];
        gg[k] = t;
        mu[k] = 0.0;
    }
    for (int sweep = 0; sweep < QP_SWEEPS; sweep++) {
        double change = 0.0, zn = 1e-300;
        for (int k = 0; k < ncons; k++) {
            if (!(gg[k] > 0.0))
                continue;
            const double *g = A + (long)k * ncol;
            double t = 0.0;
            for (int m = 0; m < ncol; m++)
                t += g[m] * z[m];
            double mnew = mu[k] + (r[k] - t) / gg[k];
            if (!eq[k] && mnew < 0.0)
                mnew = 0.0;
            double dm = mnew - mu[k];
            if (dm != 0.0) {
                for (int m = 0; m < ncol; m++)
                    z[m] += dm * g[m];
                change = fmax(change, fabs(dm) * sqrt(gg[k]));
                mu[k] = mnew;
            }
        }
        for (int m = 0; m < ncol; m++)
            zn = fmax(zn, fabs(z[m]));
        if (change <= 1e-8 * zn)
            break;
    }
    block_solve_r(bp, npair, z);
    for (int m = 0; m < ncol; m++)
        c[m] = c0[m] + z[m];
}

/* Passivity of a block of modes: the smallest eigenvalue lambda(x) of the normalised symmetric
 * part S of Re K^(jw) (block_matrix) >= 0 on the check grid; for a one-mode block Re K^_ii >= 0.
 * Enforced by residue perturbation (Gustavsen & Semlyen 2001) as a cutting-plane method: with
 * the poles fixed, the residues of all the block's pairs are the smallest change from the fit
 * (constrained_residues) that meets, at the deepest check point x_v of every interval where
 * lambda < 0 on some pass,
 * u_v^T S(x_v; c) u_v >= 1e-7 with u_v the eigenvector of lambda there (linear in c; each a
 * necessary condition of S >= 0), and K^(0) = 0 for each pair; the conditions accumulate over
 * at most NPASS passes (new eigenvectors where lambda is still negative) until the block is
 * passive on the grid. Returns the smallest eigenvalue left. */
static double enforce_block_passivity(block_pair *bp, int npair, int nm, int *rc)
{
    int ncol = 0;
    for (int q = 0; q < npair; q++) {
        bp[q].col = ncol;
        ncol += bp[q].m->n;
    }
    int cmax = npair + NCONS;
    double *c0 = malloc(sizeof(double) * ncol), *c = malloc(sizeof(double) * ncol);
    double *A = malloc(sizeof(double) * (size_t)cmax * ncol), *Ak = malloc(sizeof(double) * (size_t)cmax * ncol);
    double *b = malloc(sizeof(double) * cmax), *lam = malloc(sizeof(double) * NGRID);
    double *uu = malloc(sizeof(double) * NGRID * 6), *work = malloc(sizeof(double) * (ncol + 3 * cmax));
    int *eq = malloc(sizeof(int) * cmax);
    double S[36], lmin = NAN;
    *rc = 0;
    if (!c0 || !c || !A || !Ak || !b || !lam || !uu || !work || !eq) {
        *rc = -1;
        goto done;
    }
    for (int q = 0; q < npair; q++)
        memcpy(c0 + bp[q].col, bp[q].m->c, sizeof(double) * bp[q].m->n);
    int nc = 0;
    for (int q = 0; q < npair; q++, nc++) { /* K^(0) = 0 */
        double complex phi[MAX_ORDER_LIMIT];
        basis(bp[q].m->p, bp[q].m->np, 0.0, phi);
        memset(A + (long)nc * ncol, 0, sizeof(double) * ncol);
        for (int k = 0; k < bp[q].m->n; k++)
            A[(long)nc * ncol + bp[q].col + k] = creal(phi[k]);
        b[nc] = 0.0;
        eq[nc] = 1;
    }
    for (int pass = 0; pass <= NPASS; pass++) {
        lmin = INFINITY;
        for (int v = 0; v < NGRID; v++) {
            block_matrix(bp, npair, nm, v, S);
            lam[v] = min_eig(S, nm, uu + 6 * v);
            lmin = fmin(lmin, lam[v]);
        }
        if (lmin >= -1e-9 || pass == NPASS || nc >= cmax)
            break;
        for (int v0 = 0; v0 < NGRID && nc < cmax;) {
            if (!(lam[v0] < -1e-12)) {
                v0++;
                continue;
            }
            int v = v0; /* the deepest point of this violating interval */
            while (v0 < NGRID && lam[v0] < -1e-12) {
                if (lam[v0] < lam[v])
                    v = v0;
                v0++;
            }
            double *row = A + (long)nc * ncol;
            memset(row, 0, sizeof(double) * ncol);
            const double *u = uu + 6 * v;
            for (int q = 0; q < npair; q++) {
                double f = u[bp[q].i] * u[bp[q].j] * bp[q].g;
                for (int k = 0; k < bp[q].m->n; k++)
                    row[bp[q].col + k] += f * bp[q].reb[(long)v * bp[q].m->n + k];
            }
            b[nc] = 1e-7;
            eq[nc] = 0;
            nc++;
        }
        memcpy(Ak, A, sizeof(double) * (size_t)nc * ncol);
        constrained_residues(bp, npair, ncol, c0, Ak, b, eq, nc, c, work);
        for (int q = 0; q < npair; q++)
            memcpy(bp[q].m->c, c + bp[q].col, sizeof(double) * bp[q].m->n);
    }
done:
    free(c0);
    free(c);
    free(A);
    free(Ak);
    free(b);
    free(lam);
    free(uu);
    free(work);
    free(eq);
    return lmin;
}

/* Set up a block_pair (R and the check-grid basis) for pair model m. */
static int block_pair_init(block_pair *b, int i, int j, pair_fit *m, double g, const fit_data *d)
{
    int n = m->n;
    b->i = i;
    b->j = j;
    b->m = m;
    b->g = g;
    b->R = malloc(sizeof(double) * n * n);
    b->reb = malloc(sizeof(double) * (size_t)NGRID * n);
    double *Mb = malloc(sizeof(double) * (size_t)2 * d->nd * n);
    double complex phi[MAX_ORDER_LIMIT];
    if (!b->R || !b->reb || !Mb) {
        free(Mb);
        return -1;
    }
    for (int k = 0; k < d->nd; k++) {
        basis(m->p, m->np, I * d->x[k], phi);
        for (int q = 0; q < n; q++) {
            Mb[(long)(2 * k) * n + q] = creal(phi[q]);
            Mb[(long)(2 * k + 1) * n + q] = cimag(phi[q]);
        }
    }
    int info = qr_triangle(Mb, 2 * d->nd, n, b->R);
    free(Mb);
    for (int v = 0; v < NGRID; v++) {
        basis(m->p, m->np, I * check_x(v), phi);
        for (int q = 0; q < n; q++)
            b->reb[(long)v * n + q] = creal(phi[q]);
    }
    return info;
}

static void block_pair_free(block_pair *b)
{
    free(b->R);
    free(b->reb);
    b->R = b->reb = NULL;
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
 * interval cut into ceil(FIT_POINTS / nf) equal parts (so the grid is dense where the table
 * is), then FIT_LOG log-spaced points on (1, FIT_FAR], where B is the tail. */
#define FIT_POINTS 160
#define FIT_LOG 30
#define FIT_FAR 20.0
#define FIT_BAND 2.0 /* starting poles of the vector fitting spread over (0, FIT_BAND] */

int gf_radiation_ss_identify_modes(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                                   int modes, gf_radiation_ss **out, gf_error *err)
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
    int nf = h->nfreq;
    double wmax = h->omega[nf - 1];
    /* fit grid */
    int ndmax = ((FIT_POINTS + nf - 1) / nf) * nf + 1 + FIT_LOG;
    gf_radiation_ss *ss = gf_calloc(1, sizeof *ss, err);
    double *x = gf_malloc((size_t)ndmax, sizeof(double), err);
    double complex *F = gf_malloc((size_t)ndmax * 36, sizeof(double complex), err);
    pair_fit *fits = gf_calloc(36, sizeof *fits, err);
    b_model bm = {0};
    if (!ss || !x || !F || !fits || b_model_build(h, &bm, err)) {
        free(ss);
        free(x);
        free(F);
        free(fits);
        b_model_free(&bm);
        return err ? err->code : GF_ENOMEM;
    }
    int nd = 0, sub = (FIT_POINTS + nf - 1) / nf;
    for (int f = 0; f < nf; f++) {
        double a = f > 0 ? h->omega[f - 1] / wmax : 0.0, b = h->omega[f] / wmax;
        for (int k = 0; k < sub; k++)
            x[nd++] = a + (b - a) * k / sub;
    }
    x[nd++] = 1.0;
    for (int k = 1; k <= FIT_LOG; k++)
        x[nd++] = pow(FIT_FAR, (double)k / FIT_LOG);
    ss->tolerance = tolerance;
    ss->passive = 1;
    /* Physical K^ of every pair on the grid, and the scales. */
    double scale[36] = {0};
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6;
        if (!(modes & (1 << i)) || !(modes & (1 << j)))
            continue;
        for (int k = 0; k < nd; k++) {
            F[(long)p * nd + k] = b_model_response(&bm, p, x[k] * wmax);
            scale[p] = fmax(scale[p], cabs(F[(long)p * nd + k]));
        }
    }
    double complex *f = gf_malloc((size_t)nd, sizeof(double complex), err);
    if (f == NULL)
        rc = GF_ENOMEM;
    for (int pair = 0; pair < 36 && rc == GF_OK; pair++) {
        int i = pair / 6, j = pair % 6;
        double sd = sqrt(scale[i * 7] * scale[j * 7]);
        if (!(scale[pair] > 0.0) || !(sd > 0.0))
            continue; /* a mode not solved, or no memory for the pair */
        /* The error is judged against ref2 = sum_k |K^_ii||K^_jj| (normalised by this pair's
         * scale): for a diagonal pair its own RMS, for a coupling the geometric mean of its two
         * diagonal responses, i.e. relative to what it adds to the 6x6 matrix. */
        double ref2 = 0.0, own2 = 0.0;
        for (int k = 0; k < nd; k++) {
            f[k] = F[(long)pair * nd + k] / scale[pair];
            own2 += creal(f[k] * conj(f[k]));
            ref2 += cabs(F[(long)(i * 7) * nd + k]) * cabs(F[(long)(j * 7) * nd + k]) / (scale[pair] * scale[pair]);
        }
        fit_data d = {nd, x, f};
        /* order 0 when the pair itself is within the tolerance of the matrix */
        if (sqrt(own2 / ref2) <= tolerance)
            continue;
        pair_fit best = {0};
        double best_e = INFINITY;
        int best_passive = 0;
        for (int n = 2; n <= max_order; n += 2) {
            pair_fit cand = {0};
            if (vector_fit(&d, n, fmax(h->omega[0] / wmax, 1e-3), FIT_BAND, &cand))
                continue;
            int passive = 1;
            if (i == j) {
                block_pair bp = {0};
                int prc = block_pair_init(&bp, 0, 0, &cand, 1.0, &d);
                if (prc == 0) {
                    double lm = enforce_diagonal_passivity(&bp, 1, 1, &prc);
                    passive = lm >= -1e-9;
                }
                block_pair_free(&bp);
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
        if (best.n == 0) {
            rc = GF_ERROR(err, GF_ENUMERIC, "state-space fit of radiation pair (%d, %d) failed (LAPACK)", i + 1,
                          j + 1);
            break;
        }
        fits[pair] = best;
    }
    /* Matrix passivity, per block of coupled modes (the connected components of the pairs with
     * memory among the selected modes that have damping): an uncoupled mode is a block of its
     * own, already passive, and is not perturbed for its neighbours' sake. */
    int comp[6], ncomp = 0;
    for (int i = 0; i < 6; i++)
        comp[i] = (modes & (1 << i)) && fits[i * 7].n > 0 && bm.present[i] ? -1 : -2;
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
                    f[k] = F[(long)p * nd + k] / scale[p];
                fit_data d = {nd, x, f};
                prc = block_pair_init(&bp[npair], a, b, &fits[p], scale[p] / sqrt(scale[idx[a] * 7] * scale[idx[b] * 7]),
                                      &d);
                npair++;
            }
        double lm = prc ? NAN : enforce_block_passivity(bp, npair, nm, &prc);
        for (int q = 0; q < npair; q++)
            block_pair_free(&bp[q]);
        if (prc)
            rc = GF_ERROR(err, GF_ENOMEM, "state-space passivity of the radiation matrix: out of memory");
        ss->matrix_min_eig = fmin(ss->matrix_min_eig, lm);
    }
    if (ncomp == 0)
        ss->matrix_min_eig = 0.0;
    /* Errors, packing (poles x w_N, residues x w_N x scale). */
    for (int pair = 0; pair < 36 && rc == GF_OK; pair++) {
        pair_fit *pf = &fits[pair];
        int i = pair / 6, j = pair % 6;
        ss->order[pair] = pf->n;
        if (pf->n == 0) {
            ss->fit_error[pair] = 0.0;
            continue;
        }
        double num = 0.0, ref2 = 0.0;
        for (int k = 0; k < nd; k++) {
            double complex e = scale[pair] * model_eval(pf, x[k]) - F[(long)pair * nd + k];
            num += creal(e * conj(e));
            ref2 += cabs(F[(long)(i * 7) * nd + k]) * cabs(F[(long)(j * 7) * nd + k]);
        }
        ss->fit_error[pair] = sqrt(num / ref2);
        /* against the table's own A and B at its frequencies */
        double tn = 0.0, td = 0.0;
        for (int q = 0; q < nf; q++) {
            double wq = h->omega[q];
            double complex kt = h->damping[gf_hydro_ij(q, i, j)] +
                                I * wq * (h->added_mass[gf_hydro_ij(q, i, j)] - added_mass_inf[pair]);
            double complex ki = h->damping[gf_hydro_ij(q, i, i)] +
                                I * wq * (h->added_mass[gf_hydro_ij(q, i, i)] - added_mass_inf[i * 7]);
            double complex kj = h->damping[gf_hydro_ij(q, j, j)] +
                                I * wq * (h->added_mass[gf_hydro_ij(q, j, j)] - added_mass_inf[j * 7]);
            double complex e = scale[pair] * model_eval(pf, wq / wmax) - kt;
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
            pf->c[k] *= wmax * scale[pair];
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
            pole_matrix(fits[p].p, fits[p].np, n, ss->A + ss->a_offset[p], ss->B + ss->offset[p]);
            memcpy(ss->C + ss->offset[p], fits[p].c, sizeof(double) * n);
        }
    }
    free(x);
    free(F);
    free(f);
    free(fits);
    b_model_free(&bm);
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
