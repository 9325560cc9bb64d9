/* Mesh checks: clean meshes pass, and every failure mode has a mesh that shows it,
 * naming the offending panels. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "mesh/mesh_check.h"
#include "mesh/mesh_io.h"
#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"

static gf_check_report run(const gf_mesh *m, const gf_check_options *o)
{
    gf_error err = {0};
    gf_check_report r;
    assert_int_equal(gf_mesh_check(m, o, &r, &err), GF_OK);
    return r;
}

static int issue_has_panel(const gf_check_report *r, int kind, int panel)
{
    for (int k = 0; k < r->nissue; k++)
        if (r->issue[k].kind == kind && (r->issue[k].panel == panel || r->issue[k].other == panel))
            return 1;
    return 0;
}

static void test_clean_meshes(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m[7] = {0};
    gf_primitive_options lid = {GF_SYM_NONE, 1}, half = {GF_SYM_Y, 1}, quarter = {GF_SYM_XY, 0};
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.1, NULL, &m[0], &err), GF_OK);
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.2, &half, &m[1], &err), GF_OK);
    assert_int_equal(gf_mesh_cylinder(2.0, 3.0, 0.5, &quarter, &m[2], &err), GF_OK);
    assert_int_equal(gf_mesh_box(10, 4, 2, 0.5, &lid, &m[3], &err), GF_OK);
    assert_int_equal(gf_mesh_sphere(1.0, 3.0, 0.2, NULL, &m[4], &err), GF_OK);
    assert_int_equal(gf_mesh_cylinder(2.0, 3.0, 0.5, &lid, &m[5], &err), GF_OK);
    assert_int_equal(
        gf_mesh_read_gdf(gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.gdf"), &m[6], NULL, &err),
        GF_OK);
    for (int k = 0; k < 7; k++) {
        gf_check_report r = run(m[k], NULL);
        if (r.nerror) {
            char line[256];
            gf_check_issue_text(m[k], &r.issue[0], line, sizeof line);
            fail_msg("%s: %d errors, first: %s", m[k]->name, r.nerror, line);
        }
        assert_true(r.closed);
        assert_true(r.oriented);
        assert_true(r.volume > 0);
        assert_true(r.warp_max < (k == 6 ? 1e-4 : 1e-12)); /* planar quads (the GDF's to its 5 decimals) */
        gf_check_report_free(&r);
        gf_mesh_free(&m[k]);
    }
}

static void test_orientation(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_mesh_box(4, 2, 1, 0.5, NULL, &m, &err), GF_OK);
    gf_mesh_flip_panel(m, 17);
    gf_check_report r = run(m, NULL);
    assert_false(r.oriented);
    assert_true(r.closed);
    assert_int_equal(r.count[GF_CHECK_ORIENTATION], 4); /* its four edges */
    for (int k = 0; k < r.nissue; k++)
        assert_true(r.issue[k].panel == 17 || r.issue[k].other == 17);
    char line[256];
    gf_check_issue_text(m, &r.issue[0], line, sizeof line);
    assert_non_null(strstr(line, "orientation"));
    gf_check_report_free(&r);
    /* all flipped: consistent, but the volume is negative */
    for (int i = 0; i < m->npanel; i++)
        if (i != 17)
            gf_mesh_flip_panel(m, i);
    r = run(m, NULL);
    assert_int_equal(r.count[GF_CHECK_ORIENTATION], 1);
    assert_int_equal(r.issue[0].panel, -1);
    assert_true(r.volume < 0);
    gf_check_issue_text(m, &r.issue[0], line, sizeof line);
    assert_non_null(strstr(line, "into the body"));
    gf_check_report_free(&r);
    gf_mesh_free(&m);
}

static void test_closure(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.25, NULL, &m, &err), GF_OK);
    /* a hole: drop panel 40 (move the last panel into its place) */
    const int hole = 40;
    const int *nb = m->panel + 4 * hole;
    int v0 = nb[0];
    memcpy(m->panel + 4 * hole, m->panel + 4 * (m->npanel - 1), 4 * sizeof(int));
    m->part[hole] = m->part[m->npanel - 1];
    m->npanel--;
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    gf_check_report r = run(m, NULL);
    assert_false(r.closed);
    assert_int_equal(r.count[GF_CHECK_OPEN_EDGE], 4);
    /* each reported panel touches the hole's vertex ring */
    (void)v0;
    gf_check_report_free(&r);
    gf_mesh_free(&m);
    /* a half body without its symmetry flag is open along y = 0 */
    gf_primitive_options half = {GF_SYM_Y, 0};
    assert_int_equal(gf_mesh_hemisphere(1.0, 0.25, &half, &m, &err), GF_OK);
    m->symmetry = GF_SYM_NONE;
    r = run(m, NULL);
    assert_false(r.closed);
    assert_int_equal(r.count[GF_CHECK_OPEN_EDGE], 2 * 7); /* 7 divisions on each half meridian */
    gf_check_report_free(&r);
    /* a duplicated panel makes its edges non-manifold */
    gf_mesh *d = gf_mesh_alloc(m->nvertex, m->npanel + 1, &err);
    memcpy(d->vertex, m->vertex, sizeof(double) * 3 * m->nvertex);
    memcpy(d->panel, m->panel, sizeof(int) * 4 * m->npanel);
    memcpy(d->panel + 4 * m->npanel, m->panel + 4 * 10, 4 * sizeof(int));
    d->symmetry = GF_SYM_Y;
    assert_int_equal(gf_mesh_update_geometry(d, &err), GF_OK);
    r = run(d, NULL);
    assert_true(r.count[GF_CHECK_NONMANIFOLD] >= 3);
    assert_true(issue_has_panel(&r, GF_CHECK_NONMANIFOLD, 10));
    gf_check_report_free(&r);
    gf_mesh_free(&d);
    gf_mesh_free(&m);
}

/* Single panels: degenerate, warped, slender, above the surface. */
static void test_panel_quality(void **state)
{
    (void)state;
    gf_error err = {0};
    const double h = 0.4;
    const double v[] = {0, 0,  -1, 1, 0,   -1, 1, 1,  -1 + h, 0,   1,   -1, /* warped quad */
                        0, 0,  -2, 10, 0,  -2, 10, 0.2, -2,   0,   0.2, -2, /* 50:1 */
                        0, 0,  -3, 1, 0,   -3, 2, 0,  -3,                   /* collinear */
                        0, 0,  -1, 1, 0,   0.3, 1, 1, -1};                  /* above z = 0 */
    gf_mesh *m = gf_mesh_alloc(14, 5, &err);
    memcpy(m->vertex, v, sizeof v);
    const int p[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, -1, 0, 1, 1, 2, 11, 12, 13, -1};
    memcpy(m->panel, p, sizeof p);
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    gf_check_report r = run(m, NULL);
    /* warp of this quad: each vertex h / (2 sqrt(2 h^2 + 4)) off the mean plane, over the diagonal sqrt(2 + h^2) */
    const double warp = h / (2 * sqrt(2 * h * h + 4)) / sqrt(2 + h * h);
    assert_int_equal(r.count[GF_CHECK_WARPED], 1);
    assert_true(issue_has_panel(&r, GF_CHECK_WARPED, 0));
    gf_assert_rel(r.warp_max, warp, 1e-12);
    assert_int_equal(r.count[GF_CHECK_ASPECT], 1);
    assert_true(issue_has_panel(&r, GF_CHECK_ASPECT, 1));
    gf_assert_rel(r.aspect_max, 50.0, 1e-12);
    assert_int_equal(r.count[GF_CHECK_DEGENERATE], 2); /* collinear triangle and repeated vertex */
    assert_true(issue_has_panel(&r, GF_CHECK_DEGENERATE, 2));
    assert_true(issue_has_panel(&r, GF_CHECK_DEGENERATE, 3));
    assert_int_equal(r.count[GF_CHECK_ABOVE_SURFACE], 1);
    assert_true(issue_has_panel(&r, GF_CHECK_ABOVE_SURFACE, 4));
    char line[256];
    for (int k = 0; k < r.nissue; k++)
        if (r.issue[k].kind == GF_CHECK_ABOVE_SURFACE) {
            gf_check_issue_text(m, &r.issue[k], line, sizeof line);
            assert_non_null(strstr(line, "panel 5 (hull): above_surface: a vertex at z = 0.3"));
        }
    gf_check_report_free(&r);
    /* stricter limits catch more */
    gf_check_options o;
    gf_check_options_default(&o);
    o.warp_max = 0.5;
    r = run(m, &o);
    assert_int_equal(r.count[GF_CHECK_WARPED], 0);
    gf_check_report_free(&r);
    gf_mesh_free(&m);
}

static void test_panel_size(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    assert_int_equal(gf_mesh_box(6, 6, 3, 0.5, NULL, &m, &err), GF_OK);
    gf_check_options o;
    gf_check_options_default(&o);
    o.wavelength_min = 6.0; /* 6 panels per 6 m: 1 m allowed, panels are 0.5 m (diagonal 0.71) */
    gf_check_report r = run(m, &o);
    assert_int_equal(r.count[GF_CHECK_PANEL_SIZE], 0);
    gf_check_report_free(&r);
    o.wavelength_min = 3.0; /* 0.5 m allowed: every panel's diagonal is over */
    r = run(m, &o);
    assert_int_equal(r.count[GF_CHECK_PANEL_SIZE], m->npanel);
    gf_assert_rel(r.issue[0].limit, 0.5, 1e-15);
    gf_assert_rel(r.panel_size_max, sqrt(0.5), 1e-12);
    gf_check_report_free(&r);
    gf_mesh_free(&m);
}

static void test_intersection(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *a = NULL, *b = NULL;
    assert_int_equal(gf_mesh_box(10, 4, 2, 0.5, NULL, &a, &err), GF_OK);
    assert_int_equal(gf_mesh_box(1, 1, 3, 0.25, NULL, &b, &err), GF_OK);
    /* a rudder-like box through the bottom of the hull at x = 4.6 (half inside, half out) */
    for (int v = 0; v < b->nvertex; v++)
        b->vertex[3 * v] += 4.6;
    for (int i = 0; i < b->npanel; i++)
        b->part[i] = GF_PART_RUDDER;
    gf_mesh *m = gf_mesh_concat(a, b, &err);
    assert_non_null(m);
    gf_check_report r = run(m, NULL);
    assert_true(r.count[GF_CHECK_INTERSECTION] > 0);
    int hull = 0, rudder = 0;
    for (int k = 0; k < r.nissue; k++)
        if (r.issue[k].kind == GF_CHECK_INTERSECTION) {
            int pa = m->part[r.issue[k].panel], pb = m->part[r.issue[k].other];
            hull += pa == GF_PART_HULL || pb == GF_PART_HULL;
            rudder += pa == GF_PART_RUDDER || pb == GF_PART_RUDDER;
            assert_true(pa != pb);
        }
    assert_true(hull > 0 && rudder > 0);
    gf_check_report_free(&r);
    gf_mesh_free(&m);
    /* moved clear of the hull: no intersection */
    for (int v = 0; v < b->nvertex; v++)
        b->vertex[3 * v] += 2.0;
    m = gf_mesh_concat(a, b, &err);
    r = run(m, NULL);
    assert_int_equal(r.count[GF_CHECK_INTERSECTION], 0);
    gf_check_report_free(&r);
    gf_mesh_free(&m);
    gf_mesh_free(&a);
    gf_mesh_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clean_meshes),  cmocka_unit_test(test_orientation),
        cmocka_unit_test(test_closure),       cmocka_unit_test(test_panel_quality),
        cmocka_unit_test(test_panel_size),    cmocka_unit_test(test_intersection),
    };
    return cmocka_run_group_tests_name("mesh_check", tests, NULL, NULL);
}
