#!/usr/bin/env bash
# isoz encode and decode -> binary PLY of two builds, paired: for each input,
# thread count and repeat, the base build's process and this build's run one
# after the other (the order alternating), so both see the same machine load.
# Prints the median wall time and CPU time (user + sys, /usr/bin/time) of
# each whole process and the ratios this / base; checks that both builds
# write the same stream bytes. On a loaded machine compare CPU and the
# paired ratios, not wall times. Give an even REPEATS: the second process of
# a pair ran up to a tenth faster here (caches), so each build must run
# second as often as first.
#
#   benchmarks/paired_codec.sh BASE_BUILD [BUILD] [REPEATS] [DATA_DIR]
#
# Inputs: the bonsai CT (one brick) and benchmarks/out/scale/dragon1024.vdb
# (a bricked level set; benchmarks/scale.sh makes it). One thread = the
# process pinned to one core (taskset -c 0). Writes benchmarks/out/paired_codec.csv.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
[ $# -ge 1 ] || { sed -n '2,16p' "$0" >&2; exit 2; }
base="$1"
build="${2:-$repo/build}"
repeats="${3:-4}"
data="${4:-$repo/../shared/data}"
for t in "$base/apps/isoz/isoz" "$build/apps/isoz/isoz"; do
  [ -x "$t" ] || { echo "paired_codec.sh: $t not built" >&2; exit 2; }
done
dragon="$here/out/scale/dragon1024.vdb"
[ -s "$dragon" ] || { echo "paired_codec.sh: no $dragon (benchmarks/scale.sh makes it)" >&2; exit 2; }
out="$here/out/paired_codec"
mkdir -p "$out"
csv="$here/out/paired_codec.csv"
echo "input,step,threads,build,wall_s,cpu_s,peak_mib" > "$csv"

# run INPUT STEP THREADS LABEL COMMAND...: one timed process, a line in the csv.
run() {
  local input="$1" step="$2" threads="$3" label="$4"
  shift 4
  local pin=()
  [ "$threads" = 1 ] && pin=(taskset -c 0)
  /usr/bin/time -f "%e %U %S %M" -o "$out/time.txt" "${pin[@]}" "$@" > "$out/last.log" 2>&1 || {
    echo "paired_codec.sh: failed: $*" >&2; cat "$out/last.log" >&2; exit 1; }
  read -r wall user sys rss < "$out/time.txt"
  awk -v i="$input" -v s="$step" -v t="$threads" -v b="$label" -v w="$wall" -v u="$user" -v y="$sys" -v r="$rss" \
    'BEGIN { printf "%s,%s,%s,%s,%s,%.2f,%.0f\n", i, s, t, b, w, u + y, r / 1024 }' >> "$csv"
}

inputs=("bonsai|$data/volumes/bonsai_256x256x256_uint8.raw.gz|--iso 60" "dragon1024|$dragon|")
for entry in "${inputs[@]}"; do
  IFS='|' read -r name file opts <<<"$entry"
  for threads in 1 2; do
    echo "$name, $threads thread(s) ..." >&2
    for ((r = 0; r < repeats; r++)); do
      order=(base this)
      [ $((r % 2)) = 1 ] && order=(this base)
      for who in "${order[@]}"; do
        isoz="$build/apps/isoz/isoz"
        [ "$who" = base ] && isoz="$base/apps/isoz/isoz"
        # shellcheck disable=SC2086
        run "$name" encode "$threads" "$who" "$isoz" encode "$file" $opts --threads "$threads" -q -o "$out/$name.$who.isoz"
      done
      cmp -s "$out/$name.base.isoz" "$out/$name.this.isoz" || {
        echo "paired_codec.sh: $name: the two builds wrote different streams" >&2; exit 1; }
      for who in "${order[@]}"; do
        isoz="$build/apps/isoz/isoz"
        [ "$who" = base ] && isoz="$base/apps/isoz/isoz"
        run "$name" decode "$threads" "$who" "$isoz" decode "$out/$name.base.isoz" --threads "$threads" -q \
          -o "$out/$name.$who.ply"
      done
      cmp -s "$out/$name.base.ply" "$out/$name.this.ply" || {
        echo "paired_codec.sh: $name: the two builds decoded different meshes" >&2; exit 1; }
    done
  done
done

# Medians per input, step, threads and build; ratios this / base.
python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
keys = sorted({(r["input"], r["step"], r["threads"]) for r in rows}, key=lambda k: (k[0], k[1], int(k[2])))
print(f"{'input':<11} {'step':<7} {'thr':>3}  {'base wall s':>11} {'this wall s':>11} {'ratio':>6}  "
      f"{'base cpu s':>10} {'this cpu s':>10} {'ratio':>6}  {'peak MiB base/this':>18}")
for k in keys:
    m = {}
    for b in ("base", "this"):
        sel = [r for r in rows if (r["input"], r["step"], r["threads"]) == k and r["build"] == b]
        m[b] = tuple(statistics.median(float(r[f]) for r in sel) for f in ("wall_s", "cpu_s", "peak_mib"))
    (bw, bc, bp), (tw, tc, tp) = m["base"], m["this"]
    print(f"{k[0]:<11} {k[1]:<7} {k[2]:>3}  {bw:>11.2f} {tw:>11.2f} {tw / bw:>6.3f}  "
          f"{bc:>10.2f} {tc:>10.2f} {tc / bc:>6.3f}  {bp:>8.0f} / {tp:<8.0f}")
PY
