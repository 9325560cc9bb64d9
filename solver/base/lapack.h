/* The LAPACK routines the library calls, through the Fortran ABI of OpenBLAS's LAPACK
 * (gfortran): every argument by pointer, matrices in column-major order, and one hidden
 * length argument (size_t) per character argument, appended after the others in order.
 * Declared here once so that every caller uses the same prototypes. */
#ifndef GF_LAPACK_H
#define GF_LAPACK_H

#include <complex.h>
#include <stddef.h>

/* LU factorisation with partial pivoting A = P L U of a complex m x n matrix. */
void zgetrf_(const int *m, const int *n, double complex *a, const int *lda, int *ipiv, int *info);

/* Solve A x = b, A^T x = b ("T") or A^H x = b ("C") with the factors of zgetrf_. */
void zgetrs_(const char *trans, const int *n, const int *nrhs, const double complex *a, const int *lda,
             const int *ipiv, double complex *b, const int *ldb, int *info, size_t trans_len);

/* LU factorisation with partial pivoting of a real m x n matrix. */
void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);

/* Solve with the factors of dgetrf_. */
void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda, const int *ipiv,
             double *b, const int *ldb, int *info, size_t trans_len);

/* Eigenvalues (jobz "N") or eigenpairs ("V") of a real symmetric matrix. */
void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w, double *work,
            const int *lwork, int *info, size_t jobz_len, size_t uplo_len);

/* Eigenvalues wr + i wi and optionally eigenvectors of a real general matrix. */
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr, double *wi,
            double *vl, const int *ldvl, double *vr, const int *ldvr, double *work, const int *lwork, int *info,
            size_t jobvl_len, size_t jobvr_len);

#endif
