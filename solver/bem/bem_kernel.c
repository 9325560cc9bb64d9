/* The library's panel-influence kernel for the BEM: the free-surface Green function
 * (solver/green/green.h, per-frequency set-up) integrated over flat panels by gf_panel_influence
 * (solver/panel/panel_integrals.h: Rankine terms exact, wave part by adaptive Gauss quadrature).
 * The principal value (side = 0) is asked for, so a panel's own D excludes the jump and the
 * BEM adds the free term 2 pi. */
#include "solver/bem/bem.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "solver/green/green.h"

typedef struct kernel_state {
    gf_green *green;
    gf_panel_green pg;
    gf_panel_row_plan *plan; /* the rows' shared data (wave_row_prepare), or NULL */
    double depth, K;
    double tol;              /* the wave part's quadrature tolerance */
    atomic_int ready;        /* 0: the Green function's tables wait for the panels' reach (see k_setup) */
} kernel_state;

/* s->green (and s->pg) from a set-up over the reach (reach_R, reach_t) (m; INFINITY: the full
 * tables); the previous one freed */
static int set_green(kernel_state *s, double reach_R, double reach_t, gf_error *err)
{
    gf_green *g = isfinite(reach_R) && isfinite(reach_t) ? gf_green_alloc_reach(s->depth, s->K, reach_R, reach_t, err)
                                                         : gf_green_alloc(s->depth, s->K, err);
    if (!g)
        return err->code;
    gf_panel_green pg;
    int rc = gf_panel_green_init(&pg, g, s->depth, s->K, err);
    if (rc) {
        gf_green_free(&g);
        return rc;
    }
    pg.tol = s->tol;
    pg.row_table = 1;
    gf_green_free(&s->green);
    s->green = g;
    s->pg = pg;
    return GF_OK;
}

/* The per-entry calls' guard: a set-up whose tables were not yet built by wave_row_prepare gets the
 * full tables on the first call (once, whichever thread comes first). A later wave_row_prepare keeps
 * the tables it finds (pairs beyond their reach are still exact, by slower paths). */
static int ensure_green(kernel_state *s, gf_error *err)
{
    if (atomic_load_explicit(&s->ready, memory_order_acquire))
        return GF_OK;
    int rc = GF_OK;
#pragma omp critical(gf_bem_kernel_green)
    {
        if (!atomic_load_explicit(&s->ready, memory_order_relaxed)) {
            rc = set_green(s, INFINITY, INFINITY, err);
            if (!rc)
                atomic_store_explicit(&s->ready, 1, memory_order_release);
        }
    }
    return rc;
}

static int k_setup(void *user, double depth, double K, void **state, gf_error *err)
{
    (void)user;
    kernel_state *s = gf_calloc(1, sizeof *s, err);
    if (!s)
        return err->code;
    s->depth = depth;
    s->K = K;
    /* Wave-part quadrature to an estimated 1e-3 relative per panel integral. Why that suffices:
     * constant flat panels carry a discretisation error of 0.3 - 3 % in A and B (the Hulme
     * hemisphere at 1024 panels: up to 0.8 % / 3 %), and the quadrature error of the wave part
     * is of the same order in the panel size (O((k a)^2) for a 1-point rule, smaller for more
     * points), so 1e-3 keeps it an order below the discretisation error at every mesh size
     * (hemisphere A33, B33 and the tug's A, B at 2 m panels agree with a 1e-5 tolerance to 4
     * digits). The one-point rule's estimate of the smooth part, k^2 mu_max / 2 (mu_max the larger
     * principal second moment over the area; panel_integrals.c, centroid_rule_ok), is the rule's
     * exact worst error for a plane wave, (k s)^2 / 24 for a square of side s. */
    s->tol = 1e-3;
    /* The one-point pairs of a row (and the general path's quadrature points) are interpolated
     * from a table of the wave part (panel_influence.c): in finite depth the row's own table in
     * (R, depth), in deep water one table in (R, -(z + zeta)) per frequency shared by all rows
     * (error below 1e-4 of the row's largest entry, a tenth of the tolerance above, asserted in
     * tests/test_bem_fastpath.c), which replaces most Green-function calls of a row by table
     * lookups. */
    /* At 0 < K < inf the Green function's tables are built by wave_row_prepare over the panels'
     * reach (their full extent, 60 x 40 wavelengths in deep water and 4 h in finite depth, costs as
     * much as a small body's whole assembly), or with that full extent by the first per-entry call
     * that comes without it. Until then a set-up without tables stands in: it gives k_coef the
     * Rankine terms and is never evaluated. */
    int lazy = K > 0.0 && isfinite(K);
    int rc = lazy ? set_green(s, 0.0, 0.0, err) : set_green(s, INFINITY, INFINITY, err);
    if (rc) {
        free(s);
        return rc;
    }
    atomic_init(&s->ready, !lazy);
    *state = s;
    return GF_OK;
}

static void k_release(void *user, void *state)
{
    (void)user;
    kernel_state *s = state;
    if (!s)
        return;
    gf_panel_row_plan_free(&s->plan);
    gf_green_free(&s->green);
    free(s);
}

static int k_influence(void *state, const gf_panel *panel, const double x[3], int self, double complex *S,
                       double complex *D, gf_error *err)
{
    (void)self;
    kernel_state *s = state;
    gf_panel_influence_result r;
    int rc = ensure_green(s, err);
    if (rc)
        return rc;
    rc = gf_panel_influence(&s->pg, panel, x, GF_PANEL_NEED_S | GF_PANEL_NEED_D, 0, &r, err);
    if (rc)
        return rc;
    *S = r.S;
    *D = r.D;
    return GF_OK;
}

/* Frequency-independent groups of the Rankine terms of solver/green/green.h: every gf_green of a
 * depth has 1/r (coefficient 1), the free-surface image 1/r1 (+1, or -1 at K = inf) and, in
 * finite depth, the bed image 1/r2 (coefficient 1). Group 0 = 1/r + 1/r2, group 1 = 1/r1;
 * k_coef checks the set-up's terms against this and gives the coefficient of each group. */
static int k_rankine_count(void *user, double depth)
{
    (void)user;
    (void)depth;
    return 2;
}

static void k_rankine(void *user, double depth, int t, const gf_panel *panel, int n, const double (*x)[3], double *S,
                      double *D)
{
    (void)user;
    /* the image panels once for all points (side 0: the principal value, as k_influence) */
    gf_panel img[2];
    int nimg = 0;
    if (t == 0) {
        img[nimg++] = *panel;
        if (isfinite(depth))
            gf_panel_reflect(panel, -1.0, -2.0 * depth, &img[nimg++]);
    } else {
        gf_panel_reflect(panel, -1.0, 0.0, &img[nimg++]);
    }
    /* Far-field rules for an estimated 1e-7 (gf_panel_rankine_eval takes 1e-10): worst relative
     * errors against the exact formulas 1.7e-7 (S) and 6.8e-7 (D and the gradient, relative to
     * |grad S|) over 6e5 points at 6 - 1000 radii of a square, a skewed quad and a triangle, three
     * orders below the wave part's 1e-3 (k_setup) and so invisible in A, B and X. With it, pairs
     * take the exact formulas within 8 radii, 4 x 4 points at 8 - 12 radii, 3 x 3 at 12 - 55,
     * 2 x 2 beyond and the multipole beyond 342. */
    gf_panel_rankine_rule rule;
    gf_panel_rankine_rule_init(&rule, 1e-7);
    for (int k = 0; k < n; k++) {
        double s = 0, d = 0;
        for (int m = 0; m < nimg; m++) {
            gf_panel_rankine r;
            gf_panel_rankine_eval_rule(&img[m], x[k], GF_PANEL_NEED_S | GF_PANEL_NEED_D, 0, &rule, &r);
            s += r.S;
            d += r.D;
        }
        S[k] = s;
        D[k] = d;
    }
}

static int k_coef(void *state, int t, double *coef, gf_error *err)
{
    const kernel_state *s = state;
    const gf_panel_green *pg = &s->pg;
    double c[2] = {0, 0};
    int seen[2] = {0, 0};
    for (int k = 0; k < pg->nterm; k++) {
        int group = pg->zsign[k] > 0 ? 0 : pg->zshift[k] == 0.0 ? 1 : 0;
        int bed = pg->zsign[k] < 0 && pg->zshift[k] != 0.0;
        if ((pg->zsign[k] > 0 && pg->zshift[k] != 0.0) ||
            (bed && !(isfinite(pg->depth) && fabs(pg->zshift[k] + 2.0 * pg->depth) <= 1e-12 * pg->depth)))
            return GF_ERROR(err, GF_EUNSUPPORTED, "bem: unexpected Rankine term (zsign %g, zshift %g)", pg->zsign[k],
                            pg->zshift[k]);
        if (group == 0 && pg->coef[k] != 1.0)
            return GF_ERROR(err, GF_EUNSUPPORTED, "bem: Rankine term (zsign %g, zshift %g) has coefficient %g, not 1",
                            pg->zsign[k], pg->zshift[k], pg->coef[k]);
        if (group == 1)
            c[1] = pg->coef[k];
        seen[group] = 1;
    }
    c[0] = seen[0] ? 1.0 : 0.0;
    *coef = c[t];
    return GF_OK;
}

static int k_wave(void *state, const gf_panel *panel, const double x[3], double complex *S, double complex *D,
                  gf_error *err)
{
    kernel_state *s = state;
    gf_panel_influence_result r;
    int rc = ensure_green(s, err);
    if (rc)
        return rc;
    rc = gf_panel_influence_wave(&s->pg, panel, x, GF_PANEL_NEED_S | GF_PANEL_NEED_D, &r, err);
    if (rc)
        return rc;
    *S = r.S;
    *D = r.D;
    return GF_OK;
}

static int k_wave_row(void *state, const gf_panel *panel, const gf_panel_brief *brief, int n, const double x[3],
                      double complex *S, double complex *D, gf_error *err)
{
    kernel_state *s = state;
    int rc = ensure_green(s, err);
    if (rc)
        return rc;
    return gf_panel_influence_wave_row(&s->pg, panel, brief, n, s->plan, x, S, D, NULL, err);
}

static int k_wave_row_prepare(void *state, const gf_panel *panel, const gf_panel_brief *brief, int n, gf_error *err)
{
    kernel_state *s = state;
    gf_panel_row_plan_free(&s->plan);
    if (!atomic_load_explicit(&s->ready, memory_order_acquire) && n > 0) {
        /* the reach of the rows: every pair's horizontal distance and -(z + zeta) lie within the
         * panels' box (centroids widened by their radii), with 1 % to spare, and the row tables'
         * nodes (panel_influence.c) up to four cells of 0.3 / k0 beyond their points */
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int j = 0; j < n; j++) {
            const double *c = brief ? brief[j].centroid : panel[j].centroid;
            double r = brief ? brief[j].radius : panel[j].radius;
            for (int a = 0; a < 3; a++) {
                lo[a] = fmin(lo[a], c[a] - r);
                hi[a] = fmax(hi[a], c[a] + r);
            }
        }
        double cells = 1.2 / s->pg.k0;
        double reach_R = 1.01 * hypot(hi[0] - lo[0], hi[1] - lo[1]) + cells,
               reach_t = 1.01 * 2.0 * fmax(-lo[2], 0.0) + cells;
        /* finite depth: a row table's node lies in the layer (z >= -h; deeper ones are refused and
         * evaluated directly), so with the other point on a panel -(z + zeta) <= h + the panels' depth */
        if (isfinite(s->depth)) reach_t = fmin(reach_t, s->depth + 1.01 * fmax(-lo[2], 0.0));
        if (!(reach_R > 0.0) || !isfinite(reach_R) || !(reach_t > 0.0) || !isfinite(reach_t))
            reach_R = reach_t = INFINITY;
        int rc = set_green(s, reach_R, reach_t, err);
        if (rc)
            return rc;
        atomic_store_explicit(&s->ready, 1, memory_order_release);
    }
    return gf_panel_row_plan_alloc(&s->pg, panel, brief, n, &s->plan, err);
}

static const gf_bem_kernel default_kernel = {.name = "green+panel",
                                             .setup = k_setup,
                                             .release = k_release,
                                             .influence = k_influence,
                                             .rankine_count = k_rankine_count,
                                             .rankine = k_rankine,
                                             .rankine_coef = k_coef,
                                             .wave = k_wave,
                                             .wave_row = k_wave_row,
                                             .wave_row_prepare = k_wave_row_prepare};

const gf_bem_kernel *gf_bem_default_kernel(void) { return &default_kernel; }
