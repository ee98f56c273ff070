#!/usr/bin/env bash
# Builds the WebAssembly decoder with Debian's emscripten into BUILD (default
# web/build-wasm): BUILD/web/isoz_wasm.js and isoz_wasm.wasm, which
# web/isoz.mjs loads (it looks in web/build-wasm/web/ unless told otherwise).
#   web/build.sh [BUILD]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/build-wasm}"
# Debian's em++ needs the system's acorn (node-acorn) on NODE_PATH.
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
launcher=()
if [ -n "${ISOZ_WASM_LAUNCHER:-}" ]; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$ISOZ_WASM_LAUNCHER"); fi
emcmake cmake -S "$here/.." -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DISOZ_DECODER_ONLY=ON "${launcher[@]}" >/dev/null
cmake --build "$build" --target isoz_wasm
echo "built $build/web/isoz_wasm.js and isoz_wasm.wasm"
