// The WebAssembly decoder's C interface (web/isoz.mjs wraps it; web/README.md).
//
// Standard C++ over isoz::decoder, compiled by emscripten without threads.
// Every call that decodes returns 0, or -1 with the decoder's message in
// isoz_last_error() (a FormatError's what()): nothing throws into JavaScript.
// A decoded surface is a Surface: float32 world positions, uint32 triangles
// (quads along their shorter diagonal), float32 vertex
// normals (area-weighted from the triangles), and an info array of doubles
// (kInfo*). JavaScript copies them out of the heap; isoz_*_delete frees.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/decoder.h"
#include "isoz/sequence.h"
#include "isoz/stream_decoder.h"

namespace {

// The info array's entries (web/isoz.mjs reads them by these indices).
enum Info {
  kInfoBytes,           // bytes decoded (of a stream; a sequence frame's stream length)
  kInfoLevelsComplete,  // octree level chunks fully decoded
  kInfoLevels,          // octree levels of the stream
  kInfoNormalsDecoded,  // vertices whose normal residual arrived
  kInfoComplete,        // 1 when every chunk decoded
  kInfoVertices,
  kInfoFaces,  // polygons of the decoder's mesh (before triangulation)
  kInfoTriangles,
  kInfoHeaderReceived,  // a stream decoder: 1 once the stream header is whole
  kInfoCount
};

std::string lastError;

struct Surface {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> indices;
  double info[kInfoCount] = {};

  void set(const isoz::DecodedSurface& s, std::size_t bytes) {
    const isoz::PolygonMesh& mesh = s.mesh;
    const std::size_t nv = mesh.vertexCount();
    positions.resize(3 * nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int a = 0; a < 3; ++a) positions[3 * v + std::size_t(a)] = float(mesh.positions[v][std::size_t(a)]);
    // Triangles for drawing: quads along their shorter diagonal, larger
    // polygons as a fan. (isoz::triangulated() also keeps a triangulation
    // manifold, which drawing does not need and which cost a third of the
    // decode here.) Normals: each triangle's cross product, summed at its corners.
    indices.clear();
    indices.reserve(2 * (mesh.faceVertices.size() - mesh.faceCount()));
    std::vector<double> n(3 * nv, 0.0);
    auto triangle = [&](std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
      indices.insert(indices.end(), {i0, i1, i2});
      const isoz::Vec3 &p0 = mesh.positions[i0], &p1 = mesh.positions[i1], &p2 = mesh.positions[i2];
      const double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      const double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      for (const std::uint32_t i : {i0, i1, i2})
        for (int a = 0; a < 3; ++a) n[3 * i + std::size_t(a)] += c[a];
    };
    auto dist2 = [&](std::uint32_t i, std::uint32_t j) {
      const isoz::Vec3 &p = mesh.positions[i], &q = mesh.positions[j];
      return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
    };
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
      const std::uint32_t* v = mesh.face(f);
      const std::size_t k = mesh.faceSize(f);
      if (k == 4 && dist2(v[1], v[3]) < dist2(v[0], v[2])) {
        triangle(v[0], v[1], v[3]);
        triangle(v[1], v[2], v[3]);
        continue;
      }
      for (std::size_t i = 1; i + 1 < k; ++i) triangle(v[0], v[i], v[i + 1]);
    }
    normals.resize(3 * nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const double len = std::sqrt(n[3 * v] * n[3 * v] + n[3 * v + 1] * n[3 * v + 1] + n[3 * v + 2] * n[3 * v + 2]);
      for (int a = 0; a < 3; ++a)
        normals[3 * v + std::size_t(a)] = len > 0 ? float(n[3 * v + std::size_t(a)] / len) : 0.f;
    }
    const isoz::Decoded& d = s.decoded;
    info[kInfoBytes] = double(bytes);
    info[kInfoLevelsComplete] = d.levelsComplete;
    info[kInfoLevels] = d.header.domain.levels;
    info[kInfoNormalsDecoded] = double(d.normalsDecoded);
    info[kInfoComplete] = d.complete ? 1 : 0;
    info[kInfoVertices] = double(mesh.vertexCount());
    info[kInfoFaces] = double(mesh.faceCount());
    info[kInfoTriangles] = double(indices.size() / 3);
    info[kInfoHeaderReceived] = 1;
  }
};

// Runs f; on an exception keeps its message and returns -1.
template <class F>
int guarded(F f) {
  try {
    f();
    return 0;
  } catch (const std::bad_alloc&) {
    lastError = "out of memory (the WebAssembly heap is full: the stream is too large for the browser)";
  } catch (const std::exception& e) { lastError = e.what(); }
  return -1;
}

isoz::DecodeOptions browserOptions() {
  isoz::DecodeOptions o;
  o.threads = 1;             // no pthreads in this build
  o.maxVertices = 1u << 24;  // 16 M vertices: past it the 4 GiB heap of wasm32 would not hold the decode
  return o;
}

struct StreamSession {
  isoz::StreamDecoder decoder{browserOptions()};
  Surface surface;
};

struct SequenceSession {
  std::vector<std::uint8_t> bytes;  // SequenceDecoder reads them in place
  std::optional<isoz::SequenceDecoder> decoder;
  Surface surface;
};

}  // namespace

extern "C" {

const char* isoz_last_error() { return lastError.c_str(); }

// Buffers JavaScript fills (bytes to decode).
std::uint8_t* isoz_alloc(std::size_t n) { return static_cast<std::uint8_t*>(std::malloc(n ? n : 1)); }
void isoz_free(void* p) { std::free(p); }

// Surfaces.
const float* isoz_surface_positions(const Surface* s) { return s->positions.data(); }
const float* isoz_surface_normals(const Surface* s) { return s->normals.data(); }
const std::uint32_t* isoz_surface_indices(const Surface* s) { return s->indices.data(); }
const double* isoz_surface_info(const Surface* s) { return s->info; }
int isoz_info_count() { return kInfoCount; }
void isoz_surface_delete(Surface* s) { delete s; }

// One-shot: the surface of data[0, size), or of its first maxBytes bytes
// (a prefix; maxBytes < 0: the whole stream, which must be whole).
Surface* isoz_decode(const std::uint8_t* data, std::size_t size, double maxBytes) {
  auto s = std::make_unique<Surface>();
  const int rc = guarded([&] {
    isoz::DecodeOptions o = browserOptions();
    std::size_t used = size;
    if (maxBytes >= 0 && maxBytes < double(size)) used = std::size_t(maxBytes), o.maxBytes = used, o.allowPrefix = true;
    if (isoz::isSequence(data, size)) throw isoz::FormatError("this is an .isozs sequence: decode it with decodeFrame");
    s->set(isoz::decodeSurface(data, size, o), used);
  });
  return rc == 0 ? s.release() : nullptr;
}

// Progressive: bytes appended as they arrive, the surface of all of them.
StreamSession* isoz_stream_new() { return new StreamSession; }
void isoz_stream_delete(StreamSession* s) { delete s; }
void isoz_stream_append(StreamSession* s, const std::uint8_t* data, std::size_t n) { s->decoder.append(data, n); }
double isoz_stream_bytes(const StreamSession* s) { return double(s->decoder.bytesReceived()); }
// Rebuilds the surface (0; -1 on a corrupt stream). Before the header is
// whole, the surface is empty and info[kInfoHeaderReceived] is 0.
int isoz_stream_update(StreamSession* s) {
  return guarded([&] {
    if (!s->decoder.headerReceived()) {
      if (s->decoder.bytesReceived() >= 4 && isoz::isSequence(s->decoder.bytes().data(), s->decoder.bytesReceived()))
        throw isoz::FormatError("this is an .isozs sequence, not a stream: play it as a sequence");
      s->decoder.current();  // throws on bad magic bytes already
      s->surface = Surface{};
      s->surface.info[kInfoBytes] = double(s->decoder.bytesReceived());
      return;
    }
    s->surface.set(s->decoder.current(), s->decoder.bytesReceived());
  });
}
const Surface* isoz_stream_surface(const StreamSession* s) { return &s->surface; }

// Sequences: the container parsed once; frame(k) decodes on from the frame
// decoded last when that is on the way (playing in order decodes each once).
SequenceSession* isoz_sequence_new(const std::uint8_t* data, std::size_t size) {
  auto s = std::make_unique<SequenceSession>();
  const int rc = guarded([&] {
    s->bytes.assign(data, data + size);
    s->decoder.emplace(s->bytes.data(), s->bytes.size(), browserOptions());
  });
  return rc == 0 ? s.release() : nullptr;
}
void isoz_sequence_delete(SequenceSession* s) { delete s; }
int isoz_sequence_frame_count(const SequenceSession* s) { return int(s->decoder->frameCount()); }
int isoz_sequence_is_key(const SequenceSession* s, int k) {
  return s->decoder->kind(std::size_t(k)) == isoz::FrameKind::Key ? 1 : 0;
}
int isoz_sequence_frame(SequenceSession* s, int k) {
  return guarded([&] {
    if (k < 0 || std::size_t(k) >= s->decoder->frameCount())
      throw std::out_of_range("frame " + std::to_string(k) + " of a sequence of " +
                              std::to_string(s->decoder->frameCount()) + " frames");
    const isoz::DecodedSurface& d = s->decoder->frame(std::size_t(k));
    s->surface.set(d, s->decoder->container().frames[std::size_t(k)].length);
  });
}
const Surface* isoz_sequence_surface(const SequenceSession* s) { return &s->surface; }

}  // extern "C"
