"""The checks of tests/test_gallery.sh that need a parser and pixels.

    test_gallery.py check OUT THUMBS [--changed N] [--new N] [--missing N] [--title T]
        OUT/index.html against every OUT/*/summary.json; writes each
        embedded thumbnail to THUMBS/NNN.png for `find`.
    test_gallery.py hostile OUT SCENE NAME MARKER
        the page made from a damaged summary.json entry SCENE/NAME.
    test_gallery.py find SHOT THUMBS
        every THUMBS/*.png is shown, pixel for pixel, in the screenshot SHOT.

Prints FAIL lines; the exit status is the number of failures (at most 100).
"""
import base64
import glob
import html.parser
import io
import json
import os
import re
import sys
import urllib.parse

import numpy as np
from PIL import Image

THUMB_W, THUMB_H = 360, 260
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}
fails = 0
checks = 0


def fail(msg):
    global fails
    fails += 1
    print("FAIL: %s" % msg, file=sys.stderr)


def check(cond, msg):
    global checks
    checks += 1
    if not cond:
        fail(msg)
    return cond


class Page(html.parser.HTMLParser):
    """Tags in order, with the card (article) and link each lies in; the
    nesting checked as it goes: every element closed, in order."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack = []
        self.tags = []      # (tag, attrs dict, card attrs or None, enclosing href or None)
        self.text = []      # (text, card attrs or None)
        self.errors = []
        self.doctype = None
        self.in_style = False
        self.style = ""

    def card(self):
        for tag, attrs in reversed(self.stack):
            if tag == "article":
                return attrs
        return None

    def href(self):
        for tag, attrs in reversed(self.stack):
            if tag == "a":
                return attrs.get("href")
        return None

    def handle_decl(self, decl):
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if len(a) != len(attrs):
            self.errors.append("<%s> repeats an attribute" % tag)
        self.tags.append((tag, a, self.card(), self.href()))
        if tag not in VOID:
            self.stack.append((tag, a))
        self.in_style = tag == "style"

    def handle_startendtag(self, tag, attrs):
        self.tags.append((tag, dict(attrs), self.card(), self.href()))

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append("</%s> closes a void element" % tag)
            return
        if not self.stack or self.stack[-1][0] != tag:
            self.errors.append("</%s> closes <%s>" % (tag, self.stack[-1][0] if self.stack else "nothing"))
            return
        self.stack.pop()
        self.in_style = False

    def handle_data(self, data):
        if self.in_style:
            self.style += data
        self.text.append((data, self.card()))


def area_shrink(a, m):
    """a (n rows, ...) shrunk to m rows, each the mean of the rows it covers,
    [j n/m, (j+1) n/m), fractions of a row counted by their share: the
    integral of a at each edge, differenced. (PIL's BOX filter counts a
    source row whole or not at all, by its centre: not this.)"""
    n = a.shape[0]
    # Whole numbers (an opaque image's bytes) are summed exactly in int64.
    acc = np.int64 if np.issubdtype(a.dtype, np.integer) else float
    integral = np.concatenate([np.zeros((1,) + a.shape[1:], acc), np.cumsum(a, axis=0, dtype=acc)])
    edges = np.arange(m + 1) * (n / m)
    k = np.minimum(np.floor(edges).astype(int), n - 1)
    frac = (edges - k).reshape((-1,) + (1,) * (a.ndim - 1))
    at = integral[k] + frac * a[k]
    return (at[1:] - at[:-1]) / (n / m)


def box_shrink(im):
    """The thumbnail apogee should make: fit THUMB_W x THUMB_H, never
    enlarged, each pixel the mean of the source area it covers, over white."""
    w, h = im.size
    s = min(1.0, THUMB_W / w, THUMB_H / h)
    tw, th = max(1, int(w * s + 0.5)), max(1, int(h * s + 0.5))
    if im.mode == "RGB":  # opaque: its bytes, nothing to put over white
        rgb = np.asarray(im)
    else:
        rgba = np.asarray(im.convert("RGBA"), float)
        a = rgba[..., 3:] / 255
        rgb = rgba[..., :3] * a + 255 * (1 - a)
    out = area_shrink(area_shrink(rgb, th).transpose(1, 0, 2), tw).transpose(1, 0, 2)
    return np.clip(np.rint(out), 0, 255)

def summaries(out):
    found = {}
    for path in sorted(glob.glob(os.path.join(out, "*", "summary.json"))):
        stem = os.path.basename(os.path.dirname(path))
        found[stem] = json.load(open(path, encoding="utf-8"))
    return found


def check_page(out, thumbs, changed, new, missing, titles):
    path = os.path.join(out, "index.html")
    raw = open(path, "rb").read()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        fail("index.html is not UTF-8: %s" % e)
        return
    check(text.startswith("<!DOCTYPE html>"), "index.html does not start with <!DOCTYPE html>")
    p = Page()
    p.feed(text)
    p.close()
    for e in p.errors[:10]:
        fail("index.html: %s" % e)
    check(not p.stack, "index.html: unclosed %s" % [t for t, _ in p.stack])
    metas = [a for t, a, _, _ in p.tags if t == "meta"]
    check(any(a.get("charset", "").lower() == "utf-8" for a in metas), "no <meta charset=utf-8>")
    check([t for t, _, _, _ in p.tags].count("title") == 1, "not one <title>")

    # Self-contained: no script, nothing fetched, no absolute link.
    for tag, a, card, _ in p.tags:
        where = "<%s> in %s" % (tag, card.get("id") if card else "the page")
        check(tag not in ("script", "link", "iframe", "object", "embed", "base", "frame"),
              "%s: not allowed in a self-contained page" % where)
        for k, v in a.items():
            v = v or ""
            check(not k.startswith("on"), "%s has an event handler %s" % (where, k))
            check(not re.search(r"https?:|//", v) or k == "content" or v.startswith("data:"),
                  "%s: %s=%r refers to the network" % (where, k, v[:80]))
            check(k != "style" or "url(" not in v, "%s: a style with url()" % where)
        if tag == "a":
            href = a.get("href") or ""
            u = urllib.parse.urlsplit(href)
            check(href and not u.scheme and not u.netloc and not href.startswith("/"),
                  "%s: href %r is not a relative link" % (where, href))
        if tag == "img":
            check((a.get("src") or "").startswith("data:image/png;base64,"),
                  "%s: src is not a data: PNG: %r" % (where, (a.get("src") or "")[:60]))
    check("url(" not in p.style and "@import" not in p.style, "the <style> loads a resource")
    check(not re.search(r"https?://", p.style), "the <style> names a URL")

    # Every fragment link has its target.
    ids = {a["id"] for _, a, _, _ in p.tags if "id" in a}
    for tag, a, _, _ in p.tags:
        if tag == "a" and (a.get("href") or "").startswith("#"):
            frag = urllib.parse.unquote(a["href"][1:])
            check(a["href"][1:] in ids or frag in ids, "link %s has no target" % a["href"])

    # Text from JSON is text: the hostile title shows as written, no tag of it parsed.
    page_text = "".join(t for t, _ in p.text)
    norm = " ".join(page_text.split())
    for t in titles:
        check(" ".join(t.split()) in norm, "the title %r is not shown as text" % t)
    check(not any(t in ("b", "script") for t, _, _, _ in p.tags), "a title's markup became tags")

    # Every thumbnail: a PNG of its stated size, the box-filtered image its link opens.
    n = 0
    os.makedirs(thumbs, exist_ok=True)
    for tag, a, card, href in p.tags:
        if tag != "img":
            continue
        where = "img in %s" % (card.get("id") if card else "the page")
        src = a.get("src") or ""
        try:
            data = base64.b64decode(src.split(",", 1)[1], validate=True)
            im = Image.open(io.BytesIO(data))
            im.load()
        except Exception as e:  # noqa: BLE001 (any decoding failure fails the check)
            fail("%s: the data: URI is not a PNG: %s" % (where, e))
            continue
        check(im.format == "PNG", "%s: %s, not PNG" % (where, im.format))
        w, h = int(a.get("width", -1)), int(a.get("height", -1))
        check(im.size == (w, h), "%s: width/height %dx%d, the PNG is %dx%d" % (where, w, h, *im.size))
        check(w <= THUMB_W and h <= THUMB_H, "%s: %dx%d, larger than %dx%d" % (where, w, h, THUMB_W, THUMB_H))
        if not check(href is not None, "%s: not inside a link" % where):
            continue
        target = os.path.join(out, urllib.parse.unquote(href))
        full = os.path.join(target, "frame_00000.png") if os.path.isdir(target) else target
        if check(os.path.isfile(full), "%s: links to %r, which is not there" % (where, href)):
            want = box_shrink(Image.open(full))
            size = (want.shape[1], want.shape[0])
            check(size == im.size, "%s: %dx%d; %s shrunk to fit is %dx%d" %
                  (where, *im.size, href, *size))
            if size == im.size:
                d = np.abs(np.asarray(im.convert("RGB"), float) - want)
                check(d.mean() < 0.2 and d.max() <= 2,
                      "%s: differs from %s shrunk by area: mean %.3f, max %d" %
                      (where, href, d.mean(), d.max()))
        im.convert("RGB").save(os.path.join(thumbs, "%03d.png" % n))
        n += 1
    check(n > 0, "no thumbnail at all")

    # Every scene and item: a card, a thumbnail or a placeholder, every file linked.
    cards = {}
    for tag, a, _, _ in p.tags:
        if tag == "article" and "changed/" not in a.get("id", ""):
            cards[(a.get("data-scene"), a.get("data-name"))] = a
    card_text = {}
    for t, card in p.text:
        if card is not None:
            key = (card.get("data-scene"), card.get("data-name"), card.get("id", ""))
            card_text[key] = card_text.get(key, "") + t
    for stem, summary in summaries(out).items():
        if stem == "compare":
            continue
        check(stem in page_text, "scene %s has no heading" % stem)
        check(summary["scene"] in page_text, "scene path %s not shown" % summary["scene"])
        for item in summary["items"]:
            key = (stem, item["name"])
            label = "%s/%s" % key
            if not check(key in cards, "%s has no card" % label):
                continue
            in_card = [(t, a, href) for t, a, c, href in p.tags
                       if c is not None and (c.get("data-scene"), c.get("data-name")) == key
                       and "changed/" not in c.get("id", "")]
            links = {urllib.parse.unquote(a.get("href", "")).rstrip("/") for t, a, _ in in_card if t == "a"}
            for f in item["files"]:
                rel = "%s/%s" % (stem, f)
                check(rel in links, "%s: %s is not linked from its card" % (label, f))
                check(os.path.exists(os.path.join(out, rel)), "%s: %s is not there" % (label, rel))
            imgs = [a for t, a, _ in in_card if t == "img"]
            has_png = any(f.endswith(".png") or os.path.isdir(os.path.join(out, stem, f))
                          for f in item["files"])
            if has_png:
                check(len(imgs) == 1, "%s: %d thumbnails, expected 1" % (label, len(imgs)))
            else:
                body = card_text.get((stem, item["name"], "%s" % cards[key].get("id")), "")
                check(not imgs, "%s has no PNG but an <img>" % label)
                check(all(f in body for f in item["files"]) and "No PNG" in body,
                      "%s: no placeholder naming its files: %r" % (label, body[:200]))
            body = card_text.get((stem, item["name"], cards[key].get("id")), "")
            q = item.get("quantities") or {}
            for name, v in list(q.items())[:5]:
                check(name in body, "%s: quantity %s not shown" % (label, name))
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    check(("%.6g" % v) in body, "%s: %s = %.6g not shown" % (label, name, v))
            for name, v in (item.get("params") or {}).items():
                check(name in body, "%s: parameter %s not shown" % (label, name))
            for w in item.get("warnings", []):
                check(" ".join(w.split())[:200] in " ".join(body.split()),
                      "%s: warning not shown: %s" % (label, w))

    # The comparison: changed items first, then new, then missing, each
    # with the thumbnails it should have.
    articles = [a for t, a, _, _ in p.tags if t == "article"]
    change_cards = [a for a in articles if a.get("id", "").startswith("changed/")]
    want = [("changed", n) for n in changed] + [("new", n) for n in new] + \
        [("missing", n) for n in missing]
    if not want:
        check(not change_cards and "Changed since the baseline" not in page_text,
              "a comparison section without a comparison")
        return n
    check(articles and articles[0].get("id", "").startswith("changed/"),
          "the first card is not a changed item: %s" % (articles[0].get("id") if articles else None))
    got = [a.get("data-name") for a in change_cards]
    check(got == [n for _, n in want], "changed section lists %s, expected %s" % (got, want))
    for status, name in want:
        card = next((a for a in change_cards if a.get("data-name") == name), None)
        if not card:
            continue
        imgs = [(a, href) for t, a, c, href in p.tags if t == "img" and c is card]
        diffs = [h for _, h in imgs if h and h.startswith("compare/") and h.endswith(".diff.png")]
        body = card_text.get((card.get("data-scene"), name, card.get("id")), "")
        check(status in body, "changed section: %s does not say %s" % (name, status))
        if status == "changed":
            check(len(imgs) >= 2 and diffs, "changed %s: no new thumbnail and diff image (%s)" %
                  (name, [h for _, h in imgs]))
            check("RMS" in body, "changed %s: no RMS" % name)
        elif status == "new":
            check(len(imgs) == 1 and not diffs, "new %s: %d images" % (name, len(imgs)))
        else:
            check(not imgs and "baseline" in body, "missing %s: images, or no note" % name)
    return n


def check_hostile(out, stem, name, marker):
    """A summary.json entry of wrong types and huge lists (test_gallery.sh
    part 5): a short, well-formed page, its text escaped, its lists cut,
    no link leaving the output folder."""
    path = os.path.join(out, "index.html")
    size = os.path.getsize(path)
    check(size < 4 << 20, "index.html is %d bytes: the lists were not cut" % size)
    text = open(path, encoding="utf-8").read()
    p = Page()
    p.feed(text)
    p.close()
    for e in p.errors[:10]:
        fail("index.html: %s" % e)
    check(not p.stack, "index.html: unclosed %s" % [t for t, _ in p.stack])
    check(not any(t == "script" for t, _, _, _ in p.tags), "a <script> in the page")
    card = [a for t, a, _, _ in p.tags
            if t == "article" and a.get("data-scene") == stem and a.get("data-name") == name]
    check(len(card) == 1, "%s/%s: %d cards" % (stem, name, len(card)))
    body = "".join(t for t, c in p.text if c is not None and c.get("data-name") == name)
    check(marker in body, "%s: the hostile string %r is not shown as text" % (name, marker))
    check(len(body) < 60000, "%s: %d characters of card text" % (name, len(body)))
    check("more" in body, "%s: no \"... and N more\" for the long lists" % name)
    for t, a, c, _ in p.tags:
        if t == "a":
            href = urllib.parse.unquote(a.get("href", ""))
            check(".." not in href.split("/") and ":" not in href.split("/")[0],
                  "a link leaves the folder: %r" % a.get("href"))
            if not href.startswith("#"):
                check(os.path.exists(os.path.join(out, href)), "link to %r: not there" % href)
    return size


def packed(rgb):
    """Each pixel's colour as one integer, for fast equality."""
    rgb = rgb.astype(np.int32)
    return rgb[..., 0] << 16 | rgb[..., 1] << 8 | rgb[..., 2]


def find_thumbs(shot_path, thumbs):
    """Each thumbnail somewhere in the screenshot, each <img> at a place of
    its own (a scene rendered twice has the same thumbnails twice: a broken
    one must not be excused by its twin): candidate places from its rarest
    colours (a browser shows an image at its own size, 1:1, pixel for
    pixel), each confirmed by the mean difference over all its pixels."""
    shot = np.asarray(Image.open(shot_path).convert("RGB")).astype(np.int16)
    key = packed(shot)
    H, W, _ = shot.shape
    files = sorted(glob.glob(os.path.join(thumbs, "*.png")))
    check(files, "no thumbnails to look for")
    best = 0.0
    used = set()  # where a thumbnail was found: two <img> are two places
    for f in files:
        t = np.asarray(Image.open(f).convert("RGB")).astype(np.int16)
        h, w, _ = t.shape
        tkey = packed(t).reshape(-1)
        ink = t.min(axis=2) < 230
        colours, first, counts = np.unique(tkey, return_index=True, return_counts=True)
        # Rare, and not near white: the page has white everywhere.
        light = np.minimum(np.minimum(colours >> 16, colours >> 8 & 255), colours & 255) > 235
        found = None
        for c in np.argsort(counts + light * 10 ** 9)[:6]:
            py, px = divmod(int(first[c]), w)
            for pos in np.flatnonzero(key.reshape(-1) == colours[c])[:20000]:
                y0, x0 = divmod(int(pos), W)
                y0, x0 = y0 - py, x0 - px
                if y0 < 0 or x0 < 0 or y0 + h > H or x0 + w > W:
                    continue
                win = shot[y0:y0 + h, x0:x0 + w]
                if np.abs(win[::7, ::7] - t[::7, ::7]).mean() >= 8:
                    continue
                d = np.abs(win - t)
                # Over all pixels, and over the ink alone: a mostly white
                # plot differs little on average even when its lines do.
                if (x0, y0) not in used and d.mean() < 4 and (not ink.any() or d[ink].mean() < 4):
                    found = (x0, y0)
                    used.add(found)
                    best = max(best, d.mean())
                    break
            if found:
                break
        check(found is not None, "thumbnail %s (%dx%d) is not in the screenshot" %
              (os.path.basename(f), w, h))
    print("%s: the largest mean difference of a thumbnail found: %.3f" % (shot_path, best))
    return len(files)


def main():
    args = sys.argv[1:]
    if args[0] == "check":
        out, thumbs = args[1], args[2]
        lists = {"--changed": [], "--new": [], "--missing": [], "--title": []}
        rest = args[3:]
        for i in range(0, len(rest), 2):
            lists[rest[i]].append(rest[i + 1])
        n = check_page(out, thumbs, lists["--changed"], lists["--new"], lists["--missing"],
                       lists["--title"])
        print("%s: %s thumbnails, %d checks, %d failed" % (out, n, checks, fails))
    elif args[0] == "hostile":
        size = check_hostile(args[1], args[2], args[3], args[4])
        print("%s: hostile summary: %d bytes, %d checks, %d failed" % (args[1], size, checks, fails))
    elif args[0] == "find":
        n = find_thumbs(args[1], args[2])
        print("%s: %d thumbnails looked for, %d checks, %d failed" % (args[1], n, checks, fails))
    sys.exit(min(fails, 100))


if __name__ == "__main__":
    main()
