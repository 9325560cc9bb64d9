/* Graded grids and bicubic Hermite tables for the per-frequency Green-function tables.
 *
 * A table holds, at every node (x_a, y_b) of a tensor grid, the value f and the exact derivatives
 * f_x, f_y, f_xy of ncomp real components; between nodes the bicubic Hermite interpolant (which is
 * exact for bicubic polynomials; error O(h^4 f'''')) is evaluated with its derivatives. */
#include <math.h>
#include <stdlib.h>

#include "solver/green_internal.h"

void gf_green_grid_free(gf_green_grid *g)
{
    free(g->x);
    free(g->lut);
    g->x = NULL;
    g->lut = NULL;
    g->n = 0;
}

/* Nodes from lo to hi with spacing min(dmax(x), dmin + growth x), dmax(x) = dfine below xfine and
 * dcoarse above. Returns GF_OK, GF_ENOMEM, or -1 beyond maxnodes. */
int gf_green_grid_build(gf_green_grid *g, double lo, double hi, double dmin, double growth, double dfine,
                        double xfine, double dcoarse, int maxnodes, gf_error *err)
{
    return gf_green_grid_build_bp(g, lo, hi, dmin, growth, dfine, xfine, dcoarse, NAN, maxnodes, err);
}

/* the same with a node placed exactly at the breakpoint xb (if lo < xb < hi) */
int gf_green_grid_build_bp(gf_green_grid *g, double lo, double hi, double dmin, double growth, double dfine,
                           double xfine, double dcoarse, double xb, int maxnodes, gf_error *err)
{
    g->x = NULL;
    g->lut = NULL;
    g->n = 0;
    int cap = 256, n = 0;
    double *x = malloc(cap * sizeof *x);
    if (!x) return GF_ERROR(err, GF_ENOMEM, "green: grid of %d nodes", cap);
    double p = lo;
    x[n++] = p;
    while (p < hi) {
        double dm = p - lo < xfine ? dfine : dcoarse, d = growth > 0.0 ? dmin + growth * (p - lo) : dm;
        if (d > dm) d = dm;
        double prev = p;
        p += d;
        if (prev < xb && p > xb && xb < hi) {
            /* a node exactly at the breakpoint: move the last node there if it is close, else add it */
            if (xb - prev < 0.3 * d && n > 1) {
                x[n - 1] = xb;
                p = xb;
                continue;
            }
            p = xb;
        }
        if (p > hi || hi - p < 0.3 * d) p = hi;
        if (n == cap) {
            cap *= 2;
            double *nx = realloc(x, cap * sizeof *x);
            if (!nx) {
                free(x);
                return GF_ERROR(err, GF_ENOMEM, "green: grid of %d nodes", cap);
            }
            x = nx;
        }
        x[n++] = p;
        if (n > maxnodes) {
            free(x);
            return -1; /* too many nodes: the caller falls back to direct evaluation */
        }
    }
    /* uniform bins no wider than the narrowest cell: cell index = lut[bin], or the next one */
    double wmin = INFINITY;
    for (int i = 0; i + 1 < n; i++)
        if (x[i + 1] - x[i] < wmin) wmin = x[i + 1] - x[i];
    int nlut = (int)ceil((hi - lo) / wmin) + 1;
    int *lut = malloc((size_t)nlut * sizeof *lut);
    if (!lut) {
        free(x);
        return GF_ERROR(err, GF_ENOMEM, "green: grid lookup of %d bins", nlut);
    }
    double inv = (nlut - 1) / (hi - lo);
    int c = 0;
    for (int b = 0; b < nlut; b++) {
        double xb = lo + b / inv;
        while (c + 2 < n && x[c + 1] <= xb) c++;
        lut[b] = c;
    }
    g->x = x;
    g->n = n;
    g->lo = lo;
    g->hi = hi;
    g->inv = inv;
    g->nlut = nlut;
    g->lut = lut;
    return GF_OK;
}

/* cell index c with x[c] <= v <= x[c+1] (v clamped to the grid) */
static inline int grid_cell(const gf_green_grid *g, double v)
{
    int b = (int)((v - g->lo) * g->inv);
    if (b < 0) b = 0;
    if (b >= g->nlut) b = g->nlut - 1;
    int c = g->lut[b];
    while (c + 2 < g->n && v > g->x[c + 1]) c++;
    return c;
}

int gf_green_table_alloc(gf_green_table *t, int ncomp, gf_error *err)
{
    t->ncomp = ncomp;
    size_t n = (size_t)t->gx.n * t->gy.n * 4 * ncomp;
    t->v = calloc(n, sizeof *t->v);
    if (!t->v) return GF_ERROR(err, GF_ENOMEM, "green: table of %zu values", n);
    return GF_OK;
}

void gf_green_table_free(gf_green_table *t)
{
    free(t->v);
    t->v = NULL;
    gf_green_grid_free(&t->gx);
    gf_green_grid_free(&t->gy);
}

/* f, f_x, f_y of each component at (x, y) */
void gf_green_table_eval(const gf_green_table *t, double x, double y, double *f, double *fx, double *fy)
{
    int a = grid_cell(&t->gx, x), b = grid_cell(&t->gy, y), nc = t->ncomp, ny = t->gy.n;
    double x0 = t->gx.x[a], hx = t->gx.x[a + 1] - x0, y0 = t->gy.x[b], hy = t->gy.x[b + 1] - y0;
    double u = (x - x0) / hx, v = (y - y0) / hy;
    /* cubic Hermite basis and derivatives: h0 (value at 0), h1 (value at 1), g0, g1 (slopes) */
    double u2 = u * u, u3 = u2 * u, v2 = v * v, v3 = v2 * v;
    double hu[4] = {2 * u3 - 3 * u2 + 1, -2 * u3 + 3 * u2, (u3 - 2 * u2 + u) * hx, (u3 - u2) * hx};
    double du[4] = {(6 * u2 - 6 * u) / hx, (-6 * u2 + 6 * u) / hx, 3 * u2 - 4 * u + 1, 3 * u2 - 2 * u};
    double hv[4] = {2 * v3 - 3 * v2 + 1, -2 * v3 + 3 * v2, (v3 - 2 * v2 + v) * hy, (v3 - v2) * hy};
    double dv[4] = {(6 * v2 - 6 * v) / hy, (-6 * v2 + 6 * v) / hy, 3 * v2 - 4 * v + 1, 3 * v2 - 2 * v};
    const double *p00 = t->v + ((size_t)a * ny + b) * 4 * nc, *p01 = p00 + 4 * nc;
    const double *p10 = p00 + (size_t)ny * 4 * nc, *p11 = p10 + 4 * nc;
    for (int c = 0; c < nc; c++) {
        /* node layout per component: f, f_x, f_y, f_xy */
        const double *q[4] = {p00 + 4 * c, p10 + 4 * c, p01 + 4 * c, p11 + 4 * c};
        /* corner (i, j): i = 0/1 in x, j = 0/1 in y */
        double s = 0, sx = 0, sy = 0;
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 2; i++) {
                const double *n = q[i + 2 * j];
                double a0 = hu[i], a1 = hu[2 + i], b0 = hv[j], b1 = hv[2 + j];
                double da0 = du[i], da1 = du[2 + i], db0 = dv[j], db1 = dv[2 + j];
                s += n[0] * a0 * b0 + n[1] * a1 * b0 + n[2] * a0 * b1 + n[3] * a1 * b1;
                sx += n[0] * da0 * b0 + n[1] * da1 * b0 + n[2] * da0 * b1 + n[3] * da1 * b1;
                sy += n[0] * a0 * db0 + n[1] * a1 * db0 + n[2] * a0 * db1 + n[3] * a1 * db1;
            }
        f[c] = s;
        fx[c] = sx;
        fy[c] = sy;
    }
}
