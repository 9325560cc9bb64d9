/* Prototypes of the LAPACK and BLAS routines the library calls (linked from OpenBLAS, -lopenblas).
 * Fortran calling convention of gfortran: every argument by reference, matrices column-major,
 * 32-bit integers (LAPACK's LP64 interface), and one hidden length (size_t) per character
 * argument, appended after the other arguments in their order. */
#ifndef GF_LAPACK_H
#define GF_LAPACK_H

#include <complex.h>
#include <stddef.h>

/* ---- real dense systems ---- */
/* A = P L U with partial pivoting (A m x n, overwritten by L and U; ipiv 1-based). */
void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
/* op(A) X = B with the factors of dgetrf (trans "N" or "T"); B n x nrhs overwritten by X. */
void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda, const int *ipiv,
             double *b, const int *ldb, int *info, size_t trans_len);

/* ---- complex dense systems ---- */
/* A = P L U with partial pivoting of a complex m x n matrix. */
void zgetrf_(const int *m, const int *n, double complex *a, const int *lda, int *ipiv, int *info);
/* op(A) X = B with the factors of zgetrf (trans "N", "T" or "C"). */
void zgetrs_(const char *trans, const int *n, const int *nrhs, const double complex *a, const int *lda,
             const int *ipiv, double complex *b, const int *ldb, int *info, size_t trans_len);

/* ---- QR and triangular systems ---- */
/* A = Q R by Householder reflectors (A m x n: R in the upper triangle, the reflectors below it and in tau). */
void dgeqrf_(const int *m, const int *n, double *a, const int *lda, double *tau, double *work, const int *lwork,
             int *info);
/* op(A) X = B for a triangular A (uplo "U"/"L", trans "N"/"T", diag "N"/"U"); info > 0: A(info, info) = 0. */
void dtrtrs_(const char *uplo, const char *trans, const char *diag, const int *n, const int *nrhs, const double *a,
             const int *lda, double *b, const int *ldb, int *info, size_t uplo_len, size_t trans_len,
             size_t diag_len);
/* BLAS: x <- op(A)^-1 x for a triangular A (n x n). */
void dtrsv_(const char *uplo, const char *trans, const char *diag, const int *n, const double *a, const int *lda,
            double *x, const int *incx, size_t uplo_len, size_t trans_len, size_t diag_len);

/* A = Q R of a complex m x n matrix (as dgeqrf). */
void zgeqrf_(const int *m, const int *n, double complex *a, const int *lda, double complex *tau, double complex *work,
             const int *lwork, int *info);
/* The first n columns of Q from the reflectors of zgeqrf (k reflectors), in place of a. */
void zungqr_(const int *m, const int *n, const int *k, double complex *a, const int *lda, const double complex *tau,
             double complex *work, const int *lwork, int *info);
/* Singular values (descending, in s) and, with jobu / jobvt "A", U and V^H of a complex m x n matrix. */
void zgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n, double complex *a, const int *lda,
             double *s, double complex *u, const int *ldu, double complex *vt, const int *ldvt, double complex *work,
             const int *lwork, double *rwork, int *info, size_t jobu_len, size_t jobvt_len);

/* ---- eigenvalues ---- */
/* Eigenvalues (ascending, in w) and, with jobz "V", orthonormal eigenvectors (the columns of a)
   of a symmetric matrix. */
void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w, double *work,
            const int *lwork, int *info, size_t jobz_len, size_t uplo_len);
/* Eigenvalues wr + i wi of a general real matrix (complex pairs adjacent, positive imaginary part first). */
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr, double *wi,
            double *vl, const int *ldvl, double *vr, const int *ldvr, double *work, const int *lwork, int *info,
            size_t jobvl_len, size_t jobvr_len);

#endif
