/* HAMS panel files (.pnl; Liu 2019, HAMS's HullMesh.pnl and WaterplaneMesh.pnl):
 *
 *     --------------Hull Mesh File---------------
 *     # Number of Panels, Nodes, X-Symmetry and Y-Symmetry
 *          NPANEL      NNODE      ISX      ISY
 *     #Start Definition of Node Coordinates     ! node_number   x   y   z
 *     1   x y z          (NNODE lines, numbered from 1)
 *     #End Definition of Node Coordinates
 *     #Start Definition of Node Relations   ! panel_number number_of_vertices   Vertex IDs
 *     1   4   n1 n2 n3 n4   (NPANEL lines; 3 or 4 vertices)
 *     #End Definition of Node Relations
 *
 * Lines whose first word is not a number are titles and comments. Vertices run counter-
 * clockwise seen from the fluid (normal out of the body), as in GDF. HAMS's symmetry flags
 * (only a half or quarter stored) are not read: a file that sets them is refused. */
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh_io.h"
#include "mesh/mesh_io_internal.h"

/* The next token that is a number, skipping the rest of every line that starts with a word. */
static int next_number(gf_lexer *lx, double *v, const char *what, gf_error *err)
{
    for (;;) {
        if (!gf_lexer_next(lx))
            return GF_ERROR(err, GF_EPARSE, "%s:%d: unexpected end of file, expected %s", lx->path, lx->line, what);
        if (gf_parse_double(lx->tok, v))
            return GF_OK;
        if (lx->tok[0] != '#' && lx->tok[0] != '-' && lx->tok[0] != '!')
            return GF_ERROR(err, GF_EPARSE, "%s:%d: expected %s, got '%s'", lx->path, lx->tok_line, what, lx->tok);
        gf_lexer_skip_line(lx);
    }
}

static int next_int(gf_lexer *lx, long *v, long lo, long hi, const char *what, gf_error *err)
{
    double x;
    int rc = next_number(lx, &x, what, err);
    if (rc)
        return rc;
    if (x != (double)(long)x || x < (double)lo || x > (double)hi)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: expected %s (an integer from %ld to %ld), got '%s'", lx->path,
                        lx->tok_line, what, lo, hi, lx->tok);
    *v = (long)x;
    return GF_OK;
}

int gf_mesh_read_pnl(const char *path, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    gf_lexer lx;
    int rc = gf_lexer_open(&lx, path, err);
    if (rc != GF_OK)
        return rc;
    gf_mesh *m = NULL;
    long npanel, nnode, isx, isy;
    if ((rc = next_int(&lx, &npanel, 1, 100000000, "the number of panels", err)) ||
        (rc = next_int(&lx, &nnode, 3, 400000000, "the number of nodes", err)) ||
        (rc = next_int(&lx, &isx, 0, 1, "the X-symmetry flag", err)) ||
        (rc = next_int(&lx, &isy, 0, 1, "the Y-symmetry flag", err)))
        goto done;
    if (isx || isy) {
        rc = GF_ERROR(err, GF_EUNSUPPORTED,
                      "%s:%d: symmetry flags %ld %ld: HAMS half or quarter meshes are not read (give the whole body)",
                      path, lx.tok_line, isx, isy);
        goto done;
    }
    m = gf_mesh_alloc((int)nnode, (int)npanel, err);
    if (m == NULL) {
        rc = err->code;
        goto done;
    }
    for (long i = 0; i < nnode; i++) {
        long id;
        char what[64];
        snprintf(what, sizeof what, "node number %ld", i + 1);
        if ((rc = next_int(&lx, &id, i + 1, i + 1, what, err)))
            goto done;
        for (int c = 0; c < 3; c++) {
            snprintf(what, sizeof what, "%c of node %ld", "xyz"[c], i + 1);
            if ((rc = next_number(&lx, &m->vertex[3 * i + c], what, err)))
                goto done;
        }
    }
    for (long i = 0; i < npanel; i++) {
        long id, nv, v[4] = {0, 0, 0, 0};
        char what[80];
        snprintf(what, sizeof what, "panel number %ld", i + 1);
        if ((rc = next_int(&lx, &id, i + 1, i + 1, what, err)) ||
            (rc = next_int(&lx, &nv, 3, 4, "the number of vertices (3 or 4)", err)))
            goto done;
        for (int k = 0; k < nv; k++) {
            snprintf(what, sizeof what, "vertex %d of panel %ld (a node number)", k + 1, i + 1);
            if ((rc = next_int(&lx, &v[k], 1, nnode, what, err)))
                goto done;
        }
        int in[4] = {(int)v[0] - 1, (int)v[1] - 1, (int)v[2] - 1, nv == 4 ? (int)v[3] - 1 : (int)v[2] - 1};
        if (gf_panel_from_indices(in, m->vertex, 0.0, m->panel + 4 * i) < 3) {
            rc = GF_ERROR(err, GF_EPARSE, "%s:%d: panel %ld is degenerate (fewer than 3 distinct vertices)", path,
                          lx.tok_line, i + 1);
            goto done;
        }
    }
    rc = gf_mesh_finish_read(m, path, 1, 0.0, err);
done:
    gf_lexer_close(&lx);
    if (rc != GF_OK)
        gf_mesh_free(&m);
    *out = m;
    return rc;
}
