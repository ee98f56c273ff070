#!/usr/bin/env bash
# Meshing: the final isoz mesh beside OpenVDB's tools::volumeToMesh
# (adaptivity 0) on the same grid and iso value: V, F, components, genus,
# watertight / manifold, and the time each takes; the Euler characteristic and
# component count expected from the sign field alone (independent count).
#
#   benchmarks/meshing.sh [BUILD_DIR] [DATA_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="${1:-$repo/build}"
data="${2:-$repo/../shared/data}"
bench="$build/benchmarks/isoz_bench_meshing"
[ -x "$bench" ] || { echo "no $bench (build first)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
grep -v '^#' "$here/models.tsv" | while IFS=$'\t' read -r name file opts rest; do
  echo "  $name ..." >&2
  # shellcheck disable=SC2086
  "$bench" "$data/$file" $opts > "$out/$name.json"
done
python3 "$here/tables.py" meshing "$here/models.tsv" "$out"
