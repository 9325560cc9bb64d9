/* The parametric harbour tug of Li et al. (2022), Table 2: a 3200 HP salvage tug,
 * length overall 32.2 m, moulded breadth 9.1 m, moulded depth 4.5 m, design draft 3.8 m.
 *
 * The paper gives only principal dimensions, so the hull form and the appendages
 * below are a designed, typical single-screw harbour tug (an approximation of the
 * real ship, not its lines): a full elliptic forebody with a raked forefoot, a
 * parallel middle body, a run rising to a broad immersed transom, a centreline skeg
 * carrying the shaft, a Kort nozzle (a 19A-like annular foil ring on a headbox strut)
 * around a 4-bladed propeller (hub and twisted elliptic-section blades), a spade
 * rudder behind the nozzle and two bilge keels along the turn of the bilge.
 *
 * Hull sections are super-ellipses |y/b|^n + |z/d|^n = 1 below the waterline (b the
 * waterline half-breadth, d the keel depth, n the fullness exponent; n = 2 is an
 * ellipse, larger n a fuller section with a harder bilge), wall-sided above it, lofted
 * through stations (OpenCASCADE ThruSections); appendages are solids of real
 * thickness; everything is fused, cut at z = 0 and meshed by mesh/cad.h.
 *
 * Axes: x forward, y to port, z up; origin on the design waterplane, midway between
 * the transom and the stem. Every x below is measured from that origin (m). */
#ifndef GF_TUG_H
#define GF_TUG_H

#include "mesh/mesh.h"
#include "solver/base/status.h"

typedef struct gf_tug_geometry {
    /* Principal dimensions (Li et al. 2022, Table 2) */
    double length_overall; /* m, 32.2: transom to stem, the length of the underwater body */
    double breadth;        /* m, 9.1: moulded breadth, at the design waterline */
    double depth;          /* m, 4.5: moulded depth, keel to deck at side */
    double draft;          /* m, 3.8: design draft, waterline to keel and skeg bottom */

    /* Hull form */
    int nstation;             /* 1, 21: number of lofted stations (cosine-spaced, finer at the ends) */
    double x_parallel_aft;    /* m, -1.0: aft end of the parallel middle body; aft of it the keel rises and the breadth falls */
    double x_parallel_fwd;    /* m, 4.0: forward end of the parallel middle body; forward of it the waterline narrows */
    double x_forefoot;        /* m, 8.0: forward of it the keel rises (elliptically) to the stem foot */
    double stem_half_width;   /* m, 0.15: half-width of the (blunt, flat) stem face */
    double stem_depth;        /* m, 1.9: depth below the waterline of the foot of the stem face */
    double transom_half_breadth; /* m, 4.1: waterline half-breadth at the transom */
    double transom_immersion; /* m, 0.4: depth below the waterline of the transom's lowest point (centreline) */
    double section_n_mid;     /* 1, 3.5: section fullness exponent in the parallel middle body (Cm ~ 0.91) */
    double section_n_bow;     /* 1, 2.0: section fullness exponent at the stem */
    double section_n_transom; /* 1, 4.5: section fullness exponent at the transom */

    /* Skeg: a vertical foil-shaped fin under the aft body, from the keel line into the hull */
    double skeg_x_fwd;     /* m, -2.0: forward end */
    double skeg_x_aft;     /* m, -11.6: aft end (the shaft leaves it there) */
    double skeg_thickness; /* m, 0.8: maximum thickness */

    /* Propeller (4 blades, hub) and Kort nozzle */
    double propeller_diameter;    /* m, 2.2: diameter over the blade tips */
    double propeller_x;           /* m, -13.3: x of the propeller plane (the nozzle's mid-chord) */
    double shaft_height;          /* m, 1.4: height of the shaft axis above the keel (baseline z = -draft) */
    int propeller_blades;         /* 1, 4: number of blades; 0: the hub only (blades left out of the model) */
    double propeller_pitch_ratio; /* 1, 1.0: pitch / diameter (blade angle atan(P / (2 pi r))) */
    double hub_diameter;          /* m, 0.6: hub (boss) diameter */
    double blade_chord;           /* m, 0.6: blade chord at 0.7 R (0.75 of it at the root and tip) */
    double blade_thickness;       /* m, 0.1: maximum blade thickness at the root (0.5 of it at 0.7 R, 0.25 at the tip) */
    double tip_clearance;         /* m, 0.03: radial gap between blade tips and the nozzle's inner wall */
    double nozzle_length;         /* m, 1.1: nozzle chord (19A: 0.5 of the diameter) */
    double nozzle_thickness;      /* m, 0.187: maximum radial wall thickness (19A: 0.17 of the chord) */
    double strut_thickness;       /* m, 0.2: thickness of the headbox strut carrying the nozzle */

    /* Rudder: spade rudder behind the nozzle, NACA 00xx section, stock into the hull */
    double rudder_chord;            /* m, 1.6 */
    double rudder_thickness_ratio;  /* 1, 0.18: NACA 0018 */
    double rudder_gap;              /* m, 0.15: gap between the nozzle trailing edge and the rudder leading edge */
    double rudder_bottom_height;    /* m, 0.35: height of the rudder's lower edge above the keel */

    /* Bilge keels: plates normal to the hull at the 45-degree point of the bilge, both sides */
    double bilge_keel_x_aft;     /* m, -6.0 */
    double bilge_keel_x_fwd;     /* m, 5.0 */
    double bilge_keel_depth;     /* m, 0.4: height out of the hull */
    double bilge_keel_thickness; /* m, 0.05 */

    /* Which appendages are built (1 yes, 0 no; all 1 by default). Leaving one out is a
     * model choice or a diagnostic (which part causes what in the BEM); the propeller
     * needs the skeg (its hub runs out of it). */
    int with_skeg;        /* 1: the skeg */
    int with_propeller;   /* 1: hub and blades */
    int with_nozzle;      /* 1: Kort nozzle and its headbox strut */
    int with_rudder;      /* 1: the spade rudder */
    int with_bilge_keels; /* 1: both bilge keels */

    /* Meshing */
    int panels_across; /* 1, 3..50 (fewer hang Gmsh): minimum panels across the span of a thin appendage (bilge keel depth,
                          blade and rudder chord, nozzle chord, hub circumference / 6) */
    double panels_across_size; /* m, 0: panels_across at every mesh size; > 0: below this mesh size the panels
                                  across grow as panels_across * panels_across_size / size, so that a
                                  refinement study refines the appendages with the hull */
    double tip_panel_ratio;    /* 1, 1.0: panel size at the blade tips and on the nozzle bore facing them, as a
                                  multiple of tip_clearance (graded at GF_CAD_GRADING to the blade and nozzle
                                  sizes); 0: no local refinement, else 0.1..10. Only with blades and the nozzle */
    int half;          /* 1: mesh only y >= 0 and mark the mesh GF_SYM_Y (the BEM then solves the two
                          symmetry blocks); needs a port-starboard symmetric tug (propeller_blades = 0
                          or no propeller) */
} gf_tug_geometry;

/* Check g for consistency (positive sizes, the nozzle clear of the hull bottom, blades
 * inside the nozzle, appendages within the waterline length, bilge keels inside the
 * breadth). Returns GF_EINVAL naming the field. */
int gf_tug_geometry_check(const gf_tug_geometry *g, gf_error *err);

/* Build the tug with Gmsh/OpenCASCADE and mesh its wetted surface and lid at target
 * panel size `size` (m; thin appendages are refined to at least g->panels_across
 * panels across their span). Panels carry their part (hull, skeg, rudder, nozzle
 * (with its strut), propeller (hub and blades), bilge_keel, lid) and outward normals.
 * With g->half: every solid is cut to y >= 0 before meshing, the panels of the cut plane
 * are dropped and the mesh (open along y = 0) is marked GF_SYM_Y; without, the foil sections
 * (blades, rudder, skeg, strut) are split at their trailing edges, so that no panel wraps
 * round a leading or trailing edge (the cut at y = 0 does that on the half). With blades and
 * the nozzle, panels of about g->tip_panel_ratio * g->tip_clearance lie on both sides of the
 * tip clearance, graded to the blade and nozzle sizes.
 * Initialises and finalizes Gmsh itself (see mesh/cad.h: not thread-safe). */
int gf_tug_mesh(const gf_tug_geometry *g, double size, gf_mesh **out, gf_error *err);

#endif
