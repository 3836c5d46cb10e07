#!/usr/bin/env python3
"""Convert Natural Earth's 1:110m land boundaries into data/land-110m.txt.

usage: tools/coastlines.py LAND-110M.JSON > data/land-110m.txt

The input is `land-110m.json` of the npm package world-atlas 2.0.2
(`npm pack world-atlas@2`): Natural Earth 4.1.0 land, public domain, as
TopoJSON (world-atlas itself: ISC licence, Michael Bostock). Each TopoJSON
arc (quantized, delta-encoded) becomes one polyline: a line "lon lat" a
point, in degrees with 3 decimals, and a blank line after each polyline;
an arc that crosses the antimeridian is split there.
"""
import json
import sys


def main():
    with open(sys.argv[1]) as f:
        topo = json.load(f)
    (sx, sy), (tx, ty) = topo['transform']['scale'], topo['transform']['translate']
    out = ['# Natural Earth 1:110m land boundaries (public domain), version 4.1.0,',
           '# from world-atlas 2.0.2 land-110m.json; tools/coastlines.py wrote this.',
           '# One polyline a block: "lon lat" in degrees a line.', '']
    for arc in topo['arcs']:
        x = y = 0
        last = None
        for dx, dy in arc:
            x += dx
            y += dy
            lon, lat = x * sx + tx, y * sy + ty
            if last is not None and abs(lon - last) > 180:
                out.append('')  # across the antimeridian: a new polyline
            out.append('%.3f %.3f' % (lon, lat))
            last = lon
        out.append('')
    sys.stdout.write('\n'.join(out))


if __name__ == '__main__':
    main()
