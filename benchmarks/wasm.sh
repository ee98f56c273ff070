#!/usr/bin/env bash
# The WebAssembly decoder (web/) against the native one, and its size against
# Draco's browser decoder (npm draco3d):
#
#   benchmarks/wasm.sh [BUILD_DIR] [DATA_DIR] [--pairs=N] [--runs=N] [--wasm=DIR]
#
# BUILD_DIR: the full build, with the targets isoz_cli (encodes the streams)
# and isoz_bench_decode_loop (the native decode loop). The WebAssembly module
# and its decode loop (isoz_decode_loop.js) are built with web/build.sh into
# benchmarks/out/wasm (2 to 5 minutes the first time), or taken from
# --wasm=DIR (a folder with isoz_wasm.js, isoz_wasm.wasm, isoz_decode_loop.js).
#  - speed: benchmarks/decode_loop.cpp, the same C++ compiled natively and to
#    WebAssembly (run by Node), on one thread: decodeSurface ("decode": octree,
#    geometry, Dual Contouring) and the draw arrays (triangles, normals), each
#    the median of N runs (default 3) after a warm-up. Paired runs: native then
#    WebAssembly, P times (default 5); the ratio is taken per pair, so that the
#    load of a shared machine hits both sides of a pair alike. Printed: the
#    medians, and the median and range of the per-pair ratios. Also the JS
#    API's isoz.decode() (benchmarks/wasm_decode.mjs: decode, draw arrays and
#    the copy out of the heap), median of N.
#  - size: isoz_wasm.wasm + isoz_wasm.js, gzip -9, against draco3d 1.5.7's
#    draco_decoder.wasm + draco_decoder_nodejs.js (installed by npm into
#    benchmarks/out/draco3d).
# Streams: the bonsai CT scan (iso 60), the paper's horse (resolution 256) and
# the armadillo level set in 36 bricks (--brick-level 3).
# Prints tables and writes benchmarks/out/wasm.csv.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
data="$repo/../shared/data"
pairs=5
runs=3
wasm=""
pos=()
for a in "$@"; do
  case "$a" in
    --pairs=*) pairs="${a#--pairs=}" ;;
    --runs=*) runs="${a#--runs=}" ;;
    --wasm=*) wasm="$(cd "${a#--wasm=}" && pwd)" ;;
    *) pos+=("$a") ;;
  esac
done
[ ${#pos[@]} -gt 0 ] && build="${pos[0]}"
[ ${#pos[@]} -gt 1 ] && data="${pos[1]}"
isoz="$build/apps/isoz/isoz"
loop="$build/benchmarks/isoz_bench_decode_loop"
for p in "$isoz" "$loop"; do [ -x "$p" ] || { echo "wasm.sh: $p not built" >&2; exit 2; }; done
out="$here/out"
mkdir -p "$out/wasm_streams"
if [ -z "$wasm" ]; then
  "$repo/web/build.sh" "$out/wasm" >/dev/null
  NODE_PATH="${NODE_PATH:-/usr/share/nodejs}" cmake --build "$out/wasm" --target isoz_decode_loop >/dev/null
  wasm="$out/wasm/web"
fi

s="$out/wasm_streams"
[ -f "$s/bonsai.isoz" ] || "$isoz" encode "$data/volumes/bonsai_256x256x256_uint8.raw.gz" --iso 60 -o "$s/bonsai.isoz" -q >/dev/null
[ -f "$s/horse.isoz" ] || "$isoz" encode "$data/meshes/horse.ply.gz" --resolution 256 -o "$s/horse.isoz" -q >/dev/null
[ -f "$s/armadillo_bricks.isoz" ] ||
  "$isoz" encode "$data/vdb/armadillo_ls_256.vdb" --brick-level 3 -o "$s/armadillo_bricks.isoz" -q >/dev/null

field() { sed -n "s/.*$1=\([0-9.]*\).*/\1/p"; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

csv="$out/wasm.csv"
echo "stream,bytes,vertices,native_decode_ms,wasm_decode_ms,ratio_median,ratio_min,ratio_max,native_draw_ms,wasm_draw_ms,js_api_ms,pairs,runs" >"$csv"
printf "%-17s %8s %8s | %10s %10s %6s %13s | %8s %8s | %9s\n" stream bytes vertices "native ms" "wasm ms" ratio "ratio range" "draw nat" "draw wasm" "JS API ms"
for m in bonsai horse armadillo_bricks; do
  f="$s/$m.isoz"
  nd=() wd=() nw=() ww=() ratios=()
  for _ in $(seq "$pairs"); do
    a=$("$loop" "$f" "$runs")
    b=$(node "$wasm/isoz_decode_loop.js" "$f" "$runs")
    nd+=("$(field decode_ms <<<"$a")") wd+=("$(field decode_ms <<<"$b")")
    nw+=("$(field draw_ms <<<"$a")") ww+=("$(field draw_ms <<<"$b")")
    ratios+=("$(awk -v x="${wd[-1]}" -v y="${nd[-1]}" 'BEGIN { printf "%.3f", x / y }')")
    vertices=$(field vertices <<<"$a")
  done
  med() { printf "%s\n" "$@" | median; }
  rmin=$(printf "%s\n" "${ratios[@]}" | sort -g | head -1) rmax=$(printf "%s\n" "${ratios[@]}" | sort -g | tail -1)
  js=$(node "$here/wasm_decode.mjs" "$wasm" "$f" "$runs" | cut -d' ' -f1)
  bytes=$(stat -c %s "$f")
  row=("$m" "$bytes" "$vertices" "$(med "${nd[@]}")" "$(med "${wd[@]}")" "$(med "${ratios[@]}")" "$rmin" "$rmax"
    "$(med "${nw[@]}")" "$(med "${ww[@]}")" "$js" "$pairs" "$runs")
  (IFS=,; echo "${row[*]}") >>"$csv"
  printf "%-17s %8s %8s | %10.1f %10.1f %5.2fx %5.2f-%5.2fx | %8.1f %8.1f | %9s\n" "${row[@]:0:11}"
done

# Sizes, gzip -9.
if [ ! -d "$out/draco3d/node_modules/draco3d" ]; then
  npm install --prefix "$out/draco3d" --no-audit --no-fund --no-save draco3d@1.5.7 >/dev/null
fi
d="$out/draco3d/node_modules/draco3d"
gz() { gzip -9c "$1" | wc -c; }
iw=$(gz "$wasm/isoz_wasm.wasm") ij=$(gz "$wasm/isoz_wasm.js")
dw=$(gz "$d/draco_decoder.wasm") dj=$(gz "$d/draco_decoder_nodejs.js")
echo
printf "%-34s %10s %10s %10s\n" "decoder (gzip -9)" ".wasm" "JS glue" total
printf "%-34s %8s B %8s B %8s B\n" "isoz (web/build.sh)" "$iw" "$ij" "$((iw + ij))"
printf "%-34s %8s B %8s B %8s B\n" "Draco (npm draco3d 1.5.7)" "$dw" "$dj" "$((dw + dj))"
echo "isoz_wasm,$iw,$ij" >>"$csv"
echo "draco3d,$dw,$dj" >>"$csv"
