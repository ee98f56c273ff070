// isoz public API: decoding a stream while it arrives (standard C++ only).
//
//   isoz::StreamDecoder dec;
//   while (receive(buffer, &n)) {              // any chunking: a byte at a time works
//     dec.append(buffer, n);
//     if (dec.headerReceived()) show(dec.current().mesh);  // watertight at every prefix
//   }
//
// current() is the surface that the bytes received so far determine: exactly
// decodeSurface(first bytesReceived() bytes, prefix allowed). It is rebuilt
// lazily, on the first call after new bytes arrived; between appends it
// returns the same object. Before the whole stream header has arrived there
// is no surface yet: current() returns an empty one (no vertex, no face).
//
// Cost: a rebuild decodes the received prefix from its start (a fraction of a
// second for a 257^3 model) and meshes it whole, so a caller that asks for a
// picture after every append of p bytes pays O(n^2 / p) for n bytes: the
// bonsai scan (140 kB) fed in 16 pieces costs 4.5 times the CPU of one
// current() of the whole stream, in 64 pieces 15 times
// (benchmarks/stream_feed.py). Call current() when a picture is wanted, at a
// bounded rate (the web viewer's worker: every 100 ms, at most a third of the
// time), not after every byte; the total is then a few whole decodes.
// It does not resume: the decode could keep its traversal and range decoders
// between calls (the decisions before the first that read past the received
// bytes cannot change), but the traversal cannot suspend inside a level's
// passes, and every picture still remeshes the whole surface, which a resumed
// decode would not save. Meshing is skipped where it can be: when the new bytes
// decided no new octree cell, the Dual Contouring connectivity is kept and
// only the vertices move (the geometry phase: residuals arriving), and when
// they decided nothing at all (they ended inside one range-coder symbol) the
// mesh is kept as it is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/decoder.h"

namespace isoz {

class StreamDecoder {
 public:
  // options.maxBytes is ignored (every received byte is used) and a prefix is
  // always allowed; its limits (maxVertices, maxCells) still guard against
  // hostile streams.
  explicit StreamDecoder(const DecodeOptions& options = {});

  // Appends the next bytes of the stream. Bytes past the stream's end are
  // kept but ignored by the decoder.
  void append(const std::uint8_t* data, std::size_t size);
  void append(const std::vector<std::uint8_t>& data) { append(data.data(), data.size()); }

  std::size_t bytesReceived() const { return bytes_.size(); }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  // True once the stream header (magic, version, payload and its CRC) is all there.
  bool headerReceived() const;

  // The surface of the bytes received so far (see above). Throws FormatError
  // for a corrupted stream (bad magic, unsupported version, a CRC mismatch in
  // a chunk that has arrived whole), and again on every later call.
  const DecodedSurface& current();

  // True if current() would rebuild (bytes arrived since the last rebuild).
  bool stale() const { return decodedBytes_ != bytes_.size(); }
  // True after current() once every chunk has arrived and decoded.
  bool complete() const { return surface_.decoded.complete; }

  // How often current() decoded the prefix, ran Dual Contouring, and only
  // moved the vertices of the previous mesh.
  std::size_t decodes() const { return decodes_; }  // one a rebuild
  std::size_t meshings() const { return meshings_; }
  std::size_t repositionings() const { return repositionings_; }

 private:
  // What a decode determined besides the octree (which is compared whole:
  // a cut can leave the same number of cells undecided in different places).
  // Two decodes with equal octrees give the same Dual Contouring
  // connectivity; with the same geometry counts too, the same positions.
  struct Progress {
    bool hasGeometry = false;  // decoded positions replace Dual Contouring's from then on
    std::size_t normalsDecoded = 0, tangentsDecoded = 0;
    bool operator==(const Progress& o) const {
      return hasGeometry == o.hasGeometry && normalsDecoded == o.normalsDecoded && tangentsDecoded == o.tangentsDecoded;
    }
  };
  static Progress progressOf(const Decoded& d);

  DecodeOptions options_;
  std::vector<std::uint8_t> bytes_;
  std::size_t decodedBytes_ = 0;  // bytes_.size() at the last rebuild
  DecodedSurface surface_;
  Progress progress_;
  std::size_t decodes_ = 0, meshings_ = 0, repositionings_ = 0;
};

}  // namespace isoz
