/* Case files: libconfig parsing, schema checking, overrides, canonical text and hash. */
#include "cases/case.h"

#include <ctype.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/format.h"
#include "solver/base/sha256.h"

#define GF_CASE_ARRAY_MAX 64

typedef struct case_value {
    int set;                       /* 1 if set by the file or an override */
    double number;                 /* GF_KEY_DOUBLE, GF_KEY_INT (as double), GF_KEY_BOOL (0/1) */
    char *text;                    /* GF_KEY_STRING (owned) */
    int count;                     /* GF_KEY_DOUBLES: number of values */
    double array[GF_CASE_ARRAY_MAX]; /* GF_KEY_DOUBLES values */
} case_value;

struct gf_case {
    int nkeys;           /* rows of the schema */
    case_value *values;  /* [nkeys] explicit values */
    case_value *fallback;/* [nkeys] parsed schema defaults */
    char source[1024];   /* file the case came from, "" for a string */
    char *text;          /* canonical text, rebuilt on demand */
    char hash[65];       /* SHA-256 of text (rebuilt after every load and set) */
};

static void rebuild_text(gf_case *c);

static int key_index(const char *name)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    for (int i = 0; i < n; i++)
        if (strcmp(keys[i].name, name) == 0)
            return i;
    return -1;
}

const gf_case_key *gf_case_find_key(const char *name)
{
    int i = key_index(name);
    int n;
    return i < 0 ? NULL : gf_case_schema(&n) + i;
}

/* Edit distance (Levenshtein), for "did you mean" hints; strings are short. */
static int edit_distance(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > 127 || nb > 127)
        return 1000;
    int row[128];
    for (size_t j = 0; j <= nb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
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
        int d = edit_distance(name, keys[i].name);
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

/* Check and store one libconfig setting into v for key k. where = "file:line". */
static int store_setting(const gf_case_key *k, const config_setting_t *s, case_value *v, const char *where,
                         gf_error *err)
{
    int type = config_setting_type(s);
    switch (k->type) {
    case GF_KEY_DOUBLE:
    case GF_KEY_INT: {
        double x;
        if (type == CONFIG_TYPE_INT || type == CONFIG_TYPE_INT64)
            x = (double)config_setting_get_int64(s);
        else if (type == CONFIG_TYPE_FLOAT && k->type == GF_KEY_DOUBLE) {
            x = config_setting_get_float(s);
            if (!isfinite(x)) /* a literal beyond the double range, e.g. 1e999 */
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' is not a finite number%s", where, k->name,
                                isinf(k->max) ? " (write \"inf\" for no limit)" : "");
        } else if (type == CONFIG_TYPE_STRING && k->type == GF_KEY_DOUBLE && isinf(k->max) &&
                 (strcmp(config_setting_get_string(s), "inf") == 0 ||
                  strcmp(config_setting_get_string(s), "infinite") == 0))
            x = INFINITY;
        else
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' must be %s (%s)", where, k->name,
                            k->type == GF_KEY_INT ? "an integer" : "a number", k->doc);
        if (!(x >= k->min && x <= k->max))
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' = %g is out of range [%g, %g] %s", where, k->name, x,
                            k->min, k->max, k->unit ? k->unit : "");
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
        if (!choice_ok(k->choices, t))
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' = \"%s\" is not one of %s", where, k->name, t,
                            k->choices);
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
        if (n < k->min || n > k->max || n > GF_CASE_ARRAY_MAX)
            return GF_ERROR(err, GF_EINVAL, "%s: key '%s' has %d values, expected %g to %g", where, k->name, n,
                            k->min, fmin(k->max, GF_CASE_ARRAY_MAX));
        for (int i = 0; i < n; i++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
            int et = config_setting_type(e);
            if (et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64)
                v->array[i] = (double)config_setting_get_int64(e);
            else if (et == CONFIG_TYPE_FLOAT)
                v->array[i] = config_setting_get_float(e);
            else
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' element %d is not a number", where, k->name, i + 1);
            if (!isfinite(v->array[i]))
                return GF_ERROR(err, GF_EINVAL, "%s: key '%s' element %d is not finite", where, k->name, i + 1);
        }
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
                gf_error *err)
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
        int k = key_index(path);
        if (k < 0 && config_setting_type(s) == CONFIG_TYPE_GROUP) {
            int rc = walk(c, s, path, fallback_file, err);
            if (rc)
                return rc;
            continue;
        }
        if (k < 0) {
            const char *hint = suggest(path);
            return GF_ERROR(err, GF_EINVAL, "%s: unknown key '%s'%s%s%s (gyroflume case --keys lists them)", where,
                            path, hint ? " (did you mean '" : "", hint ? hint : "", hint ? "'?)" : "");
        }
        int rc = store_setting(gf_case_schema(&n) + k, s, &c->values[k], where, err);
        n = config_setting_length(group);
        if (rc)
            return rc;
    }
    return GF_OK;
}

static int parse_fallbacks(gf_case *c, gf_error *err)
{
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    for (int i = 0; i < n; i++) {
        if (keys[i].fallback == NULL)
            continue;
        config_t cfg;
        config_init(&cfg);
        char text[512];
        snprintf(text, sizeof text, "v = %s;", keys[i].fallback);
        int rc = GF_OK;
        if (config_read_string(&cfg, text) != CONFIG_TRUE)
            rc = GF_ERROR(err, GF_EINTERNAL, "schema default of '%s' (%s) does not parse: %s", keys[i].name,
                          keys[i].fallback, config_error_text(&cfg));
        else
            rc = store_setting(&keys[i], config_lookup(&cfg, "v"), &c->fallback[i], "schema default", err);
        config_destroy(&cfg);
        if (rc)
            return rc;
    }
    return GF_OK;
}

gf_case *gf_case_alloc(gf_error *err)
{
    gf_case *c = gf_calloc(1, sizeof *c, err);
    if (c == NULL)
        return NULL;
    gf_case_schema(&c->nkeys);
    c->values = gf_calloc((size_t)c->nkeys, sizeof(case_value), err);
    c->fallback = gf_calloc((size_t)c->nkeys, sizeof(case_value), err);
    if (!c->values || !c->fallback || parse_fallbacks(c, err) != GF_OK) {
        gf_case_free(&c);
        return NULL;
    }
    rebuild_text(c);
    return c;
}

void gf_case_free(gf_case **pc)
{
    if (pc == NULL || *pc == NULL)
        return;
    gf_case *c = *pc;
    for (int i = 0; c->values && i < c->nkeys; i++)
        free(c->values[i].text);
    for (int i = 0; c->fallback && i < c->nkeys; i++)
        free(c->fallback[i].text);
    free(c->values);
    free(c->fallback);
    free(c->text);
    free(c);
    *pc = NULL;
}

static int load(gf_case *c, config_t *cfg, int ok, const char *name, gf_error *err)
{
    if (!ok) {
        const char *f = config_error_file(cfg);
        if (config_error_type(cfg) == CONFIG_ERR_FILE_IO)
            return GF_ERROR(err, GF_EIO, "%s: cannot read the case file", f ? f : name);
        return GF_ERROR(err, GF_EPARSE, "%s:%d: %s", f ? f : name, config_error_line(cfg), config_error_text(cfg));
    }
    int rc = walk(c, config_root_setting(cfg), "", name, err);
    rebuild_text(c);
    return rc;
}

int gf_case_load_file(gf_case *c, const char *path, gf_error *err)
{
    config_t cfg;
    config_init(&cfg);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) {
        *slash = '\0';
        config_set_include_dir(&cfg, dir);
    }
    int rc = load(c, &cfg, config_read_file(&cfg, path) == CONFIG_TRUE, path, err);
    config_destroy(&cfg);
    if (rc == GF_OK)
        snprintf(c->source, sizeof c->source, "%s", path);
    return rc;
}

int gf_case_load_string(gf_case *c, const char *text, const char *name, gf_error *err)
{
    config_t cfg;
    config_init(&cfg);
    int rc = load(c, &cfg, config_read_string(&cfg, text) == CONFIG_TRUE, name ? name : "(string)", err);
    config_destroy(&cfg);
    return rc;
}

int gf_case_set(gf_case *c, const char *assignment, gf_error *err)
{
    const char *eq = strchr(assignment, '=');
    if (eq == NULL || eq == assignment)
        return GF_ERROR(err, GF_EINVAL, "--set '%s': expected key=value", assignment);
    char key[256];
    size_t klen = (size_t)(eq - assignment);
    if (klen >= sizeof key)
        return GF_ERROR(err, GF_EINVAL, "--set '%s': key too long", assignment);
    memcpy(key, assignment, klen);
    key[klen] = '\0';
    int k = key_index(key);
    if (k < 0) {
        const char *hint = suggest(key);
        return GF_ERROR(err, GF_EINVAL, "--set %s: unknown key '%s'%s%s%s", assignment, key,
                        hint ? " (did you mean '" : "", hint ? hint : "", hint ? "'?)" : "");
    }
    const gf_case_key *spec = gf_case_find_key(key);
    const char *value = eq + 1;
    /* A bare word for a string key is taken as the string. */
    char text[2048];
    if (spec->type == GF_KEY_STRING && value[0] != '"')
        snprintf(text, sizeof text, "v = \"%s\";", value);
    else if (spec->type == GF_KEY_DOUBLE && (strcmp(value, "inf") == 0 || strcmp(value, "infinite") == 0))
        snprintf(text, sizeof text, "v = \"inf\";");
    else if (spec->type == GF_KEY_DOUBLES && value[0] != '[')
        snprintf(text, sizeof text, "v = [%s];", value);
    else
        snprintf(text, sizeof text, "v = %s;", value);
    config_t cfg;
    config_init(&cfg);
    int rc;
    if (config_read_string(&cfg, text) != CONFIG_TRUE)
        rc = GF_ERROR(err, GF_EINVAL, "--set %s: cannot read the value '%s' (%s)", assignment, value,
                      config_error_text(&cfg));
    else {
        char where[300];
        snprintf(where, sizeof where, "--set %s", key);
        rc = store_setting(spec, config_lookup(&cfg, "v"), &c->values[k], where, err);
    }
    config_destroy(&cfg);
    rebuild_text(c);
    return rc;
}

static const case_value *value_of(const gf_case *c, const char *key, int type)
{
    int k = key_index(key);
    if (k < 0)
        return NULL;
    int n;
    if (gf_case_schema(&n)[k].type != type)
        return NULL;
    if (c->values[k].set)
        return &c->values[k];
    return &c->fallback[k];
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
    int k = key_index(key);
    return k >= 0 && c->values[k].set;
}

const char *gf_case_source(const gf_case *c) { return c->source; }

/* Canonical text: every explicitly set key, sorted by name, as nested libconfig groups,
 * numbers in their shortest exact form (gf_format_double: 4.4, not 4.4000000000000004; the
 * text reads back to the same doubles), so that the same case always hashes the same. */
typedef struct text_buffer {
    char *data;
    size_t len, cap;
} text_buffer;

static void append(text_buffer *b, const char *s)
{
    size_t n = strlen(s);
    if (b->len + n + 1 > b->cap) {
        size_t cap = (b->cap ? 2 * b->cap : 1024) + n;
        char *d = realloc(b->data, cap);
        if (d == NULL)
            return;
        b->data = d, b->cap = cap;
    }
    memcpy(b->data + b->len, s, n + 1);
    b->len += n;
}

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

static void rebuild_text(gf_case *c)
{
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
            for (const char *p = v->text ? v->text : ""; *p; p++) {
                char ch[3] = {*p, 0, 0};
                if (*p == '"' || *p == '\\')
                    ch[0] = '\\', ch[1] = *p;
                append(&b, ch);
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
    free(c->text);
    c->text = b.data;
    if (c->text)
        gf_sha256_hex(c->text, strlen(c->text), c->hash);
}

const char *gf_case_text(const gf_case *c) { return c->text ? c->text : ""; }

const char *gf_case_hash(const gf_case *c) { return c->hash; }
