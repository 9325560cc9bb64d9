/* Mesh file dispatch, shared reader machinery, and the WAMIT GDF and NEMOH formats. */
#include "mesh/mesh_io.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mesh/mesh_io_internal.h"
#include "mesh/mesh_ops.h"

/* ---------------------------------------------------------------- lexer */

int gf_lexer_open(gf_lexer *lx, const char *path, gf_error *err)
{
    memset(lx, 0, sizeof *lx);
    lx->path = path;
    lx->line = 1;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return GF_ERROR(err, GF_EIO, "cannot open mesh file %s: %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        cap *= 2;
        char *nb = realloc(buf, cap + 1);
        if (nb == NULL) {
            free(buf);
            buf = NULL;
        } else
            buf = nb;
    }
    int bad = ferror(f);
    fclose(f);
    if (buf == NULL)
        return GF_ERROR(err, GF_ENOMEM, "out of memory reading %s", path);
    if (bad) {
        free(buf);
        return GF_ERROR(err, GF_EIO, "error reading mesh file %s", path);
    }
    buf[n] = '\0';
    lx->text = buf;
    lx->len = n;
    return GF_OK;
}

int gf_lexer_open_memory(gf_lexer *lx, const char *data, size_t size, const char *name, gf_error *err)
{
    memset(lx, 0, sizeof *lx);
    lx->path = name;
    lx->line = 1;
    if (size == SIZE_MAX || (lx->text = malloc(size + 1)) == NULL)
        return GF_ERROR(err, GF_ENOMEM, "out of memory reading %s", name);
    if (size > 0)
        memcpy(lx->text, data, size);
    lx->text[size] = '\0';
    lx->len = size;
    return GF_OK;
}

void gf_lexer_close(gf_lexer *lx)
{
    free(lx->text);
    lx->text = NULL;
}

/* (The scans run on pointers, not on the size_t pos: libFuzzer's comparison tracing records every
 * integer comparison, and the position against the length is no byte of the input to learn from.) */
int gf_lexer_next(gf_lexer *lx)
{
    const char *p = lx->text + lx->pos, *end = lx->text + lx->len;
    int line = lx->line;
    while (p < end && isspace((unsigned char)*p)) {
        if (*p == '\n')
            line++;
        p++;
    }
    lx->line = line;
    lx->tok[0] = '\0';
    if (p >= end) {
        lx->pos = lx->len;
        if (lx->tok_line == 0)
            lx->tok_line = 1; /* at end of file tok_line stays the line of the last token */
        return 0;
    }
    lx->tok_line = line;
    char *t = lx->tok, *tend = lx->tok + sizeof lx->tok - 1; /* (room for the NUL) */
    if (*p == '"') {
        p++;
        while (p < end && *p != '"' && *p != '\n') {
            if (t < tend)
                *t++ = *p;
            p++;
        }
        if (p < end && *p == '"')
            p++;
    } else {
        while (p < end && !isspace((unsigned char)*p)) {
            if (t < tend)
                *t++ = *p;
            p++;
        }
    }
    *t = '\0';
    lx->pos = (size_t)(p - lx->text);
    return 1;
}

void gf_lexer_skip_line(gf_lexer *lx)
{
    while (lx->pos < lx->len && lx->text[lx->pos] != '\n')
        lx->pos++;
    if (lx->pos < lx->len) {
        lx->pos++;
        lx->line++;
    }
}

int gf_parse_double(const char *s, double *v)
{
    char buf[256];
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof buf)
        return 0;
    for (size_t i = 0; i <= n; i++)
        buf[i] = (s[i] == 'd' || s[i] == 'D') ? 'e' : s[i];
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    return *end == '\0' && end != buf;
}

/* The next token as a finite number: 0, or what is wrong (1 end of file, 2 not a number, 3 not
 * finite) for lexer_double_error. */
static int lexer_double_try(gf_lexer *lx, double *v)
{
    if (!gf_lexer_next(lx))
        return 1;
    if (!gf_parse_double(lx->tok, v))
        return 2;
    return isfinite(*v) ? 0 : 3;
}

static int lexer_double_error(const gf_lexer *lx, int why, const char *what, gf_error *err)
{
    char t[GF_FORMAT_ESCAPE_MAX];
    if (why == 1)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: unexpected end of file, expected %s", lx->path, lx->tok_line, what);
    if (why == 2)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: expected %s (a number), got '%s'", lx->path, lx->tok_line, what,
                        gf_lexer_tok_text(lx, t));
    return GF_ERROR(err, GF_EPARSE, "%s:%d: %s is not a finite number ('%s')", lx->path, lx->tok_line, what,
                    gf_lexer_tok_text(lx, t));
}

int gf_lexer_double(gf_lexer *lx, double *v, const char *what, gf_error *err)
{
    const int why = lexer_double_try(lx, v);
    return why ? lexer_double_error(lx, why, what, err) : GF_OK;
}

int gf_lexer_doublef(gf_lexer *lx, double *v, gf_error *err, const char *what_format, ...)
{
    const int why = lexer_double_try(lx, v);
    if (!why)
        return GF_OK;
    char what[160];
    va_list ap;
    va_start(ap, what_format);
    vsnprintf(what, sizeof what, what_format, ap);
    va_end(ap);
    return lexer_double_error(lx, why, what, err);
}

int gf_lexer_int(gf_lexer *lx, long *v, const char *what, gf_error *err)
{
    if (!gf_lexer_next(lx))
        return GF_ERROR(err, GF_EPARSE, "%s:%d: unexpected end of file, expected %s", lx->path, lx->tok_line, what);
    char *end;
    errno = 0;
    *v = strtol(lx->tok, &end, 10);
    if (*end != '\0' || end == lx->tok || errno) {
        char t[GF_FORMAT_ESCAPE_MAX];
        return GF_ERROR(err, GF_EPARSE, "%s:%d: expected %s (an integer), got '%s'", lx->path, lx->tok_line, what,
                        gf_lexer_tok_text(lx, t));
    }
    return GF_OK;
}

int gf_lexer_expect(gf_lexer *lx, const char *word, gf_error *err)
{
    if (!gf_lexer_next(lx))
        return GF_ERROR(err, GF_EPARSE, "%s:%d: unexpected end of file, expected '%s'", lx->path, lx->tok_line, word);
    char t[GF_FORMAT_ESCAPE_MAX];
    if (strcasecmp(lx->tok, word) != 0)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: expected '%s', got '%s'", lx->path, lx->tok_line, word,
                        gf_lexer_tok_text(lx, t));
    return GF_OK;
}

const char *gf_lexer_tok_text(const gf_lexer *lx, char buf[GF_FORMAT_ESCAPE_MAX])
{
    return gf_format_escape(buf, GF_FORMAT_ESCAPE_MAX, lx->tok, sizeof lx->tok);
}

int gf_lexer_count(const gf_lexer *lx, long n, long limit, size_t min_bytes, const char *what, gf_error *err)
{
    const size_t left = lx->len - (lx->pos < lx->len ? lx->pos : lx->len);
    if (n < 0)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: %s is %ld; expected a count (0 or more)", lx->path, lx->tok_line, what,
                        n);
    if (n > limit)
        return GF_ERROR(err, GF_EPARSE, "%s:%d: %s is %ld, more than the %ld this reader takes", lx->path,
                        lx->tok_line, what, n, limit);
    if (min_bytes > 0 && (size_t)n > (left + 1) / min_bytes)
        return GF_ERROR(err, GF_EPARSE,
                        "%s:%d: %s is %ld, but the %zu bytes left in the file hold at most %zu (each takes at least "
                        "%zu bytes); truncated file or wrong count",
                        lx->path, lx->tok_line, what, n, left, (left + 1) / min_bytes, min_bytes);
    return GF_OK;
}

/* ---------------------------------------------------------------- atomic files */

int gf_atomic_open(gf_atomic_file *a, const char *path, gf_error *err)
{
    a->f = gf_output_fopen(path, &a->out, err);
    return a->f ? GF_OK : err ? err->code : GF_EIO;
}

int gf_atomic_commit(gf_atomic_file *a, gf_error *err)
{
    FILE *f = a->f;
    a->f = NULL;
    return gf_output_fclose(&a->out, f, err);
}

void gf_atomic_abort(gf_atomic_file *a)
{
    if (a->f) {
        fclose(a->f);
        a->f = NULL;
    }
    gf_output_abort(&a->out);
}

/* ---------------------------------------------------------------- helpers */

int gf_panel_from_indices(const int in[4], const double *vertex, double tol, int out[4])
{
    int keep[4], n = 0;
    for (int k = 0; k < 4; k++) {
        const int a = in[k], b = in[(k + 1) % 4];
        const double *pa = vertex + 3 * (size_t)a, *pb = vertex + 3 * (size_t)b;
        const int same = a == b || (fabs(pa[0] - pb[0]) <= tol && fabs(pa[1] - pb[1]) <= tol && fabs(pa[2] - pb[2]) <= tol);
        if (!same)
            keep[n++] = a;
    }
    if (n == 3) {
        out[0] = keep[0], out[1] = keep[1], out[2] = keep[2], out[3] = -1;
    } else {
        for (int k = 0; k < 4; k++)
            out[k] = in[k];
    }
    return n;
}

int gf_part_from_file_name(const char *name)
{
    char buf[64];
    size_t n = 0;
    for (; name[n] && n + 1 < sizeof buf; n++) {
        char c = (char)tolower((unsigned char)name[n]);
        buf[n] = (c == ' ' || c == '-') ? '_' : c;
    }
    buf[n] = '\0';
    if (strcmp(buf, "bilgekeel") == 0 || strcmp(buf, "bilge_keels") == 0)
        return GF_PART_BILGE_KEEL;
    int p = gf_part_from_name(buf);
    return p >= 0 ? p : GF_PART_OTHER;
}

const char *gf_format_exact(double x, char buf[32])
{
    x += 0.0; /* -0 -> +0 */
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, 32, "%.*g", digits, x);
        if (digits == 17 || strtod(buf, NULL) == x)
            break;
    }
    return buf;
}

int gf_mesh_unfold(const gf_mesh *m, int keep, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    const int drop = m->symmetry & ~keep;
    if (drop == 0)
        return GF_OK;
    gf_mesh *c = gf_mesh_copy(m, err);
    if (c == NULL)
        return err ? err->code : GF_ENOMEM;
    c->symmetry = drop;
    int rc = gf_mesh_expand_symmetry(c, 1e-9 * gf_mesh_length_scale(m), out, err);
    gf_mesh_free(&c);
    if (rc == GF_OK)
        (*out)->symmetry = m->symmetry & keep;
    return rc;
}

int gf_mesh_finish_read(gf_mesh *m, const char *path, int tag_lid, double merge_tol, gf_error *err)
{
    snprintf(m->name, sizeof m->name, "%s", path);
    const double scale = gf_mesh_length_scale(m);
    if (tag_lid) {
        const double tol = 1e-9 * scale;
        for (int i = 0; i < m->npanel; i++) {
            int flat = 1;
            for (int k = 0; k < gf_mesh_panel_nvertex(m, i); k++)
                if (fabs(m->vertex[3 * (size_t)m->panel[4 * (size_t)i + k] + 2]) > tol)
                    flat = 0;
            if (flat && m->part[i] == GF_PART_HULL) /* named parts keep their names */
                m->part[i] = GF_PART_LID;
        }
    }
    return gf_mesh_merge_vertices(m, merge_tol > 0 ? merge_tol : 1e-9 * scale, err);
}

int gf_mesh_format_from_path(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (dot == NULL || (slash && dot < slash))
        return GF_MESH_FORMAT_UNKNOWN;
    dot++;
    if (strcasecmp(dot, "gdf") == 0)
        return GF_MESH_FORMAT_GDF;
    if (strcasecmp(dot, "dat") == 0 || strcasecmp(dot, "nemoh") == 0)
        return GF_MESH_FORMAT_NEMOH;
    if (strcasecmp(dot, "stl") == 0)
        return GF_MESH_FORMAT_STL;
    if (strcasecmp(dot, "msh") == 0)
        return GF_MESH_FORMAT_MSH;
    if (strcasecmp(dot, "vtu") == 0)
        return GF_MESH_FORMAT_VTU;
    if (strcasecmp(dot, "pnl") == 0)
        return GF_MESH_FORMAT_PNL;
    return GF_MESH_FORMAT_UNKNOWN;
}

int gf_mesh_read(const char *path, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    switch (gf_mesh_format_from_path(path)) {
    case GF_MESH_FORMAT_GDF: return gf_mesh_read_gdf(path, out, NULL, err);
    case GF_MESH_FORMAT_NEMOH: return gf_mesh_read_nemoh(path, out, err);
    case GF_MESH_FORMAT_STL: return gf_mesh_read_stl(path, 0.0, out, err);
    case GF_MESH_FORMAT_MSH: return gf_mesh_read_msh(path, out, err);
    case GF_MESH_FORMAT_VTU: return gf_mesh_read_vtu(path, out, err);
    case GF_MESH_FORMAT_PNL: return gf_mesh_read_pnl(path, out, err);
    default:
        return GF_ERROR(err, GF_EINVAL, "%s: unknown mesh format (expected .gdf, .dat/.nemoh, .pnl, .stl, .msh or .vtu)",
                        path);
    }
}

int gf_mesh_read_memory(const char *data, size_t size, const char *name, gf_mesh_format format, gf_mesh **out,
                        gf_error *err)
{
    *out = NULL;
    if (format < GF_MESH_FORMAT_GDF || format > GF_MESH_FORMAT_PNL)
        return GF_ERROR(err, GF_EINVAL, "%s: unknown mesh format %d", name, (int)format);
    if (data == NULL && size > 0)
        return GF_ERROR(err, GF_EINVAL, "%s: no bytes given for %zu", name, size);
    gf_lexer lx;
    int rc = gf_lexer_open_memory(&lx, data, size, name, err);
    if (rc != GF_OK)
        return rc;
    switch (format) {
    case GF_MESH_FORMAT_GDF: return gf_mesh_parse_gdf(&lx, out, NULL, err);
    case GF_MESH_FORMAT_NEMOH: return gf_mesh_parse_nemoh(&lx, out, err);
    case GF_MESH_FORMAT_STL: return gf_mesh_parse_stl(&lx, 0.0, out, err);
    case GF_MESH_FORMAT_MSH: return gf_mesh_parse_msh(&lx, out, err);
    case GF_MESH_FORMAT_VTU: return gf_mesh_parse_vtu(&lx, out, err);
    default: return gf_mesh_parse_pnl(&lx, out, err);
    }
}

/* ---------------------------------------------------------------- WAMIT GDF (low order)
 * WAMIT v7 User Manual, sec. 6.1: line 1 a header; line 2 ULEN GRAV; line 3 ISX ISY;
 * line 4 NPAN; then 4 vertices (x, y, z) per panel, counter-clockwise seen from the
 * fluid, in free format (numbers may be spread over lines). A triangle repeats a vertex.
 * Text after the values on lines 2-4 is a comment. */

int gf_mesh_parse_gdf(gf_lexer *lx, gf_mesh **out, gf_gdf_header *header, gf_error *err)
{
    *out = NULL;
    const char *path = lx->path;
    int rc = GF_OK;
    gf_gdf_header h = {0};
    long isx = 0, isy = 0, npan = 0;
    gf_mesh *m = NULL;
    gf_lexer_skip_line(lx); /* header */
    if ((rc = gf_lexer_double(lx, &h.ulen, "ULEN on line 2", err)) ||
        (rc = gf_lexer_double(lx, &h.grav, "GRAV on line 2", err)))
        goto fail;
    gf_lexer_skip_line(lx);
    if ((rc = gf_lexer_int(lx, &isx, "ISX on line 3", err)) || (rc = gf_lexer_int(lx, &isy, "ISY on line 3", err)))
        goto fail;
    gf_lexer_skip_line(lx);
    if ((rc = gf_lexer_int(lx, &npan, "NPAN on line 4", err)))
        goto fail;
    gf_lexer_skip_line(lx);
    if (!(h.ulen > 0) || !(h.grav > 0)) {
        rc = GF_ERROR(err, GF_EPARSE, "%s:2: ULEN (%g) and GRAV (%g) must be positive", path, h.ulen, h.grav);
        goto fail;
    }
    if ((isx != 0 && isx != 1) || (isy != 0 && isy != 1)) {
        rc = GF_ERROR(err, GF_EPARSE, "%s:3: ISX and ISY must be 0 or 1 (got %ld %ld)", path, isx, isy);
        goto fail;
    }
    if (npan <= 0) {
        rc = GF_ERROR(err, GF_EPARSE, "%s:4: NPAN must be a positive panel count (got %ld)", path, npan);
        goto fail;
    }
    /* a panel is 12 numbers: at least 24 bytes of text */
    if ((rc = gf_lexer_count(lx, npan, 50000000, 24, "NPAN (the number of panels)", err)))
        goto fail;
    h.isx = (int)isx, h.isy = (int)isy;
    m = gf_mesh_alloc(4 * (int)npan, (int)npan, err);
    if (m == NULL) {
        rc = err ? err->code : GF_ENOMEM;
        goto fail;
    }
    for (int i = 0; i < npan; i++) {
        for (int k = 0; k < 4; k++) {
            for (int c = 0; c < 3; c++) {
                if ((rc = gf_lexer_doublef(lx, &m->vertex[3 * (size_t)(4 * i + k) + c], err,
                                           "%c of vertex %d of panel %d (NPAN = %ld on line 4)", "xyz"[c], k + 1, i + 1,
                                           npan)))
                    goto fail;
            }
        }
        const int idx[4] = {4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3};
        gf_panel_from_indices(idx, m->vertex, 0.0, m->panel + 4 * (size_t)i);
    }
    if (gf_lexer_next(lx)) {
        char t[GF_FORMAT_ESCAPE_MAX];
        rc = GF_ERROR(err, GF_EPARSE, "%s:%d: NPAN = %ld on line 4, but more data follows ('%s')", path, lx->tok_line,
                      npan, gf_lexer_tok_text(lx, t));
        goto fail;
    }
    m->symmetry = (h.isy ? GF_SYM_Y : 0) | (h.isx ? GF_SYM_X : 0);
    if ((rc = gf_mesh_finish_read(m, path, 1, 0.0, err)))
        goto fail;
    gf_lexer_close(lx);
    if (header)
        *header = h;
    *out = m;
    return GF_OK;
fail:
    gf_lexer_close(lx);
    gf_mesh_free(&m);
    return rc;
}

int gf_mesh_read_gdf(const char *path, gf_mesh **out, gf_gdf_header *header, gf_error *err)
{
    *out = NULL;
    gf_lexer lx;
    const int rc = gf_lexer_open(&lx, path, err);
    return rc != GF_OK ? rc : gf_mesh_parse_gdf(&lx, out, header, err);
}

int gf_mesh_write_gdf(const gf_mesh *m, const char *path, double grav, gf_error *err)
{
    gf_atomic_file a;
    int rc = gf_atomic_open(&a, path, err);
    if (rc != GF_OK)
        return rc;
    fprintf(a.f, "gyroflume mesh: %s\n", m->name[0] ? m->name : "unnamed");
    fprintf(a.f, "%.17g %.17g   ULEN GRAV\n", 1.0, grav > 0 ? grav : 9.81);
    fprintf(a.f, "%d %d   ISX ISY\n", (m->symmetry & GF_SYM_X) ? 1 : 0, (m->symmetry & GF_SYM_Y) ? 1 : 0);
    fprintf(a.f, "%d   NPAN\n", m->npanel);
    for (int i = 0; i < m->npanel; i++) {
        const int *p = m->panel + 4 * (size_t)i;
        for (int k = 0; k < 4; k++) {
            int v = p[k] >= 0 ? p[k] : p[2];
            if (v < 0 || v >= m->nvertex) {
                gf_atomic_abort(&a);
                return GF_ERROR(err, GF_EINVAL, "writing %s: panel %d has vertex index %d out of range", path, i + 1,
                                v);
            }
            const double *x = m->vertex + 3 * (size_t)v;
            fprintf(a.f, "%.17g %.17g %.17g\n", x[0], x[1], x[2]);
        }
    }
    return gf_atomic_commit(&a, err);
}

/* ---------------------------------------------------------------- NEMOH .dat
 * Nemoh (v2/v3) mesh file: line 1 "2 ISYM" (ISYM = 1: symmetric about y = 0, only y >= 0
 * stored); node lines "n x y z" numbered from 1, ended by a line "0 0. 0. 0."; panel
 * lines "i1 i2 i3 i4" (1-based node numbers, a triangle repeats one), ended by "0 0 0 0". */

int gf_mesh_parse_nemoh(gf_lexer *lx, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    const char *path = lx->path;
    int rc = GF_OK;
    long two = 0, isym = 0;
    double *xyz = NULL;
    int *pan = NULL;
    gf_mesh *m = NULL;
    size_t nv = 0, capv = 0, np = 0, capp = 0;
    if ((rc = gf_lexer_int(lx, &two, "the leading 2 on line 1", err)) ||
        (rc = gf_lexer_int(lx, &isym, "the symmetry flag on line 1", err)))
        goto fail;
    if (two != 2 || (isym != 0 && isym != 1)) {
        rc = GF_ERROR(err, GF_EPARSE, "%s:1: expected '2 0' or '2 1' (NEMOH mesh header), got '%ld %ld'", path, two,
                      isym);
        goto fail;
    }
    for (;;) {
        long id;
        double p[3];
        if ((rc = gf_lexer_int(lx, &id, "a node number (or the 0 that ends the nodes)", err)))
            goto fail;
        const int line = lx->tok_line;
        for (int c = 0; c < 3; c++)
            if ((rc = gf_lexer_double(lx, &p[c], c == 0 ? "node x" : c == 1 ? "node y" : "node z", err)))
                goto fail;
        if (id == 0)
            break;
        if (id != (long)nv + 1) {
            rc = GF_ERROR(err, GF_EPARSE, "%s:%d: expected node number %zu, got %ld", path, line, nv + 1, id);
            goto fail;
        }
        if (nv == capv) {
            capv = capv ? 2 * capv : 1024;
            double *t = realloc(xyz, sizeof(double) * 3 * capv);
            if (!t) {
                rc = GF_ERROR(err, GF_ENOMEM, "out of memory reading %s", path);
                goto fail;
            }
            xyz = t;
        }
        memcpy(xyz + 3 * nv, p, sizeof p);
        nv++;
    }
    for (;;) {
        long q[4];
        for (int k = 0; k < 4; k++)
            if ((rc = gf_lexer_int(lx, &q[k], "a panel's node number (or '0 0 0 0' to end)", err)))
                goto fail;
        const int line = lx->tok_line;
        if (q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == 0)
            break;
        for (int k = 0; k < 4; k++)
            if (q[k] < 1 || q[k] > (long)nv) {
                rc = GF_ERROR(err, GF_EPARSE, "%s:%d: panel %zu: node number %ld out of range 1..%zu", path, line,
                              np + 1, q[k], nv);
                goto fail;
            }
        if (np == capp) {
            capp = capp ? 2 * capp : 1024;
            int *t = realloc(pan, sizeof(int) * 4 * capp);
            if (!t) {
                rc = GF_ERROR(err, GF_ENOMEM, "out of memory reading %s", path);
                goto fail;
            }
            pan = t;
        }
        for (int k = 0; k < 4; k++)
            pan[4 * np + k] = (int)q[k] - 1;
        np++;
    }
    if (np == 0) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: no panels", path);
        goto fail;
    }
    m = gf_mesh_alloc((int)nv, (int)np, err);
    if (m == NULL) {
        rc = err ? err->code : GF_ENOMEM;
        goto fail;
    }
    memcpy(m->vertex, xyz, sizeof(double) * 3 * nv);
    for (size_t i = 0; i < np; i++)
        gf_panel_from_indices(pan + 4 * i, m->vertex, 0.0, m->panel + 4 * i);
    m->symmetry = isym ? GF_SYM_Y : GF_SYM_NONE;
    if ((rc = gf_mesh_finish_read(m, path, 1, 0.0, err)))
        goto fail;
    free(xyz);
    free(pan);
    gf_lexer_close(lx);
    *out = m;
    return GF_OK;
fail:
    free(xyz);
    free(pan);
    gf_lexer_close(lx);
    gf_mesh_free(&m);
    return rc;
}

int gf_mesh_read_nemoh(const char *path, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    gf_lexer lx;
    const int rc = gf_lexer_open(&lx, path, err);
    return rc != GF_OK ? rc : gf_mesh_parse_nemoh(&lx, out, err);
}

int gf_mesh_write_nemoh(const gf_mesh *mesh, const char *path, gf_error *err)
{
    gf_mesh *whole = NULL; /* NEMOH has the y = 0 plane only: an x = 0 symmetry is mirrored out */
    int rc = gf_mesh_unfold(mesh, GF_SYM_Y, &whole, err);
    if (rc != GF_OK)
        return rc;
    const gf_mesh *m = whole ? whole : mesh;
    gf_atomic_file a;
    if ((rc = gf_atomic_open(&a, path, err)) != GF_OK) {
        gf_mesh_free(&whole);
        return rc;
    }
    fprintf(a.f, "2 %d\n", (m->symmetry & GF_SYM_Y) ? 1 : 0);
    for (int v = 0; v < m->nvertex; v++)
        fprintf(a.f, "%d %.17g %.17g %.17g\n", v + 1, m->vertex[3 * (size_t)v], m->vertex[3 * (size_t)v + 1],
                m->vertex[3 * (size_t)v + 2]);
    fprintf(a.f, "0 0. 0. 0.\n");
    for (int i = 0; i < m->npanel; i++) {
        const int *p = m->panel + 4 * (size_t)i;
        fprintf(a.f, "%d %d %d %d\n", p[0] + 1, p[1] + 1, p[2] + 1, (p[3] >= 0 ? p[3] : p[2]) + 1);
    }
    fprintf(a.f, "0 0 0 0\n");
    gf_mesh_free(&whole);
    return gf_atomic_commit(&a, err);
}

/* ---------------------------------------------------------------- exchange set */

int gf_mesh_write_exchange(const gf_mesh *m, const char *dir, gf_error *err)
{
    char dat[4096], pnl[4096], wpl[4096];
    if (snprintf(dat, sizeof dat, "%s/mesh.dat", dir) >= (int)sizeof dat ||
        snprintf(pnl, sizeof pnl, "%s/mesh.pnl", dir) >= (int)sizeof pnl ||
        snprintf(wpl, sizeof wpl, "%s/mesh_waterplane.pnl", dir) >= (int)sizeof wpl)
        return GF_ERROR(err, GF_EIO, "folder name too long: %s", dir);
    int nlid = 0;
    for (int i = 0; i < m->npanel; i++)
        nlid += m->part[i] == GF_PART_LID;
    int rc = gf_mesh_write_nemoh(m, dat, err);
    if (rc != GF_OK)
        return rc;
    if ((rc = gf_mesh_write_pnl(m, pnl, 0, err)) != GF_OK) {
        unlink(dat);
        return rc;
    }
    if (nlid == 0) {
        unlink(wpl);
        return GF_OK;
    }
    if ((rc = gf_mesh_write_pnl(m, wpl, 1, err)) != GF_OK) {
        unlink(dat);
        unlink(pnl);
    }
    return rc;
}
