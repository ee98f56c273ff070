#!/usr/bin/env python3
"""The codec's own bytes of an inter frame against a reference moved by the
true motion: the oracle of docs/notes/2026-12-24-liquid-inter.md.

For each frame k in the range, `isoz encode --sequence R B --json` codes B =
frame k against a reference R: the frame before it (what isoz does), or that
frame moved to frame k's time by the true motion or by a field fitted to it
(written by `isoz_bench_liquid_inter --write-warped DIR`), or by a field fitted
to the two surfaces alone (surfin16, surfin32: the input frame k-1 warped;
surf16, surf32: frame k-1 as the decoder has it, warped; one folder per
--error, so WARPED_DIR may hold "{error}", replaced by each --error as %g).
Frame 1 of each
two-frame stream is the inter frame; its candidates give its bytes as intra,
inter (reference tangents), inter-tangent-bins and inter-octree, so every row
compares codings of the same frame B. Intra is the same file each time, so
the rows differ only in the reference.

  liquid_oracle.py FRAMES_DIR WARPED_DIR --first 17 --last 23 --errors 0.05,0.025 [--isoz build/apps/isoz/isoz]
                   [--refs previous,true,fit16,fit32,surfin16,surf16] [--keep]

Prints one line per reference and --error: the sums over the frames of
each candidate's bytes, the chosen coding's bytes, and how many frames had
reference tangents refused (a vertex beyond the bound). --keep keeps each
two-frame stream as WORK/REF_ERROR_NNNN.isozs (NNNN: frame k), for `isoz
decode --frame 1` and a distance to the input frame.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def encode(isoz, ref, frame, error, out):
    cmd = [isoz, "encode", "--sequence", ref, frame, "--error", str(error), "--key-interval", "100000",
           "-q", "--json", "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed: " + " ".join(cmd) + "\n" + r.stderr)
    return json.loads(r.stdout)["frames"][1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("frames")
    p.add_argument("warped")
    p.add_argument("--first", type=int, required=True)
    p.add_argument("--last", type=int, required=True)
    p.add_argument("--errors", default="0.05,0.025")
    p.add_argument("--isoz", default="build/apps/isoz/isoz")
    p.add_argument("--refs", default="previous,true,fit16,fit32")
    p.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "liquid_oracle"))
    p.add_argument("--keep", action="store_true", help="keep every two-frame stream in --work")
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    names = ["intra", "inter", "inter-tangent-bins", "inter-octree"]
    print("reference\terror\tframes\t" + "\t".join(names) +
          "\tchosen\tchosen_octree\tchosen_geometry\tchosen_motion\trefused_tangents\tinter_largest_slide_vox\tcodings")
    for error in [float(e) for e in a.errors.split(",")]:
        for ref in a.refs.split(","):
            sums = dict.fromkeys(names, 0)
            chosen = refused = octree = geometry = motion = 0
            slide = 0.0
            codings = {}
            for k in range(a.first, a.last + 1):
                frame = os.path.join(a.frames, "frame_%04d.vdb" % k)
                r = (os.path.join(a.frames, "frame_%04d.vdb" % (k - 1)) if ref == "previous"
                     else os.path.join(a.warped.replace("{error}", "%g" % error), "%s_%04d.vdb" % (ref, k)))
                out = "%s_%g_%04d.isozs" % (ref, error, k) if a.keep else "pair.isozs"
                f = encode(a.isoz, r, frame, error, os.path.join(a.work, out))
                cands = {c["name"]: c for c in f["candidates"]}
                for n in names:
                    sums[n] += cands[n]["bytes"] if n in cands else 0
                chosen += f["bytes"]
                octree += f["octree_bytes"]
                geometry += f["geometry_bytes"]
                motion += f["motion_bytes"]
                refused += bool(cands.get("inter", {}).get("refused", False))
                slide = max(slide, cands.get("inter", {}).get("largest_slide_vox", 0.0))
                codings[f["coding"]] = codings.get(f["coding"], 0) + 1
            print("%s\t%g\t%d\t%s\t%d\t%d\t%d\t%d\t%d\t%.2f\t%s" % (ref, error, a.last - a.first + 1,
                                                  "\t".join(str(sums[n]) for n in names), chosen, octree,
                                                  geometry, motion, refused, slide,
                                                  ",".join("%s:%d" % kv for kv in sorted(codings.items()))))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
