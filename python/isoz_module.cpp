// isoz._isoz: the C++ half of the Python module (python/isoz/__init__.py is
// the documented front). Everything per element happens here; arrays are
// handed to numpy without copies where the data already has numpy's layout.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/core/octree/point_signs.h"
#include "isoz/decoder.h"
#include "isoz/encode.h"
#include "isoz/input.h"
#include "isoz/input/option_scope.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/levelset/level_set_output.h"
#include "isoz/mesh_io.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/stream_report.h"  // the fields of `isoz info --json`
#include "isoz/sequence.h"
#include "isoz/stream_decoder.h"
#include "isoz/version.h"
#ifdef ISOZ_PYOPENVDB_BRIDGE
#include "pyopenvdb_bridge.h"
#endif

namespace py = pybind11;

namespace isoz::python {
namespace {

// ---------------------------------------------------------------- encoding

// The options of `isoz encode`.
struct EncodeSettings {
  std::optional<double> iso;
  std::optional<double> error;  // --error E: largest normal quantisation error, voxels
  std::optional<std::string> inside;
  std::optional<int> binsTangent, binsNormal;
  std::optional<std::string> placement;
  std::string contexts = "isoz";
  bool geometry = true;
  bool nearestBins = false;         // --nearest-bins
  std::optional<std::string> sign;  // meshes: --sign auto|closed|winding|shell
  std::optional<double> shell;      // meshes: --shell W
};

InputOptions inputOptions(const EncodeSettings& s) {
  InputOptions o;
  o.iso = s.iso;
  if (s.inside) {
    if (*s.inside != "below" && *s.inside != "above")
      throw InputError("inside must be 'below' (value <= iso) or 'above' (value >= iso), not '" + *s.inside + "'");
    o.inside = *s.inside == "below" ? Inside::Below : Inside::Above;
  }
  if (s.sign) {
    if (*s.sign == "auto")
      o.sign = MeshSign::Auto;
    else if (*s.sign == "closed")
      o.sign = MeshSign::Closed;
    else if (*s.sign == "winding")
      o.sign = MeshSign::Winding;
    else if (*s.sign == "shell")
      o.sign = MeshSign::Shell;
    else
      throw InputError("sign must be 'auto', 'closed', 'winding' or 'shell', not '" + *s.sign + "'");
  }
  if (s.shell) {
    if (!(*s.shell >= 0.05 && *s.shell <= 16)) throw InputError("shell must be between 0.05 and 16 voxels");
    o.shellHalfWidth = *s.shell;
  }
  return o;
}

// The options checked as `isoz encode` checks them (EncodeOptions::validate),
// the messages naming them as Python does.
InputEncodeOptions encodeOptions(const EncodeSettings& s) {
  if (s.contexts != "isoz" && s.contexts != "paper")
    throw InputError("contexts must be 'isoz' or 'paper', not '" + s.contexts + "'");
  InputEncodeOptions o;
  EncodeOptions& e = o.codec;
  e.scheme = s.contexts == "paper" ? ContextScheme::Paper : ContextScheme::Isoz;
  if (s.binsTangent) e.binsTangent = *s.binsTangent;
  if (s.binsNormal) e.binsNormal = *s.binsNormal;
  if (s.error) e.normalError = *s.error;
  if (s.nearestBins) e.rdoTangent = 0, e.rdoReferencedNormal = 0;
  o.geometry = s.geometry;
  if (s.placement) o.placement = parsePlacement(*s.placement);
  o.given.error = s.error.has_value();
  o.given.bins = s.binsTangent || s.binsNormal;
  o.given.names = {"error", "bins_tangent", "bins_normal", "bins_tangent/bins_normal", "geometry=False"};
  o.validate();
  return o;
}

// What `isoz encode` does after loading (encodeInput), without the GIL. The
// caller keeps a reference to a pyopenvdb grid, which it releases with the
// GIL; encodeInput only drops `in`'s own.
py::bytes encodeLoaded(InputGrid& in, const EncodeSettings& s) {
  const InputEncodeOptions options = encodeOptions(s);
  std::vector<std::uint8_t> bytes;
  {
    py::gil_scoped_release nogil;
    bytes = encodeInput(in, options).bytes;
  }
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

InputGrid loadPath(const std::string& path, const EncodeSettings& s, const std::string& grid,
                   const std::optional<std::array<int, 3>>& dims, const std::optional<std::string>& type,
                   const std::optional<int>& resolution) {
  // As `isoz encode`: an option of another input kind is an error, not a no-op.
  if (!grid.empty()) input::requireOptionKind(path, InputKind::Vdb, "grid");
  if (dims) input::requireOptionKind(path, InputKind::Raw, "dims");
  if (type) input::requireOptionKind(path, InputKind::Raw, "type");
  if (resolution) input::requireOptionKind(path, InputKind::Mesh, "resolution");
  if (s.sign) input::requireOptionKind(path, InputKind::Mesh, "sign");
  if (s.shell) input::requireOptionKind(path, InputKind::Mesh, "shell");
  InputOptions o = inputOptions(s);
  o.gridName = grid;
  o.dims = dims;
  if (type) {
    if (*type == "u8")
      o.type = SampleType::U8;
    else if (*type == "i16")
      o.type = SampleType::I16;
    else if (*type == "u16")
      o.type = SampleType::U16;
    else if (*type == "f32")
      o.type = SampleType::F32;
    else
      throw InputError("type must be u8, i16, u16 or f32 (got '" + *type + "')");
  }
  if (resolution) o.resolution = *resolution;
  InputGrid in;
  {
    py::gil_scoped_release nogil;
    in = loadInput(path, o);
  }
  // A mesh whose surface is not all encoded: a Python warning (an error under -W error).
  for (const std::string& w : in.warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
  return in;
}

py::bytes encodePath(const std::string& path, const EncodeSettings& s, const std::string& grid,
                     const std::optional<std::array<int, 3>>& dims, const std::optional<std::string>& type,
                     const std::optional<int>& resolution) {
  InputGrid in = loadPath(path, s, grid, dims, type, resolution);
  return encodeLoaded(in, s);
}

// A 3-D numpy array of u8, i16, u16 or f32 samples, read in place (any strides).
// order "zyx": a[z, y, x], x fastest as in raw files (np.fromfile(...).reshape(NZ, NY, NX));
// order "xyz": a[x, y, z].
InputGrid loadArray(const py::array& a, const std::string& order, const EncodeSettings& s, const std::string& name,
                    const std::optional<std::array<double, 3>>& spacing) {
  if (a.ndim() != 3) throw InputError("a volume must be a 3-D array, not " + std::to_string(a.ndim()) + "-D");
  if (order != "zyx" && order != "xyz")
    throw InputError("order must be 'zyx' (a[z, y, x]) or 'xyz', not '" + order + "'");
  const py::dtype dt = a.dtype();
  const char kind = dt.kind();
  const char byteorder = dt.attr("byteorder").cast<std::string>()[0];
  if (byteorder == '>')
    throw InputError("big-endian samples: convert them first, e.g. a.astype(a.dtype.newbyteorder('='))");
  VolumeView v;
  if (kind == 'u' && dt.itemsize() == 1)
    v.type = SampleType::U8;
  else if (kind == 'i' && dt.itemsize() == 2)
    v.type = SampleType::I16;
  else if (kind == 'u' && dt.itemsize() == 2)
    v.type = SampleType::U16;
  else if (kind == 'f' && dt.itemsize() == 4)
    v.type = SampleType::F32;
  else
    throw InputError("volume samples must be uint8, int16, uint16 or float32 (the raw types), not " +
                     py::str(dt).cast<std::string>() + "; convert with a.astype(numpy.float32)");
  const int x = order == "zyx" ? 2 : 0, z = 2 - x;
  v.data = a.data();
  v.dims = {int(a.shape(x)), int(a.shape(1)), int(a.shape(z))};
  v.strides = {a.strides(x), a.strides(1), a.strides(z)};
  InputOptions o = inputOptions(s);
  o.spacing = spacing;
  InputGrid in;
  {
    py::gil_scoped_release nogil;  // `a` stays referenced by the caller
    in = loadVolume(v, o, name);
  }
  return in;
}

py::bytes encodeArray(const py::array& a, const std::string& order, const EncodeSettings& s, const std::string& name,
                      const std::optional<std::array<double, 3>>& spacing) {
  InputGrid in = loadArray(a, order, s, name, spacing);
  return encodeLoaded(in, s);
}

// `isoz encode --sequence`, one frame at a time: each frame is built, coded
// against the one before it and dropped (the encoder keeps its octree).
class SequenceEncoderPy {
 public:
  SequenceEncoderPy(std::uint32_t frames, const EncodeSettings& s, int keyInterval, bool alwaysInter, bool motion,
                    bool geometryReference, bool referenceTangents) {
    if (frames == 0) throw InputError("a sequence needs at least one frame");
    SequenceOptions so;
    so.keyInterval = keyInterval;
    so.keepCheaper = !alwaysInter;
    so.motion = motion;
    so.geometryReference = geometryReference;
    so.referenceTangents = referenceTangents;
    so.validate({"key_interval", "motion_block"});  // the rule and message of `isoz encode --key-interval`
    encoder_ = std::make_unique<InputSequenceEncoder>(frames, encodeOptions(s), so);
    frames_ = frames;
  }
  // Returns whether the frame became a key frame. As encodeLoaded, the
  // caller keeps a pyopenvdb grid's reference.
  bool add(InputGrid& in) {
    if (encoder_->framesAdded() == frames_)
      throw InputError("this sequence was announced with " + std::to_string(frames_) + " frames");
    py::gil_scoped_release nogil;
    return encoder_->add(in).stats.key;
  }
  py::bytes bytes() const {
    if (encoder_->framesAdded() != frames_)
      throw InputError(std::to_string(encoder_->framesAdded()) + " of " + std::to_string(frames_) + " frames added");
    const std::vector<std::uint8_t>& b = encoder_->bytes();
    return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
  }

 private:
  std::unique_ptr<InputSequenceEncoder> encoder_;
  std::uint32_t frames_ = 0;
};

// -------------------------------------------------------------- decoding

std::vector<std::uint8_t> bytesOf(const py::buffer& data) {
  const py::buffer_info b = data.request();
  if (b.ndim > 1 || (b.ndim == 1 && b.strides[0] != b.itemsize))
    throw InputError("stream data must be bytes (or a contiguous 1-D buffer)");
  const auto* p = static_cast<const std::uint8_t*>(b.ptr);
  return std::vector<std::uint8_t>(p, p + std::size_t(b.size * b.itemsize));
}

// Prefix options of `isoz decode --bytes / --level`.
DecodeOptions decodeOptions(const std::vector<std::uint8_t>& bytes, const std::optional<long long>& maxBytes,
                            const std::optional<int>& level) {
  if (maxBytes && level) throw InputError("give at most one of max_bytes and level");
  DecodeOptions opt;
  if (maxBytes) {
    if (*maxBytes < 0) throw InputError("max_bytes must not be negative");
    opt.maxBytes = std::size_t(*maxBytes);
    opt.allowPrefix = true;
  }
  if (level) {
    const ParsedStream p = parseStream(bytes.data(), bytes.size(), true);
    const std::optional<std::size_t> end = bytesThroughLevel(p, *level);
    if (!end)
      throw InputError("level must be in 0.." + std::to_string(p.header.domain.levels - 1) +
                       " (the octree level chunks of this stream)");
    opt.maxBytes = *end;
    opt.allowPrefix = true;
  }
  return opt;
}

// A decoded surface as Python sees it: world-space polygons plus the stream info.
struct Mesh {
  PolygonMesh mesh;
  bool complete = false;
  std::string infoJson;
};

// `stream`: the bytes decoded, the first bytesUsed of them (a prefix, a
// salvaged stream's kept chunks): their "header" and "chunks" as `isoz info
// --json` gives them. `extra`: fields added to the stream info (a salvaged
// decode's).
std::string infoJson(const DecodedSurface& s, const std::uint8_t* stream, std::size_t bytesUsed,
                     const nlohmann::json& extra = nlohmann::json::object()) {
  const Decoded& d = s.decoded;
  report::StreamSummary summary;
  summary.header = d.header;
  summary.stats = d.stats;
  summary.vertices = s.mesh.vertexCount();
  summary.layout = parseStream(stream, bytesUsed, /*allowPrefix=*/true);
  nlohmann::json j = report::toJson(summary);
  j["bytes_used"] = bytesUsed;
  j["complete"] = d.complete;
  j["levels_complete"] = d.levelsComplete;
  j["has_geometry"] = d.hasGeometry;
  j["geometry_vertices"] = d.surfaceVertices;
  j["normals_decoded"] = d.normalsDecoded;
  j["tangents_decoded"] = d.tangentsDecoded;
  j["faces"] = s.mesh.faceCount();
  j.update(extra);
  return report::jsonDump(j);
}

Mesh meshOf(DecodedSurface&& s, const std::uint8_t* stream, std::size_t bytesUsed,
            const nlohmann::json& extra = nlohmann::json::object()) {
  Mesh m;
  m.complete = s.decoded.complete;
  m.infoJson = infoJson(s, stream, bytesUsed, extra);
  m.mesh = std::move(s.mesh);
  return m;
}

// A sequence's frames (isoz decode --frame): the decoder keeps the bytes and
// the frame it decoded last, so frames in order decode one step each.
class SequenceDecoderPy {
 public:
  SequenceDecoderPy(const py::buffer& data, const std::optional<long long>& maxVertices) : bytes_(bytesOf(data)) {
    DecodeOptions o;
    if (maxVertices) {
      if (*maxVertices < 1) throw InputError("max_vertices must be positive");
      o.maxVertices = std::size_t(*maxVertices);
    }
    decoder_ = std::make_unique<SequenceDecoder>(bytes_.data(), bytes_.size(), o);
  }
  std::size_t frameCount() const { return decoder_->frameCount(); }
  bool isKey(std::size_t k) const {
    checkFrame(k);
    return decoder_->kind(k) == FrameKind::Key;
  }
  Mesh frame(std::size_t k) {
    checkFrame(k);
    py::gil_scoped_release nogil;
    const DecodedSurface& s = decoder_->frame(k);
    const SequenceFrameView& v = decoder_->container().frames[k];
    Mesh m;
    m.complete = s.decoded.complete;
    m.infoJson = infoJson(s, bytes_.data() + v.offset, v.length, {{"frame", k}, {"key", v.kind == FrameKind::Key}});
    m.mesh = s.mesh;  // the decoder keeps its copy: the next frame refers to it
    return m;
  }

 private:
  void checkFrame(std::size_t k) const {
    if (k >= decoder_->frameCount())
      throw InputError("frame " + std::to_string(k) + ": the sequence has frames 0.." +
                       std::to_string(decoder_->frameCount() - 1));
  }
  std::vector<std::uint8_t> bytes_;
  std::unique_ptr<SequenceDecoder> decoder_;
};

// `isoz decode --max-vertices / --salvage`: the limits and salvage of an
// untrusted stream. A salvaged mesh's info says what was kept.
Mesh decode(const py::buffer& data, const std::optional<long long>& maxBytes, const std::optional<int>& level,
            const std::optional<long long>& maxVertices, bool salvage) {
  const std::vector<std::uint8_t> bytes = bytesOf(data);
  py::gil_scoped_release nogil;
  if (salvage && (maxBytes || level))
    throw InputError(
        "salvage decodes the whole stream or its longest intact prefix: give it without max_bytes and level");
  DecodeOptions opt = decodeOptions(bytes, maxBytes, level);
  if (maxVertices) {
    if (*maxVertices < 1) throw InputError("max_vertices must be positive");
    opt.maxVertices = std::size_t(*maxVertices);
  }
  if (!salvage) {
    const std::size_t used = std::min(opt.maxBytes, bytes.size());
    // A whole stream as `isoz decode` does it: brick by brick, never the whole octree.
    if (!opt.allowPrefix && used == bytes.size())
      return meshOf(decodeSurfaceByBricks(bytes.data(), bytes.size(), opt), bytes.data(), used);
    return meshOf(decodeSurface(bytes.data(), bytes.size(), opt), bytes.data(), used);
  }
  SalvagedSurface s = salvageSurface(bytes.data(), bytes.size(), opt);
  const nlohmann::json salvaged = {
      {"salvaged", s.salvaged},        {"bytes_kept", s.bytesKept},          {"chunks_kept", s.chunksKept},
      {"chunks_total", s.chunksTotal}, {"last_chunk_kept", s.lastChunkKept}, {"salvage_error", s.error}};
  return meshOf(std::move(s.surface), bytes.data(), s.bytesKept, salvaged);
}

// A level set takes its voxels' signs from the octree when it is complete
// (a whole decode, a prefix past the octree's levels), else from the mesh
// (band_grid.h), as isoz decode does.
std::optional<SparseBitGrid> insideOf(const DecodedSurface& s) {
  if (!s.decoded.octree.complete()) return std::nullopt;
  return insidePoints(s.decoded.octree);
}

LevelSetOptions levelSetOptions(float halfWidth, const std::optional<double>& background, bool compress) {
  LevelSetOptions o;
  if (!(halfWidth > 0)) throw InputError("half_width must be a positive number of voxels");
  if (background && !(*background > 0)) throw InputError("background must be a positive distance");
  o.halfWidth = halfWidth, o.background = background, o.compress = compress;
  return o;
}

// A whole stream as `isoz decode -o x.vdb` does it (decodeLevelSet: the band
// brick by brick, the mesh never whole); a prefix through its mesh.
openvdb::FloatGrid::Ptr decodeGrid(const std::vector<std::uint8_t>& bytes, const std::optional<long long>& maxBytes,
                                   const LevelSetOptions& o) {
  const DecodeOptions opt = decodeOptions(bytes, maxBytes, std::nullopt);
  if (!opt.allowPrefix && std::min(opt.maxBytes, bytes.size()) == bytes.size())
    return decodeLevelSet(bytes.data(), bytes.size(), opt, o).grid;
  const DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
  const std::optional<SparseBitGrid> inside = insideOf(s);
  return levelSetGrid(s.mesh, s.decoded.header, inside ? &*inside : nullptr, o);
}

template <typename T>
py::array view(const py::object& owner, const std::vector<T>& v) {
  return py::array_t<T>({py::ssize_t(v.size())}, {py::ssize_t(sizeof(T))}, v.data(), owner);
}

// faces as one (F, K) int32 array, K the largest face size, short faces padded with -1.
py::array paddedFaces(const PolygonMesh& m) {
  std::size_t k = 3;
  for (std::size_t f = 0; f < m.faceCount(); ++f) k = std::max(k, m.faceSize(f));
  py::array_t<std::int32_t> out({py::ssize_t(m.faceCount()), py::ssize_t(k)});
  std::int32_t* o = out.mutable_data();
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    for (std::size_t i = 0; i < k; ++i) o[f * k + i] = i < m.faceSize(f) ? std::int32_t(v[i]) : -1;
  }
  return out;
}

py::array triangles(const PolygonMesh& m) {
  const PolygonMesh t = triangulated(m);
  py::array_t<std::uint32_t> out({py::ssize_t(t.faceCount()), py::ssize_t(3)});
  std::copy(t.faceVertices.begin(), t.faceVertices.end(), out.mutable_data());
  return out;
}

void translateErrors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) { PyErr_SetString(PyExc_ValueError, e.what()); } catch (const FormatError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const MeshIOError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const std::invalid_argument& e) { PyErr_SetString(PyExc_ValueError, e.what()); }
}

}  // namespace
}  // namespace isoz::python

PYBIND11_MODULE(_isoz, m) {
  using namespace isoz;
  using namespace isoz::python;
  m.doc() = "isoz: progressive compression of isosurfaces (the C++ half; see help(isoz))";
  m.attr("version") = versionString();
  m.attr("format_version") = formatVersionString();
  m.attr("dependency_versions") = dependencyVersions();
#ifdef ISOZ_PYOPENVDB_BRIDGE
  m.attr("pyopenvdb_bridge") = true;
#else
  m.attr("pyopenvdb_bridge") = false;
#endif
  py::register_exception_translator(&translateErrors);

  py::class_<EncodeSettings>(m, "EncodeSettings")
      .def(py::init<>())
      .def_readwrite("iso", &EncodeSettings::iso)
      .def_readwrite("error", &EncodeSettings::error)
      .def_readwrite("inside", &EncodeSettings::inside)
      .def_readwrite("bins_tangent", &EncodeSettings::binsTangent)
      .def_readwrite("bins_normal", &EncodeSettings::binsNormal)
      .def_readwrite("placement", &EncodeSettings::placement)
      .def_readwrite("contexts", &EncodeSettings::contexts)
      .def_readwrite("geometry", &EncodeSettings::geometry)
      .def_readwrite("nearest_bins", &EncodeSettings::nearestBins)
      .def_readwrite("sign", &EncodeSettings::sign)
      .def_readwrite("shell", &EncodeSettings::shell);

  m.def("encode_path", &encodePath, py::arg("path"), py::arg("settings"), py::arg("grid") = "",
        py::arg("dims") = std::nullopt, py::arg("type") = std::nullopt, py::arg("resolution") = std::nullopt);
  m.def("encode_array", &encodeArray, py::arg("array"), py::arg("order"), py::arg("settings"), py::arg("name"),
        py::arg("spacing") = std::nullopt);
  m.def("encode_vdb_object", [](py::object grid, const EncodeSettings& s) -> py::object {
#ifdef ISOZ_PYOPENVDB_BRIDGE
    openvdb::FloatGrid::Ptr g = floatGridFromPyopenvdb(grid.ptr());
    if (!g) return py::none();  // not a FloatGrid: the caller says so
    InputGrid in = inputFromGrid(g, inputOptions(s));
    py::bytes out = encodeLoaded(in, s);
    return std::move(out);  // `g` (and its Python reference) is released here, with the GIL
#else
    (void)grid, (void)s;
    throw std::logic_error("built without the pyopenvdb bridge");
#endif
  });

  py::class_<SequenceEncoderPy>(m, "SequenceEncoder")
      .def(py::init<std::uint32_t, const EncodeSettings&, int, bool, bool, bool, bool>(), py::arg("frames"),
           py::arg("settings"), py::arg("key_interval"), py::arg("always_inter"), py::arg("motion") = true,
           py::arg("geometry_reference") = true, py::arg("reference_tangents") = true)
      .def(
          "add_path",
          [](SequenceEncoderPy& e, const std::string& path, const EncodeSettings& s, const std::string& grid,
             const std::optional<std::array<int, 3>>& dims, const std::optional<std::string>& type,
             const std::optional<int>& resolution) {
            InputGrid in = loadPath(path, s, grid, dims, type, resolution);
            return e.add(in);
          },
          py::arg("path"), py::arg("settings"), py::arg("grid") = "", py::arg("dims") = std::nullopt,
          py::arg("type") = std::nullopt, py::arg("resolution") = std::nullopt)
      .def(
          "add_array",
          [](SequenceEncoderPy& e, const py::array& a, const std::string& order, const EncodeSettings& s,
             const std::string& name, const std::optional<std::array<double, 3>>& spacing) {
            InputGrid in = loadArray(a, order, s, name, spacing);
            return e.add(in);
          },
          py::arg("array"), py::arg("order"), py::arg("settings"), py::arg("name"), py::arg("spacing") = std::nullopt)
      .def("add_vdb_object",
           [](SequenceEncoderPy& e, py::object grid, const EncodeSettings& s) -> py::object {
#ifdef ISOZ_PYOPENVDB_BRIDGE
             openvdb::FloatGrid::Ptr g = floatGridFromPyopenvdb(grid.ptr());
             if (!g) return py::none();
             InputGrid in = inputFromGrid(g, inputOptions(s));
             return py::bool_(e.add(in));  // `g` is released after, with the GIL
#else
             (void)e, (void)grid, (void)s;
             throw std::logic_error("built without the pyopenvdb bridge");
#endif
           })
      .def("bytes", &SequenceEncoderPy::bytes);

  py::class_<SequenceDecoderPy>(m, "SequenceDecoder")
      .def(py::init<const py::buffer&, const std::optional<long long>&>(), py::arg("data"),
           py::arg("max_vertices") = std::nullopt)
      .def_property_readonly("frame_count", &SequenceDecoderPy::frameCount)
      .def("is_key", &SequenceDecoderPy::isKey)
      .def("frame", &SequenceDecoderPy::frame);

  py::class_<Mesh>(m, "Mesh", "A decoded surface; see isoz.decode")
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const PolygonMesh& pm = self.cast<const Mesh&>().mesh;
            return py::array_t<double>({py::ssize_t(pm.positions.size()), py::ssize_t(3)},
                                       {py::ssize_t(sizeof(Vec3)), py::ssize_t(sizeof(double))},
                                       pm.positions.empty() ? nullptr : pm.positions.data()->data(), self);
          },
          "(N, 3) float64, world space (a view: no copy)")
      .def_property_readonly(
          "face_offsets", [](py::object self) { return view(self, self.cast<const Mesh&>().mesh.faceStart); },
          "(F + 1,) uint32: face f is face_vertices[face_offsets[f]:face_offsets[f + 1]] (a view)")
      .def_property_readonly(
          "face_vertices", [](py::object self) { return view(self, self.cast<const Mesh&>().mesh.faceVertices); },
          "uint32 vertex indices of all faces, face after face (a view)")
      .def_property_readonly(
          "faces", [](const Mesh& self) { return paddedFaces(self.mesh); },
          "(F, K) int32, one polygon per row, counter-clockwise seen from outside; K is the largest face size "
          "(4: quads, unless a doubled edge was split), shorter faces padded with -1 (a triangle: [a, b, c, -1])")
      .def(
          "triangles", [](const Mesh& self) { return triangles(self.mesh); },
          "(T, 3) uint32: the faces split into triangles (quads along the shorter diagonal)")
      .def_property_readonly("vertex_count", [](const Mesh& self) { return self.mesh.vertexCount(); })
      .def_property_readonly("face_count", [](const Mesh& self) { return self.mesh.faceCount(); })
      .def_readonly("complete", &Mesh::complete, "True when the whole stream was decoded")
      .def_readonly("info_json", &Mesh::infoJson)
      .def(
          "write",
          [](const Mesh& self, const std::string& path, bool ascii, bool triangulate) {
            WriteOptions w;
            w.ascii = ascii;
            w.triangulate = triangulate;
            writeMesh(self.mesh, path, w);
          },
          py::arg("path"), py::arg("ascii") = false, py::arg("triangulate") = false,
          "Writes .ply/.obj/.off[.gz] as `isoz decode -o` does");

  m.def("decode", &decode, py::arg("data"), py::arg("max_bytes") = std::nullopt, py::arg("level") = std::nullopt,
        py::arg("max_vertices") = std::nullopt, py::arg("salvage") = false);
  m.def(
      "decode_to_vdb_file",
      [](const py::buffer& data, const std::string& path, std::optional<long long> maxBytes, float halfWidth,
         std::optional<double> background, bool compress) {
        const std::vector<std::uint8_t> bytes = bytesOf(data);
        py::gil_scoped_release nogil;
        const LevelSetOptions o = levelSetOptions(halfWidth, background, compress);
        writeLevelSetFile(decodeGrid(bytes, maxBytes, o), path, o);
      },
      py::arg("data"), py::arg("path"), py::arg("max_bytes") = std::nullopt, py::arg("half_width") = 3.0f,
      py::arg("background") = std::nullopt, py::arg("compress") = true,
      "Decodes to an OpenVDB level set file, as `isoz decode -o x.vdb` (half_width in voxels; background in "
      "world units, default half_width voxels; compress: Blosc when OpenVDB has it, else zip)");
  m.def(
      "decode_to_grid",
      [](const py::buffer& data, std::optional<long long> maxBytes, float halfWidth,
         std::optional<double> background) -> py::object {
#ifdef ISOZ_PYOPENVDB_BRIDGE
        openvdb::FloatGrid::Ptr grid;
        {
          const std::vector<std::uint8_t> bytes = bytesOf(data);
          py::gil_scoped_release nogil;
          grid = decodeGrid(bytes, maxBytes, levelSetOptions(halfWidth, background, true));
        }
        PyObject* o = floatGridToPyopenvdb(grid);
        if (!o) throw py::error_already_set();
        return py::reinterpret_steal<py::object>(o);
#else
        (void)data, (void)maxBytes, (void)halfWidth, (void)background;
        throw std::logic_error("built without the pyopenvdb bridge");
#endif
      },
      py::arg("data"), py::arg("max_bytes") = std::nullopt, py::arg("half_width") = 3.0f,
      py::arg("background") = std::nullopt);

  m.def("info_json", [](const py::buffer& data) {
    const std::vector<std::uint8_t> bytes = bytesOf(data);
    py::gil_scoped_release nogil;
    const DecodedSurface surface = decodeSurface(bytes.data(), bytes.size());
    report::StreamSummary s;
    s.header = surface.decoded.header;
    s.stats = surface.decoded.stats;
    s.vertices = surface.mesh.vertexCount();
    s.layout = parseStream(bytes.data(), bytes.size());  // as `isoz info --json`: "header" and "chunks"
    return report::jsonDump(report::toJson(s));
  });

  py::class_<StreamDecoder>(m, "StreamDecoder")
      .def(py::init<>())
      .def("append",
           [](StreamDecoder& d, const py::buffer& chunk) {
             const std::vector<std::uint8_t> bytes = bytesOf(chunk);
             d.append(bytes);
           })
      .def("current",
           [](StreamDecoder& d) {
             // With the GIL held: two Python threads must not rebuild one decoder at once.
             Mesh m;
             const DecodedSurface& s = d.current();
             m.complete = s.decoded.complete;
             m.infoJson = d.headerReceived() ? infoJson(s, d.bytes().data(), d.bytesReceived()) : std::string("{}");
             m.mesh = s.mesh;  // a copy: the decoder keeps its own for the next rebuild
             return m;
           })
      .def_property_readonly("bytes_received", &StreamDecoder::bytesReceived)
      .def_property_readonly("header_received", &StreamDecoder::headerReceived)
      .def_property_readonly("complete", &StreamDecoder::complete)
      .def_property_readonly("stale", &StreamDecoder::stale);
}
