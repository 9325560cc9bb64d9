/* The BEM's fast paths against the general ones they replace.
 *
 * gf_panel_influence_wave_row (one field point, a whole row of panels) must give exactly the
 * numbers of gf_panel_influence_wave called per panel: the same one-point-rule decision and
 * the same single Green-function call, or the general path itself. Checked bit for bit on a
 * box with its lid (lid rows see the free-surface log singularity at distance 0, waterline
 * panels need Duffy or split rules, bottom panels take the one-point rule), in finite and
 * deep water, at a long and a short wave and at the two limits.
 *
 * gf_panel_rankine_eval_rule at the BEM's 1e-7 (solver/bem/bem_kernel.c) against the exact
 * Hess & Smith / Newman formulas (gf_panel_rankine_exact) at points 6 - 1000 radii from a
 * square, a skewed quad and a triangle: S within 1e-6 relative, grad S and D within 3e-6 of
 * |grad S| (the wave part's quadrature is at 1e-3; measured 1.7e-7 and 6.8e-7), and the rule at
 * 1e-10 close to gf_panel_rankine_eval.
 *
 * The row table (pg.row_table = 1, an approximation): S and D of every panel of a row within
 * 1e-4 of the row's largest |S| / area and |D| / area times the panel's area, against the
 * direct row, on the box with its lid in 16 m of water and in deep water at 6, 3 and 1.9 s waves;
 * in deep water also the table of the row plan that all rows share (one per frequency in
 * (R, -(z + zeta))), within the same 1e-4 (measured 2.4-3.1e-5 in S, 4.3-6.4e-5 in D; a table
 * twice as coarse in both mapped steps gives 3.7e-4 / 7.9e-4 and fails).
 *
 * The whole BEM with the library kernel (row pass and table) on a y-symmetric box stored as a
 * half and as a whole mesh: A, B and X agree to 1e-9 (the target is 1e-6; the row pass sees
 * every image's panels at once, so both meshes take the same decisions and tables). The same
 * for a half with warped quads and triangles (the box bent smoothly, every third quad split)
 * against its whole by gf_mesh_expand_symmetry: the images' vertex order (gf_mesh_mirror_order)
 * must mirror a warped quad's fan centroid and a triangle's map (an order that does not gives
 * differences of 1e-3 on the tug). */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"
#include "solver/bem/bem.h"
#include "solver/green/green.h"
#include "solver/panel/panel_integrals.h"

/* want_both: assert that both one-point and multi-point pairs occurred */
static void row_equals_per_panel(double depth, double K, int want_both)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 1};
    assert_int_equal(gf_mesh_box(6, 3, 1.5, 0.6, &po, &m, &err), GF_OK);
    int n = m->npanel;
    gf_panel *P = malloc(sizeof *P * (size_t)n);
    for (int j = 0; j < n; j++)
        assert_int_equal(gf_panel_from_mesh(&P[j], m, j, &err), GF_OK);
    gf_green *g = gf_green_alloc(depth, K, &err);
    assert_non_null(g);
    gf_panel_green pg;
    assert_int_equal(gf_panel_green_init(&pg, g, depth, K, &err), GF_OK);
    pg.tol = 1e-3; /* the BEM's tolerance (solver/bem/bem_kernel.c) */
    double complex *S = malloc(sizeof *S * (size_t)n), *D = malloc(sizeof *D * (size_t)n);
    gf_panel_brief *B = malloc(sizeof *B * (size_t)n);
    for (int j = 0; j < n; j++)
        gf_panel_brief_init(&P[j], &B[j]);
    long one = 0, more = 0;
    for (int i = 0; i < n; i += 3) {
        long np = -1;
        assert_int_equal(gf_panel_influence_wave_row(&pg, P, (i / 3) % 2 ? B : NULL, n, NULL, P[i].centroid, S, D, &np, &err),
                         GF_OK);
        long total = 0;
        for (int j = 0; j < n; j++) {
            gf_panel_influence_result r;
            assert_int_equal(gf_panel_influence_wave(&pg, &P[j], P[i].centroid, GF_PANEL_NEED_S | GF_PANEL_NEED_D, &r, &err),
                             GF_OK);
            /* bit for bit: the same decision and the same arithmetic */
            assert_true(creal(S[j]) == creal(r.S) && cimag(S[j]) == cimag(r.S));
            assert_true(creal(D[j]) == creal(r.D) && cimag(D[j]) == cimag(r.D));
            total += r.npoint;
            if (r.npoint == 1)
                one++;
            else if (r.npoint > 1)
                more++;
        }
        assert_int_equal(np, total);
    }
    if (want_both) {
        assert_true(one > 0);
        assert_true(more > 0);
    }
    free(S);
    free(D);
    free(B);
    free(P);
    gf_green_free(&g);
    gf_mesh_free(&m);
}

static void test_row_finite_long(void **state)
{
    (void)state;
    double w = 2 * M_PI / 6.0;
    row_equals_per_panel(16.0, w * w / 9.81, 1);
}

static void test_row_finite_short(void **state)
{
    (void)state;
    double w = 2 * M_PI / 2.0; /* 0.6 m panels against a 6 m wave: no one-point pairs */
    row_equals_per_panel(16.0, w * w / 9.81, 0);
}

static void test_row_deep(void **state)
{
    (void)state;
    double w = 2 * M_PI / 8.0;
    row_equals_per_panel(INFINITY, w * w / 9.81, 1);
}

static void test_row_limits(void **state)
{
    (void)state;
    row_equals_per_panel(INFINITY, 0.0, 0);
    row_equals_per_panel(INFINITY, INFINITY, 0);
    row_equals_per_panel(16.0, INFINITY, 0);
    row_equals_per_panel(16.0, 0.0, 0);
}

static void test_rankine_rule(void **state)
{
    (void)state;
    gf_error err = {0};
    const double V[3][4][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                               {{0, 0, 0}, {2, 0, 0}, {1.2, 0.4, 0.1}, {0.3, 0.5, 0}},
                               {{0, 0, 0}, {1, 0, 0}, {0.2, 0.9, 0}, {0, 0, 0}}};
    const int nv[3] = {4, 4, 3};
    gf_panel_rankine_rule rule, fine;
    gf_panel_rankine_rule_init(&rule, 1e-7);
    gf_panel_rankine_rule_init(&fine, 1e-10);
    double worst_s = 0, worst_g = 0, worst_fine = 0;
    unsigned long long seed = 12345;
    for (int k = 0; k < 3; k++) {
        gf_panel p;
        assert_int_equal(gf_panel_init(&p, V[k], nv[k], NULL, &err), GF_OK);
        for (int t = 0; t < 20000; t++) {
            double u[4];
            for (int a = 0; a < 4; a++) {
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                u[a] = (double)(seed >> 11) / 9007199254740992.0;
            }
            double dir[3] = {2 * u[0] - 1, 2 * u[1] - 1, 2 * u[2] - 1};
            double nn = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
            if (nn < 1e-3)
                continue;
            double ratio = 5.0 + pow(10.0, 3.0 * u[3]), x[3];
            for (int a = 0; a < 3; a++)
                x[a] = p.centroid[a] + dir[a] / nn * ratio * p.radius;
            gf_panel_rankine e, r, f;
            gf_panel_rankine_exact(&p, x, GF_PANEL_NEED_ALL, 0, &e);
            gf_panel_rankine_eval_rule(&p, x, GF_PANEL_NEED_ALL, 0, &rule, &r);
            gf_panel_rankine_eval_rule(&p, x, GF_PANEL_NEED_ALL, 0, &fine, &f);
            double gs = sqrt(e.dS[0] * e.dS[0] + e.dS[1] * e.dS[1] + e.dS[2] * e.dS[2]);
            double dg = 0, dgf = 0;
            for (int a = 0; a < 3; a++) {
                dg += (r.dS[a] - e.dS[a]) * (r.dS[a] - e.dS[a]);
                dgf += (f.dS[a] - e.dS[a]) * (f.dS[a] - e.dS[a]);
            }
            worst_s = fmax(worst_s, fabs(r.S - e.S) / fabs(e.S));
            worst_g = fmax(worst_g, fmax(sqrt(dg), fabs(r.D - e.D)) / gs);
            worst_fine = fmax(worst_fine, fmax(fabs(f.S - e.S) / fabs(e.S), sqrt(dgf) / gs));
        }
    }
    assert_true(worst_s < 1e-6);
    assert_true(worst_g < 3e-6);
    assert_true(worst_s > 1e-12); /* the far-field rules were used at all */
    assert_true(worst_fine < 1e-8);
}

static void table_close_to_direct(double depth, double period)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 1};
    assert_int_equal(gf_mesh_box(20, 6, 2.5, 0.5, &po, &m, &err), GF_OK);
    int n = m->npanel;
    gf_panel *P = malloc(sizeof *P * (size_t)n);
    gf_panel_brief *B = malloc(sizeof *B * (size_t)n);
    for (int j = 0; j < n; j++) {
        assert_int_equal(gf_panel_from_mesh(&P[j], m, j, &err), GF_OK);
        gf_panel_brief_init(&P[j], &B[j]);
    }
    double w = 2 * M_PI / period, K = w * w / 9.81;
    gf_green *g = gf_green_alloc(depth, K, &err);
    assert_non_null(g);
    gf_panel_green pg;
    assert_int_equal(gf_panel_green_init(&pg, g, depth, K, &err), GF_OK);
    pg.tol = 1e-3;
    double complex *S = malloc(sizeof *S * (size_t)n), *D = malloc(sizeof *D * (size_t)n);
    double complex *S2 = malloc(sizeof *S2 * (size_t)n), *D2 = malloc(sizeof *D2 * (size_t)n);
    double complex *S3 = malloc(sizeof *S3 * (size_t)n), *D3 = malloc(sizeof *D3 * (size_t)n);
    double worst_s = 0, worst_d = 0, worst_sp = 0, worst_dp = 0;
    long direct_calls = 0, table_calls = 0, plan_calls = 0;
    const int deep = !isfinite(depth);
    /* the rows' shared mapped depths: the same numbers with and without them */
    gf_panel_row_plan *plan = NULL;
    pg.row_table = 1;
    assert_int_equal(gf_panel_row_plan_alloc(&pg, P, B, n, &plan, &err), GF_OK);
    assert_non_null(plan);
    for (int i = 0; i < n; i += 7) {
        long c1 = 0, c2 = 0, c3 = 0;
        pg.row_table = 0;
        assert_int_equal(gf_panel_influence_wave_row(&pg, P, B, n, NULL, P[i].centroid, S, D, &c1, &err), GF_OK);
        pg.row_table = 1;
        assert_int_equal(gf_panel_influence_wave_row(&pg, P, B, n, NULL, P[i].centroid, S2, D2, &c2, &err), GF_OK);
        assert_int_equal(gf_panel_influence_wave_row(&pg, P, B, n, plan, P[i].centroid, S3, D3, &c3, &err), GF_OK);
        if (!deep) {
            /* finite depth: the plan holds the rows' mapped depths, the same numbers sooner */
            assert_memory_equal(S2, S3, sizeof *S2 * (size_t)n);
            assert_memory_equal(D2, D3, sizeof *D2 * (size_t)n);
            assert_int_equal(c2, c3);
        }
        direct_calls += c1;
        table_calls += c2;
        plan_calls += c3;
        double ms = 0, md = 0;
        for (int j = 0; j < n; j++) {
            ms = fmax(ms, cabs(S[j]) / P[j].area);
            md = fmax(md, cabs(D[j]) / P[j].area);
        }
        for (int j = 0; j < n; j++) {
            worst_s = fmax(worst_s, cabs(S2[j] - S[j]) / (ms * P[j].area));
            worst_d = fmax(worst_d, cabs(D2[j] - D[j]) / (md * P[j].area));
            worst_sp = fmax(worst_sp, cabs(S3[j] - S[j]) / (ms * P[j].area));
            worst_dp = fmax(worst_dp, cabs(D3[j] - D[j]) / (md * P[j].area));
        }
    }
    printf("    box 20 x 6 x 2.5 m, 0.5 m panels, h %g m, T %g s: table vs direct, worst S %.2e, D %.2e of the row's "
           "largest; Green-function calls %ld -> %ld\n",
           depth, period, worst_s, worst_d, direct_calls, table_calls);
    assert_true(worst_s < 1e-4);
    assert_true(worst_d < 1e-4);
    assert_true(worst_s > 0);             /* the table was used */
    assert_true(table_calls < direct_calls); /* and saved Green-function calls */
    if (deep) {
        /* deep water: with the plan, the one table of the frequency shared by all rows */
        printf("    the same, the rows' shared deep-water table: worst S %.2e, D %.2e; Green-function calls of the rows "
               "%ld (the table's nodes apart)\n",
               worst_sp, worst_dp, plan_calls);
        assert_true(worst_sp < 1e-4);
        assert_true(worst_dp < 1e-4);
        assert_true(worst_sp > 0);
        assert_true(plan_calls < table_calls); /* the rows build no tables of their own */
    }
    gf_panel_row_plan_free(&plan);
    assert_null(plan);
    free(S3);
    free(D3);
    free(S);
    free(D);
    free(S2);
    free(D2);
    free(B);
    free(P);
    gf_green_free(&g);
    gf_mesh_free(&m);
}

static void test_table_long(void **state)
{
    (void)state;
    table_close_to_direct(16.0, 6.0);
}

static void test_table_deep(void **state)
{
    (void)state;
    table_close_to_direct(INFINITY, 6.0);
    table_close_to_direct(INFINITY, 3.0);
    table_close_to_direct(INFINITY, 1.9);
}

static void test_table_short(void **state)
{
    (void)state;
    table_close_to_direct(16.0, 3.0);
    /* short enough that most pairs take the 2 x 2 Gauss rule (the table's budget counts their points) */
    table_close_to_direct(16.0, 1.9);
}

/* A, B and X of the half mesh and the whole one (two frequencies, two headings) agree to 1e-9. */
/* The symmetric mesh sym (nblock parity blocks) against its whole: A, B and the excitation
 * (with its Froude-Krylov and scattering parts, and the Haskind excitation) to 1e-9 of their
 * largest, at two frequencies and the headings 90 and 150 degrees, or 30 and 150 degrees when
 * oblique (a quarter's every parity block then has a diffraction right-hand side). */
static void assert_symmetric_equals_whole(const gf_mesh *sym, const gf_mesh *whole, double depth, int nblock,
                                          int oblique)
{
    gf_error err = {0};
    gf_bem_options o;
    gf_bem_options_init(&o);
    double w[2] = {2 * M_PI / 6.0, 2 * M_PI / 3.0}, heading[2] = {oblique ? 30 : 90, 150};
    o.depth = depth;
    o.nfreq = 2;
    o.omega = w;
    o.nheading = 2;
    o.heading = heading;
    o.limits = 0;
    o.ref[2] = -0.3;
    gf_bem_result *rh = NULL, *rw = NULL;
    assert_int_equal(gf_bem_solve(sym, &o, &rh, &err), GF_OK);
    assert_int_equal(gf_bem_solve(whole, &o, &rw, &err), GF_OK);
    assert_int_equal(rh->nblock, nblock);
    assert_int_equal(rw->nblock, 1);
    assert_int_equal(rh->nunknown * nblock, rw->nunknown);
    double dA = 0, mA = 0, dB = 0, mB = 0;
    for (int k = 0; k < 2 * 36; k++) {
        dA = fmax(dA, fabs(rh->hydro->added_mass[k] - rw->hydro->added_mass[k]));
        mA = fmax(mA, fabs(rw->hydro->added_mass[k]));
        dB = fmax(dB, fabs(rh->hydro->damping[k] - rw->hydro->damping[k]));
        mB = fmax(mB, fabs(rw->hydro->damping[k]));
    }
    const double complex *xs[4] = {rh->hydro->excitation, rh->hydro->froude_krylov, rh->hydro->scattering,
                                   rh->haskind},
                         *xw[4] = {rw->hydro->excitation, rw->hydro->froude_krylov, rw->hydro->scattering,
                                   rw->haskind};
    double dX[4] = {0}, mX[4] = {0};
    for (int a = 0; a < 4; a++)
        for (int k = 0; k < 2 * 2 * 6; k++) {
            dX[a] = fmax(dX[a], cabs(xs[a][k] - xw[a][k]));
            mX[a] = fmax(mX[a], cabs(xw[a][k]));
        }
    print_message("%s, h %g, headings %g %g: dA %.1e dB %.1e dX %.1e dFK %.1e dXs %.1e dXh %.1e (relative)\n",
                  gf_symmetry_name(sym->symmetry), depth, heading[0], heading[1], dA / mA, dB / mB, dX[0] / mX[0],
                  dX[1] / mX[1], dX[2] / mX[2], dX[3] / mX[3]);
    assert_true(mA > 0 && mB > 0);
    assert_true(dA <= 1e-9 * mA);
    assert_true(dB <= 1e-9 * mB);
    for (int a = 0; a < 4; a++) {
        assert_true(mX[a] > 0);
        assert_true(dX[a] <= 1e-9 * mX[a]);
    }
    gf_bem_result_free(&rh);
    gf_bem_result_free(&rw);
}

static void assert_half_equals_whole(const gf_mesh *half, const gf_mesh *whole)
{
    assert_symmetric_equals_whole(half, whole, 16, 2, 0);
}

/* The memory plan's size of the row plan: per panel, 5 mapped depths on each t-axis level
 * (levels 0 .. m with a0 2^(m/2) <= zmax + a0, a0 = 0.01 (0.3 / k0) / 0.25, panel_influence.c)
 * and the 2 x 2 Gauss points packed (12 doubles); counted here from the grading's definition. */
static void test_row_plan_bytes(void **state)
{
    (void)state;
    const double k0s[3] = {0.05, 0.25, 1.1}, zs[3] = {0.0, 3.8, 100.0};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double a0 = 0.01 * (0.3 / k0s[a]) / 0.25;
            int levels = 1;
            while (a0 * pow(2.0, levels / 2.0) <= zs[b] + a0) levels++;
            size_t one = gf_panel_row_plan_bytes(k0s[a], zs[b], 1000), two = gf_panel_row_plan_bytes(k0s[a], zs[b], 2000);
            assert_int_equal(two - one, 1000 * sizeof(double) * (size_t)(5 * levels + 12));
        }
    assert_int_equal(gf_panel_row_plan_bytes(0.0, 1.0, 10), 0);
    assert_int_equal(gf_panel_row_plan_bytes(0.2, 1.0, 0), 0);
}

static void test_symmetric_equals_full(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *half = NULL, *whole = NULL;
    gf_primitive_options ph = {.symmetry = GF_SYM_Y, .lid = 1}, pw = {.symmetry = GF_SYM_NONE, .lid = 1};
    assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.5, &ph, &half, &err), GF_OK);
    assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.5, &pw, &whole, &err), GF_OK);
    assert_half_equals_whole(half, whole);
    gf_mesh_free(&half);
    gf_mesh_free(&whole);
}

/* The quarter box (x >= 0, y >= 0: four parity blocks) and the half against the whole, in
 * finite depth and deep water, with the diffraction at an oblique heading. */
static void test_quarter_equals_full(void **state)
{
    (void)state;
    const double depths[2] = {16, INFINITY};
    for (int d = 0; d < 2; d++) {
        gf_error err = {0};
        gf_mesh *quarter = NULL, *half = NULL, *whole = NULL;
        gf_primitive_options pq = {.symmetry = GF_SYM_XY, .lid = 1}, ph = {.symmetry = GF_SYM_Y, .lid = 1},
                             pw = {.symmetry = GF_SYM_NONE, .lid = 1};
        assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.5, &pq, &quarter, &err), GF_OK);
        assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.5, &ph, &half, &err), GF_OK);
        assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.5, &pw, &whole, &err), GF_OK);
        assert_symmetric_equals_whole(quarter, whole, depths[d], 4, 1);
        assert_symmetric_equals_whole(half, whole, depths[d], 2, 1);
        gf_mesh_free(&quarter);
        gf_mesh_free(&half);
        gf_mesh_free(&whole);
    }
}

static void test_symmetric_warped_equals_mirrored(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *box = NULL, *half = NULL, *whole = NULL;
    gf_primitive_options ph = {.symmetry = GF_SYM_Y, .lid = 1};
    assert_int_equal(gf_mesh_box(12, 4, 1.6, 0.8, &ph, &box, &err), GF_OK);
    /* every third wetted quad split into two triangles (v0 v1 v2) and (v0 v2 v3) */
    int nsplit = 0;
    for (int p = 0; p < box->npanel; p++)
        nsplit += box->part[p] != GF_PART_LID && box->panel[4 * p + 3] >= 0 && p % 3 == 0;
    half = gf_mesh_alloc(box->nvertex, box->npanel + nsplit, &err);
    assert_non_null(half);
    memcpy(half->vertex, box->vertex, sizeof(double) * 3 * (size_t)box->nvertex);
    int q = 0;
    for (int p = 0; p < box->npanel; p++) {
        const int *v = box->panel + 4 * p;
        if (box->part[p] != GF_PART_LID && v[3] >= 0 && p % 3 == 0) {
            int t0[4] = {v[0], v[1], v[2], -1}, t1[4] = {v[0], v[2], v[3], -1};
            memcpy(half->panel + 4 * q, t0, sizeof t0);
            half->part[q++] = box->part[p];
            memcpy(half->panel + 4 * q, t1, sizeof t1);
        } else {
            memcpy(half->panel + 4 * q, v, sizeof(int) * 4);
        }
        half->part[q++] = box->part[p];
    }
    /* a smooth bend that keeps y >= 0 and y = 0, z = 0 in place: the quads become warped */
    for (int k = 0; k < half->nvertex; k++) {
        double *x = half->vertex + 3 * k, x0 = x[0], y0 = x[1], z0 = x[2];
        x[0] = x0 + 0.3 * sin(0.5 * z0 + 0.4 * y0);
        x[1] = y0 * (1 + 0.15 * sin(0.4 * x0));
        x[2] = z0 * (1 + 0.12 * cos(0.3 * x0 + 0.5 * y0));
    }
    half->symmetry = GF_SYM_Y;
    snprintf(half->name, sizeof half->name, "bent box");
    assert_int_equal(gf_mesh_update_geometry(half, &err), GF_OK);
    assert_int_equal(gf_mesh_expand_symmetry(half, 1e-9, &whole, &err), GF_OK);
    assert_int_equal(whole->symmetry, GF_SYM_NONE);
    assert_half_equals_whole(half, whole);
    gf_mesh_free(&box);
    gf_mesh_free(&half);
    gf_mesh_free(&whole);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_row_finite_long),
        cmocka_unit_test(test_row_finite_short),
        cmocka_unit_test(test_row_deep),
        cmocka_unit_test(test_table_deep),
        cmocka_unit_test(test_row_limits),
        cmocka_unit_test(test_rankine_rule),
        cmocka_unit_test(test_table_long),
        cmocka_unit_test(test_table_short),
        cmocka_unit_test(test_row_plan_bytes),
        cmocka_unit_test(test_symmetric_equals_full),
        cmocka_unit_test(test_quarter_equals_full),
        cmocka_unit_test(test_symmetric_warped_equals_mirrored),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
