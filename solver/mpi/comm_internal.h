/* The MPI communicator behind a gf_comm, for the files of this room only (solver/mpi). */
#ifndef GF_COMM_INTERNAL_H
#define GF_COMM_INTERNAL_H

#include "solver/mpi/comm.h"

#if GF_HAVE_MPI
#include <mpi.h>
MPI_Comm gf_comm_mpi(const gf_comm *c);
#endif

#endif
