// Brick substreams: a chunk payload that holds one byte string per brick.
//
// Layout (docs/FORMAT.md, "Brick tables"): varint `sharedLength`, the shared
// bytes, varint `count`, `count` varint lengths, then the substreams back to
// back. The table comes first so that a reader can find any brick's bytes
// without reading the others (parallel decoding, regions of interest).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isoz {

// Bytes of one substream in a (possibly cut) buffer.
struct ByteSpan {
  const std::uint8_t* data = nullptr;  // null: the substream is not in the buffer at all
  std::size_t length = 0;              // as written
  std::size_t available = 0;           // present in the buffer (< length when the stream is cut)
  bool complete() const { return available == length; }
  // Some of it is in the buffer (or it is empty): a default span is absent.
  bool present() const { return data != nullptr && (available > 0 || length == 0); }
};

std::vector<std::uint8_t> writeSubstreams(const std::vector<std::uint8_t>& shared,
                                          const std::vector<std::vector<std::uint8_t>>& substreams);

struct SubstreamTable {
  bool tableComplete = false;     // shared part and length table are all present
  ByteSpan shared;                // the shared bytes (may be cut)
  std::vector<ByteSpan> streams;  // empty unless tableComplete
};

// The shared part alone (readable before the brick count is known). Returns
// false when the present bytes end inside it.
bool readSharedPart(const std::uint8_t* payload, std::size_t available, std::size_t length, const std::string& what,
                    ByteSpan& shared);

// `payload` holds `available` of the chunk's `length` payload bytes. Throws
// FormatError when the table contradicts the chunk's length, or (for a
// complete table) lists other than `expectedCount` substreams. `what` names
// the chunk in messages.
SubstreamTable readSubstreams(const std::uint8_t* payload, std::size_t available, std::size_t length,
                              std::size_t expectedCount, const std::string& what);

}  // namespace isoz
