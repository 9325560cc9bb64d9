#include "solver/base/json.h"

#include <math.h>

#include "solver/base/format.h"

void gf_json_init(gf_json *j, FILE *out, int pretty)
{
    j->out = out;
    j->depth = 0;
    j->pretty = pretty;
    for (int i = 0; i < GF_JSON_DEPTH_MAX; i++)
        j->count[i] = 0;
}

static void indent(gf_json *j)
{
    if (!j->pretty)
        return;
    fputc('\n', j->out);
    for (int i = 0; i < j->depth; i++)
        fputs("  ", j->out);
}

static void write_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\n': fputs("\\n", out); break;
        case '\r': fputs("\\r", out); break;
        case '\t': fputs("\\t", out); break;
        default:
            if (*p < 0x20)
                fprintf(out, "\\u%04x", *p);
            else
                fputc(*p, out);
        }
    }
    fputc('"', out);
}

/* Separator, indentation and key before an item. */
static void item(gf_json *j, const char *key)
{
    if (j->depth > 0 && j->count[j->depth] > 0)
        fputc(',', j->out);
    if (j->depth > 0)
        indent(j);
    j->count[j->depth]++;
    if (key != NULL) {
        write_string(j->out, key);
        fputs(j->pretty ? ": " : ":", j->out);
    }
}

static void open_container(gf_json *j, const char *key, char c)
{
    item(j, key);
    fputc(c, j->out);
    if (j->depth + 1 < GF_JSON_DEPTH_MAX)
        j->depth++;
    j->count[j->depth] = 0;
}

static void close_container(gf_json *j, char c)
{
    int had = j->count[j->depth];
    if (j->depth > 0)
        j->depth--;
    if (had)
        indent(j);
    fputc(c, j->out);
}

void gf_json_object_begin(gf_json *j, const char *key) { open_container(j, key, '{'); }
void gf_json_object_end(gf_json *j) { close_container(j, '}'); }
void gf_json_array_begin(gf_json *j, const char *key) { open_container(j, key, '['); }
void gf_json_array_end(gf_json *j) { close_container(j, ']'); }

/* The shortest text that reads back as v (gf_format_double: exact, no negative zero). */
static void raw_number(FILE *out, double v)
{
    if (isfinite(v)) {
        char s[GF_FORMAT_DOUBLE_MAX];
        gf_format_double(s, sizeof s, v);
        fputs(s, out);
    } else {
        fputs("null", out);
    }
}

void gf_json_number(gf_json *j, const char *key, double value)
{
    item(j, key);
    raw_number(j->out, value);
}

void gf_json_int(gf_json *j, const char *key, long long value)
{
    item(j, key);
    fprintf(j->out, "%lld", value);
}

void gf_json_bool(gf_json *j, const char *key, int value)
{
    item(j, key);
    fputs(value ? "true" : "false", j->out);
}

void gf_json_string(gf_json *j, const char *key, const char *value)
{
    item(j, key);
    write_string(j->out, value ? value : "");
}

void gf_json_null(gf_json *j, const char *key)
{
    item(j, key);
    fputs("null", j->out);
}

void gf_json_numbers(gf_json *j, const char *key, const double *values, int n)
{
    item(j, key);
    fputc('[', j->out);
    for (int i = 0; i < n; i++) {
        if (i)
            fputs(j->pretty ? ", " : ",", j->out);
        raw_number(j->out, values[i]);
    }
    fputc(']', j->out);
}

void gf_json_matrix(gf_json *j, const char *key, const double *values, int rows, int cols)
{
    gf_json_array_begin(j, key);
    for (int r = 0; r < rows; r++)
        gf_json_numbers(j, NULL, values + (size_t)r * cols, cols);
    gf_json_array_end(j);
}

void gf_json_finish(gf_json *j)
{
    fputc('\n', j->out);
    fflush(j->out);
}
