/* SHA-256 (FIPS 180-4), for the file hashes summary.json records. */
#ifndef AP_SHA256_H
#define AP_SHA256_H

#include <stddef.h>
#include <stdint.h>

struct sha256 {
    uint32_t h[8];
    uint64_t bytes;          /* message length so far */
    unsigned char block[64]; /* the block being filled */
    size_t fill;
};

/* Start, feed n bytes, and finish into 32 bytes of digest. */
void sha256_init(struct sha256 *s);
void sha256_update(struct sha256 *s, const void *data, size_t n);
void sha256_final(struct sha256 *s, unsigned char out[32]);

/* The digest as 64 lower-case hex digits and a NUL. */
void sha256_hex(const unsigned char digest[32], char hex[65]);

#endif
