/* The set-up the tug benches share (bench_bem_checks, bench_tug_symmetry). */
#ifndef GF_TUG_BENCH_H
#define GF_TUG_BENCH_H

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh_case.h"
#include "solver/bem.h"

/* cases/tug.cfg at mesh.size = size with the nset settings sets[] ("key=value", applied in
 * order), meshed (*m), with its hydrostatics (*hs) and stability (*st, *have_cog, *rho, *g as
 * gf_mesh_case_stability gives them). 0 on success (the caller frees *c and *m); 1 after
 * printing "prog: message" to stderr (then nothing is left allocated). */
int gf_tug_bench_setup(const char *prog, double size, const char *const *sets, int nset, gf_case **c, gf_mesh **m,
                       gf_hydrostatics *hs, gf_stability *st, int *have_cog, double *rho, double *g);

/* BEM options for it: rho, g and the case's depth, the reference point at the CoG, no limits,
 * the per-panel solution kept (the checks need it), the lid ("default", "auto" or "none") and
 * the linear solver from bem.solver / bem.gmres_tol. The caller sets the frequencies and
 * headings. */
void gf_tug_bench_options(const gf_case *c, const gf_stability *st, double rho, double g, const char *lid,
                          gf_bem_options *o);

#endif
