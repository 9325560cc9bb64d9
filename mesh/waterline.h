/* The waterline of a mesh and the interior lid.
 *
 * The waterline is the set of edges on z = 0 used by exactly one wetted panel. Its chains
 * are returned counter-clockwise seen from above (the direction a lid with normal +z runs
 * them, opposite to the wetted panels). A whole body gives closed loops (an outer
 * boundary per hull, and holes such as moonpools with negative area); a half or quarter
 * mesh gives open chains that start and end on its symmetry planes. */
#ifndef GF_WATERLINE_H
#define GF_WATERLINE_H

#include "mesh/mesh.h"

typedef struct gf_waterline {
    int nchain;       /* number of chains */
    int *start;       /* [nchain + 1] offsets of each chain in vertex[] */
    int *vertex;      /* mesh vertex indices along the chains; a closed loop does not repeat its first */
    int *closed;      /* [nchain] 1: a closed loop, 0: an open chain ending on symmetry planes */
    double *area;     /* [nchain] signed area enclosed seen from above (m^2; closed loops only, else 0) */
    double length;    /* total length of the waterline edges (m) */
} gf_waterline;

/* Fails with GF_EINVAL if a waterline vertex has more than one edge in or out (the waterline
 * touches itself) or an open chain does not end on a symmetry plane of the mesh. */
int gf_mesh_waterline(const gf_mesh *mesh, gf_waterline *wl, gf_error *err);
void gf_waterline_free(gf_waterline *wl);

/* A copy of mesh with lid panels (GF_PART_LID, normal +z) added over the interior waterplane,
 * meshed by Gmsh at panel size `size` with quads where possible. The lid's nodes on the
 * waterline are the mesh's own waterline vertices (no new nodes on the waterline edges), so
 * the result is closed; on a symmetry plane the lid's edge is meshed at `size`.
 * Fails with GF_EINVAL if the mesh already has lid panels or no waterline, GF_ELIB if Gmsh
 * fails. Gmsh is initialised and finalised inside: do not call while another Gmsh session
 * is open in the process. */
int gf_mesh_add_lid(const gf_mesh *mesh, double size, gf_mesh **out, gf_error *err);

#endif
