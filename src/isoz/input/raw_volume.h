// Headerless raw volumes (.raw, .raw.gz): x fastest, then y, then z; little endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "isoz/input.h"

namespace isoz::input {

int bytesPerSample(SampleType type);
const char* sampleTypeName(SampleType type);  // "u8", "i16", "u16", "f32"

// Parses the size and the sample type out of a file name such as
// "engine_256x256x128_uint8.raw.gz": the tokens between '_', '-' and '.'
// hold one "NXxNYxNZ" and one of u8|uint8|i16|int16|int16le|u16|uint16|
// uint16le|f32|float32|float32le (case does not matter).
std::optional<std::array<int, 3>> parseRawDims(const std::string& path);
std::optional<SampleType> parseRawType(const std::string& path);
std::optional<SampleType> parseSampleType(const std::string& token);

// Little-endian samples to floats.
void decodeSamples(const std::uint8_t* bytes, std::size_t count, SampleType type, float* out);

// Streams the file slab by slab (8 z-slices) into a sparse FloatGrid with an
// identity transform (or options.spacing). Leaves within two voxels of a
// sign change keep every sample exactly (edge crossings and gradients near
// the surface see the file's values); blocks whose samples and neighbours all
// lie on one side become inside tiles or stay outside background, so the
// grid's signs are those of the file everywhere. Needs options.iso.
InputGrid loadRawVolume(const std::string& path, const InputOptions& options);

}  // namespace isoz::input
