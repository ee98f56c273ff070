#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DISOZ_SANITIZE=ON, clang) in its own folder and runs the unit tests there.
# .ci/run calls it after the normal test run.
#
#   tests/sanitize.sh [BUILD_DIR]     (default: build-sanitize)
#
# Built: the libraries, the CLI and the test programs; no benchmarks, and no
# Python module (ISOZ_BUILD_PYTHON=OFF): Debian's python3 is not built with
# ASan, so the module would need the ASan runtime LD_PRELOADed into the
# interpreter, and tests/python only drives the same libraries again.
#
# Skipped (-E below):
# - isoz_package_consumers: it builds two small consumer projects against the
#   installed package without -fsanitize, and they do not link against the
#   instrumented static libraries (undefined __asan_* symbols).
# - Slow data tests: under the sanitizers they take minutes each and exercise
#   the same code as the smaller data tests that do run: the prefix tests of
#   the large volumes (bonsai, engine, stent, lidc2, embryo, frog, liver), of
#   the three large level sets (vdb/cube, armadillo, bunny), of the small
#   shipped volumes (7 volumes, ~5 min) and of the other shipped meshes at 48
#   (9 meshes, ~2.5 min), and the whole-bonsai Dual Contouring test. Kept: the
#   prefix tests of vdb/sphere, eight, the head MR volume and three meshes, and
#   every byte of a small real stream.
# - the builds of other configurations (isoz_decoder_only_build, and the web
#   tests, which build the WebAssembly decoder): the sanitizers would not reach
#   into those builds, which the normal run tests already.
# - the two tests of hostile .vdb files ("hostile .vdb"): the limited read
#   cannot bound memory under AddressSanitizer (which reserves terabytes of
#   address space, so RLIMIT_AS is not set there) and these files make
#   OpenVDB allocate gigabytes; and UBSan stops the child at the invalid bool
#   one of them loads, which the CLI test expects to hit the CPU limit.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-sanitize}
start=$SECONDS
CXX=${CXX:-clang++} cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOZ_SANITIZE=ON \
  -DISOZ_BUILD_BENCHMARKS=OFF -DISOZ_BUILD_PYTHON=OFF
cmake --build "$dir" -j2
built=$SECONDS
# Leaks are reported too; undefined behaviour aborts (-fno-sanitize-recover).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
slow='prefixes of volumes/(bonsai|engine|stent|lidc2|embryo|frog|liver)|prefixes of vdb/(cube|armadillo|bunny)'
slow+='|prefixes of the small shipped volumes|prefixes of the other shipped meshes|the whole bonsai'
ctest --test-dir "$dir" -j2 --output-on-failure -E "$slow|isoz_package_consumers|hostile .vdb|isoz_decoder_only_build|isoz_web_|isoz_wasm_"
echo "sanitize.sh: build $((built - start)) s, tests $((SECONDS - built)) s"
