"""isoz: progressive compression of isosurfaces and OpenVDB level sets.

    import isoz, numpy as np
    data = isoz.encode("bunny.vdb")                        # bytes: an .isoz stream
    vol = np.fromfile("engine_256x256x128_uint8.raw", np.uint8).reshape(128, 256, 256)
    data = isoz.encode(vol, iso=50)                        # a[z, y, x], x fastest as in raw files
    mesh = isoz.decode(data)                               # mesh.vertices (N, 3), mesh.faces (F, 4)
    early = isoz.decode(data, max_bytes=2000)              # what a receiver has after 2,000 bytes
    isoz.info(data)["bits_per_vertex"]["total"]            # the fields of `isoz info --json`
    anim = isoz.encode_sequence(["f0.vdb", "f1.vdb", "f2.vdb"])  # .isozs bytes: frames against the frame before
    mesh = isoz.decode_frame(anim, 2)                      # or isoz.SequenceDecoder(anim).frame(k)

Bad input raises ValueError with the message `isoz` prints after "isoz: error: ".
"""

import builtins as _builtins
import json as _json
import os as _os
import tempfile as _tempfile

from . import _isoz

__version__ = _isoz.version
format_version = _isoz.format_version

__all__ = ["encode", "encode_sequence", "decode", "decode_frame", "decode_to_grid", "info", "StreamDecoder",
           "SequenceDecoder", "Mesh", "__version__"]

Mesh = _isoz.Mesh


def _mesh_info(self):
    """The stream info of a decoded mesh (dict): the fields of `isoz info --json`
    for the bytes decoded, plus bytes_used, complete, levels_complete, has_geometry,
    geometry_vertices, normals_decoded, tangents_decoded, faces."""
    return _json.loads(self.info_json)


Mesh.info = property(_mesh_info)
Mesh.__repr__ = lambda self: "<isoz.Mesh: %d vertices, %d faces%s>" % (
    self.vertex_count, self.face_count, "" if self.complete else ", a prefix")


def _settings(iso, inside, bins_tangent, bins_normal, placement, contexts, geometry, nearest_bins=False):
    s = _isoz.EncodeSettings()
    s.nearest_bins = bool(nearest_bins)
    s.iso = None if iso is None else float(iso)
    s.inside = inside
    s.bins_tangent = bins_tangent
    s.bins_normal = bins_normal
    s.placement = placement
    s.contexts = contexts
    s.geometry = bool(geometry)
    return s


def _is_pyopenvdb_grid(source):
    t = type(source)
    return t.__module__ == "pyopenvdb" and t.__name__.endswith("Grid")


def encode(source, iso=None, inside=None, *, error=None, bins_tangent=None, bins_normal=None, placement=None,
           contexts="isoz", order="zyx", name="volume", spacing=None, grid="", dims=None,
           type=None, resolution=None, geometry=True, nearest_bins=False, sign=None, shell=None):
    """Compresses an isosurface to .isoz bytes, as `isoz encode` does.

    source:  a path (.vdb, .raw[.gz], .ply/.obj/.off/.stl[.gz]); a 3-D numpy array of
             uint8, int16, uint16 or float32 samples; or a pyopenvdb.FloatGrid.
    iso, inside ('below' | 'above'), error (voxels: `--error`, the largest
             quantisation error along the normal; it chooses the bins),
             bins_tangent, bins_normal, placement ('qef' | 'barycenter'),
             contexts ('isoz' | 'paper'): the options of `isoz encode` (None:
             its defaults for the input).
    Arrays:  order 'zyx' (default) is a[z, y, x], x fastest, the raw file layout
             (np.fromfile(f, dtype).reshape(NZ, NY, NX)); 'xyz' is a[x, y, z].
             Any strides are read in place. `name` names the grid in the stream
             (the CLI uses the file stem), `spacing` is the voxel size (sx, sy, sz).
    Paths:   grid (.vdb grid name; default, as `isoz encode`: the first level
             set, else the first float grid; a fog volume defaults to iso 0.5,
             inside 'above'), dims (NX, NY, NZ) and type ('u8' ...) for raw
             files, resolution for meshes.
    Meshes:  sign ('auto' | 'closed' | 'winding' | 'shell', `--sign`) says how
             the inside is found (auto: closed meshes by flood fill, open or
             broken ones by winding number, sheets as a thin shell of
             half-width `shell` voxels); a UserWarning names the share of the
             mesh's area that did not arrive, when more than 1%.
    geometry=False is `--no-geometry`; nearest_bins=True is `--nearest-bins`
    (every residual in its nearest bin, no rate-distortion optimised tangents).
    Options after `inside` are keyword-only.
    """
    settings = _settings(iso, inside, bins_tangent, bins_normal, placement, contexts, geometry, nearest_bins)
    settings.error = None if error is None else float(error)
    settings.sign = sign
    settings.shell = None if shell is None else float(shell)
    if isinstance(source, (str, bytes, _os.PathLike)):
        path = _os.fsdecode(source)
        return _isoz.encode_path(path, settings, grid=grid, dims=None if dims is None else tuple(dims),
                                 type=type, resolution=resolution)
    _no_file_options(grid=grid, dims=dims, type=type, resolution=resolution, sign=sign, shell=shell)
    if _is_pyopenvdb_grid(source):
        return _encode_pyopenvdb(source, settings)
    import numpy as np
    array = np.asarray(source)
    return _isoz.encode_array(array, order, settings, name,
                              spacing=None if spacing is None else tuple(float(s) for s in spacing))


def _no_file_options(**given):
    """ValueError when an option of a file kind (grid for .vdb files, dims and
    type for raw files, resolution, sign and shell for meshes) is given with an
    array or a pyopenvdb grid, where it would do nothing. Returns False."""
    for option, value in given.items():
        if value is not None and value != "":
            kind = ".vdb files" if option == "grid" else "raw volumes" if option in ("dims", "type") else "meshes"
            raise ValueError("%s applies to %s read from a path only; this source is an array or a pyopenvdb grid"
                             % (option, kind))
    return False


def _encode_pyopenvdb(source, settings):
    if type(source).__name__ != "FloatGrid":
        raise ValueError("isoz encodes float grids; this is a pyopenvdb.%s" % type(source).__name__)
    if _isoz.pyopenvdb_bridge:
        out = _isoz.encode_vdb_object(source, settings)
        if out is None:
            raise ValueError("not a pyopenvdb.FloatGrid of this OpenVDB build")
        return out
    # Without the in-memory bridge: through a temporary .vdb file.
    import pyopenvdb
    with _tempfile.TemporaryDirectory() as d:
        path = _os.path.join(d, "grid.vdb")
        pyopenvdb.write(path, grids=[source])
        return _isoz.encode_path(path, settings, grid=source.name)


def encode_sequence(frames, iso=None, inside=None, *, key_interval=30, always_inter=False, error=None,
                    bins_tangent=None, bins_normal=None, placement=None, contexts="isoz", order="zyx", name="volume",
                    spacing=None, grid="", dims=None, type=None, resolution=None, geometry=True, motion=True,
                    geometry_reference=True, reference_tangents=True, nearest_bins=False):
    """Compresses the frames of an animation to .isozs bytes, as
    `isoz encode --sequence` does: each frame is coded against the one before
    it (a key frame every key_interval frames, and wherever a frame is smaller
    coded alone, unless always_inter).

    motion=False sends no block motion (`--no-motion`); geometry_reference=False
    codes inter frames' vertices as a key frame's (`--no-geometry-reference`);
    reference_tangents=False codes the tangent bins of vertices that have a
    previous vertex too (`--no-reference-tangents`; with it, inter frames
    decode to the same vertices as intra ones at the same settings).

    frames: a sequence of what `encode` takes (paths, 3-D numpy arrays or
    pyopenvdb.FloatGrids; they may be mixed), in order. Frames are built and
    coded one at a time, so a generator keeps only one frame in memory. The
    other options are `encode`'s, for every frame.
    """
    frames = list(frames)
    settings = _settings(iso, inside, bins_tangent, bins_normal, placement, contexts, geometry, nearest_bins)
    settings.error = None if error is None else float(error)
    enc = _isoz.SequenceEncoder(len(frames), settings, int(key_interval), bool(always_inter), bool(motion),
                                bool(geometry_reference), bool(reference_tangents))
    for source in frames:
        if isinstance(source, (str, bytes, _os.PathLike)):
            enc.add_path(_os.fsdecode(source), settings, grid=grid, dims=None if dims is None else tuple(dims),
                         type=type, resolution=resolution)
        elif _no_file_options(grid=grid, dims=dims, type=type, resolution=resolution) or _is_pyopenvdb_grid(source):
            if _isoz.pyopenvdb_bridge and enc.add_vdb_object(source, settings) is not None:
                continue
            if _builtins.type(source).__name__ != "FloatGrid":
                raise ValueError("isoz encodes float grids; this is a pyopenvdb.%s" % _builtins.type(source).__name__)
            import pyopenvdb
            with _tempfile.TemporaryDirectory() as d:
                path = _os.path.join(d, "grid.vdb")
                pyopenvdb.write(path, grids=[source])
                enc.add_path(path, settings, grid=source.name)
        else:
            import numpy as np
            enc.add_array(np.asarray(source), order, settings, name,
                          spacing=None if spacing is None else tuple(float(s) for s in spacing))
    return enc.bytes()


class SequenceDecoder:
    """The frames of .isozs bytes (or a path), as `isoz decode --frame K` gives
    them. frame(k) returns an isoz.Mesh (its info has "frame" and "key"); frames
    asked in order decode one step each, any other order from the frame's key
    frame. frame_count; is_key(k).
    """

    def __init__(self, data, max_vertices=None):
        self._d = _isoz.SequenceDecoder(_bytes_of(data), max_vertices=max_vertices)

    @property
    def frame_count(self):
        return self._d.frame_count

    def is_key(self, k):
        return self._d.is_key(k)

    def frame(self, k):
        return self._d.frame(k)


def decode_frame(data, frame, max_vertices=None):
    """Frame `frame` of .isozs bytes (or a path) as an isoz.Mesh (decodes from its key frame)."""
    return SequenceDecoder(data, max_vertices=max_vertices).frame(frame)


def decode(data, max_bytes=None, level=None, max_vertices=None, salvage=False):
    """Decodes .isoz bytes (or a prefix) to an isoz.Mesh, as `isoz decode` does.

    data: bytes (or any contiguous byte buffer), or a path to an .isoz file.
    max_bytes: use only the first max_bytes bytes (`--bytes`); level: the octree
    up to level chunk `level`, no geometry (`--level`). At most one of them.
    max_vertices: refuse streams of more surface vertices (`--max-vertices`;
    default 2**26; info["geometry_vertices"] counts them).
    salvage: a damaged stream gives the mesh of its longest intact prefix
    (`--salvage`); info then has salvaged, bytes_kept, chunks_kept,
    chunks_total, last_chunk_kept (the last whole chunk kept, by its layout
    name: "octree level 4", "geometry normals"; "" when none is whole) and
    salvage_error (why the whole stream did not decode).

    Mesh: vertices (N, 3) float64 world space; faces (F, K) int32, one polygon
    per row (quads; -1 pads triangles of prefixes and K > 4 only where a doubled
    edge was split); face_offsets / face_vertices, the same faces without
    padding; triangles() (T, 3); complete; info (dict); write(path).
    """
    return _isoz.decode(_bytes_of(data), max_bytes=max_bytes, level=level, max_vertices=max_vertices,
                        salvage=salvage)


def decode_to_grid(data, max_bytes=None):
    """Decodes .isoz bytes to a pyopenvdb.FloatGrid: a narrow-band level set
    (half width 3 voxels) on the stream's own transform, as `isoz decode -o x.vdb`."""
    import pyopenvdb  # registers the grid types the bridge hands over
    data = _bytes_of(data)
    if _isoz.pyopenvdb_bridge:
        return _isoz.decode_to_grid(data, max_bytes=max_bytes)
    with _tempfile.TemporaryDirectory() as d:
        path = _os.path.join(d, "grid.vdb")
        _isoz.decode_to_vdb_file(data, path, max_bytes=max_bytes)
        return pyopenvdb.readAll(path)[0][0]


def info(data):
    """The dict `isoz info --json` prints for these bytes (or an .isoz path)."""
    return _json.loads(_isoz.info_json(_bytes_of(data)))


class StreamDecoder:
    """Decodes a stream while it arrives: append(chunk) any number of bytes,
    current() -> isoz.Mesh of what they determine (watertight at every prefix;
    empty before the header has arrived)."""

    def __init__(self):
        self._d = _isoz.StreamDecoder()

    def append(self, chunk):
        self._d.append(chunk)

    def current(self):
        return self._d.current()

    @property
    def bytes_received(self):
        return self._d.bytes_received

    @property
    def header_received(self):
        return self._d.header_received

    @property
    def complete(self):
        return self._d.complete


def _bytes_of(data):
    if isinstance(data, (str, _os.PathLike)):
        try:
            with open(data, "rb") as f:
                return f.read()
        except OSError:
            raise ValueError("cannot open " + _os.fsdecode(data)) from None
    return data
