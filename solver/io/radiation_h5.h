/* The radiation memory (impulse response and state space) in hydro.h5, BEMIO's layout. */
#ifndef GF_RADIATION_H5_H
#define GF_RADIATION_H5_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/td/radiation_memory.h"

/* Write impulse_response_fun {K[6][6][Nt], t[Nt], w[Nf]} and state_space {A/all[6][6][n][n],
 * B/all[6][6][n][1], C/all[6][6][1][n], D/all[6][6], it[6][6], r2t[6][6]} (n = max order,
 * zero padded; BEMIO's layout) under /body1/hydro_coeffs/radiation_damping/ of an existing
 * hydro.h5, replacing what is there. Either r or ss may be NULL. */
int gf_radiation_write_h5(const char *path, const gf_hydro *h, const gf_retardation *r,
                          const gf_radiation_ss *ss, gf_error *err);

#endif
