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
                     f"{m['paper_con']:.2f}", f"{(sec['build'] + sec['encode']) * 1e3:.0f}",
                     f"{ours['peak_memory_bytes'] / 2**20:.0f}"))
    if rows:
        avg = lambda xs: sum(xs) / len(xs)
        rows.append(("average", "", "", "", "", "", f"{avg(ours_rates):.3f}", f"{avg(paperctx_rates):.3f}",
                     f"{avg(paper_rates):.2f}", "", ""))
    print_table(head, rows)
    print("\ncon b/v = (sign + leaf bytes) x 8 / V with the default 'isoz' contexts; paper-ctx = the same "
          "stream coded with --contexts paper; paper b/v = Lee et al. 2003, Table 2. V = inhomogeneous unit "
          "cells. Times exclude loading; peak memory is the whole encode process.")


def print_table(head, rows):
    widths = [max(len(str(r[i])) for r in [head] + rows) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).rjust(w) if i > 1 else str(c).ljust(w) for i, (c, w) in enumerate(zip(r, widths)))
    print(line(head))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print(line(r))


if __name__ == "__main__":
    {"connectivity": connectivity}[sys.argv[1]](*sys.argv[2:])
