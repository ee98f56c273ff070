#include "isoz/stream_decoder.h"

#include "isoz/core/format/stream_format.h"

namespace isoz {

StreamDecoder::StreamDecoder(const DecodeOptions& options) : options_(options) {
  options_.allowPrefix = true;
  options_.maxBytes = std::numeric_limits<std::size_t>::max();
}

void StreamDecoder::append(const std::uint8_t* data, std::size_t size) {
  if (size) bytes_.insert(bytes_.end(), data, data + size);
}

bool StreamDecoder::headerReceived() const { return streamHeaderReceived(bytes_.data(), bytes_.size()); }

StreamDecoder::Progress StreamDecoder::progressOf(const Decoded& d) {
  Progress p;
  p.hasGeometry = d.hasGeometry;
  p.normalsDecoded = d.normalsDecoded;
  p.tangentsDecoded = d.tangentsDecoded;
  return p;
}

const DecodedSurface& StreamDecoder::current() {
  if (!stale()) return surface_;
  if (!headerReceived()) {
    // Fail early on something that is not an isoz stream at all.
    if (bytes_.size() >= 4 && !hasStreamMagic(bytes_.data(), bytes_.size()))
      throw FormatError("not an isoz stream (bad magic bytes)");
    surface_ = DecodedSurface{};
    progress_ = Progress{};
    decodedBytes_ = bytes_.size();
    return surface_;
  }

  // A rebuild decodes the whole prefix again. An incremental decoder would
  // instead keep the traversal (octree_traversal.h) and its range decoders
  // alive between calls and resume at the first Pending cell: the decisions
  // before it cannot change, since a range decoder flags the first decision
  // that read past the received bytes. That needs the traversal to suspend in
  // the middle of a level's leaf or sign pass, which it does not do yet.
  Decoded d = decodeStream(bytes_.data(), bytes_.size(), options_);
  ++decodes_;
  const Progress p = progressOf(d);
  // Comparing octrees costs a pass over the cells: little beside the decode.
  const bool sameOctree = surface_.decoded.octree.domain().levels > 0 && d.octree == surface_.decoded.octree;
  if (sameOctree && p == progress_) {
    // Nothing new was decided: the mesh stays; keep the new statistics.
    surface_.decoded = std::move(d);
  } else if (sameOctree && d.hasGeometry && d.octree.complete() && surface_.splitVertices == 0) {
    // Only vertex residuals arrived: same connectivity, new positions. (The
    // vertices whose residuals were already there get the same positions
    // again; writing only the new ones would be the incremental version.)
    // decodeSurface does nothing more to the mesh of a complete octree.
    surface_.decoded = std::move(d);
    applyVertexPositions(surface_.lattice, surface_.decoded.vertexPositions);
    surface_.mesh.positions = surface_.lattice.mesh.positions;
    latticeToWorld(surface_.mesh, surface_.decoded.header);  // maps positions only
    ++repositionings_;
  } else {
    // Meshing everything: decodeSurface's meshing half (surfaceOf, decoder.h,
    // the one definition of a prefix's surface) on this decode. An incremental version would remesh
    // only around the cells decided since the last call: Dual Contouring makes
    // one quad per minimal sign-changing edge, so a cell that turned from
    // Pending to Refined (or whose children's signs arrived) changes only the
    // quads of the edges on it and on its neighbours' shared faces. The place
    // for that is here: diff the octree levels against the previous decode
    // (cells are appended in breadth-first order, so the new ones are a tail
    // of each level, plus the Pending cells that got decided), collect the
    // touched cells with their face neighbours, and patch surface_.lattice
    // and the vertex splitting around them.
    surface_ = surfaceOf(std::move(d));
    ++meshings_;
  }
  progress_ = p;
  decodedBytes_ = bytes_.size();
  return surface_;
}

}  // namespace isoz
