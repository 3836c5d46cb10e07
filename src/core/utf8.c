/* UTF-8 validation and repair. */
#include "core/utf8.h"

#include <string.h>

#include "core/err.h"
#include "core/mem.h"

/* Length of the valid UTF-8 sequence at p, or 0 when it is not one
 * (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF);
 * its code point in *cp. */
static int decode(const unsigned char *p, unsigned long *cp)
{
    int n = *p < 0x80 ? 1 : (*p & 0xE0) == 0xC0 ? 2 : (*p & 0xF0) == 0xE0 ? 3
          : (*p & 0xF8) == 0xF0 ? 4 : 0;
    if (!n)
        return 0;
    unsigned long c = n == 1 ? *p : *p & (0x7F >> n);
    for (int i = 1; i < n; i++) {
        if ((p[i] & 0xC0) != 0x80)
            return 0;
        c = c << 6 | (p[i] & 0x3F);
    }
    static const unsigned long least[] = {0, 0, 0x80, 0x800, 0x10000};
    if (c < least[n] || (c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF)
        return 0;
    *cp = c;
    return n;
}

static int sequence(const unsigned char *p)
{
    unsigned long c;
    return decode(p, &c);
}

int utf8_valid(const char *s)
{
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        int n = sequence(p);
        if (!n)
            return 0;
        p += n;
    }
    return 1;
}

int utf8_ascii(const char *s)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p >= 0x80)
            return 0;
    return 1;
}

char *utf8_sanitize(const char *s)
{
    char *out = mem_malloc(strlen(s) * 3 + 1), *o = out;
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        int n = sequence(p);
        if (n) {
            memcpy(o, p, (size_t)n);
            o += n;
            p += n;
        } else {
            memcpy(o, "\xEF\xBF\xBD", 3);
            o += 3;
            p++;
        }
    }
    *o = 0;
    return out;
}

/* What apogee keeps out of a document's text: C0 controls and DEL, and
 * the noncharacters (U+FDD0..U+FDEF and the last two of every plane):
 * XML 1.0 forbids the controls, U+FFFE and U+FFFF, cairo refuses them all. */
static int unprintable(unsigned long c)
{
    return c < 0x20 || c == 0x7F || (c >= 0xFDD0 && c <= 0xFDEF) || (c & 0xFFFE) == 0xFFFE;
}

char *utf8_printable(const char *s, size_t *chars)
{
    char *out = mem_malloc(strlen(s) * 3 + 1), *o = out;
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; n++) {
        unsigned long c;
        int k = decode(p, &c);
        if (k && !unprintable(c)) {
            memcpy(o, p, (size_t)k);
            o += k;
            p += k;
        } else {
            memcpy(o, "\xEF\xBF\xBD", 3);
            o += 3;
            p += k ? k : 1;
        }
    }
    *o = 0;
    if (chars)
        *chars = n;
    return out;
}
