/* Dense complex LU across the ranks of a communicator (ScaLAPACK pzgetrf / pzgetrs).
 *
 * Distribution: the n x n matrix A is dealt out by rows, block-cyclically in blocks of nb rows
 * (block b on rank b mod P), each rank holding its rows row-major and contiguous: the layout of
 * the BEM's row assembly, so that a rank computes exactly its own rows with the dense path's
 * per-row code. To ScaLAPACK those local rows are the local columns of A^T on a 1 x P process
 * grid (column-major, leading dimension n), so A^T = P L U is factorised (pzgetrf) and
 * A x = b solved as (A^T)^T x = b (pzgetrs, trans "T"). The right-hand sides, every rank's
 * full copy in [nrhs][n], go in on rank 0's process column and the solutions are broadcast.
 * Memory per rank: its rows (about n^2 / P entries) plus n + nb pivots and ScaLAPACK's panel
 * work (gf_dist_lu_work_bytes).
 * Without MPI in the build, gf_dist_lu_alloc fails with GF_EUNSUPPORTED. */
#ifndef GF_DIST_LU_H
#define GF_DIST_LU_H

#include <complex.h>
#include <stddef.h>

#include "solver/base/status.h"
#include "solver/mpi/comm.h"

/* Rows per block of the distribution: a multiple of the BEM's row chunks (32), so that no
 * chunk of rows straddles two ranks. */
#define GF_DIST_LU_NB 64

/* Rows of an n-row matrix held by rank r of P (block size nb). */
int gf_dist_rows(int n, int nb, int r, int P);
/* Index among its rank's rows of global row i, and the rank holding it. */
int gf_dist_local_row(int i, int nb, int P);
int gf_dist_owner(int i, int nb, int P);
/* Bytes beyond the local rows that a factorisation and solve take on one rank (pivots and an
 * estimate of ScaLAPACK's internal panel buffers, 4 nb n complex entries). */
size_t gf_dist_lu_work_bytes(int n, int nb, int nrhs);

typedef struct gf_dist_lu gf_dist_lu; /* opaque */

gf_dist_lu *gf_dist_lu_alloc(const gf_comm *c, int n, int nb, gf_error *err); /* collective */
void gf_dist_lu_free(gf_dist_lu **s);                                        /* collective */
/* Factor the rank's rows Aloc[local rows][n] (overwritten by the factors). Collective. */
int gf_dist_lu_factor(gf_dist_lu *s, double complex *Aloc, gf_error *err);
/* Solve with the factors; b[nrhs][n], the same on every rank, overwritten by the solutions on
 * every rank. Collective. */
int gf_dist_lu_solve(gf_dist_lu *s, double complex *Aloc, double complex *b, int nrhs, gf_error *err);
/* Flops of one factorisation (8 n^3 / 3, complex). */
double gf_dist_lu_flops(int n);

#endif
