#!/usr/bin/env bash
# Decode speed of sequences, two builds paired (issue 33's target: a
# sequence's inter frames decode no slower than the same frames as intra
# streams). For each sequence: encodes inter (--key-interval 100000) and
# intra (--key-interval 1) streams with both builds and checks that they are
# byte for byte the same; then PAIRS pairs of whole-process decodes
# (`isoz decode S --all --threads 1`, pinned to one core with taskset -c 0,
# user + system seconds by /usr/bin/time), base and this build one after the other,
# the order alternating. Prints each run, then the medians, this / base,
# and inter / intra of each build.
#
#   benchmarks/sequence_decode_pairs.sh BASE_BUILD [BUILD] [PAIRS] [SEQDATA]
#
# SEQDATA (default build/seq, where sequence_bdrate.sh makes them) holds the frames isoz_make_sequence wrote:
# enright256_p240 (all its frames) and liquid256 (frames 16-23). --error 0.025. LIQUID=DIR takes
# the liquid's frames 16-23 from DIR instead (e.g. the closed-tank liquid's liquid256 folder).
# Times are whole-process CPU, user + system seconds.
# Streams and decoded meshes go to benchmarks/out/sequence_decode_pairs. The
# streams are kept there (cache/), named by the sha256 of the isoz binary that
# wrote them, of the frames (names and bytes) and of the encode arguments: a
# rerun with the same builds and frames only decodes (and still compares the
# builds' bytes); a rebuilt isoz or other frames encode again (delete cache/
# to free the space of old builds' streams).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
[ $# -ge 1 ] || { sed -n '2,23p' "$0" >&2; exit 2; }
base="$1/apps/isoz/isoz"
this="${2:-$repo/build}/apps/isoz/isoz"
pairs="${3:-6}"
seqdata="${4:-$repo/build/seq}"
for t in "$base" "$this"; do [ -x "$t" ] || { echo "sequence_decode_pairs.sh: $t not built" >&2; exit 2; }; done
out="$here/out/sequence_decode_pairs"
mkdir -p "$out"

cache="$out/cache"
mkdir -p "$cache"
identity() { sha256sum "$@" | sha256sum | cut -c1-16; }
base_id=$(identity "$base")
this_id=$(identity "$this")

# The stream of frames $5... encoded by isoz $1 (identity $2; $3 the frames'
# identity) with the arguments $4, from the cache if it is there: prints its path.
encoded() {
  local isoz="$1" args="$4" s
  s="$cache/$2_$3_$(printf '%s' "$args" | sha256sum | cut -c1-16).isozs"
  shift 4
  if [ -s "$s" ]; then
    echo "  cached: $(basename "$s")" >&2
  else
    # shellcheck disable=SC2086 # $args: several words
    "$isoz" encode --sequence "$@" $args -q -o "$s.part.isozs" >/dev/null ||
      { echo "sequence_decode_pairs.sh: $isoz encode failed" >&2; return 1; }
    mv "$s.part.isozs" "$s" || return 1
  fi
  echo "$s"
}

median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# user + system seconds of one decode of stream $2 by isoz $1
user_s() {
  { /usr/bin/time -f "%U %S" taskset -c 0 "$1" decode "$2" --all --threads 1 -q -o "$out/mesh/" >/dev/null; } 2>&1 |
    tail -1 | awk '{print $1 + $2}'
}

run_sequence() {
  local name="$1" frames
  shift
  frames=$(identity "$@")
  local -A stream
  for kind in inter intra; do
    local k=100000 b t
    [ "$kind" = intra ] && k=1
    b=$(encoded "$base" "$base_id" "$frames" "--error 0.025 --key-interval $k" "$@")
    t=$(encoded "$this" "$this_id" "$frames" "--error 0.025 --key-interval $k" "$@")
    cmp "$b" "$t" || { echo "sequence_decode_pairs.sh: $name $kind: the builds write different bytes" >&2; exit 1; }
    stream[$kind]="$b"
  done
  local csv="$out/$name.csv"
  echo "stream,build,cpu_s" > "$csv"
  for ((r = 0; r < pairs; ++r)); do
    for kind in inter intra; do
      local s="${stream[$kind]}" b t
      if ((r % 2 == 0)); then b=$(user_s "$base" "$s"); t=$(user_s "$this" "$s");
      else t=$(user_s "$this" "$s"); b=$(user_s "$base" "$s"); fi
      echo "$kind,base,$b" >> "$csv"
      echo "$kind,this,$t" >> "$csv"
      echo "$name $kind pair $((r + 1)): base $b s, this $t s (user + sys)"
    done
  done
  local m=()
  for kind in inter intra; do
    for build in base this; do
      m+=("$(grep "^$kind,$build," "$csv" | cut -d, -f3 | median)")
    done
  done
  awk -v n="$name" -v ib="${m[0]}" -v it="${m[1]}" -v ab="${m[2]}" -v at="${m[3]}" 'BEGIN {
    printf "%s medians: inter base %.3f s, this %.3f s (this/base %.2fx); intra base %.3f s, this %.3f s (%.2fx)\n",
           n, ib, it, it / ib, ab, at, at / ab
    printf "%s inter/intra: base %.2fx, this %.2fx\n", n, ib / ab, it / at }'
}

run_sequence enright240 "$seqdata"/enright256_p240/frame_*.vdb
run_sequence liquid16-23 "${LIQUID:-$seqdata/liquid256}"/frame_00{16..23}.vdb
