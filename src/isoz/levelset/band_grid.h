// A level set's narrow band gathered piece by piece, as the decoder makes the
// mesh (decodeSurfaceToSink): each piece's triangles give unsigned distances
// near them (narrow_band.h, a closest-point search over the cells within the
// band), merged into shared OpenVDB leaves by their minimum, and the piece
// is dropped. The distance to a union of triangle sets is the least of the
// distances to each, so the pieces may come in any order and from any
// thread. finish() signs the band by the decoded octree's own inside set,
// so the grid's inside voxels and tiles are exactly the stream's.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/sparse_bit_grid.h"
#include "isoz/levelset/level_set_options.h"

namespace isoz::levelset {

// Each polygon of a world-space mesh as index-space triangles (under xform):
// fanned from the vertex whose diagonals are shortest, as triangulated() does.
void indexTriangles(const PolygonMesh& worldMesh, const openvdb::math::Transform& xform,
                    std::vector<std::array<float, 3>>& points, std::vector<std::array<std::uint32_t, 3>>& triangles);

class BandGrid {
 public:
  // Throws std::invalid_argument when the stream's transform is singular or
  // not a uniform scale, or the half width is out of (0, kMaxLocalHalfWidth].
  BandGrid(const StreamHeader& header, const LevelSetOptions& options);
  ~BandGrid();

  // Adds a piece's distances; thread safe. False (and nothing added) when a
  // triangle is too wide for the local search (a coarse mesh).
  bool add(const PolygonMesh& worldPiece);

  // The signed level set (class level set, named as the stream's grid or
  // "surface"); the band is given to the grid, so finish() is called once.
  // inside: the whole octree's inside lattice points (decodeSurfaceToSink).
  openvdb::FloatGrid::Ptr finish(const SparseBitGrid& inside);

 private:
  using Leaf = openvdb::FloatTree::LeafNodeType;
  struct Stripe {
    std::mutex lock;
    std::unordered_map<std::uint64_t, std::unique_ptr<Leaf>> leaves;  // by packed leaf origin
  };
  static constexpr std::size_t kStripes = 64;

  StreamHeader header_;
  openvdb::math::Transform::Ptr xform_;
  float halfWidth_;
  float voxel_;       // world units
  float background_;  // world units
  std::unique_ptr<Stripe[]> stripes_;
};

}  // namespace isoz::levelset
