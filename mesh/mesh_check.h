/* Mesh quality checks (`gyroflume mesh --check`): what a BEM run needs of a mesh.
 *
 * Errors (the mesh is not fit for a BEM run):
 *   orientation   an edge run the same way by its two panels (a flipped panel), or a negative
 *                 enclosed volume (all normals into the body)
 *   open_edge     an edge used by one panel only, that is neither on the waterline z = 0 nor on
 *                 a symmetry plane of the mesh (a hole)
 *   nonmanifold   an edge used by three or more panels
 *   degenerate    a panel with a repeated vertex or (near) zero area
 *   intersection  two panels that cross (triangle-triangle test on a bounding-box grid;
 *                 panels sharing a vertex are not tested against each other)
 *   above_surface a panel with a vertex above the free surface z = 0
 *   panel_size    a panel larger than the shortest wavelength asked for / panels_per_wavelength
 * Warnings (accuracy, not validity):
 *   warped        a quad whose vertices lie off its mean plane by more than warp_max of its size
 *   aspect        longest edge^2 / area (x sqrt(3)/4 for triangles: 1 for a square or an
 *                 equilateral triangle) above aspect_max */
#ifndef GF_MESH_CHECK_H
#define GF_MESH_CHECK_H

#include "mesh/mesh.h"

typedef enum gf_check_kind {
    GF_CHECK_ORIENTATION = 0,
    GF_CHECK_OPEN_EDGE,
    GF_CHECK_NONMANIFOLD,
    GF_CHECK_DEGENERATE,
    GF_CHECK_INTERSECTION,
    GF_CHECK_ABOVE_SURFACE,
    GF_CHECK_PANEL_SIZE,
    GF_CHECK_WARPED,
    GF_CHECK_ASPECT,
    GF_CHECK_KIND_COUNT
} gf_check_kind;

typedef struct gf_check_options {
    double warp_max;              /* largest distance of a quad vertex from the mean plane / panel size (default 0.05) */
    double aspect_max;            /* largest aspect ratio (default 20) */
    double wavelength_min;        /* shortest wavelength asked for (m); 0: no panel-size check */
    double panels_per_wavelength; /* panels per shortest wavelength required (default 6) */
    int max_issues;               /* issues stored in the report (counts are complete; default 1000) */
} gf_check_options;

/* Defaults listed above. */
void gf_check_options_default(gf_check_options *opt);

typedef struct gf_check_issue {
    int kind;     /* gf_check_kind */
    int panel;    /* panel index (0-based), -1 for the whole mesh */
    int other;    /* the other panel (orientation, intersection, nonmanifold) or -1 */
    double value; /* the measured figure (warp ratio, aspect, size in m, z in m, volume in m^3) */
    double limit; /* the limit it broke (same unit), NaN if none */
} gf_check_issue;

typedef struct gf_check_report {
    int closed;                       /* 1: no open or non-manifold edges (waterline and symmetry edges allowed) */
    int oriented;                     /* 1: orientation consistent and enclosed volume positive */
    int nerror;                       /* issues of the error kinds (counted, not only stored) */
    int nwarning;                     /* issues of the warning kinds */
    int count[GF_CHECK_KIND_COUNT];   /* issues per kind */
    int npanel_flagged;               /* panels with at least one issue */
    double volume;                    /* enclosed volume of the stored mesh (m^3), NaN without wetted panels */
    double panel_size_max;            /* largest panel size (longest edge or diagonal, m) */
    double aspect_max;                /* largest aspect ratio found */
    double warp_max;                  /* largest warp ratio found */
    int nissue;                       /* issues stored in issue[] (at most options.max_issues) */
    gf_check_issue *issue;            /* [nissue], malloc'ed: gf_check_report_free */
} gf_check_report;

int gf_mesh_check(const gf_mesh *mesh, const gf_check_options *opt, gf_check_report *report, gf_error *err);
void gf_check_report_free(gf_check_report *report);

const char *gf_check_kind_name(int kind); /* "orientation", "open_edge", ... */
int gf_check_kind_is_error(int kind);
/* One line for an issue: "panel 12 (hull): warped: 0.081 of its size off the mean plane (limit 0.05)". */
void gf_check_issue_text(const gf_mesh *mesh, const gf_check_issue *issue, char *buf, size_t len);

#endif
