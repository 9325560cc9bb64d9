/* The processes of a distributed run (MPI): the one room of gyroflume that speaks MPI and
 * ScaLAPACK (solver/mpi/dist_lu.h); everything else sees an opaque communicator.
 *
 * A NULL communicator, or one of a single rank, is the serial run: every function below then
 * does what one process alone would (a reduction returns its input, a broadcast nothing), so
 * callers keep one code path. The program starts MPI only when a launcher (mpirun, srun) started
 * it (gf_comm_launched): the plain binary never initialises MPI and behaves as a serial build.
 * A build without MPI (make MPI=0, or the Debian packages absent) compiles this room without
 * mpi.h: gf_comm_world_alloc then fails with GF_EUNSUPPORTED when a launcher asked for more
 * than one rank.
 * Threads: MPI is initialised with MPI_THREAD_FUNNELED; only the thread that called
 * gf_comm_world_alloc calls these functions (OpenMP regions inside a rank make no MPI calls). */
#ifndef GF_COMM_H
#define GF_COMM_H

#include <stddef.h>

#include "solver/base/status.h"

typedef struct gf_comm gf_comm; /* opaque */

/* 1 if this build has MPI and ScaLAPACK. */
int gf_comm_built(void);
/* Ranks the launcher asked for, read from its environment (OMPI_COMM_WORLD_SIZE of mpirun,
 * PMI_SIZE or PMIX_SIZE of srun); 0 when no launcher started the process. No MPI call: usable
 * before any initialisation and in a build without MPI. */
int gf_comm_launched(void);
/* MPI_COMM_WORLD: initialises MPI (once per process). GF_EUNSUPPORTED in a build without MPI
 * when the launcher asked for more than one rank; with one rank, *c = NULL (the serial run). */
int gf_comm_world_alloc(gf_comm **c, gf_error *err);
/* Finalises MPI (after the last call of any rank's function). */
void gf_comm_world_free(gf_comm **c);

int gf_comm_rank(const gf_comm *c); /* 0 for NULL */
int gf_comm_size(const gf_comm *c); /* 1 for NULL */
/* Ranks that share this rank's node (memory: MemAvailable is the node's, shared by them). */
int gf_comm_node_size(const gf_comm *c);

typedef enum gf_comm_op { GF_COMM_SUM = 0, GF_COMM_MIN = 1, GF_COMM_MAX = 2 } gf_comm_op;
/* In place over all ranks: v[0 .. n) of doubles, or longs. Collective. */
int gf_comm_allreduce_double(const gf_comm *c, double *v, size_t n, gf_comm_op op, gf_error *err);
int gf_comm_allreduce_long(const gf_comm *c, long *v, size_t n, gf_comm_op op, gf_error *err);
/* bytes of buf from rank root to every rank. Collective. */
int gf_comm_bcast(const gf_comm *c, void *buf, size_t bytes, int root, gf_error *err);
/* v[0 .. n) of every rank into all[rank * n + k] on every rank. Collective. */
int gf_comm_allgather_double(const gf_comm *c, const double *v, size_t n, double *all, gf_error *err);
int gf_comm_barrier(const gf_comm *c, gf_error *err);
/* GF_EINVAL unless every rank gives the same bytes (a checksum of them compared): ranks started
 * with different inputs would otherwise compute a matrix that is no one's. what names the
 * inputs in the message. Collective. */
int gf_comm_agree(const gf_comm *c, const void *bytes, size_t n, const char *what, gf_error *err);
/* Joins a status over the ranks: the first (lowest rank's) non-zero code wins, its message
 * broadcast to every rank, so that all ranks stop together with the same error. Collective. */
int gf_comm_join_status(const gf_comm *c, int rc, gf_error *err);

/* A shared counter (one-sided MPI: a window on rank 0, atomic fetch-and-add), the work queue of
 * a batch: every call of gf_comm_counter_next on any rank returns a different value, 0, 1, 2 ...
 * in the order of the calls, without rank 0 having to answer. alloc and free are collective. */
typedef struct gf_comm_counter gf_comm_counter; /* opaque */
gf_comm_counter *gf_comm_counter_alloc(const gf_comm *c, gf_error *err);
long gf_comm_counter_next(gf_comm_counter *q);
void gf_comm_counter_free(gf_comm_counter **q);

#endif
