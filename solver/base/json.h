/* A small streaming JSON writer for the --json output of every command.
 * Keys and values are written in call order; commas and nesting are tracked here,
 * so callers only say what they mean. Numbers are written in their shortest exact form
 * (gf_format_double: 0.1 as 0.1, every double read back unchanged, no -0). Non-finite
 * numbers are written as null (JSON has no NaN), which a reader then sees as missing
 * rather than as garbage. */
#ifndef GF_JSON_H
#define GF_JSON_H

#include <stdio.h>

#define GF_JSON_DEPTH_MAX 32

typedef struct gf_json {
    FILE *out;                         /* where the text goes */
    int depth;                         /* current nesting depth */
    int count[GF_JSON_DEPTH_MAX];      /* items written so far at each depth */
    int pretty;                        /* 1: newlines and indentation */
} gf_json;

void gf_json_init(gf_json *j, FILE *out, int pretty);
void gf_json_object_begin(gf_json *j, const char *key); /* key NULL inside an array or at top level */
void gf_json_object_end(gf_json *j);
void gf_json_array_begin(gf_json *j, const char *key);
void gf_json_array_end(gf_json *j);
void gf_json_number(gf_json *j, const char *key, double value);     /* shortest exact, null if not finite */
void gf_json_int(gf_json *j, const char *key, long long value);
void gf_json_bool(gf_json *j, const char *key, int value);
void gf_json_string(gf_json *j, const char *key, const char *value); /* escaped */
void gf_json_null(gf_json *j, const char *key);
/* An array of n numbers, on one line. */
void gf_json_numbers(gf_json *j, const char *key, const double *values, int n);
/* A rows x cols matrix (row-major) as an array of arrays. */
void gf_json_matrix(gf_json *j, const char *key, const double *values, int rows, int cols);
/* Finish the document (a newline). */
void gf_json_finish(gf_json *j);

#endif
