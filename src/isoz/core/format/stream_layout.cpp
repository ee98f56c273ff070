#include "isoz/core/format/stream_layout.h"

namespace isoz {

StreamLayout StreamLayout::of(const StreamHeader& header) {
  const std::uint32_t L = std::uint32_t(header.domain.levels);
  if (header.chunkCount != L && header.chunkCount != L + 2)
    throw FormatError("corrupted stream: header lists " + std::to_string(header.chunkCount) + " chunks; a depth-" +
                      std::to_string(L) + " stream has " + std::to_string(L) + " (octree only) or " +
                      std::to_string(L + 2) + " (with geometry)");
  return StreamLayout(int(L), header.brickLevel, header.chunkCount == L + 2);
}

std::string StreamLayout::chunkName(std::size_t index) const {
  if (isLevel(index)) return "octree level " + std::to_string(index);
  return chunkTypeName(type(index));
}

std::optional<std::size_t> bytesThroughLevel(const ParsedStream& stream, int level) {
  if (level < 0 || level >= stream.header.domain.levels) return std::nullopt;
  const std::size_t index =
      StreamLayout(stream.header.domain.levels, stream.header.brickLevel, false).levelChunk(level);
  if (index >= stream.chunks.size()) return std::nullopt;
  const ChunkView& c = stream.chunks[index];
  return c.offset + c.length;  // past the buffer's end when the chunk is cut: the decoder stops where the bytes do
}

}  // namespace isoz
