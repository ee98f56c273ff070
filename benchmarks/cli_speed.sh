#!/usr/bin/env bash
# The command line as a user times it: whole processes on one core (taskset
# -c 0), the best of N runs each, isoz encode and decode -> binary PLY beside
# Draco decoding the same surface (isoz's decoded mesh, triangulated, at
# -qp 12 -cl 10) to PLY. Startup, file reading and writing are all counted.
#
#   benchmarks/cli_speed.sh [BUILD_DIR] [DATA_DIR] [--runs=N] [--only=NAME]
#
# Models: bonsai, engine, horse, sphere (models.tsv options) and the bunny
# level set. Prints a table and writes benchmarks/out/cli_speed.csv.
# About 3 minutes with the default 5 runs.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
data="$repo/../shared/data"
runs=5
only=""
option() {
  case "$1" in
    --runs=*) runs="${1#--runs=}" ;;
    --only=*) only="${1#--only=}" ;;
    *) return 1 ;;
  esac
}
# shellcheck source=benchmarks/script_args.sh
. "$here/script_args.sh"
parseArgs "$@"
isoz="$build/apps/isoz/isoz"
[ -x "$isoz" ] || { echo "cli_speed.sh: $isoz not built" >&2; exit 2; }
command -v draco_decoder > /dev/null || { echo "cli_speed.sh: needs draco (apt-get install draco)" >&2; exit 2; }
out="$here/out/cli_speed"
mkdir -p "$out"
csv="$here/out/cli_speed.csv"
echo "model,vertices,step,best_wall_s,median_wall_s,peak_mib,bytes" > "$csv"

# best NAME STEP PRODUCT -- COMMAND...: N pinned runs; prints "best median peak".
best() {
  local walls=() peak=0 wall rss
  shift 4
  for ((i = 0; i < runs; i++)); do
    /usr/bin/time -f "%e %M" -o "$out/time.txt" taskset -c 0 "$@" > "$out/last.log" 2>&1 || {
      echo "cli_speed.sh: failed: $*" >&2; cat "$out/last.log" >&2; exit 1; }
    read -r wall rss < "$out/time.txt"
    walls+=("$wall")
    [ "$rss" -gt "$peak" ] && peak=$rss
  done
  printf '%s\n' "${walls[@]}" | sort -g | awk -v p="$peak" '{ w[NR] = $1 } END {
    printf "%.3f %.3f %.0f\n", w[1], w[int((NR + 1) / 2)], p / 1024 }'
}

printf "%-8s %9s  %-28s %-28s %-28s %s\n" model V "isoz encode (s, MiB)" "isoz decode -> ply" "Draco decode -> ply" "decode isoz / Draco"
models=$(awk -F'\t' '!/^#/ && ($1=="bonsai"||$1=="engine"||$1=="horse"||$1=="sphere") { print $1 "\t" $2 "\t" $3 }' "$here/models.tsv")
models+=$'\n'"bunny_ls"$'\t'"vdb/bunny_watertight_ls_256.vdb"$'\t'""
while IFS=$'\t' read -r name file opts; do
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  stream="$out/$name.isoz"
  # shellcheck disable=SC2086
  read -r eb em ep < <(best "$name" encode "$stream" -- "$isoz" encode "$data/$file" $opts -o "$stream" -q)
  read -r db dm dp < <(best "$name" decode "$out/$name.ply" -- "$isoz" decode "$stream" -o "$out/$name.ply" -q)
  "$isoz" decode "$stream" -o "$out/$name.tri.ply" --triangulate -q
  draco_encoder -i "$out/$name.tri.ply" -o "$out/$name.drc" -qp 12 -cl 10 > /dev/null
  read -r xb xm xp < <(best "$name" draco "$out/$name.drc.ply" -- draco_decoder -i "$out/$name.drc" -o "$out/$name.drc.ply")
  v=$("$isoz" info "$stream" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["vertices"])')
  {
    echo "$name,$v,isoz encode,$eb,$em,$ep,$(stat -c %s "$stream")"
    echo "$name,$v,isoz decode -> ply,$db,$dm,$dp,$(stat -c %s "$out/$name.ply")"
    echo "$name,$v,draco decode -> ply (-qp 12),$xb,$xm,$xp,$(stat -c %s "$out/$name.drc")"
  } >> "$csv"
  printf "%-8s %9s  %-28s %-28s %-28s %.2f\n" "$name" "$v" "$eb ($em median), $ep" "$db ($dm median), $dp" \
    "$xb ($xm median), $xp" "$(awk -v a="$db" -v b="$xb" 'BEGIN { print a / b }')"
  rm -f "$out/$name.tri.ply" "$out/$name.ply" "$out/$name.drc.ply"
done <<< "$models"
echo "best of $runs pinned runs each, wall seconds (median in brackets), peak MiB; wrote $csv"
