#include "solver/base/json_read.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct parser {
    const char *s; /* text */
    long p;        /* position */
    gf_error *err;
    int depth;
} parser;

static void ws(parser *q)
{
    while (q->s[q->p] == ' ' || q->s[q->p] == '\t' || q->s[q->p] == '\n' || q->s[q->p] == '\r')
        q->p++;
}

static void jv_clear(gf_jv *v)
{
    free(v->string);
    for (int i = 0; i < v->n; i++) {
        if (v->keys)
            free(v->keys[i]);
        if (v->items)
            jv_clear(&v->items[i]);
    }
    free(v->keys);
    free(v->items);
    memset(v, 0, sizeof *v);
}

static int fail(parser *q, const char *what)
{
    return GF_ERROR(q->err, GF_EPARSE, "JSON: %s at character %ld", what, q->p + 1);
}

static void put_utf8(char *out, long *n, unsigned cp)
{
    if (cp < 0x80) {
        out[(*n)++] = (char)cp;
    } else if (cp < 0x800) {
        out[(*n)++] = (char)(0xC0 | (cp >> 6));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        out[(*n)++] = (char)(0xE0 | (cp >> 12));
        out[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else {
        out[(*n)++] = (char)(0xF0 | (cp >> 18));
        out[(*n)++] = (char)(0x80 | ((cp >> 12) & 0x3F));
        out[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    }
}

static int hex4(parser *q, unsigned *cp)
{
    unsigned v = 0;
    for (int k = 0; k < 4; k++) {
        char c = q->s[q->p++];
        v <<= 4;
        if (c >= '0' && c <= '9')
            v |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f')
            v |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
            v |= (unsigned)(c - 'A' + 10);
        else
            return fail(q, "expected 4 hex digits after \\u");
    }
    *cp = v;
    return GF_OK;
}

static int parse_string(parser *q, char **out)
{
    if (q->s[q->p] != '"')
        return fail(q, "expected '\"'");
    q->p++;
    long start = q->p, len = 0;
    while (q->s[start + len] && q->s[start + len] != '"') /* upper bound of the length */
        len += q->s[start + len] == '\\' ? 2 : 1;
    char *buf = malloc((size_t)len * 2 + 8);
    if (buf == NULL)
        return GF_ERROR(q->err, GF_ENOMEM, "JSON: no memory for a string of %ld bytes", len);
    long n = 0;
    for (;;) {
        char c = q->s[q->p];
        if (c == '\0') {
            free(buf);
            return fail(q, "unterminated string");
        }
        q->p++;
        if (c == '"')
            break;
        if ((unsigned char)c < 0x20) {
            free(buf);
            return fail(q, "control character in a string");
        }
        if (c != '\\') {
            buf[n++] = c;
            continue;
        }
        char e = q->s[q->p++];
        unsigned cp;
        switch (e) {
        case '"': buf[n++] = '"'; break;
        case '\\': buf[n++] = '\\'; break;
        case '/': buf[n++] = '/'; break;
        case 'b': buf[n++] = '\b'; break;
        case 'f': buf[n++] = '\f'; break;
        case 'n': buf[n++] = '\n'; break;
        case 'r': buf[n++] = '\r'; break;
        case 't': buf[n++] = '\t'; break;
        case 'u':
            if (hex4(q, &cp)) {
                free(buf);
                return q->err ? q->err->code : GF_EPARSE;
            }
            if (cp >= 0xD800 && cp < 0xDC00 && q->s[q->p] == '\\' && q->s[q->p + 1] == 'u') {
                unsigned lo;
                q->p += 2;
                if (hex4(q, &lo)) {
                    free(buf);
                    return q->err ? q->err->code : GF_EPARSE;
                }
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            }
            put_utf8(buf, &n, cp);
            break;
        default:
            free(buf);
            return fail(q, "bad escape in a string");
        }
    }
    buf[n] = '\0';
    *out = buf;
    return GF_OK;
}

static int parse_value(parser *q, gf_jv *v);

static int parse_container(parser *q, gf_jv *v, int object)
{
    char close = object ? '}' : ']';
    v->type = object ? GF_JV_OBJECT : GF_JV_ARRAY;
    q->p++;
    ws(q);
    if (q->s[q->p] == close) {
        q->p++;
        return GF_OK;
    }
    int cap = 0;
    for (;;) {
        if (v->n == cap) {
            cap = cap ? 2 * cap : 8;
            gf_jv *it = realloc(v->items, sizeof *it * (size_t)cap);
            if (it == NULL)
                return GF_ERROR(q->err, GF_ENOMEM, "JSON: no memory");
            v->items = it;
            if (object) {
                char **k = realloc(v->keys, sizeof *k * (size_t)cap);
                if (k == NULL)
                    return GF_ERROR(q->err, GF_ENOMEM, "JSON: no memory");
                v->keys = k;
            }
        }
        memset(&v->items[v->n], 0, sizeof v->items[0]);
        if (object) {
            ws(q);
            v->keys[v->n] = NULL;
            v->n++; /* counted now so that a failure below frees what was parsed */
            if (parse_string(q, &v->keys[v->n - 1]))
                return q->err ? q->err->code : GF_EPARSE;
            ws(q);
            if (q->s[q->p] != ':')
                return fail(q, "expected ':' after an object key");
            q->p++;
        } else {
            v->n++;
        }
        if (parse_value(q, &v->items[v->n - 1]))
            return q->err ? q->err->code : GF_EPARSE;
        ws(q);
        if (q->s[q->p] == ',') {
            q->p++;
            continue;
        }
        if (q->s[q->p] == close) {
            q->p++;
            return GF_OK;
        }
        return fail(q, object ? "expected ',' or '}'" : "expected ',' or ']'");
    }
}

static int parse_value(parser *q, gf_jv *v)
{
    ws(q);
    if (++q->depth > 200)
        return fail(q, "nesting deeper than 200");
    int rc = GF_OK;
    const char *s = q->s + q->p;
    if (*s == '{' || *s == '[') {
        rc = parse_container(q, v, *s == '{');
    } else if (*s == '"') {
        v->type = GF_JV_STRING;
        rc = parse_string(q, &v->string);
    } else if (strncmp(s, "true", 4) == 0) {
        v->type = GF_JV_BOOL, v->number = 1, q->p += 4;
    } else if (strncmp(s, "false", 5) == 0) {
        v->type = GF_JV_BOOL, v->number = 0, q->p += 5;
    } else if (strncmp(s, "null", 4) == 0) {
        v->type = GF_JV_NULL, q->p += 4;
    } else if (*s == '-' || (*s >= '0' && *s <= '9')) {
        char *end;
        v->type = GF_JV_NUMBER;
        v->number = strtod(s, &end);
        q->p += end - s;
    } else {
        rc = fail(q, *s ? "expected a value" : "unexpected end of text");
    }
    q->depth--;
    return rc;
}

int gf_jv_parse(const char *text, gf_jv **out, gf_error *err)
{
    *out = NULL;
    gf_jv *v = calloc(1, sizeof *v);
    if (v == NULL)
        return GF_ERROR(err, GF_ENOMEM, "JSON: no memory");
    parser q = {text ? text : "", 0, err, 0};
    int rc = parse_value(&q, v);
    if (rc == GF_OK) {
        ws(&q);
        if (q.s[q.p] != '\0')
            rc = fail(&q, "text after the value");
    }
    if (rc != GF_OK) {
        gf_jv_free(&v);
        return rc;
    }
    *out = v;
    return GF_OK;
}

void gf_jv_free(gf_jv **v)
{
    if (v == NULL || *v == NULL)
        return;
    jv_clear(*v);
    free(*v);
    *v = NULL;
}

const gf_jv *gf_jv_get(const gf_jv *v, const char *key)
{
    if (v == NULL || v->type != GF_JV_OBJECT)
        return NULL;
    for (int i = 0; i < v->n; i++)
        if (strcmp(v->keys[i], key) == 0)
            return &v->items[i];
    return NULL;
}

const gf_jv *gf_jv_path(const gf_jv *v, const char *path)
{
    char part[256];
    const char *p = path;
    while (v && *p) {
        const char *dot = strchr(p, '.');
        size_t n = dot ? (size_t)(dot - p) : strlen(p);
        if (n >= sizeof part)
            return NULL;
        memcpy(part, p, n);
        part[n] = '\0';
        v = gf_jv_get(v, part);
        p += n + (dot ? 1 : 0);
    }
    return v;
}

double gf_jv_number_at(const gf_jv *v, const char *path)
{
    const gf_jv *x = gf_jv_path(v, path);
    return x && (x->type == GF_JV_NUMBER || x->type == GF_JV_BOOL) ? x->number : NAN;
}

const char *gf_jv_string_at(const gf_jv *v, const char *path)
{
    const gf_jv *x = gf_jv_path(v, path);
    return x && x->type == GF_JV_STRING ? x->string : NULL;
}
