#!/usr/bin/env bash
# Connectivity coding (paper Section 3.2, Table 2): per model, V, sign and leaf
# bytes and b/v for both context schemes, beside the paper's figures, with the
# encode time (octree build + coding) and the peak memory of the process.
#
#   benchmarks/connectivity.sh [BUILD_DIR] [DATA_DIR]
#
# Defaults: BUILD_DIR=build, DATA_DIR=../shared/data (relative to the repo).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="${1:-$repo/build}"
data="${2:-$repo/../shared/data}"
isoz="$build/apps/isoz/isoz"
[ -x "$isoz" ] || { echo "no isoz binary at $isoz (build first)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

grep -v '^#' "$here/models.tsv" | while IFS=$'\t' read -r name file opts rest; do
  for scheme in paper isoz; do
    # shellcheck disable=SC2086
    "$isoz" encode "$data/$file" $opts --contexts "$scheme" --json -o "$out/$name.$scheme.isoz" > "$out/$name.$scheme.json"
  done
  echo "$name" >> "$out/names"
done
python3 "$here/tables.py" connectivity "$here/models.tsv" "$out"
