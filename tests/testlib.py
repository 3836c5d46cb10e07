"""What the Python tests share: a check that counts failures, a scene run
into a temporary folder, and the folder's life (KEEP=1 keeps it)."""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np

APOGEE = os.environ["APOGEE"]
failures = 0

# Python runs with MALLOC_PERTURB_=0 (tests/meson.build: the fill byte
# doubled NumPy's time); every process it starts, apogee above all, gets
# the fill byte again.
if os.environ.get("APOGEE_MALLOC_PERTURB"):
    os.environ["MALLOC_PERTURB_"] = os.environ["APOGEE_MALLOC_PERTURB"]


def check(ok, what, quiet=False):
    """Count a failure; print it (and, unless quiet, a passing check too)."""
    global failures
    if not ok or not quiet:
        print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1
    return ok


def render(tmp, name, text, extra=(), expect=0):
    """Write scene NAME.ini into tmp, run apogee on it into tmp/out, and
    return (the process, its items by name). A failing run exits the test
    unless expect says it may fail (the items are then None)."""
    path = os.path.join(tmp, name + ".ini")
    with open(path, "w") as f:
        f.write(text)
    r = subprocess.run([APOGEE, "--force", "-o", os.path.join(tmp, "out"), *extra, path],
                       capture_output=True, text=True)
    if r.returncode != 0:
        if expect == 0:
            sys.exit("apogee failed on %s: %s" % (name, r.stderr))
        return r, None
    items = json.load(open(os.path.join(tmp, "out", name, "summary.json")))["items"]
    return r, {it["name"]: it for it in items}


def read_rgb(path):
    """The PNG at path as an (h, w, 3) uint8 array, its alpha dropped.

    apogee's animation frames (8-bit RGB, every row filtered UP) are
    inflated with zlib and unfiltered by a running sum down the rows, in
    half the time PIL takes; any other PNG goes to PIL."""
    data = open(path, "rb").read()
    pos, idat, head = 8, [], None
    while pos + 8 <= len(data):
        n, typ = struct.unpack(">I4s", data[pos:pos + 8])
        if typ == b"IHDR":
            head = struct.unpack(">IIBBBBB", data[pos + 8:pos + 21])
        elif typ == b"IDAT":
            idat.append(data[pos + 8:pos + 8 + n])
        elif typ == b"IEND":
            break
        pos += 12 + n
    if head and head[2:] == (8, 2, 0, 0, 0):
        w, h = head[0], head[1]
        rows = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
        if rows.size == h * (1 + 3 * w):
            rows = rows.reshape(h, 1 + 3 * w)
            if (rows[:, 0] == 2).all():
                return np.cumsum(rows[:, 1:], axis=0, dtype=np.uint8).reshape(h, w, 3)
    from PIL import Image
    with Image.open(path) as im:
        return np.asarray(im if im.mode == "RGB" else im.convert("RGB"))


def shipped_out():
    """The shipped scenes rendered once for every test by
    tests/render_shipped.sh (apogee -q -j 2 -o SHIPPED_OUT scenes/*.ini),
    read-only; None when the test runs without it."""
    d = os.environ.get("SHIPPED_OUT")
    return d if d and os.path.isdir(d) else None


def run_main(prefix, body):
    """body(tmp) in a fresh temporary folder, then the verdict as the exit
    status."""
    tmp = tempfile.mkdtemp(prefix=prefix)
    try:
        body(tmp)
    finally:
        if os.environ.get("KEEP"):
            print("kept", tmp)
        else:
            shutil.rmtree(tmp)
    print("%d failed" % failures)
    sys.exit(1 if failures else 0)
