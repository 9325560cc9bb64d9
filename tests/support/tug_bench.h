/* The set-up the tug benches share (bench_bem_checks, bench_tug_symmetry). */
#ifndef GF_TUG_BENCH_H
#define GF_TUG_BENCH_H

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "solver/bem/bem.h"

/* The tug of a bench: cases/tug.cfg with its settings, meshed, with hydrostatics and stability. */
typedef struct gf_tug_bench {
    gf_case *c;         /* the case (owned) */
    gf_mesh *m;         /* its mesh (owned) */
    gf_hydrostatics hs; /* hydrostatics of m */
    gf_stability st;    /* stability: CoG, restoring (gf_mesh_case_stability) */
    int have_cog;       /* 1 if the case gives the CoG, 0 if it was placed from the hydrostatics */
    double rho, g;      /* water density (kg/m^3) and gravity (m/s^2) of the case */
} gf_tug_bench;

/* cases/tug.cfg at mesh.size = size with the nset settings sets[] ("key=value", applied in
 * order) into *b. 0 on success (free with gf_tug_bench_free); 1 after printing "prog: message"
 * to stderr (then nothing is left allocated). */
int gf_tug_bench_setup(const char *prog, double size, const char *const *sets, int nset, gf_tug_bench *b);
void gf_tug_bench_free(gf_tug_bench *b); /* frees the case and the mesh, setting them to NULL */

/* BEM options for it: rho, g and the case's depth, the reference point at the CoG, no limits,
 * the per-panel solution kept (the checks need it), the lid ("default", "auto" or "none") and
 * the linear solver from bem.solver / bem.gmres_tol. The caller sets the frequencies and
 * headings. */
void gf_tug_bench_options(const gf_tug_bench *b, const char *lid, gf_bem_options *o);

#endif
