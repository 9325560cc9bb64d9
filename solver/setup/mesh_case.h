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

/* 1 if the key has an effect on the mesh of the case's mesh.source, 0 if it does not (for a
 * note): mesh.radius with a mesh file, tug.* with anything but the tug, mesh.size with a mesh
 * file that gets no Gmsh lid, mesh.stl_tolerance with a file that is not STL, ... Keys outside
 * the mesh's concern (every key but mesh.*, tug.* and cad.*) give 1. */
int gf_mesh_case_key_applies(const gf_case *c, const char *key);

/* How the case gives the body's rotational inertia (one form at most; keys of ship.*):
 *   GF_INERTIA_MATRIX  ship.inertia: the 3 x 3 inertia tensor about the reference point,
 *                      [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or all 9 entries row by row (symmetric),
 *                      the entries as they stand in the rotational block of the mass matrix
 *                      (I_xy = -integral of x y dm), kg m^2
 *   GF_INERTIA_RADII   ship.radii_of_gyration = [kxx, kyy, kzz] about the reference point (m):
 *                      I = m diag(kxx^2, kyy^2, kzz^2) about the reference point
 *   GF_INERTIA_TUG     ship.roll_inertia (kg m^2) with ship.pitch_gyradius and
 *                      ship.yaw_gyradius (fractions of ship.length), all about the CoG: the
 *                      form of the seed paper's Table 2 (cases/tug.cfg)
 *   GF_INERTIA_NONE    none of them: the inertia is unknown (the RAOs and the time domain need it)
 * Returns the form; missing (when not NULL) gets the keys still to set, e.g.
 * "ship.radii_of_gyration or ship.inertia" (or, for an incomplete GF_INERTIA_TUG, the two
 * gyradii). Two forms at once is an error in gf_mesh_case_inertia. */
typedef enum gf_inertia_form {
    GF_INERTIA_NONE = 0,
    GF_INERTIA_MATRIX,
    GF_INERTIA_RADII,
    GF_INERTIA_TUG
} gf_inertia_form;
gf_inertia_form gf_mesh_case_inertia_form(const gf_case *c, char *missing, size_t nmissing);

/* The inertia tensor about st->ref (row-major 3 x 3, kg m^2) of the body of mass st->mass with
 * its CoG at st->cog, from the case's form of gf_mesh_case_inertia_form. *given = 0 (and the
 * tensor NaN) when the case gives none or an incomplete one. Errors: two forms at once, a
 * radius or diagonal moment that is not > 0, a 9-entry tensor that is not symmetric, a
 * tensor whose part about the CoG (I - m (|r|^2 1 - r r^T), r = CoG - reference point) is not
 * positive definite. */
int gf_mesh_case_inertia(const gf_case *c, const gf_stability *st, double inertia[9], int *given, gf_error *err);

#endif
