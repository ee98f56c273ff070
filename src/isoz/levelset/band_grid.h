// A level set's narrow band gathered piece by piece, as the decoder makes the
// mesh (decodeSurfaceToSink): each piece's triangles give unsigned distances
// near them (narrow_band.h, a closest-point search over the cells within the
// band), merged into shared OpenVDB leaves by their minimum, and the piece
// is dropped. The distance to a union of triangle sets is the least of the
// distances to each, so the pieces may come in any order and from any
// thread. A whole decode's band is signed by the decoded octree's own inside
// set (Signs::Octree), so the grid's inside voxels and tiles are exactly the
// stream's. A prefix's or a --bbox decode's octree does not say on which
// side of its coarse cells' surface a voxel inside such a cell lies, so
// their band is signed by the mesh itself (Signs::Mesh): each voxel by the
// angle-weighted pseudo-normal of its nearest feature (narrow_band.h; exact
// on a closed 2-manifold, which every decode is), the rest by OpenVDB's
// signedFloodFill.
// Triangles wider than the local search takes (a prefix's coarse cells)
// are cut first (split_triangles.h). Distances are in index space, times
// the voxel size along x: for voxels that are not cubes (a non-uniform
// scale or a shear), what OpenVDB's meshToLevelSet computes too.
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
  enum class Signs {
    Octree,  // finish(inside): a whole decode's inside lattice points
    Mesh,    // finish(): the nearest feature's side, then signedFloodFill
  };
  // Throws std::invalid_argument when the stream's transform is singular,
  // or the half width is out of (0, kMaxLocalHalfWidth].
  BandGrid(const StreamHeader& header, const LevelSetOptions& options, Signs signs = Signs::Octree);
  ~BandGrid();

  // Adds a piece's distances; thread safe. Throws std::invalid_argument
  // for a piece the search cannot take (coordinates beyond 2^22 voxels).
  void add(const PolygonMesh& worldPiece);

  // The signed level set (class level set, named as the stream's grid or
  // "surface"); the band is given to the grid, so finish() is called once.
  // inside: the whole octree's inside lattice points (decodeSurfaceToSink).
  openvdb::FloatGrid::Ptr finish(const SparseBitGrid& inside);
  // Signs::Mesh: signed by the band's own sides.
  openvdb::FloatGrid::Ptr finish();

 private:
  using Leaf = openvdb::FloatTree::LeafNodeType;
  using Upper = openvdb::FloatTree::RootNodeType::ChildNodeType;  // 4096^3 voxels
  using Lower = Upper::ChildNodeType;                             // 128^3 voxels: 16^3 leaves
  // The band's leaves are made in the tree's own lower internal nodes as
  // the pieces come, so that the tree is built by the threads that add the
  // band: a lower node's leaves are found by direct index, the nodes by a
  // hash map in one of kStripes stripes (a lock each), and finish() hangs
  // the lower nodes (1,208 on the 2048^3 sphere, not its 404,839 leaves)
  // into upper ones.
  struct Stripe {
    std::mutex lock;
    std::unordered_map<std::uint64_t, std::unique_ptr<Lower>> nodes;  // by packed node origin
  };
  static constexpr std::size_t kStripes = 64;

  // The lower nodes, taken from the stripes.
  std::vector<std::unique_ptr<Lower>> takeNodes();
  // Calls sign(leaf) for every leaf, in parallel.
  template <class SignLeaf>
  static void forEachLeaf(const std::vector<std::unique_ptr<Lower>>& nodes, const SignLeaf& sign);
  openvdb::FloatGrid::Ptr gridOf(std::vector<std::unique_ptr<Lower>>& nodes) const;

  StreamHeader header_;
  openvdb::math::Transform::Ptr xform_;
  Signs signs_;
  float halfWidth_;
  float voxel_;       // world units
  float background_;  // world units
  std::unique_ptr<Stripe[]> stripes_;
};

}  // namespace isoz::levelset
