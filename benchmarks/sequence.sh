#!/usr/bin/env bash
# Time sequences: inter-frame coding (.isozs) against the same frames coded
# alone, at the same settings. Per sequence: bytes of the octree (connectivity,
# --no-geometry) and of whole frames (with geometry), intra and inter, their
# ratio, and the decode time of each frame after the one before it against an
# intra decode of the same frame. Inter frames' geometry is coded in contexts
# that also see the previous frame's vertices, and also, for
# comparison, as a key frame's (--no-geometry-reference); and the whole
# frames once more without block motion (--no-motion). Every encode takes
# the nearest bins (--nearest-bins): the contexts differ, not the
# quantisation, so every variant decodes to the same vertices, equal RMS by
# construction (tests/sequence checks the positions). The default optimised
# bins would let each variant choose other bins from its own models. For the
# same reason the inter frames keep their tangent bins
# (--no-reference-tangents): reference tangents move vertices, so they are
# measured at equal distortion instead (sequence_bdrate.sh).
#
#   benchmarks/sequence.sh [BUILD_DIR] [--frames=N] [--period=P] [--sphere-step=S] [--resolution=N] [--only=enright|rigid|morph|sphere]
#
# Frames are made by isoz_make_sequence into benchmarks/out/seq/<name><res>/
# (never committed) unless they are there already; each sequence codes its
# first N frames. Enright's test is made with P frames over its period
# (default 60, issue 12's data: ">= 60 frames over a period") into
# enright<res>_p<P>/, whatever N is: with N = 30 it codes the first half
# period. (Until 2026-12-23 it was made with N frames a period, so
# --frames=30 measured twice the motion a frame.) --sphere-step=S moves the
# sphere S voxels a frame (default the generator's 0.5) into sphere<res>_s<S>/. Writes
# benchmarks/out/sequence.csv, the bytes of every frame in
# benchmarks/out/sequence_frames.csv and their plot in
# benchmarks/out/sequence_bytes.svg (--only replaces that sequence's rows and
# keeps the others'). About 15 minutes on 2 cores at 256^3.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
frames=60
period=60
sphere_step=""
res=256
only=""
for a in "$@"; do
  case "$a" in
    --frames=*) frames="${a#--frames=}" ;;
    --period=*) period="${a#--period=}" ;;
    --sphere-step=*) sphere_step="${a#--sphere-step=}" ;;
    --resolution=*) res="${a#--resolution=}" ;;
    --only=*) only="${a#--only=}" ;;
    *) build="$a" ;;
  esac
done
isoz="$build/apps/isoz/isoz"
make="$build/benchmarks/isoz_make_sequence"
out="$repo/benchmarks/out/seq"
mkdir -p "$out"
csv="$repo/benchmarks/out/sequence.csv"
frames_csv="$repo/benchmarks/out/sequence_frames.csv"
header="sequence,frames,vertices_per_frame,octree_intra_B,octree_inter_B,octree_ratio,total_intra_B,total_inter_B,total_ratio,total_inter_plain_geometry_B,plain_geometry_ratio,total_inter_no_motion_B,no_motion_ratio,inter_frames_kept,decode_intra_ms,decode_inter_ms"
frames_header="sequence,frame,intra_B,inter_B,inter_plain_geometry_B,inter_key"
if [ -n "$only" ] && [ -f "$csv" ] && [ "$(head -n 1 "$csv")" = "$header" ] && [ -f "$frames_csv" ]; then
  : # keep the other sequences' rows; the loop replaces the rows it makes
else
  echo "$header" > "$csv"
  echo "$frames_header" > "$frames_csv"
fi

printf "%-12s %6s %9s | %12s %12s %6s | %12s %12s %6s | %12s %6s | %12s %6s | %5s | %9s %9s\n" sequence frames "v/frame" \
  "octree intra" "octree inter" ratio "total intra" "total inter" ratio "geo as key" ratio "no motion" ratio kept \
  "dec intra" "dec inter"
for kind in enright rigid morph sphere; do
  [ -n "$only" ] && [ "$only" != "$kind" ] && continue
  dir="$out/$kind$res" make_frames=$frames
  if [ "$kind" = enright ]; then
    if [ "$frames" -gt "$period" ]; then
      echo "sequence.sh: --frames=$frames is more than Enright's period of $period frames" >&2
      exit 2
    fi
    dir="$out/$kind${res}_p$period" make_frames=$period
  fi
  extra=()
  if [ "$kind" = sphere ] && [ -n "$sphere_step" ]; then
    dir="$out/$kind${res}_s$sphere_step" extra=(--step "$sphere_step")
  fi
  if [ "$(ls "$dir"/frame_*.vdb 2>/dev/null | wc -l)" -lt "$make_frames" ]; then
    "$make" "$kind" --resolution "$res" --frames "$make_frames" "${extra[@]}" -o "$dir" --quiet
  fi
  files=$(ls "$dir"/frame_*.vdb | head -n "$frames")
  tmp="$dir.tmp"
  mkdir -p "$tmp"
  # Connectivity: --no-geometry. Whole frames: default settings.
  for geo in octree total; do
    flag="--nearest-bins"; [ "$geo" = octree ] && flag="--no-geometry"
    "$isoz" encode --sequence $files $flag --key-interval 1 -o "$tmp/intra_$geo.isozs" --json -q > "$tmp/intra_$geo.json"
    "$isoz" encode --sequence $files $flag --no-reference-tangents --key-interval 100000 -o "$tmp/inter_$geo.isozs" --json -q > "$tmp/inter_$geo.json"
  done
  "$isoz" encode --sequence $files --nearest-bins --no-reference-tangents --no-geometry-reference --key-interval 100000 -o "$tmp/inter_plain.isozs" --json -q \
    > "$tmp/inter_plain.json"
  "$isoz" encode --sequence $files --nearest-bins --no-reference-tangents --no-motion --key-interval 100000 -o "$tmp/inter_still.isozs" --json -q \
    > "$tmp/inter_still.json"
  # Decode every frame after the one before it (inter) or alone (intra);
  # the per-frame times are read from isoz decode --all.
  for m in intra inter; do
    "$isoz" decode "$tmp/${m}_total.isozs" --all -o "$tmp/$m/" > "$tmp/${m}_decode.txt"
  done
  name="$(basename "$dir")"
  for f in "$csv" "$frames_csv"; do
    grep -v "^$name," "$f" > "$f.tmp" || true
    mv "$f.tmp" "$f"
  done
  /usr/bin/python3 - "$tmp" "$name" "$csv" "$frames_csv" <<'PY'
import json, re, sys
tmp, name, csv, frames_csv = sys.argv[1:5]
def load(n): return json.load(open(f"{tmp}/{n}.json"))
def times(m):
    t = []
    for line in open(f"{tmp}/{m}_decode.txt"):
        x = re.search(r", ([0-9.]+) (ms|s)$", line.strip())
        if x: t.append(float(x.group(1)) * (1 if x.group(2) == "ms" else 1000))
    return t
io, eo, it, et = load("intra_octree"), load("inter_octree"), load("intra_total"), load("inter_total")
ep, es = load("inter_plain"), load("inter_still")
n = len(io["frames"])
v = sum(f["vertices"] for f in it["frames"]) / n
# Frames 1.. (frame 0 is a key frame in both).
s = lambda j: sum(f["bytes"] for f in j["frames"][1:])
kept = sum(1 for f in et["frames"][1:] if not f["key"])
ti, te = times("intra"), times("inter")
di, de = sum(ti[1:]) / max(len(ti) - 1, 1), sum(te[1:]) / max(len(te) - 1, 1)
row = [name, n, round(v), s(io), s(eo), s(eo) / s(io), s(it), s(et), s(et) / s(it), s(ep), s(ep) / s(it), s(es), s(es) / s(it), kept, di, de]
print("%-12s %6d %9d | %12d %12d %6.3f | %12d %12d %6.3f | %12d %6.3f | %12d %6.3f | %5d | %7.0f ms %7.0f ms" % tuple(row))
open(csv, "a").write(",".join(str(x) for x in row) + "\n")
with open(frames_csv, "a") as f:
    for k in range(n):
        f.write("%s,%d,%d,%d,%d,%d\n" % (name, k, it["frames"][k]["bytes"], et["frames"][k]["bytes"], ep["frames"][k]["bytes"],
                                         1 if et["frames"][k]["key"] else 0))
PY
done
echo "(bytes of frames 1..N-1; 'geo as key': inter frames with geometry coded as a key frame's; 'no motion':"
echo " inter frames against the same point of the previous frame, no block motion; 'kept': inter"
echo " frames kept, the rest were cheaper alone; decode: mean per frame)"
svg="$repo/benchmarks/out/sequence_bytes.svg"
/usr/bin/python3 "$here/plot_sequence.py" "$frames_csv" "$svg"
echo "csv: $csv, $frames_csv; plot: $svg"
