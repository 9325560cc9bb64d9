/* A small JSON reader (RFC 8259) for the result lines gyroflume writes itself: batch.jsonl
 * members and the --json objects of the subcommands. Parses a whole text into a tree;
 * numbers as double, null kept as null (our writer writes non-finite numbers as null).
 * Used by `gyroflume batch --resume` and `gyroflume report`. No I/O here. */
#ifndef GF_JSON_READ_H
#define GF_JSON_READ_H

#include "solver/base/status.h"

typedef enum gf_jv_type { GF_JV_NULL = 0, GF_JV_BOOL, GF_JV_NUMBER, GF_JV_STRING, GF_JV_ARRAY, GF_JV_OBJECT } gf_jv_type;

typedef struct gf_jv {
    int type;            /* gf_jv_type */
    double number;       /* GF_JV_NUMBER: the value; GF_JV_BOOL: 0 or 1 */
    char *string;        /* GF_JV_STRING: the unescaped text (UTF-8), owned */
    int n;               /* ARRAY / OBJECT: number of items */
    char **keys;         /* OBJECT: [n] member names, owned */
    struct gf_jv *items; /* ARRAY / OBJECT: [n] values, owned */
} gf_jv;

/* Parse text (one JSON value, surrounding whitespace allowed) into *out (free with gf_jv_free).
 * Errors give the character offset and what was expected. */
int gf_jv_parse(const char *text, gf_jv **out, gf_error *err);
void gf_jv_free(gf_jv **v);

/* Member of an object (NULL if v is not an object or has no such key). */
const gf_jv *gf_jv_get(const gf_jv *v, const char *key);
/* Dotted path through nested objects: "result.gyro_on.roll_mean_amplitude_deg". */
const gf_jv *gf_jv_path(const gf_jv *v, const char *path);
/* The number at path, or NaN when missing, null or not a number. */
double gf_jv_number_at(const gf_jv *v, const char *path);
/* The string at path, or NULL. */
const char *gf_jv_string_at(const gf_jv *v, const char *path);

#endif
