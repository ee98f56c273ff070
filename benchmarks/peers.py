#!/usr/bin/env python3
"""isoz beside its peers (Draco, OpenVDB .vdb, NanoVDB, ZFP): size and distortion.

Run through benchmarks/peers.sh (see benchmarks/README.md). Python standard
library only. Every number printed is measured by this run: sizes are file
sizes, times are wall-clock times of the commands (minus the input loading the
tools report, see the legend), distortion is `isoz distance` against the
model's reference surface.
"""
import argparse
import csv
import os
import re
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_runner  # noqa: E402
from bench_runner import log  # noqa: E402

# name, file (relative to the data folder), input options (isoz encode and the helper)
MODELS = [
    ("bonsai", "volumes/bonsai_256x256x256_uint8.raw.gz", ["--iso", "60"]),
    ("engine", "volumes/engine_256x256x128_uint8.raw.gz", ["--iso", "50"]),
    ("horse", "meshes/horse.ply.gz", ["--resolution", "256"]),
    ("dragon", "meshes/dragon_10k.obj", ["--resolution", "256"]),
    ("eight", "meshes/eight.off", ["--resolution", "256"]),
    ("bunny_ls", "vdb/bunny_watertight_ls_256.vdb", []),
    ("armadillo_ls", "vdb/armadillo_ls_256.vdb", []),
]

NVDB_NOTE = "uncompressed .nvdb (in-memory size)"
NVDB_ZIP_NOTE = "same grid, -z (zip) file"
HEAD = ("method", "bytes", "b/v", "RMS e-4", "Haus e-4", "enc s", "dec s")
CSV_HEAD = ["model", "input", "reference", "V", "method", "bytes", "bits_per_vertex", "rms_e4", "hausdorff_e4",
            "encode_s", "decode_s", "mesh_vertices", "note"]


class Runner(bench_runner.Runner):
    def __init__(self, args, work):
        super().__init__(args, work)
        # The defaults of this build, for the isoz row's note (CLI11 help: "--bins-tangent INT:... =8").
        help_text = self.run([self.isoz, "encode", "--help"])
        bins = [re.search(rf"--bins-{k}\b[^\n]*=(\d+)", help_text) for k in ("tangent", "normal")]
        self.default_bins = ("default bins " + " / ".join(f"{m.group(1)} {k}" for m, k in zip(bins, ("tangent", "normal")))
                             if all(bins) else "default bins")

    def distance(self, mesh, ref):
        d = self.distance_json(mesh, ref)
        return d["rms_e4"], d["max_e4"], d["diagonal"]


def size(path):
    return os.path.getsize(path)


def bench_model(r, name, src, opts, data_dir):
    """Returns (header lines, rows); a row is a dict with the CSV fields."""
    inp = os.path.join(data_dir, src)
    is_mesh = src.startswith("meshes/")
    is_raw = src.startswith("volumes/")
    rows = []

    # The grid isoz encodes, meshed by OpenVDB; the reference for volumes and .vdb inputs.
    grid_mesh = r.path(f"{name}.grid.ply")
    _, g = r.timed([r.helper, "reference", inp, *opts, "-o", grid_mesh], True)
    ref = inp if is_mesh else grid_mesh
    iso, inside = g["iso"], g["inside"]
    mesh_opts = ["--iso", repr(g["mesh_iso"]), "--inside", inside]

    def add(method, nbytes, dist, enc, dec, note="", mesh_v=None):
        rows.append({"method": method, "bytes": nbytes, "rms_e4": dist[0] if dist else None,
                     "hausdorff_e4": dist[1] if dist else None, "encode_s": enc, "decode_s": dec,
                     "note": note, "mesh_vertices": mesh_v})

    # isoz, default options and fewer bins.
    V = None
    diag = None
    isoz_err = None
    for label, extra in (("isoz", []), ("isoz bins 6/12", ["--bins-tangent", "6", "--bins-normal", "12"])):
        tag = "isoz" if not extra else "isoz_b6"
        f, m = r.path(f"{name}.{tag}.isoz"), r.path(f"{name}.{tag}.ply")
        _, e = r.timed([r.isoz, "encode", inp, *opts, *extra, "-q", "--json", "-o", f], True)
        dec, _ = r.timed([r.isoz, "decode", f, "--triangulate", "-q", "-o", m])
        s = e["seconds"]
        d = r.distance(m, ref)
        if V is None:
            V, diag, isoz_err = e["vertices"], d[2], d
            isoz_mesh = m
        note = f"{e['placement']} placement, {e['contexts']} contexts" + ("" if extra else f", {r.default_bins}")
        add(label, size(f), d, s["build"] + s["place"] + s["encode"], dec, note, e["vertices"])

    # Draco on the decoded (triangulated) isoz mesh.
    for qp in (11, 14):
        f, m = r.path(f"{name}.qp{qp}.drc"), r.path(f"{name}.qp{qp}.ply")
        enc, _ = r.timed(["draco_encoder", "-i", isoz_mesh, "-o", f, "-qp", qp])
        dec, _ = r.timed(["draco_decoder", "-i", f, "-o", m])
        mc = r.path(f"{name}.qp{qp}.clean.ply")
        _, c = r.timed([r.helper, "clean", m, "-o", mc], True)
        add(f"Draco -qp {qp} (isoz mesh)", size(f), r.distance(mc, ref), enc, dec,
            f"{c['dropped_degenerate']:,} zero-area triangles dropped for the distance", c["vertices"])

    # OpenVDB .vdb files of the input grid.
    vdb_variants = [("OpenVDB .vdb", [], "vdb"), ("OpenVDB .vdb half", ["--half"], "vdb_half")]
    if is_raw:
        vdb_variants.append(("OpenVDB .vdb full volume", ["--full"], "vdb_full"))
    for label, extra, tag in vdb_variants:
        f, m = r.path(f"{name}.{tag}.vdb"), r.path(f"{name}.{tag}.ply")
        _, w = r.timed([r.helper, "save-vdb", inp, *opts, *extra, "-o", f], True)
        _, rd = r.timed([r.helper, "mesh", f, *mesh_opts, "-o", m], True)
        note = w["compression"] + (", sparse grid isoz loads" if is_raw and not extra else "")
        if tag == "vdb_full":
            note += f", {w['active_voxels']:,} active voxels"
        add(label, w["bytes"], r.distance(m, ref), w["write_seconds"], rd["read_seconds"], note,
            rd["mesh"]["vertices"])
    vdb = r.path(f"{name}.vdb.vdb")

    # Value tolerances: the isoz error (world units) times the grid's median |gradient| at the surface.
    world_rms = isoz_err[0] * 1e-4 * diag
    world_max = isoz_err[1] * 1e-4 * diag
    tol_rms = world_rms * g["median_gradient"]
    tol_max = world_max * g["median_gradient"]

    # NanoVDB quantised grids, from the .vdb, and back to .vdb for meshing.
    for label, flags, tag in (("NanoVDB Fp4", ["--fp4"], "fp4"), ("NanoVDB Fp8", ["--fp8"], "fp8"),
                              (f"NanoVDB FpN -a {tol_rms:.3g}", ["--fpN", "-a", f"{tol_rms:.6g}"], "fpN")):
        f, back, m = r.path(f"{name}.{tag}.nvdb"), r.path(f"{name}.{tag}.back.vdb"), r.path(f"{name}.{tag}.ply")
        enc, _ = r.timed(["nanovdb_convert", "-f", *flags, vdb, f])
        fz = r.path(f"{name}.{tag}.zip.nvdb")
        encz, _ = r.timed(["nanovdb_convert", "-f", "-z", *flags, vdb, fz])
        dec, _ = r.timed(["nanovdb_convert", "-f", f, back])
        _, rd = r.timed([r.helper, "mesh", back, *mesh_opts, "-o", m], True)
        d = r.distance(m, ref)
        add(label, size(f), d, enc, dec, NVDB_NOTE, rd["mesh"]["vertices"])
        decz, _ = r.timed(["nanovdb_convert", "-f", fz, back])
        add(label.replace("NanoVDB", "NanoVDB zip"), size(fz), d, encz, decz, NVDB_ZIP_NOTE)

    # ZFP fixed accuracy on the dense volume.
    raw = r.path(f"{name}.dense.f32")
    _, dn = r.timed([r.helper, "dense", inp, *opts, "-o", raw], True)
    dims = [str(x) for x in dn["dims"]]
    for tol in (tol_rms, tol_max):
        f, out, m = r.path(f"{name}.zfp"), r.path(f"{name}.zfp.f32"), r.path(f"{name}.zfp.ply")
        zopt = ["-f", "-3", *dims, "-a", f"{tol:.6g}"]
        enc, _ = r.timed(["zfp", *zopt, "-i", raw, "-z", f])
        dec, _ = r.timed(["zfp", *zopt, "-z", f, "-o", out])
        _, u = r.timed([r.helper, "undense", inp, *opts, "--data", out, "--mesh-iso", repr(g["mesh_iso"]), "-o", m],
                     True)
        add(f"ZFP -a {tol:.3g}", size(f), r.distance(m, ref), enc, dec,
            f"dense {'x'.join(dims)} float32", u["mesh"]["vertices"])
        os.remove(out)
    os.remove(raw)

    if is_mesh:
        ref_text = f"reference: the original mesh {src}"
    else:
        ref_text = (f"reference: OpenVDB volumeToMesh of the input grid at iso {iso:g} "
                    f"({g['mesh']['vertices']:,} vertices; meshed at {g['mesh_iso']:.7g} so that samples equal "
                    f"to the iso value are inside, as for isoz)")
    head = [f"== {name}: {src} {' '.join(opts)}   V = {V:,} (isoz final mesh)",
            f"   {ref_text}; distances x1e-4 of its bbox diagonal {diag:.6g}",
            f"   input file {size(inp):,} bytes; grid: {g['description']}"
            + ("" if "active voxels" in g["description"] else f", {g['active_voxels']:,} active voxels")
            + f"; volumeToMesh {g['mesh_seconds']:.2f} s",
            f"   tolerances: isoz RMS {world_rms:.3g} / Hausdorff {world_max:.3g} world units x median "
            f"|grad| {g['median_gradient']:.3g} -> {tol_rms:.3g} / {tol_max:.3g} value units"]
    if is_mesh:
        _, gd = None, r.distance(grid_mesh, ref)
        head.append(f"   the scan-converted grid itself (volumeToMesh): RMS {gd[0]:.3f}, Hausdorff {gd[1]:.3f}")
    for row in rows:
        row.update({"model": name, "input": src, "reference": "original mesh" if is_mesh else "volumeToMesh(grid)",
                    "V": V, "bits_per_vertex": 8.0 * row["bytes"] / V})
    return head, rows


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def table(head, rows):
    cells = [HEAD] + [(r["method"], f"{r['bytes']:,}", f"{r['bits_per_vertex']:.2f}", fmt(r["rms_e4"], ".3f"),
                       fmt(r["hausdorff_e4"], ".3f"), f"{r['encode_s']:.2f}", f"{r['decode_s']:.2f}")
                      for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(HEAD))]
    lines = list(head)
    for k, c in enumerate(cells):
        lines.append("  ".join(x.ljust(w) if i == 0 else x.rjust(w) for i, (x, w) in enumerate(zip(c, widths))))
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    notes = [(r["method"], r["note"]) for r in rows if r["note"] and r["note"] not in (NVDB_NOTE, NVDB_ZIP_NOTE)]
    if notes:
        w = max(len(m) for m, _ in notes)
        lines += [f"   {m.ljust(w)}  {n}" for m, n in notes]
    return "\n".join(lines)


LEGEND = """\
Legend
  bytes     size of the compressed file (.isoz, .drc, .vdb, .nvdb, ZFP stream without header)
  b/v       bytes x 8 / V, V = vertices of isoz's final (default-options) mesh of the model, for every row
  RMS e-4, Haus e-4
            symmetric Metro distance (isoz distance) of the row's surface to the reference, in 1e-4 of
            the reference's bounding-box diagonal. Reference: the original mesh for mesh inputs; for raw
            volumes and .vdb inputs OpenVDB's volumeToMesh of the grid isoz encodes (the unquantised
            isoz mesh is not available from the CLI). Grid rows are meshed with volumeToMesh as well.
  enc s, dec s
            wall-clock seconds. isoz: octree build + vertex placement + coding (its reported times, without
            loading the input); decode = 'isoz decode' to a PLY mesh. Draco: draco_encoder / draco_decoder
            on the triangulated isoz mesh. .vdb: writing / reading the grid (in-process). NanoVDB:
            nanovdb_convert .vdb -> .nvdb / .nvdb -> .vdb. ZFP: zfp CLI compress / decompress of the
            float32 array. Grid rows exclude volumeToMesh (its time is in each model's header).
  isoz      'isoz encode' with no options (this build's defaults, named in the note under the table);
            'bins 6/12': --bins-tangent 6 --bins-normal 12
  Draco     draco_encoder -qp 11|14 (default -cl 7) of isoz's decoded mesh: isoz's error plus Draco's
  OpenVDB   the input grid saved with OpenVDB's default compression; 'half' saves floats as half;
            'full volume' (raw only) stores every sample of the file instead of the sparse grid isoz loads
  NanoVDB   nanovdb_convert --fp4 / --fp8 / --fpN -a TOL (TOL as for ZFP's first row), converted back
            to .vdb by nanovdb_convert; bytes of the plain .nvdb (its in-memory size) and, on the 'zip' row,
            of the -z file (same grid, so the same distortion). FpN picks 1, 2, 4, 8 or 16 bits per leaf:
            where every leaf at the surface picks 8 its surface is Fp8's and only flat leaves get smaller
  ZFP       zfp -f -3 NX NY NZ -a TOL on the dense float32 volume (raw: the file's samples; level sets:
            the active bounding box + 1 voxel), TOL = isoz's RMS or Hausdorff distance (world units) x the
            grid's median |gradient| at the surface, i.e. a value error that moves the surface by about
            isoz's error"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--models", help="comma-separated subset of: " + ",".join(m[0] for m in MODELS))
    ap.add_argument("--samples", help="isoz distance --samples (default: its own)")
    ap.add_argument("--keep", help="keep the intermediate files in this folder")
    args = ap.parse_args()
    for tool in ("draco_encoder", "draco_decoder", "nanovdb_convert", "zfp"):
        if not shutil.which(tool):
            sys.exit(f"peers.sh: {tool} not found (ISOZ_WITH_PEERS=1 .ci/install-deps.sh installs the peers)")
    models = MODELS
    if args.models:
        want = args.models.split(",")
        models = [m for m in MODELS if m[0] in want]
        if len(models) != len(want):
            sys.exit(f"peers.sh: unknown model in {args.models}")
    os.makedirs(args.out, exist_ok=True)
    work = args.keep or tempfile.mkdtemp(prefix="isoz-peers-")
    os.makedirs(work, exist_ok=True)
    r = Runner(args, work)
    if not os.access(r.isoz, os.X_OK) or not os.access(r.helper, os.X_OK):
        sys.exit(f"peers.sh: build isoz_cli and isoz_bench_vdb_mesh in {args.build} first")
    csv_path = os.path.join(args.out, "peers.csv")
    txt_path = os.path.join(args.out, "peers.txt")
    t0 = time.perf_counter()
    all_rows, texts = [], []
    try:
        for name, src, opts in models:
            log(f"[{time.perf_counter() - t0:6.0f} s] {name} ...")
            head, rows = bench_model(r, name, src, opts, args.data)
            text = table(head, rows)
            print(text + "\n", flush=True)
            texts.append(text)
            all_rows += rows
            for f in os.listdir(work):
                if f.startswith(name + ".") and not args.keep:
                    os.remove(os.path.join(work, f))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(LEGEND)
    total = time.perf_counter() - t0
    print(f"\ntotal {total:.0f} s")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_HEAD, extrasaction="ignore")
        w.writeheader()
        for row in all_rows:
            w.writerow({k: ("" if row.get(k) is None else row[k]) for k in CSV_HEAD})
    with open(txt_path, "w") as f:
        f.write("\n\n".join(texts) + "\n\n" + LEGEND + f"\n\ntotal {total:.0f} s\n")
    log(f"wrote {csv_path} and {txt_path}")


if __name__ == "__main__":
    main()
