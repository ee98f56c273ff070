#!/usr/bin/env bash
# isoz.encode from Python as a user runs it: one whole process per build,
# its wall time and peak resident memory (/usr/bin/time -v), and the stream's
# size and SHA-256 (builds that should agree print the same).
#
#   benchmarks/python_encode.sh [DATA_DIR] BUILD_DIR...
#
# Inputs: the bonsai scan (iso 60) and the watertight bunny mesh
# scan-converted at 768 voxels. Pass a build of main and one of a branch
# to compare them.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
data="$(dirname "$here")/../shared/data"
if [ $# -gt 0 ] && [ -f "$1/MANIFEST.md" ]; then data="$1"; shift; fi
[ $# -gt 0 ] || { echo "usage: python_encode.sh [DATA_DIR] BUILD_DIR..." >&2; exit 2; }
inputs=("volumes/bonsai_256x256x256_uint8.raw.gz|iso=60" "meshes/bunny_watertight_30k.obj.gz|resolution=768")
printf "%-40s %-28s %10s %18s %8s %12s\n" build input bytes sha256 seconds "peak MiB"
for build in "$@"; do
  for entry in "${inputs[@]}"; do
    file="${entry%%|*}" args="${entry#*|}"
    out="$(PYTHONPATH="$build/python" /usr/bin/time -v /usr/bin/python3 -c "
import hashlib, isoz
b = isoz.encode('$data/$file', $args)
print(len(b), hashlib.sha256(b).hexdigest()[:16])" 2>&1)"
    read -r bytes sha <<<"$(echo "$out" | head -1)"
    wall="$(echo "$out" | sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p')"
    kib="$(echo "$out" | sed -n 's/.*Maximum resident set size (kbytes): //p')"
    printf "%-40s %-28s %10s %18s %8s %12.1f\n" "$build" "$(basename "$file")" "$bytes" "$sha" "$wall" \
      "$(echo "$kib / 1024" | bc -l)"
  done
done
