#!/usr/bin/env python3
"""Inter against intra coding of a sequence at equal distortion (run through sequence_bdrate.sh).

For the first N frames of a frame folder (isoz_make_sequence's DIR/frame_*.vdb):

* reference of each frame: OpenVDB's volumeToMesh of the frame's grid at its
  iso (isoz_bench_vdb_mesh reference), the frame's ground truth; with
  --reference-supersample K, of the grid's trilinear level resampled at 1/K
  of the voxel size (`reference --supersample K`), whose own chord error is
  about 1/K² of the first's (docs/notes/2026-12-25-sequence-reference.md);
* intra: `isoz encode --sequence --key-interval 1` (every frame coded alone),
  inter: `--key-interval 100000` (frame 0 a key frame, every later frame coded
  against the one before it, as the encoder chooses today), each at every
  `--error` point;
* rate: the bytes of frames 1..N-1 (frame 0 is the same key frame in both),
  motion bytes included (they are part of each frame's bytes);
* distortion: `isoz distance` (symmetric Metro) of each decoded frame 1..N-1 to
  its reference, mean / RMS / Hausdorff in 1e-4 of the reference's bounding-box
  diagonal, averaged over the frames (against a K reference with the samples
  of a 1x one: 10 x its triangles / K² a direction);
* BD-rate (bdrate.py) of inter against intra, with quality -20 log10 of the mean
  distance (the headline), of the RMS and of the Hausdorff distance;
* time: each encode's whole process (CPU time, user + system, over its threads),
  inter / intra; the decode of the
  whole sequence on one core (`isoz decode --all --threads 1`, every frame to a
  binary PLY), the whole process's CPU time (user + system), inter / intra.
  CPU time, not the per-frame wall times the decoder prints: on a loaded
  machine those count the time the process waited for a core.

Appends one row per (sequence, mode, error) to benchmarks/out/sequence_bdrate.csv
and one summary row per sequence to benchmarks/out/sequence_bdrate_summary.csv
(rows of the same sequence name are replaced).
"""
import argparse
import csv
import glob
import json
import math
import os
import resource
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bdrate import bd_rate, quality  # noqa: E402

ERRORS = [0.1, 0.05, 0.025, 0.0125]  # the README's rows
ROWS = ["sequence", "mode", "error", "frames", "bytes", "bytes_per_frame", "motion_bytes", "inter_frames_kept",
        "mean_e4", "rms_e4", "hausdorff_e4", "encode_s", "decode_ms"]
CODING = ["frames", "bytes", "bytes_per_frame", "motion_bytes", "inter_frames_kept", "encode_s", "decode_ms"]
SUMMARY = ["sequence", "frames", "motion_median_vox", "motion_p90_vox", "bd_rate_mean_pct", "bd_rate_rms_pct",
           "bd_rate_hausdorff_pct", "bytes_ratio_at_default_error", "decode_ratio", "encode_ratio"]


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise SystemExit("sequence_bdrate: failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr[-2000:]))
    return r.stdout


def motion_of(folder, start, frames):
    """Median over the coded frames after the first of the per-frame median and 90th percentile motion (motion.tsv)."""
    path = os.path.join(folder, "motion.tsv")
    if not os.path.exists(path):
        return float("nan"), float("nan")
    med, p90 = [], []
    with open(path) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            if start + 1 <= int(row["frame"]) < start + frames:
                med.append(float(row["median_vox"]))
                p90.append(float(row["p90_vox"]))

    def median(v):
        v = sorted(v)
        return v[len(v) // 2] if v else float("nan")

    return median(med), median(p90)


def run_cpu(cmd):
    """(stdout, CPU time in s: user + system) of one whole child process running cmd."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = run(cmd)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return out, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def markdown(path):
    """The summary CSV as README's table."""
    print("| sequence | frames | motion a frame, median / 90th pct (voxels) | BD-rate inter vs intra: mean / RMS / "
          "Hausdorff | bytes inter / intra at --error 0.025 | decode inter / intra (one core) | encode inter / intra |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for r in csv.DictReader(open(path)):
        f = lambda k: "n/a" if r[k] in ("", "None") else "%+.1f%%" % float(r[k])  # noqa: E731
        print("| %s | %s | %.2f / %.2f | **%s** / %s / %s | %.3f | %.2fx | %.2fx |" %
              (r["sequence"], r["frames"], float(r["motion_median_vox"]), float(r["motion_p90_vox"]),
               f("bd_rate_mean_pct"), f("bd_rate_rms_pct"), f("bd_rate_hausdorff_pct"),
               float(r["bytes_ratio_at_default_error"]), float(r["decode_ratio"]), float(r["encode_ratio"])))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", nargs="?", help="frame folder (frame_*.vdb, motion.tsv)")
    ap.add_argument("--name", help="sequence name in the tables (default: the folder's name, with _kK for a K reference)")
    ap.add_argument("--frames", type=int, default=16, help="code N frames (default 16)")
    ap.add_argument("--start", type=int, default=0, help="from frame S of the folder (default 0; it becomes the key frame)")
    ap.add_argument("--errors", default=",".join(str(e) for e in ERRORS), help="--error points, comma separated")
    ap.add_argument("--build", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build"))
    ap.add_argument("--work", help="scratch folder (default FOLDER.bdrate)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "out"))
    ap.add_argument("--table", action="store_true", help="only print the summary CSV as a markdown table")
    ap.add_argument("--inter-args", default="", help="more `isoz encode` arguments for the inter runs, space "
                    "separated (e.g. --no-reference-tangents, the first design's inter frames)")
    ap.add_argument("--reuse-intra", action="store_true", help="take the intra rows of an earlier run in the same "
                    "scratch folder (intra coding does not depend on the inter arguments)")
    ap.add_argument("--reference-supersample", type=int, default=1, metavar="K", help="measure against volumeToMesh "
                    "of each frame's trilinear level sampled K times finer (default 1: of the grid itself)")
    ap.add_argument("--reuse-decoded", action="store_true", help="take every stream's bytes, times and decoded frames "
                    "from an earlier run in the same scratch folder and only measure the distances again (e.g. with "
                    "another --reference-supersample); inter rows too, so only with the same inter arguments")
    a = ap.parse_args()
    if a.table:
        markdown(os.path.join(a.out, "sequence_bdrate_summary.csv"))
        return
    isoz = os.path.join(a.build, "apps", "isoz", "isoz")
    helper = os.path.join(a.build, "benchmarks", "isoz_bench_vdb_mesh")
    base = os.path.basename(os.path.normpath(a.folder)) + ("_from%d" % a.start if a.start else "")
    # A K reference's row is named apart, so that it sits beside the 1x row in the tables.
    name = a.name or base + ("" if a.reference_supersample == 1 else "_k%d" % a.reference_supersample)
    work = a.work or os.path.join(os.path.dirname(os.path.normpath(a.folder)), base + ".bdrate")
    os.makedirs(work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    files = sorted(glob.glob(os.path.join(a.folder, "frame_*.vdb")))[a.start : a.start + a.frames]
    if len(files) < 2:
        raise SystemExit("sequence_bdrate: %s holds fewer than 2 frames" % a.folder)
    n = len(files)
    errors = [float(e) for e in a.errors.split(",")]

    # Ground truth, once per frame. A K reference's files and rows carry _kK.
    sup = a.reference_supersample
    tag = "" if sup == 1 else "_k%d" % sup
    refs, samples, diagonals = [], [], []
    for k, f in enumerate(files):
        ref = os.path.join(work, "ref%s_%04d.ply" % (tag, k))
        facts = os.path.join(work, "ref%s_%04d.json" % (tag, k))
        if not os.path.exists(ref) or (sup > 1 and not os.path.exists(facts)):
            out = run([helper, "reference", f, "-o", ref, *(["--supersample", str(sup)] if sup > 1 else [])])
            with open(facts, "w") as fo:
                fo.write(out)
        refs.append(ref)
        mesh = json.load(open(facts))["mesh"] if os.path.exists(facts) else None
        triangles = 2 * mesh["quads"] + mesh["triangles"] - mesh["dropped_degenerate"] if mesh else None
        # a K reference has K² times the triangles: sample it as densely as a 1x one
        samples.append(["--samples", str(10 * triangles // (sup * sup))] if sup > 1 else [])
        if mesh and "bbox_diagonal" in mesh:
            diagonals.append(mesh["bbox_diagonal"])
    log("%s: %d references (volumeToMesh%s)%s" % (name, n, "" if sup == 1 else " of the grid sampled %d times finer" % sup,
                                                  ", mean diagonal %.6f" % (sum(diagonals) / len(diagonals))
                                                  if diagonals else ""))

    rows = []
    extra = a.inter_args.split()
    for e in errors:
        for mode, interval in (("intra", "1"), ("inter", "100000")):
            stream = os.path.join(work, "%s_%g.isozs" % (mode, e))
            cached = os.path.join(work, "row_intra%s_%g.json" % (tag, e))
            dec_dir = os.path.join(work, "%s_%g" % (mode, e)) + "/"
            # bytes and times of the coding (a 1x row holds them too: main's folders have those)
            coding = [c for c in (os.path.join(work, "coding_%s_%g.json" % (mode, e)),
                                  os.path.join(work, "row_%s_%g.json" % (mode, e))) if os.path.exists(c)]
            decoded = all(os.path.exists(os.path.join(dec_dir, "frame_%04d.ply" % k)) for k in range(n))
            if mode == "intra" and a.reuse_intra and os.path.exists(cached):
                with open(cached) as f:
                    row = json.load(f)
                row["sequence"] = name
                rows.append(row)
                log("  intra --error %-7g %9d B (an earlier run's)" % (e, row["bytes"]))
                continue
            if a.reuse_decoded and coding and decoded:
                with open(coding[0]) as f:
                    c = json.load(f)
                code = {key: c[key] for key in CODING}
            else:
                out, enc = run_cpu([isoz, "encode", "--sequence", *files, "--error", str(e), "--key-interval",
                                    interval, *(extra if mode == "inter" else []), "-o", stream, "--json", "-q"])
                fr = json.loads(out)["frames"][1:]
                dec_ms = 1e3 * run_cpu([isoz, "decode", stream, "--all", "--threads", "1", "-o", dec_dir])[1]
                code = dict(frames=n, bytes=sum(f["bytes"] for f in fr), bytes_per_frame=sum(f["bytes"] for f in fr) /
                            len(fr), motion_bytes=sum(f.get("motion_bytes", 0) for f in fr),
                            inter_frames_kept=sum(1 for f in fr if not f["key"]), encode_s=enc, decode_ms=dec_ms)
                with open(os.path.join(work, "coding_%s_%g.json" % (mode, e)), "w") as f:
                    json.dump(code, f)
            dist = []
            for k in range(1, n):
                # A zero-area face (reference tangents can make one) has no area to sample.
                d = json.loads(run([isoz, "distance", os.path.join(dec_dir, "frame_%04d.ply" % k), refs[k], "--json",
                                    "--drop-degenerate", *samples[k]]))
                dist.append(d["symmetric"])
            m = lambda key: sum(x[key] for x in dist) / len(dist)  # noqa: E731
            row = dict(sequence=name, mode=mode, error=e, mean_e4=m("mean_e4"), rms_e4=m("rms_e4"),
                       hausdorff_e4=m("max_e4"), **code)
            rows.append(row)
            with open(os.path.join(work, "row_%s%s_%g.json" % (mode, tag, e)), "w") as f:
                json.dump(row, f)
            log("  %-5s --error %-7g %9d B (%5.1f kB a frame, motion %d B, %d inter) mean %.3f rms %.3f "
                "Hausdorff %.2f e-4; encode %.1f s, decode %.0f ms" %
                (mode, e, row["bytes"], row["bytes_per_frame"] / 1e3, row["motion_bytes"], row["inter_frames_kept"],
                 row["mean_e4"], row["rms_e4"], row["hausdorff_e4"], row["encode_s"], row["decode_ms"]))

    def curve(mode, key):
        return [(r["bytes"], quality(r[key] * 1e-4)) for r in rows if r["mode"] == mode]

    bd = {key: bd_rate(curve("intra", key), curve("inter", key))[0] for key in ("mean_e4", "rms_e4", "hausdorff_e4")}
    tot = lambda mode, key: sum(r[key] for r in rows if r["mode"] == mode)  # noqa: E731
    near = min(errors, key=lambda e: abs(math.log(e / 0.025)))
    at = {r["mode"]: r["bytes"] for r in rows if r["error"] == near}
    med, p90 = motion_of(a.folder, a.start, n)
    summary = dict(sequence=name, frames=n, motion_median_vox=med, motion_p90_vox=p90, bd_rate_mean_pct=bd["mean_e4"],
                   bd_rate_rms_pct=bd["rms_e4"], bd_rate_hausdorff_pct=bd["hausdorff_e4"],
                   bytes_ratio_at_default_error=at["inter"] / at["intra"],
                   decode_ratio=tot("inter", "decode_ms") / tot("intra", "decode_ms"),
                   encode_ratio=tot("inter", "encode_s") / tot("intra", "encode_s"))

    def fmt(v):
        return "n/a" if v is None else ("%+.1f%%" % v)

    print("%s (%d frames, motion median %.2f / 90th pct %.2f voxels a frame): BD-rate inter vs intra %s (mean "
          "distance), %s (RMS), %s (Hausdorff); bytes inter/intra at --error %g: %.3f; decode inter/intra %.2fx, "
          "encode %.2fx" % (name, n, med, p90, fmt(bd["mean_e4"]), fmt(bd["rms_e4"]), fmt(bd["hausdorff_e4"]), near,
                            summary["bytes_ratio_at_default_error"], summary["decode_ratio"], summary["encode_ratio"]))

    def write(path, head, new):
        old = []
        if os.path.exists(path):
            with open(path) as f:
                r = csv.DictReader(f)
                if r.fieldnames == head:
                    old = [x for x in r if x["sequence"] != name]
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=head)
            w.writeheader()
            w.writerows(old + new)

    write(os.path.join(a.out, "sequence_bdrate.csv"), ROWS, rows)
    write(os.path.join(a.out, "sequence_bdrate_summary.csv"), SUMMARY, [summary])


if __name__ == "__main__":
    main()
