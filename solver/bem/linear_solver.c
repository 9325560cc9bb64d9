/* Dense LU (LAPACK) and near-field-preconditioned GMRES (UMFPACK) behind one interface.
 * See solver/bem/linear_solver.h. */
#include "solver/bem/linear_solver.h"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#include "solver/base/clock.h"
#include "solver/base/lapack.h"

typedef struct gf_linear_method {
    const char *name;
    int (*factor)(gf_linear_solver *s, const int *rowptr, const int *col, gf_error *err);
    int (*solve)(gf_linear_solver *s, double complex *b, int nrhs, gf_error *err);
    void (*release)(gf_linear_solver *s);
} gf_linear_method;

struct gf_linear_solver {
    int n;                          /* unknowns */
    gf_linear_options opt;          /* with defaults filled in */
    int method;                     /* resolved gf_linear_method_id */
    const gf_linear_method *m;      /* strategy */
    double complex *A;              /* [n][n] row-major: LU factors (lu) or the matrix (gmres) */
    int *ipiv;                      /* [n] LU pivots */
    int factored;                   /* 1 after a successful factor */
    /* GMRES preconditioner: P^T in compressed-column form = P in CSR */
    SuiteSparse_long *Pp;           /* [n + 1] row pointers */
    SuiteSparse_long *Pi;           /* [nnz] column indices */
    double complex *Px;             /* [nnz] values */
    void *numeric;                  /* UMFPACK numeric factorisation */
    const gf_linear_operator *op;   /* compressed: the operator in place of A (else NULL) */
    gf_linear_stats stats;
};

static gf_linear_options with_defaults(const gf_linear_options *o)
{
    gf_linear_options d = o ? *o : (gf_linear_options){0};
    if (d.restart <= 0)
        d.restart = 80;
    if (d.max_iter <= 0)
        d.max_iter = 2000;
    if (d.near_per_row <= 0)
        d.near_per_row = 32;
    if (d.nrhs <= 0)
        d.nrhs = 1;
    if (d.gmres_iterations <= 0)
        d.gmres_iterations = GF_LINEAR_GMRES_ITERATIONS;
    if (d.threads <= 0)
        d.threads = omp_get_max_threads();
    return d;
}

const char *gf_linear_method_name(int method)
{
    return method == GF_LINEAR_LU            ? "lu"
           : method == GF_LINEAR_GMRES       ? "gmres"
           : method == GF_LINEAR_COMPRESSED ? "compressed"
                                             : "auto";
}

/* The automatic choice, for n unknowns and o.nrhs right-hand sides per factorisation.
 *
 * Memory. Both methods keep the dense n x n matrix (16 n^2 bytes): LU factorises it in place
 * (plus n pivots), GMRES reads it in every product and adds its Krylov bases, nrhs (restart + 1)
 * n complex numbers, and the sparse near-field factors (gf_linear_memory). So memory is never a
 * reason for GMRES: when the matrix and GMRES's work do not fit in memory_limit, LU.
 *
 * Cost: the estimated time of each, by a model of its kernels (rates of OpenBLAS's Haswell
 * kernels on one core, one thread; only the ratio of the two matters):
 *   - zgetrf: (8/3) n^3 flops at 53 GFLOP/s (18.4 s for n = 7135: 9.7e11 flops), 0.0189 ns a flop;
 *   - a pass of A times k columns (cblas_zgemm, n = 6000, k = 1..42): n^2 (2.1 + 0.15 k) ns,
 *     2.1 ns an entry to read and pack A whatever k, 0.15 ns an entry and column (53 GFLOP/s);
 *     zgetrs, the forward and back substitution, is taken as one such pass;
 *   - the preconditioner, one UMFPACK solve of the near-field factors: 300 ns an unknown
 *     (perf: 4.4 s for 50 x 42 solves at n = 7135);
 *   - GMRES: it iterations, each a pass of A times the nrhs right-hand sides in lockstep and nrhs
 *     preconditioner solves; then the true residuals, one more pass. The Gram-Schmidt (4 % of
 *     the solve at n = 7135, perf) and the set-up of the preconditioner (under 1 %) are left out.
 *   LU     0.0189 (8/3) n^3 + n^2 (2.1 + 0.15 nrhs)
 *   GMRES  it [n^2 (2.1 + 0.15 nrhs) + 300 n nrhs] + n^2 (2.1 + 0.15 nrhs)
 * The iterations are known only after the solve, and a GMRES that needs many takes far longer
 * than the LU, whose cost is known exactly; so the model assumes gmres_iterations (default
 * GF_LINEAR_GMRES_ITERATIONS, see linear_solver.h). The model's LU time is within 2 % of the
 * LU's on the whole tug (7135 and 16,398 unknowns); its GMRES time leaves the Gram-Schmidt out
 * and runs low, which the doubled iteration count more than covers. Crossover at 110 iterations: 7100 unknowns
 * with 6 right-hand sides, 7500 with 7, 19,700 with 42 (6 modes and 36 headings), 31,700 with 78. */
int gf_linear_choose(int n, const gf_linear_options *opt)
{
    gf_linear_options o = with_defaults(opt);
    if (o.method == GF_LINEAR_LU || o.method == GF_LINEAR_GMRES || o.method == GF_LINEAR_COMPRESSED)
        return o.method;
    const double ns_flop_lu = 0.0189, ns_entry = 2.1, ns_entry_column = 0.15, ns_precond_unknown = 300;
    double N = n, k = o.nrhs;
    if (o.memory_limit) {
        double need = 16.0 * N * N + (double)gf_linear_memory(n, o.nrhs, GF_LINEAR_GMRES, &o);
        if (need > (double)o.memory_limit)
            return GF_LINEAR_LU;
    }
    double pass = N * N * (ns_entry + ns_entry_column * k);
    double lu = ns_flop_lu * 8.0 / 3.0 * N * N * N + pass;
    double gmres = o.gmres_iterations * (pass + ns_precond_unknown * N * k) + pass;
    return lu <= gmres ? GF_LINEAR_LU : GF_LINEAR_GMRES;
}

size_t gf_linear_memory(int n, int nrhs, int method, const gf_linear_options *opt)
{
    gf_linear_options o = with_defaults(opt);
    o.method = method;
    o.nrhs = nrhs;
    int m = method == GF_LINEAR_LU || method == GF_LINEAR_GMRES || method == GF_LINEAR_COMPRESSED ? method
                                                                                               : gf_linear_choose(n, &o);
    size_t N = (size_t)n;
    if (m == GF_LINEAR_LU)
        return N * sizeof(int);
    size_t k = (size_t)(o.near_per_row < n ? o.near_per_row : n);
    /* Krylov bases, Hessenbergs, two work blocks, sparse matrix and a generous 8x fill for its LU */
    return (size_t)nrhs * ((size_t)(o.restart + 1) * N + (size_t)(o.restart + 1) * (size_t)o.restart) * 16 +
           3 * (size_t)nrhs * N * 16 + N * k * (16 + 8) * 9;
}

size_t gf_memory_available(void)
{
    FILE *f = fopen("/proc/meminfo", "r");
    if (!f)
        return 0;
    char line[256];
    size_t kb = 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "MemAvailable: %zu kB", &kb) == 1)
            break;
    fclose(f);
    return kb * 1024;
}

double gf_memory_peak(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return NAN;
    char line[256];
    double kb = NAN;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "VmHWM: %lf kB", &kb) == 1)
            break;
    fclose(f);
    return kb * 1024.0;
}

/* ---------------------------------------------------------------- LU */

static int lu_factor(gf_linear_solver *s, const int *rowptr, const int *col, gf_error *err)
{
    (void)rowptr;
    (void)col;
    if (!s->ipiv && !(s->ipiv = gf_malloc((size_t)s->n, sizeof(int), err)))
        return err->code;
    int n = s->n, info = 0;
    /* Row-major A is column-major A^T: factorise A^T = P L U, solve with trans = 'T'. */
    zgetrf_(&n, &n, s->A, &n, s->ipiv, &info);
    if (info > 0)
        return GF_ERROR(err, GF_ENUMERIC, "LU: the %d x %d influence matrix is singular (zero pivot %d)", n, n, info);
    if (info < 0)
        return GF_ERROR(err, GF_ELIB, "LU: zgetrf argument %d invalid", -info);
    s->stats.factor_flops = 8.0 / 3.0 * (double)n * n * n;
    return GF_OK;
}

static int lu_solve(gf_linear_solver *s, double complex *b, int nrhs, gf_error *err)
{
    int n = s->n, info = 0;
    zgetrs_("T", &n, &nrhs, s->A, &n, s->ipiv, b, &n, &info, 1);
    if (info != 0)
        return GF_ERROR(err, GF_ELIB, "LU: zgetrs argument %d invalid", -info);
    return GF_OK;
}

static void lu_release(gf_linear_solver *s) { gf_free_ptr(&s->ipiv); }

/* ---------------------------------------------------------------- GMRES */

static int cmp_long(const void *a, const void *b)
{
    SuiteSparse_long x = *(const SuiteSparse_long *)a, y = *(const SuiteSparse_long *)b;
    return (x > y) - (x < y);
}

/* Indices of the k largest |row[j]| (k-th order statistic by quickselect on a copy), plus
 * the diagonal. */
static int select_row(const double complex *row, int n, int i, int k, double *mag, int *idx, SuiteSparse_long *out)
{
    if (k >= n) {
        for (int j = 0; j < n; j++)
            out[j] = j;
        return n;
    }
    for (int j = 0; j < n; j++) {
        mag[j] = cabs(row[j]);
        idx[j] = j;
    }
    int lo = 0, hi = n - 1, want = k - 1; /* place the k largest in idx[0..k-1] */
    while (lo < hi) {
        double pivot = mag[idx[(lo + hi) / 2]];
        int a = lo, b = hi;
        while (a <= b) {
            while (mag[idx[a]] > pivot)
                a++;
            while (mag[idx[b]] < pivot)
                b--;
            if (a <= b) {
                int t = idx[a];
                idx[a] = idx[b];
                idx[b] = t;
                a++;
                b--;
            }
        }
        if (want <= b)
            hi = b;
        else if (want >= a)
            lo = a;
        else
            break;
    }
    int cnt = 0, has_diag = 0;
    for (int j = 0; j < k; j++) {
        out[cnt++] = idx[j];
        has_diag |= idx[j] == i;
    }
    if (!has_diag)
        out[cnt++] = i;
    return cnt;
}

/* The preconditioner's entries of an operator (compressed): its CSR copied as it is. */
static int operator_pattern(gf_linear_solver *s, gf_error *err)
{
    const gf_linear_operator *op = s->op;
    int n = s->n;
    size_t nnz = (size_t)op->near_rowptr[n];
    s->Pp = gf_malloc((size_t)n + 1, sizeof *s->Pp, err);
    s->Pi = gf_malloc(nnz ? nnz : 1, sizeof *s->Pi, err);
    s->Px = gf_malloc(nnz ? nnz : 1, sizeof *s->Px, err);
    if (!s->Pp || !s->Pi || !s->Px)
        return err->code;
    for (int i = 0; i <= n; i++)
        s->Pp[i] = op->near_rowptr[i];
    for (size_t q = 0; q < nnz; q++) {
        if (op->near_col[q] < 0 || op->near_col[q] >= n)
            return GF_ERROR(err, GF_EINVAL, "GMRES preconditioner: operator's near-field column %d out of 0..%d",
                            op->near_col[q], n - 1);
        s->Pi[q] = op->near_col[q];
        s->Px[q] = op->near_val[q];
    }
    return GF_OK;
}

static int gmres_factor(gf_linear_solver *s, const int *rowptr, const int *col, gf_error *err)
{
    int n = s->n;
    if (s->op) {
        gf_free_ptr(&s->Pp);
        gf_free_ptr(&s->Pi);
        gf_free_ptr(&s->Px);
        int rc = operator_pattern(s, err);
        if (rc)
            return rc;
        goto factorise;
    }
    int k = s->opt.near_per_row < n ? s->opt.near_per_row : n;
    size_t nnz_max = rowptr ? (size_t)rowptr[n] + (size_t)n : (size_t)n * (size_t)(k + 1);
    gf_free_ptr(&s->Pp);
    gf_free_ptr(&s->Pi);
    gf_free_ptr(&s->Px);
    s->Pp = gf_malloc((size_t)n + 1, sizeof *s->Pp, err);
    s->Pi = gf_malloc(nnz_max, sizeof *s->Pi, err);
    s->Px = gf_malloc(nnz_max, sizeof *s->Px, err);
    if (!s->Pp || !s->Pi || !s->Px)
        return err->code;
    int bad_pattern = -1;
    s->Pp[0] = 0;
    if (rowptr) {
        for (int i = 0; i < n; i++) {
            SuiteSparse_long *o = s->Pi + s->Pp[i];
            int cnt = 0, has_diag = 0;
            for (int q = rowptr[i]; q < rowptr[i + 1]; q++) {
                if (col[q] < 0 || col[q] >= n) {
                    bad_pattern = i;
                    break;
                }
                o[cnt++] = col[q];
                has_diag |= col[q] == i;
            }
            if (!has_diag)
                o[cnt++] = i;
            qsort(o, (size_t)cnt, sizeof *o, cmp_long);
            int u = 0; /* drop duplicates */
            for (int q = 0; q < cnt; q++)
                if (q == 0 || o[q] != o[u - 1])
                    o[u++] = o[q];
            s->Pp[i + 1] = s->Pp[i] + u;
        }
        if (bad_pattern >= 0)
            return GF_ERROR(err, GF_EINVAL, "GMRES preconditioner: near-field pattern row %d has a column out of 0..%d",
                            bad_pattern, n - 1);
    } else {
        /* Every row selects its own entries: parallel, then compacted in row order. */
        int *cnts = gf_malloc((size_t)n, sizeof(int), err);
        SuiteSparse_long *tmp = gf_malloc((size_t)n * (size_t)(k + 1), sizeof(SuiteSparse_long), err);
        if (!cnts || !tmp) {
            free(cnts);
            free(tmp);
            return err->code;
        }
        int fail = 0;
#pragma omp parallel num_threads(s->opt.threads)
        {
            double *mag = malloc(sizeof(double) * (size_t)n);
            int *idx = malloc(sizeof(int) * (size_t)n);
            if (!mag || !idx) {
#pragma omp atomic write
                fail = 1;
            } else {
#pragma omp for schedule(static)
                for (int i = 0; i < n; i++) {
                    SuiteSparse_long *o = tmp + (size_t)i * (size_t)(k + 1);
                    cnts[i] = select_row(s->A + (size_t)i * n, n, i, k, mag, idx, o);
                    qsort(o, (size_t)cnts[i], sizeof *o, cmp_long);
                }
            }
            free(mag);
            free(idx);
        }
        if (fail) {
            free(cnts);
            free(tmp);
            return GF_ERROR(err, GF_ENOMEM, "GMRES preconditioner: out of memory selecting the near field");
        }
        for (int i = 0; i < n; i++) {
            memcpy(s->Pi + s->Pp[i], tmp + (size_t)i * (size_t)(k + 1), sizeof(SuiteSparse_long) * (size_t)cnts[i]);
            s->Pp[i + 1] = s->Pp[i] + cnts[i];
        }
        free(cnts);
        free(tmp);
    }
    for (int i = 0; i < n; i++)
        for (SuiteSparse_long q = s->Pp[i]; q < s->Pp[i + 1]; q++)
            s->Px[q] = s->A[(size_t)i * n + (size_t)s->Pi[q]];
factorise:;
    /* The CSR arrays of P are the compressed columns of P^T; UMFPACK factorises P^T and
     * solves with UMFPACK_Aat, i.e. (P^T)^T x = P x = b. Packed complex: Az = NULL. */
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_zl_defaults(control);
    void *symbolic = NULL;
    SuiteSparse_long st = umfpack_zl_symbolic(n, n, s->Pp, s->Pi, (double *)s->Px, NULL, &symbolic, control, info);
    if (st != UMFPACK_OK)
        return GF_ERROR(err, st == UMFPACK_ERROR_out_of_memory ? GF_ENOMEM : GF_ELIB,
                        "GMRES preconditioner: UMFPACK symbolic analysis failed (status %ld)", (long)st);
    if (s->numeric)
        umfpack_zl_free_numeric(&s->numeric);
    st = umfpack_zl_numeric(s->Pp, s->Pi, (double *)s->Px, NULL, symbolic, &s->numeric, control, info);
    umfpack_zl_free_symbolic(&symbolic);
    if (st != UMFPACK_OK) {
        if (s->numeric)
            umfpack_zl_free_numeric(&s->numeric);
        return GF_ERROR(err, st == UMFPACK_ERROR_out_of_memory ? GF_ENOMEM : GF_ENUMERIC,
                        "GMRES preconditioner: UMFPACK factorisation of the near-field matrix failed (status %ld%s)",
                        (long)st, st == UMFPACK_WARNING_singular_matrix ? ", singular" : "");
    }
    s->stats.factor_flops = info[UMFPACK_FLOPS];
    return GF_OK;
}

/* x = P^{-1} b */
static int precond(gf_linear_solver *s, const double complex *b, double complex *x, gf_error *err)
{
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_zl_defaults(control);
    control[UMFPACK_IRSTEP] = 0; /* an approximate inverse is all GMRES needs */
    SuiteSparse_long st = umfpack_zl_solve(UMFPACK_Aat, s->Pp, s->Pi, (double *)s->Px, NULL, (double *)x, NULL,
                                           (const double *)b, NULL, s->numeric, control, info);
    if (st != UMFPACK_OK && st != UMFPACK_WARNING_singular_matrix)
        return GF_ERROR(err, GF_ELIB, "GMRES preconditioner: UMFPACK solve failed (status %ld)", (long)st);
    return GF_OK;
}

/* Y[k] = A X[k] for k < cnt (one zgemm over the row-major A, i.e. column-major A^T). */
static void matvec(const gf_linear_solver *s, const double complex *X, double complex *Y, int cnt)
{
    if (s->op) {
        s->op->apply(s->op->user, X, Y, cnt);
        return;
    }
    const double complex one = 1, zero = 0;
    cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, s->n, cnt, s->n, &one, s->A, s->n, X, s->n, &zero, Y, s->n);
}

static double norm2(const double complex *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
    return sqrt(s);
}

/* Work arrays of a GMRES solve: nrhs right-hand sides of n unknowns, restart m. */
typedef struct gmres_work {
    int n, m, nrhs;
    size_t N;
    double complex *V;       /* [k][m + 1][n] the Krylov bases */
    double complex *H;       /* [k][m + 1][m] the Hessenberg matrices, rotated to upper triangular */
    double complex *G;       /* [k][m + 1] the rotated |r| e_1 */
    double complex *CS, *SN; /* [k][m] the Givens rotations (CS real) */
    double complex *X;       /* [k][n] solutions */
    double complex *Z, *W;   /* [k][n] work blocks */
    double *bnorm, *res;     /* [k] |b| and the relative residual */
    int *done, *act, *iters; /* [k] converged, the right-hand sides of a cycle, iterations */
} gmres_work;

static void gmres_work_free(gmres_work *w)
{
    free(w->V);
    free(w->H);
    free(w->G);
    free(w->CS);
    free(w->SN);
    free(w->X);
    free(w->Z);
    free(w->W);
    free(w->bnorm);
    free(w->res);
    free(w->done);
    free(w->act);
    free(w->iters);
}

static int gmres_work_alloc(gmres_work *w, int n, int m, int nrhs, gf_error *err)
{
    size_t N = (size_t)n;
    *w = (gmres_work){.n = n, .m = m, .nrhs = nrhs, .N = N};
    w->V = gf_malloc((size_t)nrhs * (size_t)(m + 1) * N, sizeof *w->V, err);
    w->H = gf_calloc((size_t)nrhs * (size_t)(m + 1) * (size_t)m, sizeof *w->H, err);
    w->G = gf_malloc((size_t)nrhs * (size_t)(m + 1), sizeof *w->G, err);
    w->CS = gf_malloc((size_t)nrhs * (size_t)m, sizeof *w->CS, err);
    w->SN = gf_malloc((size_t)nrhs * (size_t)m, sizeof *w->SN, err);
    w->X = gf_calloc((size_t)nrhs * N, sizeof *w->X, err);
    w->Z = gf_malloc((size_t)nrhs * N, sizeof *w->Z, err);
    w->W = gf_malloc((size_t)nrhs * N, sizeof *w->W, err);
    w->bnorm = gf_malloc((size_t)nrhs, sizeof *w->bnorm, err);
    w->res = gf_malloc((size_t)nrhs, sizeof *w->res, err);
    w->done = gf_calloc((size_t)nrhs, sizeof *w->done, err);
    w->act = gf_malloc((size_t)nrhs, sizeof *w->act, err);
    w->iters = gf_calloc((size_t)nrhs, sizeof *w->iters, err);
    if (!w->V || !w->H || !w->G || !w->CS || !w->SN || !w->X || !w->Z || !w->W || !w->bnorm || !w->res || !w->done ||
        !w->act || !w->iters)
        return err->code;
    return GF_OK;
}

/* The residuals r = b - A x of the unconverged right-hand sides into W (b itself on the first
 * cycle, x = 0), their indices in act[0 .. na); returns na. */
static int cycle_residuals(const gf_linear_solver *s, gmres_work *w, const double complex *b, int first)
{
    int n = w->n, na = 0;
    size_t N = w->N;
    for (int k = 0; k < w->nrhs; k++)
        if (!w->done[k])
            w->act[na++] = k;
    if (na == 0)
        return 0;
    if (first) {
        for (int a = 0; a < na; a++)
            memcpy(w->W + a * N, b + w->act[a] * N, N * sizeof *w->W);
    } else {
        for (int a = 0; a < na; a++)
            memcpy(w->Z + a * N, w->X + w->act[a] * N, N * sizeof *w->Z);
        matvec(s, w->Z, w->W, na);
        for (int a = 0; a < na; a++)
            for (int i = 0; i < n; i++)
                w->W[a * N + i] = b[w->act[a] * N + i] - w->W[a * N + i];
    }
    return na;
}

/* The start of a cycle for the na residuals of cycle_residuals: those within the tolerance are
 * done; the others get v_0 = r / |r| and g = |r| e_1, their indices in act[0 .. nin). Returns nin. */
static int cycle_start(gmres_work *w, int na, double tol)
{
    int n = w->n, m = w->m, nin = 0;
    size_t N = w->N;
    for (int a = 0; a < na; a++) {
        int k = w->act[a];
        double beta = norm2(w->W + a * N, n);
        w->res[k] = beta / w->bnorm[k];
        if (w->res[k] <= tol) {
            w->done[k] = 1;
            continue;
        }
        double complex *v0 = w->V + (size_t)k * (size_t)(m + 1) * N;
        for (int i = 0; i < n; i++)
            v0[i] = w->W[a * N + i] / beta;
        for (int j = 0; j <= m; j++)
            w->G[k * (m + 1) + j] = 0;
        w->G[k * (m + 1)] = beta;
        w->act[nin++] = k;
    }
    return nin;
}

/* Arnoldi step j of right-hand side k, with wv = A P^{-1} v_j: modified Gram-Schmidt against
 * v_0 .. v_j (h_ij = v_i^H w), v_{j+1} = w / h_{j+1,j}, then the previous Givens rotations on
 * column j of H and a new one zeroing h_{j+1,j}, which updates the residual |g_{j+1}| / |b|.
 * Returns 0 when right-hand side k stops in this cycle (converged, or breakdown h_{j+1,j} = 0). */
static int arnoldi_step(gmres_work *w, int k, int j, double complex *wv, double tol)
{
    int n = w->n, m = w->m;
    size_t N = w->N;
    double complex *Vk = w->V + (size_t)k * (size_t)(m + 1) * N;
    double complex *Hk = w->H + (size_t)k * (size_t)(m + 1) * (size_t)m;
    for (int i = 0; i <= j; i++) {
        double complex h = 0;
        const double complex *vi = Vk + (size_t)i * N;
        for (int t = 0; t < n; t++)
            h += conj(vi[t]) * wv[t];
        for (int t = 0; t < n; t++)
            wv[t] -= h * vi[t];
        Hk[i * m + j] = h;
    }
    double hn = norm2(wv, n);
    Hk[(j + 1) * m + j] = hn;
    double complex *vn = Vk + (size_t)(j + 1) * N;
    for (int t = 0; t < n; t++)
        vn[t] = hn > 0 ? wv[t] / hn : 0;
    double complex *cs = w->CS + k * m, *sn = w->SN + k * m, *g = w->G + k * (m + 1);
    for (int i = 0; i < j; i++) {
        double complex x = Hk[i * m + j], y = Hk[(i + 1) * m + j];
        Hk[i * m + j] = cs[i] * x + sn[i] * y;
        Hk[(i + 1) * m + j] = -conj(sn[i]) * x + cs[i] * y;
    }
    double complex x = Hk[j * m + j];
    double y = hn, ax = cabs(x), t = hypot(ax, y);
    if (ax == 0) {
        cs[j] = 0;
        sn[j] = 1;
    } else {
        cs[j] = ax / t;
        sn[j] = (x / ax) * y / t;
    }
    Hk[j * m + j] = cs[j] * x + sn[j] * y;
    Hk[(j + 1) * m + j] = 0;
    g[j + 1] = -conj(sn[j]) * g[j];
    g[j] = cs[j] * g[j];
    w->res[k] = cabs(g[j + 1]) / w->bnorm[k];
    w->iters[k]++;
    return !(w->res[k] <= tol || hn == 0);
}

/* The end of a cycle for right-hand side k after J steps: x += P^{-1} V y with H y = g (upper
 * triangular, back substitution). */
static int cycle_update(gf_linear_solver *s, gmres_work *w, int k, int J, gf_error *err)
{
    int n = w->n, m = w->m;
    size_t N = w->N;
    double complex *Hk = w->H + (size_t)k * (size_t)(m + 1) * (size_t)m, *g = w->G + k * (m + 1);
    double complex y[J > 0 ? J : 1];
    for (int i = J - 1; i >= 0; i--) {
        double complex acc = g[i];
        for (int c = i + 1; c < J; c++)
            acc -= Hk[i * m + c] * y[c];
        y[i] = acc / Hk[i * m + i];
    }
    double complex *u = w->W, *Vk = w->V + (size_t)k * (size_t)(m + 1) * N;
    for (int i = 0; i < n; i++)
        u[i] = 0;
    for (int c = 0; c < J; c++)
        for (int i = 0; i < n; i++)
            u[i] += y[c] * Vk[(size_t)c * N + i];
    int rc = precond(s, u, w->Z, err);
    if (rc)
        return rc;
    for (int i = 0; i < n; i++)
        w->X[k * N + i] += w->Z[i];
    return GF_OK;
}

/* One restart cycle over the right-hand sides act[0 .. nin): up to m Arnoldi steps of all of
 * them together (one block product with A per step), each stopping on its own, then their
 * solutions updated. *total counts the steps against max_iter. */
static int gmres_cycle(gf_linear_solver *s, gmres_work *w, int nin, int *total, gf_error *err)
{
    int m = w->m, rc = GF_OK;
    size_t N = w->N;
    double tol = s->opt.tol;
    int jlen[nin]; /* inner steps taken per right-hand side */
    int live[nin]; /* still iterating in this cycle */
    for (int a = 0; a < nin; a++) {
        jlen[a] = 0;
        live[a] = 1;
    }
    for (int j = 0; j < m && *total < s->opt.max_iter; j++) {
        int nl = 0, map[nin];
        for (int a = 0; a < nin; a++)
            if (live[a])
                map[nl++] = a;
        if (nl == 0)
            break;
        (*total)++;
        for (int q = 0; q < nl; q++) {
            int k = w->act[map[q]];
            if ((rc = precond(s, w->V + ((size_t)k * (size_t)(m + 1) + (size_t)j) * N, w->Z + q * N, err)))
                return rc;
        }
        matvec(s, w->Z, w->W, nl);
#pragma omp parallel for schedule(static) num_threads(s->opt.threads)
        for (int q = 0; q < nl; q++) {
            int a = map[q];
            jlen[a] = j + 1;
            live[a] = arnoldi_step(w, w->act[a], j, w->W + q * N, tol);
        }
    }
    for (int a = 0; a < nin; a++)
        if ((rc = cycle_update(s, w, w->act[a], jlen[a], err)))
            return rc;
    return GF_OK;
}

/* True residuals of every right-hand side, so the reported numbers are not the recurrence's:
 * one pass of A for all right-hand sides (a pass per right-hand side would read A nrhs times). */
static void true_residuals(const gf_linear_solver *s, gmres_work *w, const double complex *b)
{
    int n = w->n, nrhs = w->nrhs;
    size_t N = w->N;
    memcpy(w->Z, w->X, (size_t)nrhs * N * sizeof *w->Z);
    matvec(s, w->Z, w->W, nrhs);
    for (int k0 = 0; k0 < nrhs; k0++) {
        for (int i = 0; i < n; i++)
            w->W[k0 * N + i] = b[k0 * N + i] - w->W[k0 * N + i];
        w->res[k0] = w->bnorm[k0] > 0 ? norm2(w->W + k0 * N, n) / w->bnorm[k0] : 0;
    }
}

static int gmres_solve(gf_linear_solver *s, double complex *b, int nrhs, gf_error *err)
{
    int n = s->n, m = s->opt.restart < n ? s->opt.restart : n;
    size_t N = (size_t)n;
    gmres_work w;
    int rc = gmres_work_alloc(&w, n, m, nrhs, err);
    if (rc)
        goto out;
    double tol = s->opt.tol;
    for (int k = 0; k < nrhs; k++) {
        w.bnorm[k] = norm2(b + k * N, n);
        w.done[k] = w.bnorm[k] == 0;
        w.res[k] = 0;
    }
    int total = 0, first = 1;
    while (total < s->opt.max_iter) {
        int na = cycle_residuals(s, &w, b, first);
        if (na == 0)
            break;
        first = 0;
        int nin = cycle_start(&w, na, tol);
        if (nin == 0)
            break;
        if ((rc = gmres_cycle(s, &w, nin, &total, err)))
            goto out;
    }
    true_residuals(s, &w, b);
    double worst = 0;
    int itmax = 0;
    for (int k = 0; k < nrhs; k++) {
        if (w.res[k] > worst)
            worst = w.res[k];
        if (w.iters[k] > itmax)
            itmax = w.iters[k];
    }
    s->stats.iterations = itmax;
    s->stats.residual = worst;
    /* the recurrence and the true residual may differ by round-off: allow 10x */
    if (!(worst <= 10 * tol)) {
        rc = GF_ERROR(err, GF_ENUMERIC,
                      "GMRES did not converge: relative residual %.3g after %d iterations (tolerance %.3g, restart %d)",
                      worst, total, tol, m);
        goto out;
    }
    memcpy(b, w.X, (size_t)nrhs * N * sizeof *w.X);
out:
    gmres_work_free(&w);
    return rc;
}

static void gmres_release(gf_linear_solver *s)
{
    if (s->numeric)
        umfpack_zl_free_numeric(&s->numeric);
    gf_free_ptr(&s->Pp);
    gf_free_ptr(&s->Pi);
    gf_free_ptr(&s->Px);
}

static const gf_linear_method methods[] = {
    [GF_LINEAR_LU] = {"lu", lu_factor, lu_solve, lu_release},
    [GF_LINEAR_GMRES] = {"gmres", gmres_factor, gmres_solve, gmres_release},
    [GF_LINEAR_COMPRESSED] = {"compressed", gmres_factor, gmres_solve, gmres_release},
};

/* ---------------------------------------------------------------- interface */

gf_linear_solver *gf_linear_solver_alloc(int n, const gf_linear_options *opt, gf_error *err)
{
    if (n <= 0) {
        GF_ERROR(err, GF_EINVAL, "linear solver: need n > 0 unknowns (got %d)", n);
        return NULL;
    }
    if (opt && (opt->method < GF_LINEAR_AUTO || opt->method > GF_LINEAR_COMPRESSED)) {
        GF_ERROR(err, GF_EINVAL, "linear solver: unknown method %d (expected auto, lu, gmres or compressed)",
                 opt->method);
        return NULL;
    }
    gf_linear_solver *s = gf_calloc(1, sizeof *s, err);
    if (!s)
        return NULL;
    s->n = n;
    s->opt = with_defaults(opt);
    s->method = gf_linear_choose(n, &s->opt);
    if ((s->method == GF_LINEAR_GMRES || s->method == GF_LINEAR_COMPRESSED) && !(s->opt.tol > 0)) {
        GF_ERROR(err, GF_EINVAL, "linear solver: GMRES needs a residual tolerance > 0 (got %g)", s->opt.tol);
        free(s);
        return NULL;
    }
    s->m = &methods[s->method];
    return s;
}

void gf_linear_solver_free(gf_linear_solver **s)
{
    if (!s || !*s)
        return;
    (*s)->m->release(*s);
    free(*s);
    *s = NULL;
}

const char *gf_linear_solver_name(const gf_linear_solver *s) { return s->m->name; }

int gf_linear_solver_factor(gf_linear_solver *s, double complex *A, const int *near_rowptr, const int *near_col,
                            gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    if (!s || !A)
        return GF_ERROR(err, GF_EINVAL, "linear solver: factor needs a solver and a matrix");
    double t0 = gf_wall_time();
    if (s->method == GF_LINEAR_COMPRESSED)
        return GF_ERROR(err, GF_EINVAL, "linear solver: the compressed method takes an operator "
                                        "(gf_linear_solver_factor_operator), not a dense matrix");
    s->A = A;
    s->op = NULL;
    s->factored = 0;
    /* the BLAS thread count is process-wide: only set it outside parallel regions (inside one,
     * the OpenMP build of OpenBLAS runs single-threaded by itself) */
    int inpar = omp_in_parallel(), old = inpar ? 0 : openblas_get_num_threads();
    if (!inpar)
        openblas_set_num_threads(s->opt.threads);
    int rc = s->m->factor(s, near_rowptr, near_col, err);
    if (!inpar)
        openblas_set_num_threads(old);
    s->factored = rc == GF_OK;
    s->stats.factor_time = gf_wall_time() - t0;
    s->stats.solve_time = 0;
    return rc;
}

int gf_linear_solver_solve(gf_linear_solver *s, double complex *b, int nrhs, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    if (!s || !s->factored)
        return GF_ERROR(err, GF_EINTERNAL, "linear solver: solve called before a successful factor");
    if (nrhs <= 0)
        return GF_OK;
    double t0 = gf_wall_time();
    int inpar = omp_in_parallel(), old = inpar ? 0 : openblas_get_num_threads();
    if (!inpar)
        openblas_set_num_threads(s->opt.threads);
    int rc = s->m->solve(s, b, nrhs, err);
    if (!inpar)
        openblas_set_num_threads(old);
    s->stats.solve_time += gf_wall_time() - t0;
    return rc;
}

int gf_linear_solver_factor_operator(gf_linear_solver *s, const gf_linear_operator *op, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    if (!s || !op || !op->apply || !op->near_rowptr || !op->near_col || !op->near_val)
        return GF_ERROR(err, GF_EINVAL, "linear solver: factor_operator needs a solver, a product and near entries");
    if (s->method != GF_LINEAR_GMRES && s->method != GF_LINEAR_COMPRESSED)
        return GF_ERROR(err, GF_EINVAL, "linear solver: an operator needs GMRES (the method is %s)", s->m->name);
    double t0 = gf_wall_time();
    s->A = NULL;
    s->op = op;
    s->factored = 0;
    int rc = s->m->factor(s, NULL, NULL, err);
    s->factored = rc == GF_OK;
    s->stats.factor_time = gf_wall_time() - t0;
    s->stats.solve_time = 0;
    return rc;
}

gf_linear_stats gf_linear_solver_stats(const gf_linear_solver *s) { return s->stats; }
