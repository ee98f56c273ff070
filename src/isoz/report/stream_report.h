// What `isoz encode`, `isoz info` and the Python module (isoz.info) report
// about a stream: the rate table and the fields of `info --json`.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "isoz/codec.h"
#include "isoz/core/format/stream_names.h"  // insideName, schemeName, sourceName

namespace isoz::report {

struct StreamSummary {
  StreamHeader header;
  StreamStats stats;
  std::uint64_t vertices = 0;  // vertices of the final mesh
};

// The rate table: bytes and bits per vertex of each part of the stream.
void printRateTable(std::ostream& out, const StreamSummary& s);
nlohmann::json toJson(const StreamSummary& s);

}  // namespace isoz::report
