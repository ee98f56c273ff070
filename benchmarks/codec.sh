#!/usr/bin/env bash
# Rates and distortion of the whole codec (paper Tables 2 and 3): per model,
# V, sign / leaf / geometry bytes and b/v, total, distortion of the decoded
# mesh against the unquantised Dual Contouring mesh and (mesh inputs) against
# the original mesh, encode and decode times, peak memory; both context
# schemes side by side.
#
#   benchmarks/codec.sh [BUILD_DIR] [DATA_DIR] [extra isoz_bench_codec options...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="${1:-$repo/build}"
data="${2:-$repo/../shared/data}"
shift $(( $# > 2 ? 2 : $# )) || true
bench="$build/benchmarks/isoz_bench_codec"
[ -x "$bench" ] || { echo "no $bench (build first)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
grep -v '^#' "$here/models.tsv" | while IFS=$'\t' read -r name file opts rest; do
  echo "  $name ..." >&2
  for scheme in isoz paper; do
    # shellcheck disable=SC2086
    "$bench" "$data/$file" $opts --contexts "$scheme" "$@" > "$out/$name.$scheme.json"
  done
done
python3 "$here/tables.py" codec "$here/models.tsv" "$out"
