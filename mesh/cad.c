/* CAD solid -> cut at the waterplane -> quad-dominant panel mesh (Gmsh OpenCASCADE).
 * See mesh/cad.h. */
#include "mesh/cad.h"

#include <omp.h>

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gmshc.h>

/* ---- Gmsh error handling ------------------------------------------------------- */

/* Turn a non-zero Gmsh ierr into GF_ELIB with Gmsh's last message. */
int gf_cad_check(int ierr, const char *what, gf_error *err)
{
    if (ierr == 0)
        return GF_OK;
    char *msg = NULL;
    int ierr2 = 0;
    gmshLoggerGetLastError(&msg, &ierr2);
    int rc = GF_ERROR(err, GF_ELIB, "Gmsh failed in %s: %s", what,
                      (ierr2 == 0 && msg != NULL && msg[0] != '\0') ? msg : "(no message)");
    if (msg != NULL)
        gmshFree(msg);
    return rc;
}

void gf_cad_free_map(int **map, size_t *map_n, size_t map_nn)
{
    for (size_t j = 0; j < map_nn; j++)
        gmshFree(map[j]);
    if (map)
        gmshFree(map);
    if (map_n)
        gmshFree(map_n);
}

/* Point stdout at stderr for the session (see gf_cad_session in mesh/cad.h). */
static void stdout_to_stderr(gf_cad_session *session)
{
    fflush(stdout);
    session->saved_stdout = dup(STDOUT_FILENO);
    if (session->saved_stdout >= 0 && dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
        close(session->saved_stdout);
        session->saved_stdout = -1;
    }
}

static void stdout_restore(gf_cad_session *session)
{
    if (session->saved_stdout < 0)
        return;
    fflush(stdout);
    dup2(session->saved_stdout, STDOUT_FILENO);
    close(session->saved_stdout);
    session->saved_stdout = -1;
}

int gf_cad_session_begin(gf_cad_session *session, const char *model, gf_error *err)
{
    session->omp_threads = omp_get_max_threads();
    stdout_to_stderr(session);
    int ierr = 0;
    gmshInitialize(0, NULL, 0, &ierr);
    if (ierr != 0) {
        omp_set_num_threads(session->omp_threads);
        stdout_restore(session);
        return GF_ERROR(err, GF_ELIB, "Gmsh could not be initialised");
    }
    gmshOptionSetNumber("General.Terminal", 0, &ierr);
    gmshOptionSetNumber("General.Verbosity", 0, &ierr);
    /* STEP and IGES carry their units; ask OpenCASCADE for metres. */
    gmshOptionSetString("Geometry.OCCTargetUnit", "M", &ierr);
    ierr = 0;
    gmshModelAdd(model, &ierr);
    int rc = gf_cad_check(ierr, "creating a model", err);
    if (rc != GF_OK)
        gf_cad_session_end(session); /* a failed begin leaves nothing to end */
    return rc;
}

void gf_cad_session_end(gf_cad_session *session)
{
    int ierr = 0;
    gmshFinalize(&ierr);
    omp_set_num_threads(session->omp_threads);
    stdout_restore(session);
}

/* ---- Orientation --------------------------------------------------------------- */

typedef struct edge_use {
    int a, b;  /* vertex indices, a < b */
    int panel; /* panel using the edge */
    int dir;   /* 1 if the panel runs a -> b, 0 if b -> a */
} edge_use;

static int edge_cmp(const void *pa, const void *pb)
{
    const edge_use *x = pa, *y = pb;
    if (x->a != y->a)
        return x->a < y->a ? -1 : 1;
    if (x->b != y->b)
        return x->b < y->b ? -1 : 1;
    return x->panel < y->panel ? -1 : (x->panel > y->panel);
}

static void flip_panel(gf_mesh *m, int i)
{
    int *p = m->panel + 4 * (size_t)i;
    if (p[3] < 0) {
        int t = p[1];
        p[1] = p[2];
        p[2] = t;
    } else {
        int t = p[1];
        p[1] = p[3];
        p[3] = t;
    }
}

/* 6 x signed volume contributed by panel i (fan of triangles from vertex 0): the
 * divergence theorem with F = x / 3, V = (1/6) sum p0 . (p1 x p2). */
static double panel_volume6(const gf_mesh *m, int i)
{
    const int nv = gf_mesh_panel_nvertex(m, i);
    const double *p0 = m->vertex + 3 * (size_t)m->panel[4 * i];
    double v = 0.0;
    for (int k = 1; k + 1 < nv; k++) {
        const double *p1 = m->vertex + 3 * (size_t)m->panel[4 * i + k];
        const double *p2 = m->vertex + 3 * (size_t)m->panel[4 * i + k + 1];
        v += p0[0] * (p1[1] * p2[2] - p1[2] * p2[1]) + p0[1] * (p1[2] * p2[0] - p1[0] * p2[2]) +
             p0[2] * (p1[0] * p2[1] - p1[1] * p2[0]);
    }
    return v;
}

int gf_cad_orient_outward(gf_mesh *m, gf_error *err)
{
    const int np = m->npanel;
    size_t ne = 0;
    for (int i = 0; i < np; i++)
        ne += (size_t)gf_mesh_panel_nvertex(m, i);
    edge_use *e = gf_malloc(ne, sizeof *e, err);
    int *nbr_start = gf_calloc((size_t)np + 1, sizeof(int), err);
    int *nbr = gf_malloc(ne, sizeof(int), err);
    int *nbr_same = gf_malloc(ne, sizeof(int), err);
    int *flip = gf_malloc((size_t)np, sizeof(int), err);
    int *comp = gf_malloc((size_t)np, sizeof(int), err);
    int *queue = gf_malloc((size_t)np, sizeof(int), err);
    int *fill = gf_calloc((size_t)np, sizeof(int), err);
    int rc = GF_OK;
    if (!e || !nbr_start || !nbr || !nbr_same || !flip || !comp || !queue || !fill) {
        rc = err ? err->code : GF_ENOMEM;
        goto done;
    }
    size_t k = 0;
    for (int i = 0; i < np; i++) {
        const int nv = gf_mesh_panel_nvertex(m, i);
        for (int j = 0; j < nv; j++) {
            int u = m->panel[4 * i + j], w = m->panel[4 * i + (j + 1) % nv];
            if (u < 0 || u >= m->nvertex || w < 0 || w >= m->nvertex || u == w) {
                rc = GF_ERROR(err, GF_EINVAL, "panel %d: bad or repeated vertex index (%d, %d)", i + 1, u, w);
                goto done;
            }
            e[k].a = u < w ? u : w;
            e[k].b = u < w ? w : u;
            e[k].panel = i;
            e[k].dir = u < w;
            k++;
        }
    }
    qsort(e, ne, sizeof *e, edge_cmp);
    /* Every edge of a closed manifold surface is used by exactly two panels. */
    for (size_t g = 0; g < ne;) {
        size_t h = g + 1;
        while (h < ne && e[h].a == e[g].a && e[h].b == e[g].b)
            h++;
        if (h - g != 2) {
            const double *x = m->vertex + 3 * (size_t)e[g].a, *y = m->vertex + 3 * (size_t)e[g].b;
            rc = GF_ERROR(err, GF_ENUMERIC,
                          "surface is not closed: the edge (%.4g, %.4g, %.4g)-(%.4g, %.4g, %.4g) of panel %d "
                          "belongs to %d panel(s), expected 2",
                          x[0], x[1], x[2], y[0], y[1], y[2], e[g].panel + 1, (int)(h - g));
            goto done;
        }
        nbr_start[e[g].panel + 1]++;
        nbr_start[e[g + 1].panel + 1]++;
        g = h;
    }
    for (int i = 0; i < np; i++)
        nbr_start[i + 1] += nbr_start[i];
    for (size_t g = 0; g < ne; g += 2) {
        int p = e[g].panel, q = e[g + 1].panel, same = e[g].dir == e[g + 1].dir;
        nbr[nbr_start[p] + fill[p]] = q;
        nbr_same[nbr_start[p] + fill[p]++] = same;
        nbr[nbr_start[q] + fill[q]] = p;
        nbr_same[nbr_start[q] + fill[q]++] = same;
    }
    /* Breadth-first propagation: a neighbour running the shared edge the same way must flip. */
    for (int i = 0; i < np; i++)
        comp[i] = -1;
    int ncomp = 0;
    for (int s = 0; s < np; s++) {
        if (comp[s] >= 0)
            continue;
        int head = 0, tail = 0;
        queue[tail++] = s;
        comp[s] = ncomp;
        flip[s] = 0;
        while (head < tail) {
            int p = queue[head++];
            for (int j = nbr_start[p]; j < nbr_start[p + 1]; j++) {
                int q = nbr[j], want = flip[p] ^ nbr_same[j];
                if (comp[q] < 0) {
                    comp[q] = ncomp;
                    flip[q] = want;
                    queue[tail++] = q;
                } else if (flip[q] != want) {
                    rc = GF_ERROR(err, GF_ENUMERIC, "surface is not orientable near panels %d and %d", p + 1,
                                  q + 1);
                    goto done;
                }
            }
        }
        ncomp++;
    }
    for (int i = 0; i < np; i++)
        if (flip[i])
            flip_panel(m, i);
    /* Outward: each closed component must enclose a positive volume. */
    double *vol = gf_calloc((size_t)ncomp, sizeof(double), err);
    if (vol == NULL) {
        rc = err ? err->code : GF_ENOMEM;
        goto done;
    }
    for (int i = 0; i < np; i++)
        vol[comp[i]] += panel_volume6(m, i);
    for (int i = 0; i < np; i++)
        if (vol[comp[i]] < 0)
            flip_panel(m, i);
    free(vol);
    rc = gf_mesh_update_geometry(m, err);
done:
    free(e);
    free(nbr_start);
    free(nbr);
    free(nbr_same);
    free(flip);
    free(comp);
    free(queue);
    free(fill);
    return rc;
}

/* ---- Sizes and parts per CAD face ------------------------------------------------ */

typedef struct size_table {
    int maxtag[3];   /* largest tag per dimension 0, 1, 2 */
    double *size[3]; /* [maxtag+1] panel size per entity (0 = unset) */
    double fallback; /* global size */
    int nsample;     /* points sampled along the curves of refined faces */
    double *sample;  /* [nsample][4] x, y, z (m) and the panel size there (m) */
} size_table;

static double size_callback(int dim, int tag, double x, double y, double z, void *data)
{
    const size_table *t = data;
    double h = t->fallback;
    if (dim >= 0 && dim <= 2 && tag >= 0 && tag <= t->maxtag[dim] && t->size[dim][tag] > 0)
        h = t->size[dim][tag];
    for (int i = 0; i < t->nsample; i++) {
        const double *s = t->sample + 4 * (size_t)i;
        if (s[3] >= h)
            continue;
        double dx = x - s[0], dy = y - s[1], dz = z - s[2], r2 = dx * dx + dy * dy + dz * dz;
        double reach = (h - s[3]) / GF_CAD_GRADING;
        if (r2 < reach * reach)
            h = s[3] + GF_CAD_GRADING * sqrt(r2);
    }
    return h;
}

/* Room for n more samples in t->sample (capacity *cap samples). */
static int reserve_samples(size_table *t, int *cap, int n, gf_error *err)
{
    if (t->nsample + n <= *cap)
        return GF_OK;
    int nc = 2 * (t->nsample + n);
    double *g = realloc(t->sample, sizeof(double) * 4 * (size_t)nc);
    if (g == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for %d size samples", nc);
    t->sample = g, *cap = nc;
    return GF_OK;
}

/* Sample curve `tag` every ~h/2 into t->sample with size h. */
static int sample_curve(size_table *t, int *cap, int tag, double h, gf_error *err)
{
    int ierr = 0;
    double *lo = NULL, *hi = NULL, *xyz = NULL;
    size_t nlo = 0, nhi = 0, nxyz = 0;
    gmshModelGetParametrizationBounds(1, tag, &lo, &nlo, &hi, &nhi, &ierr);
    if (ierr || nlo < 1 || nhi < 1) {
        if (lo) gmshFree(lo);
        if (hi) gmshFree(hi);
        return GF_OK; /* a curve without parametrisation (degenerate): nothing to sample */
    }
    enum { NPROBE = 33 };
    double par[NPROBE];
    for (int k = 0; k < NPROBE; k++)
        par[k] = lo[0] + (hi[0] - lo[0]) * k / (NPROBE - 1);
    gmshModelGetValue(1, tag, par, NPROBE, &xyz, &nxyz, &ierr);
    double len = 0;
    for (int k = 1; k < NPROBE && !ierr && nxyz == 3 * NPROBE; k++)
        len += sqrt(pow(xyz[3 * k] - xyz[3 * k - 3], 2) + pow(xyz[3 * k + 1] - xyz[3 * k - 2], 2) +
                    pow(xyz[3 * k + 2] - xyz[3 * k - 1], 2));
    if (xyz) gmshFree(xyz);
    xyz = NULL;
    int n = (int)fmin(20000.0, ceil(2.0 * len / h)) + 1;
    double *p = malloc(sizeof(double) * (size_t)n);
    int rc = GF_OK;
    if (p == NULL)
        rc = GF_ERROR(err, GF_ENOMEM, "no memory to sample curve %d", tag);
    else {
        for (int k = 0; k < n; k++)
            p[k] = lo[0] + (hi[0] - lo[0]) * (n > 1 ? (double)k / (n - 1) : 0.5);
        gmshModelGetValue(1, tag, p, (size_t)n, &xyz, &nxyz, &ierr);
        if (ierr == 0 && nxyz == 3 * (size_t)n) {
            rc = reserve_samples(t, cap, n, err);
            for (int k = 0; k < n && rc == GF_OK; k++) {
                double *s = t->sample + 4 * (size_t)t->nsample++;
                s[0] = xyz[3 * k], s[1] = xyz[3 * k + 1], s[2] = xyz[3 * k + 2], s[3] = h;
            }
        }
    }
    free(p);
    if (xyz) gmshFree(xyz);
    gmshFree(lo);
    gmshFree(hi);
    return rc;
}

static int box_contains(const double *outer, const double *inner, double tol)
{
    for (int c = 0; c < 3; c++)
        if (inner[c] < outer[c] - tol || inner[c + 3] > outer[c + 3] + tol)
            return 0;
    return 1;
}

static double box_volume(const double *b)
{
    return (b[3] - b[0]) * (b[4] - b[1]) * (b[5] - b[2]);
}

static void gfree_dimtags(int *p)
{
    if (p != NULL)
        gmshFree(p);
}

/* ---- Seams across thin faces ------------------------------------------------------ */

/* Recombining with Blossom, Gmsh gives every curve an even number of segments (Gmsh 4.8,
 * meshGEdge: an odd number of nodes whenever Mesh.RecombineAll is set, so that every face's
 * boundary is even and the face can be all quads), so a curve shorter than its panel size
 * gets two segments and a node in its middle. The seam of a revolved face runs across it:
 * on a face much narrower than its panels that node sits in the middle of the face's width,
 * a fraction of the panel size from both long sides, and the frontal mesher has to join it
 * to them. Where the two long sides of such a face also carry different counts (the Kort
 * nozzle's nose: two torus faces 5.4 and 5.8 cm wide under 0.3-0.35 m panels, long circles of
 * 24 and 22 segments at 0.35 m), it puts nodes at the midpoints of those joins: panels of no
 * area in the face's parameter plane (aspect 27.6-32) that cross their neighbours in space
 * (mesh check: intersection) on the whole tug at 0.3 and 0.35 m. Such a seam gets one segment
 * instead: a transfinite curve of two nodes, which the parity rule leaves alone, and the
 * band across the face is joined side to side. Only seams: a seam bounds its one face twice,
 * so the face's boundary stays even. One segment on the other short curves of thin faces
 * (the stem's 0.15 m waterline edge, the bilge keels' ends) would leave faces with an odd
 * boundary, which Blossom cannot make all quads (the lid of the half tug at 0.5 m would have
 * 563 quads and 197 triangles instead of 655 and 2). A half body has no seam on these faces
 * (they are cut on y = 0, and their cut edges also bound the cut faces that are meshed and
 * dropped), so the rule does not touch its meshes. "Thin" is a mean width under half the face's panel size and a
 * seam under half the local size (Gmsh's halves of it under a quarter of a panel). The long
 * sides keep Gmsh's own counts and spacing (graded where the blade tips' size points reach
 * them). */

/* Mean width of a face of area `area` bounded by curves of total length `perimeter` (a seam
 * counted twice): 2 area / perimeter, the width of a strip (exact for an annulus, w l / (l + w)
 * for an l x w rectangle). */
static double face_mean_width(double area, double perimeter)
{
    return perimeter > 0 ? 2.0 * area / perimeter : 0.0;
}

/* The finest panel size the size field asks for along curve `tag` (NPROBE points). */
static double curve_min_size(const size_table *st, int tag, int *ierr)
{
    enum { NPROBE = 9 };
    double *lo = NULL, *hi = NULL, *xyz = NULL, par[NPROBE], h = st->fallback;
    size_t nlo = 0, nhi = 0, nxyz = 0;
    gmshModelGetParametrizationBounds(1, tag, &lo, &nlo, &hi, &nhi, ierr);
    if (*ierr == 0 && nlo == 1 && nhi == 1) {
        for (int k = 0; k < NPROBE; k++)
            par[k] = lo[0] + (hi[0] - lo[0]) * k / (NPROBE - 1);
        gmshModelGetValue(1, tag, par, NPROBE, &xyz, &nxyz, ierr);
        for (int k = 0; k < NPROBE && *ierr == 0 && nxyz == 3 * NPROBE; k++)
            h = fmin(h, size_callback(1, tag, xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2], (void *)st));
    }
    if (lo) gmshFree(lo);
    if (hi) gmshFree(hi);
    if (xyz) gmshFree(xyz);
    return h;
}

/* One segment on the seam of every face narrower than half its panel size, where the seam
 * is open and shorter than half its local panel size (see above). */
static int one_segment_on_thin_seams(const size_table *st, const int *surf, size_t nsurf, gf_error *err)
{
    int ierr = 0;
    for (size_t i = 0; i < nsurf && ierr == 0; i++) {
        int face[2] = {2, surf[i]}, *bnd = NULL;
        size_t nbnd = 0;
        gmshModelGetBoundary(face, 2, &bnd, &nbnd, 0, 0, 0, &ierr);
        double area = 0, perimeter = 0, h = st->size[2][surf[i]] > 0 ? st->size[2][surf[i]] : st->fallback;
        gmshModelOccGetMass(2, surf[i], &area, &ierr);
        for (size_t j = 0; j + 1 < nbnd && ierr == 0; j += 2) {
            double len = 0;
            gmshModelOccGetMass(1, abs(bnd[j + 1]), &len, &ierr);
            perimeter += len;
        }
        const int thin = ierr == 0 && face_mean_width(area, perimeter) < 0.5 * h;
        for (size_t j = 0; thin && j + 1 < nbnd && ierr == 0; j += 2) {
            /* a seam: the curve bounds the face twice; taken at its first entry */
            const int c = abs(bnd[j + 1]);
            int before = 0, after = 0;
            for (size_t k = 0; k + 1 < nbnd; k += 2)
                if (abs(bnd[k + 1]) == c)
                    before += k < j, after += k > j;
            if (before != 0 || after != 1)
                continue;
            int curve[2] = {1, c}, *ends = NULL;
            size_t nends = 0;
            double len = 0;
            gmshModelGetBoundary(curve, 2, &ends, &nends, 0, 0, 0, &ierr);
            const int open = ierr == 0 && nends == 4 && ends[1] != ends[3];
            gfree_dimtags(ends);
            if (open)
                gmshModelOccGetMass(1, c, &len, &ierr);
            if (open && ierr == 0 && len < 0.5 * curve_min_size(st, c, &ierr) && ierr == 0)
                gmshModelMeshSetTransfiniteCurve(c, 2, "Progression", 1.0, &ierr);
        }
        gfree_dimtags(bnd);
    }
    return gf_cad_check(ierr, "giving the seams across thin faces one segment", err);
}

/* ---- The pipeline -------------------------------------------------------------- */

/* Step 1: cut every solid that reaches above z = 0 there, keeping z <= 0 (cutting the
 * solids one by one is much cheaper for OpenCASCADE than cutting the fused body). Returns
 * the (dim, tag) pairs of the pieces in *pieces (caller frees) and the solids' overall
 * bounding box in bb. */
static int cut_at_waterplane(const int *volume, int nvolume, double bb[6], int **pieces, size_t *npieces,
                             gf_error *err)
{
    int ierr = 0, rc = GF_OK;
    for (int c = 0; c < 3; c++)
        bb[c] = DBL_MAX, bb[c + 3] = -DBL_MAX;
    double *vb = gf_malloc((size_t)nvolume * 6, sizeof(double), err);
    size_t cap = 2 * (size_t)nvolume + 2, ncur = 0;
    int *cur = gf_malloc(cap, sizeof(int), err);
    if (!vb || !cur) {
        free(vb);
        free(cur);
        return err ? err->code : GF_ENOMEM;
    }
    for (int i = 0; i < nvolume && rc == GF_OK; i++) {
        double *b = vb + 6 * i;
        gmshModelOccGetBoundingBox(3, volume[i], b, b + 1, b + 2, b + 3, b + 4, b + 5, &ierr);
        rc = gf_cad_check(ierr, "bounding a solid", err);
        for (int c = 0; c < 3; c++)
            bb[c] = fmin(bb[c], b[c]), bb[c + 3] = fmax(bb[c + 3], b[c + 3]);
    }
    if (rc == GF_OK && !(bb[2] < 0))
        rc = GF_ERROR(err, GF_EINVAL, "the body lies above the waterplane z = 0 (lowest point z = %g m)", bb[2]);
    int box = -1;
    if (rc == GF_OK && bb[5] > 0) {
        const double mg = 1.0 + 0.1 * fmax(bb[3] - bb[0], bb[4] - bb[1]);
        box = gmshModelOccAddBox(bb[0] - mg, bb[1] - mg, 0.0, bb[3] - bb[0] + 2 * mg, bb[4] - bb[1] + 2 * mg,
                                 bb[5] + mg, -1, &ierr);
        rc = gf_cad_check(ierr, "adding the cutting box", err);
    }
    for (int i = 0; i < nvolume && rc == GF_OK; i++) {
        if (vb[6 * i + 5] <= 0 || box < 0) {
            cur[ncur++] = 3, cur[ncur++] = volume[i];
            continue;
        }
        int obj[2] = {3, volume[i]}, tool[2] = {3, box};
        int *res = NULL, **map = NULL;
        size_t nres = 0, *map_n = NULL, map_nn = 0;
        gmshModelOccCut(obj, 2, tool, 2, &res, &nres, &map, &map_n, &map_nn, -1, 1, 0, &ierr);
        gf_cad_free_map(map, map_n, map_nn);
        rc = gf_cad_check(ierr, "cutting at the waterplane", err);
        for (size_t j = 0; j + 1 < nres && rc == GF_OK; j += 2) {
            if (res[j] != 3)
                continue;
            if (ncur + 2 > cap) {
                int *grow = realloc(cur, sizeof(int) * (ncur + 2 * nres + 2));
                if (grow == NULL) {
                    rc = GF_ERROR(err, GF_ENOMEM, "no memory for the cut solids");
                    break;
                }
                cur = grow, cap = ncur + 2 * nres + 2;
            }
            cur[ncur++] = 3, cur[ncur++] = res[j + 1];
        }
        gfree_dimtags(res);
    }
    free(vb);
    if (box >= 0) {
        int dt[2] = {3, box};
        gmshModelOccRemove(dt, 2, 1, &ierr);
    }
    if (rc == GF_OK && ncur == 0)
        rc = GF_ERROR(err, GF_EINVAL, "nothing of the body lies below the waterplane");
    if (rc != GF_OK) {
        free(cur);
        return rc;
    }
    *pieces = cur, *npieces = ncur;
    return GF_OK;
}

/* Step 2: fuse the pieces (npieces / 2 of them, npieces > 2) into one body. */
static int fuse_pieces(int *pieces, size_t npieces, gf_error *err)
{
    int ierr = 0, *res = NULL, **map = NULL;
    size_t nres = 0, *map_n = NULL, map_nn = 0;
    gmshModelOccFuse(pieces, 2, pieces + 2, npieces - 2, &res, &nres, &map, &map_n, &map_nn, -1, 1, 1, &ierr);
    gf_cad_free_map(map, map_n, map_nn);
    gfree_dimtags(res);
    return gf_cad_check(ierr, "fusing the solids", err);
}

/* Drop loose faces (bounding no solid, e.g. construction faces) so that only the body's
 * boundary is meshed; their curves and points go with them when unused. */
static int drop_loose_faces(gf_error *err)
{
    int ierr = 0, *all = NULL, *vols = NULL, *bnd = NULL;
    size_t nall = 0, nvols = 0, nbnd = 0;
    gmshModelOccSynchronize(&ierr);
    gmshModelGetEntities(&vols, &nvols, 3, &ierr);
    if (nvols > 0)
        gmshModelGetBoundary(vols, nvols, &bnd, &nbnd, 0, 0, 0, &ierr);
    if (ierr == 0)
        gmshModelOccGetEntities(&all, &nall, 2, &ierr);
    for (size_t i = 0; i + 1 < nall && ierr == 0; i += 2) {
        int used = 0;
        for (size_t j = 0; j + 1 < nbnd && !used; j += 2)
            used = bnd[j] == 2 && abs(bnd[j + 1]) == all[i + 1];
        if (!used) {
            int one[2] = {2, all[i + 1]};
            gmshModelOccRemove(one, 2, 1, &ierr);
        }
    }
    gfree_dimtags(all);
    gfree_dimtags(vols);
    gfree_dimtags(bnd);
    return gf_cad_check(ierr, "removing loose faces", err);
}

/* The entities of the synchronised model: st->maxtag and the zeroed per-entity size
 * arrays st->size, the face tags *surf[0..*nsurf) and room for their parts *facepart.
 * The caller frees all of them, also on failure. */
static int list_entities(size_table *st, int **surf, int **facepart, size_t *nsurf, gf_error *err)
{
    int ierr = 0;
    for (int d = 0; d <= 2; d++) {
        int *dt = NULL;
        size_t n = 0;
        gmshModelGetEntities(&dt, &n, d, &ierr);
        for (size_t i = 0; i + 1 < n; i += 2)
            if (dt[i + 1] > st->maxtag[d])
                st->maxtag[d] = dt[i + 1];
        if (d == 2) {
            *surf = gf_malloc(n / 2 + 1, sizeof(int), err);
            if (*surf)
                for (size_t i = 0; i + 1 < n; i += 2)
                    (*surf)[(*nsurf)++] = dt[i + 1];
        }
        gfree_dimtags(dt);
        st->size[d] = gf_calloc((size_t)st->maxtag[d] + 1, sizeof(double), err);
    }
    *facepart = gf_malloc(*nsurf + 1, sizeof(int), err);
    if (!*surf || !*facepart || !st->size[0] || !st->size[1] || !st->size[2])
        return err ? err->code : GF_ENOMEM;
    if (*nsurf == 0)
        return GF_ERROR(err, GF_EINVAL, "nothing of the body lies below the waterplane");
    return GF_OK;
}

/* Step 3a: part and panel size of every face. A plane face on z = 0 is the lid; any
 * other takes the part and size of the smallest refine box holding it (req->size and
 * req->default_part in none). bb is the bounding box of the solids. */
static int face_parts_and_sizes(const gf_cad_request *req, const double bb[6], const int *surf, size_t nsurf,
                                int *facepart, size_table *st, gf_error *err)
{
    int ierr = 0, rc = GF_OK;
    /* OpenCASCADE bounding boxes are enlarged by tolerances: 0.1 mm per metre of body. */
    const double ztol = 1e-4 * fmax(1.0, fmax(bb[3] - bb[0], bb[4] - bb[1]));
    for (size_t i = 0; i < nsurf; i++) {
        double b[6];
        gmshModelGetBoundingBox(2, surf[i], b, b + 1, b + 2, b + 3, b + 4, b + 5, &ierr);
        if ((rc = gf_cad_check(ierr, "bounding a face", err)))
            return rc;
        int part = req->default_part;
        double h = req->size, best = DBL_MAX;
        char type[64] = "";
        char *ty = NULL;
        gmshModelGetType(2, surf[i], &ty, &ierr);
        if (ty) {
            snprintf(type, sizeof type, "%s", ty);
            gmshFree(ty);
        }
        if (fabs(b[2]) <= ztol && fabs(b[5]) <= ztol && strcmp(type, "Plane") == 0) {
            part = GF_PART_LID;
        } else {
            for (int r = 0; r < req->nrefine; r++) {
                const double *rb = req->refine[r].box;
                double diag = sqrt((rb[3] - rb[0]) * (rb[3] - rb[0]) + (rb[4] - rb[1]) * (rb[4] - rb[1]) +
                                   (rb[5] - rb[2]) * (rb[5] - rb[2]));
                if (box_contains(rb, b, 1e-4 + 0.01 * diag) && box_volume(rb) < best) {
                    best = box_volume(rb);
                    part = req->refine[r].part;
                    h = fmin(req->size, req->refine[r].size);
                }
            }
        }
        facepart[i] = part;
        st->size[2][surf[i]] = h;
    }
    return GF_OK;
}

/* Step 3b: curves and points take the finest size of the faces they bound (req->size when
 * none is set); curves finer than req->size are sampled into st->sample, and the caller's
 * local size points join those samples (the size grows from them alike). */
static int edge_and_point_sizes(const gf_cad_request *req, size_table *st, gf_error *err)
{
    int ierr = 0, rc = GF_OK, sample_cap = 0;
    for (int d = 1; d >= 0; d--) {
        int *dt = NULL;
        size_t n = 0;
        gmshModelGetEntities(&dt, &n, d, &ierr);
        for (size_t i = 0; i + 1 < n; i += 2) {
            int *up = NULL, *down = NULL;
            size_t nup = 0, ndown = 0;
            gmshModelGetAdjacencies(d, dt[i + 1], &up, &nup, &down, &ndown, &ierr);
            double h = 0;
            for (size_t j = 0; j < nup; j++) {
                int t = up[j];
                double hj = (t >= 0 && t <= st->maxtag[d + 1]) ? st->size[d + 1][t] : 0;
                if (hj > 0 && (h == 0 || hj < h))
                    h = hj;
            }
            st->size[d][dt[i + 1]] = h > 0 ? h : req->size;
            if (d == 1 && h > 0 && h < req->size && rc == GF_OK)
                rc = sample_curve(st, &sample_cap, dt[i + 1], h, err);
            gfree_dimtags(up);
            gfree_dimtags(down);
        }
        gfree_dimtags(dt);
    }
    if (rc == GF_OK && req->npoint > 0 && (rc = reserve_samples(st, &sample_cap, req->npoint, err)) == GF_OK) {
        memcpy(st->sample + 4 * (size_t)st->nsample, req->point, sizeof(double) * 4 * (size_t)req->npoint);
        st->nsample += req->npoint;
    }
    return rc;
}

/* Step 4: mesh the surfaces, Frontal-Delaunay for quads, recombined (quads where
 * possible), with the panel sizes of st. The caller removes the size callback. */
static int generate_surface_mesh(const gf_cad_request *req, size_table *st, gf_error *err)
{
    int ierr = 0, rc;
    gmshOptionSetNumber("Mesh.MeshSizeFromPoints", 0, &ierr);
    gmshOptionSetNumber("Mesh.MeshSizeFromCurvature", 0, &ierr);
    gmshOptionSetNumber("Mesh.MeshSizeExtendFromBoundary", 0, &ierr); /* sizes from the callback alone */
    gmshOptionSetNumber("Mesh.MeshSizeMax", req->size, &ierr);
    gmshOptionSetNumber("Mesh.Algorithm", 6, &ierr);
    gmshOptionSetNumber("Mesh.RecombineAll", 1, &ierr);
    gmshOptionSetNumber("Mesh.RecombinationAlgorithm", 1, &ierr);
    gmshOptionSetNumber("Mesh.ElementOrder", 1, &ierr);
    gmshOptionSetNumber("Mesh.MaxNumThreads2D", 1, &ierr);
    ierr = 0;
    gmshModelMeshSetSizeCallback(size_callback, st, &ierr);
    if ((rc = gf_cad_check(ierr, "setting the size callback", err)))
        return rc;
    gmshModelMeshGenerate(2, &ierr);
    return gf_cad_check(ierr, "meshing the surface", err);
}

/* One pass over the elements of face `face`: with m == NULL, mark their nodes used
 * (vmap[node] = 0); otherwise write them as panels *ip, *ip + 1, ... of m (vertex numbers
 * vmap[node]) with part `part`. Advances *ip by the face's element count. */
static int face_elements(int face, int part, int *vmap, gf_mesh *m, size_t *ip, gf_error *err)
{
    int ierr = 0, rc = GF_OK, *types = NULL;
    size_t ntypes = 0, **etags = NULL, *etags_n = NULL, etags_nn = 0, **enodes = NULL, *enodes_n = NULL,
           enodes_nn = 0;
    gmshModelMeshGetElements(&types, &ntypes, &etags, &etags_n, &etags_nn, &enodes, &enodes_n, &enodes_nn, 2, face,
                             &ierr);
    rc = gf_cad_check(ierr, "reading the mesh elements", err);
    for (size_t t = 0; t < ntypes && rc == GF_OK; t++) {
        int nv = types[t] == 2 ? 3 : types[t] == 3 ? 4 : 0;
        if (nv == 0) {
            rc = GF_ERROR(err, GF_ELIB, "Gmsh produced element type %d on face %d (expected triangles or quads)",
                          types[t], face);
            break;
        }
        size_t ne = etags_n[t];
        for (size_t e = 0; e < ne; e++, (*ip)++) {
            if (m == NULL) {
                for (int k = 0; k < nv; k++)
                    vmap[enodes[t][nv * e + k]] = 0;
            } else {
                for (int k = 0; k < nv; k++)
                    m->panel[4 * *ip + k] = vmap[enodes[t][nv * e + k]];
                if (nv == 3)
                    m->panel[4 * *ip + 3] = -1;
                m->part[*ip] = part;
            }
        }
    }
    for (size_t t = 0; t < ntypes; t++) {
        gmshFree(etags[t]);
        gmshFree(enodes[t]);
    }
    if (types)
        gmshFree(types);
    if (etags)
        gmshFree(etags);
    if (enodes)
        gmshFree(enodes);
    if (etags_n)
        gmshFree(etags_n);
    if (enodes_n)
        gmshFree(enodes_n);
    return rc;
}

/* Step 5: the panel mesh of the faces surf[0..nsurf) (parts facepart): a first pass
 * counts the panels and numbers the nodes they use, the second fills the panels. */
static int read_panels(const int *surf, size_t nsurf, const int *facepart, gf_mesh **out, gf_error *err)
{
    int ierr = 0, rc, *vmap = NULL;
    size_t *ntag = NULL, nn = 0, nc = 0, npar = 0;
    double *coord = NULL, *par = NULL;
    gf_mesh *m = NULL;
    gmshModelMeshGetNodes(&ntag, &nn, &coord, &nc, &par, &npar, -1, -1, 0, 0, &ierr);
    if ((rc = gf_cad_check(ierr, "reading the mesh nodes", err)))
        goto done;
    size_t maxnode = 0;
    for (size_t i = 0; i < nn; i++)
        if (ntag[i] > maxnode)
            maxnode = ntag[i];
    vmap = gf_malloc(maxnode + 1, sizeof(int), err);
    if (!vmap) {
        rc = err ? err->code : GF_ENOMEM;
        goto done;
    }
    for (size_t i = 0; i <= maxnode; i++)
        vmap[i] = -1;
    size_t npanel = 0;
    for (size_t s = 0; s < nsurf && rc == GF_OK; s++)
        rc = face_elements(surf[s], facepart[s], vmap, NULL, &npanel, err);
    if (rc)
        goto done;
    int nvert = 0;
    for (size_t i = 0; i < nn; i++)
        if (vmap[ntag[i]] == 0)
            vmap[ntag[i]] = nvert++;
    if (npanel == 0 || npanel > (size_t)(1 << 30)) {
        rc = GF_ERROR(err, GF_ELIB, "Gmsh produced %zu surface elements", npanel);
        goto done;
    }
    m = gf_mesh_alloc(nvert, (int)npanel, err);
    if (m == NULL) {
        rc = err ? err->code : GF_ENOMEM;
        goto done;
    }
    for (size_t i = 0; i < nn; i++)
        if (vmap[ntag[i]] >= 0)
            memcpy(m->vertex + 3 * (size_t)vmap[ntag[i]], coord + 3 * i, 3 * sizeof(double));
    size_t ip = 0;
    for (size_t s = 0; s < nsurf && rc == GF_OK; s++)
        rc = face_elements(surf[s], facepart[s], vmap, m, &ip, err);
done:
    if (rc == GF_OK)
        *out = m;
    else
        gf_mesh_free(&m);
    if (ntag)
        gmshFree(ntag);
    if (coord)
        gmshFree(coord);
    if (par)
        gmshFree(par);
    free(vmap);
    return rc;
}

int gf_cad_mesh_solids(const int *volume, int nvolume, const gf_cad_request *req, gf_mesh **out,
                       gf_error *err)
{
    *out = NULL;
    if (nvolume < 1)
        return GF_ERROR(err, GF_EINVAL, "no solid to mesh");
    if (!(req->size > 0) || !isfinite(req->size))
        return GF_ERROR(err, GF_EINVAL, "panel size must be positive (got %g m)", req->size);

    double bb[6];
    int *pieces = NULL;
    size_t npieces = 0;
    int rc = cut_at_waterplane(volume, nvolume, bb, &pieces, &npieces, err);
    if (rc == GF_OK && npieces > 2)
        rc = fuse_pieces(pieces, npieces, err);
    free(pieces);
    if (rc == GF_OK)
        rc = drop_loose_faces(err);
    if (rc)
        return rc;
    int ierr = 0;
    gmshModelOccSynchronize(&ierr);
    if ((rc = gf_cad_check(ierr, "synchronising the model", err)))
        return rc;

    size_table st = {{0, 0, 0}, {NULL, NULL, NULL}, req->size, 0, NULL};
    int *surf = NULL, *facepart = NULL;
    size_t nsurf = 0;
    gf_mesh *m = NULL;
    rc = list_entities(&st, &surf, &facepart, &nsurf, err);
    if (rc == GF_OK)
        rc = face_parts_and_sizes(req, bb, surf, nsurf, facepart, &st, err);
    if (rc == GF_OK)
        rc = edge_and_point_sizes(req, &st, err);
    if (rc == GF_OK)
        rc = one_segment_on_thin_seams(&st, surf, nsurf, err);
    if (rc == GF_OK)
        rc = generate_surface_mesh(req, &st, err);
    if (rc == GF_OK)
        rc = read_panels(surf, nsurf, facepart, &m, err);
    if (rc == GF_OK) {
        m->symmetry = GF_SYM_NONE;
        rc = gf_cad_orient_outward(m, err);
    }
    if (rc == GF_OK)
        *out = m;
    else
        gf_mesh_free(&m);
    ierr = 0;
    gmshModelMeshRemoveSizeCallback(&ierr);
    free(surf);
    free(facepart);
    for (int d = 0; d < 3; d++)
        free(st.size[d]);
    free(st.sample);
    return rc;
}

/* ---- User CAD files -------------------------------------------------------------- */

static int has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), k = strlen(ext);
    if (n < k)
        return 0;
    for (size_t i = 0; i < k; i++)
        if (tolower((unsigned char)path[n - k + i]) != ext[i])
            return 0;
    return 1;
}

int gf_cad_mesh(const char *path, double size, double cut_z, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    if (!(size > 0) || !isfinite(size))
        return GF_ERROR(err, GF_EINVAL, "%s: panel size must be positive (got %g m)", path, size);
    if (!isfinite(cut_z))
        return GF_ERROR(err, GF_EINVAL, "%s: waterplane height must be finite", path);
    const char *format = NULL;
    if (has_extension(path, ".step") || has_extension(path, ".stp"))
        format = "step";
    else if (has_extension(path, ".iges") || has_extension(path, ".igs"))
        format = "iges";
    else if (has_extension(path, ".brep"))
        format = "brep";
    else
        return GF_ERROR(err, GF_EINVAL, "%s: unknown CAD format (expected .step, .stp, .iges, .igs or .brep)", path);
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return GF_ERROR(err, GF_EIO, "%s: cannot open the CAD file", path);
    /* Recognise the format by its header before OpenCASCADE reads it (its readers print
     * on stdout and say little about what is wrong). */
    char head[512] = "";
    size_t nh = fread(head, 1, sizeof head - 1, f);
    head[nh] = '\0';
    fclose(f);
    for (size_t i = 0; i < nh; i++)
        if (head[i] == '\0')
            head[i] = ' ';
    const char *expect = strcmp(format, "step") == 0   ? "ISO-10303-21"
                         : strcmp(format, "brep") == 0 ? "CASCADE Topology"
                                                       : NULL;
    if (expect != NULL && strstr(head, expect) == NULL)
        return GF_ERROR(err, GF_EPARSE, "%s: not a %s file (no \"%s\" header at line 1)", path,
                        strcmp(format, "step") == 0 ? "STEP" : "BREP", expect);
    if (expect == NULL && (nh < 73 || head[72] != 'S'))
        return GF_ERROR(err, GF_EPARSE, "%s: not an IGES file (line 1 lacks the 'S' section letter in column 73)",
                        path);

    gf_cad_session session;
    int rc = gf_cad_session_begin(&session, "gyroflume", err);
    if (rc)
        return rc;
    int ierr = 0, *dt = NULL, *vol = NULL;
    size_t n = 0;
    gmshModelOccImportShapes(path, &dt, &n, 1, format, &ierr);
    if ((rc = gf_cad_check(ierr, "importing the CAD file", err))) {
        gf_error_prefix(err, "%s", path);
        goto done;
    }
    int nvol = 0;
    vol = gf_malloc(n / 2 + 1, sizeof(int), err);
    if (vol == NULL) {
        rc = err ? err->code : GF_ENOMEM;
        goto done;
    }
    for (size_t i = 0; i + 1 < n; i += 2)
        if (dt[i] == 3)
            vol[nvol++] = dt[i + 1];
    if (nvol == 0) {
        rc = GF_ERROR(err, GF_EINVAL, "%s: the file holds no solid (only %zu lower-dimensional shapes)", path, n / 2);
        goto done;
    }
    if (cut_z != 0.0) {
        gmshModelOccTranslate(dt, n, 0.0, 0.0, -cut_z, &ierr);
        if ((rc = gf_cad_check(ierr, "moving the waterplane to z = 0", err)))
            goto done;
    }
    gf_cad_request req = {size, 0, NULL, GF_PART_HULL, 0, NULL};
    rc = gf_cad_mesh_solids(vol, nvol, &req, out, err);
    if (rc)
        gf_error_prefix(err, "%s", path);
    else
        snprintf((*out)->name, sizeof (*out)->name, "%s (size %g m, waterplane z = %g m)", path, size, cut_z);
done:
    if (dt)
        gmshFree(dt);
    free(vol);
    gf_cad_session_end(&session);
    return rc;
}
