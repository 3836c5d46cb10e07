#!/usr/bin/env python3
"""Print viridis (van der Walt and Smith's colormap for matplotlib, CC0) as the
C table in src/figure/colormap.c: 33 entries, every 8th of the published 256
and the last, which colormap.c interpolates linearly.

    /usr/bin/python3 tools/viridis.py
"""
import matplotlib

colors = matplotlib.colormaps["viridis"].colors
picks = list(range(0, 256, 8)) + [255]
print("static const float viridis[%d][3] = {" % len(picks))
for i in picks:
    r, g, b = colors[i]
    print("    {%.6ff, %.6ff, %.6ff}, /* %d */" % (r, g, b, i))
print("};")
