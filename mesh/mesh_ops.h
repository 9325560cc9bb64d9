/* Operations on whole meshes: mirroring symmetric halves, merging coincident
 * vertices, counting parts, bounding boxes. Plain functions on gf_mesh, no I/O. */
#ifndef GF_MESH_OPS_H
#define GF_MESH_OPS_H

#include "mesh/mesh.h"

/* The whole body of a symmetric mesh: the stored panels plus their mirror images
 * about y = 0 and/or x = 0 (vertex order reversed so normals stay outward).
 * Vertices lying on a symmetry plane (|y| or |x| <= tol) are shared, not duplicated; with
 * tol < 0 none is, and copy c holds panel for panel the image of the stored mesh (its panel i
 * at c * npanel + i, its vertex v at c * nvertex + v). The copies come in the order: stored,
 * mirrored about y = 0 (GF_SYM_Y, GF_SYM_XY), about x = 0 (GF_SYM_X, GF_SYM_XY), about both
 * (GF_SYM_XY). For GF_SYM_NONE the result is a plain copy. geometry is updated. */
int gf_mesh_expand_symmetry(const gf_mesh *mesh, double tol, gf_mesh **out, gf_error *err);

/* Merge vertices closer than tol (max-norm) into one, drop unused vertices, and
 * renumber panels. A panel that then repeats a vertex keeps it (the checks report it);
 * a quad whose 3rd and 4th index became equal is stored as a triangle. */
int gf_mesh_merge_vertices(gf_mesh *mesh, double tol, gf_error *err);

/* A new mesh holding the panels of a then those of b (vertices not merged; symmetry of a,
 * which must equal b's). Geometry is updated. */
gf_mesh *gf_mesh_concat(const gf_mesh *a, const gf_mesh *b, gf_error *err);

/* Cut the mesh at the free surface: wetted panels are clipped to z <= 0 (edges crossing z = 0
 * are split there, exactly on z = 0), panels entirely above are dropped; a clipped quad that
 * becomes a pentagon is stored as a quad and a triangle. Lid panels (on z = 0) are kept.
 * A closed hull with its above-water part becomes a wetted surface open at the waterline.
 * Returns a new mesh (geometry updated, vertices merged). */
int gf_mesh_cut_waterline(const gf_mesh *mesh, gf_mesh **out, gf_error *err);

/* The vertex order of the mirror image of a panel (one reflection) with n (3 or 4) vertices
 * in[0..n): reversed so that the normal stays outward, and such that the image's derived
 * geometry and quadrature are the mirror of the panel's: a quad (v0 v1 v2 v3) becomes
 * (v0 v3 v2 v1), keeping v0 first, so that the centroid and area of a warped quad, summed over
 * the fan of triangles from its first vertex (gf_mesh_update_geometry), and with them the mean
 * plane the panel is integrated on, are mirrored (a reversal to (v3 v2 v1 v0) fans from v3: on
 * the tug's warped hull quads at 2 m a centroid 0.04 m off the mirror, and half and whole
 * solves differed by 1e-3 of A); its bilinear map of [-1, 1]^2 is the transposed mirror (u and
 * v swapped), whose tensor Gauss points are the same. A triangle (v0 v1 v2) becomes
 * (v1 v0 v2): its map is the quad (v0 v1 v2 v2) collapsed at the last vertex
 * (solver/panel/panel_integrals.h), which must stay last for mirrored Gauss points (u -> -u).
 * out[3] = -1 for a triangle. */
void gf_mesh_mirror_order(const int *in, int n, int out[4]);

/* Reverse the vertex order (and so the normal) of panel i. */
void gf_mesh_flip_panel(gf_mesh *mesh, int i);

/* Panels per part: counts[GF_PART_COUNT]. */
void gf_mesh_part_counts(const gf_mesh *mesh, int counts[GF_PART_COUNT]);

/* Bounding box of the vertices used by panels: box[0] = min, box[1] = max. */
void gf_mesh_bbox(const gf_mesh *mesh, double box[2][3]);

/* A typical length for tolerances: the diagonal of the bounding box (1 if empty). */
double gf_mesh_length_scale(const gf_mesh *mesh);



/* Undirected edges of the panels (lid included): each with the number of panels using it
 * and how many of them run it from v[0] to v[1] (for consistent orientation, a shared
 * edge is run once each way). Sorted by (v[0], v[1]); *edges is malloc'ed. */
typedef struct gf_mesh_edge {
    int v[2];     /* vertex indices, v[0] < v[1] */
    int uses;     /* panels using the edge */
    int forward;  /* of those, how many run it v[0] -> v[1] */
    int panel[2]; /* the first two panels using it (0-based), -1 if none */
} gf_mesh_edge;
int gf_mesh_edges(const gf_mesh *mesh, gf_mesh_edge **edges, int *nedge, gf_error *err);
#endif
