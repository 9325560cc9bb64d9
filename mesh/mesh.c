#include "mesh/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

gf_mesh *gf_mesh_alloc(int nvertex, int npanel, gf_error *err)
{
    if (nvertex < 0 || npanel < 0) {
        GF_ERROR(err, GF_EINVAL, "mesh size must be non-negative (got %d vertices, %d panels)", nvertex, npanel);
        return NULL;
    }
    gf_mesh *m = gf_calloc(1, sizeof *m, err);
    if (m == NULL)
        return NULL;
    m->nvertex = nvertex;
    m->npanel = npanel;
    m->vertex = gf_calloc((size_t)nvertex * 3, sizeof(double), err);
    m->panel = gf_malloc((size_t)npanel * 4, sizeof(int), err);
    m->part = gf_calloc((size_t)npanel, sizeof(int), err);
    m->normal = gf_calloc((size_t)npanel * 3, sizeof(double), err);
    m->centroid = gf_calloc((size_t)npanel * 3, sizeof(double), err);
    m->area = gf_calloc((size_t)npanel, sizeof(double), err);
    if (!m->vertex || !m->panel || !m->part || !m->normal || !m->centroid || !m->area) {
        gf_mesh_free(&m);
        return NULL;
    }
    for (size_t i = 0; i < (size_t)npanel; i++) { /* triangles until a reader sets a 4th vertex */
        int *p = m->panel + 4 * i;
        p[0] = p[1] = p[2] = 0;
        p[3] = -1;
    }
    return m;
}

void gf_mesh_free(gf_mesh **mesh)
{
    if (mesh == NULL || *mesh == NULL)
        return;
    gf_mesh *m = *mesh;
    free(m->vertex);
    free(m->panel);
    free(m->part);
    free(m->normal);
    free(m->centroid);
    free(m->area);
    free(m);
    *mesh = NULL;
}

gf_mesh *gf_mesh_copy(const gf_mesh *src, gf_error *err)
{
    gf_mesh *m = gf_mesh_alloc(src->nvertex, src->npanel, err);
    if (m == NULL)
        return NULL;
    memcpy(m->vertex, src->vertex, sizeof(double) * 3 * (size_t)src->nvertex);
    memcpy(m->panel, src->panel, sizeof(int) * 4 * (size_t)src->npanel);
    memcpy(m->part, src->part, sizeof(int) * (size_t)src->npanel);
    memcpy(m->normal, src->normal, sizeof(double) * 3 * (size_t)src->npanel);
    memcpy(m->centroid, src->centroid, sizeof(double) * 3 * (size_t)src->npanel);
    memcpy(m->area, src->area, sizeof(double) * (size_t)src->npanel);
    m->symmetry = src->symmetry;
    memcpy(m->name, src->name, sizeof m->name);
    return m;
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

int gf_mesh_update_geometry(gf_mesh *m, gf_error *err)
{
    for (int i = 0; i < m->npanel; i++) {
        const int nv = gf_mesh_panel_nvertex(m, i);
        const double *p[4];
        for (int k = 0; k < nv; k++) {
            int v = m->panel[4 * i + k];
            if (v < 0 || v >= m->nvertex)
                return GF_ERROR(err, GF_EINVAL, "panel %d: vertex index %d out of range [0, %d)", i + 1, v,
                                m->nvertex);
            p[k] = m->vertex + 3 * (size_t)v;
        }
        double n[3], d1[3], d2[3];
        /* Normal from the diagonals (a triangle: from two edges): 2 A n = d1 x d2 for a planar polygon. */
        for (int c = 0; c < 3; c++) {
            d1[c] = p[2][c] - p[0][c];
            d2[c] = (nv == 4 ? p[3][c] : p[0][c]) - p[1][c];
        }
        if (nv == 3)
            for (int c = 0; c < 3; c++)
                d2[c] = p[2][c] - p[1][c], d1[c] = p[1][c] - p[0][c];
        cross3(d1, d2, n);
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        /* Area and centroid: sum over the triangles (p0, pk, pk+1), each area projected on n. */
        double area = 0.0, cen[3] = {0, 0, 0};
        for (int k = 1; k + 1 < nv; k++) {
            double e1[3], e2[3], t[3];
            for (int c = 0; c < 3; c++) {
                e1[c] = p[k][c] - p[0][c];
                e2[c] = p[k + 1][c] - p[0][c];
            }
            cross3(e1, e2, t);
            double a = 0.5 * sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            if (len > 0)
                a = 0.5 * (t[0] * n[0] + t[1] * n[1] + t[2] * n[2]) / len;
            area += a;
            for (int c = 0; c < 3; c++)
                cen[c] += a * (p[0][c] + p[k][c] + p[k + 1][c]) / 3.0;
        }
        m->area[i] = area;
        for (int c = 0; c < 3; c++) {
            m->normal[3 * i + c] = len > 0 ? n[c] / len : 0.0;
            m->centroid[3 * i + c] = area != 0.0 ? cen[c] / area : p[0][c];
        }
    }
    return GF_OK;
}

static const char *const part_names[GF_PART_COUNT] = {"hull",       "skeg", "rudder", "nozzle", "propeller",
                                                      "bilge_keel", "lid",  "other"};

const char *gf_part_name(int part)
{
    return (part >= 0 && part < GF_PART_COUNT) ? part_names[part] : "other";
}

int gf_part_from_name(const char *name)
{
    for (int i = 0; i < GF_PART_COUNT; i++)
        if (strcmp(name, part_names[i]) == 0)
            return i;
    return -1;
}

const char *gf_symmetry_name(int symmetry)
{
    static const char *const names[4] = {"none", "y", "x", "xy"};
    return (symmetry >= 0 && symmetry < 4) ? names[symmetry] : "none";
}
