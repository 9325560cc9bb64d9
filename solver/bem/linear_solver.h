/* Complex dense linear systems A x = b of the BEM, behind one interface (strategy table).
 *
 * Methods:
 *  - "lu":    LAPACK zgetrf (OpenBLAS), factorised once, then zgetrs for any number of
 *             right-hand sides. O(n^3) once, O(n^2) per right-hand side.
 *  - "gmres": restarted GMRES (Saad & Schultz 1986) with right preconditioning by a sparse
 *             near-field approximation P of A (the entries of the given pattern, or the
 *             largest entries of each row), factorised by UMFPACK (complex, umfpack_zl_*).
 *             All right-hand sides iterate in lockstep, so each matrix-vector product is one
 *             zgemm pass over A. O(n^2) per iteration; A is kept, not overwritten.
 *  - "auto":  by memory and estimated cost for n unknowns and nrhs right-hand sides
 *             (gf_linear_choose): both methods keep the dense A, and GMRES needs more memory
 *             than LU on top of it (its Krylov bases and the sparse factors), so LU whenever
 *             GMRES's work does not fit; else the cheaper of LU's (8/3) n^3 + 8 n^2 nrhs flops
 *             and GMRES's gmres_iterations x nrhs products with A of 8 n^2 flops each.
 *
 * Storage: A is row-major n x n (row i = collocation point i, what the BEM assembles in
 * parallel over rows); right-hand sides are stored one after another, [nrhs][n].
 * Threads: the caller decides the BLAS thread count (options.threads) and the solver sets
 * it around its BLAS calls; never call it from inside an OpenMP parallel region with
 * threads > 1. Results do not depend on the number of threads beyond round-off of BLAS. */
#ifndef GF_LINEAR_SOLVER_H
#define GF_LINEAR_SOLVER_H

#include <complex.h>
#include <stddef.h>

#include "solver/base/status.h"

typedef enum gf_linear_method_id {
    GF_LINEAR_AUTO = 0,
    GF_LINEAR_LU = 1,
    GF_LINEAR_GMRES = 2,
    GF_LINEAR_COMPRESSED = 3 /* GMRES on an operator given by its product (gf_linear_solver_factor_operator) */
} gf_linear_method_id;

typedef struct gf_linear_options {
    int method;       /* gf_linear_method_id */
    double tol;       /* GMRES: stop when ||b - A x|| <= tol ||b||; must be > 0 when GMRES is used (the
                         case key bem.gmres_tol) */
    int restart;      /* GMRES: Krylov basis size before restart (0: 80) */
    int max_iter;     /* GMRES: total iterations allowed (0: 2000) */
    int near_per_row; /* preconditioner: entries kept per row when no pattern is given (0: 32) */
    /* what the automatic choice weighs (gf_linear_choose) */
    int nrhs;            /* right-hand sides solved per factorisation (0: 1) */
    int gmres_iterations; /* GMRES iterations per right-hand side the cost estimate assumes
                             (0: GF_LINEAR_GMRES_ITERATIONS) */
    size_t memory_limit; /* bytes for the n x n matrix and the solver's work (0: not limited) */
    int threads;      /* BLAS threads (0: omp_get_max_threads()) */
} gf_linear_options;

typedef struct gf_linear_stats {
    int iterations;      /* GMRES: iterations of the slowest right-hand side (0 for LU) */
    double residual;     /* GMRES: largest final relative residual (0 for LU) */
    double factor_time;  /* wall time of the factorisation (s) */
    double solve_time;   /* wall time of all solves so far (s) */
    double factor_flops; /* floating-point operations of the factorisation (LU: 8n^3/3) */
} gf_linear_stats;

typedef struct gf_linear_solver gf_linear_solver; /* opaque */

/* GMRES iterations per right-hand side the automatic choice assumes: twice the largest count of
 * the near-field-preconditioned GMRES on the project's bodies, 55 (the whole tug with blades at
 * 0.25 m, 16,398 unknowns; 50 at 0.5 m; the tug without blades and the ship-like box 31-43 at
 * 0.5 to 0.145 m), so that GMRES is chosen only where it wins with that margin (see
 * gf_linear_choose in linear_solver.c). */
#define GF_LINEAR_GMRES_ITERATIONS 110

/* Resolve GF_LINEAR_AUTO for n unknowns and opt->nrhs right-hand sides by memory and estimated
 * cost (returns GF_LINEAR_LU or GF_LINEAR_GMRES); an explicit method is returned as it is. */
int gf_linear_choose(int n, const gf_linear_options *opt);
/* Bytes the solver needs beyond the n x n matrix itself, for nrhs right-hand sides. */
size_t gf_linear_memory(int n, int nrhs, int method, const gf_linear_options *opt);
/* MemAvailable of /proc/meminfo in bytes (0 if unknown). */
size_t gf_memory_available(void);
/* Peak resident memory of this process so far (VmHWM of /proc/self/status) in bytes; NAN if unknown. */
double gf_memory_peak(void);
const char *gf_linear_method_name(int method);

gf_linear_solver *gf_linear_solver_alloc(int n, const gf_linear_options *opt, gf_error *err);
void gf_linear_solver_free(gf_linear_solver **s);
const char *gf_linear_solver_name(const gf_linear_solver *s);

/* Prepare for solves with A (row-major n x n). LU overwrites A with its factors; GMRES reads A
 * in every solve, so A must stay unchanged until the last solve. near_rowptr[n + 1] /
 * near_col[] is an optional sparsity pattern (CSR, columns of row i) of the near field for
 * the GMRES preconditioner; NULL: the near_per_row largest entries of each row. */
int gf_linear_solver_factor(gf_linear_solver *s, double complex *A, const int *near_rowptr, const int *near_col,
                            gf_error *err);
/* Solve for nrhs right-hand sides stored [nrhs][n] in b; overwritten with the solutions. */
int gf_linear_solver_solve(gf_linear_solver *s, double complex *b, int nrhs, gf_error *err);
gf_linear_stats gf_linear_solver_stats(const gf_linear_solver *s);

/* A matrix known by its product and by a sparse approximation of its near field (the
 * "compressed" method: GMRES with the same near-field preconditioner, UMFPACK on the given
 * entries, and apply() in place of the dense product). apply: Y[k] = A X[k] for k < cnt, vectors
 * [cnt][n]; called outside parallel regions, it may use OpenMP itself. near_rowptr[n + 1],
 * near_col[], near_val[]: CSR of the preconditioner's entries (each row's diagonal included). The
 * operator and its arrays must outlive the solves. */
typedef struct gf_linear_operator {
    void (*apply)(void *user, const double complex *X, double complex *Y, int cnt);
    void *user;
    const int *near_rowptr, *near_col;
    const double complex *near_val;
} gf_linear_operator;
/* Prepare for solves with the operator (method GMRES or compressed). */
int gf_linear_solver_factor_operator(gf_linear_solver *s, const gf_linear_operator *op, gf_error *err);

#endif
