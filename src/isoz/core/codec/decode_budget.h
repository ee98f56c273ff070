// The bounds a decoder keeps whatever a stream claims (DecodeOptions::
// maxVertices, maxCells), checked before the cells they count are made.
//
// Why the vertex bound can be checked level by level: the encoder refines a
// cell only when surface passes through it, so every refined cell of a level
// holds at least one surface unit cell of its own (cells of one level do not
// overlap), and each surface unit cell is at least one mesh vertex. A level
// that refines more cells than maxVertices therefore belongs to a mesh of more
// than maxVertices vertices, and decoding stops before making their children.
// Time and memory of a decode are so bounded by the limits (and the stream's
// size), never by what garbage claims: a few kilobytes of range-coded bits can
// otherwise describe hundreds of millions of cells.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include "isoz/codec.h"

namespace isoz {

class DecodeBudget {
 public:
  DecodeBudget(const DecodeOptions& options, int levels)
      : maxVertices_(options.maxVertices),
        maxCells_(options.maxCells ? options.maxCells : cellsFor(options.maxVertices)),
        refined_(new std::atomic<std::size_t>[std::size_t(levels) + 1]) {
    for (int l = 0; l <= levels; ++l) refined_[std::size_t(l)] = 0;
  }

  // Default cell bound: 8 cells a vertex (real surfaces have 2.1 to 2.7).
  static std::size_t cellsFor(std::size_t maxVertices) {
    return maxVertices > (std::size_t(-1) >> 4) ? std::size_t(-1) : maxVertices * 8;
  }

  // `refined` more cells of level l get their 8 children (thread-safe: bricks
  // of one level add up). Throws LimitError past a bound.
  void refine(int level, std::size_t refined) {
    const std::size_t r = refined_[std::size_t(level)] += refined;
    if (r > maxVertices_)
      throw LimitError("the stream describes more than " + std::to_string(maxVertices_) + " vertices (octree level " +
                       std::to_string(level) + " refines " + std::to_string(r) +
                       " cells, each holding one at least); raise the limit with --max-vertices "
                       "(DecodeOptions::maxVertices) if the stream is trusted");
    const std::size_t c = cells_ += refined * 8;
    if (c > maxCells_)
      throw LimitError("the stream describes more than " + std::to_string(maxCells_) + " octree cells (at level " +
                       std::to_string(level + 1) +
                       "); raise the limit with --max-cells (DecodeOptions::maxCells) if the stream is trusted");
  }

  // The finest level's surface vertices, once counted.
  void vertices(std::size_t n) const {
    if (n > maxVertices_)
      throw LimitError("the stream decodes to " + std::to_string(n) + " vertices, more than the limit of " +
                       std::to_string(maxVertices_) + "; raise it with --max-vertices (DecodeOptions::maxVertices)");
  }

 private:
  std::size_t maxVertices_, maxCells_;
  std::unique_ptr<std::atomic<std::size_t>[]> refined_;
  std::atomic<std::size_t> cells_{1};
};

}  // namespace isoz
