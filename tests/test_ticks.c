/* Ticks: every labelling covers its data, uses a nice step (1, 2, 2.5, 3,
 * 4 or 5 times a power of ten), has a sensible count, and
 * labels with the fewest digits that show every tick exactly. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "figure/ticks.h"

static int nice_step(double step)
{
    double e = pow(10, floor(log10(step)));
    double m = step / e;
    static const double ok[] = {1, 2, 2.5, 3, 4, 5, 10};
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++)
        if (fabs(m - ok[i]) < 1e-9)
            return 1;
    return 0;
}

int main(void)
{
    double ranges[][2] = {{0, 11.15}, {0, 3.28}, {0, 1}, {-3.7, 12.2}, {0, 42.69},
                          {1e-6, 3e-6}, {0, 1234567}, {-1, -0.2}, {5, 5}, {0, 0.0301},
                          {97, 103}};
    for (size_t i = 0; i < sizeof ranges / sizeof *ranges; i++)
        for (int m = 3; m <= 11; m += 2) {
            struct ticks t;
            ticks_extended(ranges[i][0], ranges[i][1], m, &t);
            double lo = ranges[i][0], hi = ranges[i][1];
            CHECK(t.lo <= lo + 1e-12 * fabs(lo) && t.hi >= hi - 1e-12 * fabs(hi),
                  "[%g, %g] m=%d: ticks [%g, %g] cover", lo, hi, m, t.lo, t.hi);
            CHECK(nice_step(t.step), "[%g, %g] m=%d: step %g is nice", lo, hi, m, t.step);
            CHECK(t.n >= 2 && t.n <= 2 * m + 2, "[%g, %g] m=%d: %d ticks", lo, hi, m, t.n);
            CHECK(fabs(t.lo + (t.n - 1) * t.step - t.hi) < 1e-9 * t.step, "ticks end at hi");
        }
    struct ticks t;
    ticks_extended(0, 11.15, 10, &t);
    CHECK(t.lo == 0 && t.hi == 12, "[0, 11.15] -> [0, 12] (got [%g, %g])", t.lo, t.hi);
    char buf[64];
    ticks_extended(0, 3.28, 8, &t);
    ticks_label(&t, 1, buf, sizeof buf);
    CHECK(t.step == 0.5 && strcmp(buf, "0.5") == 0, "[0, 3.28]: step %g, label '%s'", t.step,
          buf);
    ticks_extended(-10, 10, 5, &t);
    ticks_label(&t, 0, buf, sizeof buf);
    CHECK(strcmp(buf, "\xE2\x88\x92" "10") == 0, "negative labels use U+2212: '%s'", buf);
    ticks_extended(0, 1, 5, &t);
    ticks_label(&t, 0, buf, sizeof buf);
    CHECK(t.decimals == 2 && strcmp(buf, "0.00") == 0, "zero in steps of 0.25 is '%s'", buf);
    return check_report("test_ticks");
}
