// The sign octree: the inside/outside structure of an isosurface, coarse to fine.
//
// The domain is a cube of N = 2^L + 1 grid points per axis. Level 0 is the
// root cell (the whole domain); a cell at level l has edge 2^(L-l) points, and
// level L holds the unit cells. Every cell stores the signs of its 8 corners
// (bit c is corner c, see cell_key.h; 1 = inside). A cell is a leaf when all
// grid points in it carry one sign, or when it is a unit cell; other cells
// are refined into 8 children. Unit cells whose corners disagree hold the
// surface: they become the vertices of the Dual Contouring mesh.
//
// Cells of a level are kept in breadth-first order, the order in which the
// codec visits (and so the decoder creates) them. This one structure is both
// what the encoder transmits and what the decoder reconstructs, so
// round-trip tests compare them with ==.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/cell_key.h"
#include "isoz/core/octree/domain.h"
#include "isoz/core/util/flat_map.h"

namespace isoz {

enum class CellState : std::uint8_t {
  Leaf = 0,     // all points of the cell share one sign (or it is a unit cell)
  Refined = 1,  // its 8 children exist in the next level
  Pending = 2,  // not yet decided: a decoder that has only part of the stream
};

struct OctreeCell {
  Key key = 0;               // level-local cell coordinates
  std::uint8_t corners = 0;  // corner signs, bit c = corner c, 1 = inside
  CellState state = CellState::Pending;

  bool homogeneous() const { return corners == 0 || corners == 0xFF; }
  bool operator==(const OctreeCell& o) const { return key == o.key && corners == o.corners && state == o.state; }
};

class OctreeLevel {
 public:
  OctreeLevel() = default;
  OctreeLevel(const OctreeLevel& o) : cells_(o.cells_) {}
  OctreeLevel(OctreeLevel&& o) noexcept : cells_(std::move(o.cells_)), index_(o.index_.exchange(nullptr)) {}
  OctreeLevel& operator=(const OctreeLevel& o) {
    if (this != &o) cells_ = o.cells_, dropIndex();
    return *this;
  }
  OctreeLevel& operator=(OctreeLevel&& o) noexcept {
    if (this != &o) {
      cells_ = std::move(o.cells_);
      delete index_.exchange(o.index_.exchange(nullptr));
    }
    return *this;
  }
  ~OctreeLevel() { delete index_.load(); }

  const std::vector<OctreeCell>& cells() const { return cells_; }
  std::size_t size() const { return cells_.size(); }
  const OctreeCell& operator[](std::size_t i) const { return cells_[i]; }
  OctreeCell& operator[](std::size_t i) { return cells_[i]; }

  // Appends a cell; keys must be unique within a level.
  void add(const OctreeCell& cell) {
    if (FlatMap<std::uint32_t>* index = index_.load(std::memory_order_relaxed))
      index->insert(cell.key, std::uint32_t(cells_.size()));
    cells_.push_back(cell);
  }
  void reserve(std::size_t n) { cells_.reserve(n); }
  // Drops every cell and gives the memory back.
  void release() { *this = OctreeLevel(); }
  // Gives the key index's memory back (find() builds it again if asked).
  void dropIndex() { delete index_.exchange(nullptr); }
  // Position of the cell with this key, or -1.
  std::int64_t find(Key key) const {
    const std::uint32_t* i = index().find(key);
    return i ? std::int64_t(*i) : -1;
  }
  bool operator==(const OctreeLevel& o) const { return cells_ == o.cells_; }

 private:
  // The key index, built by the first find(): the codecs walk levels in
  // order and never look a cell up by key, so a decode does not pay for an
  // index (the table and its page faults:
  // docs/notes/2026-12-24-figures-from-comments.md).
  // Safe to call from several threads at once (bricks share the top levels).
  const FlatMap<std::uint32_t>& index() const {
    if (const FlatMap<std::uint32_t>* index = index_.load(std::memory_order_acquire)) return *index;
    return buildIndex();
  }
  const FlatMap<std::uint32_t>& buildIndex() const;

  std::vector<OctreeCell> cells_;
  mutable std::atomic<FlatMap<std::uint32_t>*> index_{nullptr};
};

class SignOctree {
 public:
  SignOctree() = default;
  explicit SignOctree(const Domain& domain) : domain_(domain), levels_(domain.levels + 1) {}

  const Domain& domain() const { return domain_; }
  int depth() const { return domain_.levels; }  // L
  const OctreeLevel& level(int l) const { return levels_[l]; }
  OctreeLevel& level(int l) { return levels_[l]; }

  // The cell with this key at level l, or nullptr.
  const OctreeCell* find(int l, Key key) const {
    std::int64_t i = levels_[l].find(key);
    return i < 0 ? nullptr : &levels_[l][std::size_t(i)];
  }

  // Sign of a lattice point (finest-level coordinates in [0, 2^L]): 1 inside,
  // 0 outside, -1 when the decoded part of the stream does not tell yet.
  int pointSign(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

  // Unit cells whose corners disagree (each holds at least one mesh vertex).
  std::size_t surfaceCellCount() const;
  // Total number of cells over all levels.
  std::size_t cellCount() const;
  // True when the octree gives every lattice point's sign: a root, no cell
  // Pending, and every Refined cell's 8 children in the next level (a whole
  // decode, or a prefix past the octree's levels). False for a --bbox
  // region's decode: the bricks it leaves out are refined cells without
  // children, coarse mixed cells.
  bool complete() const;

  bool operator==(const SignOctree& o) const { return domain_ == o.domain_ && levels_ == o.levels_; }
  bool operator!=(const SignOctree& o) const { return !(*this == o); }

 private:
  Domain domain_;
  std::vector<OctreeLevel> levels_;
};

}  // namespace isoz
