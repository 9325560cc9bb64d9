#include "solver/mpi/comm.h"
#include "solver/mpi/comm_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if GF_HAVE_MPI
#include <mpi.h>
#endif

struct gf_comm {
#if GF_HAVE_MPI
    MPI_Comm comm;
#endif
    int rank, size, node_size;
};

struct gf_comm_counter {
    const gf_comm *c;
    long next; /* the serial counter */
#if GF_HAVE_MPI
    MPI_Win win;
    long *base;
#endif
};

int gf_comm_built(void) { return GF_HAVE_MPI ? 1 : 0; }

static int env_int(const char *name)
{
    const char *s = getenv(name);
    return s && *s ? atoi(s) : 0;
}

int gf_comm_launched(void)
{
    const char *names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        int n = env_int(names[k]);
        if (n > 0)
            return n;
    }
    /* (Slurm's own variables are not read: SLURM_NTASKS is also set in an sbatch script that
     * runs the plain binary; srun with PMI-2 or PMIx sets PMI_SIZE or PMIX_SIZE) */
    return 0;
}

int gf_comm_rank(const gf_comm *c) { return c ? c->rank : 0; }
int gf_comm_size(const gf_comm *c) { return c ? c->size : 1; }
int gf_comm_node_size(const gf_comm *c) { return c ? c->node_size : 1; }

#if GF_HAVE_MPI

static int mpi_fail(gf_error *err, int code, const char *what)
{
    char text[MPI_MAX_ERROR_STRING] = "";
    int len = 0;
    MPI_Error_string(code, text, &len);
    return GF_ERROR(err, GF_ELIB, "mpi: %s failed: %s", what, text);
}

int gf_comm_world_alloc(gf_comm **out, gf_error *err)
{
    *out = NULL;
    int inited = 0, provided = 0;
    MPI_Initialized(&inited);
    if (!inited && MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return GF_ERROR(err, GF_ELIB, "mpi: MPI_Init_thread failed");
    gf_comm *c = calloc(1, sizeof *c);
    if (!c)
        return GF_ERROR(err, GF_ENOMEM, "mpi: no memory for the communicator");
    c->comm = MPI_COMM_WORLD;
    /* errors come back as codes (reported through gf_error) instead of aborting every rank */
    MPI_Comm_set_errhandler(c->comm, MPI_ERRORS_RETURN);
    MPI_Comm_rank(c->comm, &c->rank);
    MPI_Comm_size(c->comm, &c->size);
    MPI_Comm node;
    c->node_size = 1;
    if (MPI_Comm_split_type(c->comm, MPI_COMM_TYPE_SHARED, c->rank, MPI_INFO_NULL, &node) == MPI_SUCCESS) {
        MPI_Comm_size(node, &c->node_size);
        MPI_Comm_free(&node);
    }
    *out = c;
    return GF_OK;
}

void gf_comm_world_free(gf_comm **c)
{
    if (!c || !*c)
        return;
    free(*c);
    *c = NULL;
    int fin = 0;
    MPI_Finalized(&fin);
    if (!fin)
        MPI_Finalize();
}

static MPI_Op mpi_op(gf_comm_op op) { return op == GF_COMM_MIN ? MPI_MIN : op == GF_COMM_MAX ? MPI_MAX : MPI_SUM; }

int gf_comm_allreduce_double(const gf_comm *c, double *v, size_t n, gf_comm_op op, gf_error *err)
{
    if (!c || c->size == 1 || n == 0)
        return GF_OK;
    /* in pieces of at most 2^30 elements (MPI counts are int) */
    for (size_t k = 0; k < n; k += (size_t)1 << 30) {
        int cnt = (int)(n - k < ((size_t)1 << 30) ? n - k : (size_t)1 << 30);
        int r = MPI_Allreduce(MPI_IN_PLACE, v + k, cnt, MPI_DOUBLE, mpi_op(op), c->comm);
        if (r != MPI_SUCCESS)
            return mpi_fail(err, r, "MPI_Allreduce");
    }
    return GF_OK;
}

int gf_comm_allreduce_long(const gf_comm *c, long *v, size_t n, gf_comm_op op, gf_error *err)
{
    if (!c || c->size == 1 || n == 0)
        return GF_OK;
    int r = MPI_Allreduce(MPI_IN_PLACE, v, (int)n, MPI_LONG, mpi_op(op), c->comm);
    return r == MPI_SUCCESS ? GF_OK : mpi_fail(err, r, "MPI_Allreduce");
}

int gf_comm_bcast(const gf_comm *c, void *buf, size_t bytes, int root, gf_error *err)
{
    if (!c || c->size == 1 || bytes == 0)
        return GF_OK;
    for (size_t k = 0; k < bytes; k += (size_t)1 << 30) {
        int cnt = (int)(bytes - k < ((size_t)1 << 30) ? bytes - k : (size_t)1 << 30);
        int r = MPI_Bcast((char *)buf + k, cnt, MPI_BYTE, root, c->comm);
        if (r != MPI_SUCCESS)
            return mpi_fail(err, r, "MPI_Bcast");
    }
    return GF_OK;
}

int gf_comm_allgather_double(const gf_comm *c, const double *v, size_t n, double *all, gf_error *err)
{
    if (!c || c->size == 1) {
        memmove(all, v, n * sizeof *v);
        return GF_OK;
    }
    int r = MPI_Allgather(v, (int)n, MPI_DOUBLE, all, (int)n, MPI_DOUBLE, c->comm);
    return r == MPI_SUCCESS ? GF_OK : mpi_fail(err, r, "MPI_Allgather");
}

int gf_comm_barrier(const gf_comm *c, gf_error *err)
{
    if (!c || c->size == 1)
        return GF_OK;
    int r = MPI_Barrier(c->comm);
    return r == MPI_SUCCESS ? GF_OK : mpi_fail(err, r, "MPI_Barrier");
}

int gf_comm_join_status(const gf_comm *c, int rc, gf_error *err)
{
    if (!c || c->size == 1)
        return rc;
    long first = rc ? c->rank : c->size;
    gf_error e = {0};
    if (gf_comm_allreduce_long(c, &first, 1, GF_COMM_MIN, &e))
        return GF_ERROR(err, e.code, "%s", e.message);
    if (first == c->size)
        return GF_OK;
    struct {
        int code;
        char message[GF_ERROR_MESSAGE_MAX];
    } msg = {0};
    if (c->rank == first) {
        msg.code = err && err->code ? err->code : rc;
        snprintf(msg.message, sizeof msg.message, "%s", err ? err->message : "");
    }
    if (gf_comm_bcast(c, &msg, sizeof msg, (int)first, &e))
        return GF_ERROR(err, e.code, "%s", e.message);
    if (c->rank != first) {
        gf_error_clear(err);
        GF_ERROR(err, msg.code, "rank %ld: %s", first, msg.message);
    }
    return msg.code;
}

gf_comm_counter *gf_comm_counter_alloc(const gf_comm *c, gf_error *err)
{
    gf_comm_counter *q = gf_calloc(1, sizeof *q, err);
    if (!q)
        return NULL;
    q->c = c;
    if (!c || c->size == 1)
        return q;
    MPI_Aint bytes = c->rank == 0 ? (MPI_Aint)sizeof(long) : 0;
    int r = MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, c->comm, &q->base, &q->win);
    if (r != MPI_SUCCESS) {
        mpi_fail(err, r, "MPI_Win_allocate");
        free(q);
        return NULL;
    }
    if (c->rank == 0)
        *q->base = 0;
    /* the initial value is in place before any rank adds to it */
    MPI_Barrier(c->comm);
    MPI_Win_lock_all(0, q->win);
    return q;
}

long gf_comm_counter_next(gf_comm_counter *q)
{
    if (!q->c || q->c->size == 1)
        return q->next++;
    long one = 1, got = -1;
    if (MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, q->win) != MPI_SUCCESS ||
        MPI_Win_flush(0, q->win) != MPI_SUCCESS)
        return -1;
    return got;
}

void gf_comm_counter_free(gf_comm_counter **q)
{
    if (!q || !*q)
        return;
    if ((*q)->c && (*q)->c->size > 1) {
        MPI_Win_unlock_all((*q)->win);
        MPI_Win_free(&(*q)->win);
    }
    free(*q);
    *q = NULL;
}

#else /* no MPI in this build */

int gf_comm_world_alloc(gf_comm **out, gf_error *err)
{
    *out = NULL;
    int n = gf_comm_launched();
    if (n > 1)
        return GF_ERROR(err, GF_EUNSUPPORTED,
                        "mpi: started as %d ranks, but this build of gyroflume has no MPI (build it with the Debian "
                        "packages libopenmpi-dev and libscalapack-openmpi-dev installed, or run it without mpirun)",
                        n);
    return GF_OK;
}

void gf_comm_world_free(gf_comm **c)
{
    if (c)
        *c = NULL;
}

int gf_comm_allreduce_double(const gf_comm *c, double *v, size_t n, gf_comm_op op, gf_error *err)
{
    (void)c, (void)v, (void)n, (void)op, (void)err;
    return GF_OK;
}
int gf_comm_allreduce_long(const gf_comm *c, long *v, size_t n, gf_comm_op op, gf_error *err)
{
    (void)c, (void)v, (void)n, (void)op, (void)err;
    return GF_OK;
}
int gf_comm_bcast(const gf_comm *c, void *buf, size_t bytes, int root, gf_error *err)
{
    (void)c, (void)buf, (void)bytes, (void)root, (void)err;
    return GF_OK;
}
int gf_comm_allgather_double(const gf_comm *c, const double *v, size_t n, double *all, gf_error *err)
{
    (void)c, (void)err;
    memmove(all, v, n * sizeof *v);
    return GF_OK;
}
int gf_comm_barrier(const gf_comm *c, gf_error *err)
{
    (void)c, (void)err;
    return GF_OK;
}
int gf_comm_join_status(const gf_comm *c, int rc, gf_error *err)
{
    (void)c, (void)err;
    return rc;
}
gf_comm_counter *gf_comm_counter_alloc(const gf_comm *c, gf_error *err)
{
    gf_comm_counter *q = gf_calloc(1, sizeof *q, err);
    if (q)
        q->c = c;
    return q;
}
long gf_comm_counter_next(gf_comm_counter *q) { return q->next++; }
void gf_comm_counter_free(gf_comm_counter **q)
{
    if (q) {
        free(*q);
        *q = NULL;
    }
}

#endif

/* FNV-1a, 64 bits: a checksum of the inputs, not a security hash */
int gf_comm_agree(const gf_comm *c, const void *bytes, size_t n, const char *what, gf_error *err)
{
    if (!c || gf_comm_size(c) == 1)
        return GF_OK;
    uint64_t h = 1469598103934665603ull;
    const unsigned char *b = bytes;
    for (size_t k = 0; k < n; k++)
        h = (h ^ b[k]) * 1099511628211ull;
    long v[2] = {(long)(h >> 1), -(long)(h >> 1)}; /* min and max in one call */
    int rc = gf_comm_allreduce_long(c, v, 2, GF_COMM_MIN, err);
    if (rc)
        return rc;
    if (v[0] != -v[1])
        return GF_ERROR(err, GF_EINVAL,
                        "mpi: the %d ranks were not given the same %s; start every "
                        "rank with the same command line and files",
                        gf_comm_size(c), what);
    return GF_OK;
}

#if GF_HAVE_MPI
MPI_Comm gf_comm_mpi(const gf_comm *c) { return c ? c->comm : MPI_COMM_SELF; }
#endif
