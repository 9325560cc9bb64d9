/* Automatic interior lid for irregular-frequency removal (see gf_bem_lid_generate in
 * solver/bem/bem.h): waterline loops from the boundary edges of the wetted surface at z = 0,
 * paved by the cells of a square grid (lines at multiples of the size, so symmetric about
 * x = 0 and y = 0), each cell clipped to the loop (Sutherland-Hodgman with the convex cell
 * as the clipping window, which handles any simple loop). Pieces of 3 or 4 corners that
 * are convex become panels as they are; larger pieces are fanned into triangles.
 * Limitation: loops are filled independently, so a waterplane with a hole (moonpool)
 * would be covered over it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/bem/bem.h"

typedef struct vkey {
    long long q[3];
    int v;
} vkey;

static int cmp_vkey(const void *a, const void *b)
{
    const vkey *x = a, *y = b;
    for (int k = 0; k < 3; k++)
        if (x->q[k] != y->q[k])
            return x->q[k] < y->q[k] ? -1 : 1;
    return x->v - y->v;
}

typedef struct edge {
    int a, b;   /* canonical vertex ids, directed as in the panel */
    int count;  /* panels using the undirected edge */
} edge;

static int cmp_edge(const void *p, const void *q)
{
    const edge *x = p, *y = q;
    int xa = x->a < x->b ? x->a : x->b, xb = x->a < x->b ? x->b : x->a;
    int ya = y->a < y->b ? y->a : y->b, yb = y->a < y->b ? y->b : y->a;
    if (xa != ya)
        return xa - ya;
    return xb - yb;
}

/* Clip polygon (n points, xy) by the half-plane s * (p[axis] - c) <= 0. Returns count. */
static int clip(const double (*in)[2], int n, double (*out)[2], int cap, int axis, double c, double s)
{
    int m = 0;
    if (n < 0)
        return -1;
    for (int k = 0; k < n; k++) {
        if (m + 2 > cap)
            return -1;
        const double *p = in[k], *q = in[(k + 1) % n];
        double dp = s * (p[axis] - c), dq = s * (q[axis] - c);
        if (dp <= 0) {
            out[m][0] = p[0];
            out[m][1] = p[1];
            m++;
        }
        if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) {
            double t = dp / (dp - dq);
            out[m][0] = p[0] + t * (q[0] - p[0]);
            out[m][1] = p[1] + t * (q[1] - p[1]);
            out[m][axis] = c;
            m++;
        }
    }
    return m;
}

static double poly_area(const double (*p)[2], int n)
{
    double a = 0;
    for (int k = 0; k < n; k++)
        a += p[k][0] * p[(k + 1) % n][1] - p[(k + 1) % n][0] * p[k][1];
    return 0.5 * a;
}

static int convex(const double (*p)[2], int n)
{
    for (int k = 0; k < n; k++) {
        const double *a = p[k], *b = p[(k + 1) % n], *c = p[(k + 2) % n];
        double cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if (cr <= 0)
            return 0;
    }
    return 1;
}

typedef struct lidbuf {
    double *v;   /* vertices xy */
    int nv, cap_v;
    int *p;      /* panels [4] */
    int np, cap_p;
} lidbuf;

static int push_panel(lidbuf *L, const double (*pts)[2], int n, gf_error *err)
{
    if (L->nv + n > L->cap_v) {
        int cap = 2 * (L->cap_v + n) + 64;
        double *v = realloc(L->v, sizeof(double) * 2 * (size_t)cap);
        if (!v)
            return GF_ERROR(err, GF_ENOMEM, "lid: out of memory");
        L->v = v;
        L->cap_v = cap;
    }
    if (L->np + 1 > L->cap_p) {
        int cap = 2 * L->cap_p + 64;
        int *p = realloc(L->p, sizeof(int) * 4 * (size_t)cap);
        if (!p)
            return GF_ERROR(err, GF_ENOMEM, "lid: out of memory");
        L->p = p;
        L->cap_p = cap;
    }
    for (int k = 0; k < 4; k++)
        L->p[4 * L->np + k] = k < n ? L->nv + k : -1;
    for (int k = 0; k < n; k++) {
        L->v[2 * (L->nv + k)] = pts[k][0];
        L->v[2 * (L->nv + k) + 1] = pts[k][1];
    }
    L->nv += n;
    L->np++;
    return GF_OK;
}

/* Boundary edges of the wetted panels lying on z = 0, directed as the lid runs (opposite to
 * the wetted panel that owns the edge): pairs[2 s], pairs[2 s + 1] are vertex indices. */
static int find_waterline(const gf_mesh *mesh, int **pairs_out, int *nb_out, gf_error *err)
{
    int nv = mesh->nvertex;
    double scale = 0;
    for (int v = 0; v < 3 * nv; v++)
        scale = fmax(scale, fabs(mesh->vertex[v]));
    double tol = 1e-7 * fmax(scale, 1e-3);
    /* canonical vertex ids (merge coincident vertices, e.g. on symmetry planes) */
    vkey *keys = gf_malloc((size_t)nv + 1, sizeof *keys, err);
    int *canon = gf_malloc((size_t)nv + 1, sizeof *canon, err);
    edge *edges = NULL;
    int *pairs = NULL;
    int rc = GF_OK;
    if (!keys || !canon) {
        rc = err->code;
        goto out;
    }
    for (int v = 0; v < nv; v++) {
        for (int k = 0; k < 3; k++)
            keys[v].q[k] = llround(mesh->vertex[3 * v + k] / (10 * tol));
        keys[v].v = v;
    }
    qsort(keys, (size_t)nv, sizeof *keys, cmp_vkey);
    for (int a = 0; a < nv; a++) {
        int same = a > 0 && !memcmp(keys[a].q, keys[a - 1].q, sizeof keys[a].q);
        canon[keys[a].v] = same ? canon[keys[a - 1].v] : keys[a].v;
    }
    int ne = 0;
    for (int p = 0; p < mesh->npanel; p++)
        if (mesh->part[p] != GF_PART_LID)
            ne += gf_mesh_panel_nvertex(mesh, p);
    edges = gf_malloc((size_t)ne + 1, sizeof *edges, err);
    pairs = gf_malloc(2 * (size_t)ne + 2, sizeof *pairs, err);
    if (!edges || !pairs) {
        rc = err->code;
        goto out;
    }
    ne = 0;
    for (int p = 0; p < mesh->npanel; p++) {
        if (mesh->part[p] == GF_PART_LID)
            continue;
        int n = gf_mesh_panel_nvertex(mesh, p);
        for (int k = 0; k < n; k++) {
            int a = canon[mesh->panel[4 * p + k]], b = canon[mesh->panel[4 * p + (k + 1) % n]];
            if (a != b)
                edges[ne++] = (edge){a, b, 1};
        }
    }
    qsort(edges, (size_t)ne, sizeof *edges, cmp_edge);
    int nb = 0;
    for (int a = 0; a < ne;) {
        int b = a + 1;
        while (b < ne && cmp_edge(&edges[a], &edges[b]) == 0)
            b++;
        if (b - a == 1) {
            const double *pa = mesh->vertex + 3 * edges[a].a, *pb = mesh->vertex + 3 * edges[a].b;
            if (fabs(pa[2]) <= 10 * tol && fabs(pb[2]) <= 10 * tol) {
                pairs[2 * nb] = edges[a].b;
                pairs[2 * nb + 1] = edges[a].a;
                nb++;
            }
        }
        a = b;
    }
    *pairs_out = pairs;
    *nb_out = nb;
    pairs = NULL;
out:
    free(keys);
    free(canon);
    free(edges);
    free(pairs);
    return rc;
}

int gf_bem_waterline(const gf_mesh *mesh, double **seg, int *nseg, gf_error *err)
{
    int *pairs = NULL, nb = 0;
    int rc = find_waterline(mesh, &pairs, &nb, err);
    if (rc)
        return rc;
    double *s = gf_malloc(4 * (size_t)nb + 4, sizeof *s, err);
    if (!s) {
        free(pairs);
        return err->code;
    }
    for (int k = 0; k < nb; k++) {
        const double *a = mesh->vertex + 3 * pairs[2 * k], *b = mesh->vertex + 3 * pairs[2 * k + 1];
        s[4 * k] = a[0];
        s[4 * k + 1] = a[1];
        s[4 * k + 2] = b[0];
        s[4 * k + 3] = b[1];
    }
    free(pairs);
    *seg = s;
    *nseg = nb;
    return GF_OK;
}

/* The successor of every waterline vertex (next[v], -1 if none) from the nb directed boundary
 * edges pairs, and *elen their total length; GF_EINVAL where the waterline branches. */
static int link_waterline(const gf_mesh *mesh, const int *pairs, int nb, int *next, double *elen, gf_error *err)
{
    for (int v = 0; v < mesh->nvertex; v++)
        next[v] = -1;
    double len = 0;
    for (int k = 0; k < nb; k++) {
        int a = pairs[2 * k], b = pairs[2 * k + 1];
        if (next[a] >= 0)
            return GF_ERROR(err, GF_EINVAL,
                            "lid: the waterline of mesh '%s' branches at (%g, %g) (non-manifold edges); give the lid "
                            "in the mesh",
                            mesh->name, mesh->vertex[3 * a], mesh->vertex[3 * a + 1]);
        next[a] = b;
        len += hypot(mesh->vertex[3 * a] - mesh->vertex[3 * b], mesh->vertex[3 * a + 1] - mesh->vertex[3 * b + 1]);
    }
    *elen = len;
    return GF_OK;
}

/* The waterline loop through vertex s into poly[0 .. *n), counter-clockwise from above, its
 * vertices marked used; GF_EINVAL if it does not close. */
static int trace_loop(const gf_mesh *mesh, const int *next, int *used, int s, double (*poly)[2], int *n_out,
                      gf_error *err)
{
    int n = 0, v = s;
    while (v >= 0 && !used[v]) {
        used[v] = 1;
        poly[n][0] = mesh->vertex[3 * v];
        poly[n][1] = mesh->vertex[3 * v + 1];
        n++;
        v = next[v];
    }
    if (v != s)
        return GF_ERROR(err, GF_EINVAL, "lid: a waterline loop of mesh '%s' does not close (open at (%g, %g))",
                        mesh->name, poly[n - 1][0], poly[n - 1][1]);
    double area = poly_area((const double(*)[2])poly, n);
    if (area < 0) /* should be counter-clockwise from above; accept either */
        for (int a = 0, b = n - 1; a < b; a++, b--) {
            double t0 = poly[a][0], t1 = poly[a][1];
            poly[a][0] = poly[b][0];
            poly[a][1] = poly[b][1];
            poly[b][0] = t0;
            poly[b][1] = t1;
        }
    *n_out = n;
    return GF_OK;
}

/* Clipping buffers of a loop's cells (cap points each). */
typedef struct clip_buf {
    double (*w1)[2], (*w2)[2];
    int cap;
} clip_buf;

/* Grid cell (i, j) of size h clipped to the loop poly[0 .. n) into B->w2, with repeated points
 * (within 1e-9 h) dropped; returns the points left, or -1 if the buffers overflow. */
static int clip_cell(const double (*poly)[2], int n, long i, long j, double h, clip_buf *B)
{
    double x0 = i * h, x1 = (i + 1) * h, y0 = j * h, y1 = (j + 1) * h;
    double (*w1)[2] = B->w1, (*w2)[2] = B->w2;
    int cap = B->cap;
    int m = clip(poly, n, w1, cap, 0, x1, 1);
    m = clip((const double(*)[2])w1, m, w2, cap, 0, x0, -1);
    m = clip((const double(*)[2])w2, m, w1, cap, 1, y1, 1);
    m = clip((const double(*)[2])w1, m, w2, cap, 1, y0, -1);
    if (m < 0)
        return -1;
    int u = 0;
    for (int k = 0; k < m; k++) {
        const double *pp = w2[k], *qq = u ? w2[u - 1] : NULL;
        if (qq && fabs(pp[0] - qq[0]) <= 1e-9 * h && fabs(pp[1] - qq[1]) <= 1e-9 * h)
            continue;
        w2[u][0] = pp[0];
        w2[u][1] = pp[1];
        u++;
    }
    while (u > 1 && fabs(w2[0][0] - w2[u - 1][0]) <= 1e-9 * h && fabs(w2[0][1] - w2[u - 1][1]) <= 1e-9 * h)
        u--;
    return u;
}

/* The piece w[0 .. u) of a cell as lid panels: itself if it has 3 or 4 corners and is convex,
 * else a fan of triangles from its area centroid (slivers below 1e-6 h^2 left out). */
static int piece_panels(lidbuf *L, const double (*w)[2], int u, double h, gf_error *err)
{
    if (u <= 4 && convex(w, u))
        return push_panel(L, w, u, err);
    double c[2] = {0, 0}, A = 0;
    for (int k = 0; k < u; k++) {
        const double *a = w[k], *b = w[(k + 1) % u];
        double cr = a[0] * b[1] - b[0] * a[1];
        A += cr;
        c[0] += (a[0] + b[0]) * cr;
        c[1] += (a[1] + b[1]) * cr;
    }
    c[0] /= 3 * A;
    c[1] /= 3 * A;
    for (int k = 0; k < u; k++) {
        double tri[3][2] = {{c[0], c[1]}, {w[k][0], w[k][1]}, {w[(k + 1) % u][0], w[(k + 1) % u][1]}};
        if (poly_area((const double(*)[2])tri, 3) < 1e-6 * h * h)
            continue;
        int rc = push_panel(L, (const double(*)[2])tri, 3, err);
        if (rc)
            return rc;
    }
    return GF_OK;
}

/* The loop poly[0 .. n) paved with the cells of the grid of size h over its bounding box, each
 * clipped to the loop (pieces below 1e-6 h^2 left out). */
static int pave_loop(lidbuf *L, const double (*poly)[2], int n, double h, clip_buf *B, gf_error *err)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int k = 0; k < n; k++)
        for (int d = 0; d < 2; d++) {
            lo[d] = fmin(lo[d], poly[k][d]);
            hi[d] = fmax(hi[d], poly[k][d]);
        }
    long i0 = (long)floor(lo[0] / h), i1 = (long)ceil(hi[0] / h);
    long j0 = (long)floor(lo[1] / h), j1 = (long)ceil(hi[1] / h);
    for (long i = i0; i < i1; i++)
        for (long j = j0; j < j1; j++) {
            int u = clip_cell(poly, n, i, j, h, B);
            if (u < 0)
                return GF_ERROR(err, GF_EINTERNAL, "lid: clipping buffer overflow in cell (%ld, %ld)", i, j);
            if (u < 3 || poly_area((const double(*)[2])B->w2, u) < 1e-6 * h * h)
                continue;
            int rc = piece_panels(L, (const double(*)[2])B->w2, u, h, err);
            if (rc)
                return rc;
        }
    return GF_OK;
}

/* The output mesh: the wetted panels of mesh (its lid panels dropped), then the lid panels of L
 * on z = 0. */
static int lid_mesh(const gf_mesh *mesh, const lidbuf *L, gf_mesh **out, gf_error *err)
{
    int nv = mesh->nvertex, nwet = 0;
    for (int p = 0; p < mesh->npanel; p++)
        nwet += mesh->part[p] != GF_PART_LID;
    gf_mesh *m = gf_mesh_alloc(nv + L->nv, nwet + L->np, err);
    if (!m)
        return err->code;
    memcpy(m->vertex, mesh->vertex, sizeof(double) * 3 * (size_t)nv);
    for (int k = 0; k < L->nv; k++) {
        m->vertex[3 * (nv + k)] = L->v[2 * k];
        m->vertex[3 * (nv + k) + 1] = L->v[2 * k + 1];
        m->vertex[3 * (nv + k) + 2] = 0;
    }
    int q = 0;
    for (int p = 0; p < mesh->npanel; p++) {
        if (mesh->part[p] == GF_PART_LID)
            continue;
        memcpy(m->panel + 4 * q, mesh->panel + 4 * p, sizeof(int) * 4);
        m->part[q++] = mesh->part[p];
    }
    for (int p = 0; p < L->np; p++, q++) {
        for (int k = 0; k < 4; k++)
            m->panel[4 * q + k] = L->p[4 * p + k] < 0 ? -1 : L->p[4 * p + k] + nv;
        m->part[q] = GF_PART_LID;
    }
    m->symmetry = mesh->symmetry;
    snprintf(m->name, sizeof m->name, "%s", mesh->name);
    int rc = gf_mesh_update_geometry(m, err);
    if (rc) {
        gf_mesh_free(&m);
        return rc;
    }
    *out = m;
    return GF_OK;
}

int gf_bem_lid_generate(const gf_mesh *mesh, double size, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    int nv = mesh->nvertex;
    int *pairs = NULL, *next = NULL, *used = NULL;
    double (*poly)[2] = NULL;
    clip_buf B = {0};
    lidbuf L = {0};
    int nb = 0;
    int rc = find_waterline(mesh, &pairs, &nb, err);
    if (rc)
        return rc;
    next = gf_malloc((size_t)nv + 1, sizeof *next, err);
    used = gf_calloc((size_t)nv + 1, sizeof *used, err);
    if (!next || !used) {
        rc = err->code;
        goto out;
    }
    double elen = 0;
    if ((rc = link_waterline(mesh, pairs, nb, next, &elen, err)))
        goto out;
    if (nb < 3) {
        rc = GF_ERROR(err, GF_EINVAL,
                      "lid: mesh '%s' has no waterline (no open edges at z = 0): a fully submerged body needs no "
                      "lid (use --lid none)",
                      mesh->name);
        goto out;
    }
    double h = size > 0 ? size : elen / nb;
    poly = gf_malloc((size_t)nb + 1, sizeof *poly, err);
    B.cap = 8 * nb + 64;
    B.w1 = gf_malloc((size_t)B.cap, sizeof *B.w1, err);
    B.w2 = gf_malloc((size_t)B.cap, sizeof *B.w2, err);
    if (!poly || !B.w1 || !B.w2) {
        rc = err->code;
        goto out;
    }
    for (int s = 0; s < nv; s++) {
        if (next[s] < 0 || used[s])
            continue;
        int n = 0;
        if ((rc = trace_loop(mesh, next, used, s, poly, &n, err)) ||
            (rc = pave_loop(&L, (const double(*)[2])poly, n, h, &B, err)))
            goto out;
    }
    if (L.np == 0) {
        rc = GF_ERROR(err, GF_EINVAL, "lid: no lid panels could be made for mesh '%s' at size %g m", mesh->name, h);
        goto out;
    }
    rc = lid_mesh(mesh, &L, out, err);
out:
    free(pairs);
    free(next);
    free(used);
    free(poly);
    free(B.w1);
    free(B.w2);
    free(L.v);
    free(L.p);
    return rc;
}
