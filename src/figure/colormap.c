/* Colours for many curves at once (colormap.h). */
#include "figure/colormap.h"

#include <math.h>

/* viridis, every 8th entry of the published 256 and the last (position 255):
 * written by tools/viridis.py from matplotlib's table (CC0). */
static const float viridis[33][3] = {
    {0.267004f, 0.004874f, 0.329415f}, /* 0 */
    {0.277018f, 0.050344f, 0.375715f}, /* 8 */
    {0.282327f, 0.094955f, 0.417331f}, /* 16 */
    {0.282884f, 0.135920f, 0.453427f}, /* 24 */
    {0.278826f, 0.175490f, 0.483397f}, /* 32 */
    {0.270595f, 0.214069f, 0.507052f}, /* 40 */
    {0.258965f, 0.251537f, 0.524736f}, /* 48 */
    {0.244972f, 0.287675f, 0.537260f}, /* 56 */
    {0.229739f, 0.322361f, 0.545706f}, /* 64 */
    {0.214298f, 0.355619f, 0.551184f}, /* 72 */
    {0.199430f, 0.387607f, 0.554642f}, /* 80 */
    {0.185556f, 0.418570f, 0.556753f}, /* 88 */
    {0.172719f, 0.448791f, 0.557885f}, /* 96 */
    {0.160665f, 0.478540f, 0.558115f}, /* 104 */
    {0.149039f, 0.508051f, 0.557250f}, /* 112 */
    {0.137770f, 0.537492f, 0.554906f}, /* 120 */
    {0.127568f, 0.566949f, 0.550556f}, /* 128 */
    {0.120565f, 0.596422f, 0.543611f}, /* 136 */
    {0.120638f, 0.625828f, 0.533488f}, /* 144 */
    {0.132268f, 0.655014f, 0.519661f}, /* 152 */
    {0.157851f, 0.683765f, 0.501686f}, /* 160 */
    {0.196571f, 0.711827f, 0.479221f}, /* 168 */
    {0.246070f, 0.738910f, 0.452024f}, /* 176 */
    {0.304148f, 0.764704f, 0.419943f}, /* 184 */
    {0.369214f, 0.788888f, 0.382914f}, /* 192 */
    {0.440137f, 0.811138f, 0.340967f}, /* 200 */
    {0.515992f, 0.831158f, 0.294279f}, /* 208 */
    {0.595839f, 0.848717f, 0.243329f}, /* 216 */
    {0.678489f, 0.863742f, 0.189503f}, /* 224 */
    {0.762373f, 0.876424f, 0.137064f}, /* 232 */
    {0.845561f, 0.887322f, 0.099702f}, /* 240 */
    {0.926106f, 0.897330f, 0.104071f}, /* 248 */
    {0.993248f, 0.906157f, 0.143936f}, /* 255 */
};

struct rgba colormap_viridis(double t)
{
    enum { N = sizeof viridis / sizeof *viridis };
    double x = (t > 0 ? (t < 1 ? t : 1) : 0) * 255; /* NaN: 0 */
    int k = (int)(x / 8);
    if (k > N - 2)
        k = N - 2;
    double x0 = 8.0 * k, x1 = k + 1 == N - 1 ? 255 : 8.0 * (k + 1);
    double f = (x - x0) / (x1 - x0);
    f = f < 0 ? 0 : f > 1 ? 1 : f;
    const float *a = viridis[k], *b = viridis[k + 1];
    return (struct rgba){(float)(a[0] + f * (b[0] - a[0])), (float)(a[1] + f * (b[1] - a[1])),
                         (float)(a[2] + f * (b[2] - a[2])), 1};
}

struct rgba colormap_sequential(double t)
{
    return colormap_viridis((t > 0 ? (t < 1 ? t : 1) : 0) * COLORMAP_SEQUENTIAL_END);
}

struct rgba colormap_cycle(int i)
{
    /* Okabe-Ito, ordered so that neighbours differ most in hue and
     * lightness (yellow, the faintest on white, last). */
    const struct rgba *order[COLORMAP_CYCLE] = {
        &palette_blue,   &palette_vermillion, &palette_green, &palette_purple,
        &palette_orange, &palette_sky,        &palette_black, &palette_yellow,
    };
    return *order[(i % COLORMAP_CYCLE + COLORMAP_CYCLE) % COLORMAP_CYCLE];
}
