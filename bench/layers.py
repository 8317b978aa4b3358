#!/usr/bin/env python3
"""The cost of layer expressions (README "Layer expressions"), measured with vitrum's own frame
timer in interleaved rounds (A B A B ...), each figure a median:

- the layered example scenes at --texture-units 8 (one pass a material) against 2 (three
  passes for the gallery's panel, two for the pool's water): the cost of extra passes;
- blur(): the brushed-metal floor blurred by its roughness map against the same floor with a
  sharp reflection (a copy of the scene with `base * reflection`): the mip chain's cost;
- shader compile time: programs compiled by the first frame, and milliseconds a program, with
  Mesa's shader cache off;
- with --baseline VITRUM (a build from before layer expressions): the default scene and the
  glass cube, this build against that one, so that the built-in materials as expressions are
  seen not to slow them.

Prints a Markdown section for BENCHMARKS.md. Run from the repository, after `make build`:
    python3 bench/layers.py [--rounds 5] [--size 640x360] [--frames 7] [--baseline OLD_VITRUM]
        [--only k|blur|compile|baseline] [--views gallery,panel,above,grazing]
        [--baseline-views overview,corner,above]
"""
import argparse
import json
import os
import re
import statistics
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENES = os.path.join(ROOT, "scenes")
SIZE = "640x360"
FRAMES = 7


def frame_ms(vitrum, args, frames=None):
    """vitrum's median ms per frame for `args` (FRAMES frames), and its compiled programs."""
    frames = frames or FRAMES
    env = dict(os.environ, MESA_SHADER_CACHE_DISABLE="true")
    out = subprocess.run([vitrum, "render", *args, "--size", SIZE, "--frames", str(frames),
                          "--out", os.path.join(tempfile.gettempdir(), "layers-bench.png")],
                         check=True, capture_output=True, text=True, env=env).stdout
    ms = float(re.search(r"([\d.]+) ms per frame", out).group(1))
    compiled = re.search(r"(\d+) GL programs compiled in (\d+) ms", out)
    return ms, (int(compiled.group(1)), int(compiled.group(2))) if compiled else None


def interleaved(rounds, a, b):
    """Medians of A and B and of the pair-by-pair ratio A / B, over `rounds` rounds A B."""
    times_a, times_b, ratios = [], [], []
    for _ in range(rounds):
        ta, _ = a()
        tb, _ = b()
        times_a.append(ta)
        times_b.append(tb)
        ratios.append(ta / tb)
    return statistics.median(times_a), statistics.median(times_b), statistics.median(ratios)


def with_layers(glb, material, layers, path):
    """A copy of the .glb `glb` with material `material`'s expression replaced by `layers`."""
    data = open(glb, "rb").read()
    length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + length])
    for m in doc["materials"]:
        if m.get("name") == material:
            m["extras"] = {"vitrum": {"layers": layers}}
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + length:]
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + len(rest)))
        f.write(struct.pack("<II", len(text), 0x4E4F534A) + text + rest)


def blur(args, v, brushed, out):
    sharp = os.path.join(tempfile.gettempdir(), "brushed_sharp.glb")
    with_layers(brushed, "BrushedMetal", "base * reflection", sharp)
    blurred_ms, sharp_ms, ratio = interleaved(
        args.rounds, lambda: frame_ms(v, [brushed, "--camera", "floor"]),
        lambda: frame_ms(v, [sharp, "--camera", "floor"]))
    out.append("")
    out.append(f"blur(): brushed_metal floor {blurred_ms:.1f} ms blurred against {sharp_ms:.1f} "
               f"ms sharp (`base * reflection`), blurred / sharp {ratio:.3f}.")
    print(out[-1], file=sys.stderr)


def main():
    global SIZE, FRAMES
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--vitrum", default=os.path.join(ROOT, "build/apps/vitrum/vitrum"))
    parser.add_argument("--baseline", help="a vitrum built before layer expressions")
    parser.add_argument("--size", default=SIZE)
    parser.add_argument("--frames", type=int, default=FRAMES)
    parser.add_argument("--only", choices=["k", "blur", "compile", "baseline"])
    parser.add_argument("--views", default="gallery,panel,above,grazing",
                        help="the cameras of the k = 8 against k = 2 table")
    parser.add_argument("--baseline-views", default="overview,corner,above",
                        help="the cameras of the before and after table")
    args = parser.parse_args()
    SIZE, FRAMES = args.size, args.frames
    part = lambda name: args.only in (None, name)
    v = args.vitrum
    out = [f"{SIZE}, {FRAMES} frames a run, {args.rounds} rounds:", ""]
    views = [(scene, camera) for scene, camera in
             [("layer_gallery.glb", "gallery"), ("layer_gallery.glb", "panel"),
              ("rippled_pool.glb", "above"), ("rippled_pool.glb", "grazing")]
             if camera in args.views.split(",") and part("k")]
    if views:
        out.append("| view | k = 8 (ms) | k = 2 (ms) | k = 2 / k = 8 |")
        out.append("|---|---|---|---|")
    for scene, camera in views:
        path = os.path.join(SCENES, scene)
        base = [path, "--camera", camera]
        two, eight, ratio = interleaved(
            args.rounds, lambda: frame_ms(v, base + ["--texture-units", "2"]),
            lambda: frame_ms(v, base + ["--texture-units", "8"]))
        out.append(f"| {scene[:-4]} {camera} | {eight:.1f} | {two:.1f} | {ratio:.3f} |")
        print(out[-1], file=sys.stderr)

    brushed = os.path.join(SCENES, "brushed_metal.glb")
    if part("blur"):
        blur(args, v, brushed, out)
    if part("compile"):
        out.append("")
        out.append("| first frame of | programs compiled | ms | ms a program |")
        out.append("|---|---|---|---|")
        for name, base in [("layer_gallery gallery",
                            [os.path.join(SCENES, "layer_gallery.glb"), "--camera", "gallery"]),
                           ("rippled_pool above",
                            [os.path.join(SCENES, "rippled_pool.glb"), "--camera", "above"]),
                           ("brushed_metal floor", [brushed, "--camera", "floor"]),
                           ("default overview", [])]:
            count, ms = frame_ms(v, base, frames=1)[1]
            out.append(f"| {name} | {count} | {ms} | {ms / max(count, 1):.0f} |")

    if args.baseline and part("baseline"):
        out.append("")
        out.append("| view | before (ms) | after (ms) | after / before |")
        out.append("|---|---|---|---|")
        for label, base in [("default overview", []),
                            ("glass_cube corner",
                             [os.path.join(SCENES, "glass_cube.glb"), "--camera", "corner"]),
                            ("water_pool above",
                             [os.path.join(SCENES, "water_pool.glb"), "--camera", "above"])]:
            if label.split()[1] not in args.baseline_views.split(","):
                continue
            after, before, ratio = interleaved(args.rounds, lambda: frame_ms(v, base),
                                               lambda: frame_ms(args.baseline, base))
            out.append(f"| {label} | {before:.1f} | {after:.1f} | {ratio:.3f} |")
            print(out[-1], file=sys.stderr)
    print("\n".join(out))


if __name__ == "__main__":
    main()
