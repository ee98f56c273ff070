#!/usr/bin/env bash
# Progressive decoding (paper Figures 1, 4 and 5): the rate-distortion curve of
# ten models, as CSV and SVG, and one picture of the stages of the horse.
#
#   benchmarks/progressive.sh [OUT_DIR] [BUILD_DIR] [DATA_DIR]
#
# Defaults: OUT_DIR=benchmarks/out (git-ignored), BUILD_DIR=build,
# DATA_DIR=../shared/data (relative to the repo). Per model it writes
#   NAME.isoz          the stream (isoz encode, default options)
#   NAME.rd.csv        isoz rd: bytes, distortion, ... at every level end and
#   NAME.rd.svg        12 prefixes inside each chunk; the plot
# and stages_horse.png (isoz render). The reference of the distortion is the
# original mesh for mesh inputs, and the full decode (NAME.full.ply, written
# with isoz decode) for volumes and level sets.
#
# Environment: ISOZ_RD_SAMPLES (Metro samples per direction besides the vertices, default 30000),
# ISOZ_RD_POINTS (prefixes inside each chunk, default 12), ISOZ_MODELS (a
# space-separated subset of the names below). About 1 to 2 minutes a model on
# two cores.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
out="${1:-$here/out}"
build="${2:-$repo/build}"
data="${3:-$repo/../shared/data}"
isoz="$build/apps/isoz/isoz"
[ -x "$isoz" ] || { echo "no isoz binary at $isoz (build first)" >&2; exit 1; }
samples="${ISOZ_RD_SAMPLES:-30000}"
points="${ISOZ_RD_POINTS:-12}"
mkdir -p "$out"

# name, file (relative to the data folder), encode options, reference: mesh | decode
models=(
  "bonsai|volumes/bonsai_256x256x256_uint8.raw.gz|--iso 60|decode"
  "engine|volumes/engine_256x256x128_uint8.raw.gz|--iso 50|decode"
  "horse|meshes/horse.ply.gz|--resolution 256|mesh"
  "dragon|meshes/dragon_10k.obj|--resolution 256|mesh"
  "buddha|meshes/happy_buddha_10k.obj|--resolution 256|mesh"
  "feline|meshes/feline_5k.obj|--resolution 256|mesh"
  "eight|meshes/eight.off|--resolution 256|mesh"
  "triceratops|meshes/triceratops.off|--resolution 256|mesh"
  "sphere|meshes/sphere_162v.off|--resolution 256|mesh"
  "bunny_vdb|vdb/bunny_watertight_ls_256.vdb||decode"
)

wanted() { [ -z "${ISOZ_MODELS:-}" ] || [[ " $ISOZ_MODELS " == *" $1 "* ]]; }

printf '%-12s %9s %9s %12s %12s %12s %8s\n' model bytes octree "rms@octree" "rms@end" "hausd@end" seconds
for m in "${models[@]}"; do
  IFS='|' read -r name file opts ref <<< "$m"
  wanted "$name" || continue
  [ -f "$data/$file" ] || { echo "$name: $data/$file is missing, skipped" >&2; continue; }
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$isoz" encode "$data/$file" $opts -q -o "$out/$name.isoz" > /dev/null
  if [ "$ref" = mesh ]; then
    reference="$data/$file"
  else
    reference="$out/$name.full.ply"
    "$isoz" decode "$out/$name.isoz" -o "$reference" -q
  fi
  "$isoz" rd "$out/$name.isoz" --reference "$reference" --csv "$out/$name.rd.csv" --plot "$out/$name.rd.svg" \
    --title "$name" --samples "$samples" --points "$points" -q
  # Summary: the RMS where the octree ends (last octree row) and at the end.
  awk -F, -v name="$name" -v secs="$(($(date +%s) - start))" '
    NR > 1 { if ($10 == "octree") { ob = $1; orms = $5 } last = $1; rms = $5; hd = $6 }
    END { printf "%-12s %9d %9d %12.3f %12.3f %12.2f %8d\n", name, last, ob, orms, rms, hd, secs }' "$out/$name.rd.csv"
done

if wanted horse && [ -f "$out/horse.isoz" ]; then
  # The horse at its level ends and in the geometry phase (paper Figure 5, second row).
  "$isoz" render "$out/horse.isoz" --bytes L4,L5,L6,L7,60%,end --reference "$data/meshes/horse.ply.gz" \
    --up z --view -60,15 --size 300x300 --samples "$samples" -o "$out/stages_horse.png" -q
  echo "stages: $out/stages_horse.png"
fi
echo "curves: $out/*.rd.svg, data: $out/*.rd.csv"
