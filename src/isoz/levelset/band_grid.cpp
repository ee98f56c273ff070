#include "isoz/levelset/band_grid.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/levelset/narrow_band.h"
#include "isoz/levelset/split_triangles.h"
#include "isoz/levelset/vdb_transform.h"

namespace isoz::levelset {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A leaf origin (multiples of 8, |coordinate| < 2^23) as one key: 21 bits a block coordinate.
std::uint64_t leafKey(const std::array<std::int32_t, 3>& o) {
  constexpr std::int64_t kBias = std::int64_t(1) << 20;
  return std::uint64_t((o[0] >> 3) + kBias) | (std::uint64_t((o[1] >> 3) + kBias) << 21) |
         (std::uint64_t((o[2] >> 3) + kBias) << 42);
}

std::size_t stripeOf(std::uint64_t key) { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> 58); }

// A piece's triangles after splitWideTriangles: above 2^28 (some 6 GB of
// triangles and band; the 2048^3 sphere whole has 37 M) a hostile prefix's
// huge cells are refused, not allocated.
constexpr std::size_t kMaxPieceTriangles = std::size_t(1) << 28;

}  // namespace

void indexTriangles(const PolygonMesh& mesh, const openvdb::math::Transform& xform,
                    std::vector<std::array<float, 3>>& points, std::vector<std::array<std::uint32_t, 3>>& triangles) {
  points.resize(mesh.positions.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    const openvdb::Vec3d q = xform.worldToIndex(openvdb::Vec3d(p[0], p[1], p[2]));
    points[i] = {float(q[0]), float(q[1]), float(q[2])};
  }
  // Distances need no check that a diagonal is not already an edge.
  triangles.clear();
  triangles.reserve(mesh.faceVertices.size() / 2);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    if (n < 3) continue;
    std::size_t best = 0;
    double bestLen = -1;
    for (std::size_t s = 0; s < n && n > 3; ++s) {
      const double len = fanDiagonalLength(mesh, f, s);
      if (bestLen < 0 || len < bestLen) bestLen = len, best = s;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) triangles.push_back({v[best], v[(best + k) % n], v[(best + k + 1) % n]});
  }
}

BandGrid::BandGrid(const StreamHeader& header, const LevelSetOptions& options, Signs signs)
    : header_(header), signs_(signs), halfWidth_(options.halfWidth), stripes_(new Stripe[kStripes]) {
  openvdb::initialize();
  if (!(halfWidth_ > 0) || halfWidth_ > kMaxLocalHalfWidth)
    throw std::invalid_argument("BandGrid: the half width must be in (0, " + std::to_string(kMaxLocalHalfWidth) +
                                "] voxels");
  xform_ = levelset::vdbTransform(header.transform);
  // OpenVDB's meshToLevelSet measures in index space and scales by the x voxel size: so do we.
  voxel_ = float(xform_->voxelSize()[0]);
  background_ = options.background ? float(*options.background) : halfWidth_ * voxel_;
}

BandGrid::~BandGrid() = default;

void BandGrid::add(const PolygonMesh& piece) {
  if (piece.faceCount() == 0) return;
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  indexTriangles(piece, *xform_, points, triangles);
  // The widest triangle that, centred in one 8^3 block, reaches within the
  // band only that block's neighbours (narrow_band.h): wider ones are cut.
  const float widest = std::min(6.0f, 2.0f * (8.0f - halfWidth_));
  splitWideTriangles(points, triangles, widest, kMaxPieceTriangles);
  const bool sides = signs_ == Signs::Mesh;
  std::optional<NarrowBand> band = narrowBandDistances(points, triangles, halfWidth_, widest, sides);
  if (!band) throw std::invalid_argument("the decoded surface lies beyond 2^22 voxels of the origin");
  points = {}, triangles = {};
  const std::size_t blocks = band->blockOrigins.size();
  for (std::size_t b = 0; b < blocks; ++b) {
    const float* d = &band->distance[b * NarrowBand::kBlockPoints];
    const std::uint8_t* behind = sides ? &band->behind[b * NarrowBand::kBlockPoints] : nullptr;
    bool any = false;
    for (int k = 0; k < NarrowBand::kBlockPoints && !any; ++k) any = d[k] < kInf;
    if (!any) continue;
    const std::array<std::int32_t, 3>& o = band->blockOrigins[b];
    const std::uint64_t key = leafKey(o);
    Stripe& s = stripes_[stripeOf(key)];
    std::lock_guard<std::mutex> lock(s.lock);
    std::unique_ptr<Leaf>& leaf = s.leaves[key];
    if (!leaf) leaf = std::make_unique<Leaf>(openvdb::Coord(o[0], o[1], o[2]), kInf);
    float* v = leaf->buffer().data();
    if (!sides) {
      for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
          for (int x = 0; x < 8; ++x) {
            float& dst = v[(x << 6) | (y << 3) | z];  // OpenVDB leaves: z fastest
            dst = std::min(dst, d[x + 8 * y + 64 * z]);
          }
      continue;
    }
    // Signed distances, the nearest piece's side kept. Sides are taken in
    // index space, where a decoded mesh always turns one way (the lattice's),
    // whether or not the transform mirrors it in world space.
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          float& dst = v[(x << 6) | (y << 3) | z];
          const int k = x + 8 * y + 64 * z;
          if (d[k] < std::fabs(dst)) dst = behind[k] ? -d[k] : d[k];
        }
  }
}

std::vector<std::unique_ptr<BandGrid::Leaf>> BandGrid::takeLeaves() {
  std::vector<std::unique_ptr<Leaf>> leaves;
  for (std::size_t i = 0; i < kStripes; ++i) {
    for (auto& kv : stripes_[i].leaves) leaves.push_back(std::move(kv.second));
    std::unordered_map<std::uint64_t, std::unique_ptr<Leaf>>().swap(stripes_[i].leaves);
  }
  return leaves;
}

openvdb::FloatGrid::Ptr BandGrid::gridOf(std::vector<std::unique_ptr<Leaf>>& leaves) const {
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background_);
  grid->setTransform(xform_->copy());
  for (std::unique_ptr<Leaf>& leaf : leaves) grid->tree().addLeaf(leaf.release());
  leaves = std::vector<std::unique_ptr<Leaf>>();
  // Inside regions with no leaf become inside tiles, as OpenVDB's own level sets have them.
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName(header_.gridName.empty() ? std::string("surface") : header_.gridName);
  return grid;
}

openvdb::FloatGrid::Ptr BandGrid::finish() {
  if (signs_ != Signs::Mesh) throw std::logic_error("BandGrid::finish(): the band has no sides (Signs::Octree)");
  std::vector<std::unique_ptr<Leaf>> leaves = takeLeaves();
  const float w = halfWidth_, voxel = voxel_, background = background_;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        Leaf& leaf = *leaves[i];
                        float* v = leaf.buffer().data();
                        for (openvdb::Index n = 0; n < Leaf::SIZE; ++n) {
                          if (std::fabs(v[n]) < w) {
                            v[n] *= voxel;
                            leaf.setActiveState(n, true);
                          } else {
                            v[n] = background;  // signedFloodFill signs it from the active voxels
                          }
                        }
                      }
                    });
  return gridOf(leaves);
}

openvdb::FloatGrid::Ptr BandGrid::finish(const SparseBitGrid& inside) {
  if (signs_ != Signs::Octree) throw std::logic_error("BandGrid::finish(inside): the band is signed by the mesh");
  std::vector<std::unique_ptr<Leaf>> leaves = takeLeaves();
  const std::array<std::int32_t, 3> origin = header_.domain.origin;
  const std::int64_t extent = std::int64_t(1)
                              << header_.domain.levels;  // lattice points >= this are on the boundary: outside
  auto isInside = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    x -= origin[0], y -= origin[1], z -= origin[2];
    if (x < 0 || y < 0 || z < 0 || x >= extent || y >= extent || z >= extent) return false;
    return inside.test(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
  };
  const float w = halfWidth_, voxel = voxel_, background = background_;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        Leaf& leaf = *leaves[i];
                        const openvdb::Coord o = leaf.origin();
                        float* v = leaf.buffer().data();
                        for (openvdb::Index n = 0; n < Leaf::SIZE; ++n) {
                          const openvdb::Coord p = Leaf::offsetToLocalCoord(n) + o;
                          const bool in = isInside(p[0], p[1], p[2]);
                          const float d = v[n];
                          if (d < w) {
                            v[n] = (in ? -d : d) * voxel;
                            leaf.setActiveState(n, true);
                          } else {
                            v[n] = in ? -background : background;
                          }
                        }
                      }
                    });
  return gridOf(leaves);
}

}  // namespace isoz::levelset
