// StreamLayout: which chunk holds what, derived once from the header (the
// octree depth L, the brick level B, whether geometry follows), for every
// reader and writer of the chunks (docs/FORMAT.md, "Chunks"):
//
//   chunk 0 .. B-1   'O'  octree level l = the chunk index (the top)
//   chunk B .. L-1   'B'  octree level l, one substream per brick
//   chunk L          'N'  geometry normals (when the stream has geometry)
//   chunk L+1        'T'  geometry tangents
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "isoz/core/format/stream_format.h"

namespace isoz {

class StreamLayout {
 public:
  // The writer's layout: an octree of depth `levels` cut at `brickLevel`,
  // with or without the two geometry chunks.
  StreamLayout(int levels, int brickLevel, bool geometry)
      : levels_(levels), brickLevel_(brickLevel), geometry_(geometry) {}
  // A reader's: FormatError when the header's chunk count is neither L nor L + 2.
  static StreamLayout of(const StreamHeader& header);

  int levels() const { return levels_; }
  int brickLevel() const { return brickLevel_; }
  bool hasGeometry() const { return geometry_; }
  std::size_t chunkCount() const { return std::size_t(levels_) + (geometry_ ? 2 : 0); }

  // Chunk `index` < chunkCount().
  ChunkType type(std::size_t index) const {
    return index < std::size_t(brickLevel_) ? ChunkType::OctreeLevel
           : index < std::size_t(levels_)   ? ChunkType::BrickLevel
           : index == std::size_t(levels_)  ? ChunkType::GeometryNormal
                                            : ChunkType::GeometryTangent;
  }
  bool isLevel(std::size_t index) const { return index < std::size_t(levels_); }
  // The octree level a level chunk codes; -1 for a geometry chunk.
  int level(std::size_t index) const { return isLevel(index) ? int(index) : -1; }
  // The chunk of octree level l, and of the geometry.
  std::size_t levelChunk(int l) const { return std::size_t(l); }
  std::size_t normalChunk() const { return std::size_t(levels_); }
  std::size_t tangentChunk() const { return std::size_t(levels_) + 1; }
  // For messages: "octree level 7", "geometry normals".
  std::string chunkName(std::size_t index) const;

 private:
  int levels_;
  int brickLevel_;
  bool geometry_;
};

// The bytes of a stream's prefix through octree level `level` (that level's
// chunk whole): what `isoz decode --level`, `isoz render --bytes L5`, the r/d
// curves and Python's decode(level=) cut at. None when `level` is not a level
// of the stream or the parsed bytes do not reach its chunk (a cut chunk
// counts: the prefix then ends where the bytes do).
std::optional<std::size_t> bytesThroughLevel(const ParsedStream& stream, int level);

}  // namespace isoz
