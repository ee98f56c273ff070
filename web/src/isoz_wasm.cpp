// The WebAssembly decoder's C interface (web/isoz.mjs wraps it; web/README.md).
//
// Standard C++ over isoz::decoder, compiled by emscripten without threads.
// Every call that decodes returns 0, or -1 with the decoder's message in
// isoz_last_error() (a FormatError's what()): nothing throws into JavaScript.
// A decoded surface is a Surface (draw_surface.h): positions, triangles,
// normals and info. JavaScript copies them out of the heap; isoz_*_delete frees.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "draw_surface.h"
#include "isoz/decoder.h"
#include "isoz/sequence.h"
#include "isoz/stream_decoder.h"

namespace {

std::string lastError;

using isoz_web::kInfoBytes;
using isoz_web::kInfoCount;
using isoz_web::Surface;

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
