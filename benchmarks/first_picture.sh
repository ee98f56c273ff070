#!/usr/bin/env bash
# Time to a picture over a simulated link: isoz's progressive stream against a
# Draco file of the same surface, computed from byte counts and measured
# decode times (docs/RESULTS.md, "WebAssembly decoder"):
#
#   benchmarks/first_picture.sh BUILD_DIR WASM_DIR [DATA_DIR] [--rate=BITS_PER_S] [--qp=Q] [--runs=N] [--distance]
#
# BUILD_DIR: the full build (isoz_cli, isoz_decode, isoz_bench_vdb_mesh);
# WASM_DIR: isoz_wasm.js/.wasm and isoz_decode_loop.js (benchmarks/wasm.sh
# builds them into benchmarks/out/wasm/web). Stream: the bonsai CT scan, iso 60.
# Draco: draco_encoder -qp Q -cl 7 of the reference surface (OpenVDB's
# volumeToMesh of the grid); the default Q=12 gives a final RMS distance to
# that reference no larger than isoz's (check with `isoz distance`, after
# `isoz_bench_vdb_mesh clean`, as benchmarks/peers.py does).
# A picture at time t = (decoder bytes + data bytes) * 8 / rate + decode time:
# isoz draws every prefix (the first with any face, the one that completes
# octree level 7 of 8, the whole stream), Draco only its whole file. The
# decoder's download (gzip -9 of .wasm + JS glue) counts on a first visit;
# the "cached" column leaves it out. Decode times: medians of N (default 3)
# in Node (isoz_decode_loop.js: decode + draw arrays; draco_decode.mjs:
# decode + arrays copied out). Latency, module compile and drawing are left out.
# --distance: also the final distortion of both against the reference (`isoz
# distance`, 1 to 2 minutes), each direction apart. Draco's reference-to-Draco
# Hausdorff is not Draco's error (about 2325e-4 at -qp 12): the reference holds
# specks, single voxels barely above the iso value that volumeToMesh closes into
# boxes a few 1e-4 voxel wide; -qp's grid collapses each to a point, `clean` drops
# those zero-area triangles (isoz distance refuses them), and the speck's samples
# then measure their distance to the rest of the surface (88 voxels for one).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
rate=2000000 qp=12 runs=3 distance=0 pos=()
for a in "$@"; do
  case "$a" in
    --rate=*) rate="${a#--rate=}" ;;
    --qp=*) qp="${a#--qp=}" ;;
    --runs=*) runs="${a#--runs=}" ;;
    --distance) distance=1 ;;
    *) pos+=("$a") ;;
  esac
done
[ ${#pos[@]} -ge 2 ] || { sed -n 6p "$0" >&2; exit 2; }
build="${pos[0]}" wasm="$(cd "${pos[1]}" && pwd)" data="${pos[2]:-$repo/../shared/data}"
out="$here/out/first_picture"
mkdir -p "$out"
isoz="$build/apps/isoz/isoz" native="$build/apps/isoz_decode/isoz-decode" vdbmesh="$build/benchmarks/isoz_bench_vdb_mesh"
vol="$data/volumes/bonsai_256x256x256_uint8.raw.gz"
f="$out/bonsai.isoz"
[ -f "$f" ] || "$isoz" encode "$vol" --iso 60 -o "$f" -q >/dev/null
[ -f "$out/bonsai.ref.ply" ] || "$vdbmesh" reference "$vol" --iso 60 -o "$out/bonsai.ref.ply" >/dev/null
drc="$out/bonsai.ref.qp$qp.drc"
[ -f "$drc" ] || draco_encoder -i "$out/bonsai.ref.ply" -o "$drc" -qp "$qp" -cl 7 >/dev/null
if [ ! -d "$here/out/draco3d/node_modules/draco3d" ]; then
  npm install --prefix "$here/out/draco3d" --no-audit --no-fund --no-save draco3d@1.5.7 >/dev/null
fi
d3="$here/out/draco3d/node_modules/draco3d"

faces_at() { "$native" info "$f" --bytes "$1" --json | sed -n 's/.*"faces": \([0-9]*\).*/\1/p'; }
# The first prefix with a face (binary search) and the prefix completing level 7.
total=$(stat -c %s "$f")
lo=0 hi=$total
while [ $((hi - lo)) -gt 1 ]; do
  m=$(((lo + hi) / 2))
  if [ "$(faces_at "$m")" -gt 0 ]; then hi=$m; else lo=$m; fi
done
first=$hi
level_at() { "$native" info "$f" --bytes "$1" --json | sed -n 's/.*"levels_complete": \([0-9]*\).*/\1/p'; }
lo=0 hi=$total
while [ $((hi - lo)) -gt 1 ]; do
  m=$(((lo + hi) / 2))
  if [ "$(level_at "$m")" -ge 7 ]; then hi=$m; else lo=$m; fi
done
level7=$hi

gz() { gzip -9c "$1" | wc -c; }
isoz_dec=$(($(gz "$wasm/isoz_wasm.wasm") + $(gz "$wasm/isoz_wasm.js")))
draco_dec=$(($(gz "$d3/draco_decoder.wasm") + $(gz "$d3/draco_decoder_nodejs.js")))
field() { sed -n "s/.*$1=\([0-9.]*\).*/\1/p"; }

printf "link %s bit/s; decoders (gzip -9): isoz %s B, Draco %s B\n\n" "$rate" "$isoz_dec" "$draco_dec"
printf "%-34s %9s %9s %10s %11s %11s\n" picture bytes faces "decode ms" "first visit" cached
row() {  # label bytes faces decode_ms decoder_bytes
  awk -v l="$1" -v b="$2" -v fc="$3" -v ms="$4" -v db="$5" -v r="$rate" 'BEGIN {
    printf "%-34s %9d %9d %10.1f %9.2f s %9.2f s\n", l, b, fc, ms, (db + b) * 8 / r + ms / 1000, b * 8 / r + ms / 1000 }'
}
for n in "$first" "$level7" "$total"; do
  r=$(node "$wasm/isoz_decode_loop.js" "$f" "$runs" "$n")
  ms=$(awk -v a="$(field decode_ms <<<"$r")" -v b="$(field draw_ms <<<"$r")" 'BEGIN { print a + b }')
  label="isoz, first $n B"
  [ "$n" = "$first" ] && label="isoz, first picture"
  [ "$n" = "$level7" ] && label="isoz, level 7 of 8 complete"
  [ "$n" = "$total" ] && label="isoz, whole stream"
  row "$label" "$n" "$(field faces <<<"$r")" "$ms" "$isoz_dec"
done
read -r dms _ dfaces < <(node "$here/draco_decode.mjs" "$d3" "$drc" "$runs")
row "Draco -qp $qp, whole file (only)" "$(stat -c %s "$drc")" "$dfaces" "$dms" "$draco_dec"

[ "$distance" = 1 ] || exit 0
# Final distortion against the reference, x1e-4 of its bounding-box diagonal.
"$isoz" decode "$f" -o "$out/bonsai.isoz.ply" >/dev/null
draco_decoder -i "$drc" -o "$out/bonsai.drc.ply" >/dev/null
dropped=$("$vdbmesh" clean "$out/bonsai.drc.ply" -o "$out/bonsai.drc.clean.ply" | sed -n 's/.*"dropped_degenerate":\([0-9]*\).*/\1/p')
e4() {  # JSON of isoz distance, direction -> "mean/rms/max" (e-4)
  /usr/bin/python3 -c 'import json, sys
d = json.load(sys.stdin)[sys.argv[1]]
print("%.3f/%.3f/%.3f" % (d["mean_e4"], d["rms_e4"], d["max_e4"]))' "$1"
}
printf "\nfinal distortion against the reference (volumeToMesh), x1e-4 of its diagonal\n"
printf "%-34s %-24s %s\n" "" "surface to reference" "reference to surface"
printf "%-34s %-24s %s\n" "" "mean / RMS / Hausdorff" "mean / RMS / Hausdorff"
for pair in "isoz, whole stream:$out/bonsai.isoz.ply" "Draco -qp $qp, cleaned:$out/bonsai.drc.clean.ply"; do
  label="${pair%%:*}" mesh="${pair#*:}"
  j=$("$isoz" distance "$mesh" "$out/bonsai.ref.ply" --json)
  printf "%-34s %-24s %s\n" "$label" "$(e4 a_to_b <<<"$j")" "$(e4 b_to_a <<<"$j")"
done
echo "Draco's -qp $qp decode has $dropped zero-area triangles, which clean drops. Among them are the"
echo "reference's specks: single voxels just above the iso value, which volumeToMesh closes into boxes a few"
echo "1e-4 voxel wide and -qp's grid collapses to points. Draco's reference-to-surface Hausdorff is a speck's"
echo "distance to the rest of the surface, not an error anyone sees: compare surface to reference, and the RMS."
