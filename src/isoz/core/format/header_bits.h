// The bits of a stream header's contexts byte and features varint
// (docs/FORMAT.md, "Header"), with the names a report gives them: one table
// that the writer, the reader and `isoz info` share, so that a new bit is
// added in one place. The names are FORMAT.md's section titles, lowercase.
#pragma once

#include <cstdint>
#include <iterator>  // std::size
#include <string>
#include <vector>

#include "isoz/core/format/stream_format.h"

namespace isoz {

// Contexts byte: bit 7 an inter frame; bit 6 (with bit 7) geometry coded
// against the previous frame's vertices; bit 5 (3.1, with bit 6) tangents
// taken from those vertices; bit 4 (3.2, with bit 5) a flag per referenced
// vertex, which may code its own tangent bins; bit 3 (3.3, with bit 5)
// refined reference contexts; bit 2 (3.2, with bit 5) a smooth motion field;
// bit 1 (3.4) the features varint follows. Each bit was part of the scheme
// below the minor that gave it its meaning, so an older decoder refuses the
// stream ("unknown context scheme") instead of misreading it; since 3.4 the
// scheme is bit 0 alone.
constexpr std::uint8_t kInterBit = 0x80;
constexpr std::uint8_t kGeometryReferenceBit = 0x40;
constexpr std::uint8_t kReferenceTangentsBit = 0x20;  // 3.1
constexpr std::uint8_t kTangentFlagsBit = 0x10;       // 3.2 (codec/tangent_flags.h)
constexpr std::uint8_t kRefinedReferencesBit = 0x08;  // 3.3 (codec/refined_references.h)
constexpr std::uint8_t kSmoothMotionBit = 0x04;       // 3.2 (reference/smooth_motion.h)
constexpr std::uint8_t kFeaturesBit = 0x02;           // 3.4: the features varint follows

// The features varint (3.4): a decoder refuses a bit it does not know (a
// later minor's), as an earlier minor refuses a contexts bit.
constexpr std::uint64_t kFeatureClampedTangents = 0x01;  // 3.4, with contexts bit 5 (codec/clamped_tangents.h)
constexpr std::uint64_t kKnownFeatures = kFeatureClampedTangents;

struct NamedBit {
  std::uint64_t mask;
  std::uint8_t firstMinor;  // below it, the bit is part of the scheme (contexts) or absent (features)
  const char* name;
};

// From the high bit down, as FORMAT.md lists them.
inline constexpr NamedBit kContextsBitNames[] = {
    {kInterBit, 0, "inter frame"},
    {kGeometryReferenceBit, 0, "inter-frame geometry"},
    {kReferenceTangentsBit, 1, "reference tangents"},
    {kTangentFlagsBit, 2, "tangent flags"},
    {kRefinedReferencesBit, 3, "refined references"},
    {kSmoothMotionBit, 2, "smooth motion"},
    {kFeaturesBit, 4, "features field"},
};
inline constexpr NamedBit kFeatureBitNames[] = {
    {kFeatureClampedTangents, 4, "clamped reference tangents"},
};

// The contexts byte and the features varint (0: none written) of a header,
// exactly as writeStream writes them. For a header that parseStreamHeader
// read, they are the bytes it read: the reader refuses every combination of
// bits that the writer does not make.
std::uint8_t contextsByte(const StreamHeader& header);
std::uint64_t featuresField(const StreamHeader& header);

// The names of the bits set in a value, in the tables' order.
inline std::vector<std::string> bitNames(const NamedBit* table, std::size_t n, std::uint64_t value) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i)
    if (value & table[i].mask) names.push_back(table[i].name);
  return names;
}
inline std::vector<std::string> contextsBitNames(const StreamHeader& h) {
  return bitNames(kContextsBitNames, std::size(kContextsBitNames), contextsByte(h));
}
inline std::vector<std::string> featureBitNames(const StreamHeader& h) {
  return bitNames(kFeatureBitNames, std::size(kFeatureBitNames), featuresField(h));
}

}  // namespace isoz
