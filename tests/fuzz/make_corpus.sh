#!/usr/bin/env bash
# Makes the fuzzers' seed corpora (tests/fuzz/corpus/TARGET) from small real
# inputs of the shared data set, with the isoz command line. The seeds are
# kept in the repository (a few kB each); rerun this after a format change.
# It rebuilds the folders whole: the crash-* seeds of fuzz_decode (earlier
# findings, in format 3.0), and the seeds of the input parsers that it does
# not make (fuzz_mesh's octahedron_* and tet_off_gz), must be restored from
# git after it. With a TARGET, only that folder is remade (the others' seeds
# stay as committed: OpenVDB writes a different file each time). Every
# fuzz_sequence seed it makes is checked to take the coding it is made for
# (check_sequences, below); with --check, only the committed fuzz_sequence
# seeds are checked and nothing is made.
#
#   tests/fuzz/make_corpus.sh [ISOZ] [DATA] [TARGET | --check]   (defaults: build/apps/isoz/isoz, ../shared/data, all)
set -euo pipefail
cd "$(dirname "$0")/../.."
isoz=${1:-build/apps/isoz/isoz}
data=${2:-../shared/data}
only=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# What each fuzz_sequence seed's frames must hold, read by `isoz info --json
# --headers` (which reads the framing and the headers, decodes nothing, and
# lists a cut seed as far as it goes): per frame, between '|', words that must
# be true of it, '!word' one that must not. A word is the frame's kind (key,
# inter), a bit of its contexts byte or features field by its name in
# docs/FORMAT.md with '_' for ' ' and '-' (inter_frame_geometry,
# reference_tangents, tangent_flags, smooth_motion, refined_references,
# clamped_reference_tangents), its scheme (isoz, paper), its format (3.2),
# L=levels, B=brick level, a chunk type it has (O, N, T), motion (motion bytes
# sent), field (a smooth motion field sent). A seed NAME_prefix, cut in its
# last frame, must be cut and hold NAME's codings in every frame whose stream
# header it has.
check_sequences() {  # DIR: every seed of DIR
  /usr/bin/python3 - "$isoz" "$1" "$tmp" <<'PY'
import json, os, subprocess, sys
isoz, folder, tmp = sys.argv[1:]
inter = "inter inter_frame_geometry"
clamped = inter + " reference_tangents 3.4 clamped_reference_tangents refined_references smooth_motion field"
EXPECT = {
    "key_inter_key": ["key", clamped, "key"],
    "octree_only": ["key !N", "inter !N", "inter !N"],
    "inter_plain": ["key", "inter !inter_frame_geometry N", "inter !inter_frame_geometry N"],
    "inter_vertices": ["key"] + [inter + " 3.0 !reference_tangents motion"] * 2,
    "no_motion": ["key"] + [inter + " 3.0 !reference_tangents !motion"] * 2,
    "empty_frame": ["key L=4", inter + " L=1", inter + " L=4"],
    "ref_tangents": ["key"] + [inter + " 3.1 reference_tangents !smooth_motion"] * 2,
    "smooth_field": ["key"] + [inter + " 3.2 reference_tangents smooth_motion field !refined_references"] * 2,
    "refined": ["key"] + [inter + " 3.3 refined_references smooth_motion field"] * 2,
    "clamped": ["key", clamped, clamped],
    "clamped_tangents_only": ["key", clamped, inter + " 3.4 clamped_reference_tangents !refined_references !smooth_motion"],
    "clamped_no_motion": ["key"] + [inter + " 3.4 clamped_reference_tangents !motion"] * 2,
    "flags": ["key"] + [inter + " 3.2 tangent_flags !smooth_motion"] * 2,
    "flags_field": ["key", inter + " 3.2 tangent_flags smooth_motion field", inter + " tangent_flags !clamped_reference_tangents"],
    "flags_clamped": ["key"] + [inter + " 3.4 tangent_flags smooth_motion clamped_reference_tangents"] * 2,
    "paper": ["key paper", clamped + " paper", clamped + " paper"],
    "bricks": ["key B=1 O", clamped + " B=1 O", clamped + " B=1 O"],
    "two_spheres": ["key L=6", clamped + " L=6", clamped + " L=6"],
    "vertex_limit": ["key L=4", inter + " L=5 N"],
    "cell_limit": ["key L=4", "inter L=5 !N"],
    "level_limit": ["key L=4", "inter L=6 !N"],
}

def words(f):
    h = f.get("header")
    w = {f["kind"]}
    if f["motion_bytes"]: w.add("motion")
    if h is None: return w
    if f["motion_field_bytes"]: w.add("field")
    for name in h["contexts_bits"] + h["features_bits"]:
        w.add(name.replace(" ", "_").replace("-", "_"))
    w |= {h["scheme"], h["format_version"], f"L={h['levels']}", f"B={h['brick_level']}"}
    return w | {c["type"] for c in f["chunks"]}

bad = []
seeds = sorted(os.listdir(folder))
for seed in seeds:
    name = seed[:-len("_prefix")] if seed.endswith("_prefix") else seed
    if name not in EXPECT:
        bad.append(f"{seed}: no expected coding (add it to check_sequences)")
        continue
    stream = os.path.join(tmp, "seed.isozs")
    with open(os.path.join(folder, seed), "rb") as src, open(stream, "wb") as dst:
        dst.write(src.read()[1:])  # the target's mode byte
    run = subprocess.run([isoz, "info", stream, "--json", "--headers"], capture_output=True, text=True)
    if run.returncode != 0:
        bad.append(f"{seed}: {run.stdout.strip()} {run.stderr.strip()}")
        continue
    info, want = json.loads(run.stdout), EXPECT[name]
    cut = name != seed
    if info["frame_count"] != len(want) or info["complete"] == cut or (not cut and len(info["frames"]) != len(want)):
        bad.append(f"{seed}: {len(info['frames'])} of {info['frame_count']} frames, complete {info['complete']}")
    for f in info["frames"]:
        have = words(f)
        for word in want[f["frame"]].split():
            if f.get("header") is None and word not in ("key", "inter", "motion", "!motion"): continue
            if (word[1:] in have) if word.startswith("!") else (word not in have):
                bad.append(f"{seed}: frame {f['frame']}: not {word} ({' '.join(sorted(have))})")
missing = set(EXPECT) - {s[:-len("_prefix")] if s.endswith("_prefix") else s for s in seeds}
bad += [f"{name}: no seed" for name in sorted(missing)]
print("\n".join(bad) if bad else f"{len(seeds)} fuzz_sequence seeds take their codings")
sys.exit(1 if bad else 0)
PY
}
if [ "$only" = --check ]; then
  check_sequences tests/fuzz/corpus/fuzz_sequence
  exit
fi
out=tests/fuzz/corpus
[ -z "$only" ] || out=$tmp/corpus
rm -rf "$out"
mkdir -p "$out"/{fuzz_decode,fuzz_decode_prefix,fuzz_stream_decoder,fuzz_sequence,fuzz_headers,fuzz_raw_volume,fuzz_mesh,fuzz_vdb}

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

# Sequences: three frames each (a key frame and two inter frames, so that a
# frame is also coded against an inter frame, and a smooth motion field
# against the previous frame's) of a level-set sphere of radius 3-5 voxels (an
# 8³ or 16³ octree, 100-300 vertices a frame) moving about half a voxel a
# frame. An execution costs the surfaces it decodes, so the seeds are the
# smallest that still make the encoder choose each coding (check_sequences
# checks what each frame of a seed holds). Noise (a fixed hash of the voxel and the
# frame on the values) misplaces the vertices that reference tangents would
# carry: those take tangent flags. The target reads a mode byte first (odd:
# prefix); each seed is also cut in its last frame, as a prefix.
seqframes() {  # name radius step noise [frame with nothing inside]
  /usr/bin/python3 - "$tmp" "$@" <<'PY'
import math, sys
import pyopenvdb as vdb
d, name, r, step, noise = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
empty = int(sys.argv[6]) if len(sys.argv) > 6 else -1
for k in range(3):
    c = (step * k, 0.5 * step * k, 0.25 * step * k)
    if k == empty or noise > 0:
        g = vdb.FloatGrid(background=3.0)
        g.gridClass = vdb.GridClass.LEVEL_SET
    else:
        g = vdb.createLevelSetSphere(radius=r, center=c, voxelSize=1.0, halfWidth=3)
    if k != empty and noise > 0:
        a, n = g.getAccessor(), int(r) + 4
        for i in range(-n, n + 1):
            for j in range(-n, n + 1):
                for l in range(-n, n + 1):
                    h = math.sin(12.9898 * i + 78.233 * j + 37.719 * l + 4.1 * k) * 43758.5453
                    v = math.dist((i, j, l), c) - r + noise * (2 * (h - math.floor(h)) - 1)
                    if v < 3:
                        a.setValueOn((i, j, l), max(v, -3.0))
    g.name = "surface"
    vdb.write(f"{d}/{name}_{k}.vdb", grids=[g])
PY
}
seqframes r3 3 0.5 0
seqframes r4 4 0.5 0
seqframes empty 4 0.5 0 1
seqframes noisy4 4 0.5 0.1
seqframes noisy5 5 0.5 0.1
# Two such spheres 30 voxels apart, closing in: a 64³ octree (deep enough for
# the sparse bit sets' inner nodes) that holds as few vertices as one sphere.
/usr/bin/python3 - "$tmp" <<'PY'
import sys
import pyopenvdb as vdb
for k in range(3):
    g = vdb.createLevelSetSphere(radius=3, center=(0.5 * k, 0.25 * k, 0.125 * k), voxelSize=1.0, halfWidth=3)
    h = vdb.createLevelSetSphere(radius=3, center=(30 - 0.5 * k, 0.25 * k, 0), voxelSize=1.0, halfWidth=3)
    g.combine(h, lambda a, b: min(a, b))
    g.name = "surface"
    vdb.write(f"{sys.argv[1]}/two_{k}.vdb", grids=[g])
PY
# A sphere of radius 4 whose next frame is one of radius 9, 14 or 16: an
# inter frame past the target's limits (fuzz_sequence_check.h: 1,024
# vertices a frame, so 8,192 octree cells) at little cost. Radius 9 decodes
# to 1,532 vertices (the final count's limit); 14 and 16, octree only, pass
# the cell limit and a level's vertex bound before their finest level.
/usr/bin/python3 - "$tmp" <<'PY'
import sys
import pyopenvdb as vdb
for r in (9, 14, 16):
    for k, radius in enumerate((4, r)):
        g = vdb.createLevelSetSphere(radius=radius, center=(0.5 * k, 0.25 * k, 0.125 * k), voxelSize=1.0, halfWidth=3)
        g.name = "surface"
        vdb.write(f"{sys.argv[1]}/grow{r}_{k}.vdb", grids=[g])
PY
seq() {  # name frames options...: every frame between key frames coded inter
  local name=$1 frames=$2
  shift 2
  "$isoz" encode --sequence "$tmp/$frames"_?.vdb -o "$tmp/$name.isozs" -q --always-inter "$@" >/dev/null
}
seq key_inter_key r4 --key-interval 2                 # K I K: a key frame after an inter frame
seq octree_only r4 --no-geometry                      # inter signs only
seq inter_plain r4 --no-geometry-reference            # 3.0: inter signs, vertices coded as a key frame's
seq inter_vertices r4 --no-reference-tangents         # 3.0: vertices against the previous frame's
seq no_motion r4 --no-motion --no-reference-tangents  # 3.0 without block motion (motion length 0)
seq empty_frame empty --no-reference-tangents         # a frame with nothing inside between two spheres
seq ref_tangents r3 --no-smooth-motion --no-clamped-tangents       # 3.1 reference tangents
seq smooth_field r4 --no-refined-references --no-clamped-tangents  # 3.2 smooth motion field
seq refined r4 --no-clamped-tangents                               # 3.3 refined references (with the field)
seq clamped r4                                                     # 3.4 clamped tangents (refined, field)
seq clamped_tangents_only r3                                       # 3.4: refined and field, then tangents alone
seq clamped_no_motion r3 --no-motion                               # 3.4 without block motion
seq flags noisy4 --error 0.05 --tangent-flags --no-smooth-motion --no-clamped-tangents       # 3.2 tangent flags
seq flags_field noisy5 --error 0.05 --tangent-flags --no-refined-references --no-clamped-tangents  # 3.2 + field
seq flags_clamped noisy5 --error 0.05 --tangent-flags  # 3.4: flags, field, clamped
seq paper r4 --contexts paper                          # the paper's contexts in inter frames
seq bricks r4 --brick-level 1                          # 'O' chunks and bricks in inter frames
seq two_spheres two                                    # a 64³ octree (3.4: refined, field, clamped)
seq vertex_limit grow9                                 # past the vertex limit (DecodeBudget::vertices)
seq cell_limit grow14 --no-geometry                    # past the cell limit (DecodeBudget::refine)
seq level_limit grow16 --no-geometry                   # a level refining more cells than the vertex limit
for f in "$tmp"/*.isozs; do
  n=$(basename "$f" .isozs)
  size=$(wc -c <"$f")
  { printf '\x00'; cat "$f"; } >"$out/fuzz_sequence/$n"
  { printf '\x01'; head -c $((size * 5 / 6)) "$f"; } >"$out/fuzz_sequence/${n}_prefix"
done
check_sequences "$out/fuzz_sequence"

# The headers-only reader (info --headers): a cut byte first (the cut the
# target also lists, as a fraction of 256), then some of the streams and
# sequences above, whole, cut, with a flipped byte, and one whose last chunk
# has a type no encoder writes (0x80) with its CRC made to match.
/usr/bin/python3 - "$isoz" "$out" <<'PY'
import json, subprocess, sys, zlib
isoz, out = sys.argv[1:]
def seed(path, skip=0):
    return open(f"{out}/{path}", "rb").read()[skip:]
def write(name, cut, b):
    open(f"{out}/fuzz_headers/{name}", "wb").write(bytes([cut]) + b)
for n in ("sphere16_octree", "eight20_bricks", "sphere16"):
    write(n, 0xC0, seed(f"fuzz_decode/{n}"))
write("sphere16_cut", 0x80, seed("fuzz_decode/sphere16")[:700])
write("sphere16_octree_header_cut", 0xFF, seed("fuzz_decode/sphere16_octree")[:60])
for n in ("octree_only", "clamped", "empty_frame", "bricks_prefix"):
    write(n, 0xA0, seed(f"fuzz_sequence/{n}", 1))
flipped = bytearray(seed("fuzz_sequence/octree_only", 1))
flipped[len(flipped) // 2] ^= 0x10
write("octree_only_flipped", 0x80, bytes(flipped))
b = bytearray(seed("fuzz_decode/sphere16_octree"))
info = json.loads(subprocess.run([isoz, "info", f"{out}/fuzz_decode/sphere16_octree", "--headers", "--json"],
                                 capture_output=True, check=True, text=True).stdout)
last = info["chunks"][-1]
at, length = last["offset"], last["bytes"]
assert length < 128  # a one-byte varint: type, length, CRC (4), payload
b[at] = 0x80
crc = zlib.crc32(bytes(b[at:at + 2]) + bytes(b[at + 6:at + 6 + length]))
b[at + 2:at + 6] = crc.to_bytes(4, "little")
write("chunk_type_0x80", 0xC0, bytes(b))
PY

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
if [ -n "$only" ]; then
  [ -d "$out/$only" ] || { echo "make_corpus.sh: no target $only" >&2; exit 2; }
  rm -rf "tests/fuzz/corpus/$only"
  cp -r "$out/$only" tests/fuzz/corpus/
  du -sh "tests/fuzz/corpus/$only"
else
  du -sh "$out"/*
fi
