#include "isoz/core/format/stream_format.h"

#include <cmath>
#include <stdexcept>

#include <algorithm>

#include "isoz/core/format/crc32.h"
#include "isoz/core/format/header_bits.h"
#include "isoz/core/util/hex_digits.h"

namespace isoz {
namespace {

enum TransformKind : std::uint8_t { kIdentity = 0, kScaleTranslate = 1, kAffine = 2 };

// The iso value is a finite number, and the transform maps the domain (one
// voxel beyond it on every side, where decoded vertices can lie) into
// |world| <= 1e30: a NaN or a huge transform would put vertices at NaN or
// infinity. Writers refuse other headers, readers call them corrupt. The
// corners of the box are enough: each world coordinate is an affine function
// of the index, largest in magnitude at a corner.
bool finiteNumbers(const StreamHeader& h) {
  if (!std::isfinite(h.iso)) return false;
  for (double v : h.transform.affine)
    if (!std::isfinite(v)) return false;
  const double n = std::ldexp(1.0, h.domain.levels);
  for (int c = 0; c < 8; ++c) {
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = double(h.domain.origin[a]) + (((c >> a) & 1) ? n + 1 : -1.0);
    for (double w : h.transform.apply(p[0], p[1], p[2]))
      if (!(std::fabs(w) <= 1e30)) return false;
  }
  return true;
}

std::vector<std::uint8_t> headerPayload(const StreamHeader& h) {
  if (!finiteNumbers(h))
    throw std::invalid_argument(
        "isoz stream: the iso value must be a finite number and the grid transform must map "
        "the domain into |world| <= 1e30");
  ByteWriter w;
  w.u8(std::uint8_t(h.domain.levels));
  w.u8(h.brickLevel);
  for (int a = 0; a < 3; ++a) w.svarint(h.domain.origin[a]);
  w.u8(contextsByte(h));
  if (featuresField(h) != 0) w.varint(featuresField(h));
  w.u8(std::uint8_t(h.inside));
  w.f64(h.iso);
  w.u8(h.rootCorners);
  const auto& A = h.transform.affine;
  if (h.transform.isIdentity()) {
    w.u8(kIdentity);
  } else if (h.transform.isScaleTranslate()) {
    w.u8(kScaleTranslate);
    for (int i : {0, 5, 10, 3, 7, 11}) w.f64(A[i]);
  } else {
    w.u8(kAffine);
    for (double v : A) w.f64(v);
  }
  w.string(h.gridName);
  w.u8(std::uint8_t(h.source));
  w.varint(h.chunkCount);
  return std::move(w.bytes());
}

StreamHeader readHeaderPayload(ByteReader& r, std::uint8_t major, std::uint8_t minor) {
  StreamHeader h;
  h.versionMajor = major;
  h.versionMinor = minor;
  h.domain.levels = r.u8();
  if (h.domain.levels < 1 || h.domain.levels > kMaxLevels)
    throw FormatError("header: octree depth " + std::to_string(h.domain.levels) + " is out of range 1.." +
                      std::to_string(kMaxLevels));
  h.brickLevel = r.u8();
  if (h.brickLevel >= h.domain.levels)
    throw FormatError("header: brick level " + std::to_string(h.brickLevel) + " is not below the octree depth " +
                      std::to_string(h.domain.levels));
  for (int a = 0; a < 3; ++a) h.domain.origin[a] = std::int32_t(r.svarint());
  // The contexts byte, then (3.4, contexts bit 1; in a 3.0-3.3 stream that
  // bit is part of the scheme) the features varint: each feature's bit in
  // kFeatureBits' order, refused without the feature it requires.
  const std::uint8_t contexts = r.u8();
  FormatFeatures& f = h.features;
  std::uint8_t featureBits = 0;  // the contexts bits that are no part of the scheme
  const auto readBit = [&](const FeatureBit& b, std::uint64_t value) {
    if (!(value & b.mask)) return;
    if (b.required != nullptr && !(f.*b.required)) throw FormatError(b.withoutRequired);
    if (minor < b.firstMinor)
      throw FormatError(std::string(b.tooEarly ? b.tooEarly : b.name) + " in a 3." + std::to_string(minor) + " stream");
    f.*b.feature = true;
  };
  for (const FeatureBit& b : kFeatureBits) {
    if (b.field != HeaderField::Contexts || (minor < b.firstMinor && b.tooEarly == nullptr)) continue;
    featureBits |= std::uint8_t(b.mask);
    readBit(b, contexts);
  }
  if (minor >= 4) featureBits |= kFeaturesBit;
  if (minor >= 4 && (contexts & kFeaturesBit) != 0) {
    const std::uint64_t features = r.varint();
    if (features == 0) throw FormatError("header: a features field that sets no feature");
    if ((features & ~knownFeatures(minor)) != 0)
      throw FormatError("header: unknown format features 0x" + hexDigits(features & ~knownFeatures(minor)) +
                        " (a newer isoz wrote this stream)");
    for (const FeatureBit& b : kFeatureBits)
      if (b.field == HeaderField::Features) readBit(b, features);
  }
  const std::uint8_t scheme = std::uint8_t(contexts & ~featureBits);
  if (scheme > std::uint8_t(ContextScheme::Isoz))
    throw FormatError("header: unknown context scheme " + std::to_string(scheme));
  f.scheme = ContextScheme(scheme);
  std::uint8_t inside = r.u8();
  if (inside > 1) throw FormatError("header: unknown inside convention " + std::to_string(inside));
  h.inside = Inside(inside);
  h.iso = r.f64();
  h.rootCorners = r.u8();
  auto& A = h.transform.affine;
  switch (r.u8()) {
    case kIdentity:
      break;
    case kScaleTranslate:
      for (int i : {0, 5, 10, 3, 7, 11}) A[i] = r.f64();
      break;
    case kAffine:
      for (double& v : A) v = r.f64();
      break;
    default:
      throw FormatError("header: unknown transform kind");
  }
  if (!finiteNumbers(h))
    throw FormatError(
        "corrupted stream: header: the iso value is not a finite number, or the grid transform maps "
        "the domain beyond |world| <= 1e30");
  h.gridName = r.string();
  h.source = SourceKind(r.u8());
  h.chunkCount = std::uint32_t(r.varint());
  return h;
}

}  // namespace

bool FormatFeatures::operator==(const FormatFeatures& o) const {
  if (scheme != o.scheme) return false;
  for (const FeatureBit& b : kFeatureBits)
    if (this->*b.feature != o.*b.feature) return false;
  return true;
}

bool StreamHeader::operator==(const StreamHeader& o) const {
  return versionMajor == o.versionMajor && versionMinor == o.versionMinor && domain == o.domain &&
         features == o.features && inside == o.inside && iso == o.iso && rootCorners == o.rootCorners &&
         brickLevel == o.brickLevel && transform == o.transform && gridName == o.gridName && source == o.source &&
         chunkCount == o.chunkCount;
}

std::uint8_t contextsByte(const StreamHeader& h) {
  const FormatFeatures f = withRequirements(h.features);
  std::uint8_t byte = std::uint8_t(f.scheme);
  for (const FeatureBit& b : kFeatureBits)
    if (b.field == HeaderField::Contexts && f.*b.feature) byte |= std::uint8_t(b.mask);
  return std::uint8_t(byte | (featuresField(h) != 0 ? kFeaturesBit : 0));
}

std::uint64_t featuresField(const StreamHeader& h) {
  const FormatFeatures f = withRequirements(h.features);
  std::uint64_t field = 0;
  for (const FeatureBit& b : kFeatureBits)
    if (b.field == HeaderField::Features && f.*b.feature) field |= b.mask;
  return field;
}

std::uint8_t formatMinorFor(const StreamHeader& header) {
  const FormatFeatures f = withRequirements(header.features);
  std::uint8_t minor = 0;
  for (const FeatureBit& b : kFeatureBits)
    if (f.*b.feature) minor = std::max(minor, b.firstMinor);
  return minor;
}

const char* chunkTypeName(ChunkType type) {
  switch (type) {
    case ChunkType::OctreeLevel:
      return "octree level";
    case ChunkType::BrickLevel:
      return "brick level";
    case ChunkType::GeometryNormal:
      return "geometry normals";
    case ChunkType::GeometryTangent:
      return "geometry tangents";
  }
  return "unknown";
}

std::vector<std::uint8_t> writeStream(StreamHeader header, const std::vector<Chunk>& chunks) {
  header.versionMajor = kFormatMajor;
  header.features = withRequirements(header.features);
  header.versionMinor = formatMinorFor(header);
  header.chunkCount = std::uint32_t(chunks.size());
  ByteWriter w;
  for (std::uint8_t m : kStreamMagic) w.u8(m);
  w.u8(header.versionMajor);
  w.u8(header.versionMinor);
  std::vector<std::uint8_t> payload = headerPayload(header);
  w.varint(payload.size());
  // The header CRC covers magic, version and length too.
  const std::uint32_t headerCrc = crc32(payload.data(), payload.size(), crc32(w.bytes().data(), w.bytes().size()));
  w.bytes(payload);
  w.u32(headerCrc);
  for (const Chunk& c : chunks) {
    // The CRC covers the chunk's type and length too, so no flipped byte goes unnoticed.
    ByteWriter framing;
    framing.u8(std::uint8_t(c.type));
    framing.varint(c.payload.size());
    const std::uint32_t crc =
        crc32(c.payload.data(), c.payload.size(), crc32(framing.bytes().data(), framing.bytes().size()));
    w.bytes(framing.bytes());
    w.u32(crc);
    w.bytes(c.payload);
  }
  return std::move(w.bytes());
}

bool streamHeaderReceived(const std::uint8_t* data, std::size_t size) {
  // docs/FORMAT.md, "Header": magic (4), major (1), minor (1), varint payload
  // length, payload, CRC-32 (4).
  if (size < 7) return false;
  std::uint64_t length = 0;
  std::size_t pos = 6;
  for (int shift = 0;; shift += 7) {
    if (pos >= size) return false;
    if (shift > 63) return true;  // malformed: let the parser say so
    const std::uint8_t b = data[pos++];
    length |= std::uint64_t(b & 0x7F) << shift;
    if (!(b & 0x80)) break;
  }
  return length <= size && pos + length + 4 <= size;
}

StreamHeader parseStreamHeader(const std::uint8_t* data, std::size_t size, std::size_t* headerBytes) {
  ByteReader r(data, size, "isoz header");
  if (!hasStreamMagic(data, size)) throw FormatError("not an isoz stream (bad magic bytes)");
  r.skip(4);
  std::uint8_t major = r.u8(), minor = r.u8();
  // Formats 1.x and 2.x came before the first stable format; no decoder of
  // this isoz reads them (docs/FORMAT.md, "Versions").
  if (major != kFormatMajor)
    throw FormatError("isoz format " + std::to_string(major) + "." + std::to_string(minor) +
                      " stream: this isoz reads format " + std::to_string(kFormatMajor) + ".x only" +
                      (major < kFormatMajor ? "; re-encode it from the source" : " (a newer major version)"));
  std::uint64_t headerLen = r.varint();
  if (headerLen > r.remaining())
    throw FormatError("isoz header: truncated (header needs " + std::to_string(headerLen) + " bytes)");
  const std::size_t prefixBytes = r.offset();
  const std::uint8_t* payload = r.cursor();
  r.skip(std::size_t(headerLen));
  std::uint32_t stored = r.u32();
  if (kCheckCrc && crc32(payload, std::size_t(headerLen), crc32(data, prefixBytes)) != stored)
    throw FormatError("isoz header: CRC mismatch (corrupted header)");
  ByteReader hr(payload, std::size_t(headerLen), "isoz header");
  // Newer minor versions may append fields: they are ignored here.
  const StreamHeader h = readHeaderPayload(hr, major, minor);
  if (headerBytes) *headerBytes = r.offset();
  return h;
}

ParsedStream parseStream(const std::uint8_t* data, std::size_t size, bool allowPrefix) {
  ParsedStream out;
  out.header = parseStreamHeader(data, size, &out.headerBytes);
  ByteReader r(data, size, "isoz header");
  r.skip(out.headerBytes);

  for (std::uint32_t i = 0; i < out.header.chunkCount; ++i) {
    const std::string what = "chunk " + std::to_string(i + 1) + " of " + std::to_string(out.header.chunkCount);
    ChunkView view;
    view.headerOffset = r.offset();
    if (r.remaining() == 0) {
      if (allowPrefix) {
        out.truncated = true;
        return out;
      }
      throw FormatError("stream cut short: " + what + " is missing (file ends at byte " + std::to_string(size) + ")");
    }
    std::size_t rest = r.remaining();
    // A chunk header cut short counts as a missing chunk in prefix mode.
    std::uint8_t type;
    std::uint64_t length;
    std::uint32_t crc;
    try {
      type = r.u8();
      length = r.varint();
      crc = r.u32();
    } catch (const FormatError&) {
      if (allowPrefix) {
        out.truncated = true;
        return out;
      }
      throw FormatError("stream cut short in the header of " + what + " (" + std::to_string(rest) + " bytes left)");
    }
    view.type = ChunkType(type);
    view.offset = r.offset();
    view.length = std::size_t(length);
    view.available = std::min<std::size_t>(view.length, r.remaining());
    if (!view.complete()) {
      if (!allowPrefix)
        throw FormatError("stream cut short: " + what + " (" + chunkTypeName(view.type) + ") needs " +
                          std::to_string(view.length) + " bytes, " + std::to_string(view.available) + " present");
      out.truncated = true;
      out.chunks.push_back(view);
      return out;
    }
    const std::size_t framingBytes = view.offset - 4 - view.headerOffset;
    if (kCheckCrc && crc32(data + view.offset, view.length, crc32(data + view.headerOffset, framingBytes)) != crc)
      throw FormatError("corrupted stream: CRC mismatch in " + what + " (" + chunkTypeName(view.type) + ", bytes " +
                        std::to_string(view.headerOffset) + ".." + std::to_string(view.offset + view.length) + ")");
    r.skip(view.length);
    out.chunks.push_back(view);
  }
  if (r.remaining() != 0 && !allowPrefix)
    throw FormatError("corrupted stream: " + std::to_string(r.remaining()) + " unexpected bytes after the last chunk");
  return out;
}

ChunkLayout chunkLayout(const std::uint8_t* data, std::size_t size) {
  ChunkLayout out;
  out.chunkCount = parseStreamHeader(data, size, &out.headerBytes).chunkCount;
  ByteReader r(data, size, "isoz chunks");
  r.skip(out.headerBytes);
  for (std::uint32_t i = 0; i < out.chunkCount && r.remaining() > 0; ++i) {
    try {
      r.u8();
      const std::uint64_t length = r.varint();
      r.u32();
      if (length > r.remaining()) break;
      r.skip(std::size_t(length));
    } catch (const FormatError&) { break; }
    out.chunkEnds.push_back(r.offset());
  }
  return out;
}

}  // namespace isoz
