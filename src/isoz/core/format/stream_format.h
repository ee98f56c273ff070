// The isoz container: a versioned header followed by length-prefixed,
// CRC-protected chunks. docs/FORMAT.md describes it byte by byte.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/format_features.h"
#include "isoz/core/octree/domain.h"

namespace isoz {

// Format 3.4 (docs/FORMAT.md). Every release decodes every 3.x stream; a
// minor version only adds (docs/FORMAT.md, "Versions"). Streams of format 1.x
// and 2.x are refused: re-encode them from the source. kFormatMinor is the
// newest minor this release knows; a stream is marked with the lowest minor
// whose features it uses (formatMinorFor), so streams without 3.1's
// features keep 3.0's bytes.
constexpr std::uint8_t kFormatMajor = 3;
constexpr std::uint8_t kFormatMinor = 4;

// Which side of the iso value is inside: Below means value <= iso is inside
// (level sets, negative inside); Above means value >= iso (dense CT material).
enum class Inside : std::uint8_t { Below = 0, Above = 1 };

enum class SourceKind : std::uint8_t { Unknown = 0, LevelSet = 1, FogVolume = 2, RawVolume = 3, Mesh = 4 };

// Index space to world space: world = A * (i, j, k, 1), A row-major 3x4.
struct GridTransform {
  std::array<double, 12> affine{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

  bool isIdentity() const { return affine == GridTransform().affine; }
  bool isScaleTranslate() const {
    return affine[1] == 0 && affine[2] == 0 && affine[4] == 0 && affine[6] == 0 && affine[8] == 0 && affine[9] == 0;
  }
  std::array<double, 3> apply(double i, double j, double k) const {
    const auto& a = affine;
    return {a[0] * i + a[1] * j + a[2] * k + a[3], a[4] * i + a[5] * j + a[6] * k + a[7],
            a[8] * i + a[9] * j + a[10] * k + a[11]};
  }
  bool operator==(const GridTransform& o) const { return affine == o.affine; }
};

struct StreamHeader {
  std::uint8_t versionMajor = kFormatMajor;
  std::uint8_t versionMinor = kFormatMinor;
  Domain domain;
  // The context scheme and the format features the stream uses, each only
  // with the one it requires (header_bits.h, kFeatureBits): the reader
  // refuses a header that breaks that rule, the writer drops such a feature.
  FormatFeatures features;
  Inside inside = Inside::Below;
  double iso = 0.0;
  std::uint8_t rootCorners = 0;
  // B: below this level the octree is split into independent bricks, one per
  // refined level-B cell (0 <= B < L; 0 = one brick, the whole octree).
  std::uint8_t brickLevel = 0;
  GridTransform transform;
  std::string gridName;
  SourceKind source = SourceKind::Unknown;
  std::uint32_t chunkCount = 0;

  bool operator==(const StreamHeader& o) const;
};

// The lowest format minor whose features the header uses: the highest first
// minor of its features in kFeatureBits (header_bits.h), 0 with none.
std::uint8_t formatMinorFor(const StreamHeader& header);

enum class ChunkType : std::uint8_t {
  OctreeLevel = 'O',      // a level above the bricks: its leaf bits, then the signs of the next level's points
  BrickLevel = 'B',       // a level at or below the brick level: one substream per brick
  GeometryNormal = 'N',   // per brick: geometry parameters, then the normal residual bins
  GeometryTangent = 'T',  // per brick: the tangent residual bins
};

struct Chunk {
  ChunkType type = ChunkType::OctreeLevel;
  std::vector<std::uint8_t> payload;
};

// Where a chunk sits in a parsed buffer.
struct ChunkView {
  ChunkType type = ChunkType::OctreeLevel;
  std::size_t headerOffset = 0;  // first byte of the chunk (its type byte)
  std::size_t offset = 0;        // first payload byte
  std::size_t length = 0;        // payload length as written
  std::size_t available = 0;     // payload bytes present in the buffer (< length if cut)
  bool complete() const { return available == length; }
};

struct ParsedStream {
  StreamHeader header;
  std::size_t headerBytes = 0;
  std::vector<ChunkView> chunks;  // in file order; the last may be incomplete in prefix mode
  bool truncated = false;         // fewer bytes than the header promises
};

// The four bytes every isoz stream starts with ("ISOZ").
constexpr std::array<std::uint8_t, 4> kStreamMagic{'I', 'S', 'O', 'Z'};
inline bool hasStreamMagic(const std::uint8_t* data, std::size_t size) {
  return size >= 4 && data[0] == kStreamMagic[0] && data[1] == kStreamMagic[1] && data[2] == kStreamMagic[2] &&
         data[3] == kStreamMagic[3];
}

// Whether the buffer holds a whole header (magic, versions, length, payload,
// CRC), so that parseStreamHeader says more than "cut short". Checks nothing
// else: a malformed length counts as whole, for parseStreamHeader to refuse.
bool streamHeaderReceived(const std::uint8_t* data, std::size_t size);

std::vector<std::uint8_t> writeStream(StreamHeader header, const std::vector<Chunk>& chunks);

// The header alone (magic, versions, payload, CRC; FormatError as parseStream
// gives), and in `headerBytes` where the chunks start. Reads no chunk.
StreamHeader parseStreamHeader(const std::uint8_t* data, std::size_t size, std::size_t* headerBytes = nullptr);

// Strict: throws FormatError for anything but a whole, intact stream.
// Prefix (allowPrefix = true): a stream cut anywhere after the header parses;
// chunks whose bytes are all present are CRC-checked, the first incomplete one
// is returned with available < length, and nothing after it.
ParsedStream parseStream(const std::uint8_t* data, std::size_t size, bool allowPrefix = false);

// Where the chunks of a possibly corrupt stream end: the header is parsed
// and checked as by parseStream (which throws for a bad one), the chunks'
// framing is followed without checking their CRCs, up to the first chunk
// that is not all there. For salvaging the intact prefix of a damaged file.
struct ChunkLayout {
  std::size_t headerBytes = 0;
  std::uint32_t chunkCount = 0;        // as the header says
  std::vector<std::size_t> chunkEnds;  // one past each whole chunk's last byte
};
ChunkLayout chunkLayout(const std::uint8_t* data, std::size_t size);

const char* chunkTypeName(ChunkType type);

}  // namespace isoz
