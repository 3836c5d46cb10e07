"""What the Python tests share: a check that counts failures, a scene run
into a temporary folder, and the folder's life (KEEP=1 keeps it)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

APOGEE = os.environ["APOGEE"]
failures = 0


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
