#!/usr/bin/env python3
"""Referenced vertices' normal bins: where an inter frame's geometry bytes go,
and which decoder-known candidate would predict a referenced vertex's normal
bin better (issue 33; docs/notes/2026-12-24-referenced-normal-contexts.md).

Input: the per-vertex dump of an instrumented decoder (the patch
benchmarks/referenced_normal_dump.patch, not part of isoz: apply it, build,
run `ISOZ_LAB_DUMP=X.dump isoz decode S.isozs --all --threads 1 -o DIR/ -q`).
The dump holds, per decoded frame, a line `F call vertices normalBytes
tangentBytes binsNormal binWidth inter` and then one line per vertex (see
FIELDS): its category, its normal bin, its reference bin (1 + bin, the smooth
motion's shift included), the decoded face neighbours' residuals, the field's
shift, the reference plane's tilt, and the real coder's ideal bits
(-log2 p of each coded bit, from the mixer's probability) of its normal and
tangent bins.

Output: (1) the split of the inter frames' geometry bits; (2) the referenced
normal residual's distribution; (3) ideal adaptive code lengths (a KT
estimator per context and binary decision, reset every frame as the coder's
models are, so more contexts pay their learning) of the referenced normal
bins, coded today's way and against each candidate context or prediction.

    /usr/bin/python3 benchmarks/referenced_normal_lab.py X.dump [Y.dump ...]
"""
import math
import sys
from collections import Counter

import numpy as np

FIELDS = [
    "cat",  # 0 key frame or no reference, 1 same-cell reference, 2 flagged, 3 neighbouring-cell reference
    "z",  # the decoded normal bin
    "r",  # 1 + the reference's bin (the smooth motion's shift included); 0: none
    "nbc",  # earlier face neighbours that are same-cell referenced (unflagged)
    "nbm",  # their mean residual (decoded minus reference normal value, on this normal), in bins
    "nbmax",  # their largest |residual|, bins
    "same",  # previous vertices in the moved unit cell
    "tilt",  # |cos| of the reference plane's normal against the frame's normal (-1: no plane)
    "shift",  # the field's shift of the reference's normal coordinate, voxels
    "plain",  # the reference's normal coordinate without it, voxels
    "mv",  # |block vector|_1, voxels
    "corners",  # the cell's 8 signs
    "bn",  # real bits of the normal bin (mixer probabilities)
    "bt",  # real bits of the tangent bins
    "state",  # today's contexts: 1000 x moved (NormalNeighbourhood::motionState) + near (its predict().state)
    "x0", "x1", "x2",  # decoded position (brick lattice)
    "p0", "p1", "p2",  # the reference's position (index space)
    "m0", "m1",  # the reference plane's integer normal (x, y)
    "spread",  # 10 x the plane's spread (1000 x (1 - least |cos| of an axis pair's normal against the plane's)) + its axis pairs
    "isoz",  # the isoz scheme's neighbours exist
]


def load(path):
    frames = []
    header, rows = None, []
    with open(path) as f:
        for line in f:
            if line[0] == "F":
                if header is not None:
                    frames.append((header, np.array(rows, dtype=np.float64)))
                h = line.split()
                header = dict(call=int(h[1]), n=int(h[2]), normal=int(h[3]), tangent=int(h[4]), bins=int(h[5]),
                              width=float(h[6]), inter=int(h[7]))
                rows = []
            else:
                rows.append([float(v) for v in line.split()])
    if header is not None:
        frames.append((header, np.array(rows, dtype=np.float64)))
    return frames


def col(a, name):
    return a[:, FIELDS.index(name)]


def kt_bits(ctx, bit):
    """Ideal adaptive code length of a sequence of binary decisions, a KT
    estimator per context, in the given order."""
    if len(ctx) == 0:
        return 0.0
    ctx = np.asarray(ctx, dtype=np.int64)
    bit = np.asarray(bit, dtype=np.int64)
    order = np.argsort(ctx, kind="stable")
    c, b = ctx[order], bit[order]
    start = np.r_[True, c[1:] != c[:-1]]
    group = np.cumsum(start) - 1
    first = np.flatnonzero(start)
    ones = np.cumsum(b)
    ones_before = ones - b - (ones - b)[first][group]
    idx = np.arange(len(c))
    n_before = idx - first[group]
    same = np.where(b == 1, ones_before, n_before - ones_before)
    return float(-np.log2((same + 0.5) / (n_before + 1.0)).sum())


def digits_cost(value, ctx, bits):
    """The coder's binarisation: a bin's binary digits, most significant
    first, each at its node of the bin tree, in context ctx."""
    cs, bs = [], []
    node = np.ones_like(value)
    for k in range(bits - 1, -1, -1):
        b = (value >> k) & 1
        cs.append(ctx * (1 << bits) + node)
        bs.append(b)
        node = node * 2 + b
    # keep the vertex order within each decision node: interleave per vertex
    c = np.stack(cs, axis=1).reshape(-1)
    b = np.stack(bs, axis=1).reshape(-1)
    return kt_bits(c, b)


UNARY = 12  # magnitude nodes with a model each; beyond, one shared


def offset_cost(d, ctx):
    """An offset d from a prediction: zero flag, sign, |d| - 1 in unary, each
    decision with its own estimator in context ctx."""
    cs, bs, vs = [], [], []
    n = len(d)
    ids = np.arange(n)
    k = 2 + UNARY + 1
    cs.append(ctx * k + 0), bs.append((d != 0).astype(np.int64)), vs.append(ids)
    nz = d != 0
    cs.append(ctx[nz] * k + 1), bs.append((d[nz] > 0).astype(np.int64)), vs.append(ids[nz])
    m = np.abs(d[nz]) - 1
    cn, vn = ctx[nz], ids[nz]
    for t in range(int(m.max()) + 1 if len(m) else 0):
        live = m >= t
        node = 2 + min(t, UNARY)
        cs.append(cn[live] * k + node), bs.append((m[live] > t).astype(np.int64)), vs.append(vn[live])
    c, b, v = np.concatenate(cs), np.concatenate(bs), np.concatenate(vs)
    order = np.argsort(v, kind="stable")
    return kt_bits(c[order], b[order])


def classes(x, edges):
    return np.searchsorted(np.asarray(edges), x, side="right")


def previous_residuals(prev, cur):
    """Each current referenced vertex's reference's residual in the previous
    frame (bins; NaN where that vertex was not same-cell referenced). The
    dump's positions are brick-lattice (x) and index space (p): their offset
    is found as the commonest integer difference of matching fractions."""
    h, a = prev
    x = np.stack([col(a, "x0"), col(a, "x1"), col(a, "x2")], axis=1)
    res = np.where(col(a, "cat") == 1, col(a, "z") - (col(a, "r") - 1), np.nan)
    _, b = cur
    p = np.stack([col(b, "p0"), col(b, "p1"), col(b, "p2")], axis=1)
    frac = {}
    for i in range(len(x)):
        frac.setdefault(tuple(np.round(np.mod(x[i], 1.0), 3)), []).append(i)
    votes = Counter()
    for j in range(0, len(p), max(1, len(p) // 3000)):
        for i in frac.get(tuple(np.round(np.mod(p[j], 1.0), 3)), [])[:8]:
            votes[tuple(np.round(p[j] - x[i]).astype(int))] += 1
    if not votes:
        return np.full(len(p), np.nan)
    o = np.array(votes.most_common(1)[0][0], dtype=np.float64)
    where = {tuple(np.round(x[i] + o, 3)): i for i in range(len(x))}
    out = np.full(len(p), np.nan)
    for j in range(len(p)):
        i = where.get(tuple(np.round(p[j], 3)))
        if i is not None:
            out[j] = res[i]
    return out


def main():
    paths = sys.argv[1:]
    if not paths:
        sys.exit(__doc__)
    for path in paths:
        frames = load(path)
        split = Counter()
        hist = Counter()
        totals = Counter()
        corr = []
        for fi, (h, a) in enumerate(frames):
            if not h["inter"]:
                continue
            cat = col(a, "cat")
            bn, bt = col(a, "bn"), col(a, "bt")
            geo = 8.0 * (h["normal"] + h["tangent"])
            split["geometry"] += geo
            split["ref normal"] += bn[cat == 1].sum()
            split["flagged normal+tangent"] += (bn + bt)[cat == 2].sum()
            split["neighbour-cell normal"] += bn[cat == 3].sum()
            split["neighbour-cell tangent"] += bt[cat == 3].sum()
            split["new normal"] += bn[cat == 0].sum()
            split["new tangent"] += bt[cat == 0].sum()
            split["vertices"] += len(a)
            split["ref vertices"] += int((cat == 1).sum())
            split["new vertices"] += int((cat == 0).sum())
            split["neighbour-cell vertices"] += int((cat == 3).sum())
            split["flagged vertices"] += int((cat == 2).sum())

            s = cat == 1
            b = a[s]
            z = col(b, "z").astype(np.int64)
            c0 = col(b, "r").astype(np.int64) - 1
            d = z - c0
            for v in d:
                hist[int(max(-6, min(6, v)))] += 1
            nbc = col(b, "nbc").astype(np.int64)
            nbm = col(b, "nbm")
            nbmax = col(b, "nbmax")
            tilt = col(b, "tilt")
            shift = col(b, "shift") / h["width"]  # in bins
            same = col(b, "same").astype(np.int64)
            mv = col(b, "mv")
            prev = previous_residuals(frames[fi - 1], (h, b)) if fi > 0 else np.full(len(b), np.nan)
            bits = max(1, math.ceil(math.log2(h["bins"])))
            zero = np.zeros(len(b), dtype=np.int64)
            # candidate contexts (classes a decoder has before the bin)
            ca = np.where(nbc == 0, 0, 1 + classes(np.round(nbm), [-2, -1, 0, 1, 2]))  # 0..6
            ca3 = np.where(nbc == 0, 0, 1 + classes(nbm, [-0.5, 0.5]))  # none / below / near / above
            cb = classes(np.abs(shift), [0.25, 1, 2, 4, 8])
            cc = classes(tilt, [-0.5, 0.7, 0.85, 0.95, 0.99])
            pr = np.where(np.isnan(prev), 99, prev)
            cd = np.where(pr == 99, 0, 1 + classes(pr, [-1.5, -0.5, 0.5, 1.5]))  # none, <=-2, -1, 0, 1, >=2
            ce = np.minimum(same, 3) * 4 + classes(mv, [0.5, 2.5, 6.5])
            sp = col(b, "spread").astype(np.int64)
            cr = np.where(sp % 10 <= 1, 0, 1 + classes(sp // 10, [0.5, 2.5, 9.5]))  # (c') plane reliability
            cspread = np.where(nbc == 0, 0, 1 + classes(nbmax, [0.5, 1.5, 3.5]))
            pa = np.where(nbc > 0, np.round(nbm).astype(np.int64), 0)  # prediction: the neighbours' mean
            pa_half = np.where(nbc > 0, np.round(0.5 * nbm).astype(np.int64), 0)
            pd = np.where(pr == 99, 0, np.round(pr).astype(np.int64))
            state = col(b, "state").astype(np.int64)
            moved, near = state // 1000, state % 1000
            B = h["bins"] + 2
            # today's second reference model: the moved value, or without one the plain value with `near`
            today = np.where(moved > 0, moved, B + c0 * B + near)
            # (a) as the coder's context: the moved value from the same-cell referenced neighbours only
            # (their references carry the field's shift; a neighbouring-cell reference's residual does not)
            moved_same = np.clip(np.floor(c0 + 0.5 + nbm), 0, h["bins"] - 1).astype(np.int64)
            cand_a = np.where(nbc > 0, moved_same, B + c0 * B + near)
            rows = {
                "real coder (mixer, today's contexts)": col(b, "bn").sum(),
                "digits of z | reference bin (today's plain model)": digits_cost(z, c0, bits),
                "digits of z | reference bin x neighbours' mean class": digits_cost(z, c0 * 7 + ca, bits),
                "digits of z | today's moved value, else reference bin x near": digits_cost(z, today, bits),
                "digits of z | (a) moved by same-cell neighbours only, else as today": digits_cost(z, cand_a, bits),
                "digits of z | (a) x today's moved value": digits_cost(z, cand_a * (B + 1) + np.minimum(moved, B), bits),
                "digits of z | (a) x (c) tilt": digits_cost(z, cand_a * 8 + cc, bits),
                "digits of z | (a) x (b) shift": digits_cost(z, cand_a * 8 + cb, bits),
                "digits of z | (a) x (d) previous": digits_cost(z, cand_a * 8 + cd, bits),
                "digits of z | (a) x (e) references x motion": digits_cost(z, cand_a * 16 + ce, bits),
                "digits of z | (a) x neighbours' count": digits_cost(z, cand_a * 4 + nbc, bits),
                "offset from reference, no context": offset_cost(d, zero),
                "offset | (a) neighbours' mean residual, 7 classes": offset_cost(d, ca),
                "offset | (a) neighbours' mean residual, 4 classes": offset_cost(d, ca3),
                "offset | (a') neighbours' largest |residual|": offset_cost(d, cspread),
                "offset | (b) field shift magnitude": offset_cost(d, cb),
                "offset | (c) plane tilt": offset_cost(d, cc),
                "offset | (c') plane spread (axis pairs' agreement)": offset_cost(d, cr),
                "offset | (a) x (c')": offset_cost(d, ca * 6 + cr),
                "digits of z | (a) x (c') spread": digits_cost(z, cand_a * 6 + cr, bits),
                "offset | (d) previous residual at the reference": offset_cost(d, cd),
                "offset | (e) references in the cell x block motion": offset_cost(d, ce),
                "offset from reference + neighbours' mean (prediction)": offset_cost(d - pa, zero),
                "offset from reference + half the neighbours' mean": offset_cost(d - pa_half, zero),
                "offset from reference + previous residual (prediction)": offset_cost(d - pd, zero),
                "prediction neighbours' mean | (a') largest |residual|": offset_cost(d - pa, cspread),
                "offset | (a) x (d)": offset_cost(d, ca * 6 + cd),
                "offset | (a) x (c)": offset_cost(d, ca * 6 + cc),
                "offset | (a) x (b)": offset_cost(d, ca * 6 + cb),
            }
            for k, v in rows.items():
                totals[k] += v
            corr.append(np.stack([d, nbc, nbm, np.abs(shift), tilt, pr, same], axis=1))

        g = split["geometry"]
        print(f"## {path}: {len(frames) - 1} inter frames")
        print(f"vertices {split['vertices']:.0f}: same-cell referenced {split['ref vertices']:.0f}, "
              f"neighbouring-cell {split['neighbour-cell vertices']:.0f}, none {split['new vertices']:.0f}, "
              f"flagged {split['flagged vertices']:.0f}")
        print("| part | bytes | share of inter geometry |")
        print("|---|---:|---:|")
        accounted = 0
        for k in ["ref normal", "neighbour-cell normal", "neighbour-cell tangent", "new normal", "new tangent",
                  "flagged normal+tangent"]:
            accounted += split[k]
            print(f"| {k} | {split[k] / 8:,.0f} | {100 * split[k] / g:.1f}% |")
        print(f"| other (flags, coder ends) | {(g - accounted) / 8:,.0f} | {100 * (g - accounted) / g:.1f}% |")
        print(f"| geometry streams | {g / 8:,.0f} | 100% |")
        n = sum(hist.values())
        print("residual d = z - reference bin (bins, clamped to +-6):",
              " ".join(f"{k}:{100 * hist[k] / n:.1f}%" for k in range(-6, 7)))
        m = np.concatenate(corr)
        d = m[:, 0]
        has = m[:, 1] > 0
        print(f"with same-cell neighbours decoded: {100 * has.mean():.1f}%; corr(d, neighbours' mean) "
              f"{np.corrcoef(d[has], m[has, 2])[0, 1]:.3f}")
        okp = m[:, 5] != 99
        if okp.sum() > 10:
            print(f"with a previous residual: {100 * okp.mean():.1f}%; corr(d, previous) "
                  f"{np.corrcoef(d[okp], m[okp, 5])[0, 1]:.3f}")
        print(f"corr(|d|, |shift|) {np.corrcoef(np.abs(d), m[:, 3])[0, 1]:.3f}; "
              f"corr(|d|, tilt) {np.corrcoef(np.abs(d), m[:, 4])[0, 1]:.3f}")
        base = totals["digits of z | today's moved value, else reference bin x near"]
        print("| coding of the referenced normal bins | bytes | vs today's contexts (KT) | of inter geometry |")
        print("|---|---:|---:|---:|")
        for k, v in totals.items():
            print(f"| {k} | {v / 8:,.0f} | {100 * (v - base) / base:+.1f}% | {100 * (v - base) / g:+.1f}% |")
        print()


if __name__ == "__main__":
    main()
