#include "solver/mpi/dist_lu.h"

#include <stdlib.h>
#include <string.h>

#include "solver/mpi/comm_internal.h"

int gf_dist_rows(int n, int nb, int r, int P)
{
    /* ScaLAPACK's NUMROC: whole blocks dealt round-robin, the last one partial */
    int nblocks = n / nb, rows = (nblocks / P) * nb, extra = nblocks % P;
    if (r < extra)
        rows += nb;
    else if (r == extra)
        rows += n % nb;
    return rows;
}

int gf_dist_local_row(int i, int nb, int P) { return (i / nb / P) * nb + i % nb; }
int gf_dist_owner(int i, int nb, int P) { return (i / nb) % P; }

size_t gf_dist_lu_work_bytes(int n, int nb, int nrhs)
{
    return ((size_t)n + (size_t)nb) * sizeof(int) + 4 * (size_t)nb * (size_t)n * sizeof(double complex) +
           (size_t)n * (size_t)nrhs * sizeof(double complex);
}

double gf_dist_lu_flops(int n) { return 8.0 * (double)n * (double)n * (double)n / 3.0; }

#if GF_HAVE_MPI

/* BLACS and ScaLAPACK (libscalapack-openmpi): Fortran convention, arguments by reference. */
int Csys2blacs_handle(MPI_Comm comm);
void Cfree_blacs_system_handle(int handle);
void Cblacs_gridinit(int *context, const char *order, int nprow, int npcol);
void Cblacs_gridinfo(int context, int *nprow, int *npcol, int *myrow, int *mycol);
void Cblacs_gridexit(int context);
void descinit_(int *desc, const int *m, const int *n, const int *mb, const int *nb, const int *irsrc,
               const int *icsrc, const int *context, const int *lld, int *info);
void pzgetrf_(const int *m, const int *n, double complex *a, const int *ia, const int *ja, const int *desca,
              int *ipiv, int *info);
void pzgetrs_(const char *trans, const int *n, const int *nrhs, const double complex *a, const int *ia,
              const int *ja, const int *desca, const int *ipiv, double complex *b, const int *ib, const int *jb,
              const int *descb, int *info, size_t trans_len);

struct gf_dist_lu {
    const gf_comm *c;
    int n, nb, handle, context, mycol, npcol;
    int desc[9];
    int *ipiv; /* [n + nb] */
};

gf_dist_lu *gf_dist_lu_alloc(const gf_comm *c, int n, int nb, gf_error *err)
{
    gf_dist_lu *s = gf_calloc(1, sizeof *s, err);
    if (!s)
        return NULL;
    s->c = c;
    s->n = n;
    s->nb = nb;
    s->ipiv = gf_malloc((size_t)n + (size_t)nb, sizeof *s->ipiv, err);
    if (!s->ipiv) {
        free(s);
        return NULL;
    }
    int P = gf_comm_size(c), nprow = 0, myrow = 0;
    s->handle = Csys2blacs_handle(gf_comm_mpi(c));
    s->context = s->handle;
    Cblacs_gridinit(&s->context, "Row", 1, P);
    Cblacs_gridinfo(s->context, &nprow, &s->npcol, &myrow, &s->mycol);
    int zero = 0, info = 0, lld = n > 1 ? n : 1;
    if (nprow != 1 || s->npcol != P || s->mycol != gf_comm_rank(c)) {
        GF_ERROR(err, GF_ELIB, "scalapack: the 1 x %d process grid was not made (got %d x %d, column %d on rank %d)",
                 P, nprow, s->npcol, s->mycol, gf_comm_rank(c));
        gf_dist_lu_free(&s);
        return NULL;
    }
    descinit_(s->desc, &n, &n, &nb, &nb, &zero, &zero, &s->context, &lld, &info);
    if (info) {
        GF_ERROR(err, GF_ELIB, "scalapack: descinit of the %d x %d matrix failed (info %d)", n, n, info);
        gf_dist_lu_free(&s);
        return NULL;
    }
    return s;
}

void gf_dist_lu_free(gf_dist_lu **s)
{
    if (!s || !*s)
        return;
    if ((*s)->context >= 0 && (*s)->npcol > 0)
        Cblacs_gridexit((*s)->context);
    Cfree_blacs_system_handle((*s)->handle);
    free((*s)->ipiv);
    free(*s);
    *s = NULL;
}

int gf_dist_lu_factor(gf_dist_lu *s, double complex *Aloc, gf_error *err)
{
    int one = 1, info = 0;
    double complex dummy = 0;
    pzgetrf_(&s->n, &s->n, Aloc ? Aloc : &dummy, &one, &one, s->desc, s->ipiv, &info);
    /* every rank gets the same info from pzgetrf */
    if (info < 0)
        return GF_ERROR(err, GF_EINTERNAL, "scalapack: pzgetrf argument %d is invalid", -info);
    if (info > 0)
        return GF_ERROR(err, GF_ENUMERIC, "scalapack: the %d x %d system matrix is singular (pivot %d is zero)", s->n,
                        s->n, info);
    return GF_OK;
}

int gf_dist_lu_solve(gf_dist_lu *s, double complex *Aloc, double complex *b, int nrhs, gf_error *err)
{
    int one = 1, zero = 0, info = 0, lld = s->n > 1 ? s->n : 1, nbr = nrhs > 0 ? nrhs : 1;
    int descb[9];
    descinit_(descb, &s->n, &nrhs, &s->nb, &nbr, &zero, &zero, &s->context, &lld, &info);
    if (info)
        return GF_ERROR(err, GF_ELIB, "scalapack: descinit of the right-hand sides failed (info %d)", info);
    double complex dummy = 0;
    pzgetrs_("T", &s->n, &nrhs, Aloc ? Aloc : &dummy, &one, &one, s->desc, s->ipiv, b, &one, &one, descb, &info, 1);
    if (info)
        return GF_ERROR(err, GF_EINTERNAL, "scalapack: pzgetrs argument %d is invalid", -info);
    /* the right-hand sides live in process column 0 (one block of nrhs columns): rank 0 */
    return gf_comm_bcast(s->c, b, (size_t)nrhs * (size_t)s->n * sizeof *b, 0, err);
}

#else

struct gf_dist_lu {
    int unused;
};

gf_dist_lu *gf_dist_lu_alloc(const gf_comm *c, int n, int nb, gf_error *err)
{
    (void)c, (void)n, (void)nb;
    GF_ERROR(err, GF_EUNSUPPORTED, "scalapack: this build of gyroflume has no MPI and ScaLAPACK");
    return NULL;
}
void gf_dist_lu_free(gf_dist_lu **s)
{
    if (s)
        *s = NULL;
}
int gf_dist_lu_factor(gf_dist_lu *s, double complex *Aloc, gf_error *err)
{
    (void)s, (void)Aloc;
    return GF_ERROR(err, GF_EUNSUPPORTED, "scalapack: this build of gyroflume has no MPI and ScaLAPACK");
}
int gf_dist_lu_solve(gf_dist_lu *s, double complex *Aloc, double complex *b, int nrhs, gf_error *err)
{
    (void)s, (void)Aloc, (void)b, (void)nrhs;
    return GF_ERROR(err, GF_EUNSUPPORTED, "scalapack: this build of gyroflume has no MPI and ScaLAPACK");
}

#endif
