#!/usr/bin/env python3
"""Formats the benchmark tables from `isoz ... --json` outputs (stdlib only)."""
import json
import os
import sys


def load_models(path):
    models = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cols = line.rstrip("\n").split("\t")
            models.append({
                "name": cols[0], "file": cols[1], "options": cols[2],
                "paper_v": int(cols[3]), "paper_sign": int(cols[4]), "paper_leaf": int(cols[5]),
                "paper_con": float(cols[6]), "paper_geo_b": int(cols[7]), "paper_geo": float(cols[8]),
                "paper_total_b": int(cols[9]), "paper_total": float(cols[10]),
            })
    return models


def connectivity(models_path, out_dir):
    models = load_models(models_path)
    head = ("model", "options", "V", "paper V", "sign B", "leaf B", "con b/v", "paper-ctx b/v",
            "paper b/v", "build+enc ms", "peak MiB")
    rows = []
    ours_rates, paperctx_rates, paper_rates = [], [], []
    for m in models:
        paths = {s: os.path.join(out_dir, f"{m['name']}.{s}.json") for s in ("isoz", "paper")}
        if not all(os.path.exists(p) for p in paths.values()):
            continue
        ours = json.load(open(paths["isoz"]))
        paperctx = json.load(open(paths["paper"]))
        con = ours["bits_per_vertex"]["connectivity"]
        pcon = paperctx["bits_per_vertex"]["connectivity"]
        ours_rates.append(con)
        paperctx_rates.append(pcon)
        paper_rates.append(m["paper_con"])
        sec = ours["seconds"]
        rows.append((m["name"], m["options"], f"{ours['vertices']:,}", f"{m['paper_v']:,}",
                     f"{ours['bytes_sign']:,}", f"{ours['bytes_leaf']:,}", f"{con:.3f}", f"{pcon:.3f}",
                     f"{m['paper_con']:.2f}", f"{(sec['build'] + sec['place'] + sec['encode']) * 1e3:.0f}",
                     f"{ours['peak_memory_bytes'] / 2**20:.0f}"))
    if rows:
        avg = lambda xs: sum(xs) / len(xs)
        rows.append(("average", "", "", "", "", "", f"{avg(ours_rates):.3f}", f"{avg(paperctx_rates):.3f}",
                     f"{avg(paper_rates):.2f}", "", ""))
    print_table(head, rows)
    print("\ncon b/v = (sign + leaf bytes) x 8 / V with the default 'isoz' contexts; paper-ctx = the same "
          "stream coded with --contexts paper; paper b/v = Lee et al. 2003, Table 2. V = vertices of the "
          "final mesh (one per surface sheet of each inhomogeneous unit cell, plus the few face vertices that "
          "split doubled edges). Times: octree build + vertex placement + coding (loading excluded); peak memory "
          "is the whole encode process.")


def codec(models_path, out_dir):
    models = load_models(models_path)
    avg = lambda xs: sum(xs) / len(xs) if xs else float("nan")
    head = ("model", "V", "sign B", "leaf B", "con b/v", "geo B", "geo b/v", "total B", "total b/v",
            "RMS e-4", "Haus e-4", "RMS orig", "paper geo b/v", "paper total b/v", "paper-ctx total", "enc ms",
            "dec ms", "peak MiB")
    rows = []
    cols = {k: [] for k in ("con", "geo", "tot", "rms", "pgeo", "ptot", "pctx")}
    for m in models:
        p = os.path.join(out_dir, f"{m['name']}.isoz.json")
        q = os.path.join(out_dir, f"{m['name']}.paper.json")
        if not os.path.exists(p):
            continue
        j = json.load(open(p))
        jp = json.load(open(q)) if os.path.exists(q) else None
        vq = j.get("vs_unquantised", {})
        vo = j.get("vs_original")
        sec = j["seconds"]
        cols["con"].append(j["bpv_connectivity"])
        cols["geo"].append(j["bpv_geometry"])
        cols["tot"].append(j["bpv_total"])
        cols["rms"].append(vq.get("rms_e4", float("nan")))
        cols["pgeo"].append(m["paper_geo"])
        cols["ptot"].append(m["paper_total"])
        if jp:
            cols["pctx"].append(jp["bpv_total"])
        rows.append((m["name"], f"{j['vertices']:,}", f"{j['bytes_sign']:,}", f"{j['bytes_leaf']:,}",
                     f"{j['bpv_connectivity']:.3f}", f"{j['bytes_geometry']:,}", f"{j['bpv_geometry']:.3f}",
                     f"{j['bytes_total']:,}", f"{j['bpv_total']:.3f}", f"{vq.get('rms_e4', float('nan')):.3f}",
                     f"{vq.get('max_e4', float('nan')):.2f}",
                     f"{vo['rms_e4']:.3f}" if vo else "-", f"{m['paper_geo']:.2f}", f"{m['paper_total']:.2f}",
                     f"{jp['bpv_total']:.3f}" if jp else "-",
                     f"{(sec['build'] + sec['place'] + sec['encode']) * 1e3:.0f}",
                     f"{sec['decode_and_mesh'] * 1e3:.0f}", f"{j['peak_memory_bytes'] / 2**20:.0f}"))
    rows.append(("average", "", "", "", f"{avg(cols['con']):.3f}", "", f"{avg(cols['geo']):.3f}", "",
                 f"{avg(cols['tot']):.3f}", f"{avg(cols['rms']):.3f}", "", "", f"{avg(cols['pgeo']):.2f}",
                 f"{avg(cols['ptot']):.2f}", f"{avg(cols['pctx']):.3f}", "", "", ""))
    print_table(head, rows)
    print("\nV = vertices of the final mesh. RMS / Haus = symmetric Metro distance of the decoded mesh to the "
          "unquantised Dual Contouring mesh (the encoder's exact vertex positions), x1e-4 of its bounding-box "
          "diagonal; RMS orig = decoded mesh vs the original mesh (mesh inputs). paper-ctx total = the same model "
          "with --contexts paper (the paper's octree and geometry contexts). paper columns: Lee et al. 2003, "
          "Table 3. enc = octree build + vertex placement + coding; dec = decoding + meshing; load excluded.")


def meshing(models_path, out_dir):
    models = load_models(models_path)
    head = ("model", "isoz V", "isoz F", "CC", "genus", "chi", "chi from signs", "CC from signs", "closed manifold",
            "split", "isoz ms", "vdb V", "vdb F", "vdb CC", "vdb genus", "vdb watertight", "vdb ms")
    rows = []
    for m in models:
        p = os.path.join(out_dir, f"{m['name']}.json")
        if not os.path.exists(p):
            continue
        j = json.load(open(p))
        a, b, s = j["isoz"], j["openvdb"], j["seconds"]
        g = lambda t: "-" if t["genus"] is None else str(t["genus"])
        rows.append((m["name"], f"{a['vertices']:,}", f"{a['faces']:,}", a["components"], g(a), a["euler"],
                     j["isoz_expected_euler"], j["isoz_expected_components"],
                     "yes" if a["watertight"] and a["manifold"] else "NO", j["isoz_doubled_edges_split"],
                     f"{s['isoz_mesh'] * 1e3:.0f}", f"{b['vertices']:,}", f"{b['faces']:,}", b["components"], g(b),
                     "yes" if b["watertight"] else "no", f"{s['openvdb_mesh'] * 1e3:.0f}"))
    print_table(head, rows)
    print("\nchi = V - E + F of the mesh; 'from signs' = the independent counts from the sign field "
          "(2 chi(inside) and inside + outside components - 1). split = doubled edges split by a face vertex. "
          "vdb = openvdb::tools::volumeToMesh, adaptivity 0, same grid and iso. Times: meshing only.")


def print_table(head, rows):
    widths = [max(len(str(r[i])) for r in [head] + rows) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).rjust(w) if i > 1 else str(c).ljust(w) for i, (c, w) in enumerate(zip(r, widths)))
    print(line(head))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print(line(r))


if __name__ == "__main__":
    {"connectivity": connectivity, "codec": codec, "meshing": meshing}[sys.argv[1]](*sys.argv[2:])
