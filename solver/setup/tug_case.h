/* The parametric tug's geometry from a case file: the case side of mesh/tug.h. */
#ifndef GF_TUG_CASE_H
#define GF_TUG_CASE_H

#include "cases/case.h"
#include "mesh/tug.h"

/* The geometry of a case: ship.length, ship.breadth, ship.depth, ship.draft, the
 * tug.* keys (cases/case_schema.c) and mesh.symmetry ("none", or "y" for the port half;
 * "x" and "xy" are refused: the tug has no fore-aft symmetry), checked with
 * gf_tug_geometry_check. Mesh it with gf_tug_mesh(g, mesh.size). */
int gf_tug_geometry_from_case(const gf_case *c, gf_tug_geometry *g, gf_error *err);

/* Fill g with the paper's tug: the defaults of the ship.* and tug.* keys of the case
 * schema (cases/case_schema.c). Fails only when out of memory. */
int gf_tug_geometry_default(gf_tug_geometry *g, gf_error *err);

#endif
