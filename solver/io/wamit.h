/* WAMIT numeric output files (.1, .3, .3fk, .3sc, .hst) of a gf_hydro. */
#ifndef GF_WAMIT_H
#define GF_WAMIT_H

#include "solver/base/hydro.h"
#include "solver/base/status.h"

/* WAMIT numeric output files (WAMIT v7 manual, ch. 4) with ULEN = 1, non-dimensionalised
 * as WAMIT does: Abar = A/(rho L^k), Bbar = B/(rho w L^k) (.1; k = 3, 4, 5 for
 * translation-translation, mixed, rotation-rotation), Xbar = X/(rho g A L^m) (.3; m = 2
 * for forces, 3 for moments), Cbar = C/(rho g L^k) (.hst; k = 2, 3, 4). Periods in the first
 * column, PER = -1 for w = 0 and PER = 0 for w = inf (the limits written only if has_limits).
 * The excitation file is written three times: prefix.3 (total), .3fk and .3sc.
 * Modes are 1-based as in WAMIT; terms below 1e-30 are still written (no thresholding). */
int gf_hydro_write_wamit(const char *prefix, const gf_hydro *hydro, gf_error *err);

#endif
