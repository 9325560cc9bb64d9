/* The BEM's compressed solve of one frequency: influence matrices as a hierarchical matrix
 * (solver/bem/bem_hmatrix.h), GMRES with the near-field preconditioner. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/bem/bem.h"
#include "solver/bem/bem_hmatrix.h"
#include "solver/base/clock.h"

static gf_hmatrix_options hm_options(const gf_bem_options *opt, int threads)
{
    return (gf_hmatrix_options){.eta = opt->compressed.eta,
                                .tol = opt->compressed.tol,
                                .leaf = opt->compressed.leaf,
                                .max_rank = opt->compressed.max_rank,
                                .plan_rank = opt->compressed.plan_rank < opt->compressed.max_rank
                                                 ? opt->compressed.plan_rank
                                                 : opt->compressed.max_rank,
                                .threads = threads > 0 ? threads : 1};
}

/* Entries per field point (row) and panel (column) by the kernel's influence(): the same
 * function as the dense assembly's entry-by-entry path, Rankine and wave parts together; D of the
 * lid columns is not used (bem.h) and set to 0. */
typedef struct entry_ctx {
    const gf_bem_compressed_job *job;
} entry_ctx;

static int entries(void *user, const int *rows, int m, const int *cols, int n, double complex *S, double complex *D,
                   gf_error *err)
{
    const gf_bem_compressed_job *J = ((const entry_ctx *)user)->job;
    for (int r = 0; r < m; r++) {
        const double *x = J->panel[rows[r]].centroid;
        for (int c = 0; c < n; c++) {
            int j = cols[c];
            double complex s = 0, d = 0;
            int rc = J->kernel->influence(J->state, &J->panel[j], x, rows[r] == j, &s, &d, err);
            if (rc)
                return rc;
            if (!isfinite(creal(s)) || !isfinite(cimag(s)) || !isfinite(creal(d)) || !isfinite(cimag(d)))
                return GF_ERROR(err, GF_ENUMERIC,
                                "bem compressed: influence of panel %d at the centroid of panel %d is not finite at "
                                "w = %g rad/s",
                                j + 1, rows[r] + 1, J->omega);
            S[(size_t)r * n + c] = s;
            D[(size_t)r * n + c] = j < J->nw ? d : 0;
        }
    }
    return GF_OK;
}

/* The system's product Y = A X = 2 pi X (body rows) - D X_body + S X_lid. */
typedef struct system_op {
    const gf_hmatrix *hm;
    int nw, na;
    double complex *work; /* [2][cnt max][na] */
    int cnt_max;
} system_op;

static void system_apply(void *user, const double complex *X, double complex *Y, int cnt)
{
    system_op *o = user;
    size_t NA = (size_t)o->na;
    double complex *xd = o->work, *xs = o->work + (size_t)o->cnt_max * NA;
    for (int c = 0; c < cnt; c++)
        for (int j = 0; j < o->na; j++) {
            double complex v = X[(size_t)c * NA + j];
            xd[(size_t)c * NA + j] = j < o->nw ? -v : 0;
            xs[(size_t)c * NA + j] = j < o->nw ? 0 : v;
        }
    gf_hmatrix_apply(o->hm, xd, xs, Y, cnt);
    for (int c = 0; c < cnt; c++)
        for (int i = 0; i < o->nw; i++)
            Y[(size_t)c * NA + i] += 2 * M_PI * X[(size_t)c * NA + i];
}

static int keep_of(const gf_bem_options *opt) { return opt->linear.near_per_row > 0 ? opt->linear.near_per_row : 32; }

/* Bytes of the solve with the blocks of hm: the blocks (far at the plan's rank); GMRES's bases and
 * sparse factors; the near-field CSR and its selection; the products' copies (2 + threads
 * accumulators inside gf_hmatrix_apply, 2 in system_apply). */
static size_t solve_bytes(const gf_hmatrix *hm, int na, int nrhs, const gf_bem_options *opt, int threads)
{
    size_t N = (size_t)na, K = (size_t)keep_of(opt) + 1, T = (size_t)(threads > 0 ? threads : 1);
    gf_linear_options lo = opt->linear;
    lo.method = GF_LINEAR_COMPRESSED;
    return gf_hmatrix_plan_bytes(hm) + gf_linear_memory(na, nrhs, GF_LINEAR_COMPRESSED, &lo) +
           N * K * (sizeof(int) + sizeof(double complex) + 32) + (4 + T) * N * (size_t)nrhs * sizeof(double complex);
}

int gf_bem_compressed_plan(int nw, int na, const double (*centroid)[3], int nrhs, const gf_bem_options *opt,
                           int threads, size_t *bytes, gf_hmatrix_stats *st, gf_error *err)
{
    gf_hmatrix_options ho = hm_options(opt, threads);
    gf_hmatrix *hm = gf_hmatrix_alloc(na, nw, centroid, &ho, err);
    if (!hm)
        return err->code;
    *bytes = solve_bytes(hm, na, nrhs, opt, ho.threads);
    *st = gf_hmatrix_plan(hm);
    gf_hmatrix_free(&hm);
    return GF_OK;
}

int gf_bem_compressed_solve(gf_bem_compressed_job *J, gf_error *err)
{
    int na = J->na, nw = J->nw, nrhs = J->nrhs, rc = GF_OK;
    size_t NA = (size_t)na, NW = (size_t)nw;
    gf_hmatrix_options ho = hm_options(J->opt, J->threads);
    double(*xc)[3] = gf_malloc(NA, sizeof *xc, err);
    if (!xc)
        return err->code;
    for (int i = 0; i < na; i++)
        memcpy(xc[i], J->panel[i].centroid, sizeof xc[i]);
    gf_hmatrix *hm = gf_hmatrix_alloc(na, nw, (const double(*)[3])xc, &ho, err);
    free(xc);
    if (!hm)
        return err->code;
    /* what the far blocks may take: the budget less everything else of the plan */
    if (J->memory_avail) {
        size_t other = solve_bytes(hm, na, nrhs, J->opt, ho.threads) - gf_hmatrix_plan(hm).far_bytes;
        gf_hmatrix_free(&hm);
        ho.far_budget = J->memory_avail > other ? J->memory_avail - other : 1;
        if (!(xc = gf_malloc(NA, sizeof *xc, err)))
            return err->code;
        for (int i = 0; i < na; i++)
            memcpy(xc[i], J->panel[i].centroid, sizeof xc[i]);
        hm = gf_hmatrix_alloc(na, nw, (const double(*)[3])xc, &ho, err);
        free(xc);
        if (!hm)
            return err->code;
    }
    int *rowptr = NULL, *col = NULL;
    double complex *val = NULL, *v = NULL;
    gf_linear_solver *ls = NULL;
    system_op sop = {.hm = hm, .nw = nw, .na = na, .cnt_max = nrhs};
    entry_ctx ctx = {.job = J};
    double t0 = gf_wall_time();
    if ((rc = gf_hmatrix_fill(hm, entries, &ctx, err)))
        goto out;
    J->time_fill = gf_wall_time() - t0;
    t0 = gf_wall_time();
    J->stats = gf_hmatrix_stats_of(hm);
    /* right-hand sides -S v_n (v_n on the body columns, 0 on the lid) */
    v = gf_calloc(NA * (size_t)nrhs, sizeof *v, err);
    sop.work = gf_malloc(2 * NA * (size_t)nrhs, sizeof *sop.work, err);
    if (!v || !sop.work) {
        rc = err->code;
        goto out;
    }
    for (int r = 0; r < nrhs; r++)
        for (int j = 0; j < nw; j++)
            v[(size_t)r * NA + j] = -J->vn[(size_t)r * NW + j];
    gf_hmatrix_apply(hm, NULL, v, J->x, nrhs);
    if ((rc = gf_hmatrix_near_system(hm, keep_of(J->opt), &rowptr, &col, &val, err)))
        goto out;
    gf_linear_options lo = J->opt->linear;
    lo.method = GF_LINEAR_COMPRESSED;
    lo.nrhs = nrhs;
    lo.threads = ho.threads;
    lo.memory_limit = J->memory_avail;
    gf_linear_operator op = {.apply = system_apply, .user = &sop, .near_rowptr = rowptr, .near_col = col, .near_val = val};
    if (!(ls = gf_linear_solver_alloc(na, &lo, err)) || (rc = gf_linear_solver_factor_operator(ls, &op, err)) ||
        (rc = gf_linear_solver_solve(ls, J->x, nrhs, err))) {
        rc = rc ? rc : err->code;
        goto out;
    }
    J->iterations = gf_linear_solver_stats(ls).iterations;
    J->time_solve = gf_wall_time() - t0;
out:
    gf_linear_solver_free(&ls);
    free(rowptr);
    free(col);
    free(val);
    free(v);
    free(sop.work);
    gf_hmatrix_free(&hm);
    return rc;
}
