/* Case files: libconfig parsing, schema checking, overrides, canonical text and hash. */
#include "cases/case.h"

#include <ctype.h>
#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/format.h"
#include "solver/base/sha256.h"

typedef struct case_value {
    int set;        /* 1 if set by the file or an override */
    double number;  /* GF_KEY_DOUBLE, GF_KEY_INT (as double), GF_KEY_BOOL (0/1) */
    char *text;     /* GF_KEY_STRING (owned) */
    int count;      /* GF_KEY_DOUBLES: number of values */
    double *array;  /* GF_KEY_DOUBLES values [count] (owned) */
} case_value;

/* The canonical text and its hash, built when first asked for after a load or a set (the
 * getters gf_case_text and gf_case_hash take a const case: the cache is what they change). */
typedef struct case_canon {
    int stale;  /* 1: the values changed since text was built */
    char *text; /* canonical text */
    char hash[65]; /* SHA-256 of text */
} case_canon;

/* The schema's defaults, parsed once, and the index of the key names: read-only once built, so
 * that any number of cases (gf_case_alloc_with_defaults) look their defaults up in one. */
struct gf_case_defaults {
    int nkeys;           /* rows of the schema */
    case_value *fallback;/* [nkeys] parsed schema defaults */
    int *slot;           /* [nslot] open-addressing index of the key names: schema row, or -1 */
    unsigned nslot;      /* a power of two, at least 2 nkeys */
};

struct gf_case {
    const gf_case_defaults *defaults; /* the defaults and the index (outlive the case) */
    gf_case_defaults *own_defaults;   /* the defaults gf_case_alloc built for this case alone, or NULL */
    int nkeys;           /* rows of the schema */
    case_value *values;  /* [nkeys] explicit values */
    char source[1024];   /* file the case came from, "" for a string */
    case_canon *canon;   /* (owned) */
};

/* The canonical text is out of date (after a load or a set): built again when asked for. */
static void rebuild_text(gf_case *c) { c->canon->stale = 1; }

/* FNV-1a of a key name, for the index of struct gf_case. */
static unsigned name_hash(const char *s)
{
    unsigned h = 2166136261u;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 16777619u;
    return h;
}

/* The schema row of name by a linear search (lookups without a case, and building the index). */
static int key_index(const char *name)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    for (int i = 0; i < n; i++)
        if (strcmp(keys[i].name, name) == 0)
            return i;
    return -1;
}

/* The schema row of name through the case's index (linear probing), or -1. */
static int case_key_index(const gf_case *c, const char *name)
{
    const gf_case_key *keys = gf_case_schema(NULL);
    const gf_case_defaults *d = c->defaults;
    for (unsigned i = name_hash(name) & (d->nslot - 1);; i = (i + 1) & (d->nslot - 1)) {
        const int k = d->slot[i];
        if (k < 0 || strcmp(keys[k].name, name) == 0)
            return k;
    }
}

static int build_index(gf_case_defaults *c, gf_error *err)
{
    const gf_case_key *keys = gf_case_schema(NULL);
    c->nslot = 16;
    while (c->nslot < 2u * (unsigned)c->nkeys)
        c->nslot *= 2;
    c->slot = gf_calloc(c->nslot, sizeof(int), err);
    if (c->slot == NULL)
        return err->code;
    for (unsigned i = 0; i < c->nslot; i++)
        c->slot[i] = -1;
    for (int k = 0; k < c->nkeys; k++) {
        unsigned i = name_hash(keys[k].name) & (c->nslot - 1);
        while (c->slot[i] >= 0)
            i = (i + 1) & (c->nslot - 1);
        c->slot[i] = k;
    }
    return GF_OK;
}

const gf_case_key *gf_case_find_key(const char *name)
{
    int i = key_index(name);
    int n;
    return i < 0 ? NULL : gf_case_schema(&n) + i;
}

/* Edit distance (Levenshtein), for "did you mean" hints; strings are short. Exact when below
 * limit; otherwise some value of at least limit: the distance is at least the difference of
 * the lengths, and at least the smallest entry of any row of the table, so the table is not
 * filled for a key that cannot come closer than limit (an unknown key is compared with every
 * key of the schema). */
static int edit_distance(const char *a, const char *b, int limit)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > 127 || nb > 127)
        return 1000;
    if ((na > nb ? na - nb : nb - na) >= (size_t)limit)
        return limit;
    int row[128];
    for (size_t j = 0; j <= nb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = (int)i;
        int low = row[0]; /* the row's smallest entry */
        for (size_t j = 1; j <= nb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
            if (best < low)
                low = best;
        }
        if (low >= limit)
            return limit;
    }
    return row[nb];
}

/* The schema key closest to an unknown one (at most 3 edits, or the same last component). */
static const char *suggest(const char *name)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    const char *best = NULL;
    int best_d = 4;
    for (int i = 0; i < n; i++) {
        int d = edit_distance(name, keys[i].name, best_d);
        if (d < best_d)
            best_d = d, best = keys[i].name;
    }
    if (best)
        return best;
    const char *leaf = strrchr(name, '.');
    leaf = leaf ? leaf + 1 : name;
    for (int i = 0; i < n; i++) {
        const char *l = strrchr(keys[i].name, '.');
        if (l && strcmp(l + 1, leaf) == 0)
            return keys[i].name;
    }
    return NULL;
}

static int choice_ok(const char *choices, const char *value)
{
    if (choices == NULL)
        return 1;
    size_t len = strlen(value);
    for (const char *p = choices; *p;) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (n == len && strncmp(p, value, n) == 0)
            return 1;
        p += n + (bar ? 1 : 0);
    }
    return 0;
}

/* Text of a case echoed in a message: printable ASCII as it is, every other byte below 0x80
 * and the quote and backslash as C escapes (\n, \x01), at most about size - 8 bytes and then
 * "...", so that a message stays one readable line whatever the file holds. */
static const char *quote_text(const char *s, size_t n, char *out, size_t size)
{
    size_t o = 0;
    for (size_t i = 0; i < n && s[i]; i++) {
        unsigned char ch = (unsigned char)s[i];
        char piece[8];
        if (ch == '\n')
            snprintf(piece, sizeof piece, "\\n");
        else if (ch == '\t')
            snprintf(piece, sizeof piece, "\\t");
        else if (ch == '"' || ch == '\\')
            snprintf(piece, sizeof piece, "\\%c", ch);
        else if (ch < 0x20 || ch == 0x7f)
            snprintf(piece, sizeof piece, "\\x%02x", ch);
        else
            piece[0] = (char)ch, piece[1] = '\0';
        size_t m = strlen(piece);
        if (o + m + 4 >= size) {
            snprintf(out + o, size - o, "...");
            return out;
        }
        memcpy(out + o, piece, m + 1);
        o += m;
    }
    out[o] = '\0';
    return out;
}

/* ---- the literals as written ----
 * libconfig keeps the values, not their text: an integer beyond 32 bits comes back wrapped
 * (2147483648 as -2147483648: its scanner converts with atoi), and a message would print the
 * wrapped number. So the scalar literals of each text are scanned once more, in order: the
 * settings of one file reach store_setting in the order of their literals in that file. A
 * literal that does not fit its setting's type stops the scan of that file (the messages then
 * print the values), so a disagreement with libconfig's scanner never misleads. */
typedef struct literal_stream {
    char *file;       /* file name (owned), or NULL for the text given to load */
    char *owned;      /* the text read for an included file */
    const char *pos;  /* where the next literal is looked for */
    int ok;           /* 0 once the scan disagreed with the settings */
} literal_stream;

#define LITERAL_STREAMS 16

typedef struct parse_ctx {
    literal_stream stream[LITERAL_STREAMS]; /* [0]: the main text */
    int nstream;
    const char *include_dir; /* where @include names are found (libconfig records them as written) */
} parse_ctx;

static void ctx_init(parse_ctx *x, const char *text)
{
    memset(x, 0, sizeof *x);
    x->stream[0].pos = text;
    x->stream[0].ok = text != NULL;
    x->nstream = 1;
}

static void ctx_free(parse_ctx *x)
{
    for (int i = 0; i < x->nstream; i++) {
        free(x->stream[i].file);
        free(x->stream[i].owned);
    }
}

/* Past blanks and comments (# ..., // ..., / * ... * /). */
static const char *skip_blank(const char *p)
{
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == '\f' || *p == '\v')
            p++;
        if (*p == '#' || (p[0] == '/' && p[1] == '/')) {
            while (*p && *p != '\n')
                p++;
        } else if (p[0] == '/' && p[1] == '*') {
            const char *e = strstr(p + 2, "*/");
            p = e ? e + 2 : p + strlen(p);
        } else
            return p;
    }
}

/* Past one quoted string (and the strings adjacent to it, which libconfig joins). */
static const char *skip_string(const char *p)
{
    for (;;) {
        p++; /* opening quote */
        while (*p && *p != '"')
            p += (p[0] == '\\' && p[1]) ? 2 : 1;
        if (*p == '"')
            p++;
        const char *q = skip_blank(p);
        if (*q != '"')
            return p;
        p = q;
    }
}

/* The next scalar literal from *pos: its start and length, or NULL at the end. */
static const char *next_literal(const char **pos, size_t *len)
{
    const char *p = *pos;
    for (;;) {
        p = skip_blank(p);
        if (*p == '\0') {
            *pos = p;
            return NULL;
        }
        if (strchr("=:;,{}[]()", *p)) {
            p++;
            continue;
        }
        if (*p == '@') { /* @include "file": the directive's string is no value */
            p++;
            while (*p && strchr(" \t\"\n", *p) == NULL)
                p++;
            p = skip_blank(p);
            if (*p == '"')
                p = skip_string(p);
            continue;
        }
        const char *start = p;
        if (*p == '"')
            p = skip_string(p);
        else
            while (*p && strchr(" \t\n\r\f\v=:;,{}[]()\"#@", *p) == NULL && !(p[0] == '/' && (p[1] == '/' || p[1] == '*')))
                p++;
        if (p == start) /* a byte no literal holds: step over it */
            p++;
        const char *after = skip_blank(p);
        if (*start != '"' && (*after == '=' || *after == ':')) /* a setting's name */
            continue;
        *pos = p;
        *len = (size_t)(p - start);
        return start;
    }
}

/* The stream of the file setting s comes from (an included file is read on first use). */
/* The whole of the open file f, NUL-terminated (its length in *n), or NULL when out of memory;
 * a read error shows in ferror(f). */
static char *read_whole(FILE *f, size_t *n)
{
    size_t cap = 1 << 16, got;
    char *text = malloc(cap);
    *n = 0;
    while (text && (got = fread(text + *n, 1, cap - *n - 1, f)) > 0) {
        *n += got;
        if (*n + 1 >= cap) {
            char *t = realloc(text, cap *= 2);
            if (t == NULL)
                free(text);
            text = t;
        }
    }
    if (text)
        text[*n] = '\0';
    return text;
}

static literal_stream *stream_of(parse_ctx *x, const config_setting_t *s)
{
    if (x == NULL)
        return NULL;
    const char *file = config_setting_source_file(s);
    if (file == NULL)
        return &x->stream[0];
    for (int i = 1; i < x->nstream; i++)
        if (strcmp(x->stream[i].file, file) == 0)
            return &x->stream[i];
    if (x->nstream >= LITERAL_STREAMS)
        return NULL;
    literal_stream *ls = &x->stream[x->nstream++];
    ls->file = strdup(file);
    char path[2048];
    if (file[0] != '/' && x->include_dir && *x->include_dir)
        snprintf(path, sizeof path, "%s/%s", x->include_dir, file);
    else
        snprintf(path, sizeof path, "%s", file);
    FILE *f = fopen(path, "rb");
    if (f && ls->file) {
        size_t n;
        ls->owned = read_whole(f, &n);
    }
    if (f)
        fclose(f);
    ls->pos = ls->owned;
    ls->ok = ls->owned != NULL;
    return ls;
}

/* Does the literal look like a value of libconfig type type? */
static int literal_fits(const char *lit, size_t n, int type)
{
    switch (type) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
    case CONFIG_TYPE_FLOAT: return n > 0 && strchr("+-.0123456789", lit[0]) != NULL;
    case CONFIG_TYPE_BOOL: return n > 0 && strchr("tTfF", lit[0]) != NULL;
    case CONFIG_TYPE_STRING: return n > 0 && lit[0] == '"';
    default: return 0;
    }
}

/* The literal of scalar setting s as written, into out (NUL-terminated, cut to size), or NULL. */
static const char *literal_of(parse_ctx *x, const config_setting_t *s, char *out, size_t size)
{
    literal_stream *ls = stream_of(x, s);
    if (ls == NULL || !ls->ok)
        return NULL;
    size_t n;
    const char *lit = next_literal(&ls->pos, &n);
    if (lit == NULL || !literal_fits(lit, n, config_setting_type(s))) {
        ls->ok = 0;
        return NULL;
    }
    if (n >= size)
        n = size - 1;
    memcpy(out, lit, n);
    out[n] = '\0';
    return out;
}

/* The value of an integer setting: libconfig's, or the literal's where libconfig wrapped it
 * (a decimal literal beyond 32 bits without the L suffix). *exact = 0 if it lies beyond int64. */
static double integer_value(const config_setting_t *s, const char *lit, int *exact)
{
    *exact = 1;
    double x = (double)config_setting_get_int64(s);
    if (lit == NULL)
        return x;
    const char *d = lit + (lit[0] == '-' || lit[0] == '+');
    if (d[0] == '0' && (d[1] == 'x' || d[1] == 'X'))
        return x; /* hexadecimal: a bit pattern, as libconfig reads it */
    errno = 0;
    char *end;
    long long v = strtoll(lit, &end, 10);
    if (end == lit)
        return x;
    if (errno == ERANGE) {
        *exact = 0;
        return strtod(lit, NULL);
    }
    return (double)v;
}

static void format_limit(char *out, size_t size, double x, int integer)
{
    if (isinf(x))
        snprintf(out, size, "%sinf", x < 0 ? "-" : "");
    else if (integer)
        snprintf(out, size, "%.0f", x);
    else
        snprintf(out, size, "%.15g", x);
}

static int out_of_range(const gf_case_key *k, const char *where, const char *what, const char *written, double x,
                        double lo, double hi, gf_error *err)
{
    char value[96], a[40], b[40];
    const int integer = k->type == GF_KEY_INT;
    if (written)
        quote_text(written, strlen(written), value, sizeof value);
    else
        format_limit(value, sizeof value, x, integer);
    format_limit(a, sizeof a, lo, integer);
    format_limit(b, sizeof b, hi, integer);
    return GF_ERROR(err, GF_EINVAL, "%s: key '%s'%s = %s is out of range [%s, %s]%s%s", where, k->name, what, value, a,
                    b, k->unit && *k->unit ? " " : "", k->unit ? k->unit : "");
}

/* Values of an array key against its value rules (gf_case_key_items). */
static int check_items(const gf_case_key *k, const double *v, int n, char (*written)[96], const char *where,
                       gf_error *err)
{
    const gf_case_items *r = gf_case_key_items(k->name);
    if (r == NULL)
        return GF_OK;
    for (int i = 0; i < n; i++) {
        if (!(v[i] >= r->min && v[i] <= r->max)) {
            char what[32];
            snprintf(what, sizeof what, " element %d", i + 1);
            return out_of_range(k, where, what, written[i][0] ? written[i] : NULL, v[i], r->min, r->max, err);
        }
        for (int j = 0; r->distinct != 0 && j < i; j++) {
            const double d = r->distinct > 0 ? remainder(v[i] - v[j], r->distinct) : v[i] - v[j];
            if (fabs(d) <= 1e-9 * (r->distinct > 0 ? r->distinct : fmax(1, fabs(v[i]))))
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' elements %d (%.15g) and %d (%.15g) are the same%s", where,
                                k->name, j + 1, v[j], i + 1, v[i],
                                r->distinct > 0 ? " direction (angles are taken modulo 360)" : " value");
        }
    }
    return GF_OK;
}

/* Check and store one libconfig setting into v for key k. where = "file:line"; x the
 * literals of the text (NULL: none, the messages print the values). */
static int store_setting(const gf_case_key *k, const config_setting_t *s, case_value *v, const char *where,
                         parse_ctx *x_ctx, gf_error *err)
{
    int type = config_setting_type(s);
    char written[96];
    const char *lit = NULL;
    if (type != CONFIG_TYPE_ARRAY && type != CONFIG_TYPE_LIST && type != CONFIG_TYPE_GROUP)
        lit = literal_of(x_ctx, s, written, sizeof written);
    switch (k->type) {
    case GF_KEY_DOUBLE:
    case GF_KEY_INT: {
        double x;
        int exact = 1;
        if (type == CONFIG_TYPE_INT || type == CONFIG_TYPE_INT64) {
            x = integer_value(s, lit, &exact);
            if (!exact && k->type == GF_KEY_INT)
                return out_of_range(k, where, "", lit, x, k->min, k->max, err);
        } else if (type == CONFIG_TYPE_FLOAT && k->type == GF_KEY_DOUBLE) {
            x = config_setting_get_float(s);
            if (!isfinite(x)) /* a literal beyond the double range, e.g. 1e999 */
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' = %s is not a finite number%s", where, k->name,
                                lit ? lit : "inf", isinf(k->max) ? " (write \"inf\" for no limit)" : "");
        } else if (type == CONFIG_TYPE_STRING && k->type == GF_KEY_DOUBLE && isinf(k->max) &&
                   (strcmp(config_setting_get_string(s), "inf") == 0 ||
                    strcmp(config_setting_get_string(s), "infinite") == 0))
            x = INFINITY;
        else
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' must be %s (%s)", where, k->name,
                            k->type == GF_KEY_INT ? "an integer" : "a number", k->doc);
        if (!(x >= k->min && x <= k->max))
            return out_of_range(k, where, "", lit, x, k->min, k->max, err);
        v->number = x;
        break;
    }
    case GF_KEY_BOOL:
        if (type != CONFIG_TYPE_BOOL)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' must be true or false", where, k->name);
        v->number = config_setting_get_bool(s);
        break;
    case GF_KEY_STRING: {
        if (type != CONFIG_TYPE_STRING)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' must be a string in quotes%s%s", where, k->name,
                            k->choices ? ", one of " : "", k->choices ? k->choices : "");
        const char *t = config_setting_get_string(s);
        size_t len = strlen(t);
        char shown[96];
        if (len > GF_CASE_STRING_MAX)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' is %zu bytes long (\"%s\"): strings hold at most %d", where,
                            k->name, len, quote_text(t, len, shown, 40), GF_CASE_STRING_MAX);
        /* strings are printable text (a tab allowed): what later messages echo of a name, a
         * path or a description can then never hold a terminal control sequence */
        for (size_t i = 0; i < len; i++)
            if (((unsigned char)t[i] < 0x20 && t[i] != '\t') || t[i] == 0x7f)
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' = \"%s\" holds the control byte 0x%02x (byte %zu): strings are "
                                "printable text", where, k->name, quote_text(t, len, shown, sizeof shown),
                                (unsigned char)t[i], i + 1);
        if (!choice_ok(k->choices, t))
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' = \"%s\" is not one of %s", where, k->name,
                            quote_text(t, len, shown, sizeof shown), k->choices);
        char *copy = strdup(t);
        if (copy == NULL)
            return GF_ERROR(err, GF_ENOMEM, "out of memory");
        free(v->text);
        v->text = copy;
        break;
    }
    case GF_KEY_DOUBLES: {
        if (type != CONFIG_TYPE_ARRAY && type != CONFIG_TYPE_LIST)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' must be an array of numbers like [1.0, 2.0]", where,
                            k->name);
        int n = config_setting_length(s);
        if (n < k->min || n > k->max)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' has %d values, expected %.0f to %.0f", where, k->name, n,
                            k->min, k->max);
        double *a = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
        char(*w)[96] = malloc(sizeof *w * (size_t)(n > 0 ? n : 1));
        if (a == NULL || w == NULL) {
            free(a), free(w);
            return GF_ERROR(err, GF_ENOMEM, "no memory for the %d values of key '%s'", n, k->name);
        }
        int rc = GF_OK;
        for (int i = 0; i < n && rc == GF_OK; i++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
            int et = config_setting_type(e);
            const char *el = NULL;
            if (et != CONFIG_TYPE_ARRAY && et != CONFIG_TYPE_LIST && et != CONFIG_TYPE_GROUP)
                el = literal_of(x_ctx, e, w[i], sizeof w[i]);
            if (el == NULL)
                w[i][0] = '\0';
            int exact = 1;
            if (et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64)
                a[i] = integer_value(e, el, &exact);
            else if (et == CONFIG_TYPE_FLOAT)
                a[i] = config_setting_get_float(e);
            else {
                rc = GF_ERROR(err, GF_EINVAL, "%s: key '%s' element %d is not a number", where, k->name, i + 1);
                break;
            }
            if (!isfinite(a[i]))
                rc = GF_ERROR(err, GF_EINVAL, "%s: key '%s' element %d = %s is not finite", where, k->name, i + 1,
                              el ? el : "inf");
        }
        if (rc == GF_OK)
            rc = check_items(k, a, n, w, where, err);
        free(w);
        if (rc) {
            free(a);
            return rc;
        }
        free(v->array);
        v->array = a;
        v->count = n;
        break;
    }
    default:
        return GF_ERROR(err, GF_EINTERNAL, "key '%s' has an unknown schema type", k->name);
    }
    v->set = 1;
    return GF_OK;
}

/* Walk a group: every leaf must be a schema key. */
static int walk(gf_case *c, const config_setting_t *group, const char *prefix, const char *fallback_file,
                parse_ctx *x, gf_error *err)
{
    int n = config_setting_length(group);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(group, (unsigned)i);
        const char *name = config_setting_name(s);
        char path[512];
        snprintf(path, sizeof path, "%s%s%s", prefix, *prefix ? "." : "", name ? name : "?");
        const char *file = config_setting_source_file(s);
        char where[1200];
        snprintf(where, sizeof where, "%s:%u", file ? file : fallback_file, config_setting_source_line(s));
        int k = case_key_index(c, path);
        if (k < 0 && config_setting_type(s) == CONFIG_TYPE_GROUP) {
            int rc = walk(c, s, path, fallback_file, x, err);
            if (rc)
                return rc;
            continue;
        }
        if (k < 0) {
            const char *hint = suggest(path);
            return GF_ERROR(err, GF_EINVAL, "%s: unknown key '%s'%s%s%s (gyroflume case --keys lists them)", where,
                            path, hint ? " (did you mean '" : "", hint ? hint : "", hint ? "'?)" : "");
        }
        int rc = store_setting(gf_case_schema(&n) + k, s, &c->values[k], where, x, err);
        n = config_setting_length(group);
        if (rc)
            return rc;
    }
    return GF_OK;
}

typedef struct text_buffer {
    char *data;
    size_t len, cap;
} text_buffer;

/* n bytes of s at the end of b (kept NUL-terminated); on no memory b stays as it was */
static void append_n(text_buffer *b, const char *s, size_t n)
{
    if (b->len + n + 1 > b->cap) {
        size_t cap = (b->cap ? 2 * b->cap : 1024) + n;
        char *d = realloc(b->data, cap);
        if (d == NULL)
            return;
        b->data = d, b->cap = cap;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

static void append(text_buffer *b, const char *s) { append_n(b, s, strlen(s)); }

/* The default of schema row i parsed alone (its text "v = DEFAULT;"): the messages of a default
 * that does not parse or does not fit its key. */
static int parse_fallback(gf_case_defaults *c, int i, gf_error *err)
{
    const gf_case_key *k = gf_case_schema(NULL) + i;
    config_t cfg;
    config_init(&cfg);
    char text[512];
    snprintf(text, sizeof text, "v = %s;", k->fallback);
    int rc = GF_OK;
    if (config_read_string(&cfg, text) != CONFIG_TRUE)
        rc = GF_ERROR(err, GF_EINTERNAL, "schema default of '%s' (%s) does not parse: %s", k->name, k->fallback,
                      config_error_text(&cfg));
    else {
        parse_ctx x;
        ctx_init(&x, text);
        rc = store_setting(k, config_lookup(&cfg, "v"), &c->fallback[i], "schema default", &x, err);
        ctx_free(&x);
    }
    config_destroy(&cfg);
    return rc;
}

/* Every schema default, parsed as one text, the list "v = (DEFAULT0, DEFAULT1, ...);" (one
 * libconfig parse a case instead of one a key: a case is allocated for every file read; a list,
 * not a group of named settings, because libconfig finds a group's members by a linear search at
 * each one it adds). Its elements reach store_setting in the order of their literals, as one
 * key's text does. Should the whole not parse or a default not fit, the defaults are parsed one
 * by one for the message naming it. */
static int parse_fallbacks(gf_case_defaults *c, gf_error *err)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    text_buffer b = {0};
    append(&b, "v = (");
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (keys[i].fallback == NULL)
            continue;
        append(&b, m++ ? ",\n" : "\n");
        append(&b, keys[i].fallback);
    }
    append(&b, ");\n");
    int rc = GF_OK;
    if (b.data) {
        config_t cfg;
        config_init(&cfg);
        const config_setting_t *list = NULL;
        if (config_read_string(&cfg, b.data) == CONFIG_TRUE && (list = config_lookup(&cfg, "v")) != NULL &&
            config_setting_length(list) == m) {
            parse_ctx x;
            ctx_init(&x, b.data);
            gf_error quiet = {0};
            for (int i = 0, j = 0; i < n && rc == GF_OK; i++)
                if (keys[i].fallback != NULL)
                    rc = store_setting(&keys[i], config_setting_get_elem(list, (unsigned)j++), &c->fallback[i],
                                       "schema default", &x, &quiet);
            ctx_free(&x);
        } else
            rc = GF_EINTERNAL;
        config_destroy(&cfg);
        free(b.data);
        if (rc == GF_OK)
            return GF_OK;
    }
    for (int i = 0; i < n; i++) /* (out of memory for the text, or a default that is wrong) */
        if (keys[i].fallback != NULL && (rc = parse_fallback(c, i, err)) != GF_OK)
            return rc;
    return GF_OK;
}

gf_case_defaults *gf_case_schema_defaults_alloc(gf_error *err)
{
    gf_case_defaults *d = gf_calloc(1, sizeof *d, err);
    if (d == NULL)
        return NULL;
    gf_case_schema(&d->nkeys);
    d->fallback = gf_calloc((size_t)d->nkeys, sizeof(case_value), err);
    if (!d->fallback || build_index(d, err) != GF_OK || parse_fallbacks(d, err) != GF_OK) {
        gf_case_defaults_free(&d);
        return NULL;
    }
    return d;
}

void gf_case_defaults_free(gf_case_defaults **pd)
{
    if (pd == NULL || *pd == NULL)
        return;
    gf_case_defaults *d = *pd;
    for (int i = 0; d->fallback && i < d->nkeys; i++)
        free(d->fallback[i].text), free(d->fallback[i].array);
    free(d->fallback);
    free(d->slot);
    free(d);
    *pd = NULL;
}

gf_case *gf_case_alloc_with_defaults(const gf_case_defaults *defaults, gf_error *err)
{
    if (defaults == NULL) {
        GF_ERROR(err, GF_EINVAL, "gf_case_alloc_with_defaults: no defaults (gf_case_schema_defaults_alloc)");
        return NULL;
    }
    gf_case *c = gf_calloc(1, sizeof *c, err);
    if (c == NULL)
        return NULL;
    c->defaults = defaults;
    c->nkeys = defaults->nkeys;
    c->values = gf_calloc((size_t)c->nkeys, sizeof(case_value), err);
    c->canon = gf_calloc(1, sizeof *c->canon, err);
    if (!c->values || !c->canon) {
        gf_case_free(&c);
        return NULL;
    }
    rebuild_text(c);
    return c;
}

gf_case *gf_case_alloc(gf_error *err)
{
    gf_case_defaults *d = gf_case_schema_defaults_alloc(err);
    if (d == NULL)
        return NULL;
    gf_case *c = gf_case_alloc_with_defaults(d, err);
    if (c == NULL) {
        gf_case_defaults_free(&d);
        return NULL;
    }
    c->own_defaults = d;
    return c;
}

void gf_case_free(gf_case **pc)
{
    if (pc == NULL || *pc == NULL)
        return;
    gf_case *c = *pc;
    for (int i = 0; c->values && i < c->nkeys; i++)
        if (c->values[i].set) /* only a key that was set owns a text or an array */
            free(c->values[i].text), free(c->values[i].array);
    free(c->values);
    if (c->canon)
        free(c->canon->text);
    free(c->canon);
    gf_case_defaults_free(&c->own_defaults);
    free(c);
    *pc = NULL;
}

/* Parse text (the main file's, or a string's) and walk it; name for the messages. */
static int load_text(gf_case *c, config_t *cfg, const char *text, const char *name, gf_error *err)
{
    if (config_read_string(cfg, text) != CONFIG_TRUE) {
        const char *f = config_error_file(cfg);
        if (config_error_type(cfg) == CONFIG_ERR_FILE_IO)
            return GF_ERROR(err, GF_EIO, "%s: cannot read an included case file", f ? f : name);
        const char *why = config_error_text(cfg) ? config_error_text(cfg) : "syntax error";
        return GF_ERROR(err, GF_EPARSE, "%s:%d: %s%s", f ? f : name, config_error_line(cfg), why,
                        strstr(why, "mismatched element type")
                            ? " (the numbers of an array [...] are all integers or all decimals: write 0.0, not 0)"
                            : "");
    }
    parse_ctx x;
    ctx_init(&x, text);
    x.include_dir = config_get_include_dir(cfg);
    int rc = walk(c, config_root_setting(cfg), "", name, &x, err);
    ctx_free(&x);
    rebuild_text(c);
    return rc;
}

int gf_case_load_file(gf_case *c, const char *path, gf_error *err)
{
    /* The file is read whole and parsed as a string: libconfig's scanner reading a file
     * rescans a long token from its start at every buffer refill (quadratic in a long string),
     * from memory it is linear. */
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return GF_ERROR(err, GF_EIO, "%s: cannot read the case file (%s)", path, strerror(errno));
    size_t n;
    char *text = read_whole(f, &n);
    const int failed = ferror(f);
    const int read_errno = errno;
    fclose(f);
    if (text == NULL)
        return GF_ERROR(err, GF_ENOMEM, "%s: no memory to read the case file", path);
    if (failed) {
        free(text);
        return GF_ERROR(err, GF_EIO, "%s: cannot read the case file (%s)", path, strerror(read_errno));
    }
    const char *nul = memchr(text, '\0', n);
    if (nul) {
        int line = 1;
        for (const char *p = text; p < nul; p++)
            line += *p == '\n';
        free(text);
        return GF_ERROR(err, GF_EPARSE, "%s:%d: a NUL byte: a case file is text", path, line);
    }
    config_t cfg;
    config_init(&cfg);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) {
        *slash = '\0';
        config_set_include_dir(&cfg, dir);
    }
    int rc = load_text(c, &cfg, text, path, err);
    config_destroy(&cfg);
    free(text);
    if (rc == GF_OK)
        snprintf(c->source, sizeof c->source, "%s", path);
    return rc;
}

int gf_case_load_string(gf_case *c, const char *text, const char *name, gf_error *err)
{
    config_t cfg;
    config_init(&cfg);
    int rc = load_text(c, &cfg, text, name ? name : "(string)", err);
    config_destroy(&cfg);
    return rc;
}

/* The schema row of key for an override (from: "--set key=..." for the messages). */
static int override_key(const gf_case *c, const char *key, const char *from, gf_error *err)
{
    int k = case_key_index(c, key);
    if (k < 0) {
        const char *hint = suggest(key);
        char shown[96];
        return GF_ERROR(err, GF_EINVAL, "%s: unknown key '%s'%s%s%s", from, quote_text(key, strlen(key), shown, sizeof shown),
                        hint ? " (did you mean '" : "", hint ? hint : "", hint ? "'?)" : ""),
               -1;
    }
    return k;
}

int gf_case_set_string(gf_case *c, const char *key, const char *value, gf_error *err)
{
    char where[300];
    snprintf(where, sizeof where, "--set %s", key);
    int k = override_key(c, key, where, err);
    if (k < 0)
        return err->code;
    const gf_case_key *spec = gf_case_schema(NULL) + k;
    if (spec->type != GF_KEY_STRING)
        return GF_ERROR(err, GF_EINVAL, "%s: key '%s' is not a string", where, key);
    config_t cfg;
    config_init(&cfg);
    config_setting_t *s = config_setting_add(config_root_setting(&cfg), "v", CONFIG_TYPE_STRING);
    int rc;
    if (s == NULL || config_setting_set_string(s, value) != CONFIG_TRUE)
        rc = GF_ERROR(err, GF_ENOMEM, "%s: no memory for the value", where);
    else
        rc = store_setting(spec, s, &c->values[k], where, NULL, err);
    config_destroy(&cfg);
    rebuild_text(c);
    return rc;
}

int gf_case_set(gf_case *c, const char *assignment, gf_error *err)
{
    char shown[96];
    const char *eq = strchr(assignment, '=');
    if (eq == NULL || eq == assignment)
        return GF_ERROR(err, GF_EINVAL, "--set '%s': expected key=value",
                        quote_text(assignment, strlen(assignment), shown, sizeof shown));
    char key[256];
    size_t klen = (size_t)(eq - assignment);
    if (klen >= sizeof key)
        return GF_ERROR(err, GF_EINVAL, "--set '%s': key too long", quote_text(assignment, klen, shown, sizeof shown));
    memcpy(key, assignment, klen);
    key[klen] = '\0';
    char from[400];
    snprintf(from, sizeof from, "--set %s", quote_text(assignment, strlen(assignment), shown, sizeof shown));
    int k = override_key(c, key, from, err);
    if (k < 0)
        return err->code;
    const gf_case_key *spec = gf_case_schema(NULL) + k;
    const char *value = eq + 1;
    /* A bare word for a string key is the string itself. */
    if (spec->type == GF_KEY_STRING && value[0] != '"')
        return gf_case_set_string(c, key, value, err);
    size_t size = strlen(value) + 16;
    char *text = malloc(size);
    if (text == NULL)
        return GF_ERROR(err, GF_ENOMEM, "%s: no memory", from);
    if (spec->type == GF_KEY_DOUBLE && (strcmp(value, "inf") == 0 || strcmp(value, "infinite") == 0))
        snprintf(text, size, "v = \"inf\";");
    else if (spec->type == GF_KEY_DOUBLES && value[0] != '[')
        snprintf(text, size, "v = [%s];", value);
    else
        snprintf(text, size, "v = %s;", value);
    config_t cfg;
    config_init(&cfg);
    int rc;
    if (config_read_string(&cfg, text) != CONFIG_TRUE ||
        config_setting_length(config_root_setting(&cfg)) != 1)
        rc = GF_ERROR(err, GF_EINVAL, "%s: cannot read the value '%s'%s%s%s", from,
                      quote_text(value, strlen(value), shown, sizeof shown), config_error_text(&cfg) ? " (" : "",
                      config_error_text(&cfg) ? config_error_text(&cfg) : "", config_error_text(&cfg) ? ")" : "");
    else {
        char where[300];
        snprintf(where, sizeof where, "--set %s", key);
        parse_ctx x;
        ctx_init(&x, text);
        rc = store_setting(spec, config_lookup(&cfg, "v"), &c->values[k], where, &x, err);
        ctx_free(&x);
    }
    config_destroy(&cfg);
    free(text);
    rebuild_text(c);
    return rc;
}

static const case_value *value_of(const gf_case *c, const char *key, int type)
{
    int k = case_key_index(c, key);
    if (k < 0)
        return NULL;
    int n;
    if (gf_case_schema(&n)[k].type != type)
        return NULL;
    if (c->values[k].set)
        return &c->values[k];
    return &c->defaults->fallback[k];
}

double gf_case_double(const gf_case *c, const char *key)
{
    const case_value *v = value_of(c, key, GF_KEY_DOUBLE);
    return v ? v->number : NAN;
}

int gf_case_int(const gf_case *c, const char *key)
{
    const case_value *v = value_of(c, key, GF_KEY_INT);
    return v ? (int)v->number : 0;
}

int gf_case_bool(const gf_case *c, const char *key)
{
    const case_value *v = value_of(c, key, GF_KEY_BOOL);
    return v ? (int)v->number : 0;
}

const char *gf_case_string(const gf_case *c, const char *key)
{
    const case_value *v = value_of(c, key, GF_KEY_STRING);
    return v && v->text ? v->text : "";
}

int gf_case_doubles(const gf_case *c, const char *key, double *out, int max)
{
    const case_value *v = value_of(c, key, GF_KEY_DOUBLES);
    if (v == NULL)
        return 0;
    for (int i = 0; i < v->count && i < max; i++)
        out[i] = v->array[i];
    return v->count;
}

int gf_case_is_set(const gf_case *c, const char *key)
{
    int k = case_key_index(c, key);
    return k >= 0 && c->values[k].set;
}

const char *gf_case_source(const gf_case *c) { return c->source; }

/* Canonical text: every explicitly set key, sorted by name, as nested libconfig groups,
 * numbers in their shortest exact form (gf_format_double: 4.4, not 4.4000000000000004; the
 * text reads back to the same doubles), so that the same case always hashes the same. */
static void format_number(char *out, size_t size, double x, int integer)
{
    if (isinf(x))
        snprintf(out, size, "\"inf\"");
    else if (integer)
        snprintf(out, size, "%lld", (long long)x);
    else {
        gf_format_double(out, size, x);
        if (!strpbrk(out, ".eEn"))
            strncat(out, ".0", size - strlen(out) - 1);
    }
}

static int compare_names(const void *a, const void *b)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    return strcmp(keys[*(const int *)a].name, keys[*(const int *)b].name);
}

/* Canonical text and hash of the case's values into its cache. */
static void build_text(const gf_case *c)
{
    /* the bytes a string's text escapes: the quote, the backslash, the control bytes */
    static const char escaped[] = "\"\\\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a\x0b\x0c\x0d\x0e\x0f\x10"
                                  "\x11\x12\x13\x14\x15\x16\x17\x18\x19\x1a\x1b\x1c\x1d\x1e\x1f\x7f";
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    int *order = malloc(sizeof(int) * (size_t)n);
    if (order == NULL)
        return;
    int m = 0;
    for (int i = 0; i < n; i++)
        if (c->values[i].set)
            order[m++] = i;
    qsort(order, (size_t)m, sizeof(int), compare_names);
    text_buffer b = {0};
    append(&b, "");
    char open[512] = ""; /* currently open group path, "" at root */
    for (int q = 0; q < m; q++) {
        const gf_case_key *k = &keys[order[q]];
        const case_value *v = &c->values[order[q]];
        const char *dot = strrchr(k->name, '.');
        char group[512] = "";
        if (dot)
            snprintf(group, sizeof group, "%.*s", (int)(dot - k->name), k->name);
        if (strcmp(group, open) != 0) {
            if (*open)
                append(&b, "};\n");
            if (*group) {
                append(&b, group);
                append(&b, " = {\n");
            }
            snprintf(open, sizeof open, "%s", group);
        }
        append(&b, *open ? "  " : "");
        append(&b, dot ? dot + 1 : k->name);
        append(&b, " = ");
        char num[64];
        switch (k->type) {
        case GF_KEY_DOUBLE:
        case GF_KEY_INT:
            format_number(num, sizeof num, v->number, k->type == GF_KEY_INT);
            append(&b, num);
            break;
        case GF_KEY_BOOL: append(&b, v->number ? "true" : "false"); break;
        case GF_KEY_STRING:
            append(&b, "\"");
            /* escaped as libconfig reads them back: \" \\ and \xNN for control bytes; the runs
             * between them copied whole */
            for (const char *p = v->text ? v->text : ""; *p;) {
                const size_t run = strcspn(p, escaped);
                append_n(&b, p, run);
                p += run;
                if (*p == '\0')
                    break;
                char ch[8] = {'\\', *p, 0};
                if (*p != '"' && *p != '\\')
                    snprintf(ch, sizeof ch, "\\x%02x", (unsigned char)*p);
                append(&b, ch);
                p++;
            }
            append(&b, "\"");
            break;
        case GF_KEY_DOUBLES:
            append(&b, "[");
            for (int i = 0; i < v->count; i++) {
                format_number(num, sizeof num, v->array[i], 0);
                append(&b, i ? ", " : "");
                append(&b, num);
            }
            append(&b, "]");
            break;
        }
        append(&b, ";\n");
    }
    if (*open)
        append(&b, "};\n");
    free(order);
    case_canon *t = c->canon;
    free(t->text);
    t->text = b.data;
    if (t->text)
        gf_sha256_hex(t->text, strlen(t->text), t->hash);
    t->stale = 0;
}

const char *gf_case_text(const gf_case *c)
{
    if (c->canon->stale)
        build_text(c);
    return c->canon->text ? c->canon->text : "";
}

const char *gf_case_hash(const gf_case *c)
{
    if (c->canon->stale)
        build_text(c);
    return c->canon->hash;
}
