#!/usr/bin/env python3
"""Solid glass before and after: a glass cube and a prism drawn by two vitrum binaries beside
the reference tracer, with the accuracy report's figures (docs/GLASS.md).

Usage:
  python3 bench/before_after.py --before OLD_VITRUM --before-label COMMIT [--after NEW_VITRUM]

OLD_VITRUM is any vitrum binary, for instance one built from an older commit in a git
worktree (git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build
-DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build -j 2 --target vitrum). Both draw
each view in their own default mode at the accuracy report's size and depth; the newer binary
measures both against the trace (bench/accuracy.py's metrics). The traces are reused from
--work when bench/accuracy.py left them there, else made (a minute a view).
"""

import argparse
import json
import os
import struct
import sys
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import accuracy  # noqa: E402  (the views, the metrics and the PNG reader)

# Views of accuracy.VIEWS: the glass cube and the prism that issue 10 asks to see, then the
# cylinder and the pool from under water, where the change is largest.
DEFAULT_VIEWS = ["cube-above", "cube-corner", "default-cube", "prism-above", "prism-front",
                 "cylinder-above", "pool-under"]
GAP = 4  # pixels of magenta between the panels


def write_png(path, width, height, rows):
    """rows: height bytearrays of width RGB pixels. Written whole, then renamed."""
    raw = b"".join(b"\0" + bytes(r) for r in rows)

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data)))

    temporary = path + ".part"
    with open(temporary, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" +
                chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    os.replace(temporary, path)


def side_by_side(path, images):
    """The images (paths of PNGs of one size) left to right, magenta gaps between them."""
    decoded = [accuracy.read_png(p) for p in images]
    width, height = decoded[0][0], decoded[0][1]
    rows = []
    for y in range(height):
        row = bytearray()
        for i, (w, h, channels, pixels) in enumerate(decoded):
            if (w, h) != (width, height):
                sys.exit("before_after: %s is %dx%d, not %dx%d" % (images[i], w, h, width, height))
            line = pixels[y]
            for x in range(w):
                row += bytes(line[x * channels:x * channels + 3])
            if i + 1 < len(decoded):
                row += bytes([255, 0, 255]) * GAP
        rows.append(row)
    write_png(path, len(rows[0]) // 3, height, rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before", required=True, help="the older vitrum binary")
    parser.add_argument("--before-label", required=True, help="what it was built from")
    parser.add_argument("--after", default="build/apps/vitrum/vitrum")
    parser.add_argument("--after-label", default="", help="default: git describe of HEAD")
    parser.add_argument("--views", default=",".join(DEFAULT_VIEWS))
    parser.add_argument("--size", default="480x270")
    parser.add_argument("--max-depth", type=int, default=6)
    parser.add_argument("--work", default="build/accuracy")
    parser.add_argument("--out", default="docs/glass", help="the pictures' folder")
    parser.add_argument("--doc", default="docs/GLASS.md")
    args = parser.parse_args()

    started = time.time()
    os.chdir(accuracy.ROOT)
    before, after = os.path.abspath(args.before), os.path.abspath(args.after)
    for binary in (before, after):
        if not os.access(binary, os.X_OK):
            sys.exit("before_after: no vitrum at %s" % binary)
    by_name = {v[0]: v for v in accuracy.VIEWS}
    unknown = [n for n in args.views.split(",") if n not in by_name]
    if unknown:
        sys.exit("before_after: --views: unknown view %s (bench/accuracy.py's VIEWS)"
                 % ", ".join(unknown))
    views = [by_name[n] for n in args.views.split(",")]
    after_label = (args.after_label or
                   accuracy.run(["git", "describe", "--always", "--dirty"])[1].strip())
    work, out = os.path.abspath(args.work), os.path.abspath(args.out)
    os.makedirs(work, exist_ok=True)
    os.makedirs(out, exist_ok=True)
    common = ["--size", args.size, "--max-depth", str(args.max_depth)]

    results = []
    for index, (name, scene, camera, _, title) in enumerate(views):
        print("before_after: %s (%d of %d)" % (name, index + 1, len(views)), file=sys.stderr)
        trace = os.path.join(work, name + "-trace")
        if not all(os.path.exists(trace + ext) for ext in (".png", "-mask.png", ".pfm")):
            accuracy.run([after, "trace"] + accuracy.scene_args(scene) + camera + common +
                         ["--spp", "1", "--threads", "1", "--out", trace + ".png",
                          "--mask-out", trace + "-mask.png", "--points-out", trace + ".pfm"])
        lit = accuracy.lit_in_mask(trace + ".png", trace + "-mask.png")
        figures = {}
        for tag, binary in (("before", before), ("after", after)):
            stem = os.path.join(work, "%s-%s" % (name, tag))
            accuracy.run([binary, "render"] + accuracy.scene_args(scene) + camera + common +
                         ["--frames", "1", "--out", stem + ".png", "--points-out", stem + ".pfm"])
            compared = json.loads(accuracy.run(
                [after, "compare", trace + ".png", stem + ".png", "--mask", trace + "-mask.png",
                 "--json", "--points", stem + ".pfm", trace + ".pfm", "--search", "16"])[1])
            compared["blackHoles"] = accuracy.black_holes(*lit, stem + ".png")
            compared["nearBlack"] = accuracy.black_holes(*lit, stem + ".png",
                                                         accuracy.NEAR_BLACK_CODE)
            figures[tag] = compared
        side_by_side(os.path.join(out, name + ".png"),
                     [os.path.join(work, name + "-before.png"),
                      os.path.join(work, name + "-after.png"), trace + ".png"])
        results.append((name, title, figures))

    def cells(r):
        points = r.get("points", {})
        return "%.2f %% | %.2f %% | %s dB | %s px over %s points" % (
            100 * r["blackHoles"], 100 * r["nearBlack"], accuracy.fmt(accuracy.psnr_of(r)),
            accuracy.fmt(points.get("mean")), points.get("measured", "n/a"))

    lines = [
        "# Solid glass before and after",
        "",
        "A glass cube and a hexagonal prism of the accuracy report (docs/ACCURACY.md), each",
        "drawn by vitrum at `%s` (before) and at `%s` (after), in each one's default mode, beside"
        % (args.before_label, after_label),
        "the reference tracer. Made by",
        "`python3 bench/before_after.py --before OLD_VITRUM --before-label %s` (%s, depth %d,"
        % (args.before_label, args.size, args.max_depth),
        "llvmpipe); the figures are the accuracy report's, measured by the newer binary's",
        "`vitrum compare` over the glass and mirrors' mask: **black holes** (masked pixels drawn",
        "black, largest channel ≤ %d of 255, where the trace is not, largest channel > %d; aim"
        % (accuracy.BLACK_CODE, accuracy.LIT_CODE),
        "≤ 1 %%), the same with drawn pixels up to %d of 255 (**near black**: glass drawn over a"
        % accuracy.NEAR_BLACK_CODE,
        "black portal image keeps its tint and highlight, a few codes over 8), PSNR over the",
        "mask, and the **mean geometric error** (pixels from each drawn",
        "point to where the trace shows it, over the points measured; aim ≤ 1 px). Before, a",
        "pixel whose own ray is totally reflected wrote no point, so the error left out exactly",
        "those pixels; after, they are measured too (issue 10, item 4), which is why some views",
        "measure more points and a larger error with a better picture.",
        "",
        "| view | before: black holes | near black | PSNR | geometry | after: black holes | "
        "near black | PSNR | geometry |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, title, figures in results:
        lines.append("| %s | %s | %s |" % (name, cells(figures["before"]), cells(figures["after"])))
    lines.append("")
    lines.append("Each picture: before, after, the trace.")
    for name, title, _ in results:
        lines += ["", "## %s: %s" % (name, title), "",
                  "![%s before, after and traced](%s/%s.png)"
                  % (name, os.path.relpath(out, os.path.dirname(os.path.abspath(args.doc))), name)]
    temporary = args.doc + ".part"
    with open(temporary, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(temporary, args.doc)
    print("before_after: wrote %s and %d pictures in %s (%.0f s)"
          % (args.doc, len(results), out, time.time() - started), file=sys.stderr)


if __name__ == "__main__":
    main()
