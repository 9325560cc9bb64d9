/* The parametric tug (mesh/tug.h) and CAD import (mesh/cad.h).
 *
 * Checks against the paper's principal dimensions (Li et al. 2022, Table 2), against
 * an independent quadrature of the design sections, against analytic box volumes, and
 * the mesh's own invariants (closure, orientation, lid on z = 0, parts). */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gmshc.h>

#include "mesh/cad.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh.h"
#include "mesh/mesh_ops.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"

/* Volume of a closed mesh from its vertices alone: (1/6) sum over panel triangles
 * p0 . (p1 x p2) (divergence theorem); independent of the stored normals. */
static double mesh_volume(const gf_mesh *m)
{
    double v = 0;
    for (int i = 0; i < m->npanel; i++) {
        int nv = gf_mesh_panel_nvertex(m, i);
        const double *a = m->vertex + 3 * m->panel[4 * i];
        for (int k = 1; k + 1 < nv; k++) {
            const double *b = m->vertex + 3 * m->panel[4 * i + k], *c = m->vertex + 3 * m->panel[4 * i + k + 1];
            v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
    }
    return v / 6.0;
}

static int cmp(const void *x, const void *y)
{
    long a = *(const long *)x, b = *(const long *)y;
    return (a > b) - (a < b);
}

/* Every directed edge (a, b) must be matched by exactly one (b, a): closed and
 * consistently oriented. Returns the number of unmatched directed edges. */
static int unmatched_edges(const gf_mesh *m)
{
    int n = 0;
    for (int i = 0; i < m->npanel; i++)
        n += gf_mesh_panel_nvertex(m, i);
    long *key = malloc(sizeof(long) * (size_t)n);
    int k = 0;
    for (int i = 0; i < m->npanel; i++) {
        int nv = gf_mesh_panel_nvertex(m, i);
        for (int j = 0; j < nv; j++)
            key[k++] = (long)m->panel[4 * i + j] * m->nvertex + m->panel[4 * i + (j + 1) % nv];
    }
    int bad = 0;
    /* sort and look up each reversed edge by bisection */
    qsort(key, (size_t)n, sizeof(long), cmp);
    for (int i = 0; i < n; i++) {
        long a = key[i] / m->nvertex, b = key[i] % m->nvertex, want = b * m->nvertex + a;
        int lo = 0, hi = n - 1, found = 0;
        while (lo <= hi) {
            int mid = (lo + hi) / 2;
            if (key[mid] == want) {
                found = 1;
                break;
            }
            if (key[mid] < want)
                lo = mid + 1;
            else
                hi = mid - 1;
        }
        if (!found || (i + 1 < n && key[i + 1] == key[i]))
            bad++;
    }
    free(key);
    return bad;
}

/* Independent estimate of the hull's displaced volume from the design definition
 * (mesh/tug.h): super-ellipse sections of area 2 b d G(1+1/n)^2 / G(1+2/n) integrated
 * by Simpson's rule. The loft interpolates the same sections, so the two agree closely;
 * appendages add a few percent. */
static double design_hull_volume(const gf_tug_geometry *g)
{
    const double xs = 0.5 * g->length_overall, half = 0.5 * g->breadth;
    const int n = 2000;
    double v = 0;
    for (int i = 0; i <= n; i++) {
        double x = -xs + g->length_overall * i / n, b = half, d = g->draft, e = g->section_n_mid, s;
        if (x > g->x_parallel_fwd) {
            s = (x - g->x_parallel_fwd) / (xs - g->x_parallel_fwd);
            b = g->stem_half_width + (half - g->stem_half_width) * sqrt(fmax(0, 1 - s * s));
            e = g->section_n_mid + (g->section_n_bow - g->section_n_mid) * s;
        }
        if (x > g->x_forefoot) {
            s = (x - g->x_forefoot) / (xs - g->x_forefoot);
            d = g->stem_depth + (g->draft - g->stem_depth) * sqrt(fmax(0, 1 - s * s));
        }
        if (x < g->x_parallel_aft) {
            s = (g->x_parallel_aft - x) / (g->x_parallel_aft + xs);
            b = half - (half - g->transom_half_breadth) * s * s;
            d = g->transom_immersion + (g->draft - g->transom_immersion) * (1 - s * s * (3 - 2 * s));
            e = g->section_n_mid + (g->section_n_transom - g->section_n_mid) * s;
        }
        double area = 2 * b * d * tgamma(1 + 1 / e) * tgamma(1 + 1 / e) / tgamma(1 + 2 / e);
        v += area * ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2));
    }
    return v * g->length_overall / n / 3.0;
}

typedef struct tug_figures {
    int npanel, nquad, count[GF_PART_COUNT];
    int lid_forward; /* lid panels forward of x = propeller_x + 4 m */
    double volume, wetted_area, bbox[6], wl_breadth;
} tug_figures;

static void check_tug(const gf_tug_geometry *g, double size, tug_figures *f)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    int rc = gf_tug_mesh(g, size, &m, &err);
    if (rc != GF_OK)
        fail_msg("gf_tug_mesh(size %g): %s", size, err.message);
    memset(f, 0, sizeof *f);
    f->npanel = m->npanel;
    for (int c = 0; c < 3; c++)
        f->bbox[c] = 1e30, f->bbox[c + 3] = -1e30;
    for (int i = 0; i < m->nvertex; i++)
        for (int c = 0; c < 3; c++) {
            double v = m->vertex[3 * i + c];
            f->bbox[c] = fmin(f->bbox[c], v);
            f->bbox[c + 3] = fmax(f->bbox[c + 3], v);
        }
    /* closed, consistently oriented, positive enclosed volume (outward normals) */
    assert_int_equal(unmatched_edges(m), 0);
    f->volume = mesh_volume(m);
    double v_normals = 0;
    for (int i = 0; i < m->npanel; i++)
        for (int c = 0; c < 3; c++)
            v_normals += m->centroid[3 * i + c] * m->normal[3 * i + c] * m->area[i] / 3.0;
    /* equal for flat panels; recombined quads on curved faces are slightly warped */
    gf_assert_rel(v_normals, f->volume, 2e-3);
    assert_true(f->volume > 0);
    /* the mesh helper's hydrostatics (int z n_z dS) on the same panels */
    gf_hydrostatics hs;
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
    gf_assert_rel(hs.volume, f->volume, 2e-3);
    gf_assert_close(hs.waterline_box[1][1] - hs.waterline_box[0][1], g->breadth, 0.01);

    const double za = -g->draft + g->shaft_height, Ri = 0.5 * g->propeller_diameter + g->tip_clearance;
    const double x_nle = g->propeller_x + 0.5 * g->nozzle_length;
    const double x_rle = g->propeller_x - 0.5 * g->nozzle_length - g->rudder_gap;
    double bk_h = 0;
    int nbk = 0;
    for (int i = 0; i < m->npanel; i++) {
        const int p = m->part[i];
        const double *c = m->centroid + 3 * i, *n = m->normal + 3 * i;
        assert_true(p >= 0 && p < GF_PART_COUNT);
        f->count[p]++;
        if (p != GF_PART_LID)
            f->wetted_area += m->area[i];
        f->nquad += gf_mesh_panel_nvertex(m, i) == 4;
        assert_true(c[2] <= 1e-9); /* nothing above the free surface */
        if (p == GF_PART_LID) {
            for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++)
                gf_assert_close(m->vertex[3 * m->panel[4 * i + k] + 2], 0.0, 1e-6);
            gf_assert_close(n[2], 1.0, 1e-9); /* the lid's normal points up, out of the body */
            for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++)
                f->wl_breadth = fmax(f->wl_breadth, 2 * fabs(m->vertex[3 * m->panel[4 * i + k] + 1]));
            f->lid_forward += c[0] > g->propeller_x + 4.0;
        } else {
            assert_true(c[2] < 0);
        }
        if (p == GF_PART_PROPELLER && c[0] < x_nle) /* blades and hub inside the nozzle bore */
            assert_true(hypot(c[1], c[2] - za) < Ri);
        if (p == GF_PART_RUDDER)
            assert_true(c[0] <= x_rle + 1e-3 && c[0] >= x_rle - g->rudder_chord - 1e-3);
        if (p == GF_PART_NOZZLE)
            assert_true(c[0] <= x_nle + 1e-3 && c[0] >= x_nle - g->nozzle_length - 1e-3);
        if (p == GF_PART_BILGE_KEEL) {
            assert_true(fabs(c[1]) > 0.25 * g->breadth);
            assert_true(c[0] > g->bilge_keel_x_aft - 1e-3 && c[0] < g->bilge_keel_x_fwd + 1e-3);
            bk_h += sqrt(m->area[i]);
            nbk++;
        }
        if (p == GF_PART_SKEG)
            assert_true(fabs(c[1]) <= 0.5 * g->skeg_thickness + 1e-3);
    }
    for (int p = 0; p < GF_PART_COUNT; p++)
        if (p != GF_PART_OTHER && f->count[p] == 0)
            fail_msg("size %g: no panel tagged %s", size, gf_part_name(p));
    /* thin appendages resolved: bilge keel panels are at most half the keel's depth */
    assert_true(bk_h / nbk < 0.5 * g->bilge_keel_depth);
    gf_mesh_free(&m);
}

/* The tug without propeller blades (hub only) is symmetric about y = 0: its port half
 * (mesh.symmetry = y) mirrored must be a closed body with the volume and wetted area of the
 * whole mesh with blades at the same size (an independent Gmsh mesh; the four blades add
 * about 0.1 m^3 and 3.5 m^2, 1.5e-4 and 0.8 % of them). */
static void check_half_tug(const gf_tug_geometry *g0, double volume, double wetted_area)
{
    gf_tug_geometry g = *g0;
    gf_error err = {0};
    g.half = 1;
    gf_mesh *m = NULL;
    /* the blades break the symmetry: refused, naming the way out */
    assert_int_equal(gf_tug_mesh(&g, 2.0, &m, &err), GF_EINVAL);
    assert_null(m);
    assert_non_null(strstr(err.message, "propeller_blades = 0"));
    gf_error_clear(&err);
    g.propeller_blades = 0;
    if (gf_tug_mesh(&g, 2.0, &m, &err) != GF_OK)
        fail_msg("half tug: %s", err.message);
    assert_int_equal(m->symmetry, GF_SYM_Y);
    int count[GF_PART_COUNT] = {0};
    for (int i = 0; i < m->npanel; i++) {
        count[m->part[i]]++;
        assert_true(m->centroid[3 * i + 1] > 0); /* nothing on the plane or to starboard */
    }
    for (int i = 0; i < m->nvertex; i++)
        assert_true(m->vertex[3 * i + 1] >= 0);
    for (int p = 0; p < GF_PART_COUNT; p++)
        if (p != GF_PART_OTHER && count[p] == 0)
            fail_msg("half tug: no panel tagged %s", gf_part_name(p));
    gf_mesh *whole = NULL;
    assert_int_equal(gf_mesh_expand_symmetry(m, 1e-9, &whole, &err), GF_OK);
    assert_int_equal(unmatched_edges(whole), 0);
    double v = mesh_volume(whole), a = 0;
    for (int i = 0; i < whole->npanel; i++)
        if (whole->part[i] != GF_PART_LID)
            a += whole->area[i];
    print_message("tug without blades, size 2: half %d panels (whole body %d), volume %.3f m^3, wetted area %.3f "
                  "m^2 (whole mesh with blades: %.3f, %.3f)\n",
                  m->npanel, whole->npanel, v, a, volume, wetted_area);
    gf_assert_rel(v, volume, 5e-3);
    assert_true(a < wetted_area && a > 0.98 * wetted_area);
    gf_mesh_free(&whole);
    gf_mesh_free(&m);
}

/* Sizes 2.0 and 1.0 in one process (two Gmsh sessions one after the other). */
static void test_tug_principal_dimensions(void **state)
{
    (void)state;
    gf_tug_geometry g;
    gf_error err = {0};
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    /* Li et al. 2022, Table 2 */
    assert_true(g.length_overall == 32.2 && g.breadth == 9.1 && g.depth == 4.5 && g.draft == 3.8);
    tug_figures f[2];
    const double size[2] = {2.0, 1.0};
    const double v_design = design_hull_volume(&g);
    for (int s = 0; s < 2; s++) {
        check_tug(&g, size[s], &f[s]);
        print_message("tug size %.2f: %d panels (%d quads; lid %d, hull %d, bilge keels %d), volume %.3f m^3 "
                      "(design sections %.3f), L %.4f B_wl %.4f T %.4f\n",
                      size[s], f[s].npanel, f[s].nquad, f[s].count[GF_PART_LID], f[s].count[GF_PART_HULL],
                      f[s].count[GF_PART_BILGE_KEEL], f[s].volume, v_design, f[s].bbox[3] - f[s].bbox[0],
                      f[s].wl_breadth, -f[s].bbox[2]);
        gf_assert_close(f[s].bbox[3] - f[s].bbox[0], 32.2, 0.01); /* length overall */
        gf_assert_close(f[s].wl_breadth, 9.1, 0.01);               /* breadth at the waterline */
        gf_assert_close(f[s].bbox[4] - f[s].bbox[1], 9.1, 0.01);   /* nothing wider below it */
        gf_assert_close(-f[s].bbox[2], 3.8, 0.01);                 /* design draft */
        gf_assert_close(f[s].bbox[5], 0.0, 1e-9);
        /* hull sections plus appendages (skeg, nozzle, rudder, ... a few percent) */
        assert_true(f[s].volume > 0.99 * v_design && f[s].volume < 1.05 * v_design);
        assert_true(f[s].nquad > 0.8 * f[s].npanel);
    }
    gf_assert_rel(f[1].volume, f[0].volume, 0.025);
    check_half_tug(&g, f[0].volume, f[0].wetted_area);
    /* Appendage panels are set by panels_across, not by size, at these coarse sizes; the
     * lid (global size only) grows about fourfold per halving: counted forward of the reach
     * of the blade-tip sizes (tug.tip_panel_ratio), which grow at GF_CAD_GRADING from the
     * propeller plane to 2 m within (2 - h) / GF_CAD_GRADING = 3.9 m. */
    assert_true(f[1].npanel > f[0].npanel);
    assert_true(f[1].lid_forward > 2.5 * f[0].lid_forward);
}

/* mean sqrt(panel area) of the panels of part p */
static double part_panel_size(const gf_mesh *m, int p)
{
    double h = 0;
    int n = 0;
    for (int i = 0; i < m->npanel; i++)
        if (m->part[i] == p)
            h += sqrt(m->area[i]), n++;
    return n ? h / n : 0;
}

/* tug.panels_across_size: below it, the appendages refine with mesh.size (here the bilge
 * keels alone on the half hull: 3 across at 2 m, 6 at 1 m, so their panels halve). */
static void test_tug_appendages_follow_size(void **state)
{
    (void)state;
    gf_tug_geometry g;
    gf_error err = {0};
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    g.half = 1;
    g.with_propeller = g.with_nozzle = g.with_rudder = g.with_skeg = 0;
    g.panels_across_size = 2.0;
    double h[2];
    for (int s = 0; s < 2; s++) {
        gf_mesh *m = NULL;
        if (gf_tug_mesh(&g, s ? 1.0 : 2.0, &m, &err) != GF_OK)
            fail_msg("tug: %s", err.message);
        h[s] = part_panel_size(m, GF_PART_BILGE_KEEL);
        gf_mesh_free(&m);
    }
    print_message("bilge keel panels (mean sqrt area), panels_across_size 2: %.4f m at size 2, %.4f m at 1\n", h[0],
                  h[1]);
    /* at 2 m: the fixed 3 across (0.4 m / 3); at 1 m: 6 across (with panels_across_size 0
     * the keels keep 3 across at 1 m: test_tug_principal_dimensions, 1530 panels at both) */
    assert_true(h[0] < g.bilge_keel_depth / 3 && h[0] > 0.5 * g.bilge_keel_depth / 3);
    gf_assert_rel(h[1], 0.5 * h[0], 0.15);
}

/* The blade tips and the nozzle bore around them (propeller, nozzle and skeg on the whole
 * hull at 2 m, so that the blades keep their own 0.15 m panels). */
typedef struct tip_figures {
    double blade_edge; /* longest panel edge on the blades within 0.05 m of the tip radius D/2 */
    double bore_edge;  /* longest edge of the nozzle panels whose centroid is within 0.1 m of a tip */
    int nbore;         /* those nozzle panels */
} tip_figures;

static double longest_edge(const gf_mesh *m, int i)
{
    const int nv = gf_mesh_panel_nvertex(m, i);
    double e = 0;
    for (int k = 0; k < nv; k++) {
        const double *a = m->vertex + 3 * m->panel[4 * i + k], *b = m->vertex + 3 * m->panel[4 * i + (k + 1) % nv];
        e = fmax(e, sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
    }
    return e;
}

static void tip_figures_of(const gf_tug_geometry *g, tip_figures *f)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    if (gf_tug_mesh(g, 2.0, &m, &err) != GF_OK)
        fail_msg("tug with blades: %s", err.message);
    assert_int_equal(unmatched_edges(m), 0);
    memset(f, 0, sizeof *f);
    const double za = -g->draft + g->shaft_height, R = 0.5 * g->propeller_diameter;
    /* the blade tips: propeller vertices out at D/2 (the tip section's corners) */
    int ntip = 0;
    double *tip = malloc(sizeof(double) * 3 * (size_t)m->nvertex);
    for (int i = 0; i < m->npanel; i++) {
        if (m->part[i] != GF_PART_PROPELLER)
            continue;
        int out = 0;
        for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++) {
            const double *v = m->vertex + 3 * m->panel[4 * i + k];
            const double r = hypot(v[1], v[2] - za);
            out |= r > R - 0.05;
            if (r > R - 0.01)
                memcpy(tip + 3 * ntip++, v, 3 * sizeof(double));
        }
        if (out)
            f->blade_edge = fmax(f->blade_edge, longest_edge(m, i));
    }
    assert_true(ntip >= 4 * g->propeller_blades);
    for (int i = 0; i < m->npanel; i++) {
        if (m->part[i] != GF_PART_NOZZLE)
            continue;
        const double *c = m->centroid + 3 * i;
        double d2 = 1e30;
        for (int t = 0; t < ntip; t++) {
            const double *v = tip + 3 * t;
            d2 = fmin(d2, (c[0] - v[0]) * (c[0] - v[0]) + (c[1] - v[1]) * (c[1] - v[1]) + (c[2] - v[2]) * (c[2] - v[2]));
        }
        if (d2 < 0.01) {
            f->nbore++;
            f->bore_edge = fmax(f->bore_edge, longest_edge(m, i));
        }
    }
    free(tip);
    gf_mesh_free(&m);
}

/* tug.tip_panel_ratio: the panels at the blade tips and on the nozzle bore facing them shrink
 * to about ratio * tip_clearance, graded from there (and the refined mesh is closed). */
static void test_tug_blade_tips(void **state)
{
    (void)state;
    gf_tug_geometry g;
    gf_error err = {0};
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    assert_int_equal(g.propeller_blades, 4);
    g.with_bilge_keels = g.with_rudder = 0;
    tip_figures f[2];
    const double ratio[2] = {0.0, 1.0};
    for (int s = 0; s < 2; s++) {
        g.tip_panel_ratio = ratio[s];
        tip_figures_of(&g, &f[s]);
        print_message("tip_panel_ratio %g: longest edge at the tips %.4f m, on the %d bore panels within 0.1 m of a "
                      "tip %.4f m\n",
                      ratio[s], f[s].blade_edge, f[s].nbore, f[s].bore_edge);
    }
    /* no refinement: the blade's size (chord 0.45 m at the tip / panels_across = 0.15 m) and the
     * nozzle's (0.37 m); refined: at most h = ratio * tip_clearance grown by GF_CAD_GRADING
     * over the 0.05 m (blade) or 0.1 m and the gap (bore) looked at, with Gmsh's 1.5 over its
     * target */
    const double h = ratio[1] * g.tip_clearance;
    assert_true(f[0].blade_edge > 0.1 && f[0].bore_edge > 0.25);
    assert_true(f[1].blade_edge < 1.5 * (h + GF_CAD_GRADING * 0.05));
    assert_true(f[1].bore_edge < 1.5 * (h + GF_CAD_GRADING * (0.1 + 2 * g.tip_clearance)));
    assert_true(f[1].nbore > 4 * f[0].nbore);
}

/* The Kort nozzle's nose: two torus faces 5.4 and 5.8 cm wide, the revolution seam across
 * them. With 0.35 m panels on the whole nozzle, Gmsh's even segment counts put a node in the
 * middle of the seam, and where the nose circles carry 24 and 22 segments the frontal
 * mesher joined it by slivers (aspect 27.6) that crossed their neighbours: `gyroflume mesh
 * --size 0.35 --set mesh.symmetry='"none"' --set tug.propeller_blades=0 --check` failed on
 * two such pairs (mesh/cad.c, seams across thin faces). The same nozzle panels here come from
 * tug.panels_across_size under a 2 m hull, with the nozzle alone on it, so that the mesh
 * takes a second: 0.35 m = size L / (panels_across panels_across_size). */
static void test_tug_nozzle_nose(void **state)
{
    (void)state;
    gf_tug_geometry g;
    gf_error err = {0};
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    g.half = 0;
    g.with_propeller = g.with_skeg = g.with_rudder = g.with_bilge_keels = 0;
    const double size = 2.0, h = 0.35;
    g.panels_across_size = size * g.nozzle_length / (g.panels_across * h);
    gf_mesh *m = NULL;
    if (gf_tug_mesh(&g, size, &m, &err) != GF_OK)
        fail_msg("tug with its nozzle: %s", err.message);
    gf_check_options opt;
    gf_check_options_default(&opt);
    gf_check_report r;
    assert_int_equal(gf_mesh_check(m, &opt, &r, &err), GF_OK);
    int nozzle = 0, sliver = 0;
    double longest = 0;
    for (int i = 0; i < m->npanel; i++)
        if (m->part[i] == GF_PART_NOZZLE)
            nozzle++, longest = fmax(longest, longest_edge(m, i));
    for (int k = 0; k < r.nissue; k++)
        sliver += r.issue[k].kind == GF_CHECK_ASPECT && m->part[r.issue[k].panel] == GF_PART_NOZZLE;
    print_message("nozzle at %.3f m panels: %d panels (longest edge %.3f m), %d crossing pairs, %d nozzle panels over "
                  "aspect %g, %d errors in all\n",
                  h, nozzle, longest, r.count[GF_CHECK_INTERSECTION], sliver, opt.aspect_max, r.nerror);
    /* the nozzle got the panels asked for (Gmsh: up to 1.5 times its target) */
    assert_true(longest < 1.5 * h && longest > 0.8 * h);
    assert_true(r.closed && r.oriented);
    assert_int_equal(r.count[GF_CHECK_INTERSECTION], 0);
    assert_int_equal(sliver, 0);
    assert_int_equal(r.nerror, 0);
    gf_check_report_free(&r);
    gf_mesh_free(&m);
}

static void test_tug_bad_geometry(void **state)
{
    (void)state;
    gf_tug_geometry g;
    gf_error err = {0};
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_OK);
    gf_mesh *m = NULL;
    assert_int_equal(gf_tug_mesh(&g, -1.0, &m, &err), GF_EINVAL);
    assert_null(m);
    gf_error_clear(&err);
    g.shaft_height = 0.5; /* the nozzle would reach below the keel */
    assert_int_equal(gf_tug_mesh(&g, 2.0, &m, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "shaft_height"));
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    gf_error_clear(&err);
    g.transom_immersion = 2.0; /* hull bottom over the nozzle too deep */
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "nozzle"));
    assert_int_equal(gf_tug_geometry_default(&g, &err), GF_OK);
    gf_error_clear(&err);
    g.propeller_blades = 1;
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "propeller_blades"));
    g.propeller_blades = 4;
    g.tip_panel_ratio = 0.05; /* 0 or at least 0.1 */
    gf_error_clear(&err);
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "tip_panel_ratio"));
    g.tip_panel_ratio = 0.0;
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_OK);
    g.with_skeg = 0; /* the hub runs out of the skeg */
    assert_int_equal(gf_tug_geometry_check(&g, &err), GF_EINVAL);
}

/* A box written by Gmsh as BREP, imported, moved to its waterplane, cut and meshed:
 * volume and lid area are exact for a polyhedron. */
static void test_cad_box(void **state)
{
    (void)state;
    const char *dir = gf_test_tmpdir();
    assert_non_null(dir);
    char path[512];
    snprintf(path, sizeof path, "%s/box.brep", dir);
    int ierr = 0;
    gmshInitialize(0, NULL, 0, &ierr);
    gmshOptionSetNumber("General.Terminal", 0, &ierr);
    gmshModelAdd("box", &ierr);
    gmshModelOccAddBox(-2.0, -1.0, -1.5, 4.0, 2.0, 2.5, -1, &ierr); /* z from -1.5 to 1.0 */
    gmshModelOccSynchronize(&ierr);
    gmshWrite(path, &ierr);
    assert_int_equal(ierr, 0);
    gmshFinalize(&ierr);

    for (int pass = 0; pass < 2; pass++) {
        gf_error err = {0};
        gf_mesh *m = NULL;
        const double cut_z = 0.5; /* waterplane at z = 0.5 in the file: 2 m draft */
        int rc = gf_cad_mesh(path, pass == 0 ? 0.5 : 0.3, cut_z, &m, &err);
        if (rc)
            fail_msg("gf_cad_mesh: %s", err.message);
        assert_int_equal(unmatched_edges(m), 0);
        gf_assert_rel(mesh_volume(m), 4.0 * 2.0 * 2.0, 1e-9);
        double lid = 0, wet = 0, zmin = 0;
        for (int i = 0; i < m->npanel; i++) {
            if (m->part[i] == GF_PART_LID) {
                lid += m->area[i];
                gf_assert_close(m->normal[3 * i + 2], 1.0, 1e-12);
            } else {
                assert_int_equal(m->part[i], GF_PART_HULL);
                wet += m->area[i];
            }
        }
        for (int i = 0; i < m->nvertex; i++)
            zmin = fmin(zmin, m->vertex[3 * i + 2]);
        gf_assert_rel(lid, 8.0, 1e-9);
        gf_assert_rel(wet, 8.0 + 2 * (4.0 * 2.0) + 2 * (2.0 * 2.0), 1e-9);
        gf_assert_close(zmin, -2.0, 1e-9);
        assert_true(m->npanel >= (pass == 0 ? 100 : 250));
        gf_mesh_free(&m);
    }
}

static void test_cad_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_cad_mesh("/nonexistent/hull.step", 1.0, 0.0, &m, &err), GF_EIO);
    assert_non_null(strstr(err.message, "/nonexistent/hull.step"));
    gf_error_clear(&err);
    assert_int_equal(gf_cad_mesh("hull.dxf", 1.0, 0.0, &m, &err), GF_EINVAL);
    gf_error_clear(&err);
    assert_int_equal(gf_cad_mesh("hull.step", 0.0, 0.0, &m, &err), GF_EINVAL);
    /* a file that is not BREP */
    const char *dir = gf_test_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/junk.brep", dir);
    FILE *f = fopen(path, "w");
    fputs("this is not a BREP file\n", f);
    fclose(f);
    gf_error_clear(&err);
    int rc = gf_cad_mesh(path, 1.0, 0.0, &m, &err);
    assert_int_equal(rc, GF_EPARSE);
    assert_non_null(strstr(err.message, "junk.brep"));
    assert_null(m);
}

/* Orientation repair: a unit cube with three faces flipped comes back outward. */
static void test_orient_outward(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = gf_mesh_alloc(8, 6, &err);
    for (int i = 0; i < 8; i++) {
        m->vertex[3 * i] = i & 1;
        m->vertex[3 * i + 1] = (i >> 1) & 1;
        m->vertex[3 * i + 2] = (i >> 2) & 1;
    }
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < 4; k++)
            m->panel[4 * i + k] = q[i][(i % 2) ? 3 - k : k]; /* faces 1, 3, 5 reversed */
    assert_int_equal(gf_cad_orient_outward(m, &err), GF_OK);
    gf_assert_close(mesh_volume(m), 1.0, 1e-14);
    assert_int_equal(unmatched_edges(m), 0);
    gf_assert_close(m->normal[2], -1.0, 1e-14); /* bottom face z = 0 looks down */
    /* remove a face: not closed, reported */
    m->npanel = 5;
    gf_error_clear(&err);
    assert_int_equal(gf_cad_orient_outward(m, &err), GF_ENUMERIC);
    assert_non_null(strstr(err.message, "not closed"));
    gf_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orient_outward),       cmocka_unit_test(test_cad_errors),
        cmocka_unit_test(test_cad_box),              cmocka_unit_test(test_tug_bad_geometry),
        cmocka_unit_test(test_tug_principal_dimensions),
        cmocka_unit_test(test_tug_appendages_follow_size),
        cmocka_unit_test(test_tug_blade_tips),
        cmocka_unit_test(test_tug_nozzle_nose),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
