#!/usr/bin/env bash
# The WebAssembly decoder (web/) against the native one, and its size against
# Draco's browser decoder (npm draco3d):
#
#   benchmarks/wasm.sh [BUILD_DIR] [DATA_DIR] [--runs=N] [--wasm=DIR]
#
# BUILD_DIR: the full build (isoz encodes the streams and times the native
# decode). The WebAssembly module is built with web/build.sh into
# benchmarks/out/wasm (about 2 minutes the first time), or taken from
# --wasm=DIR (a folder with isoz_wasm.js and isoz_wasm.wasm).
#  - speed: decode + mesh of whole streams, best of N (default 5), on one
#    thread: native `isoz decode --fraction 1 --threads 1` (its own
#    "decode + mesh" time, decodeSurface as the browser calls it) against
#    isoz.decode() in Node (benchmarks/wasm_decode.mjs, which also
#    triangulates, computes normals and copies the arrays out); and whole
#    processes, `isoz-decode info --threads 1` against `node web/cli.mjs`
#    (startup, module compile and file reading counted), with /usr/bin/time.
#  - size: isoz_wasm.wasm + isoz_wasm.js, gzip -9, against draco3d 1.5.7's
#    draco_decoder.wasm + draco_decoder_nodejs.js (installed by npm into
#    benchmarks/out/draco3d).
# Prints a table and writes benchmarks/out/wasm.csv.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
data="$repo/../shared/data"
runs=5
wasm=""
pos=()
for a in "$@"; do
  case "$a" in
    --runs=*) runs="${a#--runs=}" ;;
    --wasm=*) wasm="$(cd "${a#--wasm=}" && pwd)" ;;
    *) pos+=("$a") ;;
  esac
done
[ ${#pos[@]} -gt 0 ] && build="${pos[0]}"
[ ${#pos[@]} -gt 1 ] && data="${pos[1]}"
isoz="$build/apps/isoz/isoz"
native="$build/apps/isoz_decode/isoz-decode"
for p in "$isoz" "$native"; do [ -x "$p" ] || { echo "wasm.sh: $p not built" >&2; exit 2; }; done
out="$here/out"
mkdir -p "$out/wasm_streams"
if [ -z "$wasm" ]; then
  "$repo/web/build.sh" "$out/wasm" >/dev/null
  wasm="$out/wasm/web"
fi

# Streams: a CT scan, a level set, a sphere (models.tsv's options for bonsai).
s="$out/wasm_streams"
[ -f "$s/bonsai.isoz" ] || "$isoz" encode "$data/volumes/bonsai_256x256x256_uint8.raw.gz" --iso 60 -o "$s/bonsai.isoz" -q >/dev/null
[ -f "$s/armadillo.isoz" ] || "$isoz" encode "$data/vdb/armadillo_ls_256.vdb" -o "$s/armadillo.isoz" -q >/dev/null
[ -f "$s/sphere.isoz" ] || "$isoz" encode "$data/vdb/sphere.vdb" -o "$s/sphere.isoz" -q >/dev/null

best() { sort -g | head -1; }
wall() {  # best wall seconds of $runs runs of "$@" (whole process)
  for _ in $(seq "$runs"); do /usr/bin/time -f "%e" "$@" 2>&1 >/dev/null | tail -1; done | best
}

csv="$out/wasm.csv"
echo "model,bytes,vertices,native_ms,wasm_ms,ratio,native_process_s,wasm_process_s" >"$csv"
printf "%-10s %9s %9s %11s %11s %6s %12s %12s\n" model bytes vertices "native ms" "wasm ms" ratio "native proc" "node proc"
for m in bonsai armadillo sphere; do
  f="$s/$m.isoz"
  nat=$(for _ in $(seq "$runs"); do
          "$isoz" decode "$f" --fraction 1 --threads 1 -o "$out/wasm_streams/decoded.ply" |
            sed -n 's/.*decode + mesh \([0-9.]*\) \(m\?s\).*/\1 \2/p' |
            awk '{ print ($2 == "s") ? $1 * 1000 : $1 }'
        done | best)
  read -r wms vertices < <(node "$here/wasm_decode.mjs" "$wasm" "$f" "$runs")
  np=$(wall "$native" info "$f" --threads 1)
  wp=$(wall node "$repo/web/cli.mjs" "$f" --wasm-dir "$wasm")
  ratio=$(awk -v a="$wms" -v b="$nat" 'BEGIN { printf "%.2f", a / b }')
  bytes=$(stat -c %s "$f")
  echo "$m,$bytes,$vertices,$nat,$wms,$ratio,$np,$wp" >>"$csv"
  printf "%-10s %9s %9s %11s %11s %5sx %10s s %10s s\n" "$m" "$bytes" "$vertices" "$nat" "$wms" "$ratio" "$np" "$wp"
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
