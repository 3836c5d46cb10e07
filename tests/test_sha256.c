/* SHA-256 against FIPS 180-4's examples, and every way of feeding it the
 * same bytes. meson runs it twice: with the SHA instructions where the CPU
 * has them, and with APOGEE_SHA256_PORTABLE set, the portable rounds. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "core/sha256.h"

static void digest(const void *data, size_t n, size_t chunk, char hex[65])
{
    struct sha256 s;
    sha256_init(&s);
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i += chunk)
        sha256_update(&s, p + i, n - i < chunk ? n - i : chunk);
    unsigned char d[32];
    sha256_final(&s, d);
    sha256_hex(d, hex);
}

int main(void)
{
    static const struct {
        const char *msg;
        const char *hex;
    } vectors[] = {
        {"", "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"},
        {"abc", "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"},
        {"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
         "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"},
        {"abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopq"
         "klmnopqrlmnopqrsmnopqrstnopqrstu",
         "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1"},
    };
    char hex[65];
    for (size_t i = 0; i < sizeof vectors / sizeof *vectors; i++) {
        digest(vectors[i].msg, strlen(vectors[i].msg), 1000, hex);
        CHECK(strcmp(hex, vectors[i].hex) == 0, "vector %zu: %s", i, hex);
    }
    size_t big = 1000000;
    char *a = malloc(big);
    memset(a, 'a', big);
    digest(a, big, big, hex);
    CHECK(strcmp(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0") == 0,
          "a million a: %s", hex);
    /* Every length around the block and padding edges, fed whole, a byte
     * at a time and in odd chunks: one digest. */
    unsigned x = 12345;
    for (size_t i = 0; i < big; i++)
        a[i] = (char)((x = x * 1103515245u + 12345u) >> 16);
    static const size_t chunks[] = {1, 3, 63, 64, 65, 127, 4096};
    for (size_t n = 0; n < 600; n++) {
        char whole[65];
        digest(a, n, n ? n : 1, whole);
        for (size_t c = 0; c < sizeof chunks / sizeof *chunks; c++) {
            digest(a, n, chunks[c], hex);
            CHECK(strcmp(hex, whole) == 0, "length %zu in chunks of %zu", n, chunks[c]);
        }
    }
    digest(a, big, 777, hex);
    char whole[65];
    digest(a, big, big, whole);
    CHECK(strcmp(hex, whole) == 0, "a megabyte in chunks of 777");
    /* Python's hashlib over the same bytes. */
    CHECK(strcmp(whole, "3e0657f10138baea90d3b51c91266250f524d7402ca1401175f035aab9d32639") == 0,
          "the pseudo-random megabyte: %s", whole);
    free(a);
    return check_report("sha256");
}
