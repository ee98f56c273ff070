#!/usr/bin/env bash
# Inter against intra coding of time sequences at equal distortion: BD-rate
# over an --error sweep (distortion = symmetric surface distance of each
# decoded frame to volumeToMesh of the frame's grid), decode and encode time
# ratios. See sequence_bdrate.py for what is measured.
#
#   benchmarks/sequence_bdrate.sh [BUILD_DIR] [--frames=N] [--resolution=R] [--only=NAME] [--errors=E1,E2,...]
#                                 [--seq=DIR] [--reference-supersample=K]
#
# The README's rows (the frames made once in a shared folder SEQ), then the same
# decoded frames against the 4x supersampled reference (its column):
#   benchmarks/sequence_bdrate.sh build --seq=SEQ
#   benchmarks/sequence_bdrate.sh build --seq=SEQ --reference-supersample=4
#   benchmarks/sequence_bdrate.sh build --seq=SEQ --resolution=512 --only=enright512_p240 --frames=8
#
# Sequences (made by isoz_make_sequence into DIR, default BUILD_DIR/seq/, unless
# there; the scratch files always go to BUILD_DIR/seq/NAME.bdrate):
# enright<R>_p60, _p240, _p600 (Enright's test at 60, 240 and 600 frames a
# period, first N frames) and liquid<R> (frames 16..16+N-1, where the drops
# meet the pool; only those are made, the same as the first frames of the
# generator's 240). Default N = 16 (8 for the liquid), R = 256,
# --errors=0.1,0.05,0.025,0.0125: the README's rows. (Notes before 2026-12-25
# ran Enright 600 on 8 frames and 0.2-0.0125, or 0.2-0.025 on 8 frames: pass
# --frames and --errors to redo them.) --reference-supersample=K measures the
# frames a previous run decoded (same work folder) against the K-times
# supersampled reference (sequence_bdrate.py --reuse-decoded).
# Tables: benchmarks/out/sequence_bdrate.csv (every point) and
# sequence_bdrate_summary.csv (one row a sequence), printed as markdown at the
# end. About 10-20 minutes a sequence on 2 shared cores at 256^3, after its
# frames exist (Enright 16 frames: 3-10 min; the liquid ~10 s a frame on a
# quiet machine).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
frames=""
res=256
seq=
only=""
errors="0.1,0.05,0.025,0.0125"
supersample=""
for a in "$@"; do
  case "$a" in
    --frames=*) frames="${a#--frames=}" ;;
    --resolution=*) res="${a#--resolution=}" ;;
    --only=*) only="${a#--only=}" ;;
    --errors=*) errors="${a#--errors=}" ;;
    --seq=*) seq="${a#--seq=}" ;;
    --reference-supersample=*) supersample="${a#--reference-supersample=}" ;;
    *) build="$a" ;;
  esac
done
make="$build/benchmarks/isoz_make_sequence"
[ -n "$seq" ] || seq="$build/seq"
mkdir -p "$seq" "$build/seq"
for name in "enright${res}_p60" "enright${res}_p240" "enright${res}_p600" "liquid${res}"; do
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  dir="$seq/$name"
  n=$frames e=$errors
  case "$name" in
    liquid*) [ -n "$n" ] || n=8 ;;
  esac
  [ -n "$n" ] || n=16
  need=$n start=0
  case "$name" in
    enright*) period="${name##*_p}" args=(enright --frames "$n" --frames-per-period "$period") ;;
    liquid*) start=16 need=$((16 + n)) args=(liquid --frames "$need") ;;
  esac
  if [ "$(ls "$dir"/frame_*.vdb 2>/dev/null | wc -l)" -lt "$need" ] || [ ! -f "$dir/motion.tsv" ]; then
    "$make" "${args[@]}" --resolution "$res" -o "$dir" --quiet
  fi
  label="$name"
  [ "$start" -gt 0 ] && label="${name}_from$start"  # sequence_bdrate.py's default name
  opts=(--frames "$n" --start "$start" --build "$build" --work "$build/seq/$label.bdrate")
  opts+=(--errors "$e")
  [ -n "$supersample" ] && opts+=(--reference-supersample "$supersample" --reuse-decoded)
  /usr/bin/python3 "$here/sequence_bdrate.py" "$dir" "${opts[@]}"
done
/usr/bin/python3 "$here/sequence_bdrate.py" --table
