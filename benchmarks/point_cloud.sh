#!/usr/bin/env bash
# Point clouds with normals as a user encodes them: a Fibonacci sphere of N
# points with outward normals (ASCII PLY, written by python3), encoded by
# `isoz encode` at a resolution; whole-process wall time and peak memory from
# /usr/bin/time -v, and isoz's own "load" time (reading, k-NN areas, the
# point tree and the winding-number sign pass).
#
#   benchmarks/point_cloud.sh [BUILD_DIR] [--points=N] [--resolution=R]
#
# Defaults: 1,000,000 points at 256. Scratch files go to a temporary directory.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(dirname "$here")/build"
points=1000000
resolution=256
for a in "$@"; do
  case "$a" in
    --points=*) points="${a#--points=}" ;;
    --resolution=*) resolution="${a#--resolution=}" ;;
    *) build="$a" ;;
  esac
done
isoz="$build/apps/isoz/isoz"
[ -x "$isoz" ] || { echo "point_cloud.sh: $isoz not built" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 - "$points" "$tmp/sphere.ply" <<'PY'
import math, sys
n, path = int(sys.argv[1]), sys.argv[2]
golden = math.pi * (3 - math.sqrt(5))
with open(path, "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % n)
    f.write("".join("property float %s\n" % c for c in ("x", "y", "z", "nx", "ny", "nz")) + "end_header\n")
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        p = (r * math.cos(golden * i), r * math.sin(golden * i), z)
        f.write("%.7f %.7f %.7f %.7f %.7f %.7f\n" % (p + p))
PY
/usr/bin/time -v "$isoz" encode "$tmp/sphere.ply" -o "$tmp/sphere.isoz" --resolution "$resolution" >"$tmp/out" 2>"$tmp/err"
echo "point cloud: $points points (sphere), resolution $resolution"
grep -E "^isoz: mesh:" "$tmp/err" || true
grep -E "^(vertices|time|output) " "$tmp/out"
grep -E "Elapsed \(wall clock\)|Maximum resident" "$tmp/err" | sed 's/^\s*/  /'
