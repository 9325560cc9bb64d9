/* SHA-256 (FIPS 180-4), for the case and input hashes every output file records. */
#ifndef GF_SHA256_H
#define GF_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct gf_sha256 {
    uint32_t state[8];    /* running hash */
    uint64_t bits;        /* message length so far (bits) */
    unsigned char block[64]; /* pending input */
    size_t fill;          /* bytes pending in block */
} gf_sha256;

void gf_sha256_init(gf_sha256 *s);
void gf_sha256_update(gf_sha256 *s, const void *data, size_t n);
void gf_sha256_final(gf_sha256 *s, unsigned char digest[32]);
/* Hash of a buffer as 64 lower-case hex characters + NUL. */
void gf_sha256_hex(const void *data, size_t n, char hex[65]);

#endif
