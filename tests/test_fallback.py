#!/usr/bin/python3
"""Characters the chosen font lacks come from a fontconfig fallback.

A figure titled in Japanese, with a Japanese legend entry, in DejaVu Sans
(which has no kana or kanji), in all four formats:

  1. summary.json's "fonts" lists DejaVu Sans first, then the fallback
     file that fontconfig gives for the title's characters (fc-match
     ':charset=...' here, an independent asking).
  2. PNG: the title's ink, cut out by its box in "texts", matches FreeType's
     own setting of the title (PIL, the fallback file and face, at the
     title's 1.3 em) far better than the empty boxes (DejaVu's missing
     glyph) that a figure without fallback draws: the check tells the two
     apart, it does not only find ink.
  3. PDF: pdffonts lists the fallback as an embedded subset, and
     pdftotext gives the title back.
  4. EPS, through ghostscript, and the PDF, through pdftoppm: the same
     title ink as the PNG.
  5. SVG: the title's <text> names the fallback family after DejaVu Sans,
     and holds the title's characters.

Needs fonts-noto-cjk (tools/install-deps.sh); without a CJK font the test
fails naming the package. KEEP=1 keeps the folder.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
from PIL import Image, ImageFont, ImageDraw

import testlib  # noqa: F401 (apogee's MALLOC_PERTURB_, tests/testlib.py)

APOGEE = os.environ["APOGEE"]
TITLE = "放物線の軌道"
LABEL = "軌道"
failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1


def fc_match(query, fmt):
    r = subprocess.run(["fc-match", "-f", fmt, query], capture_output=True, text=True)
    return r.stdout.strip()


def mask(img):
    """Ink of a grey crop (dark text on white) as booleans, cut to its ink."""
    a = np.asarray(img.convert("L"), dtype=float)
    m = a < 128
    ys, xs = np.nonzero(m)
    if len(xs) == 0:
        return m
    return m[ys.min():ys.max() + 1, xs.min():xs.max() + 1]


def iou(a, b):
    """Overlap of two ink masks, b scaled to a's size."""
    if a.size == 0 or b.size == 0:
        return 0.0
    bi = Image.fromarray((b * 255).astype(np.uint8)).resize(
        (a.shape[1], a.shape[0]), Image.BILINEAR)
    bm = np.asarray(bi) >= 128
    return float((a & bm).sum()) / max(1, (a | bm).sum())


def pil_text(path, index, size, text):
    font = ImageFont.truetype(path, size=int(round(size)), index=index)
    l, t, r, b = font.getbbox(text)
    img = Image.new("L", (r - l + 8, b - t + 8), 255)
    ImageDraw.Draw(img).text((4 - l, 4 - t), text, font=font, fill=0)
    return mask(img)


def main():
    cjk_file = fc_match(":charset=653e 8ecc", "%{file}")
    cjk_index = int(fc_match(":charset=653e 8ecc", "%{index}") or 0)
    if "CJK" not in cjk_file and "cjk" not in cjk_file:
        print("FAIL no CJK font installed (fc-match gives %r): install the Debian "
              "package fonts-noto-cjk" % cjk_file)
        return 1
    dejavu = fc_match("DejaVu Sans", "%{file}")
    t = tempfile.mkdtemp(prefix="apogee-fallback-")
    scene = os.path.join(t, "cjk.ini")
    with open(scene, "w", encoding="utf-8") as f:
        f.write("[scene]\nwidth = 85mm\nheight = 60mm\ndpi = 300\nfont_size = 8\n"
                "font = DejaVu Sans\n\n[figure jp]\ntask = analytic\n"
                "title = %s\nlegend_labels = %s | - | -\n"
                "format = png, pdf, svg, eps\n" % (TITLE, LABEL))
    r = subprocess.run([APOGEE, "-q", "-o", os.path.join(t, "out"), scene],
                       capture_output=True, text=True)
    check(r.returncode == 0, "apogee renders a Japanese title (exit %d) %s"
          % (r.returncode, r.stderr.strip()))
    d = os.path.join(t, "out", "cjk")
    with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
        item = json.load(f)["items"][0]

    # 1. the font files
    fonts = item.get("fonts", [])
    check(len(fonts) == 2 and os.path.realpath(fonts[0]) == os.path.realpath(dejavu)
          and os.path.realpath(fonts[1]) == os.path.realpath(cjk_file),
          "summary.json fonts = [DejaVu Sans, %s]: %s" % (os.path.basename(cjk_file), fonts))

    # 2. the PNG's title against FreeType's setting, and against empty boxes
    title = [x for x in item["texts"] if x["role"] == "title"]
    check(len(title) == 1 and title[0]["text"] == TITLE, "one title text, the Japanese one")
    if not title:
        return 1
    box = title[0]["box"]
    png = Image.open(os.path.join(d, "jp.png")).convert("RGB")
    got = mask(png.crop(box))
    size = item["font_px"] * 1.3
    want = pil_text(cjk_file, cjk_index, size, TITLE)
    tofu = pil_text(dejavu, 0, size, TITLE)
    real, boxes = iou(got, want), iou(got, tofu)
    check(real > 0.6 and real > boxes + 0.2,
          "PNG title is the CJK glyphs: overlap %.2f with FreeType's setting, %.2f with "
          "DejaVu's missing-glyph boxes" % (real, boxes))
    h_want, w_want = want.shape
    check(abs(got.shape[1] - w_want) <= 0.08 * w_want + 2,
          "PNG title ink width %d px, FreeType's %d px" % (got.shape[1], w_want))
    legend = [x for x in item["texts"] if x["role"] == "legend" and x["text"] == LABEL]
    check(len(legend) == 1, "the legend entry %s is drawn" % LABEL)
    if legend:
        lg = mask(png.crop(legend[0]["box"]))
        lw = pil_text(cjk_file, cjk_index, item["font_px"], LABEL)
        check(iou(lg, lw) > 0.5, "legend entry overlap %.2f with FreeType's" % iou(lg, lw))

    # 3. the PDF's fonts and text
    pdf = os.path.join(d, "jp.pdf")
    pf = subprocess.run(["pdffonts", pdf], capture_output=True, text=True).stdout
    rows = [l.split() for l in pf.splitlines()[2:]]
    cjk_rows = [row for row in rows if "CJK" in row[0]]
    check(len(cjk_rows) >= 1 and all("+" in row[0] and row[-5:-3] == ["yes", "yes"]
                                     for row in cjk_rows),
          "pdffonts: the CJK fallback embedded as a subset: %s" % [r[0] for r in cjk_rows])
    txt = subprocess.run(["pdftotext", pdf, "-"], capture_output=True, text=True).stdout
    check(TITLE in txt.replace(" ", ""), "pdftotext gives the title back")

    # 4. the PDF and EPS drawn: the same title as the PNG
    w_px = png.size[0]
    subprocess.run(["pdftoppm", "-png", "-r", "300", "-singlefile", pdf,
                    os.path.join(t, "pdf")], check=False)
    subprocess.run(["gs", "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-dEPSCrop",
                    "-sDEVICE=png16m", "-r300", "-o", os.path.join(t, "eps.png"),
                    os.path.join(d, "jp.eps")], check=False)
    for name in ("pdf", "eps"):
        p = os.path.join(t, name + ".png")
        if not os.path.exists(p):
            check(False, "%s rasterised" % name)
            continue
        img = Image.open(p).convert("RGB")
        if img.size[0] != w_px:
            img = img.resize(png.size, Image.BILINEAR)
        ov = iou(got, mask(img.crop(box)))
        check(ov > 0.6, "%s title overlap with the PNG's: %.2f" % (name.upper(), ov))

    # 5. the SVG names the fallback family
    svg = ET.parse(os.path.join(d, "jp.svg")).getroot()
    texts = [e for e in svg.iter() if e.tag.endswith("text") and (e.text or "") == TITLE]
    fam = texts[0].get("font-family", "") if texts else ""
    check(len(texts) == 1 and fam.startswith("'DejaVu Sans', 'Noto Sans CJK")
          and fam.endswith("sans-serif"), "SVG title font-family: %s" % fam)

    if os.environ.get("KEEP"):
        print("kept", t)
    else:
        shutil.rmtree(t)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
