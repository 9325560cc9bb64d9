/* Panel integrals of the Green function over constant-strength flat panels.
 *
 * For a flat panel P (3 or 4 vertices, counter-clockwise seen from the side its unit
 * normal n points to, i.e. from the water) and a field point x:
 *
 *     S(x)      = int_P G(x, xi) dS_xi                  (source potential)
 *     grad_x S  = int_P grad_x G(x, xi) dS_xi           (induced velocity of a unit source density)
 *     D(x)      = int_P n(xi) . grad_xi G(x, xi) dS_xi  (normal-dipole potential)
 *
 * (a) Rankine kernel G = 1/|x - xi|, integrated exactly (Hess & Smith 1964; Newman 1986,
 *     J. Eng. Math. 20:113-126). In the panel's local frame (x projected to P0 in the plane,
 *     height h = (x - c) . n), with per edge i its in-plane outward unit normal m_i, the signed
 *     distance t_i = (V_i - P0) . m_i and L_i = int_edge dl / r (the edge integral of Newman 1986):
 *         D        = Omega                    (the solid angle of P seen from x, signed)
 *         S        = sum_i t_i L_i - h Omega  (divergence theorem in the plane)
 *         grad_x S = -sum_i m_i L_i - Omega n (so n . grad_x S = -D exactly)
 *     Omega = sum_i [f_i(s_b) - f_i(s_a)], f(s) = sigma atan2(s t rho^2, (r+|h|)(t^2 r + |h| s^2)),
 *     rho^2 = s^2 + t^2, sigma = sign(h): free of cancellation at edges, vertices and in the plane;
 *     beyond two panel radii Omega comes from van Oosterom & Strackee's triangle formula instead.
 *
 *     SIGN CONVENTION. D > 0 for x on the side n points to: D -> +2 pi as x approaches the
 *     panel's interior from that (fluid) side and -2 pi from the other side; D of a closed
 *     polyhedron with outward normals, summed over its faces, is -4 pi inside, 0 outside and
 *     -2 pi on a face. For x exactly in the panel's plane the caller chooses the limit with
 *     `side`: +1 (the fluid side, the one n points to), -1 (the other side), 0 (the principal
 *     value, mean of the two). So the self term of a collocation point at the centroid with
 *     side = +1 is D = +2 pi and grad_x S = -sum_i m_i L_i - 2 pi n (the normal velocity of a
 *     unit source density on the fluid side is -2 pi: G here has no 1/(4 pi)).
 *     Points exactly on an edge or vertex (in the plane): S and D are exact and finite
 *     (D = side * interior angle); the in-plane part of grad_x S diverges like log there, so the
 *     log-divergent term of that edge is left out and `singular` is set.
 *
 *     Away from the panel the exact formulas are replaced, for speed, by Gauss rules of 4 x 4
 *     points beyond GF_PANEL_GAUSS4_RATIO radii and 3 x 3 beyond GF_PANEL_GAUSS3_RATIO (error
 *     estimates below 1e-10 relative), and far away (|x - c| >= GF_PANEL_MULTIPOLE_RATIO *
 *     radius) by the monopole + quadrupole expansion about the area centroid (the dipole
 *     moment is zero there); its truncation error is below 1e-10 relative to |S| and
 *     |grad_x S| at that ratio (remainder <= sum_{n>=3} (n+1) (radius/R)^n).
 *
 * (b) Image terms coef / |x - (xi, eta, zsign*zeta + zshift)| (gf_rankine_term of solver/green/green.h):
 *     the integral over P equals the integral of 1/r over the reflected panel P' (vertices
 *     mapped, order reversed when zsign = -1 so that P' stays counter-clockwise about its
 *     normal n' = (n_x, n_y, zsign n_z)); D over P uses n(xi) . grad_xi, which maps to n' on P'.
 *
 * (c) Any smooth or log-singular kernel (the wave part of a gf_green) by tensor Gauss-Legendre
 *     points on the bilinear map of the panel (a triangle is a quad with its last vertex
 *     doubled). Each (sub)panel gets the fewest points (1..8 per direction) whose Gauss error
 *     estimate (Abramowitz & Stegun 25.4.30 for a wave of length `length`, and for a log
 *     singularity at the distance of the kernel's singular point: for the free-surface Green
 *     function the image of x above z = 0, where the wave part behaves like log r1) is below
 *     tol. Too close to the singular point for that, but small against `length`: Duffy's
 *     transformation about the nearest point of the panel, in angular and geometrically graded
 *     radial coordinates (exact for the 1/r of the gradient, smooth for the log). Too large
 *     against `length`: split in four and repeat. See gf_panel_quadrature.
 *     Non-convex quads: exact in (a), (b) and in the whole-panel Duffy rule (triangles seen from
 *     behind count negatively); the split sub-panels assume the bilinear map is one-to-one, as it
 *     is for convex quads (non-convex ones are best split into two triangles by the mesher).
 *
 * (d) gf_panel_influence sums (a), (b) and (c) for a gf_green (per frequency set-up in a
 *     gf_panel_green).
 *
 * Use in a BEM: build each panel once with gf_panel_from_mesh (its plane goes through the
 * mesh's centroid, so that the mesh centroid used as collocation point is exactly in the plane
 * of its own panel even for a warped quad: the self term then takes the limit given by side);
 * precompute image panels with gf_panel_reflect if the Rankine images are wanted separately.
 * `side` is relative to the panel's own normal: +1 approaches from the side n points to (the
 * water, for hull panels). For a lid panel in z = 0 the free-surface image panel coincides
 * with the panel with its normal flipped; gf_panel_rankine_image carries the same physical
 * approach over to it (side * sign(n . n')), so both terms take the same one-sided limit.
 *
 * Everything is reentrant and thread-safe (no global state); no I/O. */
#ifndef GF_PANEL_INTEGRALS_H
#define GF_PANEL_INTEGRALS_H

#include <complex.h>

#include "mesh/mesh.h"
#include "solver/base/status.h"

/* Beyond this many panel radii the Rankine integrals use the multipole expansion. */
#define GF_PANEL_MULTIPOLE_RATIO 3500.0
/* Beyond these, and nearer than the multipole, a 3 x 3 / 4 x 4 Gauss rule (error < 1e-10). */
#define GF_PANEL_GAUSS3_RATIO 56.0
#define GF_PANEL_GAUSS4_RATIO 18.0
/* Most image terms a gf_panel_green keeps. */
#define GF_PANEL_MAX_TERMS 8

/* What to compute (bit flags). */
enum {
    GF_PANEL_NEED_S = 1,    /* the source potential S */
    GF_PANEL_NEED_GRAD = 2, /* grad_x S */
    GF_PANEL_NEED_D = 4,    /* the normal-dipole potential D */
    GF_PANEL_NEED_ALL = 7
};

/* A flat panel prepared once (plain data). */
typedef struct gf_panel {
    int nvertex;             /* 3 or 4 */
    double vertex[4][3];     /* [nvertex][3] vertices projected onto the panel's plane (m); [3] = [2] for a triangle */
    double normal[3];        /* unit normal n (out of the body into the water) */
    double centroid[3];      /* area centroid c (m), in the plane */
    double area;             /* m^2 */
    double radius;           /* max |vertex - centroid| (m) */
    double e1[3], e2[3];     /* unit in-plane axes, e1 x e2 = n */
    double local[4][2];      /* [nvertex][2] vertex coordinates along e1, e2 relative to c (m) */
    double edge_length[4];   /* [nvertex] length of edge i from vertex i to vertex i+1 (m) */
    double edge_tangent[4][2]; /* [nvertex][2] unit tangent of edge i in (e1, e2) */
    double second_moment[3][3]; /* int (xi - c)(xi - c)^T dS (m^4), global axes */
    double moment_max;       /* largest eigenvalue of second_moment (m^4): the larger principal moment in
                              * the panel's plane (the one along the normal is 0) */
    double gauss1[1][4];     /* [1]: the 1-point Gauss rule (x, y, z in m; weight = area in m^2) of the bilinear map */
    double gauss2[4][4];     /* [4]: 2 x 2 Gauss points and weights */
    double gauss3[9][4];     /* [9]: 3 x 3 Gauss points (x, y, z in m) and weights (m^2) of the panel */
    double gauss4[16][4];    /* [16]: the same for 4 x 4 */
} gf_panel;

/* Prepare a panel from nvertex (3 or 4) vertices. normal may be NULL (then the normalised
 * cross product of the diagonals, of two edges for a triangle); if given it must be a unit
 * vector on the same side as that cross product. Vertices are projected onto the plane through
 * their mean with that normal (a non-planar quad gets its mean plane, as in Hess & Smith).
 * Returns GF_EINVAL for a bad count, a degenerate panel or a normal against the vertex order. */
int gf_panel_init(gf_panel *panel, const double (*vertex)[3], int nvertex, const double normal[3],
                  gf_error *err);
/* Panel i of a mesh, with the mesh's normal. */
int gf_panel_from_mesh(gf_panel *panel, const gf_mesh *mesh, int i, gf_error *err);
/* The image panel: xi -> (xi, eta, zsign*zeta + zshift), zsign = +1 or -1, orientation kept
 * consistent (normal (n_x, n_y, zsign n_z), vertex order reversed when zsign = -1). */
void gf_panel_reflect(const gf_panel *panel, double zsign, double zshift, gf_panel *image);

/* Rankine integrals (real). */
typedef struct gf_panel_rankine {
    double S;        /* int_P 1/r dS (m) */
    double dS[3];    /* grad_x S (dimensionless), global axes */
    double D;        /* int_P d(1/r)/dn_xi dS (sr): the signed solid angle */
    int singular;    /* 1 if x lies exactly on an edge or vertex in the panel's plane (grad_x S: finite part) */
} gf_panel_rankine;

/* int_P 1/|x - xi| dS and friends; exact near, multipole far. side (+1, -1, 0) chooses the
 * limit when x lies in the panel's plane (see the sign convention above); ignored otherwise.
 * Fields not asked for in need are set to 0. */
void gf_panel_rankine_eval(const gf_panel *panel, const double x[3], int need, int side,
                           gf_panel_rankine *out);
/* The same, always by the exact formulas / always by the multipole expansion (for tests and
 * for callers that want one method). */
void gf_panel_rankine_exact(const gf_panel *panel, const double x[3], int need, int side,
                            gf_panel_rankine *out);
void gf_panel_rankine_multipole(const gf_panel *panel, const double x[3], int need,
                                gf_panel_rankine *out);
/* The same with the far-field rules chosen for a target relative error tol instead of the
 * fixed 1e-10 of gf_panel_rankine_eval: the multipole expansion where its remainder bound
 * 4 (radius / R)^3 <= tol, else the fewest n x n Gauss points (n = 1..4) whose estimate
 * 2 c_n (2n+1)! (radius / d)^(2n) <= tol, but never within GF_PANEL_RANKINE_MIN_GAUSS radii,
 * else the exact formulas. tol = 1e-10 gives about the thresholds of gf_panel_rankine_eval;
 * the BEM uses 1e-7 (solver/bem/bem_kernel.c): 2 x 2 points beyond 55 radii, 3 x 3 beyond 12,
 * 4 x 4 beyond 8 (the minimum), multipole beyond 342. The rule holds the squared distance
 * ratios (prepare it once with gf_panel_rankine_rule_init). */
#define GF_PANEL_RANKINE_MIN_GAUSS 8.0
typedef struct gf_panel_rankine_rule {
    double multipole2; /* (R / radius)^2 from which the multipole expansion is used */
    double gauss2[4];  /* [n - 1]: (d / radius)^2 from which n x n Gauss points are used */
} gf_panel_rankine_rule;
void gf_panel_rankine_rule_init(gf_panel_rankine_rule *rule, double tol);
void gf_panel_rankine_eval_rule(const gf_panel *panel, const double x[3], int need, int side,
                                const gf_panel_rankine_rule *rule, gf_panel_rankine *out);
/* int_P 1/|x - (xi, eta, zsign*zeta + zshift)| dS (and gradient, D with n(xi) of P).
 * side refers to the approach along P's normal n; it is carried to the image panel. */
void gf_panel_rankine_image(const gf_panel *panel, double zsign, double zshift, const double x[3],
                            int need, int side, gf_panel_rankine *out);

/* Complex panel integrals. */
typedef struct gf_panel_influence_result {
    double complex S;     /* int_P G dS (m) */
    double complex dS[3]; /* grad_x S (dimensionless) */
    double complex D;     /* int_P dG/dn_xi dS (dimensionless) */
    int singular;         /* 1 if a Rankine part had x on an edge/vertex (see gf_panel_rankine) */
    int npoint;           /* kernel evaluations used by the quadrature part */
} gf_panel_influence_result;

/* A kernel K(x, xi) for the quadrature: fills *G = K, dGx = grad_x K (if need has
 * GF_PANEL_NEED_GRAD) and dGxi = grad_xi K (if need has GF_PANEL_NEED_D). Returns GF_OK or a
 * gf_status (then filling err). */
typedef int (*gf_panel_kernel)(void *user, const double x[3], const double xi[3], int need,
                               double complex *G, double complex dGx[3], double complex dGxi[3],
                               gf_error *err);

/* How to integrate a kernel by quadrature. */
typedef struct gf_panel_quadrature_rule {
    double length;        /* m: shortest length on which the kernel varies away from its
                             singular point (1/k for waves of wavenumber k; INFINITY if none) */
    int has_singular;     /* 1 if the kernel is singular (at most log) at `singular` */
    double singular[3];   /* m: that point (for the wave part: x reflected in z = 0) */
    double tol;           /* target relative error (e.g. 1e-8): chooses the Gauss counts, and
                             8 / 6 / 4 points per direction of the Duffy rule for tol < 1e-7 /
                             < 1e-5 / else. An estimate, not a bound (tests: within 2 tol) */
    int max_level;        /* most subdivision levels (each level halves the size), e.g. 14 */
    double pole_distance; /* m: a lower bound of the distance from x to the nearest 1/r-type
                             singularity of the kernel outside the panel (the finite-depth
                             images that are not Rankine terms); 0 or INFINITY: none */
    double log_weight;    /* a / |f|: the log term's coefficient a over a lower bound of the
                             kernel's size near `singular` (scales the log term's error
                             estimate of the one-point centroid rule); 0: 1 (no information) */
} gf_panel_quadrature_rule;

/* out = int_P K dS, grad_x, D = int_P n . grad_xi K dS by adaptive Gauss quadrature.
 * Errors of the kernel are passed on. out->npoint counts the kernel evaluations; the work is
 * bounded: a subdivision asked for after GF_PANEL_MAX_POINTS evaluations fails with GF_ENUMERIC
 * (the message gives the level, the panel's radius, the kernel's length and the distances). */
#define GF_PANEL_MAX_POINTS 200000
int gf_panel_quadrature(const gf_panel *panel, const double x[3], gf_panel_kernel kernel,
                        void *user, const gf_panel_quadrature_rule *rule, int need,
                        gf_panel_influence_result *out, gf_error *err);

/* The whole-panel tensor Gauss rule of gf_panel_quadrature's fast path (after the one-point
 * test): the map centre (u, v) = (0, 0), its largest vertex distance and the shape factors of
 * the error estimate (half-widths over the radius, Jacobian slopes), prepared once per panel;
 * gf_panel_gauss_order gives the n of the n x n rule panel->gauss<n> that gf_panel_quadrature
 * takes for that rule (1..4), or 0 where it subdivides or uses Duffy's rule. The same
 * functions serve gf_panel_quadrature, so a caller that evaluates the points itself gets the
 * same choice to the last bit. */
typedef struct gf_panel_gauss_shape {
    double centre[3];   /* the map's centre (m) */
    double radius;      /* largest vertex distance from it (m) */
    double fu, fv;      /* half-widths of the map over the radius */
    double fmax;        /* max(fu, fv) */
    double ju, jv;      /* slopes of the map's (linear) Jacobian */
} gf_panel_gauss_shape;
void gf_panel_gauss_shape_init(const gf_panel *panel, gf_panel_gauss_shape *shape);
int gf_panel_gauss_order(const gf_panel_gauss_shape *shape, const gf_panel_quadrature_rule *rule);
/* The points of panel->gauss<n>, n = 1..4 ([n*n][4]: x, y, z in m, weight in m^2). */
const double (*gf_panel_gauss_points(const gf_panel *panel, int n))[4];

/* ---- (d) The full Green function of solver/green/green.h -------------------------------------- */
typedef struct gf_green gf_green; /* solver/green/green.h */

/* Per-frequency set-up of the panel integrals of one gf_green (plain data, read-only after
 * gf_panel_green_init, shared by all threads). */
typedef struct gf_panel_green {
    const gf_green *green; /* the Green function (not owned) */
    double depth;          /* water depth h (m), INFINITY for deep water */
    double K;              /* w^2/g (1/m); 0 and INFINITY for the limits */
    double k0;             /* progressive wavenumber, k0 tanh(k0 h) = K (1/m) (derived) */
    double length;         /* quadrature length scale of the wave part (m) (derived) */
    double tol;            /* target relative error of the wave-part quadrature (default 1e-8) */
    int max_level;         /* most subdivision levels of the wave-part quadrature (default 14) */
    int row_table;         /* 1: gf_panel_influence_wave_row interpolates the one-point pairs of a row from a
                              table of the wave part in (R, depth) (an approximation, see panel_influence.c;
                              in deep water with a row plan, one table in (R, -(z + zeta)) shared by all
                              rows); 0 (default): one Green-function call each */
    int nterm;             /* number of Rankine terms (from gf_green_rankine_terms) */
    double coef[GF_PANEL_MAX_TERMS];   /* [nterm] coefficient of each 1/r term */
    double zsign[GF_PANEL_MAX_TERMS];  /* [nterm] +1 or -1 */
    double zshift[GF_PANEL_MAX_TERMS]; /* [nterm] (m) */
} gf_panel_green;

/* Set up for green, which was allocated with this depth and K (checked: GF_EINVAL if not).
 * tol and max_level may be changed afterwards: tol is the target relative error of each
 * panel's wave-part integral; on a ship mesh (tests/bench_panel.c) it costs on average about
 * 28 / 18 / 10 Green-function evaluations per panel pair at tol 1e-8 / 1e-6 / 1e-4 for a 2 s
 * wave and 13 / 8 / 5 for a 20 s wave (1 m panels); pairs near the free-surface singularity
 * take a few thousand. */
int gf_panel_green_init(gf_panel_green *pg, const gf_green *green, double depth, double K,
                        gf_error *err);

/* S, grad_x S and D of the complete G (Rankine terms exact + wave part by quadrature) of one
 * panel at x. need: GF_PANEL_NEED_* flags; side as in gf_panel_rankine_eval. */
int gf_panel_influence(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need,
                       int side, gf_panel_influence_result *out, gf_error *err);
/* The wave part alone (G minus the Rankine terms of pg, by the quadrature of (c)): what
 * gf_panel_influence adds to the exact Rankine integrals. */
int gf_panel_influence_wave(const gf_panel_green *pg, const gf_panel *panel, const double x[3], int need,
                            gf_panel_influence_result *out, gf_error *err);
/* What the one-point rule and the whole-panel Gauss choice need of a panel, packed (136 bytes instead of the panel's 1.3 kB,
 * so that a row's pass over thousands of panels stays in cache). */
typedef struct gf_panel_brief {
    double centroid[3]; /* area centroid (m) */
    double normal[3];   /* unit normal */
    double area;        /* m^2 */
    double radius;      /* max |vertex - centroid| (m) */
    double m2;          /* tr(second_moment) / area (m^2) */
    double m1;          /* moment_max / area (m^2): the smooth term of the one-point test */
    gf_panel_gauss_shape gauss; /* the whole-panel Gauss rule's data, for the pairs the one-point rule does not take */
} gf_panel_brief;
void gf_panel_brief_init(const gf_panel *panel, gf_panel_brief *brief);

/* What the row tables (gf_panel_green.row_table) of one frequency share over one panel set:
 * the mapped depths of the panels' centroids and 2 x 2 Gauss points on each t-axis level
 * (panel_influence.c) and the Gauss points packed, so that a row looks them up instead of computing a logarithm and a
 * square root per pair. Made once per frequency before the rows (O(levels x n), levels ~ 10 -
 * 25), read-only afterwards and shared by the threads. *plan = NULL (and GF_OK) when pg has no
 * row tables (deep water, the limits). */
typedef struct gf_panel_row_plan gf_panel_row_plan;
int gf_panel_row_plan_alloc(const gf_panel_green *pg, const gf_panel *panel, const gf_panel_brief *brief, int n,
                            gf_panel_row_plan **plan, gf_error *err);
void gf_panel_row_plan_free(gf_panel_row_plan **plan); /* sets *plan = NULL */
/* The bytes gf_panel_row_plan_alloc takes for n panels whose deepest centroid is zmax (m) below
 * z = 0, at wavenumber k0 (1/m): the memory plan's figure (0 for arguments out of range). */
size_t gf_panel_row_plan_bytes(double k0, double zmax, int n);
/* The same for deep water, whose plan holds the rows' shared table: n panels whose pairs lie within
 * the horizontal distance Rmax and -(z + zeta) <= Tmax (m), at K (1/m). */
size_t gf_panel_row_plan_bytes_deep(double K, double Rmax, double Tmax, int n);

/* The same (S and D only, identical numbers) for one field point x and the n panels
 * panel[0..n), into S[n] and D[n]: the assembly loop of a BEM row, with the test of the
 * one-point centroid rule and its single Green-function call done here without the general
 * path's per-pair set-up. brief[n] (may be NULL: made on the fly) holds gf_panel_brief_init
 * of the panels. *npoint (may be NULL) gets the number of kernel evaluations. With
 * pg->row_table the one-point pairs are interpolated instead (see gf_panel_green); plan (may be
 * NULL, or one made for other panels or another pg: then ignored) gives the same numbers sooner. */
int gf_panel_influence_wave_row(const gf_panel_green *pg, const gf_panel *panel, const gf_panel_brief *brief, int n,
                                const gf_panel_row_plan *plan, const double x[3], double complex *S,
                                double complex *D, long *npoint, gf_error *err);

#endif
