/* Meshes and hydrostatic set-up from a case file (keys mesh.*, ship.*, environment.*). */
#ifndef GF_MESH_CASE_H
#define GF_MESH_CASE_H

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh.h"

/* The mesh the case describes, dispatching on mesh.source:
 *   file        mesh.file (.gdf .dat .nemoh .stl .msh .vtu, by extension; relative to the
 *               current folder)
 *   hemisphere  mesh.radius, mesh.size          sphere    mesh.radius, mesh.depth, mesh.size
 *   cylinder    mesh.radius, mesh.draft, mesh.size
 *   box         mesh.length, mesh.breadth, mesh.draft, mesh.size
 *   (primitives also take mesh.symmetry and mesh.lid; a file without lid panels gets a Gmsh
 *   lid at mesh.size when mesh.lid is true, gf_mesh_add_lid; mesh.cut_waterline = true first
 *   cuts a file's mesh at z = 0, gf_mesh_cut_waterline)
 *   tug         the parametric tug of ship.* and tug.* (gf_tug_geometry_from_case, mesh/tug.h)
 *   cad         mesh.file (.step .iges .brep) cut at cad.waterplane_z (mesh/cad.h)
 * Errors name the key or the file. */
int gf_mesh_from_case(const gf_case *c, gf_mesh **out, gf_error *err);

/* The centre of gravity, mass, reference point, rho and g of the case, and with them the
 * stability (GM, restoring) of the mesh's hydrostatics:
 *   CoG: cog_override if not NULL; else ship.cog, with its z replaced by KB + BM_T - GM_T
 *   when ship.gm_t > 0 (the paper gives GM, not KG); the CoG is "known" only if one of
 *   cog_override, ship.cog or ship.gm_t was set (returns 0 in *have_cog otherwise).
 *   mass: ship.mass, 0 = rho V.  reference point: ship.reference_point, [] = the CoG.
 *   rho, g: environment.rho / g unless rho_override / g_override > 0. */
int gf_mesh_case_stability(const gf_case *c, const gf_hydrostatics *hs, const double *cog_override,
                           double rho_override, double g_override, int *have_cog, gf_stability *st, double *rho,
                           double *g, gf_error *err);

#endif
