#!/usr/bin/env bash
# decode -o x.vdb (the level-set output) of two builds, paired: for each
# thread count, OpenVDB reading the original .vdb whole (isoz_bench_vdb_mesh
# read), then the base build's and this build's decode -> .vdb, one after
# the other, so both see the same machine load. Prints wall time, CPU time
# (user + sys) and peak memory (max RSS) of each whole process from
# /usr/bin/time, and the CPU ratio this / base. On a loaded machine compare
# CPU and the paired ratios, not wall times.
#
#   benchmarks/vdb_output.sh BASE_BUILD [BUILD] [INPUT.vdb] [REPEATS] [THREADS] [DECODE_OPTIONS]
#
# THREADS: the thread counts to run, quoted ("1 2", the default; "2" for the
# 2048^3 sphere, whose one-thread runs take minutes).
# DECODE_OPTIONS: more options for both decodes, quoted: a prefix
# ("--fraction 0.05", "--level 7") or a region ("--bbox 0,0,0,200,200,200").
# OUT=DIR: where the stream and the outputs go (default benchmarks/out/vdb_output).
# INPUT.vdb defaults to benchmarks/out/scale/dragon1024.vdb (benchmarks/scale.sh
# makes it); it is encoded once with this build (benchmarks/out/vdb_output/).
# One thread = the process pinned to one core (taskset -c 0).
# Needs: both builds' isoz_cli, this build's isoz_bench_vdb_mesh, /usr/bin/time.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
[ $# -ge 1 ] || { sed -n '2,23p' "$0" >&2; exit 2; }
base="$1"
build="${2:-$repo/build}"
input="${3:-$here/out/scale/dragon1024.vdb}"
repeats="${4:-2}"
threadCounts="${5:-1 2}"
read -r -a decodeOptions <<< "${6:-}"
for t in "$base/apps/isoz/isoz" "$build/apps/isoz/isoz" "$build/benchmarks/isoz_bench_vdb_mesh"; do
  [ -x "$t" ] || { echo "vdb_output.sh: $t not built" >&2; exit 2; }
done
[ -s "$input" ] || { echo "vdb_output.sh: no $input (benchmarks/scale.sh makes it)" >&2; exit 2; }
out="${OUT:-$here/out/vdb_output}"
mkdir -p "$out"
name="$(basename "$input" .vdb)"
stream="$out/$name.isoz"
[ -s "$stream" ] || "$build/apps/isoz/isoz" encode "$input" -o "$stream" -q > /dev/null

# run LABEL THREADS COMMAND...: one timed process; sets cpu.
run() {
  local label="$1" threads="$2"
  shift 2
  local pin=()
  [ "$threads" = 1 ] && pin=(taskset -c 0)
  /usr/bin/time -f "%e %U %S %M" -o "$out/time.txt" "${pin[@]}" "$@" > "$out/last.log" 2>&1 || {
    echo "vdb_output.sh: failed: $*" >&2; cat "$out/last.log" >&2; exit 1; }
  local wall user sys rss
  read -r wall user sys rss < "$out/time.txt"
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  printf "  %-22s %s thread(s)  wall %7.2f s  cpu %7.2f s  peak %6.0f MiB\n" "$label" "$threads" "$wall" "$cpu" \
    "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')"
}

echo "== $name ${decodeOptions[*]}: $(stat -L -c %s "$input") B .vdb, $(stat -c %s "$stream") B .isoz; load average $(cut -d' ' -f1-3 /proc/loadavg)"
for threads in $threadCounts; do
  for ((k = 1; k <= repeats; ++k)); do
    run "OpenVDB reads the .vdb" "$threads" "$build/benchmarks/isoz_bench_vdb_mesh" read "$input"
    run "base decode -> .vdb" "$threads" "$base/apps/isoz/isoz" decode "$stream" -o "$out/base.vdb" --threads "$threads" \
      "${decodeOptions[@]}" -q
    baseCpu=$cpu
    run "this decode -> .vdb" "$threads" "$build/apps/isoz/isoz" decode "$stream" -o "$out/this.vdb" --threads "$threads" \
      "${decodeOptions[@]}" -q
    printf "  %-22s %s thread(s)  cpu this / base %.2f\n" "" "$threads" "$(awk -v a="$cpu" -v b="$baseCpu" 'BEGIN { print a / b }')"
  done
done
