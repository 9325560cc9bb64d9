/* Hydrostatics from the mesh: box barges against the textbook closed forms,
 * regular-polygon prisms against the exact polygon formulas, symmetric halves
 * against the whole body. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "mesh/hydrostatics.h"
#include "mesh/mesh_ops.h"

static const double RHO = 1025.0, G = 9.81;

/* Box x in [x0 - L/2, x0 + L/2], y in [ylo, yhi], z in [-T, 0]; faces listed in `faces`
 * (bits: 1 bottom, 2 y-low side, 4 x-high, 8 y-high, 16 x-low). */
static gf_mesh *box_mesh(double L, double ylo, double yhi, double T, double x0, int faces)
{
    gf_error err = {0};
    gf_mesh *m = gf_mesh_alloc(8, 5, &err);
    assert_non_null(m);
    const double xs[2] = {x0 - L / 2, x0 + L / 2}, ys[2] = {ylo, yhi};
    const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int v = 0; v < 8; v++) {
        m->vertex[3 * v + 0] = xs[corner[v][0]];
        m->vertex[3 * v + 1] = ys[corner[v][1]];
        m->vertex[3 * v + 2] = corner[v][2] ? 0.0 : -T;
    }
    const int quads[5][4] = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    int np = 0;
    for (int f = 0; f < 5; f++)
        if (faces & (1 << f)) {
            memcpy(m->panel + 4 * np, quads[f], sizeof quads[f]);
            np++;
        }
    m->npanel = np;
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    return m;
}

/* The textbook box barge (e.g. Rawson & Tupper, Basic Ship Theory, ch. 4):
 * V = L B T, KB = T/2, BM_T = B^2 / (12 T), BM_L = L^2 / (12 T); restoring about the CoG
 * C33 = rho g L B, C44 = rho g V GM_T, C55 = rho g V GM_L, everything else zero. */
static void test_box_barge_textbook(void **state)
{
    (void)state;
    const double L = 30.0, B = 9.0, T = 3.5, KG = 4.1;
    gf_mesh *m = box_mesh(L, -B / 2, B / 2, T, 0.0, 31);
    gf_error err = {0};
    gf_hydrostatics hs;
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
    const double V = L * B * T;
    gf_assert_rel(hs.volume, V, 1e-14);
    for (int k = 0; k < 3; k++)
        gf_assert_rel(hs.volume_xyz[k], V, 1e-14);
    gf_assert_close(hs.cob[0], 0.0, 1e-13);
    gf_assert_close(hs.cob[1], 0.0, 1e-13);
    gf_assert_rel(hs.cob[2], -T / 2, 1e-14);
    gf_assert_rel(hs.waterplane_area, L * B, 1e-14);
    gf_assert_rel(hs.bm_t, B * B / (12 * T), 1e-13);
    gf_assert_rel(hs.bm_l, L * L / (12 * T), 1e-13);
    gf_assert_rel(hs.wetted_area, L * B + 2 * (L + B) * T, 1e-14);
    gf_assert_close(hs.draft, T, 1e-15);
    gf_assert_close(hs.waterline_box[1][0] - hs.waterline_box[0][0], L, 1e-14);
    gf_assert_close(hs.waterline_box[1][1] - hs.waterline_box[0][1], B, 1e-14);

    const double cog[3] = {0.0, 0.0, KG - T};
    gf_stability st;
    assert_int_equal(gf_hydrostatics_stability(&hs, RHO, G, 0.0, cog, cog, &st, &err), GF_OK);
    const double gmt = T / 2 + B * B / (12 * T) - KG, gml = T / 2 + L * L / (12 * T) - KG;
    gf_assert_rel(st.gm_t, gmt, 1e-13);
    gf_assert_rel(st.gm_l, gml, 1e-13);
    gf_assert_rel(st.mass, RHO * V, 1e-14);
    double C[36] = {0};
    C[2 * 6 + 2] = RHO * G * L * B;
    C[3 * 6 + 3] = RHO * G * V * gmt;
    C[4 * 6 + 4] = RHO * G * V * gml;
    for (int i = 0; i < 36; i++)
        gf_assert_close(st.restoring[i], C[i], 1e-12 * C[4 * 6 + 4]);
    gf_mesh_free(&m);
}

/* An off-centre box with a mass that is not the displaced one, about the origin:
 * every WAMIT term from closed-form waterplane integrals of the rectangle. */
static void test_box_offset_wamit_terms(void **state)
{
    (void)state;
    const double L = 12.0, ylo = -1.0, yhi = 5.0, T = 2.0, x0 = 3.0;
    const double B = yhi - ylo, y0 = 0.5 * (ylo + yhi);
    gf_mesh *m = box_mesh(L, ylo, yhi, T, x0, 31);
    gf_error err = {0};
    gf_hydrostatics hs;
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
    const double V = L * B * T, A = L * B;
    gf_assert_rel(hs.cob[0], x0, 1e-14);
    gf_assert_rel(hs.cob[1], y0, 1e-14);
    gf_assert_rel(hs.waterplane_centroid[0], x0, 1e-14);
    gf_assert_rel(hs.waterplane_centroid[1], y0, 1e-14);
    const double cog[3] = {1.0, -0.5, 0.7}, ref[3] = {0, 0, 0}, mass = 0.8 * RHO * V;
    gf_stability st;
    assert_int_equal(gf_hydrostatics_stability(&hs, RHO, G, mass, cog, ref, &st, &err), GF_OK);
    const double rg = RHO * G;
    const double Ixx = L * B * B * B / 12 + A * y0 * y0, Iyy = B * L * L * L / 12 + A * x0 * x0, Ixy = A * x0 * y0;
    double C[36] = {0};
    C[2 * 6 + 2] = rg * A;
    C[2 * 6 + 3] = C[3 * 6 + 2] = rg * A * y0;
    C[2 * 6 + 4] = C[4 * 6 + 2] = -rg * A * x0;
    C[3 * 6 + 3] = rg * (Ixx - V * T / 2) - mass * G * cog[2];
    C[3 * 6 + 4] = C[4 * 6 + 3] = -rg * Ixy;
    C[4 * 6 + 4] = rg * (Iyy - V * T / 2) - mass * G * cog[2];
    C[3 * 6 + 5] = -rg * V * x0 + mass * G * cog[0];
    C[4 * 6 + 5] = -rg * V * y0 + mass * G * cog[1];
    for (int i = 0; i < 36; i++)
        gf_assert_close(st.restoring[i], C[i], 1e-12 * fabs(C[4 * 6 + 4]));
    gf_mesh_free(&m);
}

/* Half and quarter boxes marked symmetric give the whole box. */
static void test_symmetric_halves(void **state)
{
    (void)state;
    const double L = 20.0, B = 6.0, T = 2.5;
    gf_error err = {0};
    gf_hydrostatics whole, half, quarter;
    gf_mesh *m = box_mesh(L, -B / 2, B / 2, T, 0.0, 31);
    assert_int_equal(gf_hydrostatics_compute(m, &whole, &err), GF_OK);
    gf_mesh_free(&m);
    /* y >= 0 half: no face on y = 0 (bit 2). */
    m = box_mesh(L, 0.0, B / 2, T, 0.0, 1 | 4 | 8 | 16);
    m->symmetry = GF_SYM_Y;
    assert_int_equal(gf_hydrostatics_compute(m, &half, &err), GF_OK);
    gf_mesh_free(&m);
    /* quarter x >= 0, y >= 0: box of length L/2 centred at L/4, no faces on x = 0 or y = 0. */
    m = box_mesh(L / 2, 0.0, B / 2, T, L / 4, 1 | 4 | 8);
    m->symmetry = GF_SYM_XY;
    assert_int_equal(gf_hydrostatics_compute(m, &quarter, &err), GF_OK);
    gf_mesh_free(&m);
    const gf_hydrostatics *h[2] = {&half, &quarter};
    for (int k = 0; k < 2; k++) {
        gf_assert_rel(h[k]->volume, whole.volume, 1e-14);
        gf_assert_close(h[k]->cob[1], 0.0, 1e-12);
        gf_assert_close(h[k]->cob[0], 0.0, 1e-12);
        gf_assert_rel(h[k]->cob[2], whole.cob[2], 1e-14);
        gf_assert_rel(h[k]->waterplane_area, whole.waterplane_area, 1e-14);
        gf_assert_rel(h[k]->bm_t, whole.bm_t, 1e-13);
        gf_assert_rel(h[k]->bm_l, whole.bm_l, 1e-13);
        gf_assert_rel(h[k]->wetted_area, whole.wetted_area, 1e-14);
        gf_assert_close(h[k]->waterline_box[0][1], -B / 2, 1e-15); /* the mirrored half counts */
        gf_assert_close(h[k]->waterline_box[0][0], -L / 2, 1e-14);
    }
}

/* A regular N-gon prism (a polygonal vertical cylinder), side quads + bottom fan, against
 * the exact polygon values: with theta = 2 pi / N and circumradius R,
 *   Awp = N R^2 sin(theta) / 2,   I_T = I_L = N R^4 sin(theta) (2 + cos(theta)) / 24
 * (polar moment of each centre triangle A (|a|^2 + |b|^2 + a.b) / 6, halved by symmetry). */
static void test_polygon_prism(void **state)
{
    (void)state;
    const int N = 24;
    const double R = 2.0, T = 3.0;
    gf_error err = {0};
    gf_mesh *m = gf_mesh_alloc(2 * N + 1, 2 * N, &err);
    assert_non_null(m);
    for (int k = 0; k < N; k++) {
        const double a = 2 * M_PI * k / N + 0.3;
        for (int lev = 0; lev < 2; lev++) {
            double *v = m->vertex + 3 * (2 * k + lev);
            v[0] = R * cos(a) + 1.5;
            v[1] = R * sin(a);
            v[2] = lev ? 0.0 : -T;
        }
    }
    m->vertex[3 * 2 * N + 0] = 1.5;
    m->vertex[3 * 2 * N + 2] = -T;
    for (int k = 0; k < N; k++) {
        const int k1 = (k + 1) % N;
        int *p = m->panel + 4 * k; /* side: bottom k, bottom k+1, top k+1, top k */
        p[0] = 2 * k, p[1] = 2 * k1, p[2] = 2 * k1 + 1, p[3] = 2 * k + 1;
        p = m->panel + 4 * (N + k); /* bottom seen from below: centre, k+1, k */
        p[0] = 2 * N, p[1] = 2 * k1, p[2] = 2 * k, p[3] = -1;
    }
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    gf_hydrostatics hs;
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_OK);
    const double th = 2 * M_PI / N;
    const double A = 0.5 * N * R * R * sin(th), I = N * pow(R, 4) * sin(th) * (2 + cos(th)) / 24;
    gf_assert_rel(hs.waterplane_area, A, 1e-13);
    gf_assert_rel(hs.volume, A * T, 1e-13);
    gf_assert_rel(hs.volume_xyz[0], A * T, 1e-13);
    gf_assert_rel(hs.volume_xyz[1], A * T, 1e-13);
    gf_assert_rel(hs.cob[2], -T / 2, 1e-13);
    gf_assert_rel(hs.cob[0], 1.5, 1e-13);
    gf_assert_rel(hs.waterplane_centroid[0], 1.5, 1e-13);
    gf_assert_rel(hs.bm_t, I / (A * T), 1e-12);
    gf_assert_rel(hs.bm_l, I / (A * T), 1e-12);
    gf_mesh_free(&m);
}

static void test_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = box_mesh(1, -1, 1, 1, 0, 31);
    for (int i = 0; i < m->npanel; i++)
        m->part[i] = GF_PART_LID;
    gf_hydrostatics hs;
    assert_int_equal(gf_hydrostatics_compute(m, &hs, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "no wetted panels"));
    gf_mesh_free(&m);
    gf_stability st;
    const double bad[3] = {0, NAN, 0}, ok[3] = {0, 0, 0};
    gf_error e2 = {0};
    assert_int_equal(gf_hydrostatics_stability(&hs, RHO, G, 0, bad, ok, &st, &e2), GF_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box_barge_textbook), cmocka_unit_test(test_box_offset_wamit_terms),
        cmocka_unit_test(test_symmetric_halves),   cmocka_unit_test(test_polygon_prism),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests_name("mesh_hydrostatics", tests, NULL, NULL);
}
