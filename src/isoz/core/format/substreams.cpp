#include "isoz/core/format/substreams.h"

#include <algorithm>

#include "isoz/core/format/byte_io.h"

namespace isoz {

std::vector<std::uint8_t> writeSubstreams(const std::vector<std::uint8_t>& shared,
                                          const std::vector<std::vector<std::uint8_t>>& substreams) {
  ByteWriter w;
  w.varint(shared.size());
  w.bytes(shared);
  w.varint(substreams.size());
  for (const auto& s : substreams) w.varint(s.size());
  for (const auto& s : substreams) w.bytes(s);
  return std::move(w.bytes());
}

namespace {

// Reads the shared part's length and bytes; false when they are cut.
bool readShared(ByteReader& r, std::size_t length, const std::string& what, ByteSpan& shared,
                const std::uint8_t* payload) {
  std::uint64_t sharedLen;
  try {
    sharedLen = r.varint();
  } catch (const FormatError&) { return false; }
  if (sharedLen > length - std::min(length, r.offset()))
    throw FormatError("corrupted stream: " + what + ": shared part longer than its chunk");
  shared.data = payload + r.offset();
  shared.length = std::size_t(sharedLen);
  shared.available = std::min<std::size_t>(shared.length, r.remaining());
  if (!shared.complete()) return false;
  r.skip(shared.length);
  return true;
}

// Reads the table from the present bytes; returns false when they end inside it.
bool readTable(ByteReader& r, std::size_t length, std::size_t expectedCount, const std::string& what, SubstreamTable& t,
               const std::uint8_t* payload) {
  if (!readShared(r, length, what, t.shared, payload)) return false;
  std::uint64_t count;
  std::vector<std::uint64_t> lengths;
  try {
    count = r.varint();
  } catch (const FormatError&) {
    return false;  // cut inside the table
  }
  if (count != expectedCount)
    throw FormatError("corrupted stream: " + what + " lists " + std::to_string(count) +
                      " brick substreams, the octree has " + std::to_string(expectedCount) + " bricks");
  lengths.resize(std::size_t(count));
  try {
    for (auto& l : lengths) l = r.varint();
  } catch (const FormatError&) { return false; }
  std::uint64_t offset = r.offset();
  for (std::uint64_t l : lengths) {
    if (l > length || offset + l > length)
      throw FormatError("corrupted stream: " + what + ": brick substreams are longer than their chunk");
    ByteSpan s;
    s.data = payload + offset;
    s.length = std::size_t(l);
    const std::uint64_t present = r.offset() + r.remaining();  // bytes of the payload in the buffer
    s.available = present <= offset ? 0 : std::size_t(std::min<std::uint64_t>(l, present - offset));
    t.streams.push_back(s);
    offset += l;
  }
  if (offset != length)
    throw FormatError("corrupted stream: " + what + ": " + std::to_string(length - offset) +
                      " bytes after the last brick substream");
  return true;
}

}  // namespace

bool readSharedPart(const std::uint8_t* payload, std::size_t available, std::size_t length, const std::string& what,
                    ByteSpan& shared) {
  ByteReader r(payload, available, what);
  if (readShared(r, length, what, shared, payload)) return true;
  if (available >= length) throw FormatError("corrupted stream: " + what + ": the shared part runs past its chunk");
  return false;
}

SubstreamTable readSubstreams(const std::uint8_t* payload, std::size_t available, std::size_t length,
                              std::size_t expectedCount, const std::string& what) {
  SubstreamTable t;
  ByteReader r(payload, available, what);
  t.tableComplete = readTable(r, length, expectedCount, what, t, payload);
  if (!t.tableComplete && available >= length)
    throw FormatError("corrupted stream: " + what + ": the brick table runs past the end of its chunk");
  if (!t.tableComplete) t.streams.clear();
  return t;
}

}  // namespace isoz
