#!/usr/bin/env bash
# ctest fixture of the web tests: builds the WebAssembly decoder into WORK/wasm
# (web/build.sh) and encodes the test streams from the shared data with the
# full build's isoz into WORK/streams.
#   setup.sh SOURCE WORK ISOZ DATA
set -euo pipefail
source="$1" work="$2" isoz="$3" data="$4"
vdb="$data/vdb/eight_ls_128.vdb" sphere="$data/vdb/sphere.vdb"
if [ ! -f "$vdb" ] || [ ! -f "$sphere" ]; then echo "shared data not found: $vdb" >&2; exit 1; fi
mkdir -p "$work/streams"
"$source/web/build.sh" "$work/wasm" >/dev/null
# 64 bricks, so that prefixes cut inside brick substreams; and a 3-frame sequence (1 key, 2 inter).
"$isoz" encode "$vdb" --brick-level 3 -o "$work/streams/eight.isoz" -q >/dev/null
"$isoz" encode "$sphere" "$sphere" "$sphere" --sequence -o "$work/streams/sphere.isozs" -q >/dev/null
echo "web fixture ready in $work"
