#!/usr/bin/env bash
# Installs everything isoz needs to build, test and benchmark, from Debian packages.
# Run as root (or through sudo) on Debian 12 (bookworm).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

packages=(
  # build
  cmake ninja-build clang clang-format g++ pkg-config
  # libraries (libopenvdb-dev needs Boost iostreams but does not depend on it)
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libopenmesh-dev zlib1g-dev
  libcli11-dev nlohmann-json3-dev libembree-dev
  # the Python module (python/): pybind11, Debian's Python 3 and numpy; OpenVDB's
  # Python binding and Boost.Python (pyopenvdb grids cross in memory)
  pybind11-dev python3-dev python3-numpy python3-openvdb libboost-python-dev
  # tests
  catch2 python3-pytest python3-distributed python3-dask
  # the WebAssembly decoder and the browser viewer (web/, tests/web/): em++ needs acorn
  emscripten node-acorn chromium
)
# Node and npm: Debian's, unless a Node with its own npm is installed already
# (NodeSource's nodejs conflicts with Debian's npm package).
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi
if [ "${ISOZ_WITH_PEERS:-0}" = "1" ]; then
  # peers compared in benchmarks/
  packages+=(draco libopenvdb-tools libnanovdb-tools zfp hyperfine python3 python3-numpy)
fi

$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"

# The viewer's npm packages (three, puppeteer-core for its test), exactly as
# web/package-lock.json pins them.
(cd "$(dirname "$0")/../web" && npm ci --no-audit --no-fund)
