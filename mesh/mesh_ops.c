#include "mesh/mesh_ops.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int gf_mesh_expand_symmetry(const gf_mesh *m, double tol, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    const int sym = m->symmetry;
    if (sym < GF_SYM_NONE || sym > GF_SYM_XY)
        return GF_ERROR(err, GF_EINVAL, "mesh %s: unknown symmetry %d", m->name, sym);
    const int ncopy = sym == GF_SYM_NONE ? 1 : sym == GF_SYM_XY ? 4 : 2;
    gf_mesh *w = gf_mesh_alloc(m->nvertex * ncopy, m->npanel * ncopy, err);
    if (w == NULL)
        return err ? err->code : GF_ENOMEM;
    w->symmetry = GF_SYM_NONE;
    memcpy(w->name, m->name, sizeof w->name);
    /* copy c: sign of x and y; c = 0 the stored part, then mirrors. */
    const int sx[4] = {1, 1, -1, -1};
    const int sy[4] = {1, -1, 1, -1};
    int copies[4], nc = 0;
    copies[nc++] = 0;
    if (sym & GF_SYM_Y)
        copies[nc++] = 1;
    if (sym & GF_SYM_X)
        copies[nc++] = 2;
    if (sym == GF_SYM_XY)
        copies[nc++] = 3;
    int *map = gf_malloc((size_t)m->nvertex * 4, sizeof(int), err);
    if (map == NULL) {
        gf_mesh_free(&w);
        return err ? err->code : GF_ENOMEM;
    }
    int nv = 0, np = 0;
    for (int k = 0; k < nc; k++) {
        const int c = copies[k];
        for (int v = 0; v < m->nvertex; v++) {
            const double *p = m->vertex + 3 * (size_t)v;
            /* A vertex on a mirror plane is its own image there: reuse the copy made with
             * that sign flipped back to +1 (always made before this one). */
            int csx = sx[c], csy = sy[c];
            if (fabs(p[0]) <= tol)
                csx = 1;
            if (fabs(p[1]) <= tol)
                csy = 1;
            const int canon = (csx < 0 ? 2 : 0) + (csy < 0 ? 1 : 0);
            if (canon != c) {
                map[(size_t)c * m->nvertex + v] = map[(size_t)canon * m->nvertex + v];
                continue;
            }
            double *o = w->vertex + 3 * (size_t)nv;
            o[0] = sx[c] * p[0];
            o[1] = sy[c] * p[1];
            o[2] = p[2];
            map[(size_t)c * m->nvertex + v] = nv++;
        }
        const int flip = sx[c] * sy[c] < 0;
        for (int i = 0; i < m->npanel; i++) {
            const int *pi = m->panel + 4 * (size_t)i;
            int *po = w->panel + 4 * (size_t)np;
            const int n = gf_mesh_panel_nvertex(m, i);
            int order[4] = {pi[0], pi[1], pi[2], n == 4 ? pi[3] : -1};
            if (flip)
                gf_mesh_mirror_order(pi, n, order);
            for (int j = 0; j < n; j++) {
                int vj = order[j];
                if (vj < 0 || vj >= m->nvertex) {
                    free(map);
                    gf_mesh_free(&w);
                    return GF_ERROR(err, GF_EINVAL, "mesh %s: panel %d: vertex index %d out of range", m->name, i + 1,
                                    vj);
                }
                po[j] = map[(size_t)c * m->nvertex + vj];
            }
            po[3] = n == 4 ? po[3] : -1;
            w->part[np] = m->part[i];
            np++;
        }
    }
    free(map);
    w->nvertex = nv;
    w->npanel = np;
    int rc = gf_mesh_update_geometry(w, err);
    if (rc != GF_OK) {
        gf_mesh_free(&w);
        return rc;
    }
    *out = w;
    return GF_OK;
}

typedef struct vkey {
    long long cell[3];
    int index;
} vkey;

static int vkey_cmp(const void *a, const void *b)
{
    const vkey *p = a, *q = b;
    for (int c = 0; c < 3; c++)
        if (p->cell[c] != q->cell[c])
            return p->cell[c] < q->cell[c] ? -1 : 1;
    return (p->index > q->index) - (p->index < q->index);
}

static int find_root(int *parent, int i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

/* The grid cell of coordinate x for cells of size h, clamped to +-2^62: a coordinate far beyond
 * the mesh's scale (a node no panel uses) would not fit a long long, and converting it would be
 * undefined; vertices clamped alike share a cell, where the distance test decides. */
static long long cell_of(double x, double h)
{
    const double q = floor(x / h), lim = 4611686018427387904.0; /* 2^62 */
    return q > lim ? (long long)lim : q < -lim ? -(long long)lim : q == q ? (long long)q : 0;
}

int gf_mesh_merge_vertices(gf_mesh *m, double tol, gf_error *err)
{
    const int n = m->nvertex;
    if (n == 0)
        return GF_OK;
    if (!(tol > 0))
        tol = 1e-12 * gf_mesh_length_scale(m);
    /* Grid of cells of size 2 tol: two vertices within tol lie in the same or neighbouring
     * cells. Sorting by cell then finding the 27 neighbours by binary search keeps it
     * O(n log n) and deterministic (the lowest index of a group survives, whatever the order
     * of the unions). The cells (x + dx, y + dy, z - 1 .. z + 1) are consecutive in the sorted
     * keys: the first is found for each of the 9 (dx, dy), a scan finds the other two. The
     * first key of cell (x + dx, y + dy, z - 1) never comes before the one of the key before in
     * the sorted order (the probes rise with the keys), so each of the 9 searches goes on from
     * where it stopped for the key before: 9 passes over the keys in all. */
    vkey *keys = gf_malloc((size_t)n, sizeof *keys, err);
    int *parent = gf_malloc((size_t)n, sizeof(int), err);
    int *newid = gf_malloc((size_t)n, sizeof(int), err);
    if (!keys || !parent || !newid) {
        free(keys), free(parent), free(newid);
        return err ? err->code : GF_ENOMEM;
    }
    const double h = 2.0 * tol;
    for (int i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++)
            keys[i].cell[c] = cell_of(m->vertex[3 * (size_t)i + c], h);
        keys[i].index = i;
        parent[i] = i;
    }
    qsort(keys, (size_t)n, sizeof *keys, vkey_cmp);
    int first[9] = {0}; /* for each (dx, dy): the lower bound of the last probe */
    for (int k = 0; k < n; k++) {
        const int i = keys[k].index;
        const double *pi = m->vertex + 3 * (size_t)i;
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++) {
                /* (cells are clamped to +-2^62: the offsets cannot overflow) */
                const vkey probe = {{keys[k].cell[0] + dx, keys[k].cell[1] + dy, keys[k].cell[2] - 1}, -1};
                const long long zlast = keys[k].cell[2] + 1;
                /* lower bound of cell (x + dx, y + dy, z - 1) in the sorted keys */
                int *lo = &first[3 * (dx + 1) + dy + 1];
                while (*lo < n && vkey_cmp(&keys[*lo], &probe) < 0)
                    ++*lo;
                for (int q = *lo; q < n && keys[q].cell[0] == probe.cell[0] && keys[q].cell[1] == probe.cell[1] &&
                                 keys[q].cell[2] <= zlast;
                     q++) {
                    const int j = keys[q].index;
                    if (j <= i)
                        continue;
                    const double *pj = m->vertex + 3 * (size_t)j;
                    if (fabs(pi[0] - pj[0]) <= tol && fabs(pi[1] - pj[1]) <= tol && fabs(pi[2] - pj[2]) <= tol) {
                        int ri = find_root(parent, i), rj = find_root(parent, j);
                        if (ri < rj)
                            parent[rj] = ri;
                        else if (rj < ri)
                            parent[ri] = rj;
                    }
                }
            }
    }
    free(keys);
    /* Keep the roots that some panel uses, in index order. */
    for (int i = 0; i < n; i++)
        newid[i] = -1;
    for (size_t k = 0; k < 4 * (size_t)m->npanel; k++)
        if (m->panel[k] >= 0 && m->panel[k] < n)
            newid[find_root(parent, m->panel[k])] = 0;
    int nv = 0;
    for (int i = 0; i < n; i++)
        if (newid[i] == 0) {
            memmove(m->vertex + 3 * (size_t)nv, m->vertex + 3 * (size_t)i, 3 * sizeof(double));
            newid[i] = nv++;
        }
    for (int i = 0; i < m->npanel; i++) {
        int *p = m->panel + 4 * (size_t)i;
        for (int j = 0; j < 4; j++)
            if (p[j] >= 0 && p[j] < n)
                p[j] = newid[find_root(parent, p[j])];
        if (p[3] >= 0 && (p[3] == p[2] || p[3] == p[0]))
            p[3] = -1;
        else if (p[3] >= 0 && p[2] == p[1]) {
            p[2] = p[3];
            p[3] = -1;
        } else if (p[3] >= 0 && p[1] == p[0]) {
            p[1] = p[2], p[2] = p[3], p[3] = -1;
        }
    }
    m->nvertex = nv;
    free(parent);
    free(newid);
    return gf_mesh_update_geometry(m, err);
}

void gf_mesh_part_counts(const gf_mesh *m, int counts[GF_PART_COUNT])
{
    for (int k = 0; k < GF_PART_COUNT; k++)
        counts[k] = 0;
    for (int i = 0; i < m->npanel; i++) {
        int p = m->part[i];
        counts[(p >= 0 && p < GF_PART_COUNT) ? p : GF_PART_OTHER]++;
    }
}

void gf_mesh_bbox(const gf_mesh *m, double box[2][3])
{
    int any = 0;
    for (int c = 0; c < 3; c++)
        box[0][c] = box[1][c] = 0.0;
    for (size_t k = 0; k < 4 * (size_t)m->npanel; k++) {
        int v = m->panel[k];
        if (v < 0 || v >= m->nvertex)
            continue;
        const double *p = m->vertex + 3 * (size_t)v;
        for (int c = 0; c < 3; c++) {
            if (!any || p[c] < box[0][c])
                box[0][c] = p[c];
            if (!any || p[c] > box[1][c])
                box[1][c] = p[c];
        }
        any = 1;
    }
}

double gf_mesh_length_scale(const gf_mesh *m)
{
    double box[2][3];
    gf_mesh_bbox(m, box);
    double d = sqrt((box[1][0] - box[0][0]) * (box[1][0] - box[0][0]) + (box[1][1] - box[0][1]) * (box[1][1] - box[0][1]) +
                    (box[1][2] - box[0][2]) * (box[1][2] - box[0][2]));
    return d > 0 ? d : 1.0;
}

typedef struct dedge {
    int a, b, panel, fwd;
} dedge;

static int dedge_cmp(const void *x, const void *y)
{
    const dedge *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return (p->panel > q->panel) - (p->panel < q->panel);
}

int gf_mesh_edges(const gf_mesh *m, gf_mesh_edge **edges, int *nedge, gf_error *err)
{
    *edges = NULL;
    *nedge = 0;
    size_t nd = 0;
    dedge *d = gf_malloc((size_t)m->npanel * 4 + 1, sizeof *d, err);
    if (d == NULL)
        return err ? err->code : GF_ENOMEM;
    for (int i = 0; i < m->npanel; i++) {
        const int *p = m->panel + 4 * (size_t)i;
        const int n = gf_mesh_panel_nvertex(m, i);
        for (int k = 0; k < n; k++) {
            int a = p[k], b = p[(k + 1) % n];
            if (a == b)
                continue; /* a repeated vertex: no edge (the checks report the panel) */
            d[nd].a = a < b ? a : b;
            d[nd].b = a < b ? b : a;
            d[nd].fwd = a < b;
            d[nd].panel = i;
            nd++;
        }
    }
    qsort(d, nd, sizeof *d, dedge_cmp);
    gf_mesh_edge *e = gf_malloc(nd + 1, sizeof *e, err);
    if (e == NULL) {
        free(d);
        return err ? err->code : GF_ENOMEM;
    }
    int ne = 0;
    for (size_t k = 0; k < nd;) {
        size_t j = k;
        gf_mesh_edge *o = e + ne++;
        o->v[0] = d[k].a, o->v[1] = d[k].b;
        o->uses = o->forward = 0;
        o->panel[0] = o->panel[1] = -1;
        while (j < nd && d[j].a == d[k].a && d[j].b == d[k].b) {
            if (o->uses < 2)
                o->panel[o->uses] = d[j].panel;
            o->uses++;
            o->forward += d[j].fwd;
            j++;
        }
        k = j;
    }
    free(d);
    *edges = e;
    *nedge = ne;
    return GF_OK;
}

gf_mesh *gf_mesh_concat(const gf_mesh *a, const gf_mesh *b, gf_error *err)
{
    if (a->symmetry != b->symmetry) {
        GF_ERROR(err, GF_EINVAL, "cannot join meshes with different symmetry (%s and %s)", gf_symmetry_name(a->symmetry),
                 gf_symmetry_name(b->symmetry));
        return NULL;
    }
    gf_mesh *m = gf_mesh_alloc(a->nvertex + b->nvertex, a->npanel + b->npanel, err);
    if (!m)
        return NULL;
    memcpy(m->vertex, a->vertex, sizeof(double) * 3 * (size_t)a->nvertex);
    memcpy(m->vertex + 3 * (size_t)a->nvertex, b->vertex, sizeof(double) * 3 * (size_t)b->nvertex);
    memcpy(m->panel, a->panel, sizeof(int) * 4 * (size_t)a->npanel);
    memcpy(m->part, a->part, sizeof(int) * (size_t)a->npanel);
    memcpy(m->part + a->npanel, b->part, sizeof(int) * (size_t)b->npanel);
    for (size_t k = 0; k < 4 * (size_t)b->npanel; k++) {
        int v = b->panel[k];
        m->panel[4 * (size_t)a->npanel + k] = v < 0 ? -1 : v + a->nvertex;
    }
    m->symmetry = a->symmetry;
    snprintf(m->name, sizeof m->name, "%s + %s", a->name, b->name);
    if (gf_mesh_update_geometry(m, err) != GF_OK)
        gf_mesh_free(&m);
    return m;
}

void gf_mesh_mirror_order(const int *in, int n, int out[4])
{
    if (n == 3) {
        out[0] = in[1];
        out[1] = in[0];
        out[2] = in[2];
        out[3] = -1;
    } else {
        out[0] = in[0];
        out[1] = in[3];
        out[2] = in[2];
        out[3] = in[1];
    }
}

void gf_mesh_flip_panel(gf_mesh *m, int i)
{
    int *p = m->panel + 4 * (size_t)i;
    const int n = gf_mesh_panel_nvertex(m, i);
    /* keep p[0], reverse the rest */
    int t = p[1];
    p[1] = p[n - 1];
    p[n - 1] = t;
    for (int c = 0; c < 3; c++)
        m->normal[3 * (size_t)i + c] = -m->normal[3 * (size_t)i + c];
}

/* The point where edge (a, b) crosses z = 0, computed from the endpoint with the lower index
 * first so that the two panels sharing the edge get the same bits. */
static void crossing(const gf_mesh *m, int ia, int ib, double out[3])
{
    if (ib < ia) {
        int t = ia;
        ia = ib;
        ib = t;
    }
    const double *a = m->vertex + 3 * (size_t)ia, *b = m->vertex + 3 * (size_t)ib;
    const double t = a[2] / (a[2] - b[2]);
    out[0] = a[0] + t * (b[0] - a[0]);
    out[1] = a[1] + t * (b[1] - a[1]);
    out[2] = 0.0;
}

int gf_mesh_cut_waterline(const gf_mesh *m, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    const double tol = 1e-9 * gf_mesh_length_scale(m);
    /* at most 2 output panels and 2 new vertices per input panel */
    gf_mesh *r = gf_mesh_alloc(m->nvertex + 2 * m->npanel, 2 * m->npanel + 1, err);
    if (!r)
        return err ? err->code : GF_ENOMEM;
    memcpy(r->vertex, m->vertex, sizeof(double) * 3 * (size_t)m->nvertex);
    for (int v = 0; v < m->nvertex; v++) /* snap vertices within tol of the surface onto it */
        if (fabs(r->vertex[3 * (size_t)v + 2]) <= tol)
            r->vertex[3 * (size_t)v + 2] = 0.0;
    int nv = m->nvertex, np = 0;
    for (int i = 0; i < m->npanel; i++) {
        const int *p = m->panel + 4 * (size_t)i;
        const int n = gf_mesh_panel_nvertex(m, i);
        int poly[6], k = 0;
        if (m->part[i] == GF_PART_LID) {
            for (int j = 0; j < n; j++)
                poly[k++] = p[j];
        } else {
            /* Sutherland-Hodgman against the half-space z <= 0 */
            for (int j = 0; j < n; j++) {
                const int a = p[j], b = p[(j + 1) % n];
                const double za = r->vertex[3 * (size_t)a + 2], zb = r->vertex[3 * (size_t)b + 2];
                if (za <= 0)
                    poly[k++] = a;
                if ((za < 0 && zb > 0) || (za > 0 && zb < 0)) {
                    crossing(r, a, b, r->vertex + 3 * (size_t)nv);
                    poly[k++] = nv++;
                }
            }
        }
        if (k < 3)
            continue;
        /* all kept vertices on z = 0: a sliver of a panel above the surface touching it */
        int below = m->part[i] == GF_PART_LID;
        for (int j = 0; j < k && !below; j++)
            below = r->vertex[3 * (size_t)poly[j] + 2] < 0;
        if (!below)
            continue;
        int *o = r->panel + 4 * (size_t)np;
        if (k <= 4) {
            for (int j = 0; j < 4; j++)
                o[j] = j < k ? poly[j] : -1;
            r->part[np++] = m->part[i];
        } else { /* a pentagon: quad (0 1 2 3) and triangle (0 3 4) */
            o[0] = poly[0], o[1] = poly[1], o[2] = poly[2], o[3] = poly[3];
            r->part[np++] = m->part[i];
            o = r->panel + 4 * (size_t)np;
            o[0] = poly[0], o[1] = poly[3], o[2] = poly[4], o[3] = -1;
            r->part[np++] = m->part[i];
        }
    }
    r->nvertex = nv;
    r->npanel = np;
    r->symmetry = m->symmetry;
    snprintf(r->name, sizeof r->name, "%s cut at z = 0", m->name);
    int rc = gf_mesh_merge_vertices(r, tol, err);
    if (rc != GF_OK) {
        gf_mesh_free(&r);
        return rc;
    }
    *out = r;
    return GF_OK;
}
