// What `isoz encode` and `isoz info` print about a stream.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "isoz/codec.h"

namespace isoz::cli {

struct StreamSummary {
  StreamHeader header;
  StreamStats stats;
  std::uint64_t vertices = 0;  // vertices of the final mesh
};


// The rate table: bytes and bits per vertex of each part of the stream.
void printRateTable(std::ostream& out, const StreamSummary& s);
nlohmann::json toJson(const StreamSummary& s);

const char* insideName(Inside inside);
const char* schemeName(ContextScheme scheme);
const char* sourceName(SourceKind source);

}  // namespace isoz::cli
