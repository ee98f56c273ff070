// What `isoz encode`, `isoz info` and the Python module (isoz.info) report
// about a stream: the rate table and the fields of `info --json` (their list:
// stream_fields.h) as a nlohmann::json object.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "isoz/report/stream_fields.h"

namespace isoz::report {

// The rate table: bytes and bits per vertex of each part of the stream.
void printRateTable(std::ostream& out, const StreamSummary& s);
nlohmann::json toJson(const StreamSummary& s);
// {"header": ..., "chunks": [...]} of a parsed stream (stream_layout_fields.h).
nlohmann::json toJson(const ParsedStream& p);

}  // namespace isoz::report
