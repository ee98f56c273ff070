#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake -DISOZ_FUZZ=ON: ASan + UBSan, CRCs not
# checked) and runs one of them for a while on its seed corpus.
#
#   tests/fuzz/run.sh TARGET SECONDS [JOBS]    (JOBS parallel fuzzing processes, default 1)
#
# TARGET: fuzz_decode, fuzz_decode_prefix, fuzz_stream_decoder, fuzz_sequence, fuzz_headers,
# fuzz_raw_volume, fuzz_mesh, fuzz_vdb. The build is in build-fuzz/ (ISOZ_FUZZ_BUILD to move
# it). ISOZ_FUZZ_ASAN=OFF builds without AddressSanitizer (UBSan only, in
# build-fuzz-ub/): several times the executions a second, for long runs.
# Inputs are at most ISOZ_FUZZ_MAX_LEN bytes (default 2048 for the stream
# decoders, whose cost grows with the surface a stream decodes to, 4096 for
# fuzz_sequence, whose seeds are three-frame sequences of 0.4-1.3 kB, and for
# fuzz_headers, which decodes nothing but reads the same files, 16384
# for the input parsers); longer seeds are cut, which makes them prefixes.
# The growing corpus in build-fuzz/corpus/TARGET starts from the seeds in
# tests/fuzz/corpus/TARGET (kept in the repository); crashes, timeouts and
# out-of-memory inputs go to build-fuzz/findings/TARGET/. Replay one with
#   build-fuzz/tests/fuzz/TARGET FILE
# The last lines printed are libFuzzer's totals: executions ("Done N runs")
# and what it found.
set -euo pipefail
cd "$(dirname "$0")/../.."
target=${1:?usage: tests/fuzz/run.sh TARGET SECONDS [JOBS]}
seconds=${2:?usage: tests/fuzz/run.sh TARGET SECONDS [JOBS]}
jobs=${3:-1}
asan=${ISOZ_FUZZ_ASAN:-ON}
if [ "$asan" = "OFF" ]; then dir=${ISOZ_FUZZ_BUILD:-build-fuzz-ub}; else dir=${ISOZ_FUZZ_BUILD:-build-fuzz}; fi
case "$target" in
  fuzz_decode*|fuzz_stream_decoder) max_len=${ISOZ_FUZZ_MAX_LEN:-2048} ;;
  fuzz_sequence|fuzz_headers) max_len=${ISOZ_FUZZ_MAX_LEN:-4096} ;;
  *) max_len=${ISOZ_FUZZ_MAX_LEN:-16384} ;;
esac
[ -d "tests/fuzz/corpus/$target" ] || { echo "run.sh: no seed corpus tests/fuzz/corpus/$target" >&2; exit 2; }
CXX=${CXX:-clang++} cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOZ_FUZZ=ON -DISOZ_FUZZ_ASAN="$asan" \
  -DISOZ_BUILD_TESTS=OFF -DISOZ_BUILD_BENCHMARKS=OFF -DISOZ_BUILD_PYTHON=OFF -DISOZ_REQUIRE_SHARED_DATA=OFF >/dev/null
cmake --build "$dir" -j"${ISOZ_FUZZ_BUILD_JOBS:-2}" --target "$target"
corpus="$dir/corpus/$target"
findings="$dir/findings/$target"
mkdir -p "$corpus" "$findings"
cp -n "tests/fuzz/corpus/$target"/* "$corpus"/ 2>/dev/null || true
# allocator_may_return_null: an absurd allocation throws std::bad_alloc, as
# in a normal build, instead of aborting. OpenVDB's reader allocates the
# sizes a .vdb file states (fuzz_vdb found one of 140 TB), and isoz turns the
# exception into one error line; a size that fits still counts against
# -rss_limit_mb.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# -timeout: an input decoding for over 10 s is a finding (the decoder's time
# is bounded by its limits); -rss_limit_mb likewise for memory.
args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1
      -artifact_prefix="$findings/")
# ISOZ_FUZZ_ARGS: more libFuzzer flags, e.g. "-fork=1 -ignore_ooms=1" to go
# on past findings in a third-party parser (fuzz_vdb: OpenVDB's reader).
read -r -a extra <<<"${ISOZ_FUZZ_ARGS:-}"
args+=("${extra[@]}")
if [ "$jobs" -gt 1 ]; then
  args+=(-jobs="$jobs" -workers="$jobs")
fi
"$dir/tests/fuzz/$target" "${args[@]}" "$corpus"
