/* An animation's readout (issue 26, item 5): layout_clock_text with readout
 * on gives t, x, y, vx, vy and |v| of the main path at the frame's time,
 * checked against the closed form of a drag-free flight written here, at
 * times between the path's samples (the cubic between them is exact for a
 * parabola), with each number's decimals fixed over the flight (three
 * significant figures of its largest size), so the box's widest text is
 * at least as wide as every frame's. The dashed comparison path is not
 * the one read. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "figure/layout.h"
#include "figure/plot.h"

#define N 41

/* The value after "name = " in text, the true minus read as '-'. */
static double value_of(const char *text, const char *name)
{
    char key[32];
    snprintf(key, sizeof key, "\n%s = ", name);
    const char *p = strstr(text, key);
    if (!p)
        return NAN;
    p += strlen(key);
    int neg = strncmp(p, "\xE2\x88\x92", 3) == 0;
    return (neg ? -1 : 1) * strtod(p + (neg ? 3 : 0), NULL);
}

static int decimals_of(const char *text, const char *name)
{
    char key[32];
    snprintf(key, sizeof key, "\n%s = ", name);
    const char *p = strstr(text, key);
    if (!p)
        return -1;
    const char *dot = strchr(p + strlen(key), '.'), *sp = strchr(p + strlen(key), ' ');
    return dot && dot < sp ? (int)(sp - dot - 1) : 0;
}

int main(void)
{
    const double u = 12, th = 50 * M_PI / 180, h = 3, g = 9.81;
    double vx0 = u * cos(th), vy0 = u * sin(th);
    double T = (vy0 + sqrt(vy0 * vy0 + 2 * g * h)) / g;
    double t[N], x[N], y[N], vx[N], vy[N], x2[N], y2[N];
    for (int i = 0; i < N; i++) {
        t[i] = T * i / (N - 1);
        x[i] = vx0 * t[i];
        y[i] = h + vy0 * t[i] - g * t[i] * t[i] / 2;
        vx[i] = vx0;
        vy[i] = vy0 - g * t[i];
        x2[i] = 2 * x[i];
        y2[i] = y[i];
    }
    struct plot p;
    plot_init(&p, "readout");
    int pn = plot_panel(&p, "x", "y");
    p.main_panel = pn;
    struct plot_style dash = plot_line(palette_orange, 1);
    dash.dash_on_pt = 4;
    dash.dash_off_pt = 2;
    /* A dashed comparison first: not the one read. */
    int cmp = plot_series(&p, pn, "compare", x2, y2, N, dash, NULL);
    plot_series_time(&p, cmp, t);
    plot_series_path(&p, cmp, vx, vy);
    int id = plot_series(&p, pn, "path", x, y, N, plot_line(palette_blue, 1), NULL);
    plot_series_time(&p, id, t);
    plot_series_path(&p, id, vx, vy);
    p.readout = 1;
    p.clock_step = 0.01;
    static const char *const names[5] = {"x", "y", "vx", "vy", "|v|"};
    double worst = 0;
    for (int k = 0; k <= 97; k++) {
        double tau = T * k / 97.0 * 0.999 + T * 0.0005; /* between samples */
        char text[512];
        layout_clock_text(&p, tau, text, sizeof text);
        double want[5] = {vx0 * tau, h + vy0 * tau - g * tau * tau / 2, vx0, vy0 - g * tau, 0};
        want[4] = hypot(want[2], want[3]);
        for (int j = 0; j < 5; j++) {
            double got = value_of(text, names[j]);
            int d = decimals_of(text, names[j]);
            double unit = pow(10, -d);
            /* Rounded to its decimals; vx, vy, |v| linear between samples. */
            double slack = j < 2 ? 0.5 * unit : 0.5 * unit + g * T / (N - 1) / 8;
            worst = fmax(worst, fabs(got - want[j]) / unit);
            CHECK(fabs(got - want[j]) <= slack * (1 + 1e-9),
                  "t = %.4f: %s = %g, the closed form %g (decimals %d): '%s'", tau, names[j],
                  got, want[j], d, text);
        }
        CHECK(strncmp(text, "t = ", 4) == 0, "the clock line first: '%s'", text);
    }
    /* Decimals: three significant figures of the largest size. */
    char text[512];
    layout_clock_text(&p, T / 2, text, sizeof text);
    double big[5] = {vx0 * T, h + vy0 * vy0 / (2 * g), vx0, fabs(vy0 - g * T), 0};
    big[4] = hypot(vx0, vy0 - g * T);
    for (int j = 0; j < 5; j++) {
        int want = 2 - (int)floor(log10(big[j]));
        want = want < 0 ? 0 : want;
        CHECK(decimals_of(text, names[j]) == want, "%s: %d decimals, want %d ('%s')", names[j],
              decimals_of(text, names[j]), want, text);
    }
    printf("readout: worst %.3f units of the last decimal\n", worst);
    plot_free(&p);
    return check_report("readout");
}
