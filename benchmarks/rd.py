#!/usr/bin/env python3
"""Rate-distortion of isoz against Draco on the same surface, and the BD-rate.

Run through benchmarks/rd.sh (see benchmarks/README.md). Per model:

* reference: the unquantised isoz (Dual Contouring) mesh, triangulated
  (isoz_bench_codec --write-exact), so that isoz and Draco are measured on the
  same connectivity;
* isoz: `isoz encode` over a sweep of its quality knob (--error, or the bins
  of the expert options with --sweep bins), decoded with --triangulate;
  the same sweep with --contexts paper gives the same surfaces at the paper
  scheme's rate, and the paper's own setting (8 / 16 bins) is one more point;
* Draco: draco_encoder -qp 8..16 -cl 10 of the reference mesh;
* grids: the input grid as OpenVDB .vdb (Blosc; half floats) and NanoVDB
  Fp4 / Fp8 / FpN (-z files), meshed with volumeToMesh;
* mesh inputs, in addition, against the original mesh: Draco -qp 8..16 of the
  original mesh, and isoz at resolutions 128..384 (default knob).

Distortion: `isoz distance` (symmetric Metro) RMS and Hausdorff, x1e-4 of the
reference's bounding-box diagonal. BD-rate (bdrate.py): isoz against Draco,
log rate as a cubic in -20 log10 RMS, over the common range.
Writes benchmarks/out/rd.csv, rd.txt and rd_<model>.svg for the plotted models.
"""
import argparse
import csv
import math
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_runner  # noqa: E402
from bdrate import bd_rate, quality  # noqa: E402
from bench_runner import log  # noqa: E402

# name, class, file (relative to the data folder), input options
MODELS = [
    ("bonsai", "CT", "volumes/bonsai_256x256x256_uint8.raw.gz", ["--iso", "60"]),
    ("engine", "CT", "volumes/engine_256x256x128_uint8.raw.gz", ["--iso", "50"]),
    ("stent", "CT", "volumes/stent_128x128x256_int16le.raw.gz", ["--iso", "1200"]),
    ("lidc2", "CT", "volumes/lidc2_chest_ct_256x256x133_uint8.raw.gz", ["--iso", "80"]),
    ("headsq", "CT", "volumes/headsq_quarter_64x64x93_int16le.raw.gz", ["--iso", "500"]),
    ("mri_t1", "MRI", "volumes/mri_t1_head_itk_128x128x62_int16le.raw.gz", ["--iso", "100"]),
    ("avg152t1", "MRI", "volumes/mri_avg152t1_91x109x91_uint8.raw.gz", ["--iso", "80"]),
    ("bunny_ls", "level set", "vdb/bunny_watertight_ls_256.vdb", []),
    ("armadillo_ls", "level set", "vdb/armadillo_ls_256.vdb", []),
    ("horse", "mesh", "meshes/horse.ply.gz", ["--resolution", "256"]),
    ("eight", "mesh", "meshes/eight.off", ["--resolution", "256"]),
]
QUICK = ["engine", "headsq", "mri_t1", "bunny_ls", "horse"]
PLOT = ["engine", "horse"]

# The knob sweeps. --error E: largest normal quantisation error in voxels.
ERRORS = [0.08, 0.06, 0.045, 0.035, 0.025, 0.018, 0.0125, 0.009, 0.006]
QUICK_ERRORS = [0.06, 0.035, 0.025, 0.0125, 0.006]
# --sweep bins: the expert bins at the default 6 / 20 ratio (the baseline before --error).
BINS = [(3, 8), (4, 12), (5, 16), (6, 20), (8, 28), (12, 40), (16, 56), (24, 80)]
QUICK_BINS = [(3, 8), (5, 16), (6, 20), (12, 40), (24, 80)]
DRACO_QP = list(range(8, 17))
RESOLUTIONS = [128, 192, 256, 320, 384]
CSV_HEAD = ["model", "class", "curve", "setting", "bytes", "bits_per_vertex", "rms_e4", "hausdorff_e4", "reference",
            "V", "note"]


class Runner(bench_runner.Runner):
    def __init__(self, args, work):
        super().__init__(args, work, distance_args=["--drop-degenerate"])
        self.codec = os.path.join(args.build, "benchmarks", "isoz_bench_codec")

    def distance(self, mesh, ref):
        d = self.distance_json(mesh, ref)
        return d["rms_e4"], d["max_e4"]


def knob_points(args):
    quick = args.quick
    if args.sweep == "bins":
        return [(f"bins {t}/{n}", ["--bins-tangent", str(t), "--bins-normal", str(n)])
                for t, n in (QUICK_BINS if quick else BINS)]
    return [(f"error {e:g}", ["--error", f"{e:g}"]) for e in (QUICK_ERRORS if quick else ERRORS)]


def bench_model(r, args, name, cls, src, opts):
    inp = os.path.join(args.data, src)
    is_mesh = src.startswith("meshes/")
    rows = []

    def add(curve, setting, nbytes, dist, reference, note=""):
        rows.append({"model": name, "class": cls, "curve": curve, "setting": setting, "bytes": nbytes,
                     "rms_e4": dist[0], "hausdorff_e4": dist[1], "reference": reference, "note": note})

    # The reference: the unquantised Dual Contouring mesh.
    ref = r.path(f"{name}.exact.ply")
    e = r.run([r.codec, inp, *opts, "--no-distortion", "--write-exact", ref], True)
    V = e["vertices"]

    # isoz over the knob; the paper's contexts give the same surfaces at their own rate.
    for setting, knob in knob_points(args):
        f, m = r.path(f"{name}.isoz"), r.path(f"{name}.ply")
        r.run([r.isoz, "encode", inp, *opts, *knob, "-q", "-o", f])
        r.run([r.isoz, "decode", f, "--triangulate", "-q", "-o", m])
        d = r.distance(m, ref)
        add("isoz", setting, os.path.getsize(f), d, "exact")
        r.run([r.isoz, "encode", inp, *opts, *knob, "--contexts", "paper", "-q", "-o", f])
        add("isoz, paper contexts", setting, os.path.getsize(f), d, "exact")
    # The paper's scheme as published: its contexts and 8 / 16 bins.
    f, m = r.path(f"{name}.isoz"), r.path(f"{name}.ply")
    r.run([r.isoz, "encode", inp, *opts, "--contexts", "paper", "--bins-tangent", "8", "--bins-normal", "16", "-q",
           "-o", f])
    r.run([r.isoz, "decode", f, "--triangulate", "-q", "-o", m])
    add("paper scheme", "paper contexts, bins 8/16", os.path.getsize(f), r.distance(m, ref), "exact")

    def draco(src_mesh, curve, reference_mesh, reference):
        for qp in DRACO_QP:
            f, m, mc = r.path(f"{name}.drc"), r.path(f"{name}.drc.ply"), r.path(f"{name}.drc.clean.ply")
            r.run(["draco_encoder", "-i", src_mesh, "-o", f, "-qp", qp, "-cl", "10"])
            r.run(["draco_decoder", "-i", f, "-o", m])
            c = r.run([r.helper, "clean", m, "-o", mc], True)
            note = f"{c['dropped_degenerate']} zero-area triangles dropped" if c["dropped_degenerate"] else ""
            add(curve, f"-qp {qp}", os.path.getsize(f), r.distance(mc, reference_mesh), reference, note)

    draco(ref, "Draco", ref, "exact")

    if args.grids == "all" or name in PLOT:
        # Grids, meshed by OpenVDB.
        g = r.run([r.helper, "reference", inp, *opts, "-o", r.path(f"{name}.grid.ply")], True)
        mesh_opts = ["--iso", repr(g["mesh_iso"]), "--inside", g["inside"]]
        vdb = r.path(f"{name}.vdb")
        for label, extra in (("OpenVDB .vdb", []), ("OpenVDB .vdb half", ["--half"])):
            f, m = r.path(f"{name}.{len(extra)}.vdb"), r.path(f"{name}.grid.ply")
            w = r.run([r.helper, "save-vdb", inp, *opts, *extra, "-o", f], True)
            r.run([r.helper, "mesh", f, *mesh_opts, "-o", m], True)
            add("grid", label, w["bytes"], r.distance(m, ref), "exact", w["compression"])
            if not extra:
                shutil.copy(f, vdb)
        # FpN tolerance: 0.05 voxel, in value units (the grid's median |gradient| at the surface x voxel size).
        tol = 0.05 * g["median_gradient"] * g.get("voxel_size", 1.0)
        for label, flags in (("NanoVDB Fp4 zip", ["--fp4"]), ("NanoVDB Fp8 zip", ["--fp8"]),
                             (f"NanoVDB FpN -a {tol:.3g} zip", ["--fpN", "-a", f"{tol:.6g}"])):
            f, back, m = r.path(f"{name}.nvdb"), r.path(f"{name}.back.vdb"), r.path(f"{name}.grid.ply")
            r.run(["nanovdb_convert", "-f", "-z", *flags, vdb, f])
            r.run(["nanovdb_convert", "-f", f, back])
            r.run([r.helper, "mesh", back, *mesh_opts, "-o", m], True)
            add("grid", label, os.path.getsize(f), r.distance(m, ref), "exact")

    if is_mesh:
        # The user's alternative: Draco on the original mesh; isoz against the original too.
        orig = r.path(f"{name}.orig.ply")
        r.run([r.helper, "clean", inp, "-o", orig], True)
        draco(orig, "Draco, original mesh", inp, "original")
        for res in RESOLUTIONS:
            o = [x if x != "256" else str(res) for x in opts]
            f, m = r.path(f"{name}.isoz"), r.path(f"{name}.ply")
            r.run([r.isoz, "encode", inp, *o, "-q", "-o", f])
            r.run([r.isoz, "decode", f, "--triangulate", "-q", "-o", m])
            add("isoz, original mesh", f"resolution {res}", os.path.getsize(f), r.distance(m, inp), "original")
    for row in rows:
        row["V"] = V
        row["bits_per_vertex"] = 8.0 * row["bytes"] / V
    return rows, V


def curve(rows, name):
    return [(row["bytes"], quality(row["rms_e4"] * 1e-4)) for row in rows if row["curve"] == name and row["rms_e4"] > 0]


def bd_rates(rows):
    """(label, BD-rate %, range) of the comparisons made for a model's rows."""
    out = []
    for test, anchor in (("isoz", "Draco"), ("isoz, paper contexts", "Draco"), ("isoz", "isoz, paper contexts"),
                         ("isoz, original mesh", "Draco, original mesh")):
        if not any(r["curve"] == anchor for r in rows):
            continue
        v, rng = bd_rate(curve(rows, anchor), curve(rows, test))
        out.append((f"{test} vs {anchor}", v, rng))
    return out


def monotone(rows):
    """True when the isoz knob points fall in rate and rise in RMS together, in sweep order."""
    pts = [(r["bytes"], r["rms_e4"]) for r in rows if r["curve"] == "isoz"]
    return all(a[0] > b[0] and a[1] < b[1] for a, b in zip(pts[::-1], pts[::-1][1:])) if pts else True


def table(name, src, V, rows):
    head = ("curve", "setting", "bytes", "b/v", "RMS e-4", "Haus e-4", "ref")
    cells = [head] + [(r["curve"], r["setting"], f"{r['bytes']:,}", f"{r['bits_per_vertex']:.2f}",
                       f"{r['rms_e4']:.3f}", f"{r['hausdorff_e4']:.3f}", r["reference"]) for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(head))]
    lines = [f"== {name}: {src}   V = {V:,} (isoz final mesh; b/v = bytes x 8 / V)"]
    for k, c in enumerate(cells):
        lines.append("  ".join(x.ljust(w) if i < 2 else x.rjust(w) for i, (x, w) in enumerate(zip(c, widths))))
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    for label, v, rng in bd_rates(rows):
        lines.append(f"   BD-rate {label}: " + (f"{v:+.1f}% over {rng[0]:.1f}..{rng[1]:.1f} dB" if v is not None
                                                else f"n/a ({rng})"))
    lines.append(f"   isoz knob monotone in rate and RMS: {'yes' if monotone(rows) else 'NO'}")
    return "\n".join(lines)


def svg_plot(name, rows, path):
    """Quality (dB, -20 log10 RMS) against b/v, log rate axis; one polyline per curve, grids as marks."""
    W, H, L, R, T, B = 760, 500, 70, 230, 40, 50
    pts = [(r["bits_per_vertex"], quality(r["rms_e4"] * 1e-4), r) for r in rows if r["rms_e4"] > 0]
    xs = [math.log10(p[0]) for p in pts]
    ys = [p[1] for p in pts]
    x0, x1 = math.floor(min(xs) * 2) / 2, math.ceil(max(xs) * 2) / 2
    y0, y1 = math.floor(min(ys) / 5) * 5, math.ceil(max(ys) / 5) * 5
    sx = lambda v: L + (math.log10(v) - x0) / (x1 - x0) * (W - L - R)  # noqa: E731
    sy = lambda v: H - B - (v - y0) / (y1 - y0) * (H - T - B)  # noqa: E731
    colours = {"isoz": "#d62728", "isoz, paper contexts": "#ff9896", "Draco": "#1f77b4",
               "Draco, original mesh": "#17becf", "isoz, original mesh": "#9467bd"}
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{L}" y="22" font-size="15">{name}: quality against rate (benchmarks/rd.sh)</text>']
    for k in range(int(round(x0 * 2)), int(round(x1 * 2)) + 1):
        v = 10 ** (k / 2)
        x = sx(v)
        o.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
        o.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">{v:.3g}</text>')
    for y in range(int(y0), int(y1) + 1, 5):
        o.append(f'<line x1="{L}" y1="{sy(y):.1f}" x2="{W - R}" y2="{sy(y):.1f}" stroke="#ddd"/>')
        o.append(f'<text x="{L - 6}" y="{sy(y) + 4:.1f}" text-anchor="end">{y}</text>')
    o.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">bits per vertex (log)</text>')
    o.append(f'<text transform="translate(18,{(T + H - B) / 2}) rotate(-90)" text-anchor="middle">'
             f'-20 log10 RMS (dB; RMS of the diagonal)</text>')
    legend = []
    for c, col in colours.items():
        cp = sorted((p[0], p[1]) for p in pts if p[2]["curve"] == c)
        if not cp:
            continue
        o.append('<polyline fill="none" stroke="{}" stroke-width="2" points="{}"/>'.format(
            col, " ".join(f"{sx(a):.1f},{sy(b):.1f}" for a, b in cp)))
        o += [f'<circle cx="{sx(a):.1f}" cy="{sy(b):.1f}" r="3" fill="{col}"/>' for a, b in cp]
        legend.append((c, col, "line"))
    marks = ["#2ca02c", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#000000"]
    singles = [p for p in pts if p[2]["curve"] in ("grid", "paper scheme")]
    for k, (a, b, row) in enumerate(singles):
        col = marks[k % len(marks)]
        o.append(f'<rect x="{sx(a) - 4:.1f}" y="{sy(b) - 4:.1f}" width="8" height="8" fill="{col}"/>')
        legend.append((row["setting"] if row["curve"] == "grid" else "paper scheme (8/16 bins)", col, "mark"))
    for k, (label, col, kind) in enumerate(legend):
        y = T + 10 + 18 * k
        if kind == "line":
            o.append(f'<line x1="{W - R + 12}" y1="{y}" x2="{W - R + 32}" y2="{y}" stroke="{col}" stroke-width="2"/>')
        else:
            o.append(f'<rect x="{W - R + 18}" y="{y - 4}" width="8" height="8" fill="{col}"/>')
        o.append(f'<text x="{W - R + 38}" y="{y + 4}">{label}</text>')
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


def summary(all_rows):
    lines = ["BD-rate of isoz against Draco -qp 8..16 -cl 10 (same reference; negative = isoz smaller)",
             "model         class      isoz vs Draco   paper contexts vs Draco   isoz vs paper ctx   "
             "on the original mesh"]
    per_class = {}
    for name in dict.fromkeys(r["model"] for r in all_rows):
        rows = [r for r in all_rows if r["model"] == name]
        b = {label: v for label, v, _ in bd_rates(rows)}
        f = lambda k: "n/a" if b.get(k) is None else f"{b[k]:+.1f}%"  # noqa: E731
        lines.append(f"{name:<13} {rows[0]['class']:<10} {f('isoz vs Draco'):>13}   "
                     f"{f('isoz, paper contexts vs Draco'):>23}   {f('isoz vs isoz, paper contexts'):>17}   "
                     f"{f('isoz, original mesh vs Draco, original mesh'):>20}")
        if b.get("isoz vs Draco") is not None:
            per_class.setdefault(rows[0]["class"], []).append(b["isoz vs Draco"])
    for cls, v in per_class.items():
        lines.append(f"mean {cls:<9}          {sum(v) / len(v):+.1f}%  ({len(v)} models)")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--models", help="comma-separated subset of: " + ",".join(m[0] for m in MODELS))
    ap.add_argument("--quick", action="store_true", help="models " + ",".join(QUICK) + " and fewer knob points")
    ap.add_argument("--sweep", choices=["error", "bins"], default="error",
                    help="isoz knob: --error (default) or the expert bins at the default ratio")
    ap.add_argument("--samples", help="isoz distance --samples (default: its own)")
    ap.add_argument("--keep", help="keep the intermediate files in this folder")
    ap.add_argument("--grids", choices=["plot", "all"], default="plot",
                    help="OpenVDB / NanoVDB points for the plotted models only (default) or every model")
    ap.add_argument("--tag", default="rd", help="output file prefix (default rd)")
    args = ap.parse_args()
    for tool in ("draco_encoder", "draco_decoder", "nanovdb_convert"):
        if not shutil.which(tool):
            sys.exit(f"rd.sh: {tool} not found (ISOZ_WITH_PEERS=1 .ci/install-deps.sh installs the peers)")
    models = MODELS
    want = args.models.split(",") if args.models else (QUICK if args.quick else None)
    if want:
        models = [m for m in MODELS if m[0] in want]
        if len(models) != len(want):
            sys.exit(f"rd.sh: unknown model in {','.join(want)}")
    os.makedirs(args.out, exist_ok=True)
    work = args.keep or tempfile.mkdtemp(prefix="isoz-rd-")
    os.makedirs(work, exist_ok=True)
    r = Runner(args, work)
    for exe in (r.isoz, r.helper, r.codec):
        if not os.access(exe, os.X_OK):
            sys.exit(f"rd.sh: build isoz_cli, isoz_bench_codec and isoz_bench_vdb_mesh in {args.build} first")
    t0 = time.perf_counter()
    all_rows, texts = [], []
    try:
        for name, cls, src, opts in models:
            log(f"[{time.perf_counter() - t0:6.0f} s] {name} ...")
            rows, V = bench_model(r, args, name, cls, src, opts)
            text = table(name, src, V, rows)
            print(text + "\n", flush=True)
            texts.append(text)
            all_rows += rows
            if name in PLOT:
                svg_plot(name, rows, os.path.join(args.out, f"{args.tag}_{name}.svg"))
            for f in os.listdir(work):
                if f.startswith(name + ".") and not args.keep:
                    os.remove(os.path.join(work, f))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    s = summary(all_rows)
    total = time.perf_counter() - t0
    print(s + f"\n\ntotal {total:.0f} s")
    with open(os.path.join(args.out, f"{args.tag}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_HEAD, extrasaction="ignore")
        w.writeheader()
        for row in all_rows:
            w.writerow({k: ("" if row.get(k) is None else row[k]) for k in CSV_HEAD})
    with open(os.path.join(args.out, f"{args.tag}.txt"), "w") as f:
        f.write("\n\n".join(texts) + "\n\n" + s + f"\n\ntotal {total:.0f} s\n")
    log(f"wrote {args.out}/{args.tag}.csv, {args.tag}.txt")


if __name__ == "__main__":
    main()
