/* Fuzz target: bytes as a case file, read through the public API (gf_case_load_string, the
 * parser gf_case_load_file runs on a file's text, with no file written) and checked against the
 * schema; then the canonical text is read back and must give the same hash, and an override of
 * one kind is applied. Everything is freed but the schema's defaults, parsed on the first input
 * and shared by every case after it (gf_case_alloc_with_defaults: a case holds only what was
 * loaded or set). An input with a NUL byte is not loaded: the file
 * reader refuses it before parsing ("a NUL byte: a case file is text", tests/test_case_limits.c);
 * its first line is still an override value. Seeds in tests/fuzz/corpus/case/, inputs once
 * found wrong in tests/fuzz/regress/case/, the tokens and key names in tests/fuzz/case.dict. By
 * hand (libconfig's own leak on a text ending inside a string is in tests/lsan.supp):
 *   clang -std=c11 -D_GNU_SOURCE -g -O1 -fsanitize=fuzzer,address,undefined -I. \
 *     tests/fuzz/fuzz_case.c cases/case.c cases/case_schema.c solver/base/format.c \
 *     solver/base/sha256.c solver/base/status.c -lconfig -lm -o fuzz_case
 *   LSAN_OPTIONS=suppressions=tests/lsan.supp ./fuzz_case -dict=tests/fuzz/case.dict work/ */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cases/case.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* read-only once built, kept for the life of the process (reachable: no leak) */
    static gf_case_defaults *defaults;
    if (defaults == NULL) {
        gf_error derr = {0};
        if ((defaults = gf_case_schema_defaults_alloc(&derr)) == NULL) {
            fprintf(stderr, "fuzz_case: %s\n", derr.message);
            abort();
        }
    }
    /* the text NUL-terminated, as the file reader holds it */
    char *text = memchr(data, '\0', size) ? NULL : malloc(size + 1);
    if (text) {
        memcpy(text, data, size);
        text[size] = '\0';
    }
    gf_error err = {0};
    gf_case *c = gf_case_alloc_with_defaults(defaults, &err);
    if (c && text && gf_case_load_string(c, text, "input.cfg", &err) == GF_OK) {
        /* the canonical text is a case of its own, with the same hash */
        gf_case *again = gf_case_alloc_with_defaults(defaults, &err);
        if (again) {
            if (gf_case_load_string(again, gf_case_text(c), "canonical", &err) != GF_OK ||
                strcmp(gf_case_hash(again), gf_case_hash(c)) != 0)
                abort();
            gf_case_free(&again);
        }
        int n;
        const gf_case_key *keys = gf_case_schema(&n);
        for (int i = 0; i < n; i++) { /* every getter on what was read */
            double x[8];
            (void)gf_case_double(c, keys[i].name);
            (void)gf_case_int(c, keys[i].name);
            (void)gf_case_string(c, keys[i].name);
            (void)gf_case_doubles(c, keys[i].name, x, 8);
        }
    }
    /* the same bytes as an override value (the first line, at most 200 bytes) of one key of each
     * kind, chosen by the input's length: one a run, and the fuzzer's inputs of every length cover
     * them all */
    if (c && size > 0) {
        char set[256];
        size_t m = 0;
        while (m < size && m < 200 && data[m] != '\n' && data[m] != '\0')
            m++;
        static const char *keys[] = {"mesh.size=", "waves.seed=", "bem.headings=", "mesh.file=", "case.name="};
        snprintf(set, sizeof set, "%s%.*s", keys[size % (sizeof keys / sizeof keys[0])], (int)m, (const char *)data);
        gf_error_clear(&err);
        (void)gf_case_set(c, set, &err);
    }
    gf_case_free(&c);
    free(text);
    return 0;
}
