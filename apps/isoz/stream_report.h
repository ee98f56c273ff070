// What `isoz encode` and `isoz info` print about a stream.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "isoz/codec.h"
#include "isoz/core/format/stream_names.h"  // insideName, schemeName, sourceName

namespace isoz::cli {

struct StreamSummary {
  StreamHeader header;
  StreamStats stats;
  std::uint64_t vertices = 0;  // vertices of the final mesh
};

// The rate table: bytes and bits per vertex of each part of the stream.
void printRateTable(std::ostream& out, const StreamSummary& s);
nlohmann::json toJson(const StreamSummary& s);

}  // namespace isoz::cli
