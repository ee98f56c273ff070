"""The Python module against the command line: same bytes, same meshes, same errors."""

import gzip
import json
import os

import numpy as np
import pytest

import isoz
from conftest import cli_encode, cli_error, data, read_obj, run_isoz


def raw_volume(path, dtype):
    """A raw file as numpy, the documented way: a[z, y, x]."""
    name = os.path.basename(path)
    dims = [int(d) for d in next(t for t in name.split("_") if t.count("x") == 2).split("x")]
    with gzip.open(path, "rb") as f:
        return np.frombuffer(f.read(), dtype=np.dtype(dtype).newbyteorder("<")).reshape(dims[::-1])


def stem(path):
    return os.path.basename(path).split(".")[0]


def sphere_volume(n=40, dtype=np.uint16):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    r = np.sqrt((x - n / 2 + 0.3) ** 2 + (y - n / 2) ** 2 + (z - n / 2 - 0.2) ** 2)
    return (1000 * np.clip(1 - r / n, 0, 1) + 0.5 * x).astype(dtype)


def test_version():
    assert isoz.__version__ in run_isoz("--version").stdout
    assert isoz.__version__.count(".") == 2


# ---------------------------------------------------------------- encoding

@pytest.mark.parametrize("name,dtype,iso", [
    ("head_mr_vtk_48x62x42_uint8.raw.gz", np.uint8, 70),
    ("headsq_quarter_64x64x93_int16le.raw.gz", np.int16, 1150),
    ("hydrogen_orbital_64x64x64_float32le.raw.gz", np.float32, 0.05),
])
def test_numpy_volume_gives_the_cli_bytes(tmp_path, name, dtype, iso):
    path = data("volumes", name)
    expected = cli_encode(tmp_path, path, "--iso", iso)
    vol = raw_volume(path, dtype)
    assert vol.dtype.byteorder in "<=|"
    got = isoz.encode(vol, iso=iso, name=stem(path))
    assert got == expected
    # The same samples in the other axis order, and as strided views: read in place, same bytes.
    assert isoz.encode(vol.transpose(2, 1, 0), iso=iso, name=stem(path), order="xyz") == expected
    assert isoz.encode(np.asfortranarray(vol), iso=iso, name=stem(path)) == expected
    # The path gives the CLI's bytes too.
    assert isoz.encode(path, iso=iso) == expected


def test_uint16_volume_and_options_match_the_cli(tmp_path):
    vol = sphere_volume(dtype=np.uint16)
    path = tmp_path / "ball_40x40x40_uint16.raw"
    vol.tofile(path)
    options = ["--iso", "500", "--inside", "above", "--bins-tangent", "8", "--bins-normal", "16",
               "--placement", "qef", "--contexts", "paper"]
    expected = cli_encode(tmp_path, path, *options)
    got = isoz.encode(vol, iso=500, inside="above", bins_tangent=8, bins_normal=16, placement="qef",
                      contexts="paper", name="ball_40x40x40_uint16")
    assert got == expected
    assert isoz.encode(vol, iso=500, name="ball_40x40x40_uint16") == cli_encode(tmp_path, path, "--iso", "500")
    # A strided sub-volume reads in place like the packed copy of it.
    sub = vol[::2, 1:, ::-1]
    assert isoz.encode(sub, iso=500) == isoz.encode(np.ascontiguousarray(sub), iso=500)


def test_error_knob_matches_the_cli_and_is_checked(tmp_path):
    vol = sphere_volume(dtype=np.uint16)
    path = tmp_path / "ball_40x40x40_uint16.raw"
    vol.tofile(path)
    for e in (0.05, 0.01):
        assert isoz.encode(vol, iso=500, error=e, name="ball_40x40x40_uint16") == \
            cli_encode(tmp_path, path, "--iso", "500", "--error", str(e))
    # A smaller error costs more bytes.
    assert len(isoz.encode(vol, iso=500, error=0.01)) > len(isoz.encode(vol, iso=500, error=0.05))
    for bad in (0, 5):
        with pytest.raises(ValueError, match="between 0.002 and 1.0 voxels"):
            isoz.encode(vol, iso=500, error=bad)
    with pytest.raises(ValueError, match="either error or bins"):
        isoz.encode(vol, iso=500, error=0.05, bins_normal=16)


def test_mesh_path_gives_the_cli_bytes(tmp_path):
    path = data("meshes", "sphere_162v.off")
    assert isoz.encode(path, resolution=48) == cli_encode(tmp_path, path, "--resolution", "48")


# ---------------------------------------------------------------- decoding

@pytest.fixture(scope="module")
def stream(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("stream")
    path = tmp / "head.isoz"
    run_isoz("encode", data("volumes", "head_mr_vtk_48x62x42_uint8.raw.gz"), "--iso", "70", "-o", path, "-q")
    return path.read_bytes()


def cli_mesh(tmp_path, stream_bytes, *options):
    src, out = tmp_path / "s.isoz", tmp_path / "m.obj"
    src.write_bytes(stream_bytes)
    run_isoz("decode", src, "-o", out, "-q", *options)
    return read_obj(out)


def check_same_mesh(mesh, expected):
    vertices, faces = expected
    assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape == (len(vertices), 3)
    assert np.array_equal(mesh.vertices.astype(np.float32), vertices)
    offsets, flat = mesh.face_offsets, mesh.face_vertices
    assert len(offsets) == len(faces) + 1
    assert [list(flat[offsets[f]:offsets[f + 1]]) for f in range(len(faces))] == faces
    padded = mesh.faces
    assert padded.dtype == np.int32 and padded.shape[0] == len(faces)
    assert [[int(v) for v in row if v >= 0] for row in padded] == faces
    assert mesh.triangles().shape[1] == 3


def test_decode_gives_the_cli_mesh(tmp_path, stream):
    mesh = isoz.decode(stream)
    assert mesh.complete
    check_same_mesh(mesh, cli_mesh(tmp_path, stream))
    assert mesh.faces.shape[1] >= 4  # quads (wider only where a doubled edge was split)
    assert (mesh.faces[:, :4] >= 0).all()  # a complete mesh has no triangle
    assert mesh.info["vertices"] == mesh.vertex_count and mesh.info["complete"]
    # Views, not copies: the array's memory belongs to the mesh.
    assert not mesh.vertices.flags.owndata and mesh.vertices.base is not None


@pytest.mark.parametrize("cut", [60, 300, 0.5, 0.9])
def test_prefixes_give_the_cli_mesh(tmp_path, stream, cut):
    n = cut if isinstance(cut, int) else int(cut * len(stream))
    mesh = isoz.decode(stream, max_bytes=n)
    assert not mesh.complete and mesh.info["bytes_used"] == n
    check_same_mesh(mesh, cli_mesh(tmp_path, stream, "--bytes", n))


def test_level_gives_the_cli_mesh(tmp_path, stream):
    levels = isoz.info(stream)["levels"]
    for level in (2, levels - 1):
        check_same_mesh(isoz.decode(stream, level=level), cli_mesh(tmp_path, stream, "--level", level))


def test_untrusted_streams_max_vertices_and_salvage(tmp_path, stream):
    whole = isoz.decode(stream)
    # The limit counts the stream's surface vertices (info's geometry_vertices,
    # before Dual Contouring splits any) and is exact: that many pass, one
    # less fails.
    v = whole.info["geometry_vertices"]
    assert isoz.decode(stream, max_vertices=v).vertex_count == whole.vertex_count
    with pytest.raises(ValueError, match="max-vertices"):
        isoz.decode(stream, max_vertices=v - 1)
    with pytest.raises(ValueError, match="max_vertices must be positive"):
        isoz.decode(stream, max_vertices=0)

    # An intact stream salvages to itself.
    same = isoz.decode(stream, salvage=True)
    assert not same.info["salvaged"] and same.info["bytes_kept"] == len(stream)
    assert np.array_equal(same.vertices, whole.vertices)

    # A flipped byte in the last chunk: the CLI's --salvage mesh, and the
    # prefix the info names.
    bad = bytearray(stream)
    bad[-3] ^= 0x40
    with pytest.raises(ValueError, match="CRC mismatch"):
        isoz.decode(bytes(bad))
    salvaged = isoz.decode(bytes(bad), salvage=True)
    info = salvaged.info
    assert info["salvaged"] and "CRC mismatch" in info["salvage_error"]
    assert 0 < info["bytes_kept"] < len(stream) and info["chunks_kept"] < info["chunks_total"]
    # The tangents (the last chunk) are dropped: the normals are the last chunk kept.
    assert info["last_chunk_kept"] == "geometry normals"
    assert info["chunks_kept"] == info["chunks_total"] - 1
    check_same_mesh(salvaged, cli_mesh(tmp_path, bytes(bad), "--salvage"))
    prefix = isoz.decode(stream, max_bytes=info["bytes_kept"])
    assert np.array_equal(salvaged.vertices, prefix.vertices)
    with pytest.raises(ValueError, match="without max_bytes and level"):
        isoz.decode(stream, max_bytes=100, salvage=True)


def test_stream_decoder_follows_the_prefixes(stream):
    d = isoz.StreamDecoder()
    assert d.current().vertex_count == 0 and not d.header_received
    step = len(stream) // 5 + 1
    for start in range(0, len(stream), step):
        d.append(stream[start:start + step])
        n = min(start + step, len(stream))
        got = d.current()
        want = isoz.decode(stream, max_bytes=n)
        assert np.array_equal(got.vertices, want.vertices)
        assert np.array_equal(got.face_vertices, want.face_vertices)
        assert np.array_equal(got.face_offsets, want.face_offsets)
    assert d.complete and d.current().complete
    assert np.array_equal(d.current().vertices, isoz.decode(stream).vertices)


def test_info_is_the_cli_json(tmp_path, stream):
    path = tmp_path / "s.isoz"
    path.write_bytes(stream)
    assert isoz.info(stream) == json.loads(run_isoz("info", path, "--json").stdout)
    assert isoz.info(path) == isoz.info(stream)


def test_mesh_info_has_the_header_and_chunks_of_the_bytes_decoded(tmp_path, stream):
    # A whole decode: info --json's "header" and "chunks".
    whole = isoz.info(stream)
    mesh = isoz.decode(stream)
    assert mesh.info["header"] == whole["header"] and mesh.info["chunks"] == whole["chunks"]
    # A prefix: the chunks present, the last cut, as `isoz info --headers` of the cut file.
    n = len(stream) // 2
    cut = tmp_path / "cut.isoz"
    cut.write_bytes(stream[:n])
    headers = json.loads(run_isoz("info", cut, "--headers", "--json").stdout)
    prefix = isoz.decode(stream, max_bytes=n).info
    assert prefix["header"] == whole["header"] and prefix["chunks"] == headers["chunks"]
    assert len(prefix["chunks"]) < len(whole["chunks"]) and not prefix["chunks"][-1]["complete"]
    # The streaming decoder's current mesh, at the same prefix.
    d = isoz.StreamDecoder()
    d.append(stream[:n])
    assert d.current().info["chunks"] == headers["chunks"]
    # A salvaged decode: the chunks kept.
    bad = bytearray(stream)
    bad[-3] ^= 0x40
    salvaged = isoz.decode(bytes(bad), salvage=True).info
    assert [c["name"] for c in salvaged["chunks"]] == [c["name"] for c in whole["chunks"][:salvaged["chunks_kept"]]]


def test_mesh_write(tmp_path, stream):
    mesh = isoz.decode(stream)
    mesh.write(str(tmp_path / "py.obj"))
    src = tmp_path / "s.isoz"
    src.write_bytes(stream)
    run_isoz("decode", src, "-o", tmp_path / "cli.obj", "-q")
    assert (tmp_path / "py.obj").read_bytes() == (tmp_path / "cli.obj").read_bytes()


# ---------------------------------------------------------------- pyopenvdb

# A dependency of the suite (.ci/install-deps.sh, python3-openvdb): missing, the
# module fails to import and every test of it fails, instead of skipping.
import pyopenvdb  # noqa: E402


def test_the_bridge_is_built():
    # Debian has Boost.Python: grids cross in memory, no temporary file.
    assert isoz._isoz.pyopenvdb_bridge


def test_float_grid_gives_the_cli_bytes_of_its_file(tmp_path):
    path = data("vdb", "sphere.vdb")
    grid = pyopenvdb.read(path, pyopenvdb.readAllGridMetadata(path)[0].name)
    assert isinstance(grid, pyopenvdb.FloatGrid)
    assert isoz.encode(grid) == cli_encode(tmp_path, path)
    assert isoz.encode(grid, iso=0.05, bins_normal=30) == cli_encode(tmp_path, path, "--iso", "0.05", "--bins-normal", "30")


def test_grid_made_in_python_round_trips(tmp_path):
    grid = pyopenvdb.createLevelSetSphere(radius=10.0, center=(1, 2, 3), voxelSize=0.5)
    grid.name = "ball"
    bytes_in_memory = isoz.encode(grid)
    file = tmp_path / "ball.vdb"
    pyopenvdb.write(str(file), grids=[grid])
    assert bytes_in_memory == cli_encode(tmp_path, file)
    mesh = isoz.decode(bytes_in_memory)
    r = np.linalg.norm(mesh.vertices - [1, 2, 3], axis=1)
    assert abs(r.mean() - 10) < 0.1 and r.max() < 10.5


def assert_same_active_values(grid, other):
    """The two grids' active voxels span the same box and hold the same values."""
    lo, hi = other.evalActiveVoxelBoundingBox()
    assert grid.evalActiveVoxelBoundingBox() == (lo, hi)
    shape = tuple(h - l + 1 for l, h in zip(lo, hi))
    a, b = np.zeros(shape, np.float32), np.zeros(shape, np.float32)
    grid.copyToArray(a, ijk=lo)
    other.copyToArray(b, ijk=lo)
    assert np.array_equal(a, b)


def test_decode_to_grid_is_the_cli_level_set(tmp_path):
    path = data("vdb", "sphere.vdb")
    stream = cli_encode(tmp_path, path)
    grid = isoz.decode_to_grid(stream)
    assert isinstance(grid, pyopenvdb.FloatGrid)
    assert grid.gridClass == pyopenvdb.GridClass.LEVEL_SET
    src, out = tmp_path / "s.isoz", tmp_path / "cli.vdb"
    src.write_bytes(stream)
    run_isoz("decode", src, "-o", out, "-q")
    cli = pyopenvdb.read(str(out), pyopenvdb.readAllGridMetadata(str(out))[0].name)
    assert grid.name == cli.name
    assert grid.transform.voxelSize() == cli.transform.voxelSize()
    assert grid.activeVoxelCount() == cli.activeVoxelCount()
    assert_same_active_values(grid, cli)
    # And it encodes again, from memory.
    assert len(isoz.decode(isoz.encode(grid)).vertices) > 0


def test_decode_to_grid_of_a_prefix_is_the_cli_level_set(tmp_path):
    # A prefix within the octree's levels: the local band of its mesh, signed
    # by the mesh's pseudo-normals (band_grid.h), in Python as in isoz decode.
    stream = cli_encode(tmp_path, data("vdb", "sphere.vdb"))
    n = len(stream) // 20
    grid = isoz.decode_to_grid(stream, max_bytes=n)
    src, out = tmp_path / "s.isoz", tmp_path / "prefix.vdb"
    src.write_bytes(stream)
    assert "signed by its pseudo-normals" in run_isoz("decode", src, "-o", out, "--bytes", str(n)).stdout
    cli = pyopenvdb.read(str(out), pyopenvdb.readAllGridMetadata(str(out))[0].name)
    assert grid.activeVoxelCount() == cli.activeVoxelCount() > 1000
    assert_same_active_values(grid, cli)


# ---------------------------------------------------------------- errors

def test_errors_are_value_errors_with_the_cli_message(tmp_path):
    missing = str(tmp_path / "nothing.vdb")
    with pytest.raises(ValueError) as e:
        isoz.encode(missing)
    assert str(e.value) == cli_error("encode", missing, "-o", tmp_path / "x.isoz")

    raw = data("volumes", "head_mr_vtk_48x62x42_uint8.raw.gz")
    with pytest.raises(ValueError) as e:
        isoz.encode(raw)
    assert str(e.value) == cli_error("encode", raw, "-o", tmp_path / "x.isoz")
    message = cli_error("encode", raw, "--iso", "1000", "-o", tmp_path / "x.isoz")
    with pytest.raises(ValueError) as e:
        isoz.encode(raw, iso=1000)
    assert str(e.value) == message
    # An array has no file name: its message names the grid.
    with pytest.raises(ValueError) as e:
        isoz.encode(raw_volume(raw, np.uint8), iso=1000, name=stem(raw))
    assert str(e.value) == message.replace(stem(raw) + ".raw.gz", stem(raw))

    stream = cli_encode(tmp_path, raw, "--iso", "70")
    bad = bytearray(stream)
    bad[len(bad) // 2] ^= 0x40
    (tmp_path / "bad.isoz").write_bytes(bytes(bad))
    with pytest.raises(ValueError) as e:
        isoz.decode(bytes(bad))
    assert str(e.value) == cli_error("decode", tmp_path / "bad.isoz", "-o", tmp_path / "x.ply")
    with pytest.raises(ValueError) as e:
        isoz.info(bytes(bad))
    assert str(e.value) == cli_error("info", tmp_path / "bad.isoz")

    (tmp_path / "cut.isoz").write_bytes(stream[:len(stream) // 2])
    with pytest.raises(ValueError) as e:
        isoz.decode(stream[:len(stream) // 2])
    assert str(e.value) == cli_error("decode", tmp_path / "cut.isoz", "-o", tmp_path / "x.ply")
    with pytest.raises(ValueError) as e:
        isoz.decode(b"not an isoz stream")
    (tmp_path / "junk.isoz").write_bytes(b"not an isoz stream")
    assert str(e.value) == cli_error("info", tmp_path / "junk.isoz")


def test_bad_arguments_raise_value_errors():
    vol = sphere_volume(16, np.uint8)
    for kwargs, words in [
        ({"iso": 100, "inside": "left"}, "inside must be"),
        ({"iso": 100, "contexts": "mine"}, "contexts must be"),
        ({"iso": 100, "bins_normal": 300}, "bins_normal must be in 2..255"),
        ({"iso": 100, "placement": "middle"}, "placement"),
        ({"iso": 100, "order": "yxz"}, "order must be"),
        ({}, "need --iso"),
    ]:
        with pytest.raises(ValueError, match=words):
            isoz.encode(vol, **kwargs)
    with pytest.raises(ValueError, match="3-D"):
        isoz.encode(np.zeros((4, 4), np.uint8), iso=1)
    with pytest.raises(ValueError, match="uint8, int16, uint16 or float32"):
        isoz.encode(np.zeros((4, 4, 4), np.float64), iso=1)
    with pytest.raises(ValueError, match="at most one of max_bytes and level"):
        isoz.decode(b"", max_bytes=10, level=1)
    with pytest.raises(ValueError, match="cannot open"):
        isoz.decode("/nonexistent/x.isoz")


def test_without_the_bridge_grids_go_through_files(tmp_path, monkeypatch):
    grid = pyopenvdb.createLevelSetSphere(radius=8.0, voxelSize=0.5)
    grid.name = "ball"
    in_memory = isoz.encode(grid)
    level_set = isoz.decode_to_grid(in_memory)
    monkeypatch.setattr(isoz._isoz, "pyopenvdb_bridge", False)
    assert isoz.encode(grid) == in_memory
    from_file = isoz.decode_to_grid(in_memory)
    assert from_file.name == level_set.name and from_file.activeVoxelCount() == level_set.activeVoxelCount()
    assert from_file.evalActiveVoxelBoundingBox() == level_set.evalActiveVoxelBoundingBox()
    with pytest.raises(ValueError, match="float grids"):
        isoz.encode(pyopenvdb.BoolGrid())


# ---------------------------------------------------------------- sequences

def moving_volumes(count=4, n=40):
    """A ball drifting half a voxel a frame, as uint16 arrays a[z, y, x]."""
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    frames = []
    for k in range(count):
        r = np.sqrt((x - n / 2 - 0.5 * k) ** 2 + (y - n / 2) ** 2 + (z - n / 2) ** 2)
        frames.append((1000 * np.clip(1 - r / (n / 2.5), 0, 1)).astype(np.uint16))
    return frames


def test_sequence_of_arrays_gives_the_cli_sequence_of_files(tmp_path):
    frames = moving_volumes()
    paths = []
    for k, a in enumerate(frames):
        p = tmp_path / ("frame_%d_40x40x40_uint16.raw" % k)
        a.tofile(p)
        paths.append(p)
    data = isoz.encode_sequence(frames, iso=300, key_interval=3, always_inter=True, name="frame")
    out = tmp_path / "cli.isozs"
    run_isoz("encode", "--sequence", *paths, "--iso", 300, "--key-interval", 3, "--always-inter", "-o", out, "-q")
    # The CLI names each grid after its file; the arrays are all "frame": compare the meshes.
    cli = out.read_bytes()
    dec, cli_dec = isoz.SequenceDecoder(data), isoz.SequenceDecoder(cli)
    data_path = tmp_path / "py.isozs"
    data_path.write_bytes(data)
    cli_info = json.loads(run_isoz("info", data_path, "--json").stdout)
    assert dec.frame_count == cli_dec.frame_count == 4
    assert [dec.is_key(k) for k in range(4)] == [True, False, False, True]
    for k in [0, 1, 2, 3, 1]:
        mesh = dec.frame(k)
        assert mesh.complete and mesh.info["frame"] == k and mesh.info["key"] == dec.is_key(k)
        # The frame's stream's header and chunks, as `isoz info --json` gives them.
        assert mesh.info["header"] == cli_info["frames"][k]["header"]
        assert mesh.info["chunks"] == cli_info["frames"][k]["chunks"]
        assert np.array_equal(mesh.vertices, cli_dec.frame(k).vertices)
        # The command line's --frame decode is the same mesh.
        run_isoz("decode", out, "--frame", k, "-o", tmp_path / "f.obj", "-q")
        check_same_mesh(mesh, read_obj(tmp_path / "f.obj"))
    assert np.array_equal(isoz.decode_frame(data, 2).faces, dec.frame(2).faces)


def test_nearest_bins_costs_bytes_and_both_stay_within_the_error_of_the_input_sphere():
    # The input is the exact distance to a sphere (radius R, voxel 1): the
    # decoded vertices are compared with it, not with another decode.
    # Barycenter placement (a volume's default) is within kappa h^2 / 2 + 1e-3 h
    # of the surface (tests/accuracy/exact_surface_test.cpp, kappa = 1 / (R - 2
    # sqrt(3)) near it); --error E puts each residual within E along the normal
    # and 2.5 E along each tangent, the default optimised tangent bins within 3 x
    # 2.5 E (docs/FORMAT.md).
    n, R, E = 40, 11.3, 0.02
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    c = np.array([n / 2 + 0.137, n / 2 - 0.211, n / 2 + 0.093])
    volume = (R - np.sqrt((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2)).astype(np.float32)
    default = isoz.encode(volume, iso=0, inside="above", error=E)
    nearest = isoz.encode(volume, iso=0, inside="above", error=E, nearest_bins=True)
    assert len(nearest) > len(default)
    a, b = isoz.decode(default), isoz.decode(nearest)
    assert np.array_equal(a.faces, b.faces)
    assert not np.array_equal(a.vertices, b.vertices)
    place = 0.5 / (R - 2 * np.sqrt(3)) + 1e-3 + 1e-5
    for mesh, tangent in ((b, 2.5 * E), (a, 3 * 2.5 * E)):
        off = np.abs(np.linalg.norm(mesh.vertices.astype(np.float64) - c, axis=1) - R)
        bound = place + np.sqrt(2 * tangent ** 2 + E ** 2)
        assert mesh.vertices.shape[0] > 1000
        assert off.max() <= bound, (off.max(), bound)


def test_sequence_motion_and_geometry_reference_switch_contexts_not_vertices():
    frames = moving_volumes()
    streams = {}
    for motion in (True, False):
        for geometry_reference in (True, False):
            streams[motion, geometry_reference] = isoz.encode_sequence(
                frames, iso=300, always_inter=True, motion=motion, geometry_reference=geometry_reference,
                reference_tangents=False, nearest_bins=True)
    # Each switch changes what the inter frames are coded against...
    assert len(set(streams.values())) == 4
    # ... and none changes a vertex (with nearest bins: the default
    # rate-distortion optimised tangent bins follow the models, which differ;
    # and without reference tangents, which take a referenced vertex's
    # tangents from the previous frame).
    default = isoz.SequenceDecoder(streams[True, True])
    for data in streams.values():
        dec = isoz.SequenceDecoder(data)
        for k in range(dec.frame_count):
            assert not dec.is_key(k) or k == 0
            assert np.array_equal(dec.frame(k).vertices, default.frame(k).vertices)


def test_bad_options_raise_the_command_lines_message_in_pythons_words(tmp_path):
    # One rule and one message (EncodeOptions::validate, SequenceOptions::validate):
    # Python's ValueError is `isoz encode`'s error with the options as Python spells them.
    vol = sphere_volume(16, np.uint8)
    raw = tmp_path / "ball_16x16x16_uint8.raw"
    raw.write_bytes(vol.tobytes())
    out = tmp_path / "x.isoz"
    for kwargs, args in [
        ({"bins_tangent": 1}, ["--bins-tangent", "1"]),
        ({"bins_normal": 256}, ["--bins-normal", "256"]),
        ({"error": 5}, ["--error", "5"]),
        ({"error": 0.05, "bins_normal": 12}, ["--error", "0.05", "--bins-normal", "12"]),
    ]:
        expected = cli_error("encode", raw, "--iso", 100, *args, "-q", "-o", out)
        for cli, py in [("--bins-tangent/--bins-normal", "bins_tangent/bins_normal"), ("--bins-tangent", "bins_tangent"),
                        ("--bins-normal", "bins_normal"), ("--error", "error")]:
            expected = expected.replace(cli, py)
        with pytest.raises(ValueError) as e:
            isoz.encode(vol, iso=100, **kwargs)
        assert str(e.value) == expected
    expected = cli_error("encode", "--sequence", raw, raw, "--iso", 100, "--key-interval", 0, "-q", "-o",
                         tmp_path / "a.isozs")
    with pytest.raises(ValueError) as e:
        isoz.encode_sequence(moving_volumes(2), iso=300, key_interval=0)
    assert str(e.value) == expected.replace("--key-interval", "key_interval")


def test_sequence_errors_are_value_errors():
    with pytest.raises(ValueError, match="at least 1"):
        isoz.encode_sequence(moving_volumes(2), iso=300, key_interval=0)
    with pytest.raises(ValueError, match="not an isoz sequence"):
        isoz.SequenceDecoder(b"ISOZ" + bytes(40))
    data = isoz.encode_sequence(moving_volumes(2), iso=300)
    with pytest.raises(ValueError, match="has frames 0..1"):
        isoz.decode_frame(data, 2)
    with pytest.raises(ValueError, match="cut short"):
        isoz.SequenceDecoder(data[:len(data) - 10])


# ---------------------------------------------------------------- options of another input kind

@pytest.mark.parametrize("source,options,kind", [
    ("x.vdb", dict(sign="closed"), "meshes"),
    ("x.raw", dict(resolution=64), "meshes"),
    ("x.vdb", dict(shell=1.0), "meshes"),
    ("x.ply", dict(grid="surface"), ".vdb"),
    ("x.vdb", dict(dims=(4, 4, 4)), "raw volumes"),
    ("x.ply", dict(type="u8"), "raw volumes"),
])
def test_an_option_of_another_input_kind_is_a_value_error(tmp_path, source, options, kind):
    # As `isoz encode`: the check comes before the file is read.
    option = next(iter(options))
    with pytest.raises(ValueError, match="%s applies to %s" % (option, kind)):
        isoz.encode(str(tmp_path / source), iso=0.5, **options)
    with pytest.raises(ValueError, match="%s applies to %s" % (option, kind)):
        isoz.encode(sphere_volume(16), iso=500, **options)  # an array is no file of that kind either
