/* CAD solids to panel meshes through Gmsh's OpenCASCADE kernel.
 *
 * gf_cad_mesh imports a user's solid (STEP, IGES or BREP), moves its design
 * waterplane to z = 0, cuts it there, keeps the part below and meshes the wetted
 * surface together with the cut face (the interior waterplane, tagged GF_PART_LID)
 * with quadrilaterals where possible. The parametric tug (mesh/tug.h) uses the very
 * same pipeline (gf_cad_mesh_solids) once its solids are built.
 *
 * Gmsh keeps global state: every call initialises and finalizes Gmsh itself, so
 * calls may follow one another in one process, but they must not run concurrently
 * from several threads. */
#ifndef GF_CAD_H
#define GF_CAD_H

#include <stddef.h>

#include "mesh/mesh.h"
#include "solver/base/status.h"

/* Mesh the solid(s) in the CAD file `path` (.step .stp .iges .igs .brep, case-insensitive;
 * lengths in metres) at target panel size `size` (m). `cut_z` (m) is the height of the
 * design waterplane in the file's coordinates: the body is translated by -cut_z so that
 * the waterplane is z = 0 (x and y are kept). Several solids are fused first.
 * Panels: outward normals, lid at z = 0 (normal +z), all others GF_PART_HULL.
 * Errors: GF_EIO (missing file), GF_EPARSE (the header is not that of the format),
 * GF_EINVAL (bad size, unknown extension, no solid,
 * nothing below the waterplane), GF_ELIB (Gmsh failed, with its message),
 * GF_ENUMERIC (the meshed surface is not closed or not manifold). */
int gf_cad_mesh(const char *path, double size, double cut_z, gf_mesh **out, gf_error *err);

/* ---- The shared pipeline (used by mesh/tug.c) ---------------------------------- */

/* A target panel size for the CAD faces whose bounding box lies inside `box`. */
typedef struct gf_cad_refine {
    double box[6]; /* [6] xmin, ymin, zmin, xmax, ymax, zmax (m) of the original solid */
    double size;   /* panel size (m) on its faces */
    int part;      /* gf_part given to the panels of those faces */
} gf_cad_refine;

typedef struct gf_cad_request {
    double size;                /* target panel size (m) everywhere else */
    int nrefine;                /* number of entries in refine */
    const gf_cad_refine *refine;/* [nrefine] per-solid sizes and parts; a face takes the smallest box that holds it */
    int default_part;           /* gf_part of faces in no box (GF_PART_HULL) */
    int npoint;                 /* number of local size points in point (0: none) */
    const double *point;        /* [npoint][4] x, y, z (m) and a panel size h (m) there: on every face the
                                   size is at most h + GF_CAD_GRADING * (distance to the point), like the
                                   samples along the edges of refined faces (e.g. the two sides of a gap
                                   narrower than their face sizes) */
} gf_cad_request;

/* Panel size grows away from refined faces and size points at this rate (m per m), so the
 * hull around an appendage passes smoothly from the appendage's size to the global size. */
#define GF_CAD_GRADING 0.5

/* GF_OK if ierr == 0, else GF_ELIB with Gmsh's last error message and `what` it was doing. */
int gf_cad_check(int ierr, const char *what, gf_error *err);
/* Free the per-object maps (outDimTagsMap: map_nn arrays, their sizes map_n) that Gmsh's OCC
 * boolean operations return. */
void gf_cad_free_map(int **map, size_t *map_n, size_t map_nn);

/* A Gmsh session. Gmsh sets the process's OpenMP thread count to its own General.NumThreads
 * (1) when it initialises; the session puts the caller's count back when it ends, so that
 * the BEM after a meshing step does not run on one thread. Gmsh 4.8 also prints some
 * warnings with printf whatever General.Terminal says (its quad meshing's
 * "WARNING: shrinks.length==shrinks_max"); during the session the process's standard
 * output is pointed at standard error, so that a command's stdout (--json) stays clean. */
typedef struct gf_cad_session {
    int omp_threads;  /* omp_get_max_threads() before Gmsh started */
    int saved_stdout; /* a duplicate of file descriptor 1 while it points at stderr; -1 if not redirected */
} gf_cad_session;

/* Start a Gmsh session (quiet, no configuration files) with an empty model named
 * `model`; pair a successful begin with gf_cad_session_end. Returns GF_ELIB if Gmsh cannot
 * start or make the model; the session is then already ended (thread count and stdout
 * restored). */
int gf_cad_session_begin(gf_cad_session *session, const char *model, gf_error *err);
void gf_cad_session_end(gf_cad_session *session);

/* Within a session: fuse the OpenCASCADE volumes `volume[0..nvolume)` of the current
 * model, cut the result at z = 0 keeping z <= 0, mesh its faces (sizes per
 * req->refine, quads where possible), and return the panel mesh with outward normals:
 * the face on z = 0 is the lid (GF_PART_LID), other faces take the part of the
 * smallest refine box containing them. The volumes are consumed. */
int gf_cad_mesh_solids(const int *volume, int nvolume, const gf_cad_request *req, gf_mesh **out,
                       gf_error *err);

/* Make the orientation of every panel consistent over each closed component of the
 * mesh (panels sharing an edge run it in opposite directions) and outward (the
 * component's signed volume, by the divergence theorem, is positive). Fails with
 * GF_ENUMERIC naming an edge if an edge has one panel only or more than two.
 * Recomputes the geometry. */
int gf_cad_orient_outward(gf_mesh *mesh, gf_error *err);

#endif
