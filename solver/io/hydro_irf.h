/* Reader of the radiation impulse response K(t) of a hydro.h5, for the figures of
 * `gyroflume plot`: BEMIO's /body1/hydro_coeffs/radiation_damping/impulse_response_fun/{K, t}
 * (K[6][6][Nt] in C order, t[Nt]), where the file has it.
 *
 * Scale: a gyroflume hydro.h5 holds K dimensional under /gyroflume/dimensional, which is read
 * when present. Otherwise BEMIO's K is K / rho when /simulation_parameters/scaled = 0 (WEC-Sim's
 * bodyClass multiplies it by rho) and dimensional when it is 1. As a check that K belongs to the
 * table, K_ii(0) of the largest diagonal term must be within a factor 10 of
 * (2/pi) int_0^inf B_ii(w) dw (Ogilvie 1964; Cummins 1962), evaluated on the table's B(w): a
 * wrong scale is off by a factor of the order of rho (about 1000), the truncation of the
 * frequency range moves the integral by a few tens of per cent. */
#ifndef GF_HYDRO_IRF_H
#define GF_HYDRO_IRF_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"

typedef struct gf_hydro_irf {
    int nt;          /* number of samples; 0 when the file has no impulse response */
    double *t;       /* [nt] time (s) */
    double *K;       /* [6][6][nt] K_ij(t) dimensional (N/m, N, N m per unit velocity and second) */
    int normalised;  /* 1 if the file stored K / rho (BEMIO, scaled = 0) and it was multiplied by rho */
} gf_hydro_irf;

/* Read path's impulse response (nt = 0 when there is none) and bring it to the dimensional
 * scale of h (the same file's table, read by gf_hydro_read_h5). */
int gf_hydro_irf_read(const char *path, const gf_hydro *h, gf_hydro_irf *irf, gf_error *err);
void gf_hydro_irf_release(gf_hydro_irf *irf);

#endif
