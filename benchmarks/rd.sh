#!/usr/bin/env bash
# Rate-distortion of isoz against Draco on the same reference surface, and the
# Bjontegaard delta rate (BD-rate) per model. Prints one table per model and a
# BD-rate summary; writes benchmarks/out/rd.csv, rd.txt, rd_engine.svg,
# rd_horse.svg. See benchmarks/README.md ("rd.sh").
#
#   benchmarks/rd.sh [BUILD_DIR] [DATA_DIR] [-- rd.py options]
#
# Defaults: BUILD_DIR=build, DATA_DIR=../shared/data. BUILD_DIR needs the
# targets isoz_cli, isoz_bench_codec and isoz_bench_vdb_mesh. Needs draco,
# libnanovdb-tools and python3-numpy (`ISOZ_WITH_PEERS=1 .ci/install-deps.sh`).
# rd.py options: --quick (4 models, 5 knob points), --models a,b, --sweep
# error|bins, --samples N (isoz distance samples), --keep DIR, --tag NAME.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
data="$repo/../shared/data"
if [ $# -gt 0 ] && [ "$1" != "--" ]; then build="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then data="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
exec "$py" "$here/rd.py" --build "$build" --data "$data" --out "$here/out" "$@"
