// The bits of a stream header's contexts byte and features varint
// (docs/FORMAT.md, "Header"), and kFeatureBits: for each field of
// FormatFeatures its bit, first minor, required feature and name, the one
// table that the writer, the reader, formatMinorFor and `isoz info` share, so
// that a new feature is a field of FormatFeatures and a row here.
#pragma once

#include <cstddef>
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

// Where a feature's bit is: the contexts byte or the features varint.
enum class HeaderField : std::uint8_t { Contexts, Features };

// One feature of FormatFeatures: its bit, the first minor that gives the bit
// that meaning, the feature it requires, its name (FORMAT.md's section title,
// lowercase) and the reader's refusals.
struct FeatureBit {
  bool FormatFeatures::*feature;
  HeaderField field;
  std::uint64_t mask;
  std::uint8_t firstMinor;
  bool FormatFeatures::*required;  // nullptr: none
  const char* name;
  const char* withoutRequired;  // the reader's refusal of the bit without the one it required
  // Below firstMinor: null, a contexts bit is part of the scheme (which then
  // is unknown); else the reader refuses the bit with this, " in a 3.m stream".
  const char* tooEarly;
};

// Every feature, each after the one it required, in the order the reader
// checks them (contexts byte, then features varint).
inline constexpr FeatureBit kFeatureBits[] = {
    {&FormatFeatures::interFrame, HeaderField::Contexts, kInterBit, 0, nullptr, "inter frame", nullptr, nullptr},
    {&FormatFeatures::geometryReference, HeaderField::Contexts, kGeometryReferenceBit, 0, &FormatFeatures::interFrame,
     "inter-frame geometry", "header: geometry coded against a previous frame in a stream that is no inter frame",
     nullptr},
    {&FormatFeatures::referenceTangents, HeaderField::Contexts, kReferenceTangentsBit, 1,
     &FormatFeatures::geometryReference, "reference tangents",
     "header: tangents taken from a previous frame's vertices in a stream whose geometry does not refer to them",
     "header: tangents taken from a previous frame's vertices (format 3.1)"},
    {&FormatFeatures::tangentFlags, HeaderField::Contexts, kTangentFlagsBit, 2, &FormatFeatures::referenceTangents,
     "tangent flags", "header: per-vertex tangent flags in a stream whose vertices take no reference tangents",
     "header: per-vertex tangent flags (format 3.2)"},
    {&FormatFeatures::smoothMotion, HeaderField::Contexts, kSmoothMotionBit, 2, &FormatFeatures::referenceTangents,
     "smooth motion", "header: a smooth motion field (format 3.2) in a stream without reference tangents", nullptr},
    {&FormatFeatures::refinedReferences, HeaderField::Contexts, kRefinedReferencesBit, 3,
     &FormatFeatures::referenceTangents, "refined references",
     "header: refined reference contexts (format 3.3) in a stream without reference tangents", nullptr},
    {&FormatFeatures::clampedTangents, HeaderField::Features, kFeatureClampedTangents, 4,
     &FormatFeatures::referenceTangents, "clamped reference tangents",
     "header: clamped reference tangents (format 3.4) in a stream without reference tangents", nullptr},
};

// FormatFeatures is its scheme and one bool per row: a field without a row
// (or a row too many) stops the build.
static_assert(sizeof(FormatFeatures) == sizeof(ContextScheme) + std::size(kFeatureBits) * sizeof(bool),
              "every FormatFeatures field needs its row in kFeatureBits");

namespace detail {
constexpr bool requiredComesFirst() {
  for (std::size_t i = 0; i < std::size(kFeatureBits); ++i) {
    if (kFeatureBits[i].required == nullptr) continue;
    bool seen = false;
    for (std::size_t j = 0; j < i; ++j) seen = seen || kFeatureBits[j].feature == kFeatureBits[i].required;
    if (!seen) return false;
  }
  return true;
}
constexpr bool distinctBits() {
  for (std::size_t i = 0; i < std::size(kFeatureBits); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (kFeatureBits[i].field == kFeatureBits[j].field && (kFeatureBits[i].mask & kFeatureBits[j].mask) != 0)
        return false;
  return true;
}
}  // namespace detail
static_assert(detail::requiredComesFirst(), "a feature's row must follow the row of the feature it required");
static_assert(detail::distinctBits(), "two features share a bit");

// The features varint's bits that a decoder of `minor` knows; it refuses the
// others (a later minor's), as an earlier minor refuses a contexts bit.
constexpr std::uint64_t knownFeatures(std::uint8_t minor) {
  std::uint64_t known = 0;
  for (const FeatureBit& b : kFeatureBits)
    if (b.field == HeaderField::Features && b.firstMinor <= minor) known |= b.mask;
  return known;
}

// The features, each kept only with the one it required (in the table's
// order, so that a chain drops whole): what writeStream writes.
constexpr FormatFeatures withRequirements(FormatFeatures f) {
  for (const FeatureBit& b : kFeatureBits)
    if (b.required != nullptr && !(f.*b.required)) f.*b.feature = false;
  return f;
}

// The contexts byte and the features varint (0: none written) of a header,
// exactly as writeStream writes them. For a header that parseStreamHeader
// read, they are the bytes it read: the reader refuses every combination of
// bits that the writer does not make.
std::uint8_t contextsByte(const StreamHeader& header);
std::uint64_t featuresField(const StreamHeader& header);

// The names of the bits set in the contexts byte (from the high bit down, as
// FORMAT.md lists them) and in the features varint.
inline std::vector<std::string> contextsBitNames(const StreamHeader& h) {
  const std::uint8_t contexts = contextsByte(h);
  std::vector<std::string> names;
  for (unsigned bit = 0x80; bit != 0; bit >>= 1) {
    if (!(contexts & bit)) continue;
    if (bit == kFeaturesBit) names.push_back("features field");
    for (const FeatureBit& b : kFeatureBits)
      if (b.field == HeaderField::Contexts && b.mask == bit) names.push_back(b.name);
  }
  return names;
}
inline std::vector<std::string> featureBitNames(const StreamHeader& h) {
  const std::uint64_t features = featuresField(h);
  std::vector<std::string> names;
  for (const FeatureBit& b : kFeatureBits)
    if (b.field == HeaderField::Features && (features & b.mask)) names.push_back(b.name);
  return names;
}

}  // namespace isoz
