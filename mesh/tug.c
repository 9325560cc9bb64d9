/* The parametric harbour tug: hull loft and appendage solids in Gmsh/OpenCASCADE,
 * meshed by the shared CAD pipeline (mesh/cad.c). See mesh/tug.h. */
#include "mesh/tug.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gmshc.h>

#include "mesh/cad.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


/* ---- Hull form: waterline half-breadth b(x), keel depth d(x), section exponent n(x) ---- */

static double smooth_rise(double s) /* 1 at s = 0 to 0 at s = 1 with zero slope at both ends */
{
    return 1.0 - s * s * (3.0 - 2.0 * s);
}

static double hull_b(const gf_tug_geometry *g, double x)
{
    const double half = 0.5 * g->breadth, xs = 0.5 * g->length_overall;
    if (x > g->x_parallel_fwd) { /* full (elliptic) waterline ending on the blunt stem */
        double s = fmin(1.0, (x - g->x_parallel_fwd) / (xs - g->x_parallel_fwd));
        return g->stem_half_width + (half - g->stem_half_width) * sqrt(fmax(0.0, 1.0 - s * s));
    }
    if (x < g->x_parallel_aft) { /* gentle narrowing to the broad transom */
        double s = fmin(1.0, (g->x_parallel_aft - x) / (g->x_parallel_aft + xs));
        return half - (half - g->transom_half_breadth) * s * s;
    }
    return half;
}

static double hull_d(const gf_tug_geometry *g, double x)
{
    const double xs = 0.5 * g->length_overall;
    if (x > g->x_forefoot) { /* elliptic forefoot up to the stem foot */
        double s = fmin(1.0, (x - g->x_forefoot) / (xs - g->x_forefoot));
        return g->stem_depth + (g->draft - g->stem_depth) * sqrt(fmax(0.0, 1.0 - s * s));
    }
    if (x < g->x_parallel_aft) { /* the run rises to the immersed transom over the nozzle */
        double s = fmin(1.0, (g->x_parallel_aft - x) / (g->x_parallel_aft + xs));
        return g->transom_immersion + (g->draft - g->transom_immersion) * smooth_rise(s);
    }
    return g->draft;
}

static double hull_n(const gf_tug_geometry *g, double x)
{
    const double xs = 0.5 * g->length_overall;
    if (x > g->x_parallel_fwd) {
        double s = fmin(1.0, (x - g->x_parallel_fwd) / (xs - g->x_parallel_fwd));
        return g->section_n_mid + (g->section_n_bow - g->section_n_mid) * s;
    }
    if (x < g->x_parallel_aft) {
        double s = fmin(1.0, (g->x_parallel_aft - x) / (g->x_parallel_aft + xs));
        return g->section_n_mid + (g->section_n_transom - g->section_n_mid) * s;
    }
    return g->section_n_mid;
}

/* The 45-degree point of the super-ellipse section (where the outward normal is
 * (0, +-1, -1)/sqrt 2): u = y/b, v = -z/d with u^(n-1)/b = v^(n-1)/d, u^n + v^n = 1. */
static void bilge_point(const gf_tug_geometry *g, double x, double *y, double *z)
{
    double b = hull_b(g, x), d = hull_d(g, x), n = hull_n(g, x);
    double r = pow(d / b, 1.0 / (n - 1.0));
    double u = pow(1.0 + pow(r, n), -1.0 / n);
    *y = b * u;
    *z = -d * u * r;
}

/* ---- Shape details ---------------------------------------------------------------- */

static double nozzle_inner_radius(const gf_tug_geometry *g)
{
    return 0.5 * g->propeller_diameter + g->tip_clearance;
}

static double nozzle_outer_radius(const gf_tug_geometry *g)
{
    return nozzle_inner_radius(g) + g->nozzle_thickness;
}

static double shaft_z(const gf_tug_geometry *g)
{
    return -g->draft + g->shaft_height;
}

/* NACA 4-digit symmetric half-thickness (Abbott & von Doenhoff 1959, eq. 6.2) for
 * thickness ratio tau at xi = x / c. */
static double naca_half_thickness(double tau, double xi)
{
    return 5.0 * tau * (0.2969 * sqrt(xi) - 0.1260 * xi - 0.3516 * xi * xi + 0.2843 * xi * xi * xi -
                        0.1015 * xi * xi * xi * xi);
}

/* Tip radius so that the outermost corner of the tip section reaches D/2: the tip
 * section, an ellipse of chord c and thickness t at pitch angle phi, spans
 * |y| <= sqrt((c/2 cos phi)^2 + (t/2 sin phi)^2) across the blade plane. */
static double blade_tip_plane_radius(const gf_tug_geometry *g)
{
    const double R = 0.5 * g->propeller_diameter, P = g->propeller_pitch_ratio * g->propeller_diameter;
    const double c = 0.75 * g->blade_chord, t = 0.25 * g->blade_thickness;
    double r = R;
    for (int it = 0; it < 20; it++) {
        double phi = atan(P / (2 * M_PI * r));
        double ymax = hypot(0.5 * c * cos(phi), 0.5 * t * sin(phi));
        r = sqrt(fmax(R * R - ymax * ymax, 0.25 * R * R));
    }
    return r;
}

static double hub_x_start(const gf_tug_geometry *g)
{
    /* inside the straight part of the skeg, clear of its rounded tail */
    double tail = fmin(0.6, 0.1 * (g->skeg_x_fwd - g->skeg_x_aft));
    return g->skeg_x_aft + tail + 0.2;
}

/* Panels across a thin appendage at mesh size `size` (tug.h: panels_across, panels_across_size). */
static double panels_across(const gf_tug_geometry *g, double size)
{
    double n = g->panels_across;
    if (g->panels_across_size > 0 && size < g->panels_across_size)
        n *= g->panels_across_size / size;
    return n;
}

#define GF_TUG_TOP_INSIDE (-0.2) /* z (m) of appendage tops buried in the hull, below the waterline */

int gf_tug_geometry_check(const gf_tug_geometry *g, gf_error *err)
{
#define NEED(cond, ...)                                                                                             \
    do {                                                                                                           \
        if (!(cond))                                                                                               \
            return GF_ERROR(err, GF_EINVAL, "tug geometry: " __VA_ARGS__);                                         \
    } while (0)
    const double xs = 0.5 * g->length_overall;
    NEED(g->length_overall > 0 && g->breadth > 0 && g->draft > 0, "length_overall, breadth and draft must be positive");
    NEED(g->depth > g->draft + 0.05, "depth (%g m) must exceed draft (%g m)", g->depth, g->draft);
    NEED(g->nstation >= 7 && g->nstation <= 400, "nstation must be in [7, 400] (got %d)", g->nstation);
    NEED(-xs < g->x_parallel_aft && g->x_parallel_aft < g->x_parallel_fwd && g->x_parallel_fwd < g->x_forefoot &&
             g->x_forefoot < xs,
         "need -length_overall/2 < x_parallel_aft < x_parallel_fwd < x_forefoot < length_overall/2");
    NEED(g->stem_half_width > 0 && g->stem_half_width < 0.25 * g->breadth, "stem_half_width out of range");
    NEED(g->stem_depth > 0 && g->stem_depth < g->draft, "stem_depth must be in (0, draft)");
    NEED(g->transom_half_breadth > 0 && g->transom_half_breadth <= 0.5 * g->breadth,
         "transom_half_breadth must be in (0, breadth/2]");
    NEED(g->transom_immersion > 0.05 && g->transom_immersion < g->draft, "transom_immersion must be in (0.05, draft)");
    NEED(g->section_n_mid >= 1.5 && g->section_n_bow >= 1.5 && g->section_n_transom >= 1.5 &&
             g->section_n_mid <= 12 && g->section_n_bow <= 12 && g->section_n_transom <= 12,
         "section exponents must be in [1.5, 12]");
    NEED(g->skeg_x_aft < g->skeg_x_fwd && g->skeg_x_aft > -xs && g->skeg_x_fwd < g->x_forefoot,
         "skeg_x_aft < skeg_x_fwd, inside the hull");
    NEED(g->skeg_thickness > 0.05 && g->skeg_thickness < 0.5 * g->breadth, "skeg_thickness out of range");
    NEED(g->hub_diameter > 0 && g->hub_diameter < g->skeg_thickness - 0.05,
         "hub_diameter (%g m) must be under skeg_thickness - 0.05 m", g->hub_diameter);
    NEED(g->propeller_blades == 0 || (g->propeller_blades >= 2 && g->propeller_blades <= 7),
         "propeller_blades must be 0 (hub only) or 2..7 (got %d)", g->propeller_blades);
    NEED(g->propeller_diameter > 1.5 * g->hub_diameter, "propeller_diameter must exceed 1.5 hub_diameter");
    NEED(g->propeller_pitch_ratio > 0.2 && g->propeller_pitch_ratio < 3, "propeller_pitch_ratio out of range");
    NEED(g->blade_chord > 0 && g->blade_thickness > 0 && g->blade_thickness < 0.5 * g->blade_chord,
         "blade_chord and blade_thickness must be positive, thickness under half the chord");
    NEED(g->tip_clearance > 0 && g->nozzle_length > 0 && g->nozzle_thickness > 0 && g->strut_thickness > 0,
         "tip_clearance, nozzle_length, nozzle_thickness, strut_thickness must be positive");
    NEED(g->rudder_chord > 0 && g->rudder_thickness_ratio > 0.05 && g->rudder_thickness_ratio < 0.4 &&
             g->rudder_gap > 0,
         "rudder_chord, rudder_gap positive, rudder_thickness_ratio in (0.05, 0.4)");
    NEED(g->bilge_keel_depth > 0 && g->bilge_keel_thickness > 0 && g->bilge_keel_x_aft < g->bilge_keel_x_fwd,
         "bilge keel depth and thickness positive, x_aft < x_fwd");
    /* With fewer than 3 panels across the blades and keels Gmsh 4.8.4's surface mesher hangs
     * (over 5 minutes) or crashes, at sizes 1 and 3 m. */
    NEED(g->panels_across >= 3 && g->panels_across <= 50, "panels_across must be 3..50");
    NEED(g->panels_across_size >= 0 && g->panels_across_size < 1e3, "panels_across_size must be >= 0");
    NEED(g->tip_panel_ratio == 0 || (g->tip_panel_ratio >= 0.1 && g->tip_panel_ratio <= 10),
         "tip_panel_ratio must be 0 (no refinement) or in [0.1, 10] (got %g)", g->tip_panel_ratio);
    NEED(!g->half || !g->with_propeller || g->propeller_blades == 0,
         "a half mesh (mesh.symmetry = y) needs a port-starboard symmetric tug: the %d propeller blades are not; "
         "set tug.propeller_blades = 0 (hub only) or mesh.symmetry = none",
         g->propeller_blades);
    NEED(!g->with_propeller || g->with_skeg, "the propeller needs the skeg (its hub runs out of it): set tug.skeg = true");

    const double za = shaft_z(g), Ro = nozzle_outer_radius(g), Ri = nozzle_inner_radius(g);
    const double xle = g->propeller_x + 0.5 * g->nozzle_length, xte = g->propeller_x - 0.5 * g->nozzle_length;
    NEED(xle < g->skeg_x_aft - 0.1, "the nozzle leading edge (x = %g m) must lie aft of skeg_x_aft", xle);
    NEED(za - Ro >= -g->draft, "the nozzle (bottom z = %g m) reaches below the keel: raise shaft_height", za - Ro);
    NEED(za - 0.5 * g->hub_diameter > -g->draft, "the hub reaches below the keel");
    for (int i = 0; i <= 20; i++) {
        double x = xte + (xle - xte) * i / 20.0;
        NEED(za + Ro < -hull_d(g, x) - 0.05,
             "the nozzle top (z = %g m) must clear the hull bottom (z = %g m at x = %g m) by 0.05 m", za + Ro,
             -hull_d(g, x), x);
    }
    NEED(za + Ri + 0.4 * g->nozzle_thickness < GF_TUG_TOP_INSIDE, "nozzle too high for its strut");
    const double xrl = xte - g->rudder_gap, xrt = xrl - g->rudder_chord;
    NEED(xrt > -xs + 0.1, "the rudder trailing edge (x = %g m) must lie 0.1 m inside the transom (x = %g m)", xrt, -xs);
    NEED(-hull_d(g, xrl) > -g->draft + g->rudder_bottom_height + 0.2, "the rudder has no height under the hull");
    NEED(g->rudder_bottom_height > 0, "rudder_bottom_height must be positive");
    NEED(hub_x_start(g) < g->skeg_x_fwd, "skeg too short to hold the shaft");
    NEED(g->propeller_x - 0.65 > -xs, "the propeller hub reaches beyond the transom");
    NEED(g->bilge_keel_x_aft > -xs + 1.0 && g->bilge_keel_x_fwd < xs - 1.0, "bilge keels must lie 1 m inside the ends");
    for (int i = 0; i <= 10; i++) {
        double x = g->bilge_keel_x_aft + (g->bilge_keel_x_fwd - g->bilge_keel_x_aft) * i / 10.0, y, z;
        bilge_point(g, x, &y, &z);
        double reach = (g->bilge_keel_depth + 0.5 * g->bilge_keel_thickness) / sqrt(2.0);
        NEED(y + reach < 0.5 * g->breadth && z - reach > -g->draft,
             "the bilge keel at x = %g m sticks out beyond the breadth or below the keel", x);
    }
    return GF_OK;
#undef NEED
}

/* ---- Solids ------------------------------------------------------------------------- */

typedef struct builder {
    int ierr;              /* first Gmsh error */
    int half;              /* 1: every solid is cut to y >= 0 as it is added */
    int nvol;              /* solids so far */
    int vol[64];           /* their OCC volume tags */
    int nref;              /* entries in ref */
    gf_cad_refine ref[64]; /* bounding boxes, sizes and parts of every solid as built */
    int npoint, point_cap; /* local size points so far, room in point */
    double *point;         /* [npoint][4] x, y, z (m), panel size (m): gf_cad_request.point */
} builder;

/* A local size point (gf_cad_request.point): the panels are at most h there. */
static void add_size_point(builder *b, const double x[3], double h)
{
    if (b->ierr)
        return;
    if (b->npoint == b->point_cap) {
        int cap = b->point_cap ? 2 * b->point_cap : 256;
        double *p = realloc(b->point, sizeof(double) * 4 * (size_t)cap);
        if (p == NULL) {
            b->ierr = 1;
            return;
        }
        b->point = p, b->point_cap = cap;
    }
    double *p = b->point + 4 * (size_t)b->npoint++;
    p[0] = x[0], p[1] = x[1], p[2] = x[2], p[3] = h;
}

static int pt(builder *b, double x, double y, double z)
{
    int e = 0, t = gmshModelOccAddPoint(x, y, z, 0.0, -1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    return t;
}

/* A closed (periodic) spline through n points. */
static int closed_spline(builder *b, const double (*p)[3], int n)
{
    int tags[128], e = 0;
    for (int i = 0; i < n; i++)
        tags[i] = pt(b, p[i][0], p[i][1], p[i][2]);
    tags[n] = tags[0];
    int c = gmshModelOccAddSpline(tags, (size_t)n + 1, -1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    return c;
}

static int wire(builder *b, int *curves, int n)
{
    int e = 0, w = gmshModelOccAddWire(curves, (size_t)n, -1, 1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    return w;
}

/* The closed foil section through n points (n even; p[0] the leading edge, p[n/2] the trailing
 * edge) as the periodic spline through them, in curves c[0..) (returns 1 or 2). On a whole
 * body the spline is split at the trailing edge (the leading edge is its end point already),
 * so that both thin edges are curves of the model and meshed as mesh edges. With one
 * periodic spline, Gmsh loops on "invalid elements" on the blade surfaces once their tips
 * are refined to 0.06 m (the tip section's leading-edge radius is 0.7 mm), and at 2 m with
 * the tip sizes a rudder edge element runs round its 1 cm trailing edge (an edge shared by four
 * panels). With the split the whole tug's A is symmetric to 2.4e-4 of max|A| at 0.5 m, against
 * 2.5e-3 with one spline (README, tug consistency). A half body needs no split: the cut at
 * y = 0 goes through both edges, and its meshes are those of a single spline. c[0] is the side through p[n/4] on
 * every section, so that lofted sections match. */
static int foil_outline(builder *b, const double (*p)[3], int n, int c[2])
{
    c[0] = closed_spline(b, p, n);
    if (b->half || b->ierr)
        return 1;
    int e = 0, obj[2] = {1, c[0]}, tool[2] = {0, pt(b, p[n / 2][0], p[n / 2][1], p[n / 2][2])}, *out = NULL,
        **map = NULL, nc = 0;
    size_t nout = 0, *map_n = NULL, map_nn = 0;
    gmshModelOccFragment(obj, 2, tool, 2, &out, &nout, &map, &map_n, &map_nn, -1, 1, 1, &e);
    for (size_t i = 0; i + 1 < nout; i += 2)
        if (out[i] == 1 && nc < 2)
            c[nc++] = out[i + 1];
    if (out)
        gmshFree(out);
    gf_cad_free_map(map, map_n, map_nn);
    if (e || nc != 2) {
        if (!b->ierr)
            b->ierr = e ? e : 1;
        return 1;
    }
    double m[3];
    gmshModelOccGetCenterOfMass(1, c[0], m, m + 1, m + 2, &e);
    const double *q = p[n / 4], *r = p[3 * n / 4];
    double dq = 0, dr = 0;
    for (int k = 0; k < 3; k++)
        dq += (m[k] - q[k]) * (m[k] - q[k]), dr += (m[k] - r[k]) * (m[k] - r[k]);
    if (dr < dq) {
        int t = c[0];
        c[0] = c[1], c[1] = t;
    }
    if (e && !b->ierr)
        b->ierr = e;
    return 2;
}

/* The part of volume `tag` with y >= 0 (the half-space as a large box; the solid is consumed). */
static int keep_port_half(builder *b, int tag)
{
    int e = 0, box = gmshModelOccAddBox(-1e3, 0.0, -1e3, 2e3, 1e3, 2e3, -1, &e);
    int obj[2] = {3, tag}, tool[2] = {3, box}, *out = NULL, **map = NULL, vol = -1;
    size_t nout = 0, *map_n = NULL, map_nn = 0;
    gmshModelOccIntersect(obj, 2, tool, 2, &out, &nout, &map, &map_n, &map_nn, -1, 1, 1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    for (size_t i = 0; i + 1 < nout; i += 2)
        if (out[i] == 3 && vol < 0)
            vol = out[i + 1];
    if (out)
        gmshFree(out);
    gf_cad_free_map(map, map_n, map_nn);
    if (vol < 0 && !b->ierr)
        b->ierr = 1;
    return vol;
}

static void add_solid(builder *b, int tag, int part, double size)
{
    if (b->ierr || b->nvol >= 64 || b->nref >= 64)
        return;
    if (b->half && (tag = keep_port_half(b, tag)) < 0)
        return;
    gf_cad_refine *r = &b->ref[b->nref++];
    int e = 0;
    gmshModelOccGetBoundingBox(3, tag, r->box, r->box + 1, r->box + 2, r->box + 3, r->box + 4, r->box + 5, &e);
    if (e) {
        b->ierr = e;
        return;
    }
    r->size = size;
    r->part = part;
    b->vol[b->nvol++] = tag;
}

static int loft(builder *b, int *wires, int n, int ruled)
{
    int *out = NULL, e = 0, vol = -1;
    size_t nout = 0;
    gmshModelOccAddThruSections(wires, (size_t)n, &out, &nout, -1, 1, ruled, -1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    for (size_t i = 0; i + 1 < nout; i += 2)
        if (out[i] == 3)
            vol = out[i + 1];
    if (out)
        gmshFree(out);
    if (vol < 0 && !b->ierr)
        b->ierr = 1;
    return vol;
}

/* Extrude the closed plane curve loop of curves c[0..n) vertically by dz into a solid. */
static int extrude_up(builder *b, int *c, int n, double dz)
{
    int e = 0, loop = gmshModelOccAddCurveLoop(c, (size_t)n, -1, &e);
    int face = gmshModelOccAddPlaneSurface(&loop, 1, -1, &e);
    int dt[2] = {2, face}, *out = NULL, vol = -1;
    size_t nout = 0;
    gmshModelOccExtrude(dt, 2, 0, 0, dz, &out, &nout, NULL, 0, NULL, 0, 0, &e);
    if (e && !b->ierr)
        b->ierr = e;
    for (size_t i = 0; i + 1 < nout; i += 2)
        if (out[i] == 3)
            vol = out[i + 1];
    if (out)
        gmshFree(out);
    if (vol < 0 && !b->ierr)
        b->ierr = 1;
    return vol;
}

/* Hull: super-ellipse sections below the waterline, wall-sided to the deck, lofted. */
static void build_hull(builder *b, const gf_tug_geometry *g, double size)
{
    enum { K = 8 }; /* points per quarter section below the waterline */
    const int ns = g->nstation;
    const double xs = 0.5 * g->length_overall, zd = g->depth - g->draft;
    int *wires = malloc(sizeof(int) * (size_t)ns);
    if (wires == NULL) {
        b->ierr = 1;
        return;
    }
    for (int i = 0; i < ns; i++) {
        const double x = -xs + g->length_overall * 0.5 * (1.0 - cos(M_PI * i / (ns - 1)));
        const double hb = hull_b(g, x), d = hull_d(g, x), n = hull_n(g, x);
        int tags[2 * K + 8], np = 0;
        tags[np++] = pt(b, x, hb, zd);
        tags[np++] = pt(b, x, hb, 0.5 * zd);
        /* port side down to the keel: y = b cos(t)^(2/n), z = -d sin(t)^(2/n) */
        for (int k = 0; k <= K; k++) {
            double t = 0.5 * M_PI * k / K;
            double y = hb * pow(cos(t), 2.0 / n), z = -d * pow(sin(t), 2.0 / n);
            if (k == K)
                y = 0.0;
            tags[np++] = pt(b, x, y, z);
        }
        for (int k = K - 1; k >= 0; k--) {
            double t = 0.5 * M_PI * k / K;
            tags[np++] = pt(b, x, -hb * pow(cos(t), 2.0 / n), -d * pow(sin(t), 2.0 / n));
        }
        tags[np++] = pt(b, x, -hb, 0.5 * zd);
        tags[np++] = pt(b, x, -hb, zd);
        int e = 0, c[2];
        c[0] = gmshModelOccAddSpline(tags, (size_t)np, -1, &e);
        c[1] = gmshModelOccAddLine(tags[np - 1], tags[0], -1, &e);
        if (e && !b->ierr)
            b->ierr = e;
        wires[i] = wire(b, c, 2);
    }
    int v = loft(b, wires, ns, 0);
    free(wires);
    add_solid(b, v, GF_PART_HULL, size);
}

/* A symmetric plan-view foil outline in the plane z = z0, leading edge at x_le, chord c
 * running aft (-x), half-thickness h(xi) from `half`; closed spline, extruded up to z1. */
static int vertical_foil(builder *b, double x_le, double c, double z0, double z1, double y0,
                         double (*half)(const void *, double), const void *data)
{
    enum { N = 14 };
    double p[2 * N][3];
    int np = 0;
    p[np][0] = x_le, p[np][1] = y0, p[np][2] = z0, np++;
    for (int k = 1; k < N; k++) { /* cosine spacing, port side LE -> TE */
        double xi = 0.5 * (1.0 - cos(M_PI * k / N));
        p[np][0] = x_le - xi * c, p[np][1] = y0 + half(data, xi), p[np][2] = z0, np++;
    }
    p[np][0] = x_le - c, p[np][1] = y0, p[np][2] = z0, np++;
    for (int k = N - 1; k >= 1; k--) {
        double xi = 0.5 * (1.0 - cos(M_PI * k / N));
        p[np][0] = x_le - xi * c, p[np][1] = y0 - half(data, xi), p[np][2] = z0, np++;
    }
    int curves[2], nc = foil_outline(b, (const double(*)[3])p, np, curves);
    return extrude_up(b, curves, nc, z1 - z0);
}

typedef struct foil_shape {
    double h;    /* maximum half-thickness (m) */
    double nose; /* fraction of the chord in the elliptic nose */
    double tail; /* fraction of the chord in the elliptic tail */
} foil_shape;

/* Parallel-sided strut with elliptic nose and tail (skeg, headbox strut). */
static double half_rounded(const void *data, double xi)
{
    const foil_shape *f = data;
    if (xi < f->nose) {
        double s = (f->nose - xi) / f->nose;
        return f->h * sqrt(fmax(0.0, 1.0 - s * s));
    }
    if (xi > 1.0 - f->tail) {
        double s = (xi - (1.0 - f->tail)) / f->tail;
        return f->h * sqrt(fmax(0.0, 1.0 - s * s));
    }
    return f->h;
}

/* NACA 00xx (data: thickness ratio, chord) with the trailing edge closed by a small
 * round over the last 2 % of the chord. */
static double half_naca(const void *data, double xi)
{
    const double tau = ((const double *)data)[0], c = ((const double *)data)[1];
    if (xi > 0.98) {
        double s = (xi - 0.98) / 0.02;
        return c * naca_half_thickness(tau, 0.98) * sqrt(fmax(0.0, 1.0 - s * s));
    }
    return c * naca_half_thickness(tau, xi);
}

static void build_skeg(builder *b, const gf_tug_geometry *g, double size)
{
    const double c = g->skeg_x_fwd - g->skeg_x_aft;
    foil_shape f = {0.5 * g->skeg_thickness, fmin(1.5, 0.15 * c) / c, fmin(0.6, 0.1 * c) / c};
    int v = vertical_foil(b, g->skeg_x_fwd, c, -g->draft, GF_TUG_TOP_INSIDE, 0.0, half_rounded, &f);
    add_solid(b, v, GF_PART_SKEG, fmin(size, 2.0 * g->skeg_thickness));
}

static void build_nozzle(builder *b, const gf_tug_geometry *g, double size)
{
    const double L = g->nozzle_length, Ri = nozzle_inner_radius(g), za = shaft_z(g), tau = g->nozzle_thickness;
    const double xle = g->propeller_x + 0.5 * L;
    /* Profile in the meridian plane, s aft of the leading edge, q above the inner radius
     * (m): straight lines and a leading-edge circle, so that the revolved faces are
     * cones, cylinders, a plane ring and a torus (a polygonal approximation of 19A). */
    const double I1[2] = {0.3 * L, 0.0}, I2[2] = {0.7 * L, 0.0}, I3[2] = {L, 0.12 * tau};
    const double O1[2] = {L, 0.26 * tau}, O2[2] = {0.2 * L, tau};
    const double rho = 0.22 * tau, C[2] = {rho, 0.62 * tau}; /* leading-edge circle */
    double Tout[2], Tin[2];
    for (int k = 0; k < 2; k++) { /* tangent points from O2 (outer) and I1 (inner) */
        const double *P = k == 0 ? O2 : I1;
        double dx = P[0] - C[0], dy = P[1] - C[1], d = hypot(dx, dy);
        double th = atan2(dy, dx) + (k == 0 ? 1 : -1) * acos(rho / d);
        double *T = k == 0 ? Tout : Tin;
        T[0] = C[0] + rho * cos(th), T[1] = C[1] + rho * sin(th);
    }
#define NZ(p) pt(b, xle - (p)[0], 0.0, za + Ri + (p)[1])
    const double LE[2] = {C[0] - rho, C[1]};
    int e = 0, c[9];
    int pI1 = NZ(I1), pI2 = NZ(I2), pI3 = NZ(I3), pO1 = NZ(O1), pO2 = NZ(O2), pTo = NZ(Tout), pTi = NZ(Tin);
    int pLE = NZ(LE), pC = NZ(C);
#undef NZ
    c[0] = gmshModelOccAddLine(pI1, pI2, -1, &e);          /* inner straight wall (cylinder) */
    c[1] = gmshModelOccAddLine(pI2, pI3, -1, &e);          /* inner diffuser (cone) */
    c[2] = gmshModelOccAddLine(pI3, pO1, -1, &e);          /* blunt trailing edge (plane ring) */
    c[3] = gmshModelOccAddLine(pO1, pO2, -1, &e);          /* outer aft (cone) */
    c[4] = gmshModelOccAddLine(pO2, pTo, -1, &e);          /* outer forward (cone) */
    c[5] = gmshModelOccAddCircleArc(pTo, pC, pLE, -1, &e); /* leading edge (torus) */
    c[6] = gmshModelOccAddCircleArc(pLE, pC, pTi, -1, &e);
    c[7] = gmshModelOccAddLine(pTi, pI1, -1, &e);          /* inner inlet (cone) */
    /* Revolve the profile curves (not a face: a face revolved by 2 pi would stay behind as
     * an internal wall) into a closed shell and make it a solid. */
    int dt[16], *out = NULL, vol = -1;
    for (int k = 0; k < 8; k++)
        dt[2 * k] = 1, dt[2 * k + 1] = c[k];
    size_t nout = 0;
    gmshModelOccRevolve(dt, 16, 0.0, 0.0, za, 1.0, 0.0, 0.0, 2.0 * M_PI, &out, &nout, NULL, 0, NULL, 0, 0, &e);
    if (e && !b->ierr)
        b->ierr = e;
    int shell[16], nsh = 0;
    for (size_t i = 0; i + 1 < nout && nsh < 16; i += 2)
        if (out[i] == 2)
            shell[nsh++] = out[i + 1];
    if (out)
        gmshFree(out);
    if (nsh > 0) {
        int sl = gmshModelOccAddSurfaceLoop(shell, (size_t)nsh, -1, 0, &e);
        vol = gmshModelOccAddVolume(&sl, 1, -1, &e);
        if (e && !b->ierr)
            b->ierr = e;
    }
    if (vol < 0 && !b->ierr)
        b->ierr = 1;
    /* move the revolution seam away from the strut on top and from the blade planes */
    int vt[2] = {3, vol};
    if (vol >= 0)
        gmshModelOccRotate(vt, 2, 0.0, 0.0, za, 1.0, 0.0, 0.0,
                           (g->propeller_blades > 0 ? M_PI / g->propeller_blades : 0.25 * M_PI) + 0.1, &e);
    if (e && !b->ierr)
        b->ierr = e;
    const double h = fmin(size, L / panels_across(g, size));
    add_solid(b, vol, GF_PART_NOZZLE, h);
    /* headbox strut: from inside the nozzle wall (0.25 .. 0.75 chord) up into the hull */
    foil_shape f = {0.5 * g->strut_thickness, 0.25, 0.25};
    int s = vertical_foil(b, xle - 0.25 * L, 0.5 * L, za + Ri + 0.4 * tau, GF_TUG_TOP_INSIDE, 0.0, half_rounded, &f);
    add_solid(b, s, GF_PART_NOZZLE, h);
}

/* The point at angle th around blade k's elliptic section at radius r (chord c, thickness t):
 * chordwise s = -c/2 cos th and normal n = t/2 sin th, turned by the pitch angle
 * phi = atan(P / (2 pi r)) in the blade's frame (x along the shaft, y across the blade, z = r
 * out along it), the frame rotated about the shaft by the blade's angle 2 pi k / blades. */
static void blade_section_point(const gf_tug_geometry *g, int k, double r, double c, double t, double th,
                                double p[3])
{
    const double P = g->propeller_pitch_ratio * g->propeller_diameter, phi = atan(P / (2.0 * M_PI * r));
    const double a = 2.0 * M_PI * k / g->propeller_blades, ca = cos(a), sa = sin(a);
    const double s = -0.5 * c * cos(th), n = 0.5 * t * sin(th);
    const double xl = s * sin(phi) + n * cos(phi), yl = s * cos(phi) - n * sin(phi), zl = r;
    p[0] = g->propeller_x + xl;
    p[1] = ca * yl - sa * zl;
    p[2] = shaft_z(g) + sa * yl + ca * zl;
}

/* Local panel sizes across the tip clearance (tug.tip_panel_ratio). The tip of blade k (the
 * section at radius r, chord c, thickness t) faces the nozzle bore across a gap of
 * tip_clearance at the section's corners to about 1.7 times that at mid-chord (0.03-0.05 m at
 * the defaults), under blade and nozzle panels of 0.15 and 0.37 m. Constant-strength source
 * panels on two surfaces facing each other across a gap narrower than the panels miss the
 * source variation over the gap (measured on the whole tug at 0.5 m, foil sections split: B
 * symmetric to 0.9-1.2e-3 unrefined, to 3.5-7.2e-4 with 0.03 m panels here, for 1130 more
 * panels; README, tug consistency). Size points every h/2 along the tip section and
 * along its radial projection on the bore ask for panels of h = tip_panel_ratio *
 * tip_clearance on both sides of the gap, growing from there at GF_CAD_GRADING to the blade's
 * and the nozzle's sizes. */
static void tip_clearance_points(builder *b, const gf_tug_geometry *g, int k, double r, double c, double t)
{
    const double h = g->tip_panel_ratio * g->tip_clearance, Ri = nozzle_inner_radius(g), za = shaft_z(g);
    /* perimeter of the section ellipse, semi-axes c/2 and t/2 (Ramanujan's approximation) */
    const double ea = 0.5 * c, eb = 0.5 * t;
    const double perimeter = M_PI * (3.0 * (ea + eb) - sqrt((3.0 * ea + eb) * (ea + 3.0 * eb)));
    const int n = (int)fmin(20000.0, ceil(2.0 * perimeter / h));
    for (int m = 0; m < n; m++) {
        double p[3], q[3];
        blade_section_point(g, k, r, c, t, 2.0 * M_PI * m / n, p);
        const double scale = Ri / hypot(p[1], p[2] - za); /* radially out onto the bore r = Ri */
        q[0] = p[0], q[1] = scale * p[1], q[2] = za + scale * (p[2] - za);
        add_size_point(b, p, h);
        add_size_point(b, q, h);
    }
}

static void build_propeller(builder *b, const gf_tug_geometry *g, double size)
{
    const double za = shaft_z(g), rh = 0.5 * g->hub_diameter, xp = g->propeller_x;
    int e = 0;
    /* hub: shaft cylinder from inside the skeg to aft of the blades, and a tapered cap */
    const double x0 = hub_x_start(g), x1 = xp - 0.3;
    int cyl = gmshModelOccAddCylinder(x0, 0.0, za, x1 - x0, 0.0, 0.0, rh, -1, 2 * M_PI, &e);
    int cone = gmshModelOccAddCone(x1, 0.0, za, -0.35, 0.0, 0.0, rh, 0.3 * rh, -1, 2 * M_PI, &e);
    if (e && !b->ierr)
        b->ierr = e;
    const double hhub = fmin(size, M_PI * g->hub_diameter / (2.0 * panels_across(g, size)));
    add_solid(b, cyl, GF_PART_PROPELLER, hhub);
    add_solid(b, cone, GF_PART_PROPELLER, hhub);
    /* blades: elliptic sections at the root (inside the hub), 0.7 R and the tip, lofted */
    const double R = 0.5 * g->propeller_diameter;
    const double rs[3] = {0.7 * rh, 0.7 * R, blade_tip_plane_radius(g)};
    const double cs[3] = {0.75 * g->blade_chord, g->blade_chord, 0.75 * g->blade_chord};
    const double ts[3] = {g->blade_thickness, 0.5 * g->blade_thickness, 0.25 * g->blade_thickness};
    const double span = rs[2] - rh;
    const double hbl = fmin(size, fmin(span, cs[2]) / panels_across(g, size));
    enum { M = 16 };
    for (int k = 0; k < g->propeller_blades; k++) {
        int wires[3];
        for (int j = 0; j < 3; j++) {
            double p[M][3];
            for (int m = 0; m < M; m++)
                blade_section_point(g, k, rs[j], cs[j], ts[j], 2.0 * M_PI * m / M, p[m]);
            int curves[2], nc = foil_outline(b, (const double(*)[3])p, M, curves);
            wires[j] = wire(b, curves, nc);
        }
        int v = loft(b, wires, 3, 0);
        add_solid(b, v, GF_PART_PROPELLER, hbl);
        if (g->with_nozzle && g->tip_panel_ratio > 0)
            tip_clearance_points(b, g, k, rs[2], cs[2], ts[2]);
    }
}

static void build_rudder(builder *b, const gf_tug_geometry *g, double size)
{
    const double xle = g->propeller_x - 0.5 * g->nozzle_length - g->rudder_gap;
    double naca[2] = {g->rudder_thickness_ratio, g->rudder_chord};
    int v = vertical_foil(b, xle, g->rudder_chord, -g->draft + g->rudder_bottom_height, GF_TUG_TOP_INSIDE, 0.0,
                          half_naca, naca);
    add_solid(b, v, GF_PART_RUDDER, fmin(size, g->rudder_chord / panels_across(g, size)));
}

static void build_bilge_keels(builder *b, const gf_tug_geometry *g, double size)
{
    enum { NS = 7 };
    const double embed = 0.1, t2 = 0.5 * g->bilge_keel_thickness, r2 = 1.0 / sqrt(2.0);
    const double h = fmin(size, g->bilge_keel_depth / panels_across(g, size));
    for (int side = b->half ? 1 : -1; side <= 1; side += 2) { /* a half mesh: the port keel only */
        int wires[NS];
        for (int i = 0; i < NS; i++) {
            double x = g->bilge_keel_x_aft + (g->bilge_keel_x_fwd - g->bilge_keel_x_aft) * i / (NS - 1), y, z;
            bilge_point(g, x, &y, &z);
            y *= side;
            /* outward normal N = (side, -1)/sqrt 2 in (y, z); across the plate T = (1, side)/sqrt 2 */
            const double ny = side * r2, nz = -r2, ty = r2, tz = side * r2;
            const double dn[2] = {-embed, g->bilge_keel_depth};
            int tags[4], e = 0, c[4];
            for (int q = 0; q < 4; q++) {
                double along = dn[q / 2], across = (q == 1 || q == 2) ? t2 : -t2;
                tags[q] = pt(b, x, y + along * ny + across * ty, z + along * nz + across * tz);
            }
            for (int q = 0; q < 4; q++)
                c[q] = gmshModelOccAddLine(tags[q], tags[(q + 1) % 4], -1, &e);
            if (e && !b->ierr)
                b->ierr = e;
            wires[i] = wire(b, c, 4);
        }
        int v = loft(b, wires, NS, 0);
        add_solid(b, v, GF_PART_BILGE_KEEL, h);
    }
}

/* Build every solid of the tug in the current Gmsh model. */
static int build_tug(builder *b, const gf_tug_geometry *g, double size, gf_error *err)
{
    memset(b, 0, sizeof *b);
    b->half = g->half;
    build_hull(b, g, size);
    if (b->ierr)
        return gf_cad_check(b->ierr, "lofting the hull", err);
    if (g->with_skeg)
        build_skeg(b, g, size);
    if (g->with_propeller)
        build_propeller(b, g, size);
    if (g->with_nozzle)
        build_nozzle(b, g, size);
    if (g->with_rudder)
        build_rudder(b, g, size);
    if (g->with_bilge_keels)
        build_bilge_keels(b, g, size);
    return gf_cad_check(b->ierr, "building the appendages", err);
}

/* A Gmsh session and an empty builder for the tug's solids (both released by the caller:
 * free(b), gf_cad_session_end); on failure neither is left open. */
static int begin_build(gf_cad_session *session, builder **b, gf_error *err)
{
    int rc = gf_cad_session_begin(session, "gyroflume", err);
    if (rc)
        return rc;
    *b = gf_calloc(1, sizeof **b, err);
    if (*b == NULL) {
        gf_cad_session_end(session);
        return GF_ENOMEM;
    }
    return GF_OK;
}

/* A half body (every solid cut to y >= 0, so the cut faces lie on y = 0): drop the panels on
 * the plane y = 0, put the vertices there exactly on it, drop unused vertices and mark the
 * mesh GF_SYM_Y. What is left is the port half of the wetted surface and lid, open along y = 0. */
static int drop_symmetry_plane(gf_mesh **mesh, double length, gf_error *err)
{
    gf_mesh *m = *mesh;
    const double tol = 1e-7 * length;
    int *keep = gf_calloc((size_t)m->npanel, sizeof(int), err), *vmap = gf_malloc((size_t)m->nvertex, sizeof(int), err);
    int rc = GF_OK, np = 0, nv = 0;
    if (keep == NULL || vmap == NULL) {
        rc = GF_ENOMEM;
        goto done;
    }
    for (int v = 0; v < m->nvertex; v++)
        vmap[v] = -1;
    for (int i = 0; i < m->npanel; i++) {
        int on_plane = 1;
        for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++)
            on_plane &= fabs(m->vertex[3 * m->panel[4 * i + k] + 1]) <= tol;
        if (on_plane)
            continue;
        keep[i] = 1, np++;
        for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++)
            vmap[m->panel[4 * i + k]] = 0;
    }
    for (int v = 0; v < m->nvertex; v++)
        if (vmap[v] == 0)
            vmap[v] = nv++;
    gf_mesh *h = gf_mesh_alloc(nv, np, err);
    if (h == NULL) {
        rc = GF_ENOMEM;
        goto done;
    }
    for (int v = 0; v < m->nvertex; v++)
        if (vmap[v] >= 0) {
            double *x = h->vertex + 3 * (size_t)vmap[v];
            memcpy(x, m->vertex + 3 * (size_t)v, 3 * sizeof(double));
            if (fabs(x[1]) <= tol)
                x[1] = 0.0;
            if (x[1] < 0 && rc == GF_OK)
                rc = GF_ERROR(err, GF_ENUMERIC, "half tug mesh: vertex at y = %g m on the starboard side", x[1]);
        }
    for (int i = 0, j = 0; i < m->npanel; i++)
        if (keep[i]) {
            for (int k = 0; k < 4; k++)
                h->panel[4 * j + k] = m->panel[4 * i + k] < 0 ? -1 : vmap[m->panel[4 * i + k]];
            h->part[j++] = m->part[i];
        }
    h->symmetry = GF_SYM_Y;
    memcpy(h->name, m->name, sizeof h->name);
    if (rc == GF_OK)
        rc = gf_mesh_update_geometry(h, err);
    if (rc == GF_OK) {
        gf_mesh_free(mesh);
        *mesh = h;
    } else
        gf_mesh_free(&h);
done:
    free(keep);
    free(vmap);
    return rc;
}

int gf_tug_mesh(const gf_tug_geometry *g, double size, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    if (!(size > 0) || !isfinite(size) || size > g->length_overall)
        return GF_ERROR(err, GF_EINVAL, "tug mesh: size must be in (0, length_overall] (got %g m)", size);
    int rc = gf_tug_geometry_check(g, err);
    if (rc)
        return rc;
    gf_cad_session session;
    builder *b = NULL;
    rc = begin_build(&session, &b, err);
    if (rc)
        return rc;
    rc = build_tug(b, g, size, err);
    if (rc == GF_OK) {
        gf_cad_request req = {size, b->nref - 1, b->ref + 1, GF_PART_HULL, b->npoint, b->point};
        rc = gf_cad_mesh_solids(b->vol, b->nvol, &req, out, err);
        if (rc == GF_OK && g->half)
            rc = drop_symmetry_plane(out, g->length_overall, err);
        if (rc && *out)
            gf_mesh_free(out);
    }
    if (rc == GF_OK)
        snprintf((*out)->name, sizeof (*out)->name, "tug L %g m B %g m T %g m, size %g m%s", g->length_overall,
                 g->breadth, g->draft, size, g->half ? ", port half (symmetry y)" : "");
    else
        gf_error_prefix(err, "tug mesh");
    free(b->point);
    free(b);
    gf_cad_session_end(&session);
    return rc;
}
