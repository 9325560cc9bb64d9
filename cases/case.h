/* Case files: libconfig syntax, checked against one schema of keys (cases/case_schema.c).
 *
 * Every key a case may hold has a row in the schema: its dotted name ("mesh.size"),
 * type, default, allowed range or choices, unit and one line of documentation
 * (cases/README.md is generated from the same table by `gyroflume case --keys`).
 * Loading a file rejects unknown keys, wrong types and out-of-range values with the
 * file, the line and the key. `--set key=value` overrides are applied after the file
 * and checked the same way. Values are then read with the typed getters below,
 * which return the default for keys the file did not set.
 *
 * Usage:
 *   gf_case *c = gf_case_alloc(&err);                 // or, for many cases, one
 *                                                     // gf_case_schema_defaults_alloc and
 *                                                     // gf_case_alloc_with_defaults(defaults, &err)
 *   gf_case_load_file(c, "cases/tug.cfg", &err);      // or gf_case_load_string
 *   gf_case_set(c, "mesh.size=0.5", &err);            // from --set
 *   double s = gf_case_double(c, "mesh.size");
 *   gf_case_free(&c);
 */
#ifndef GF_CASE_H
#define GF_CASE_H

#include "solver/base/status.h"

typedef enum gf_key_type {
    GF_KEY_DOUBLE = 0, /* a number (integers accepted) */
    GF_KEY_INT,        /* an integer */
    GF_KEY_BOOL,       /* true / false */
    GF_KEY_STRING,     /* a string, optionally restricted to choices */
    GF_KEY_DOUBLES     /* an array of numbers ([a, b, c]); length limits in min/max */
} gf_key_type;

typedef struct gf_case_key {
    const char *name;      /* dotted path, e.g. "waves.hs" */
    int type;              /* gf_key_type */
    const char *fallback;  /* default as text: "0.5", "true", "pm", "[0, 0, -1.2]"; NULL: no default (must be set, or "unset") */
    double min, max;       /* allowed range for numbers (inclusive); for GF_KEY_DOUBLES the allowed array length
                            * (the range of its values: gf_case_key_items) */
    const char *choices;   /* for strings: "|"-separated allowed values, or NULL for any */
    const char *unit;      /* "m", "s", "deg", "kg m^2", "" */
    const char *doc;       /* one line */
} gf_case_key;

/* The values of an array of numbers (GF_KEY_DOUBLES): each in [min, max]; distinct > 0: no
 * two the same modulo distinct (directions in degrees: 360), < 0: no two equal, 0: repeats
 * allowed. Keys without a row take any finite numbers. */
typedef struct gf_case_items {
    const char *name;
    double min, max;
    double distinct;
} gf_case_items;

/* A string value holds at most this many bytes (a path, a description, a sweep). */
#define GF_CASE_STRING_MAX 8192

typedef struct gf_case gf_case; /* opaque */

/* The schema's defaults, parsed once (about 140 keys as libconfig text), read-only: a program
 * or a test that allocates many cases builds them once and passes them to
 * gf_case_alloc_with_defaults; they must outlive every case allocated with them. */
typedef struct gf_case_defaults gf_case_defaults; /* opaque */

gf_case_defaults *gf_case_schema_defaults_alloc(gf_error *err);
void gf_case_defaults_free(gf_case_defaults **d);

/* A case with its own defaults (parses them: gf_case_schema_defaults_alloc). */
gf_case *gf_case_alloc(gf_error *err);
/* A case that looks its defaults up in defaults (shared, not copied: no parsing). */
gf_case *gf_case_alloc_with_defaults(const gf_case_defaults *defaults, gf_error *err);
void gf_case_free(gf_case **c);

/* Load a case file (libconfig, with @include relative to the file). */
int gf_case_load_file(gf_case *c, const char *path, gf_error *err);
/* Load case text (for tests and for reproducing a case stored in an output file). */
int gf_case_load_string(gf_case *c, const char *text, const char *name, gf_error *err);
/* Apply one override "key=value" (value in libconfig syntax; for a string key, a value not
 * starting with '"' is the string itself, byte for byte). */
int gf_case_set(gf_case *c, const char *assignment, gf_error *err);
/* Set string key to value as it is (a file name: no quoting or escapes), checked like a file's. */
int gf_case_set_string(gf_case *c, const char *key, const char *value, gf_error *err);

/* Typed getters: the value set in the file or by --set, else the schema default.
 * Asking for a key not in the schema, or with the wrong type, is a programming error:
 * the getter returns NaN / 0 / "" and the case records it (gf_case_check_usage). */
double gf_case_double(const gf_case *c, const char *key);
int gf_case_int(const gf_case *c, const char *key);
int gf_case_bool(const gf_case *c, const char *key);
const char *gf_case_string(const gf_case *c, const char *key);
/* Copies up to max numbers into out and returns how many the key holds. */
int gf_case_doubles(const gf_case *c, const char *key, double *out, int max);
/* 1 if the file or an override set the key explicitly. */
int gf_case_is_set(const gf_case *c, const char *key);

/* The effective case as libconfig text: every key that was set, after overrides
 * (what output files record), and its SHA-256 as 64 hex characters. */
const char *gf_case_text(const gf_case *c);
const char *gf_case_hash(const gf_case *c);
/* The file name the case came from ("" for a string). */
const char *gf_case_source(const gf_case *c);

/* The schema. */
const gf_case_key *gf_case_schema(int *nkeys);
const gf_case_key *gf_case_find_key(const char *name);
/* The value rules of an array key, or NULL when its values may be any finite numbers. */
const gf_case_items *gf_case_key_items(const char *name);

#endif
