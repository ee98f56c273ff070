#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DISOZ_SANITIZE=ON, clang) in its own folder and runs the unit tests there.
# .ci/run calls it after the normal test run.
#
#   tests/sanitize.sh [BUILD_DIR]     (default: build-sanitize)
#
# Built: the libraries, the CLI, the test programs and the Python module; no
# benchmarks.
#
# Run: every ctest of the normal build (docs/USAGE.md, "Build and tests") except those below,
# among them the fuzz corpus replay (isoz_fuzz_replay_tests: every file of
# tests/fuzz/corpus), the golden streams, and the Python module's tests as
# isoz_python_module_asan: a subset of tests/python/test_module.py (numpy
# volumes of every sample type, strided and negative-stride views, meshes,
# decodes, hostile streams) in Debian's python3 with the ASan runtime
# LD_PRELOADed and detect_leaks=0 (tests/python/tests.cmake).
#
# Skipped (-E below):
# - isoz_package_consumers: it builds two small consumer projects against the
#   installed package without -fsanitize, and they do not link against the
#   instrumented static libraries (undefined __asan_* symbols).
# - isoz_python_dask and isoz_python_readme (not registered in this build):
#   Dask worker processes and the README's examples drive the same module
#   code as the subset above.
# - Slow data tests: under the sanitizers they take minutes each and exercise
#   the same code as the smaller data tests that do run: the prefix tests of
#   the large volumes (bonsai, engine, stent, lidc2, embryo, frog, liver), of
#   the three large level sets (vdb/cube, armadillo, bunny), of the small
#   shipped volumes (7 volumes, ~5 min) and of the other shipped meshes at 48
#   (9 meshes, ~2.5 min), and the whole-bonsai Dual Contouring test. Kept: the
#   prefix tests of vdb/sphere, eight, the head MR volume and three meshes,
#   every byte of a small real stream, and the small cases that stand for the
#   skipped ones ("prefixes of a gzipped PLY with holes, an OBJ, an open mesh
#   and an int16 volume, small"; a .vdb level set and float32, int16 and uint8
#   volumes against OpenVDB's mesher, "decoded level sets and volumes against
#   OpenVDB's mesh of the same grid, both ways"; the strided VolumeView reader
#   of every sample type, negative strides included, "a strided VolumeView").
#   And the level sets of a torus's and the bunny's prefixes against
#   OpenVDB's band (brute-force distances and parities over 180 k triangles);
#   the sphere's prefixes and --bbox, "a prefix's and a region's level set",
#   run the same code.
# - the builds of other configurations (isoz_decoder_only_build, and the web
#   tests, which build the WebAssembly decoder): the sanitizers would not reach
#   into those builds, which the normal run tests already.
# - the two tests of hostile .vdb files ("hostile .vdb"): the limited read
#   cannot bound memory under AddressSanitizer (which reserves terabytes of
#   address space, so RLIMIT_AS is not set there) and these files make
#   OpenVDB allocate gigabytes; and UBSan stops the child at the invalid bool
#   one of them loads, which the CLI test expects to hit the CPU limit. Kept:
#   that file alone ("a .vdb on which OpenVDB's reader loops"), which needs
#   no memory, and the 140 TB Blosc chunk, which ASan's allocator refuses.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-sanitize}
start=$SECONDS
CXX=${CXX:-clang++} cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOZ_SANITIZE=ON \
  -DISOZ_BUILD_BENCHMARKS=OFF -DISOZ_BUILD_PYTHON=ON
cmake --build "$dir" -j2
built=$SECONDS
# Leaks are reported too; undefined behaviour aborts (-fno-sanitize-recover).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
slow='prefixes of volumes/(bonsai|engine|stent|lidc2|embryo|frog|liver)|prefixes of vdb/(cube|armadillo|bunny)'
slow+='|prefixes of the small shipped volumes|prefixes of the other shipped meshes|the whole bonsai'
slow+="|a torus's and a shared level set's prefixes and regions"
ctest --test-dir "$dir" -j2 --output-on-failure -E "$slow|isoz_package_consumers|hostile .vdb|isoz_decoder_only_build|isoz_web_|isoz_wasm_"
echo "sanitize.sh: build $((built - start)) s, tests $((SECONDS - built)) s"
