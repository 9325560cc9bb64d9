/* Cost of the case API, CPU microseconds a call (one thread): a case with its own defaults
 * (gf_case_alloc parses the schema's defaults), the defaults alone, a case on shared defaults
 * (gf_case_alloc_with_defaults), loading cases/tug.cfg, its canonical text and SHA-256, every
 * getter on every key, and the whole of what the case fuzz harness does with one input
 * (tests/fuzz/fuzz_case.c: two cases, load, reload of the canonical text, getters, one
 * override) on shared defaults and with a case's own. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cases/case.h"

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *t = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (t && fread(t, 1, (size_t)n, f) != (size_t)n) {
        free(t);
        t = NULL;
    }
    if (t)
        t[n] = '\0';
    fclose(f);
    return t;
}

static void fail(const char *what, const gf_error *err)
{
    fprintf(stderr, "bench_case: %s: %s\n", what, err->message);
    exit(1);
}

/* gf_case_alloc_with_defaults when d is given, else gf_case_alloc */
static gf_case *new_case(const gf_case_defaults *d, gf_error *err)
{
    return d ? gf_case_alloc_with_defaults(d, err) : gf_case_alloc(err);
}

/* One input as the fuzz harness treats it; returns a checksum of the getters. */
static double harness_cycle(const gf_case_defaults *d, const char *text)
{
    gf_error err = {0};
    double sum = 0;
    gf_case *c = new_case(d, &err);
    if (c == NULL || gf_case_load_string(c, text, "tug.cfg", &err) != GF_OK)
        fail("load", &err);
    gf_case *again = new_case(d, &err);
    if (again == NULL || gf_case_load_string(again, gf_case_text(c), "canonical", &err) != GF_OK ||
        strcmp(gf_case_hash(again), gf_case_hash(c)) != 0)
        fail("reload of the canonical text", &err);
    gf_case_free(&again);
    int n;
    const gf_case_key *keys = gf_case_schema(&n);
    for (int i = 0; i < n; i++) {
        double x[8];
        const double x0 = gf_case_double(c, keys[i].name);
        sum += (x0 == x0 ? 0 : 1) + gf_case_int(c, keys[i].name);
        sum += (double)strlen(gf_case_string(c, keys[i].name)) + gf_case_doubles(c, keys[i].name, x, 8);
    }
    (void)gf_case_set(c, "mesh.size=0.5", &err);
    gf_case_free(&c);
    return sum;
}

int main(void)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/cases/tug.cfg", GF_SOURCE_DIR);
    char *tug = read_text(path);
    if (tug == NULL) {
        fprintf(stderr, "bench_case: cannot read %s\n", path);
        return 1;
    }
    gf_error err = {0};
    gf_case_defaults *d = gf_case_schema_defaults_alloc(&err);
    if (d == NULL)
        fail("defaults", &err);
    int nkeys;
    gf_case_schema(&nkeys);
    printf("case API on %s (%d schema keys), CPU us a call:\n", path, nkeys);

    const int reps = 2000;
    double t0 = cpu_now();
    for (int r = 0; r < reps; r++) {
        gf_case *c = gf_case_alloc(&err);
        if (c == NULL)
            fail("gf_case_alloc", &err);
        gf_case_free(&c);
    }
    const double t_alloc = (cpu_now() - t0) / reps;
    t0 = cpu_now();
    for (int r = 0; r < reps; r++) {
        gf_case_defaults *e = gf_case_schema_defaults_alloc(&err);
        if (e == NULL)
            fail("gf_case_schema_defaults_alloc", &err);
        gf_case_defaults_free(&e);
    }
    const double t_defaults = (cpu_now() - t0) / reps;
    t0 = cpu_now();
    for (int r = 0; r < 10 * reps; r++) {
        gf_case *c = gf_case_alloc_with_defaults(d, &err);
        if (c == NULL)
            fail("gf_case_alloc_with_defaults", &err);
        gf_case_free(&c);
    }
    const double t_shared = (cpu_now() - t0) / (10 * reps);

    gf_case *c = gf_case_alloc_with_defaults(d, &err);
    if (c == NULL)
        fail("gf_case_alloc_with_defaults", &err);
    t0 = cpu_now();
    for (int r = 0; r < reps; r++)
        if (gf_case_load_string(c, tug, "tug.cfg", &err) != GF_OK)
            fail("load", &err);
    const double t_load = (cpu_now() - t0) / reps;
    t0 = cpu_now();
    size_t len = 0;
    for (int r = 0; r < reps; r++) {
        gf_case_set(c, "mesh.size=0.5", &err); /* the text is stale again: built anew */
        len += strlen(gf_case_hash(c)) + strlen(gf_case_text(c));
    }
    const double t_hash = (cpu_now() - t0) / reps;
    t0 = cpu_now();
    double sum = 0;
    const gf_case_key *keys = gf_case_schema(NULL);
    for (int r = 0; r < reps; r++)
        for (int i = 0; i < nkeys; i++) {
            double x[8];
            sum += gf_case_int(c, keys[i].name) + gf_case_doubles(c, keys[i].name, x, 8);
            sum += (double)strlen(gf_case_string(c, keys[i].name)) + gf_case_bool(c, keys[i].name);
        }
    const double t_get = (cpu_now() - t0) / reps;
    gf_case_free(&c);

    t0 = cpu_now();
    for (int r = 0; r < reps; r++)
        sum += harness_cycle(d, tug);
    const double t_cycle_shared = (cpu_now() - t0) / reps;
    t0 = cpu_now();
    for (int r = 0; r < reps / 4; r++)
        sum += harness_cycle(NULL, tug);
    const double t_cycle_own = (cpu_now() - t0) / (reps / 4);

    printf("  gf_case_alloc + free (own defaults)        %9.2f\n", 1e6 * t_alloc);
    printf("  gf_case_schema_defaults_alloc + free       %9.2f\n", 1e6 * t_defaults);
    printf("  gf_case_alloc_with_defaults + free         %9.2f  (%.0fx cheaper than gf_case_alloc)\n",
           1e6 * t_shared, t_alloc / t_shared);
    printf("  gf_case_load_string (tug.cfg)              %9.2f\n", 1e6 * t_load);
    printf("  gf_case_text + gf_case_hash after a set    %9.2f\n", 1e6 * t_hash);
    printf("  4 getters x %d keys                       %9.2f\n", nkeys, 1e6 * t_get);
    printf("  fuzz harness cycle, shared defaults        %9.2f\n", 1e6 * t_cycle_shared);
    printf("  fuzz harness cycle, own defaults           %9.2f  (%.1fx the shared)\n", 1e6 * t_cycle_own,
           t_cycle_own / t_cycle_shared);
    printf("  (checksum %g %zu)\n", sum, len);
    gf_case_defaults_free(&d);
    free(tug);
    return 0;
}
