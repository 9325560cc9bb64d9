/* Retardation functions K(t) of the table's B(w) and its causal frequency response
 * (radiation_memory.h, equations (1) and (2)); the Ogilvie check. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/lapack.h"
#include "solver/base/table_search.h"
#include "solver/td/radiation_internal.h"
#include "solver/td/radiation_memory.h"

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


/* The nodes of B(w): 0, then for each table frequency sub - 1 equally spaced points of the
 * interval below it and the frequency itself, sub = ceil(SUB_POINTS / nf) in 2..8 (the
 * correction's bubbles are sampled on them: table_correction), then the tail's geometric grid
 * up to TAIL_EXTENT w_N. */
#define TAIL_RATIO 1.02
#define TAIL_EXTENT 200.0
#define NTAIL_BASIS 2 /* tail shapes of the correction (table_correction) */
#define SUB_POINTS 96

static int sub_intervals(int nf)
{
    int sub = (SUB_POINTS + nf - 1) / nf;
    return sub < 2 ? 2 : sub > 8 ? 8 : sub;
}

void gf_rm_b_model_free(b_model *m)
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
 * sec. 6.18); a BEM table can miss that by its discretisation error (the box barge of
 * tests/test_td_fd.c: smallest eigenvalue -6.5e-4 of the unit-free matrix). The symmetric part of
 * D B D (D = diag(1 / sqrt(B_ii)), the unit-free matrix) is projected onto the positive
 * semi-definite cone (negative eigenvalues set to zero: the nearest such matrix in the
 * Frobenius norm), the antisymmetric part kept; a table that is passive is left unchanged
 * (to rounding). Modes without damping (B_ii <= 0 here, or a table-wide B_ii below 1e-6 of the
 * largest mode's in units made comparable by L = volume^(1/3): yaw of an axisymmetric body,
 * whose 1e-17 is rounding) are left out of the projection. Returns the smallest eigenvalue of
 * the unit-free matrix before the projection (0 with fewer than two damped modes). */
static double passive_damping(double *B, const int *present)
{
    int idx[6], n = 0;
    for (int i = 0; i < 6; i++)
        if (present[i] && B[i * 7] > 0.0)
            idx[n++] = i;
    if (n < 2)
        return 0.0;
    double S[36], d[6], ev[6], work[128];
    for (int a = 0; a < n; a++)
        d[a] = 1.0 / sqrt(B[idx[a] * 7]);
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            S[b * n + a] = 0.5 * (B[idx[a] * 6 + idx[b]] + B[idx[b] * 6 + idx[a]]) * d[a] * d[b];
    int lwork = 128, info = 0;
    dsyev_("V", "U", &n, S, &n, ev, work, &lwork, &info, 1, 1);
    if (info != 0 || ev[0] >= 0.0)
        return info ? 0.0 : ev[0];
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            double corr = 0.0; /* - sum over negative eigenvalues of ev v v^T */
            for (int k = 0; k < n && ev[k] < 0.0; k++)
                corr -= ev[k] * S[k * n + a] * S[k * n + b];
            B[idx[a] * 6 + idx[b]] += corr / (d[a] * d[b]);
        }
    return ev[0];
}

/* Im of the causal completion of a piecewise-linear function (values b[q * stride], slopes
 * s[q * stride] of the segment from node q; 0 beyond the last node u[L]) at w > 0, from nodes
 * q0..q1 only (the function and its slopes vanish elsewhere):
 *     w (A(w) - A_inf) = (2 w / pi) PV int_0^inf B(u) / (u^2 - w^2) du
 * exact for linear pieces: with c(w) the segment's line,
 *     w int B / (u^2 - w^2) du = (1/2) [c(w) ln|u - w| - c(-w) ln(u + w)]
 * summed by nodes, where the logarithm at a node u_m = w cancels between its two segments
 * (continuity of B): the node's coefficient is (s_m-1 - s_m)(w - u_m) + jump, which
 * vanishes there. */
static double causal_imag(const double *u, int L, const double *b, const double *s, long stride, int q0, int q1,
                          double w)
{
    double im = 0.0;
    for (int q = q0; q <= q1; q++) {
        double sl = q > 0 ? s[(q - 1) * stride] : 0.0, sr = q < L ? s[q * stride] : 0.0;
        double bq = b[q * stride];
        double jump = (q > 0 ? bq : 0.0) - (q < L ? bq : 0.0); /* B(u_q-) - B(u_q+) */
        double P = (sl - sr) * (w - u[q]) + jump, Q = (sl - sr) * (w + u[q]) - jump;
        double d = fabs(u[q] - w);
        if (P != 0.0 && d > 0.0)
            im += P * log(d);
        if (Q != 0.0)
            im += Q * log(u[q] + w);
    }
    return im / M_PI;
}

static void model_slopes(b_model *m)
{
    for (int q = 0; q + 1 < m->nw; q++)
        for (int p = 0; p < 36; p++)
            m->slope[(long)q * 36 + p] =
                (m->B[(long)(q + 1) * 36 + p] - m->B[(long)q * 36 + p]) / (m->w[q + 1] - m->w[q]);
}

/* The correction of B between and beyond the table's frequencies so that the causal response
 * of B reproduces the table's A(w) - A_inf at its frequencies (Kramers-Kronig: B on its own,
 * linear between 11 points, gives an A off by a few per cent of A(w) - A_inf, and the
 * time domain's steady response by as much as that against the frequency domain's RAO).
 * Per pair p the unknowns are the heights c_k of nb = min(nf, NBUBBLE) parabolas
 * 4 t (1 - t) over groups of consecutive table intervals (one interval each when nf <= NBUBBLE,
 * so B is unchanged at the table's frequencies; a dense table's groups are wide, so that the
 * correction stays smooth and K(t) short), sampled on the model's nodes (their causal response
 * exact for those linear pieces), and, for a pair with a tail, NTAIL_BASIS tail shapes
 * z^n (1 - z) z^k, z = w_N / w (0 at w_N); the conditions
 *     Im K^_p(w_f; c) = w_f (A_p(w_f) - A_inf,p)       at every table frequency w_f,
 * linear in c. With c' = c ||phi_k|| (L2 norms, int phi^2 dw): when there are more unknowns
 * than conditions the solution of least norm int dB^2 dw, c' = M'^T (M' M'^T + lambda I)^-1 r,
 * lambda = 1e-12 tr(M' M'^T) / nf (at rounding level); else the least-squares solution. */
#define NBUBBLE 16

/* Node values phi[q0..q1] of basis k of pair p (zero elsewhere, phi cleared by the caller). */
static void basis_values(const b_model *m, int k, int nb, int nf, int sub, int p, double *phi, int *q0, int *q1)
{
    const int L = m->nw - 1, tail0 = sub * nf;
    if (k < nb) {
        *q0 = (k * nf / nb) * sub;
        *q1 = ((k + 1) * nf / nb) * sub;
        double a = m->w[*q0], b = m->w[*q1];
        for (int q = *q0 + 1; q < *q1; q++) {
            double t = (m->w[q] - a) / (b - a);
            phi[q] = 4.0 * t * (1.0 - t);
        }
    } else {
        for (int q = tail0; q <= L; q++) {
            double z = m->w[tail0] / m->w[q];
            phi[q] = pow(z, m->tail_n[p]) * (1.0 - z) * pow(z, k - nb);
        }
        *q0 = tail0;
        *q1 = L;
    }
}

static int table_correction(const gf_hydro *h, b_model *m, gf_error *err)
{
    const int nf = h->nfreq, L = m->nw - 1, sub = sub_intervals(nf), nb = nf < NBUBBLE ? nf : NBUBBLE;
    const int ncol = nb + NTAIL_BASIS;
    double *M = gf_malloc((size_t)nf * ncol, sizeof(double), err), *G = gf_malloc((size_t)nf * nf, sizeof(double), err);
    double *phi = gf_calloc((size_t)(L + 1) * 2, sizeof(double), err), *r = gf_malloc((size_t)nf, sizeof(double), err);
    double *wgt = gf_malloc((size_t)ncol, sizeof(double), err), *c = gf_malloc((size_t)ncol, sizeof(double), err);
    int *piv = gf_malloc((size_t)nf, sizeof(int), err), rc = GF_OK;
    if (!M || !G || !phi || !r || !wgt || !c || !piv) {
        rc = GF_ENOMEM;
        goto done;
    }
    double *ps = phi + L + 1; /* slopes of one basis function */
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6;
        if (!m->present[i] || !m->present[j])
            continue;
        int nc = m->tail_n[p] > 0.0 ? ncol : nb;
        double rn = 0.0;
        for (int f = 0; f < nf; f++) {
            double w = h->omega[f];
            r[f] = w * (h->added_mass[gf_hydro_ij(f, i, j)] - m->ainf[p]) -
                   causal_imag(m->w, L, m->B + p, m->slope + p, 36, 0, L, w);
            rn = fmax(rn, fabs(r[f]));
        }
        if (!(rn > 0.0))
            continue;
        /* columns: M[f][k] = Im response of basis k at w_f / ||phi_k|| */
        for (int k = 0; k < nc; k++) {
            int q0, q1;
            memset(phi, 0, sizeof(double) * (size_t)(L + 1) * 2);
            basis_values(m, k, nb, nf, sub, p, phi, &q0, &q1);
            double s2 = 0.0; /* int phi^2 of the linear pieces, exact */
            for (int q = q0 + 1; q <= q1; q++)
                s2 += (m->w[q] - m->w[q - 1]) * (phi[q] * phi[q] + phi[q] * phi[q - 1] + phi[q - 1] * phi[q - 1]) / 3.0;
            wgt[k] = sqrt(s2);
            for (int q = q0; q < q1; q++)
                ps[q] = (phi[q + 1] - phi[q]) / (m->w[q + 1] - m->w[q]);
            for (int f = 0; f < nf; f++)
                M[(long)f * nc + k] = causal_imag(m->w, L, phi, ps, 1, q0, q1, h->omega[f]) / wgt[k];
        }
        if (nc <= nf) {
            if (gf_rm_least_squares(M, r, nf, nc, c)) {
                rc = GF_ERROR(err, GF_ENUMERIC, "radiation memory: the correction of B(%d, %d) to the table's A(w) "
                              "failed (LAPACK)", i + 1, j + 1);
                goto done;
            }
        } else {
            /* G = M' M'^T + lambda I; y = G^-1 r; c' = M'^T y */
            double tr = 0.0;
            for (int a = 0; a < nf; a++)
                for (int b = 0; b < nf; b++) {
                    double sum = 0.0;
                    for (int k = 0; k < nc; k++)
                        sum += M[(long)a * nc + k] * M[(long)b * nc + k];
                    G[(long)b * nf + a] = sum;
                    if (a == b)
                        tr += sum;
                }
            for (int a = 0; a < nf; a++)
                G[(long)a * nf + a] += 1e-12 * tr / nf;
            int one = 1, info = 0, n = nf;
            dgetrf_(&n, &n, G, &n, piv, &info);
            if (info == 0)
                dgetrs_("N", &n, &one, G, &n, piv, r, &n, &info, 1);
            if (info != 0) {
                rc = GF_ERROR(err, GF_ENUMERIC, "radiation memory: the correction of B(%d, %d) to the table's A(w) "
                              "is singular (LAPACK info %d)", i + 1, j + 1, info);
                goto done;
            }
            for (int k = 0; k < nc; k++) {
                c[k] = 0.0;
                for (int f = 0; f < nf; f++)
                    c[k] += M[(long)f * nc + k] * r[f];
            }
        }
        for (int k = 0; k < nc; k++) {
            int q0, q1;
            memset(phi, 0, sizeof(double) * (size_t)(L + 1));
            basis_values(m, k, nb, nf, sub, p, phi, &q0, &q1);
            for (int q = q0; q <= q1; q++)
                m->B[(long)q * 36 + p] += c[k] / wgt[k] * phi[q];
        }
    }
done:
    free(M);
    free(G);
    free(phi);
    free(r);
    free(wgt);
    free(c);
    free(piv);
    return rc;
}

/* The largest misfit of the model's causal response at the table's frequencies, per pair,
 * relative to the pair's scale (max over the table of sqrt(|K^_ii| |K^_jj|), K^ the table's
 * B + i w (A - A_inf)). */
static void table_misfit(const gf_hydro *h, b_model *m)
{
    const int nf = h->nfreq;
    double kmax[6] = {0};
    for (int f = 0; f < nf; f++)
        for (int i = 0; i < 6; i++) {
            double w = h->omega[f];
            double complex k = h->damping[gf_hydro_ij(f, i, i)] +
                               I * w * (h->added_mass[gf_hydro_ij(f, i, i)] - m->ainf[i * 7]);
            kmax[i] = fmax(kmax[i], cabs(k));
        }
    for (int p = 0; p < 36; p++) {
        int i = p / 6, j = p % 6;
        double e = 0.0, ref = sqrt(kmax[i] * kmax[j]);
        m->table_misfit[p] = 0.0;
        if (!m->present[i] || !m->present[j] || !(ref > 0.0))
            continue;
        for (int f = 0; f < nf; f++) {
            double w = h->omega[f];
            double complex kt = h->damping[gf_hydro_ij(f, i, j)] +
                                I * w * (h->added_mass[gf_hydro_ij(f, i, j)] - m->ainf[p]);
            e = fmax(e, cabs(gf_rm_b_model_response(m, p, w) - kt));
        }
        m->table_misfit[p] = e / ref;
    }
}

int gf_rm_b_model_build(const gf_hydro *h, b_model *m, int correct, gf_error *err)
{
    memset(m, 0, sizeof *m);
    int nf = h->nfreq;
    int ntail = (int)ceil(log(TAIL_EXTENT) / log(TAIL_RATIO));
    int sub = sub_intervals(nf), n = 1 + sub * nf + ntail;
    m->nw = n;
    m->w = gf_malloc((size_t)n, sizeof(double), err);
    m->B = gf_calloc((size_t)n * 36, sizeof(double), err);
    m->slope = gf_calloc((size_t)n * 36, sizeof(double), err);
    if (!m->w || !m->B || !m->slope) {
        gf_rm_b_model_free(m);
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
    /* the table's passivity: the smallest eigenvalue of the unit-free B and a negative B_ii of
       a damped mode (relative to its largest), before the projection */
    m->table_min_eig = 0.0;
    m->table_min_eig_omega = 0.0;
    double wn = h->omega[nf - 1];
    m->w[0] = 0.0;
    for (int f = 0; f < nf; f++) {
        double a = f > 0 ? h->omega[f - 1] : 0.0;
        for (int q = 1; q < sub; q++)
            m->w[f * sub + q] = a + (h->omega[f] - a) * q / sub;
        m->w[(f + 1) * sub] = h->omega[f];
        double *Bf = m->B + (long)(f + 1) * sub * 36;
        memcpy(Bf, h->damping + gf_hydro_ij(f, 0, 0), sizeof(double) * 36);
        double lmin = passive_damping(Bf, m->present);
        for (int i = 0; i < 6; i++)
            if (m->present[i] && Bf[i * 7] < 0.0)
                lmin = fmin(lmin, Bf[i * 7] / (bmax[i] * (i < 3 ? 1.0 : L * L)));
        if (lmin < m->table_min_eig) {
            m->table_min_eig = lmin;
            m->table_min_eig_omega = h->omega[f];
        }
    }
    for (int f = 0; f < nf; f++) /* linear between the table's frequencies (B(0) = 0) */
        for (int q = 1; q < sub; q++)
            for (int p = 0; p < 36; p++)
                m->B[(long)(f * sub + q) * 36 + p] = ((sub - q) * m->B[(long)f * sub * 36 + p] +
                                                      q * m->B[(long)(f + 1) * sub * 36 + p]) / sub;
    for (int q = 1; q <= ntail; q++) {
        double wq = wn * pow(TAIL_RATIO, q);
        m->w[sub * nf + q] = wq;
        for (int p = 0; p < 36; p++)
            m->B[(long)(sub * nf + q) * 36 + p] =
                m->tail_n[p] > 0.0 ? m->B[(long)(sub * nf) * 36 + p] * pow(wn / wq, m->tail_n[p]) : 0.0;
    }
    model_slopes(m);
    /* A_inf: the table's, or (no w = inf solution) the mean over the upper half of the table's
       frequencies of A(w) - (A(w) - A_inf) of B's causal response (Ogilvie's relation) */
    if (h->has_limits) {
        memcpy(m->ainf, h->added_mass_inf, sizeof m->ainf);
    } else {
        int f0 = nf / 2;
        for (int p = 0; p < 36; p++) {
            double s = 0.0;
            for (int f = f0; f < nf; f++)
                s += h->added_mass[gf_hydro_ij(f, 0, 0) + p] -
                     causal_imag(m->w, n - 1, m->B + p, m->slope + p, 36, 0, n - 1, h->omega[f]) / h->omega[f];
            m->ainf[p] = s / (nf - f0);
        }
        m->ainf_estimated = 1;
    }
    /* a sparse table only (one parabola per interval): a dense one's Kramers-Kronig A is
       already the table's to its own accuracy, and a correction fitted to its scatter would
       lengthen K(t) */
    int rc = correct && nf <= NBUBBLE ? table_correction(h, m, err) : GF_OK;
    if (rc) {
        gf_rm_b_model_free(m);
        return rc;
    }
    /* the correction keeps the table's nodes; the others are made passive again */
    for (int q = 1; q < n; q++)
        if (q > sub * nf || q % sub != 0)
            passive_damping(m->B + (long)q * 36, m->present);
    model_slopes(m);
    table_misfit(h, m);
    return GF_OK;
}

/* K^_p(jw) = B(w) + j w (A(w) - A_inf) of the model's B, with A from Kramers-Kronig
 * (exp(+i w t)):  A(w) - A_inf = (2/pi) PV int_0^inf B(u) / (u^2 - w^2) du (causal_imag),
 * the causal completion of B that K(t) of (1) also is. */
double complex gf_rm_b_model_response(const b_model *m, int p, double w)
{
    int L = m->nw - 1;
    const double *u = m->w;
    double re = 0.0;
    if (w <= u[L]) {
        const int lo = gf_table_interval(u, L + 1, w);
        re = m->B[(long)lo * 36 + p] + m->slope[(long)lo * 36 + p] * (w - u[lo]);
    }
    if (w == 0.0)
        return re;
    return re + I * causal_imag(u, L, m->B + p, m->slope + p, 36, 0, L, w);
}

int gf_rm_check_table(const gf_hydro *h, gf_error *err)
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
    int rc = gf_rm_check_table(h, err);
    if (rc)
        return rc;
    if (i < 0 || i > 5 || j < 0 || j > 5 || n < 0 || (n > 0 && (omega == NULL || K == NULL)))
        return GF_ERROR(err, GF_EINVAL, "radiation response: modes (%d, %d) must be in 1..6 and the arrays given",
                        i + 1, j + 1);
    b_model m;
    if (gf_rm_b_model_build(h, &m, 1, err))
        return err ? err->code : GF_ENOMEM;
    for (int k = 0; k < n; k++)
        K[k] = gf_rm_b_model_response(&m, i * 6 + j, fabs(omega[k]));
    gf_rm_b_model_free(&m);
    return GF_OK;
}

int gf_retardation_compute(const gf_hydro *h, double t_max, double dt, gf_retardation **out, gf_error *err)
{
    *out = NULL;
    int rc = gf_rm_check_table(h, err);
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
    if (r->K == NULL || gf_rm_b_model_build(h, &m, 1, err)) {
        gf_retardation_free(&r);
        return err ? err->code : GF_ENOMEM;
    }
    memcpy(r->tail_n, m.tail_n, sizeof r->tail_n);
    memcpy(r->added_mass_inf, m.ainf, sizeof r->added_mass_inf);
    memcpy(r->table_misfit, m.table_misfit, sizeof r->table_misfit);
    r->inf_estimated = m.ainf_estimated;
    r->table_min_eig = m.table_min_eig;
    r->table_min_eig_omega = m.table_min_eig_omega;
    int nw = m.nw;
    const double *w = m.w, *Bg = m.B;
    double *cs = gf_malloc((size_t)nw * 2, sizeof(double), err);
    if (cs == NULL) {
        gf_rm_b_model_free(&m);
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
    gf_rm_b_model_free(&m);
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

/* ---- excitation impulse response (radiation_memory.h) ------------------------------------- */

void gf_excitation_irf_free(gf_excitation_irf **pe)
{
    if (pe == NULL || *pe == NULL)
        return;
    free((*pe)->t);
    free((*pe)->w);
    free((*pe)->f);
    free(*pe);
    *pe = NULL;
}

int gf_excitation_irf_compute(const gf_hydro *h, double t_end, int nt, int nw, gf_excitation_irf **out,
                              gf_error *err)
{
    *out = NULL;
    int rc = gf_rm_check_table(h, err);
    if (rc)
        return rc;
    if (!(t_end > 0.0) || nt < 2 || nw < 2)
        return GF_ERROR(err, GF_EINVAL, "excitation impulse response needs t_end > 0 and >= 2 times and frequencies "
                                        "(got %g s, %d, %d)", t_end, nt, nw);
    int nh = h->nheading;
    gf_excitation_irf *e = gf_calloc(1, sizeof *e, err);
    if (e == NULL)
        return GF_ENOMEM;
    e->nt = nt;
    e->nw = nw;
    e->nheading = nh;
    e->t = gf_malloc((size_t)nt, sizeof(double), err);
    e->w = gf_malloc((size_t)nw, sizeof(double), err);
    e->f = gf_calloc((size_t)6 * (nh > 0 ? nh : 1) * nt, sizeof(double), err);
    /* X on the quadrature grid (linear between the table's frequencies), [nw][nh][6] */
    double complex *x = gf_malloc((size_t)nw * 6 * (nh > 0 ? nh : 1), sizeof(double complex), err);
    double *cs = gf_malloc((size_t)nw * 2, sizeof(double), err);
    if (!e->t || !e->w || !e->f || !x || !cs) {
        free(x);
        free(cs);
        gf_excitation_irf_free(&e);
        return GF_ENOMEM;
    }
    double w0 = h->omega[0], w1 = h->omega[h->nfreq - 1];
    for (int k = 0; k < nt; k++)
        e->t[k] = -t_end + 2.0 * t_end * k / (nt - 1);
    int seg = 0;
    for (int q = 0; q < nw; q++) {
        double w = q == nw - 1 ? w1 : w0 + (w1 - w0) * q / (nw - 1);
        e->w[q] = w;
        while (seg + 2 < h->nfreq && w > h->omega[seg + 1])
            seg++;
        double a = h->omega[seg], b = h->omega[seg + 1], s = (w - a) / (b - a);
        for (int bh = 0; bh < nh; bh++)
            for (int m = 0; m < 6; m++)
                x[((long)q * nh + bh) * 6 + m] = (1.0 - s) * h->excitation[gf_hydro_fhm(h, seg, bh, m)] +
                                                 s * h->excitation[gf_hydro_fhm(h, seg + 1, bh, m)];
    }
    for (int k = 0; k < nt; k++) {
        double t = e->t[k];
        for (int q = 0; q < nw; q++) {
            cs[2 * q] = cos(e->w[q] * t);
            cs[2 * q + 1] = sin(e->w[q] * t);
        }
        for (int bh = 0; bh < nh; bh++)
            for (int m = 0; m < 6; m++) {
                /* trapezoid rule on the (uniform) grid */
                double sum = 0.0;
                for (int q = 0; q < nw; q++) {
                    double complex v = x[((long)q * nh + bh) * 6 + m];
                    double g = creal(v) * cs[2 * q] - cimag(v) * cs[2 * q + 1];
                    sum += (q == 0 || q == nw - 1) ? 0.5 * g : g;
                }
                e->f[((long)m * nh + bh) * nt + k] = sum * (w1 - w0) / (nw - 1) / M_PI;
            }
    }
    free(x);
    free(cs);
    *out = e;
    return GF_OK;
}
