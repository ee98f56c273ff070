// salvageSurface: the longest intact prefix of a damaged stream (decoder.h).
#include "isoz/decoder.h"

#include "isoz/core/format/stream_layout.h"

namespace isoz {

SalvagedSurface salvageSurface(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  SalvagedSurface out;
  if (options.maxBytes < size) size = options.maxBytes;
  try {
    out.surface = decodeSurface(data, size, options);
    out.bytesKept = size;
    return out;
  } catch (const LimitError&) { throw; } catch (const FormatError& e) {
    out.error = e.what();
  }
  out.salvaged = true;
  const ChunkLayout layout = chunkLayout(data, size);  // throws for a bad header: nothing to salvage
  out.chunksTotal = layout.chunkCount;
  DecodeOptions prefix = options;
  prefix.allowPrefix = true;
  // All the bytes as a prefix (a file cut short), then whole chunks, the
  // longest first. Each try decodes from the start: salvaging is rare, and a
  // stream has a few dozen chunks at most.
  std::vector<std::size_t> ends = layout.chunkEnds;
  ends.insert(ends.begin(), layout.headerBytes);
  if (ends.back() != size) ends.push_back(size);
  for (std::size_t i = ends.size(); i-- > 0;) {
    prefix.maxBytes = ends[i];
    try {
      out.surface = decodeSurface(data, size, prefix);
    } catch (const LimitError&) { throw; } catch (const FormatError&) {
      continue;
    }
    out.bytesKept = ends[i];
    out.chunksKept = 0;
    for (std::size_t e : layout.chunkEnds) out.chunksKept += e <= ends[i];
    // The header's layout is valid: a prefix of the stream decoded.
    if (out.chunksKept > 0)
      out.lastChunkKept = StreamLayout::of(out.surface.decoded.header).chunkName(out.chunksKept - 1);
    return out;
  }
  throw FormatError(out.error);  // not even the header's prefix decodes (cannot happen once the header parsed)
}

}  // namespace isoz
