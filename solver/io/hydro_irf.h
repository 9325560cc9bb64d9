/* Reader of the radiation impulse response K(t) of a hydro.h5, for the figures of
 * `gyroflume plot`: BEMIO's /body1/hydro_coeffs/radiation_damping/impulse_response_fun/{K, t}
 * (K[6][6][Nt] in C order, t[Nt]), where the file has it.
 *
 * Scale: WEC-Sim's BEMIO stores K normalised by rho (its bodyClass multiplies K by rho), and
 * the flag /simulation_parameters/scaled is 0 in both normalised and dimensional files, so the
 * flag cannot tell them apart. The identity K_ii(0) = (2/pi) int_0^inf B_ii(w) dw (Ogilvie
 * 1964; Cummins 1962) does: it is evaluated on the table's dimensional B(w) (trapezoid over
 * its frequency range) for the largest diagonal term, and the file's K_ii(0) is nearer to it
 * (in ratio) either as written or multiplied by rho. rho is about 1000, far beyond what the
 * truncation of the frequency range changes in the integral (a few tens of per cent), so the
 * decision is unambiguous; a K that matches neither within a factor 10 is refused. */
#ifndef GF_HYDRO_IRF_H
#define GF_HYDRO_IRF_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"

typedef struct gf_hydro_irf {
    int nt;          /* number of samples; 0 when the file has no impulse response */
    double *t;       /* [nt] time (s) */
    double *K;       /* [6][6][nt] K_ij(t) dimensional (N/m, N, N m per unit velocity and second) */
    int normalised;  /* 1 if the file stored K / rho (BEMIO) and it was multiplied by rho */
} gf_hydro_irf;

/* Read path's impulse response (nt = 0 when there is none) and bring it to the dimensional
 * scale of h (the same file's table, read by gf_hydro_read_h5). */
int gf_hydro_irf_read(const char *path, const gf_hydro *h, gf_hydro_irf *irf, gf_error *err);
void gf_hydro_irf_release(gf_hydro_irf *irf);

#endif
