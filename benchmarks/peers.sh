#!/usr/bin/env bash
# isoz beside its peers, in one run: per model, the size (bytes, bits per isoz
# vertex) and the distortion (RMS and Hausdorff, 1e-4 of the reference's
# diagonal) of isoz, Draco on isoz's mesh, OpenVDB .vdb (float, half),
# NanoVDB Fp4/Fp8/FpN and ZFP, against one reference surface per model
# (the original mesh for mesh inputs, OpenVDB's volumeToMesh of the grid
# otherwise). Prints one table per model and a legend; writes
# benchmarks/out/peers.csv and peers.txt. 5 to 11 minutes on 2 cores.
#
#   benchmarks/peers.sh [BUILD_DIR] [DATA_DIR] [-- peers.py options]
#
# Defaults: BUILD_DIR=build-peers, DATA_DIR=../shared/data (relative to the
# repo). BUILD_DIR needs the targets isoz_cli and isoz_bench_vdb_mesh, e.g.
#   CXX=clang++ cmake -S . -B build-peers -G Ninja -DCMAKE_BUILD_TYPE=Release
#   ninja -C build-peers isoz_cli isoz_bench_vdb_mesh
# Peer tools (Debian): draco, libnanovdb-tools, zfp; `ISOZ_WITH_PEERS=1
# .ci/install-deps.sh` installs them. peers.py options: --models eight,horse
# (a subset), --samples N (isoz distance samples), --keep DIR (intermediates).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build-peers"
data="$repo/../shared/data"
if [ $# -gt 0 ] && [ "$1" != "--" ]; then build="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then data="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
exec python3 "$here/peers.py" --build "$build" --data "$data" --out "$here/out" "$@"
