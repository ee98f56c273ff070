#!/usr/bin/env python3
"""Bytes of every frame of each sequence, intra against inter, as one SVG.

    plot_sequence.py sequence_frames.csv out.svg

One panel per sequence (benchmarks/sequence.sh writes the CSV): kB per frame
coded alone (intra), inter with geometry coded as a key frame's
(--no-geometry-reference), and inter with geometry against the previous
frame's vertices (the default); a CSV without one of these columns
(benchmarks/sequence_frames.py writes intra and inter only) plots the others.
Standard library only.
"""
import csv
import sys
from collections import OrderedDict

rows = OrderedDict()
for r in csv.DictReader(open(sys.argv[1])):
    rows.setdefault(r["sequence"], []).append(r)

W, H, PAD_L, PAD_B, PAD_T = 340, 240, 52, 36, 28
series = [("intra_B", "#888888", "intra"), ("inter_plain_geometry_B", "#e08a2c", "inter, geometry as key"),
          ("inter_B", "#1f5fbf", "inter (default)")]
first = next(iter(rows.values()))[0]
series = [s for s in series if s[0] in first]
out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">'
       % (W * len(rows), H + 24), '<rect width="100%" height="100%" fill="white"/>']
for p, (name, frames) in enumerate(rows.items()):
    x0 = p * W
    n = len(frames)
    top = max(float(f[k]) for f in frames for k, _, _ in series) / 1000 * 1.08
    px = lambda i: x0 + PAD_L + (W - PAD_L - 12) * i / max(n - 1, 1)
    py = lambda kb: PAD_T + (H - PAD_T - PAD_B) * (1 - kb / top)
    out.append('<text x="%d" y="16" font-weight="bold">%s</text>' % (x0 + PAD_L, name))
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (px(0), py(0), px(n - 1), py(0)))
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (px(0), py(0), px(0), py(top)))
    for t in range(5):
        kb = top * t / 4
        out.append('<text x="%d" y="%.1f" text-anchor="end">%.0f</text>' % (px(0) - 4, py(kb) + 4, kb))
    out.append('<text x="%d" y="%d" text-anchor="middle">frame</text>' % ((px(0) + px(n - 1)) / 2, H - 6))
    out.append('<text x="%d" y="%d" transform="rotate(-90 %d %d)" text-anchor="middle">kB per frame</text>'
               % (x0 + 12, (py(0) + py(top)) / 2, x0 + 12, (py(0) + py(top)) / 2))
    for i in range(0, n, max(1, n // 6)):
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%d</text>' % (px(i), py(0) + 14, i))
    for key, colour, _ in series:
        pts = " ".join("%.1f,%.1f" % (px(i), py(float(f[key]) / 1000)) for i, f in enumerate(frames))
        out.append('<polyline fill="none" stroke="%s" stroke-width="1.5" points="%s"/>' % (colour, pts))
step = min(230, (W * len(rows) - 20) // len(series))  # one narrow panel: the legend still fits
for j, (_, colour, label) in enumerate(series):
    x = 20 + j * step
    out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="%s" stroke-width="2"/>' % (x, H + 12, x + 20, H + 12, colour))
    out.append('<text x="%d" y="%d">%s</text>' % (x + 26, H + 16, label))
out.append("</svg>")
open(sys.argv[2], "w").write("\n".join(out) + "\n")
