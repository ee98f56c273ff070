#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DISOZ_SANITIZE=ON, clang) in its own folder and runs the unit tests there.
#
#   tests/sanitize.sh [BUILD_DIR]     (default: build-sanitize)
#
# Skipped, because under the sanitizers they take minutes each and exercise
# the same code as the smaller data tests that do run: the prefix tests of the
# large volumes (bonsai, engine, stent, lidc2, embryo, frog, liver) and of the
# three large level sets (vdb/cube, armadillo, bunny), and the whole-bonsai
# Dual Contouring test.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-sanitize}
CXX=${CXX:-clang++} cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOZ_SANITIZE=ON \
  -DISOZ_BUILD_BENCHMARKS=OFF
cmake --build "$dir" -j2
# Leaks are reported too; undefined behaviour aborts (-fno-sanitize-recover).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
slow='prefixes of volumes/(bonsai|engine|stent|lidc2|embryo|frog|liver)|prefixes of vdb/(cube|armadillo|bunny)|the whole bonsai'
ctest --test-dir "$dir" -j2 --output-on-failure -E "$slow"
