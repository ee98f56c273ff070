#!/usr/bin/env bash
# Production scale: isoz beside OpenVDB (read + volumeToMesh + PLY) and Draco
# on large surfaces, 1 and 2 threads, whole processes. Prints wall time, CPU
# time (user + sys) and peak memory (max RSS) per step, and writes
# benchmarks/out/scale.csv. OpenVDB's read + volumeToMesh is also given by
# its own clock, without the PLY writing its process does after it; isoz's
# decode + mesh by its own clock is the median of 5 decodes.
#
#   benchmarks/scale.sh [BUILD_DIR] [DATA_DIR] [--quick] [--no-draco] [--only=sphere|dragon]
#
# Inputs, made here and never committed (benchmarks/out/scale/):
#   sphere2048  pyopenvdb.createLevelSetSphere(radius=1000, voxelSize=1,
#               halfWidth=3): a 2048^3 level set, ~18.8 M isoz vertices
#   dragon1024  meshes/dragon_vrip.ply.gz scan-converted at 1024 voxels
#               (isoz_bench_vdb_mesh save-vdb, the grid isoz encodes)
# --quick: sphere of radius 250 (512^3) and the dragon at 512, for a try-out.
# Draco (decoding the triangulated surface at -qp 12) runs on the dragon only;
# the .vdb output (decode -o x.vdb, against OpenVDB reading the original
# .vdb whole: isoz_bench_vdb_mesh read) on the dragon, and on the sphere at two
# threads.
# One thread = the process pinned to one core (taskset -c 0), so OpenVDB's
# and isoz's TBB pools and isoz's brick threads all see one core.
# Needs: the build's isoz_cli and isoz_bench_vdb_mesh targets, /usr/bin/python3
# with python3-openvdb, /usr/bin/time; draco (optional) for the Draco rows.
# About 8 minutes on 2 cores once its inputs exist (3 minutes with --quick).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
build="$repo/build"
data="$repo/../shared/data"
quick=0
draco=1
only=""
option() {
  case "$1" in
    --quick) quick=1 ;;
    --no-draco) draco=0 ;;
    --only=*) only="${1#--only=}" ;;
    *) return 1 ;;
  esac
}
# shellcheck source=benchmarks/script_args.sh
. "$here/script_args.sh"
parseArgs "$@"
isoz="$build/apps/isoz/isoz"
vdbtool="$build/benchmarks/isoz_bench_vdb_mesh"
for t in "$isoz" "$vdbtool"; do
  [ -x "$t" ] || { echo "scale.sh: $t not built (ninja -C $build isoz_cli isoz_bench_vdb_mesh)" >&2; exit 2; }
done
command -v draco_encoder > /dev/null || draco=0
out="$here/out/scale"
mkdir -p "$out"
csv="$here/out/scale.csv"
[ -s "$csv" ] && [ -n "$only" ] || echo "input,tool,step,threads,wall_s,cpu_s,peak_mib,bytes" > "$csv"

if [ $quick = 1 ]; then radius=250; res=512; else radius=1000; res=1024; fi
sphere="$out/sphere_r${radius}.vdb"
dragon="$out/dragon${res}.vdb"
if [ ! -s "$sphere" ]; then
  echo "making $sphere" >&2
  /usr/bin/python3 -c "
import pyopenvdb as vdb
g = vdb.createLevelSetSphere(radius=$radius, voxelSize=1.0, halfWidth=3.0)
g.name = 'sphere'
vdb.write('$sphere', grids=[g])"
fi
if [ ! -s "$dragon" ]; then
  echo "making $dragon" >&2
  "$vdbtool" save-vdb "$data/meshes/dragon_vrip.ply.gz" --resolution "$res" -o "$dragon" > /dev/null
fi

# pinFor THREADS: sets pin, the prefix that holds a one-thread run to one core.
pinFor() {
  pin=()
  if [ "$1" = 1 ]; then pin=(taskset -c 0); fi
}

# run NAME TOOL STEP THREADS OUTPUT_FILE -- COMMAND...: one timed process.
run() {
  local name="$1" tool="$2" step="$3" threads="$4" product="$5"
  shift 6
  local pin
  pinFor "$threads"
  local log="$out/time.$$.txt"
  /usr/bin/time -f "%e %U %S %M" -o "$log" "${pin[@]}" "$@" > "$out/last.log" 2>&1 || {
    echo "scale.sh: failed: $*" >&2; cat "$out/last.log" >&2; exit 1; }
  read -r wall user sys rss < "$log"
  local cpu mib bytes=""
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  mib=$(awk -v k="$rss" 'BEGIN { printf "%.0f", k / 1024 }')
  [ -n "$product" ] && [ -f "$product" ] && bytes=$(stat -c %s "$product")
  echo "$name,$tool,$step,$threads,$wall,$cpu,$mib,$bytes" >> "$csv"
  printf "  %-9s %-26s %2s thread(s)  wall %7.2f s  cpu %7.2f s  peak %6s MiB  %s\n" \
    "$tool" "$step" "$threads" "$wall" "$cpu" "$mib" "${bytes:+$bytes B}"
}

inputs=("$sphere" "$dragon")
[ "$only" = sphere ] && inputs=("$sphere")
[ "$only" = dragon ] && inputs=("$dragon")
for input in "${inputs[@]}"; do
  name="$(basename "$input" .vdb)"
  echo "== $name ($(stat -c %s "$input") B .vdb)"
  for threads in 1 2; do
    pinFor "$threads"
    run "$name" openvdb "read+volumeToMesh+ply" "$threads" "$out/$name.vdb.ply" -- \
      "$vdbtool" mesh "$input" --iso 0 --inside below -o "$out/$name.vdb.ply"
    # What OpenVDB itself takes, from the tool's own clocks (the process above
    # also triangulates the quads and writes the PLY through isoz's writer):
    # the .vdb read plus volumeToMesh, the yardstick for isoz's decode.
    inproc=$(/usr/bin/python3 -c 'import json,sys
j = json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1])
print("%.2f" % (j["read_seconds"] + j["mesh_seconds"]))' "$out/last.log")
    echo "$name,openvdb,read+volumeToMesh (own clock),$threads,$inproc,,," >> "$csv"
    printf "  %-9s %-26s %2s thread(s)  wall %7.2f s  (in process)\n" openvdb "read+volumeToMesh" "$threads" "$inproc"
    run "$name" isoz "encode" "$threads" "$out/$name.isoz" -- \
      "$isoz" encode "$input" -o "$out/$name.isoz" --threads "$threads" -q
    run "$name" isoz "decode -> ply" "$threads" "$out/$name.ply" -- \
      "$isoz" decode "$out/$name.isoz" -o "$out/$name.ply" --threads "$threads"
    # The decoder's own clock (decode + mesh, without starting and writing
    # the PLY) and the vertices it made per second of it: the median of this
    # run and 4 more (one run drifts by a tenth on this machine).
    cp "$out/last.log" "$out/own.1.log"
    for k in 2 3 4 5; do
      "${pin[@]}" "$isoz" decode "$out/$name.isoz" -o "$out/$name.ply" --threads "$threads" > "$out/own.$k.log" 2>&1
    done
    rate=$(/usr/bin/python3 -c 'import re,sys
runs = []
for f in sys.argv[1:]:
    t = open(f).read()
    m = re.search(r"decode \+ mesh ([0-9.]+) (ms|s)", t)
    v = re.search(r"^mesh +([0-9,]+) vertices", t, re.M)
    runs.append(float(m.group(1)) / (1000.0 if m.group(2) == "ms" else 1.0))
    n = int(v.group(1).replace(",", ""))
runs.sort()
s = runs[len(runs) // 2]
print("%.2f %.2f %.2f %.2f" % (s, n / s / 1e6, runs[0], runs[-1]))' "$out"/own.[1-5].log)
    read -r own mvs lo hi <<< "$rate"
    echo "$name,isoz,decode+mesh (own clock; median of 5),$threads,$own,,," >> "$csv"
    printf "  %-9s %-26s %2s thread(s)  wall %7.2f s  (in process, median of 5, %s-%s s: %.2f M vertices/s)\n" isoz "decode + mesh" "$threads" "$own" "$lo" "$hi" "$mvs"
    # The level-set output (decode -o x.vdb: the band brick by brick, Blosc)
    # against OpenVDB reading the original .vdb whole, in the same run: on
    # the dragon at both thread counts, on the sphere (about 90 s of CPU) on two.
    if [ "$input" = "$dragon" ] || [ "$threads" = 2 ]; then
      run "$name" openvdb "read .vdb" "$threads" "" -- "$vdbtool" read "$input"
      readWall=$(tail -1 "$csv" | cut -d, -f5)
      run "$name" isoz "decode -> vdb" "$threads" "$out/$name.dec.vdb" -- \
        "$isoz" decode "$out/$name.isoz" -o "$out/$name.dec.vdb" --threads "$threads" -q
      vdbWall=$(tail -1 "$csv" | cut -d, -f5)
      printf "  %-9s %-26s %2s thread(s)  %.1fx OpenVDB's read\n" isoz "decode -> vdb" "$threads" \
        "$(awk -v a="$vdbWall" -v b="$readWall" 'BEGIN { print a / b }')"
    fi
  done
  if [ $draco = 1 ] && [ "$input" = "$dragon" ]; then
    # Draco decoding the same (triangulated) surface, at -qp 12.
    "$isoz" decode "$out/$name.isoz" -o "$out/$name.tri.ply" --triangulate -q
    draco_encoder -i "$out/$name.tri.ply" -o "$out/$name.drc" -qp 12 -cl 10 > /dev/null
    rm -f "$out/$name.tri.ply"
    for threads in 1 2; do
      run "$name" draco "decode -> ply (-qp 12)" "$threads" "$out/$name.drc" -- \
        draco_decoder -i "$out/$name.drc" -o "$out/$name.drc.ply"
    done
  fi
  "$isoz" info "$out/$name.isoz" | sed -n '/^vertices/,/^bricks/p' | sed 's/^/  /'
done
echo "wrote $csv"
