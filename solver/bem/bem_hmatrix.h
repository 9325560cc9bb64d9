/* Compressed influence matrices of the BEM (private to solver/bem): the pair S, D of
 * solver/bem/bem.h over n panels, kept as a hierarchical matrix and never assembled dense.
 *
 * Structure (Hackbusch 1999, Computing 62, "A sparse matrix arithmetic based on H-matrices";
 * Bebendorf 2000, Numer. Math. 86, "Approximation of boundary element matrices"):
 *  - a cluster tree over the panels by recursive bisection of their centroids: a cluster's
 *    bounding box is split across its longest side at the median centroid, down to leaves of at
 *    most `leaf` panels;
 *  - a block tree over pairs of clusters (s, t): the pair is admissible (far) when
 *        min(diam s, diam t) <= eta dist(s, t)
 *    (diam: the diagonal of the bounding box, dist: the distance between the boxes), and is then
 *    a low-rank block; a pair of leaves that is not admissible is a dense (near) block; else the
 *    larger cluster (or both) is split;
 *  - a far block's S and D together, [D | sigma S] (sigma = |D row| / |S row| of the first row,
 *    so that the relative tolerance weighs both alike), by adaptive cross approximation with
 *    partial pivoting (Bebendorf 2000): rows and columns of the residual computed from the
 *    entries, stopped when |u_k| |v_k| <= tol_aca |U V^T|_F; then recompressed (QR of both
 *    factors, SVD of the small core, LAPACK zgeqrf / zungqr / zgesvd) to the smallest rank whose
 *    discarded singular values are within tol of the block's Frobenius norm.
 * Every entry comes from the caller's entry function (the BEM's kernel: Rankine and wave parts
 * together). ACA is a heuristic: it samples rows and columns, and a block whose residual hides
 * in the rows it has not seen is under-approximated; the tolerance is checked on the results
 * against the dense solve (tests/test_bem_compressed.c), not guaranteed entry by entry.
 *
 * Rows and columns are in panel order; columns j >= nbody are lid columns, whose D is not used
 * (the BEM's lid columns carry the source density mu, bem.h), and are stored as zero. */
#ifndef GF_BEM_HMATRIX_H
#define GF_BEM_HMATRIX_H

#include <complex.h>
#include <stddef.h>

#include "solver/base/status.h"

typedef struct gf_hmatrix gf_hmatrix; /* opaque */

typedef struct gf_hmatrix_options {
    double eta;   /* admissibility (-), > 0 */
    double tol;   /* relative tolerance of the far blocks (-), in (0, 1) */
    int leaf;     /* most panels in a leaf cluster (>= 1) */
    int max_rank; /* most terms of a far block's ACA; a block that does not reach tol within it is an error */
    int plan_rank; /* rank the memory plan assumes for a far block (<= max_rank) */
    size_t far_budget; /* bytes the far blocks may take in all (0: not limited); beyond it the fill stops with
                          GF_ENOMEM */
    int threads;  /* OpenMP threads (>= 1) */
} gf_hmatrix_options;

/* Entries S(rows[r], cols[c]) and D(rows[r], cols[c]) into S[r * n + c], D[r * n + c] for
 * r < m, c < n (panel indices). Called concurrently from several threads. */
typedef int (*gf_hmatrix_entries)(void *user, const int *rows, int m, const int *cols, int n, double complex *S,
                                  double complex *D, gf_error *err);

/* Memory of the blocks by type (bytes) and the block structure. */
typedef struct gf_hmatrix_stats {
    int nnear, nfar;          /* blocks */
    size_t near_entries;      /* entries of the dense blocks (each an S and a D) */
    size_t far_entries;       /* entries the far blocks stand for */
    size_t near_bytes;        /* dense blocks: 32 bytes an entry */
    size_t far_bytes;         /* low-rank blocks (after fill: their factors; before: the plan's bound) */
    int rank_max;             /* largest rank of a far block (0 before fill) */
    double rank_mean;         /* mean rank, weighted by block entries */
} gf_hmatrix_stats;

/* The cluster and block trees of n panels with these centroids (nbody <= n body columns). */
gf_hmatrix *gf_hmatrix_alloc(int n, int nbody, const double (*centroid)[3], const gf_hmatrix_options *opt,
                             gf_error *err);
void gf_hmatrix_free(gf_hmatrix **h);

/* The memory plan before any entry is computed: near blocks exactly, far blocks at the assumed
 * rank plan_rank, plan_rank (m + 2n) per block of m x n (or at min(m, n) if smaller), plus the
 * fill's work space at max_rank. The far blocks' ranks are only known once computed: the fill
 * checks what they take against far_budget as it goes. */
gf_hmatrix_stats gf_hmatrix_plan(const gf_hmatrix *h);
size_t gf_hmatrix_plan_bytes(const gf_hmatrix *h);

/* Compute every block (near dense, far by ACA and recompression), OpenMP over blocks. */
int gf_hmatrix_fill(gf_hmatrix *h, gf_hmatrix_entries entries, void *user, gf_error *err);
gf_hmatrix_stats gf_hmatrix_stats_of(const gf_hmatrix *h);

/* Y[k] = D XD[k] + S XS[k] for k < cnt, vectors [cnt][n]; XD or XS may be NULL (taken as 0). */
void gf_hmatrix_apply(const gf_hmatrix *h, const double complex *XD, const double complex *XS, double complex *Y,
                      int cnt);

/* The near-field entries of the BEM system matrix A(i, j) = 2 pi delta_ij - D(i, j) for body
 * columns (delta on body rows only), S(i, j) for lid columns: of each row, the `keep` largest
 * in magnitude among its dense blocks, and its diagonal; CSR (sorted columns) malloc'ed. */
int gf_hmatrix_near_system(const gf_hmatrix *h, int keep, int **rowptr, int **col, double complex **val,
                           gf_error *err);

/* ---- the BEM's compressed solve of one frequency (solver/bem/bem_compressed.c) ----
 * The system of bem.h, A phi = -S v_n with A = 2 pi I - D on the body columns and S on the lid
 * columns, with S and D held by a gf_hmatrix over the panels: the right-hand sides by one
 * product with S, the solution by GMRES (solver/bem/linear_solver.h, method compressed) with the
 * near-field preconditioner built from the dense blocks' entries of A. */
struct gf_bem_kernel;
struct gf_bem_options;
struct gf_panel;

typedef struct gf_bem_compressed_job {
    const struct gf_bem_kernel *kernel;
    void *state;                  /* the kernel's set-up of this frequency */
    const struct gf_panel *panel; /* [na] prepared panels: nw body, then lid */
    int nw, na, nrhs;
    const double complex *vn;     /* [nrhs][nw] normal velocities */
    double complex *x;            /* [nrhs][na] out: potentials (and lid densities) */
    const struct gf_bem_options *opt;
    int threads;
    size_t memory_avail;          /* bytes allowed (0: not limited) */
    double omega;                 /* for the messages */
    /* out */
    int iterations;
    gf_hmatrix_stats stats;
    double time_fill, time_solve; /* wall times (s) of the blocks and of the right-hand sides + GMRES */
} gf_bem_compressed_job;

int gf_bem_compressed_solve(gf_bem_compressed_job *job, gf_error *err);

/* Bytes a compressed solve of na = nw + nlid panels with these centroids (body first) needs:
 * the blocks (gf_hmatrix_plan_bytes), the preconditioner and GMRES's work, the products' work;
 * *st: the blocks by type. */
int gf_bem_compressed_plan(int nw, int na, const double (*centroid)[3], int nrhs, const struct gf_bem_options *opt,
                           int threads, size_t *bytes, gf_hmatrix_stats *st, gf_error *err);

#endif
