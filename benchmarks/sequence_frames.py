#!/usr/bin/env python3
"""Bytes of every frame of a sequence at one --error, intra against inter, as a CSV and an SVG.

  /usr/bin/python3 benchmarks/sequence_frames.py FOLDER [--error 0.025] [--frames N] [--name NAME]
      [--csv benchmarks/out/sequence_frames_NAME.csv] [--svg benchmarks/out/sequence_frames_NAME.svg]

Codes the frames of FOLDER (isoz_make_sequence's frame_*.vdb; all of them
unless --frames) once alone (`--key-interval 1`) and once as one sequence
(`--key-interval 100000`, the encoder choosing per frame), and writes per
frame the bytes of each (motion included), the coding the inter run chose
and the frame's motion (median voxels, from FOLDER/motion.tsv), then plots
kB per frame with plot_sequence.py.
"""
import argparse
import csv
import glob
import json
import os
import subprocess
import tempfile

here = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--error", default="0.025")
    ap.add_argument("--frames", type=int, default=0, help="the first N frames (default: all)")
    ap.add_argument("--name")
    ap.add_argument("--csv")
    ap.add_argument("--svg")
    ap.add_argument("--build", default=os.path.join(os.path.dirname(here), "build"))
    a = ap.parse_args()
    name = a.name or os.path.basename(os.path.normpath(a.folder))
    out = os.path.join(here, "out")
    os.makedirs(out, exist_ok=True)
    csv_path = a.csv or os.path.join(out, "sequence_frames_%s.csv" % name)
    svg_path = a.svg or os.path.join(out, "sequence_frames_%s.svg" % name)
    isoz = os.path.join(a.build, "apps", "isoz", "isoz")
    files = sorted(glob.glob(os.path.join(a.folder, "frame_*.vdb")))
    if a.frames:
        files = files[: a.frames]
    motion = {}
    if os.path.exists(os.path.join(a.folder, "motion.tsv")):
        with open(os.path.join(a.folder, "motion.tsv")) as f:
            motion = {int(r["frame"]): r["median_vox"] for r in csv.DictReader(f, delimiter="\t")}
    runs = {}
    fd, stream = tempfile.mkstemp(prefix="sequence_frames_", suffix=".isozs")
    os.close(fd)
    for mode, interval in (("intra", "1"), ("inter", "100000")):
        j = json.loads(subprocess.run([isoz, "encode", "--sequence", *files, "--error", a.error, "--key-interval",
                                       interval, "-o", stream, "--json", "-q"], check=True, capture_output=True,
                                      text=True).stdout)
        runs[mode] = j["frames"]
    os.remove(stream)
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sequence", "frame", "motion_median_vox", "intra_B", "inter_B", "inter_coding"])
        for k, (i, n) in enumerate(zip(runs["intra"], runs["inter"])):
            w.writerow([name + " (--error %s)" % a.error, k, motion.get(k, ""), i["bytes"], n["bytes"], n["coding"]])
    subprocess.run(["/usr/bin/python3", os.path.join(here, "plot_sequence.py"), csv_path, svg_path], check=True)
    total = {m: sum(f["bytes"] for f in runs[m][1:]) for m in runs}
    codings = {}
    for f in runs["inter"][1:]:
        codings[f["coding"]] = codings.get(f["coding"], 0) + 1
    print("%s, %d frames at --error %s: frames 1-%d inter %d B / intra %d B = %.3f; codings %s; csv %s, plot %s" %
          (name, len(files), a.error, len(files) - 1, total["inter"], total["intra"],
           total["inter"] / max(total["intra"], 1), codings, csv_path, svg_path))


if __name__ == "__main__":
    main()
