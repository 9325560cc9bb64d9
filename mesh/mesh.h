/* The panel mesh: the one geometric type every stage shares.
 *
 * A mesh is plain data (CHOLMOD style): every field below is public and documented
 * with its size. Panels are flat-ish quadrilaterals or triangles; a triangle stores
 * -1 as its fourth vertex index. Vertices of a panel run counter-clockwise seen from
 * the water, so the normal (right-hand rule) points out of the body into the fluid.
 * Lid panels (part GF_PART_LID) lie on z = 0 inside the waterline; their normal points
 * up (+z), so that wetted surface + lid is a closed surface with outward normals.
 *
 * Symmetry: a mesh may hold only the half (y >= 0, sym GF_SYM_Y) or the quarter
 * (x >= 0, y >= 0, GF_SYM_XY) of a body that is symmetric about y = 0 and/or x = 0;
 * hydrostatics and BEM then report values for the whole body.
 *
 * Axes: x forward, y to port, z up, origin at the centre of the design waterplane;
 * the calm free surface is z = 0. SI units. */
#ifndef GF_MESH_H
#define GF_MESH_H

#include "solver/base/status.h"

typedef enum gf_part {
    GF_PART_HULL = 0,
    GF_PART_SKEG,
    GF_PART_RUDDER,
    GF_PART_NOZZLE,
    GF_PART_PROPELLER,
    GF_PART_BILGE_KEEL,
    GF_PART_LID,
    GF_PART_OTHER,
    GF_PART_COUNT
} gf_part;

typedef enum gf_symmetry {
    GF_SYM_NONE = 0, /* the whole body is meshed */
    GF_SYM_Y = 1,    /* symmetric about the plane y = 0 (a ship); only y >= 0 is meshed */
    GF_SYM_X = 2,    /* symmetric about the plane x = 0; only x >= 0 is meshed */
    GF_SYM_XY = 3    /* both planes; only x >= 0, y >= 0 is meshed */
} gf_symmetry;

typedef struct gf_mesh {
    int nvertex;      /* number of vertices */
    double *vertex;   /* [nvertex][3] coordinates x, y, z (m) */
    int npanel;       /* number of panels (wetted surface and lid) */
    int *panel;       /* [npanel][4] vertex indices, counter-clockwise from the water; [3] = -1 for a triangle */
    int *part;        /* [npanel] gf_part of each panel */
    double *normal;   /* [npanel][3] unit normal out of the body (derived: gf_mesh_update_geometry) */
    double *centroid; /* [npanel][3] area centroid (m) (derived) */
    double *area;     /* [npanel] panel area (m^2) (derived) */
    int symmetry;     /* gf_symmetry of what is stored */
    char name[256];   /* where it came from: file name or generator description */
} gf_mesh;

/* Allocate a mesh with room for nvertex vertices and npanel panels, all zero,
 * fourth vertex index -1, parts GF_PART_HULL. Returns NULL and fills err on failure. */
gf_mesh *gf_mesh_alloc(int nvertex, int npanel, gf_error *err);
/* Free and set *mesh = NULL; NULL is fine. */
void gf_mesh_free(gf_mesh **mesh);
/* Deep copy. */
gf_mesh *gf_mesh_copy(const gf_mesh *mesh, gf_error *err);

/* Recompute normal, centroid and area of every panel from the vertices.
 * A quad's normal is the normalised cross product of its diagonals (exact for a
 * planar quad, the mean plane otherwise); its area is that of the two triangles.
 * Returns GF_EINVAL naming the panel if a vertex index is out of range. */
int gf_mesh_update_geometry(gf_mesh *mesh, gf_error *err);

/* Number of vertices of panel i: 3 or 4. */
static inline int gf_mesh_panel_nvertex(const gf_mesh *mesh, int i)
{
    return mesh->panel[4 * i + 3] < 0 ? 3 : 4;
}

const char *gf_part_name(int part);           /* "hull", "skeg", ..., "other" */
int gf_part_from_name(const char *name);      /* -1 if unknown */
const char *gf_symmetry_name(int symmetry);   /* "none", "y", "x", "xy" */

#endif
