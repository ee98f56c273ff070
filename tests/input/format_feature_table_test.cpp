// The format features' one table (header_bits.h, kFeatureBits): for every
// row, the header writer sets the row's bit in its field, the reader reads it
// back, formatMinorFor gives the row's minor, and a header with the feature
// but not the one it requires is dropped by the writer and refused by the
// reader; below its first minor the bit is refused. So a new feature (a field
// of FormatFeatures and its row) is tested here with no test of its own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "isoz/core/format/crc32.h"
#include "isoz/core/format/header_bits.h"
#include "isoz/core/format/stream_format.h"

using namespace isoz;

namespace {

// A header of depth 3 at the origin: its payload starts at byte 7 (one
// length byte), the contexts byte is the payload's sixth byte (after depth,
// brick level and three one-byte origin varints), the features varint the
// seventh.
constexpr std::size_t kContextsAt = 7 + 5;
constexpr std::size_t kFeaturesAt = kContextsAt + 1;

// The row's feature with every feature it requires, transitively (the
// table puts each after the one it requires, so one pass backwards does).
FormatFeatures chainOf(std::size_t row) {
  FormatFeatures f;
  f.*kFeatureBits[row].feature = true;
  for (std::size_t i = row + 1; i-- > 0;)
    if (f.*kFeatureBits[i].feature && kFeatureBits[i].required != nullptr) f.*kFeatureBits[i].required = true;
  return f;
}

std::vector<std::uint8_t> streamWith(const FormatFeatures& f) {
  StreamHeader h;
  h.domain.levels = 3;
  h.features = f;
  return writeStream(h, {});
}

// `stream` with its header payload's byte `at` and its minor version
// replaced, the header CRC made right.
std::vector<std::uint8_t> withByte(std::vector<std::uint8_t> stream, std::size_t at, std::uint8_t value,
                                   std::uint8_t minor) {
  REQUIRE(stream[6] < 128);  // one length byte
  const std::size_t length = stream[6];
  stream[at] = value;
  stream[5] = minor;
  const std::uint32_t crc = crc32(stream.data() + 7, length, crc32(stream.data(), 7));
  for (int i = 0; i < 4; ++i) stream[7 + length + std::size_t(i)] = std::uint8_t(crc >> (8 * i));
  return stream;
}

std::string refusal(const std::vector<std::uint8_t>& stream) {
  try {
    parseStreamHeader(stream.data(), stream.size());
  } catch (const FormatError& e) { return e.what(); }
  return "";
}

}  // namespace

TEST_CASE("every format feature of the table is written, read, versioned and refused without what it requires",
          "[format]") {
  for (std::size_t row = 0; row < std::size(kFeatureBits); ++row) {
    const FeatureBit& b = kFeatureBits[row];
    INFO("feature " << b.name);
    const FormatFeatures f = chainOf(row);
    std::uint8_t minor = 0;
    for (const FeatureBit& c : kFeatureBits)
      if (f.*c.feature) minor = std::max(minor, c.firstMinor);
    CHECK(minor == b.firstMinor);  // a feature needs no later minor's feature

    // The writer sets the bit in its field, and marks the stream with the minor.
    const std::vector<std::uint8_t> bytes = streamWith(f);
    StreamHeader h;
    h.features = f;
    CHECK(formatMinorFor(h) == b.firstMinor);
    CHECK(bytes[5] == b.firstMinor);
    const bool inFeatures = b.field == HeaderField::Features;
    const std::size_t at = inFeatures ? kFeaturesAt : kContextsAt;
    CHECK((bytes[at] & b.mask) != 0);
    CHECK(((contextsByte(h) & kFeaturesBit) != 0) == inFeatures);
    CHECK(((inFeatures ? featuresField(h) : contextsByte(h)) & b.mask) != 0);
    const std::vector<std::string> names = inFeatures ? featureBitNames(h) : contextsBitNames(h);
    CHECK(std::find(names.begin(), names.end(), b.name) != names.end());

    // The reader reads it back: the same features, and the same bytes again.
    const StreamHeader read = parseStreamHeader(bytes.data(), bytes.size());
    CHECK(read.features == f);
    CHECK(read.features.*b.feature);
    CHECK(writeStream(read, {}) == bytes);

    // Without the feature it requires: the writer drops it, the reader
    // refuses the bytes with the row's words.
    if (b.required != nullptr) {
      FormatFeatures without = f;
      without.*b.required = false;
      const std::vector<std::uint8_t> withoutBytes = streamWith(without);
      const StreamHeader dropped = parseStreamHeader(withoutBytes.data(), withoutBytes.size());
      CHECK_FALSE(dropped.features.*b.feature);
      CHECK_FALSE(dropped.features.*b.required);
      std::uint64_t requiredMask = 0;
      HeaderField requiredField = HeaderField::Contexts;
      for (const FeatureBit& c : kFeatureBits)
        if (c.feature == b.required) requiredMask = c.mask, requiredField = c.field;
      REQUIRE(requiredField == HeaderField::Contexts);  // the features varint's bits require contexts bits so far
      const std::vector<std::uint8_t> corrupt =
          withByte(bytes, kContextsAt, std::uint8_t(bytes[kContextsAt] & ~requiredMask), b.firstMinor);
      CHECK(refusal(corrupt) == b.withoutRequired);
    }

    // Below its first minor the stream is refused: with the row's words, or
    // as an unknown scheme (the bit is part of it there).
    if (b.firstMinor > 0) {
      const std::string early =
          refusal(withByte(bytes, kContextsAt, bytes[kContextsAt], std::uint8_t(b.firstMinor - 1)));
      CHECK_FALSE(early.empty());
      if (b.tooEarly != nullptr)
        CHECK(early == std::string(b.tooEarly) + " in a 3." + std::to_string(b.firstMinor - 1) + " stream");
      else
        CHECK(early.find("unknown") != std::string::npos);
    }
  }
}

TEST_CASE("the table's bits are all the header's: the contexts byte's are the features', bit 1 and the scheme's",
          "[format]") {
  std::uint8_t contexts = kFeaturesBit | 0x01;  // the features varint follows; the scheme (since 3.4)
  std::uint64_t features = 0;
  for (const FeatureBit& b : kFeatureBits) {
    CHECK(b.name != nullptr);
    CHECK((b.required == nullptr) ==
          (b.feature == &FormatFeatures::interFrame));  // every feature but the first needs one
    if (b.field == HeaderField::Contexts) {
      CHECK((contexts & b.mask) == 0);
      contexts |= std::uint8_t(b.mask);
    } else {
      features |= b.mask;
      CHECK(b.firstMinor >= 4);  // the features varint is 3.4's
    }
  }
  CHECK(contexts == 0xFF);
  CHECK(features == knownFeatures(kFormatMinor));
  CHECK(knownFeatures(3) == 0);
}
