#!/usr/bin/env bash
# Bytes of one isoz build against another on the shared models (and any
# extra inputs), at the default settings: how much a format change costs.
# Used for format 2 (bricks) against format 1:
#
#   git worktree add /tmp/isoz-f1 <last format-1 commit> && cmake ... && ninja -C /tmp/isoz-f1/build isoz_cli
#   benchmarks/format_rate.sh /tmp/isoz-f1/build/apps/isoz/isoz build/apps/isoz/isoz [DATA_DIR] [-- EXTRA_INPUT[:options] ...]
#
# Prints per model the total bytes of each, the difference in %, and the
# brick count of the second; the last row is the mean difference.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
old="$1"
new="$2"
shift 2
data="$repo/../shared/data"
if [ $# -gt 0 ] && [ "$1" != "--" ]; then data="$1"; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rows=()
while IFS=$'\t' read -r name file opts rest; do rows+=("$name|$data/$file|$opts"); done < <(grep -v '^#' "$here/models.tsv")
for extra in "$@"; do
  opts=""
  [[ "$extra" == *:* ]] && opts="${extra#*:}"
  rows+=("$(basename "${extra%%:*}")|${extra%%:*}|$opts")
done
printf "%-14s %12s %12s %8s %7s\n" model "old B" "new B" "diff" bricks
sum=0
n=0
for row in "${rows[@]}"; do
  IFS='|' read -r name file opts <<< "$row"
  # shellcheck disable=SC2086
  "$old" encode "$file" $opts -q -o "$tmp/old.isoz" > /dev/null
  # shellcheck disable=SC2086
  "$new" encode "$file" $opts -q -o "$tmp/new.isoz" > /dev/null
  a=$(stat -c %s "$tmp/old.isoz")
  b=$(stat -c %s "$tmp/new.isoz")
  bricks=$("$new" info "$tmp/new.isoz" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin).get("bricks", "-"))')
  d=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%+.3f", 100 * (b - a) / a }')
  printf "%-14s %12d %12d %7s%% %7s\n" "$name" "$a" "$b" "$d" "$bricks"
  sum=$(awk -v s="$sum" -v d="$d" 'BEGIN { print s + d }')
  n=$((n + 1))
done
awk -v s="$sum" -v n="$n" 'BEGIN { printf "%-14s %12s %12s %+7.3f%%\n", "mean", "", "", s / n }'
