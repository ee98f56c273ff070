#!/usr/bin/env bash
# Inter against intra coding of time sequences at equal distortion: BD-rate
# over an --error sweep (distortion = symmetric surface distance of each
# decoded frame to volumeToMesh of the frame's grid), decode and encode time
# ratios. See sequence_bdrate.py for what is measured.
#
#   benchmarks/sequence_bdrate.sh [BUILD_DIR] [--frames=N] [--resolution=R] [--only=NAME] [--errors=E1,E2,...]
#
# Sequences (made by isoz_make_sequence into BUILD_DIR/seq/ unless there):
# enright<R>_p60, _p240, _p600 (Enright's test at 60, 240 and 600 frames a
# period, first N frames) and liquid<R> (frames 16..16+N-1, where the drops
# meet the pool; only those are made, the same as the first frames of the
# generator's 240). Default N = 16, R = 256, --errors=0.2,0.1,0.05,0.025,0.0125.
# Tables: benchmarks/out/sequence_bdrate.csv (every point) and
# sequence_bdrate_summary.csv (one row a sequence), printed as markdown at the
# end. About 10-20 minutes a sequence on 2 shared cores at 256^3, after its
# frames exist (Enright 16 frames: 3-10 min; the liquid ~10 s a frame on a
# quiet machine).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
frames=16
res=256
only=""
errors=""
for a in "$@"; do
  case "$a" in
    --frames=*) frames="${a#--frames=}" ;;
    --resolution=*) res="${a#--resolution=}" ;;
    --only=*) only="${a#--only=}" ;;
    --errors=*) errors="${a#--errors=}" ;;
    *) build="$a" ;;
  esac
done
make="$build/benchmarks/isoz_make_sequence"
seq="$build/seq"
mkdir -p "$seq"
for name in "enright${res}_p60" "enright${res}_p240" "enright${res}_p600" "liquid${res}"; do
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  dir="$seq/$name"
  need=$frames start=0
  case "$name" in
    enright*) period="${name##*_p}" args=(enright --frames "$frames" --frames-per-period "$period") ;;
    liquid*) start=16 need=$((16 + frames)) args=(liquid --frames "$need") ;;
  esac
  if [ "$(ls "$dir"/frame_*.vdb 2>/dev/null | wc -l)" -lt "$need" ] || [ ! -f "$dir/motion.tsv" ]; then
    "$make" "${args[@]}" --resolution "$res" -o "$dir" --quiet
  fi
  opts=(--frames "$frames" --start "$start" --build "$build")
  [ -n "$errors" ] && opts+=(--errors "$errors")
  /usr/bin/python3 "$here/sequence_bdrate.py" "$dir" "${opts[@]}"
done
/usr/bin/python3 "$here/sequence_bdrate.py" --table
