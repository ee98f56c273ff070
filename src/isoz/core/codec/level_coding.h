// One octree level as bytes: the payload of an 'O' chunk, and of each brick
// substream of a 'B' chunk (docs/FORMAT.md): varint leafLength, the leaf
// stream, then the sign stream, each range-coded from a fresh coder.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/decode_budget.h"
#include "isoz/core/codec/octree_traversal.h"
#include "isoz/core/entropy/range_coder.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/substreams.h"

namespace isoz {

// Codes level l (its leaf pass unless `leafPass` is false: a brick's own
// cell is refined by definition) and returns the payload.
inline std::vector<std::uint8_t> encodeLevel(OctreeTraversal<RangeEncoder>& t, int l, bool leafPass, LevelStats& ls) {
  RangeEncoder leafCoder, signCoder;
  if (leafPass) t.leafPass(l, leafCoder);
  t.signPass(l, signCoder);
  ls.leafBits += leafCoder.symbols();
  ls.signBits += signCoder.symbols();
  const std::vector<std::uint8_t> leaf = leafCoder.finish(), sign = signCoder.finish();
  ls.leafBytes += leaf.size();
  ls.signBytes += sign.size();
  ByteWriter w;
  w.varint(leaf.size());
  w.bytes(leaf);
  w.bytes(sign);
  return std::move(w.bytes());
}

// Decodes level l from `payload` (possibly cut). Returns true when the level
// decoded completely; false when the bytes ran out (cells not decided stay
// Pending). Throws FormatError for a payload that contradicts itself.
// `budget` is told the level's refined cells (as level `globalLevel` of the
// whole octree) before their children are made.
inline bool decodeLevel(OctreeTraversal<RangeDecoder>& t, int l, bool leafPass, const ByteSpan& payload,
                        const std::string& what, LevelStats& ls, DecodeBudget& budget, int globalLevel) {
  ByteReader r(payload.data, payload.available, what);
  std::uint64_t leafLen;
  try {
    leafLen = r.varint();
  } catch (const FormatError&) {
    if (!payload.complete()) return false;  // cut inside the first bytes
    throw;
  }
  if (payload.complete() && leafLen > r.remaining())
    throw FormatError("corrupted stream: " + what + ": leaf stream longer than its payload");
  if (!leafPass && leafLen != 0)
    throw FormatError("corrupted stream: " + what + ": a brick's own cell has no leaf bit");
  const std::size_t leafAvail = std::size_t(std::min<std::uint64_t>(leafLen, r.remaining()));
  ls.leafBytes += std::size_t(leafLen);
  ls.signBytes += payload.length - std::min<std::size_t>(payload.length, r.offset() + std::size_t(leafLen));
  if (leafPass) {
    RangeDecoder leafCoder(r.cursor(), leafAvail, leafAvail < leafLen);
    if (!t.leafPass(l, leafCoder)) return false;
    budget.refine(globalLevel, t.refinedCells(l));  // a brick's own cell was counted with the bricks
  }
  RangeDecoder signCoder(r.cursor() + leafAvail, r.remaining() - leafAvail, !payload.complete());
  return t.signPass(l, signCoder) && payload.complete();
}

}  // namespace isoz
