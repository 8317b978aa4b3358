#!/usr/bin/env python3
"""Makes the golden images of tests/golden on purpose, each measured against the reference
tracer before it is stored.

    scripts/approve_goldens.py [--build build] [--approve NAME ... | --approve-all]

Renders every view of tests/golden/goldens.txt as the golden test does (the GL test binary
with VITRUM_GOLDEN_OUT set, so the pixels are the test's own), traces the same view with
`vitrum trace` and prints, per view: the rule's verdict against the stored golden (if any),
the PSNR against the trace over the whole image and over its mirrors and glass, and the black
holes (mirror or glass pixels drawn black where the trace is lit, as bench/accuracy.py counts
them). Without --approve nothing is stored. With it, the named views' candidates replace their
goldens, and tests/golden/APPROVED.md records the figures they were approved with; a view
whose black holes exceed 1 % of its mirror and glass pixels, or whose whole-image PSNR against
the trace is under 20 dB, is refused, since the picture is then wrong, not merely different.
Candidates, traces and differences stay in BUILD/golden-candidates.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import accuracy  # noqa: E402  (read_png, lit_in_mask, black_holes: the report's own measures)

GOLDEN = os.path.join(ROOT, "tests", "golden")
MIN_PSNR = 20.0
MAX_BLACK_HOLES = 0.01


def views():
    out = []
    with open(os.path.join(GOLDEN, "goldens.txt")) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, scene, camera, size = line.split()
                out.append((name, scene, camera, size))
    return out


def run(command, env=None):
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if result.returncode != 0:
        sys.exit("approve_goldens: %s failed:\n%s%s" % (" ".join(command), result.stdout,
                                                       result.stderr))
    return result.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--approve", nargs="+", default=[], metavar="NAME")
    parser.add_argument("--approve-all", action="store_true")
    args = parser.parse_args()
    vitrum = os.path.join(args.build, "apps", "vitrum", "vitrum")
    tests = os.path.join(args.build, "tests", "vitrum_gl_tests")
    out = os.path.join(args.build, "golden-candidates")
    os.makedirs(out, exist_ok=True)
    known = [v[0] for v in views()]
    chosen = known if args.approve_all else args.approve
    for name in chosen:
        if name not in known:
            sys.exit("approve_goldens: %s is not a view of tests/golden/goldens.txt (%s)"
                     % (name, ", ".join(known)))

    print("approve_goldens: rendering the candidates (%s)" % tests, file=sys.stderr)
    run([tests, "--gtest_filter=GoldenImages.*"], env=dict(os.environ, VITRUM_GOLDEN_OUT=out))

    figures, refused = {}, []
    print("%-18s %-26s %12s %12s %8s" % ("view", "against the golden", "PSNR whole", "PSNR glass",
                                          "black"))
    for name, scene, camera, size in views():
        candidate = os.path.join(out, name + ".png")
        trace = os.path.join(out, name + "-trace.png")
        mask = os.path.join(out, name + "-mask.png")
        print("approve_goldens: tracing %s" % name, file=sys.stderr)
        run([vitrum, "trace"] + ([] if scene == "default" else [os.path.join(ROOT, scene)]) +
            ([] if camera == "-" else ["--camera", camera]) +
            ["--size", size, "--out", trace, "--mask-out", mask])
        measured = json.loads(run([vitrum, "compare", trace, candidate, "--mask", mask,
                                   "--json"]))
        lit, inside = accuracy.lit_in_mask(trace, mask)
        holes = accuracy.black_holes(lit, inside, candidate)
        golden = os.path.join(GOLDEN, name + ".png")
        verdict = "no golden yet"
        if os.path.exists(golden):
            diff = os.path.join(out, name + "-difference.png")
            against = json.loads(run([vitrum, "compare", golden, candidate, "--diff", diff,
                                      "--json"]))
            largest = against["whole"]["maxAbsError"]
            verdict = "identical" if largest == 0 else "differs, at most %d codes" % largest
        whole = measured["whole"]["psnr"]
        glass = measured.get("masked", {}).get("psnr")
        figures[name] = (whole, glass, holes, inside)
        print("%-18s %-26s %12s %12s %7.2f%%" % (name, verdict, accuracy.fmt(whole),
                                                 accuracy.fmt(glass) if inside else "no glass",
                                                 100 * holes))
        if name in chosen and (holes > MAX_BLACK_HOLES or (whole is not None and whole < MIN_PSNR)):
            refused.append(name)

    if refused:
        sys.exit("approve_goldens: not approved, the pictures are wrong against the tracer: %s"
                 % ", ".join(refused))
    if not chosen:
        print("approve_goldens: nothing approved (--approve NAME ... or --approve-all)",
              file=sys.stderr)
        return
    revision = run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).strip()
    # The driver the goldens hold the pixels of: the golden test skips any other.
    renderer = next(line.split()[1] for line in run([vitrum, "info", "--gl"]).splitlines()
                    if line.startswith("renderer:"))
    recorded = os.path.join(GOLDEN, "RENDERER")
    if os.path.exists(recorded) and open(recorded).read().split()[0] != renderer:
        if not args.approve_all:
            sys.exit("approve_goldens: the goldens hold %s's pixels and this GL is %s: approve "
                     "them all again (--approve-all), not some" % (open(recorded).read().split()[0],
                                                                 renderer))
    with open(recorded, "w") as f:
        f.write(renderer + "\n")
    for name in chosen:
        with open(os.path.join(out, name + ".png"), "rb") as src, \
                open(os.path.join(GOLDEN, name + ".png"), "wb") as dst:
            dst.write(src.read())
    record = os.path.join(GOLDEN, "APPROVED.md")
    rows = {}
    if os.path.exists(record):
        with open(record) as f:
            for line in f:
                if line.startswith("| ") and not line.startswith("| view") and \
                        not line.startswith("|--"):
                    rows[line.split("|")[1].strip()] = line
    today = datetime.date.today().isoformat()
    for name in chosen:
        whole, glass, holes, inside = figures[name]
        rows[name] = "| %s | %s | %s | %s | %.2f %% | %s | %s |\n" % (
            name, accuracy.fmt(whole), accuracy.fmt(glass) if inside else "no glass",
            inside, 100 * holes, today, revision)
    with open(record, "w") as f:
        f.write("# Approved golden images\n\n"
                "Written by `scripts/approve_goldens.py`: each golden's figures against the "
                "reference tracer (`vitrum trace`, one ray a pixel) when it was approved. "
                "PSNR in dB over the whole image and over the tracer's mirror and glass mask; "
                "black holes as a share of that mask.\n\n"
                "| view | PSNR whole | PSNR mirrors and glass | mask pixels | black holes | "
                "approved | at |\n|---|---|---|---|---|---|---|\n")
        for name in known:
            if name in rows:
                f.write(rows[name])
    print("approve_goldens: approved %s" % ", ".join(chosen), file=sys.stderr)


if __name__ == "__main__":
    main()
