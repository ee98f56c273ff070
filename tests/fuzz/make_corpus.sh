#!/usr/bin/env bash
# Makes the fuzzers' seed corpora (tests/fuzz/corpus/TARGET) from small real
# inputs of the shared data set, with the isoz command line. The seeds are
# kept in the repository (a few kB each); rerun this after a format change.
# It rebuilds the folders whole: the crash-* seeds of fuzz_decode (earlier
# findings, in format 3.0), and the seeds of the input parsers that it does
# not make (fuzz_mesh's octahedron_* and tet_off_gz), must be restored from
# git after it.
#
#   tests/fuzz/make_corpus.sh [ISOZ] [DATA]   (defaults: build/apps/isoz/isoz, ../shared/data)
set -euo pipefail
cd "$(dirname "$0")/../.."
isoz=${1:-build/apps/isoz/isoz}
data=${2:-../shared/data}
out=tests/fuzz/corpus
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rm -rf "$out"
mkdir -p "$out"/{fuzz_decode,fuzz_decode_prefix,fuzz_stream_decoder,fuzz_sequence,fuzz_raw_volume,fuzz_mesh,fuzz_vdb}

enc() {  # name input options...
  local name=$1 input=$2
  shift 2
  "$isoz" encode "$input" -o "$tmp/$name.isoz" -q "$@" >/dev/null
}
sphere=$data/meshes/sphere_162v.off
enc sphere16 "$sphere" --resolution 16
enc sphere16_paper "$sphere" --resolution 16 --contexts paper
enc sphere24_bricks "$sphere" --resolution 24 --brick-level 1
enc sphere16_octree "$sphere" --resolution 16 --no-geometry
enc eight20_bricks "$data/meshes/eight.off" --resolution 20 --brick-level 2
enc head_mr "$data/volumes/head_mr_vtk_48x62x42_uint8.raw.gz" --iso 90 --error 0.2
enc sphere12_fine "$sphere" --resolution 12 --error 0.004  # 93 normal bins
for f in "$tmp"/*.isoz; do
  n=$(basename "$f" .isoz)
  cp "$f" "$out/fuzz_decode/$n"
  # The prefix target reads a 4-byte cut first; the stream decoder one seed byte.
  { printf '\x00\x00\x00\x80'; cat "$f"; } >"$out/fuzz_decode_prefix/$n"
  { printf '\x07'; cat "$f"; } >"$out/fuzz_stream_decoder/$n"
done

# Sequences: a small sphere moving half a voxel a frame (pyopenvdb), with and
# without block motion, and with inter frames' geometry coded as a key
# frame's; the target reads a mode byte first (odd: prefix).
/usr/bin/python3 - "$tmp" <<'PY'
import sys, pyopenvdb as vdb
for k in range(4):
    g = vdb.createLevelSetSphere(radius=6, center=(0.5 * k, 0.3 * k, 0), voxelSize=1.0, halfWidth=3)
    g.name = "surface"
    vdb.write(f"{sys.argv[1]}/seq_{k}.vdb", grids=[g])
PY
"$isoz" encode --sequence "$tmp"/seq_?.vdb -o "$tmp/moving.isozs" -q --key-interval 3 --always-inter --no-motion --no-reference-tangents >/dev/null
"$isoz" encode --sequence "$tmp"/seq_?.vdb -o "$tmp/moving_motion.isozs" -q --always-inter --error 0.2 --no-reference-tangents >/dev/null
"$isoz" encode --sequence "$tmp"/seq_?.vdb -o "$tmp/moving_plain.isozs" -q --always-inter --no-geometry-reference >/dev/null
# Format 3.1 inter frames (reference tangents, the default since); the three
# above keep their 3.0 bytes (made before it, with tangent bins).
"$isoz" encode --sequence "$tmp"/seq_?.vdb -o "$tmp/moving_tangents.isozs" -q --always-inter --error 0.05 --no-smooth-motion >/dev/null
# Format 3.2 inter frames (tangent flags): vertices the command line's
# spheres never misplace, so the seed is the golden stream that
# tests/sequence/tangent_flags_test.cpp wrote (ISOZ_WRITE_GOLDEN=FILE).
cp tests/data/golden/flagged_tangents.isozs "$tmp/"  # (run from the repository: cd above)
# Bits 2 and 4 together (flags with the field): tests/sequence/field_and_flags_test.cpp's golden stream.
cp tests/data/golden/field_and_flags.isozs "$tmp/"
# Format 3.2 inter frames: a smooth motion field (the default since; every
# inter frame of this one takes it, and its bytes are tests/data/golden/moving_field.isozs).
"$isoz" encode --sequence "$tmp"/seq_?.vdb -o "$tmp/moving_field.isozs" -q --always-inter --error 0.05 \
  --no-refined-references >/dev/null
# Format 3.3 inter frames (refined references with the field): the
# command line's sphere takes inter-field (3.2) on every frame, so the seed is
# the golden stream tests/sequence/refined_references_test.cpp wrote.
cp tests/data/golden/refined_references.isozs "$tmp/"
# Format 3.4 inter frames (clamped reference tangents, the features field):
# the golden stream tests/sequence/clamped_tangents_test.cpp wrote.
cp tests/data/golden/clamped_tangents.isozs "$tmp/"
for f in "$tmp"/*.isozs; do
  n=$(basename "$f" .isozs)
  { printf '\x00'; cat "$f"; } >"$out/fuzz_sequence/$n"
  { printf '\x01'; cat "$f"; } >"$out/fuzz_sequence/${n}_prefix"
done

# Raw volumes: type byte, three size bytes (1 + b % 32), float iso, samples.
python3 - "$out/fuzz_raw_volume" <<'PY'
import math, struct, sys
out = sys.argv[1]
def ball(n, r):
    c = (n - 1) / 2
    return bytes(200 if math.dist((x, y, z), (c, c, c)) < r else 10
                 for z in range(n) for y in range(n) for x in range(n))
n = 12
open(out + "/ball_u8", "wb").write(bytes([0, n - 1, n - 1, n - 1]) + struct.pack("<f", 100.0) + ball(n, 4))
f32 = b"".join(struct.pack("<f", math.dist((x, y, z), (5, 5, 5)) - 3.0)
               for z in range(11) for y in range(11) for x in range(11))
open(out + "/ball_f32", "wb").write(bytes([3, 10, 10, 10]) + struct.pack("<f", 0.0) + f32)
PY

# Meshes: format byte (0 PLY, 1 OBJ, 2 OFF, 3 STL), then the file.
{ printf '\x02'; cat "$sphere"; } >"$out/fuzz_mesh/sphere_off"
cat >"$tmp/tet.obj" <<'OBJ'
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
OBJ
{ printf '\x01'; cat "$tmp/tet.obj"; } >"$out/fuzz_mesh/tet_obj"
cat >"$tmp/tet.ply" <<'PLY'
ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
PLY
{ printf '\x00'; cat "$tmp/tet.ply"; } >"$out/fuzz_mesh/tet_ply"
cat >"$tmp/tet.stl" <<'STL'
solid tet
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 1 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 0 1
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 1
vertex 0 1 0
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 1 0 0
vertex 0 1 0
vertex 0 0 1
endloop
endfacet
endsolid tet
STL
{ printf '\x03'; cat "$tmp/tet.stl"; } >"$out/fuzz_mesh/tet_stl"
# Binary STL (one with a header that starts with "solid") and CR line endings: tests/data/meshes.
{ printf '\x03'; cat tests/data/meshes/solid-header/octahedron.stl; } >"$out/fuzz_mesh/octahedron_solid_header_stl"
{ printf '\x00'; cat tests/data/meshes/cr-binary/octahedron.ply; } >"$out/fuzz_mesh/octahedron_cr_binary_ply"
{ printf '\x02'; cat tests/data/meshes/cr/octahedron.off; } >"$out/fuzz_mesh/octahedron_cr_off"
# Byte 4: a gzipped OFF.
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$tmp/tet.off"
{ printf '\x04'; gzip -9n -c "$tmp/tet.off"; } >"$out/fuzz_mesh/tet_off_gz"

# .vdb: a small level-set sphere written by OpenVDB (byte 0 odd: select the
# grid 'ls_sphere' by name).
/usr/bin/python3 - "$tmp/sphere.vdb" <<'PY'
import sys
import pyopenvdb as vdb
g = vdb.createLevelSetSphere(radius=3.0, center=(4, 4, 4), voxelSize=1.0, halfWidth=1.5)
g.name = "ls_sphere"
vdb.write(sys.argv[1], grids=[g])
PY
{ printf '\x01'; cat "$tmp/sphere.vdb"; } >"$out/fuzz_vdb/sphere_named"
{ printf '\x00'; cat "$tmp/sphere.vdb"; } >"$out/fuzz_vdb/sphere_first"
du -sh "$out"/*
