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

/* Nodes from lo to hi with spacing dfine below lo + xfine and above it dcoarse, or (growth > 0)
 * min(dcoarse, dfine + growth (x - lo - xfine)). dmin is unused (kept for the callers).
 * Returns GF_OK, GF_ENOMEM, or -1 beyond maxnodes. */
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
        /* below xfine: dfine; above: dcoarse, or with growth > 0 a spacing growing linearly from dfine
         * to dcoarse (relative interpolation error of decaying tails then stays even) */
        double d = p - lo < xfine ? dfine : (growth > 0.0 ? fmin(dcoarse, dfine + growth * (p - lo - xfine)) : dcoarse);
        (void)dmin;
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
    double u = (x - x0) / hx, v = (y - y0) / hy, ihx = 1.0 / hx, ihy = 1.0 / hy;
    /* cubic Hermite basis: values at 0 and 1 (h0, h1), slopes at 0 and 1 (g0, g1), and derivatives */
    double u2 = u * u, u3 = u2 * u, v2 = v * v, v3 = v2 * v;
    double h0u = 2 * u3 - 3 * u2 + 1, h1u = 1 - h0u, g0u = (u3 - 2 * u2 + u) * hx, g1u = (u3 - u2) * hx;
    double dh0u = (6 * u2 - 6 * u) * ihx, dh1u = -dh0u, dg0u = 3 * u2 - 4 * u + 1, dg1u = 3 * u2 - 2 * u;
    double h0v = 2 * v3 - 3 * v2 + 1, h1v = 1 - h0v, g0v = (v3 - 2 * v2 + v) * hy, g1v = (v3 - v2) * hy;
    double dh0v = (6 * v2 - 6 * v) * ihy, dh1v = -dh0v, dg0v = 3 * v2 - 4 * v + 1, dg1v = 3 * v2 - 2 * v;
    /* weights of (f, f_x, f_y, f_xy) at the corners 00, 01 (y+), 10 (x+), 11 */
    const double W[16] = {h0u * h0v, g0u * h0v, h0u * g0v, g0u * g0v, h0u * h1v, g0u * h1v, h0u * g1v, g0u * g1v,
                          h1u * h0v, g1u * h0v, h1u * g0v, g1u * g0v, h1u * h1v, g1u * h1v, h1u * g1v, g1u * g1v};
    const double WX[16] = {dh0u * h0v, dg0u * h0v, dh0u * g0v, dg0u * g0v, dh0u * h1v, dg0u * h1v, dh0u * g1v, dg0u * g1v,
                           dh1u * h0v, dg1u * h0v, dh1u * g0v, dg1u * g0v, dh1u * h1v, dg1u * h1v, dh1u * g1v, dg1u * g1v};
    const double WY[16] = {h0u * dh0v, g0u * dh0v, h0u * dg0v, g0u * dg0v, h0u * dh1v, g0u * dh1v, h0u * dg1v, g0u * dg1v,
                           h1u * dh0v, g1u * dh0v, h1u * dg0v, g1u * dg0v, h1u * dh1v, g1u * dh1v, h1u * dg1v, g1u * dg1v};
    size_t stride = 4 * (size_t)nc;
    const double *p0 = t->v + ((size_t)a * ny + b) * stride, *p1 = p0 + (size_t)ny * stride;
    for (int c = 0; c < nc; c++) {
        const double *q[4] = {p0 + 4 * c, p0 + stride + 4 * c, p1 + 4 * c, p1 + stride + 4 * c};
        double s = 0.0, sx = 0.0, sy = 0.0;
        for (int k = 0; k < 4; k++)
            for (int m = 0; m < 4; m++) {
                double val = q[k][m];
                s += W[4 * k + m] * val;
                sx += WX[4 * k + m] * val;
                sy += WY[4 * k + m] * val;
            }
        f[c] = s;
        fx[c] = sx;
        fy[c] = sy;
    }
}
