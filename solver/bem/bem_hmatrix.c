/* Compressed influence matrices: cluster tree, block tree, ACA with recompression, products.
 * See solver/bem/bem_hmatrix.h. */
#include "solver/bem/bem_hmatrix.h"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/lapack.h"

typedef struct cluster {
    int begin, end;        /* panels perm[begin .. end) */
    double lo[3], hi[3];   /* bounding box of their centroids */
    int child[2];          /* cluster indices, -1 for a leaf */
} cluster;

typedef struct block {
    int s, t;              /* row and column clusters */
    int far;               /* 1: low rank, 0: dense */
    int rank;              /* far: terms kept */
    double complex *U;     /* far: [rank][m] columns; near: S [m][n] row-major */
    double complex *V;     /* far: [rank][2n] columns (D part, then S part); near: D [m][n] */
} block;

struct gf_hmatrix {
    int n, nbody;
    gf_hmatrix_options opt;
    int *perm;             /* [n] panel of each tree position */
    double (*x)[3];        /* [n] centroids (panel order) */
    cluster *cl;
    int ncl, capcl;
    block *bl;
    int nbl, capbl;
    int filled;
    size_t far_used;       /* bytes of the far blocks computed so far */
};

/* ---------------------------------------------------------------- trees */

static void box_of(gf_hmatrix *h, cluster *c)
{
    for (int d = 0; d < 3; d++) {
        c->lo[d] = INFINITY;
        c->hi[d] = -INFINITY;
    }
    for (int k = c->begin; k < c->end; k++)
        for (int d = 0; d < 3; d++) {
            double v = h->x[h->perm[k]][d];
            c->lo[d] = v < c->lo[d] ? v : c->lo[d];
            c->hi[d] = v > c->hi[d] ? v : c->hi[d];
        }
}

static double diam(const cluster *c)
{
    double s = 0;
    for (int d = 0; d < 3; d++)
        s += (c->hi[d] - c->lo[d]) * (c->hi[d] - c->lo[d]);
    return sqrt(s);
}

static double box_dist(const cluster *a, const cluster *b)
{
    double s = 0;
    for (int d = 0; d < 3; d++) {
        double g = fmax(0.0, fmax(a->lo[d] - b->hi[d], b->lo[d] - a->hi[d]));
        s += g * g;
    }
    return sqrt(s);
}

/* Partition perm[b .. e) so that the panels before the median have centroid coordinate d no
 * larger than those after it (quickselect; ties broken by panel index, so the tree does not
 * depend on the input order beyond that). */
static int before(const gf_hmatrix *h, int p, int q, int d)
{
    double a = h->x[p][d], b = h->x[q][d];
    return a < b || (a == b && p < q);
}

static void median_split(gf_hmatrix *h, int b, int e, int want, int d)
{
    int *v = h->perm;
    int lo = b, hi = e - 1;
    while (lo < hi) {
        int piv = v[(lo + hi) / 2], i = lo, j = hi;
        while (i <= j) {
            while (before(h, v[i], piv, d))
                i++;
            while (before(h, piv, v[j], d))
                j--;
            if (i <= j) {
                int t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                j--;
            }
        }
        if (want <= j)
            hi = j;
        else if (want >= i)
            lo = i;
        else
            break;
    }
}

static int new_cluster(gf_hmatrix *h, int b, int e, gf_error *err)
{
    if (h->ncl == h->capcl) {
        int cap = h->capcl ? 2 * h->capcl : 64;
        cluster *c = realloc(h->cl, sizeof *c * (size_t)cap);
        if (!c)
            return -GF_ERROR(err, GF_ENOMEM, "bem compressed: out of memory for the cluster tree");
        h->cl = c;
        h->capcl = cap;
    }
    cluster *c = &h->cl[h->ncl];
    c->begin = b;
    c->end = e;
    c->child[0] = c->child[1] = -1;
    box_of(h, c);
    return h->ncl++;
}

static int build_clusters(gf_hmatrix *h, int id, gf_error *err)
{
    cluster c = h->cl[id];
    if (c.end - c.begin <= h->opt.leaf)
        return GF_OK;
    int d = 0;
    for (int k = 1; k < 3; k++)
        if (c.hi[k] - c.lo[k] > c.hi[d] - c.lo[d])
            d = k;
    int mid = (c.begin + c.end) / 2;
    median_split(h, c.begin, c.end, mid, d);
    int a = new_cluster(h, c.begin, mid, err);
    if (a < 0)
        return -a;
    int b = new_cluster(h, mid, c.end, err);
    if (b < 0)
        return -b;
    h->cl[id].child[0] = a;
    h->cl[id].child[1] = b;
    int rc = build_clusters(h, a, err);
    return rc ? rc : build_clusters(h, b, err);
}

static int add_block(gf_hmatrix *h, int s, int t, int far, gf_error *err)
{
    if (h->nbl == h->capbl) {
        int cap = h->capbl ? 2 * h->capbl : 256;
        block *b = realloc(h->bl, sizeof *b * (size_t)cap);
        if (!b)
            return GF_ERROR(err, GF_ENOMEM, "bem compressed: out of memory for the block tree");
        h->bl = b;
        h->capbl = cap;
    }
    h->bl[h->nbl++] = (block){.s = s, .t = t, .far = far};
    return GF_OK;
}

static int build_blocks(gf_hmatrix *h, int s, int t, gf_error *err)
{
    const cluster *a = &h->cl[s], *b = &h->cl[t];
    double dist = box_dist(a, b);
    if (dist > 0 && fmin(diam(a), diam(b)) <= h->opt.eta * dist)
        return add_block(h, s, t, 1, err);
    int la = a->child[0] < 0, lb = b->child[0] < 0;
    if (la && lb)
        return add_block(h, s, t, 0, err);
    int rc = GF_OK;
    /* split the larger cluster, or both when they are alike */
    int split_a = !la && (lb || a->end - a->begin >= b->end - b->begin);
    int split_b = !lb && (la || b->end - b->begin >= a->end - a->begin);
    for (int i = 0; i < (split_a ? 2 : 1) && !rc; i++)
        for (int j = 0; j < (split_b ? 2 : 1) && !rc; j++)
            rc = build_blocks(h, split_a ? h->cl[s].child[i] : s, split_b ? h->cl[t].child[j] : t, err);
    return rc;
}

gf_hmatrix *gf_hmatrix_alloc(int n, int nbody, const double (*centroid)[3], const gf_hmatrix_options *opt,
                             gf_error *err)
{
    if (n <= 0 || nbody < 0 || nbody > n || !opt || !(opt->eta > 0) || !(opt->tol > 0 && opt->tol < 1) ||
        opt->leaf < 1 || opt->max_rank < 1 || opt->plan_rank < 1 || opt->threads < 1) {
        GF_ERROR(err, GF_EINVAL,
                 "bem compressed: need n > 0 panels, eta > 0, 0 < tol < 1, leaf >= 1, max_rank >= 1, threads >= 1 "
                 "(got n %d, eta %g, tol %g, leaf %d, max_rank %d)",
                 n, opt ? opt->eta : NAN, opt ? opt->tol : NAN, opt ? opt->leaf : 0, opt ? opt->max_rank : 0);
        return NULL;
    }
    gf_hmatrix *h = gf_calloc(1, sizeof *h, err);
    if (!h)
        return NULL;
    h->n = n;
    h->nbody = nbody;
    h->opt = *opt;
    h->perm = gf_malloc((size_t)n, sizeof *h->perm, err);
    h->x = gf_malloc((size_t)n, sizeof *h->x, err);
    if (!h->perm || !h->x)
        goto fail;
    memcpy(h->x, centroid, sizeof *h->x * (size_t)n);
    for (int i = 0; i < n; i++)
        h->perm[i] = i;
    int root = new_cluster(h, 0, n, err);
    if (root < 0 || build_clusters(h, root, err) || build_blocks(h, root, root, err))
        goto fail;
    return h;
fail:
    gf_hmatrix_free(&h);
    return NULL;
}

void gf_hmatrix_free(gf_hmatrix **hp)
{
    if (!hp || !*hp)
        return;
    gf_hmatrix *h = *hp;
    for (int b = 0; b < h->nbl; b++) {
        free(h->bl[b].U);
        free(h->bl[b].V);
    }
    free(h->bl);
    free(h->cl);
    free(h->perm);
    free(h->x);
    free(h);
    *hp = NULL;
}

static int size_of(const gf_hmatrix *h, int c) { return h->cl[c].end - h->cl[c].begin; }

/* ---------------------------------------------------------------- plan and statistics */

/* Bytes of a far block of rank r (U m x r, V 2n x r). */
static size_t far_bytes(size_t m, size_t n, size_t r) { return r * (m + 2 * n) * sizeof(double complex); }

/* Work space of one thread of the fill for a block m x n: ACA factors at max_rank, a row and a
 * column of both matrices, and the recompression's copies and LAPACK work. */
static size_t fill_work_bytes(size_t m, size_t n, size_t r)
{
    return (2 * r * (m + 2 * n) + 4 * (m + n) + 8 * r * r + 64 * r) * sizeof(double complex);
}

static gf_hmatrix_stats plan_stats(const gf_hmatrix *h, size_t *work)
{
    gf_hmatrix_stats st = {0};
    size_t R = (size_t)h->opt.max_rank, RP = (size_t)h->opt.plan_rank, wmax = 0;
    for (int b = 0; b < h->nbl; b++) {
        size_t m = (size_t)size_of(h, h->bl[b].s), n = (size_t)size_of(h, h->bl[b].t);
        if (h->bl[b].far) {
            st.nfar++;
            st.far_entries += m * n;
            size_t r = RP < (m < n ? m : n) ? RP : (m < n ? m : n);
            st.far_bytes += far_bytes(m, n, r);
            size_t w = fill_work_bytes(m, n, R);
            wmax = w > wmax ? w : wmax;
        } else {
            st.nnear++;
            st.near_entries += m * n;
            st.near_bytes += 2 * m * n * sizeof(double complex);
        }
    }
    if (work)
        *work = wmax * (size_t)h->opt.threads;
    return st;
}

gf_hmatrix_stats gf_hmatrix_plan(const gf_hmatrix *h) { return plan_stats(h, NULL); }

size_t gf_hmatrix_plan_bytes(const gf_hmatrix *h)
{
    size_t work = 0;
    gf_hmatrix_stats st = plan_stats(h, &work);
    /* the blocks, the tree, and the permuted vectors of a product are small next to these */
    return st.near_bytes + st.far_bytes + work + (size_t)h->nbl * sizeof(block) + (size_t)h->ncl * sizeof(cluster);
}

gf_hmatrix_stats gf_hmatrix_stats_of(const gf_hmatrix *h)
{
    if (!h->filled)
        return gf_hmatrix_plan(h);
    gf_hmatrix_stats st = {0};
    double rsum = 0;
    for (int b = 0; b < h->nbl; b++) {
        size_t m = (size_t)size_of(h, h->bl[b].s), n = (size_t)size_of(h, h->bl[b].t);
        if (h->bl[b].far) {
            st.nfar++;
            st.far_entries += m * n;
            st.far_bytes += far_bytes(m, n, (size_t)h->bl[b].rank);
            st.rank_max = h->bl[b].rank > st.rank_max ? h->bl[b].rank : st.rank_max;
            rsum += (double)h->bl[b].rank * (double)(m * n);
        } else {
            st.nnear++;
            st.near_entries += m * n;
            st.near_bytes += 2 * m * n * sizeof(double complex);
        }
    }
    st.rank_mean = st.far_entries ? rsum / (double)st.far_entries : 0;
    return st;
}

/* ---------------------------------------------------------------- fill */

static int near_fill(gf_hmatrix *h, block *B, gf_hmatrix_entries entries, void *user, gf_error *err)
{
    const cluster *a = &h->cl[B->s], *b = &h->cl[B->t];
    int m = a->end - a->begin, n = b->end - b->begin;
    B->U = gf_malloc((size_t)m * (size_t)n, sizeof *B->U, err);
    B->V = gf_malloc((size_t)m * (size_t)n, sizeof *B->V, err);
    if (!B->U || !B->V)
        return err->code;
    return entries(user, h->perm + a->begin, m, h->perm + b->begin, n, B->U, B->V, err);
}

static double cnorm2(const double complex *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
    return s;
}

/* Recompression of M ~ U V^T (U m x k, V N x k, column-major): U = Qu Ru, V = Qv Rv,
 * Ru Rv^T = W Sigma Z^H, so M = (Qu W Sigma) (Qv conj(Z))^T; the rank r kept is the smallest
 * with sum_{l >= r} sigma_l^2 <= tol^2 sum_l sigma_l^2. U, V overwritten by the new factors
 * (the first r columns). Returns r, or -1 on a LAPACK failure. */
static int recompress(int m, int N, int k, double complex *U, double complex *V, double tol, double complex *work,
                      double *rwork)
{
    if (k == 0)
        return 0;
    if (k >= m || k >= N)
        return k; /* nothing to gain from the QR (and zgeqrf needs m >= k here) */
    double complex *tu = work, *tv = tu + k, *C = tv + k, *Wm = C + (size_t)k * k, *Zh = Wm + (size_t)k * k;
    double complex *lw = Zh + (size_t)k * k;
    int lwork = 32 * k, info = 0;
    double *sv = rwork, *rw = rwork + k;
    zgeqrf_(&m, &k, U, &m, tu, lw, &lwork, &info);
    if (info)
        return -1;
    zgeqrf_(&N, &k, V, &N, tv, lw, &lwork, &info);
    if (info)
        return -1;
    /* C = Ru Rv^T (both upper triangular k x k) */
    for (int i = 0; i < k; i++)
        for (int j = 0; j < k; j++) {
            double complex acc = 0;
            for (int l = (i > j ? i : j); l < k; l++)
                acc += U[(size_t)l * m + i] * V[(size_t)l * N + j];
            C[(size_t)j * k + i] = acc;
        }
    zgesvd_("A", "A", &k, &k, C, &k, sv, Wm, &k, Zh, &k, lw, &lwork, rw, &info, 1, 1);
    if (info)
        return -1;
    double tot = 0, tail = 0;
    for (int l = 0; l < k; l++)
        tot += sv[l] * sv[l];
    int r = k;
    while (r > 0 && tail + sv[r - 1] * sv[r - 1] <= tol * tol * tot) {
        tail += sv[r - 1] * sv[r - 1];
        r--;
    }
    if (r == 0)
        r = 1;
    /* Qu, Qv explicitly (k columns), then U' = Qu W_r Sigma_r, V' = Qv conj(Z_r) with Z_r^H = rows of Zh */
    zungqr_(&m, &k, &k, U, &m, tu, lw, &lwork, &info);
    if (info)
        return -1;
    zungqr_(&N, &k, &k, V, &N, tv, lw, &lwork, &info);
    if (info)
        return -1;
    /* the products through a copy of the Q's into the tail of the ACA buffers is avoided: the new
     * columns are formed one row at a time in a small vector (k entries) */
    double complex row[k];
    for (int i = 0; i < m; i++) {
        for (int l = 0; l < k; l++)
            row[l] = U[(size_t)l * m + i];
        for (int c = 0; c < r; c++) {
            double complex acc = 0;
            for (int l = 0; l < k; l++)
                acc += row[l] * Wm[(size_t)c * k + l];
            U[(size_t)c * m + i] = acc * sv[c];
        }
    }
    for (int j = 0; j < N; j++) {
        for (int l = 0; l < k; l++)
            row[l] = V[(size_t)l * N + j];
        for (int c = 0; c < r; c++) {
            double complex acc = 0;
            for (int l = 0; l < k; l++)
                acc += row[l] * Zh[(size_t)l * k + c]; /* conj(Z)(l, c) = Zh(c, l) */
            V[(size_t)c * N + j] = acc;
        }
    }
    return r;
}

/* ACA with partial pivoting of M = [D | sigma S] of the block (m x 2n), then recompression. */
static int far_fill(gf_hmatrix *h, block *B, gf_hmatrix_entries entries, void *user, gf_error *err)
{
    const cluster *a = &h->cl[B->s], *b = &h->cl[B->t];
    int m = a->end - a->begin, n = b->end - b->begin, N = 2 * n;
    const int *rows = h->perm + a->begin, *cols = h->perm + b->begin;
    int full = m < N ? m : N; /* the rank of [D | S] is at most this */
    int R = h->opt.max_rank < full ? h->opt.max_rank : full;
    double tol = h->opt.tol, tol_aca = tol / 10;
    size_t M = (size_t)m, NN = (size_t)N;
    double complex *U = gf_malloc(M * (size_t)R, sizeof *U, err);
    double complex *V = gf_malloc(NN * (size_t)R, sizeof *V, err);
    double complex *rs = gf_malloc((size_t)n, sizeof *rs, err), *rd = gf_malloc((size_t)n, sizeof *rd, err);
    double complex *cs = gf_malloc(M, sizeof *cs, err), *cd = gf_malloc(M, sizeof *cd, err);
    char *used = gf_calloc(M, 1, err);
    int rc = GF_OK, k = 0;
    if (!U || !V || !rs || !rd || !cs || !cd || !used) {
        rc = err->code;
        goto out;
    }
    double sigma = 1, fro2 = 0;
    int i = 0, zero_rows = 0, converged = 0;
    while (k < R) {
        used[i] = 1;
        if ((rc = entries(user, rows + i, 1, cols, n, rs, rd, err)))
            goto out;
        if (k == 0 && zero_rows == 0) {
            double ns = sqrt(cnorm2(rs, n)), nd = sqrt(cnorm2(rd, n));
            sigma = ns > 0 && nd > 0 ? nd / ns : 1;
        }
        double complex *v = V + (size_t)k * NN;
        for (int j = 0; j < n; j++) {
            v[j] = rd[j];
            v[n + j] = sigma * rs[j];
        }
        for (int l = 0; l < k; l++) {
            double complex ul = U[(size_t)l * M + i];
            const double complex *vl = V + (size_t)l * NN;
            for (int j = 0; j < N; j++)
                v[j] -= ul * vl[j];
        }
        int jp = 0;
        double best = 0;
        for (int j = 0; j < N; j++) {
            double q = cabs(v[j]);
            if (q > best)
                best = q, jp = j;
        }
        if (best == 0) {
            /* this row is already represented: try the next unused one (a block with several such rows
             * in a row is taken as converged) */
            if (++zero_rows > 3 || k + zero_rows >= m) {
                converged = 1;
                break;
            }
            int next = -1;
            for (int q = 0; q < m; q++)
                if (!used[q]) {
                    next = q;
                    break;
                }
            if (next < 0) {
                converged = 1;
                break;
            }
            i = next;
            continue;
        }
        zero_rows = 0;
        double complex piv = v[jp];
        for (int j = 0; j < N; j++)
            v[j] /= piv;
        int jc = jp < n ? jp : jp - n;
        if ((rc = entries(user, rows, m, cols + jc, 1, cs, cd, err)))
            goto out;
        double complex *u = U + (size_t)k * M;
        for (int q = 0; q < m; q++)
            u[q] = jp < n ? cd[q] : sigma * cs[q];
        for (int l = 0; l < k; l++) {
            double complex vl = V[(size_t)l * NN + jp];
            const double complex *ul = U + (size_t)l * M;
            for (int q = 0; q < m; q++)
                u[q] -= vl * ul[q];
        }
        /* |S_k|_F^2 = |S_{k-1}|_F^2 + 2 Re sum_l (u_l^H u)(v_l^H v)^* ... + |u|^2 |v|^2 */
        double nu = cnorm2(u, m), nv = cnorm2(v, N);
        double complex cross = 0;
        for (int l = 0; l < k; l++) {
            double complex uu = 0, vv = 0;
            const double complex *ul = U + (size_t)l * M, *vl = V + (size_t)l * NN;
            for (int q = 0; q < m; q++)
                uu += conj(ul[q]) * u[q];
            for (int j = 0; j < N; j++)
                vv += conj(vl[j]) * v[j];
            cross += uu * vv;
        }
        fro2 += nu * nv + 2 * creal(cross);
        k++;
        if (sqrt(nu * nv) <= tol_aca * sqrt(fabs(fro2))) {
            converged = 1;
            break;
        }
        int ip = -1;
        best = -1;
        for (int q = 0; q < m; q++)
            if (!used[q] && cabs(u[q]) > best)
                best = cabs(u[q]), ip = q;
        if (ip < 0) {
            converged = 1;
            break;
        }
        i = ip;
    }
    if (!converged && k < full) {
        rc = GF_ERROR(err, GF_ENUMERIC,
                      "bem compressed: a far block of %d x %d panels did not reach the tolerance %g within rank %d "
                      "(raise bem.compressed_max_rank or lower bem.compressed_eta)",
                      m, n, tol, R);
        goto out;
    }
    {
        size_t wsz = 3 * (size_t)k + 3 * (size_t)k * (size_t)k + 32 * (size_t)k + 1;
        double complex *work = gf_malloc(wsz, sizeof *work, err);
        double *rwork = gf_malloc(6 * (size_t)k + 1, sizeof *rwork, err);
        int r = work && rwork ? recompress(m, N, k, U, V, tol, work, rwork) : -2;
        free(work);
        free(rwork);
        if (r == -2) {
            rc = err->code;
            goto out;
        }
        if (r < 0) {
            rc = GF_ERROR(err, GF_ELIB, "bem compressed: LAPACK failed recompressing a %d x %d block", m, n);
            goto out;
        }
        /* undo the scaling of the S part and keep the first r columns */
        for (int c = 0; c < r; c++)
            for (int j = n; j < N; j++)
                V[(size_t)c * NN + (size_t)j] /= sigma;
        size_t used, add = far_bytes(M, (size_t)n, (size_t)r);
#pragma omp atomic capture
        used = h->far_used += add;
        if (h->opt.far_budget && used > h->opt.far_budget) {
            rc = GF_ERROR(err, GF_ENOMEM,
                          "bem compressed: the far blocks need more than the %.2f GiB left for them (ranks above the "
                          "plan's %d; raise bem.compressed_plan_rank to plan for them, or use a coarser mesh)",
                          h->opt.far_budget / 1073741824.0, h->opt.plan_rank);
            goto out;
        }
        B->rank = r;
        /* shrink to the rank kept (a failed shrink keeps the larger arrays) */
        double complex *u2 = realloc(U, sizeof *U * M * (size_t)(r ? r : 1));
        if (u2)
            U = u2;
        double complex *v2 = realloc(V, sizeof *V * NN * (size_t)(r ? r : 1));
        if (v2)
            V = v2;
        B->U = U;
        B->V = V;
        U = V = NULL;
    }
out:
    free(U);
    free(V);
    free(rs);
    free(rd);
    free(cs);
    free(cd);
    free(used);
    return rc;
}

typedef struct block_cost {
    size_t cost;
    int b;
} block_cost;

static int cmp_cost(const void *pa, const void *pb)
{
    const block_cost *a = pa, *b = pb;
    return a->cost < b->cost ? 1 : a->cost > b->cost ? -1 : (a->b > b->b) - (a->b < b->b);
}

int gf_hmatrix_fill(gf_hmatrix *h, gf_hmatrix_entries entries, void *user, gf_error *err)
{
    /* largest blocks first (dynamic schedule): the last ones to finish are small */
    block_cost *order = gf_malloc((size_t)h->nbl, sizeof *order, err);
    if (!order)
        return err->code;
    for (int b = 0; b < h->nbl; b++)
        order[b] = (block_cost){(size_t)size_of(h, h->bl[b].s) * (size_t)size_of(h, h->bl[b].t), b};
    qsort(order, (size_t)h->nbl, sizeof *order, cmp_cost);
    int fail = 0;
    gf_error ferr = {0};
#pragma omp parallel for schedule(dynamic, 1) num_threads(h->opt.threads)
    for (int q = 0; q < h->nbl; q++) {
        int f;
#pragma omp atomic read
        f = fail;
        if (f)
            continue;
        block *B = &h->bl[order[q].b];
        gf_error e = {0};
        int rc = B->far ? far_fill(h, B, entries, user, &e) : near_fill(h, B, entries, user, &e);
        if (rc) {
#pragma omp critical(gf_hmatrix_fail)
            if (!fail) {
                fail = 1;
                ferr = e;
                if (!ferr.code)
                    ferr.code = rc;
            }
        }
    }
    free(order);
    if (fail)
        return GF_ERROR(err, ferr.code, "%s", ferr.message);
    h->filled = 1;
    return GF_OK;
}

/* ---------------------------------------------------------------- products */

void gf_hmatrix_apply(const gf_hmatrix *h, const double complex *XD, const double complex *XS, double complex *Y,
                      int cnt)
{
    int n = h->n, nt = h->opt.threads;
    size_t N = (size_t)n;
    /* vectors in tree order; one accumulator per thread, summed in thread order */
    double complex *xd = malloc(sizeof *xd * N * (size_t)cnt * 2), *xs = xd ? xd + N * (size_t)cnt : NULL;
    double complex *acc = calloc(N * (size_t)cnt * (size_t)nt, sizeof *acc);
    if (!xd || !acc) {
        /* (the plan counts these; failing here leaves Y as NaN, which GMRES reports) */
        for (size_t q = 0; q < N * (size_t)cnt; q++)
            Y[q] = NAN;
        free(xd);
        free(acc);
        return;
    }
    int lost = 0; /* a thread without its work vector: the product is reported as NaN */
    for (int c = 0; c < cnt; c++)
        for (int k = 0; k < n; k++) {
            xd[(size_t)c * N + k] = XD ? XD[(size_t)c * N + h->perm[k]] : 0;
            xs[(size_t)c * N + k] = XS ? XS[(size_t)c * N + h->perm[k]] : 0;
        }
#pragma omp parallel num_threads(nt)
    {
        int t = omp_get_thread_num();
        double complex *y = acc + (size_t)t * N * (size_t)cnt;
        int rmax = h->opt.max_rank;
        /* [rank][cnt] V^T x of a far block for all vectors at once (one pass over each block) */
        double complex *tmp = malloc(sizeof *tmp * (size_t)(rmax > 0 ? rmax : 1) * (size_t)cnt);
        const double complex one = 1, zero = 0;
        if (!tmp) {
#pragma omp atomic write
            lost = 1;
        }
#pragma omp for schedule(static)
        for (int q = 0; q < h->nbl; q++) {
            const block *B = &h->bl[q];
            const cluster *a = &h->cl[B->s], *b = &h->cl[B->t];
            int m = a->end - a->begin, nb = b->end - b->begin, ld = n;
            /* the vectors' rows of the block as column-major matrices (rows x cnt, leading dimension n) */
            const double complex *vd = xd + b->begin, *vs = xs + b->begin;
            double complex *yo = y + a->begin;
            if (!B->far) {
                /* near blocks are row-major m x nb, i.e. column-major nb x m: Y += B^T-view X */
                cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, cnt, nb, &one, B->V, nb, vd, ld, &one, yo, ld);
                cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, m, cnt, nb, &one, B->U, nb, vs, ld, &one, yo, ld);
            } else if (B->rank > 0 && tmp) {
                int r = B->rank, N2 = 2 * nb;
                /* tmp = V_D^T XD + V_S^T XS (V column-major 2nb x r), then Y += U tmp */
                cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, r, cnt, nb, &one, B->V, N2, vd, ld, &zero, tmp, r);
                cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, r, cnt, nb, &one, B->V + nb, N2, vs, ld, &one, tmp, r);
                cblas_zgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, cnt, r, &one, B->U, m, tmp, r, &one, yo, ld);
            }
        }
        free(tmp);
    }
    for (int c = 0; c < cnt; c++)
        for (int k = 0; k < n; k++) {
            double complex s = 0;
            for (int t = 0; t < nt; t++)
                s += acc[((size_t)t * (size_t)cnt + (size_t)c) * N + (size_t)k];
            Y[(size_t)c * N + h->perm[k]] = lost ? NAN : s;
        }
    free(xd);
    free(acc);
}

/* ---------------------------------------------------------------- near field of the system */

typedef struct near_entry {
    int col;
    double mag;
    double complex val;
} near_entry;

static int cmp_mag(const void *pa, const void *pb)
{
    const near_entry *a = pa, *b = pb;
    return (a->mag < b->mag) - (a->mag > b->mag);
}

static int cmp_col(const void *pa, const void *pb)
{
    const near_entry *a = pa, *b = pb;
    return (a->col > b->col) - (a->col < b->col);
}

int gf_hmatrix_near_system(const gf_hmatrix *h, int keep, int **rowptr, int **col, double complex **val, gf_error *err)
{
    int n = h->n;
    *rowptr = NULL;
    *col = NULL;
    *val = NULL;
    /* near blocks of each row (leaf) cluster: blocks are pairs of leaves, so a row's near field is
     * the union of the blocks whose row cluster holds it */
    int *first = gf_malloc((size_t)h->ncl, sizeof *first, err), *next = gf_malloc((size_t)h->nbl + 1, sizeof *next, err);
    int *cnt = gf_calloc((size_t)n, sizeof *cnt, err);
    int *pos = gf_malloc((size_t)n, sizeof *pos, err);
    near_entry *buf = NULL;
    int rc = GF_OK;
    if (!first || !next || !cnt || !pos) {
        rc = err->code;
        goto out;
    }
    for (int c = 0; c < h->ncl; c++)
        first[c] = -1;
    int widest = 0;
    for (int b = 0; b < h->nbl; b++)
        if (!h->bl[b].far) {
            next[b] = first[h->bl[b].s];
            first[h->bl[b].s] = b;
        }
    for (int c = 0; c < h->ncl; c++) {
        int w = 0;
        for (int b = first[c]; b >= 0; b = next[b])
            w += size_of(h, h->bl[b].t);
        widest = w > widest ? w : widest;
    }
    buf = gf_malloc((size_t)widest + 1, sizeof *buf, err);
    size_t cap = (size_t)n * (size_t)(keep + 1);
    *rowptr = gf_malloc((size_t)n + 1, sizeof **rowptr, err);
    *col = gf_malloc(cap, sizeof **col, err);
    *val = gf_malloc(cap, sizeof **val, err);
    if (!buf || !*rowptr || !*col || !*val) {
        rc = err->code;
        goto out;
    }
    /* rows in panel order: first collect each row's kept entries in tree order, then place them */
    for (int k = 0; k < n; k++)
        pos[h->perm[k]] = k;
    near_entry *kept = gf_malloc(cap, sizeof *kept, err);
    if (!kept) {
        rc = err->code;
        goto out;
    }
    for (int c = 0; c < h->ncl; c++) {
        if (first[c] < 0)
            continue;
        const cluster *a = &h->cl[c];
        for (int k = a->begin; k < a->end; k++) {
            int i = h->perm[k], w = 0, r = k - a->begin, has_diag = 0;
            for (int b = first[c]; b >= 0; b = next[b]) {
                const block *B = &h->bl[b];
                const cluster *t = &h->cl[B->t];
                int nb = t->end - t->begin;
                for (int q = 0; q < nb; q++) {
                    int j = h->perm[t->begin + q];
                    double complex v = j < h->nbody ? (i == j && i < h->nbody ? 2 * M_PI : 0.0) - B->V[(size_t)r * nb + q]
                                                    : B->U[(size_t)r * nb + q];
                    buf[w++] = (near_entry){.col = j, .mag = cabs(v), .val = v};
                }
            }
            qsort(buf, (size_t)w, sizeof *buf, cmp_mag);
            int nk = w < keep ? w : keep;
            for (int q = 0; q < nk; q++)
                has_diag |= buf[q].col == i;
            if (!has_diag)
                for (int q = nk; q < w; q++)
                    if (buf[q].col == i) {
                        buf[nk++] = buf[q];
                        break;
                    }
            qsort(buf, (size_t)nk, sizeof *buf, cmp_col);
            memcpy(kept + (size_t)k * (size_t)(keep + 1), buf, sizeof *buf * (size_t)nk);
            cnt[i] = nk;
        }
    }
    (*rowptr)[0] = 0;
    for (int i = 0; i < n; i++) {
        const near_entry *e = kept + (size_t)pos[i] * (size_t)(keep + 1);
        for (int q = 0; q < cnt[i]; q++) {
            (*col)[(*rowptr)[i] + q] = e[q].col;
            (*val)[(*rowptr)[i] + q] = e[q].val;
        }
        (*rowptr)[i + 1] = (*rowptr)[i] + cnt[i];
    }
    free(kept);
out:
    free(first);
    free(next);
    free(cnt);
    free(pos);
    free(buf);
    if (rc) {
        gf_free_ptr(rowptr);
        gf_free_ptr(col);
        gf_free_ptr(val);
    }
    return rc;
}
