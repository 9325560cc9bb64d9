#include "mesh/waterline.h"

#include <gmshc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/cad.h"
#include "mesh/mesh_ops.h"

void gf_waterline_free(gf_waterline *wl)
{
    free(wl->start), free(wl->vertex), free(wl->closed), free(wl->area);
    memset(wl, 0, sizeof *wl);
}

int gf_mesh_waterline(const gf_mesh *m, gf_waterline *wl, gf_error *err)
{
    memset(wl, 0, sizeof *wl);
    const double scale = gf_mesh_length_scale(m);
    const double tol = 1e-9 * scale;
    /* the wetted panels only */
    int nw = 0;
    for (int i = 0; i < m->npanel; i++)
        nw += m->part[i] != GF_PART_LID;
    if (nw == 0)
        return GF_OK;
    /* the edge table needs only the panels' vertex indices */
    gf_mesh *w = gf_mesh_alloc(1, nw, err);
    if (!w)
        return err ? err->code : GF_ENOMEM;
    w->nvertex = m->nvertex;
    for (int i = 0, k = 0; i < m->npanel; i++)
        if (m->part[i] != GF_PART_LID)
            memcpy(w->panel + 4 * (size_t)k++, m->panel + 4 * (size_t)i, 4 * sizeof(int));
    gf_mesh_edge *e = NULL;
    int ne = 0;
    int rc = gf_mesh_edges(w, &e, &ne, err);
    gf_mesh_free(&w);
    if (rc != GF_OK)
        return rc;
    int *next = malloc(sizeof(int) * ((size_t)m->nvertex + 1));
    int *nin = calloc((size_t)m->nvertex + 1, sizeof(int));
    int *seen = calloc((size_t)m->nvertex + 1, sizeof(int));
    wl->vertex = malloc(sizeof(int) * ((size_t)ne + 1));
    wl->start = malloc(sizeof(int) * ((size_t)ne + 2));
    wl->closed = malloc(sizeof(int) * ((size_t)ne + 1));
    wl->area = malloc(sizeof(double) * ((size_t)ne + 1));
    if (!next || !nin || !seen || !wl->vertex || !wl->start || !wl->closed || !wl->area) {
        rc = GF_ERROR(err, GF_ENOMEM, "waterline: out of memory");
        goto done;
    }
    for (int v = 0; v < m->nvertex; v++)
        next[v] = -1;
    int nedge = 0;
    for (int k = 0; k < ne; k++) {
        const double *a = m->vertex + 3 * (size_t)e[k].v[0], *b = m->vertex + 3 * (size_t)e[k].v[1];
        if (e[k].uses != 1 || fabs(a[2]) > tol || fabs(b[2]) > tol)
            continue;
        /* the wetted panel runs it v0 -> v1 if forward; the lid runs it the other way */
        const int from = e[k].forward ? e[k].v[1] : e[k].v[0], to = e[k].forward ? e[k].v[0] : e[k].v[1];
        if (next[from] >= 0 || nin[to] > 0) {
            const double *p = m->vertex + 3 * (size_t)(next[from] >= 0 ? from : to);
            rc = GF_ERROR(err, GF_EINVAL,
                          "mesh %s: the waterline touches itself at (%g, %g, %g): more than one waterline edge "
                          "leaves or enters that vertex",
                          m->name, p[0], p[1], p[2]);
            goto done;
        }
        next[from] = to;
        nin[to]++;
        wl->length += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
        nedge++;
    }
    int nv = 0;
    /* open chains first: from vertices with an edge out and none in */
    for (int pass = 0; pass < 2; pass++)
        for (int v0 = 0; v0 < m->nvertex; v0++) {
            if (seen[v0] || next[v0] < 0 || (pass == 0 && nin[v0] > 0))
                continue;
            const int c = wl->nchain++;
            wl->start[c] = nv;
            wl->closed[c] = pass == 1;
            int v = v0;
            while (v >= 0 && !seen[v]) {
                seen[v] = 1;
                wl->vertex[nv++] = v;
                v = next[v];
            }
            if (pass == 0 && v >= 0) { /* an open chain cannot run into a visited vertex */
                rc = GF_ERROR(err, GF_EINVAL, "mesh %s: inconsistent waterline", m->name);
                goto done;
            }
            if (pass == 0) { /* end on symmetry planes */
                const double *a = m->vertex + 3 * (size_t)wl->vertex[wl->start[c]];
                const double *b = m->vertex + 3 * (size_t)wl->vertex[nv - 1];
                const double *ends[2] = {a, b};
                for (int k = 0; k < 2; k++) {
                    const int ony = (m->symmetry & GF_SYM_Y) && fabs(ends[k][1]) <= tol;
                    const int onx = (m->symmetry & GF_SYM_X) && fabs(ends[k][0]) <= tol;
                    if (!ony && !onx) {
                        rc = GF_ERROR(err, GF_EINVAL,
                                      "mesh %s: the waterline is open at (%g, %g, 0), not on a symmetry plane (a hole "
                                      "in the hull at the waterline?)",
                                      m->name, ends[k][0], ends[k][1]);
                        goto done;
                    }
                }
                wl->area[c] = 0.0;
            } else {
                double A = 0;
                for (int k = wl->start[c]; k < nv; k++) {
                    const double *p = m->vertex + 3 * (size_t)wl->vertex[k];
                    const double *q = m->vertex + 3 * (size_t)wl->vertex[k + 1 < nv ? k + 1 : wl->start[c]];
                    A += 0.5 * (p[0] * q[1] - q[0] * p[1]);
                }
                wl->area[c] = A;
            }
        }
    wl->start[wl->nchain] = nv;
    (void)nedge;
done:
    free(e), free(next), free(nin), free(seen);
    if (rc != GF_OK)
        gf_waterline_free(wl);
    return rc;
}

/* ---------------------------------------------------------------- lid by Gmsh */

/* point-in-polygon (crossing number) for the closed chain c */
static int inside(const gf_mesh *m, const gf_waterline *wl, int c, double x, double y)
{
    int in = 0;
    const int s = wl->start[c], e = wl->start[c + 1];
    for (int k = s; k < e; k++) {
        const double *p = m->vertex + 3 * (size_t)wl->vertex[k];
        const double *q = m->vertex + 3 * (size_t)wl->vertex[k + 1 < e ? k + 1 : s];
        if ((p[1] > y) != (q[1] > y) && x < p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]))
            in = !in;
    }
    return in;
}

/* The waterplane inside the waterline `wl` of m as Gmsh geometry in the current model:
 * one curve loop per chain (the hull's own edges with one segment each; an open chain
 * closed along the symmetry plane(s)) and one plane surface per outer boundary (positive
 * area or open chain) with the holes inside it. Returns 1 if Gmsh failed. */
static int lid_geometry(const gf_mesh *m, const gf_waterline *wl, double size, double tol)
{
    int ierr = 0;
    int *loop_tag = malloc(sizeof(int) * ((size_t)wl->nchain + 1));
    int *lines = malloc(sizeof(int) * ((size_t)wl->start[wl->nchain] + 4));
    int fail = loop_tag == NULL || lines == NULL;
    for (int c = 0; !fail && c < wl->nchain; c++) {
        const int s = wl->start[c], e = wl->start[c + 1];
        int npts = e - s, first = -1, prev = -1, nl = 0;
        for (int k = 0; k < npts; k++) {
            const double *p = m->vertex + 3 * (size_t)wl->vertex[s + k];
            int t = gmshModelGeoAddPoint(p[0], p[1], 0.0, size, -1, &ierr);
            if (k == 0)
                first = t;
            else {
                int l = gmshModelGeoAddLine(prev, t, -1, &ierr);
                gmshModelGeoMeshSetTransfiniteCurve(l, 2, "Progression", 1.0, &ierr); /* the hull's own edge */
                lines[nl++] = l;
            }
            prev = t;
        }
        if (wl->closed[c]) {
            int l = gmshModelGeoAddLine(prev, first, -1, &ierr);
            gmshModelGeoMeshSetTransfiniteCurve(l, 2, "Progression", 1.0, &ierr);
            lines[nl++] = l;
        } else {
            /* close along the symmetry plane(s): end -> (origin corner if the ends lie on different planes) -> start */
            const double *a = m->vertex + 3 * (size_t)wl->vertex[s], *b = m->vertex + 3 * (size_t)wl->vertex[e - 1];
            const int a_y = fabs(a[1]) <= tol, b_y = fabs(b[1]) <= tol;
            if (m->symmetry == GF_SYM_XY && a_y != b_y) {
                int o = gmshModelGeoAddPoint(0.0, 0.0, 0.0, size, -1, &ierr);
                lines[nl++] = gmshModelGeoAddLine(prev, o, -1, &ierr);
                lines[nl++] = gmshModelGeoAddLine(o, first, -1, &ierr);
            } else {
                lines[nl++] = gmshModelGeoAddLine(prev, first, -1, &ierr);
            }
        }
        loop_tag[c] = gmshModelGeoAddCurveLoop(lines, (size_t)nl, -1, 0, &ierr);
        fail |= ierr != 0;
    }
    int *wires = malloc(sizeof(int) * ((size_t)wl->nchain + 1));
    fail |= wires == NULL;
    for (int c = 0; !fail && c < wl->nchain; c++) {
        if (wl->closed[c] && wl->area[c] < 0)
            continue;
        int nwire = 0;
        wires[nwire++] = loop_tag[c];
        for (int h = 0; h < wl->nchain; h++)
            if (wl->closed[h] && wl->area[h] < 0 && wl->closed[c]) {
                const double *p = m->vertex + 3 * (size_t)wl->vertex[wl->start[h]];
                if (inside(m, wl, c, p[0], p[1]))
                    wires[nwire++] = loop_tag[h];
            }
        gmshModelGeoAddPlaneSurface(wires, (size_t)nwire, -1, &ierr);
        fail |= ierr != 0;
    }
    free(wires), free(lines), free(loop_tag);
    return fail;
}

/* m with the triangles and quads of the current Gmsh mesh appended as GF_PART_LID panels
 * on z = 0 (their nodes as new vertices, not yet merged with the waterline's), in *out.
 * Returns 1 if Gmsh gave no mesh or memory ran out. */
static int lid_append_panels(const gf_mesh *m, gf_mesh **out, gf_error *err)
{
    int ierr = 0, fail;
    size_t *ntag = NULL, nntag = 0, ncoord = 0, npar = 0;
    double *coord = NULL, *par = NULL;
    size_t *et[2] = {NULL, NULL}, net[2] = {0, 0}, *en[2] = {NULL, NULL}, nen[2] = {0, 0};
    gmshModelMeshGetNodes(&ntag, &nntag, &coord, &ncoord, &par, &npar, -1, -1, 0, 0, &ierr);
    for (int k = 0; k < 2; k++)
        gmshModelMeshGetElementsByType(k == 0 ? 2 : 3, &et[k], &net[k], &en[k], &nen[k], -1, 0, 1, &ierr);
    fail = ierr != 0 || nntag == 0 || net[0] + net[1] == 0;
    gf_mesh *r = NULL;
    if (!fail) {
        size_t maxtag = 0;
        for (size_t i = 0; i < nntag; i++)
            maxtag = ntag[i] > maxtag ? ntag[i] : maxtag;
        int *map = malloc(sizeof(int) * (maxtag + 1));
        r = gf_mesh_alloc(m->nvertex + (int)nntag, m->npanel + (int)(net[0] + net[1]), err);
        if (map && r) {
            memcpy(r->vertex, m->vertex, sizeof(double) * 3 * (size_t)m->nvertex);
            memcpy(r->panel, m->panel, sizeof(int) * 4 * (size_t)m->npanel);
            memcpy(r->part, m->part, sizeof(int) * (size_t)m->npanel);
            for (size_t i = 0; i < nntag; i++) {
                map[ntag[i]] = m->nvertex + (int)i;
                double *v = r->vertex + 3 * ((size_t)m->nvertex + i);
                v[0] = coord[3 * i], v[1] = coord[3 * i + 1], v[2] = 0.0;
            }
            int np = m->npanel;
            for (int k = 0; k < 2; k++) {
                const int nn = k == 0 ? 3 : 4;
                for (size_t q = 0; q < net[k]; q++, np++) {
                    for (int j = 0; j < nn; j++)
                        r->panel[4 * (size_t)np + j] = map[en[k][nn * q + (size_t)j]];
                    r->part[np] = GF_PART_LID;
                }
            }
            r->symmetry = m->symmetry;
            snprintf(r->name, sizeof r->name, "%s + lid", m->name);
        } else {
            fail = 1;
        }
        free(map);
    }
    gmshFree(ntag), gmshFree(coord), gmshFree(par);
    for (int k = 0; k < 2; k++)
        gmshFree(et[k]), gmshFree(en[k]);
    *out = r;
    return fail;
}

int gf_mesh_add_lid(const gf_mesh *m, double size, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    if (!(size > 0) || !isfinite(size))
        return GF_ERROR(err, GF_EINVAL, "lid: panel size must be positive (got %g)", size);
    for (int i = 0; i < m->npanel; i++)
        if (m->part[i] == GF_PART_LID)
            return GF_ERROR(err, GF_EINVAL, "mesh %s already has lid panels (panel %d)", m->name, i + 1);
    gf_waterline wl;
    int rc = gf_mesh_waterline(m, &wl, err);
    if (rc != GF_OK)
        return rc;
    if (wl.nchain == 0) {
        gf_waterline_free(&wl);
        return GF_ERROR(err, GF_EINVAL, "mesh %s has no waterline (a submerged body needs no lid)", m->name);
    }
    const double tol = 1e-9 * gf_mesh_length_scale(m);
    int ierr = 0;
    gf_cad_session session;
    if ((rc = gf_cad_session_begin(&session, "gyroflume_lid", err)) != GF_OK) {
        gf_waterline_free(&wl);
        return rc;
    }
    gmshOptionSetNumber("Mesh.RecombineAll", 1, &ierr);
    gmshOptionSetNumber("Mesh.Algorithm", 6, &ierr); /* frontal-Delaunay, then recombined into quads (4.8's algorithm 8 crashes here) */
    gmshOptionSetNumber("Mesh.MeshSizeMax", size, &ierr);
    gmshOptionSetNumber("Mesh.MeshSizeExtendFromBoundary", 0, &ierr);
    int fail = lid_geometry(m, &wl, size, tol);
    if (!fail) {
        gmshModelGeoSynchronize(&ierr);
        gmshModelMeshGenerate(2, &ierr);
        fail = ierr != 0;
    }
    gf_mesh *r = NULL;
    if (!fail)
        fail = lid_append_panels(m, &r, err);
    gf_cad_session_end(&session);
    gf_waterline_free(&wl);
    if (fail) {
        gf_mesh_free(&r);
        return err && err->code ? err->code : GF_ERROR(err, GF_ELIB, "lid: Gmsh could not mesh the waterplane of %s", m->name);
    }
    /* share the waterline vertices, and give every lid panel the normal +z */
    if ((rc = gf_mesh_merge_vertices(r, tol, err)) != GF_OK) {
        gf_mesh_free(&r);
        return rc;
    }
    for (int i = m->npanel; i < r->npanel; i++)
        if (r->normal[3 * (size_t)i + 2] < 0)
            gf_mesh_flip_panel(r, i);
    *out = r;
    return GF_OK;
}
