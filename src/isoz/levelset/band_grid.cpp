#include "isoz/levelset/band_grid.h"

#include <cmath>
#include <limits>
#include <map>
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

// The origin of the 2^log2^3 block holding o (|coordinate| < 2^23) as one
// key: 21 bits a block coordinate.
std::uint64_t blockKey(const std::array<std::int32_t, 3>& o, int log2) {
  constexpr std::int64_t kBias = std::int64_t(1) << 20;
  return std::uint64_t((o[0] >> log2) + kBias) | (std::uint64_t((o[1] >> log2) + kBias) << 21) |
         (std::uint64_t((o[2] >> log2) + kBias) << 42);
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
    // A quad's fans from vertices 2 and 3 take the diagonals of those from 0
    // and 1 (the same length, and only a shorter one replaces the best).
    const std::size_t fans = n == 4 ? 2 : n;
    for (std::size_t s = 0; s < fans && n > 3; ++s) {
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
    const openvdb::Coord origin(o[0], o[1], o[2]);
    const std::uint64_t key = blockKey(o, int(Lower::TOTAL));
    Stripe& s = stripes_[stripeOf(key)];
    std::lock_guard<std::mutex> lock(s.lock);
    std::unique_ptr<Lower>& node = s.nodes[key];
    // Tiles of the background, as Tree::addLeaf makes its nodes (signedFloodFill signs them).
    if (!node) node = std::make_unique<Lower>(origin, background_, false);
    Leaf* leaf = node->probeLeaf(origin);
    if (!leaf) {
      auto made = std::make_unique<Leaf>(origin, kInf);
      leaf = made.get();
      node->addLeaf(made.release());
    }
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

std::vector<std::unique_ptr<BandGrid::Lower>> BandGrid::takeNodes() {
  std::vector<std::unique_ptr<Lower>> nodes;
  for (std::size_t i = 0; i < kStripes; ++i) {
    for (auto& kv : stripes_[i].nodes) nodes.push_back(std::move(kv.second));
    std::unordered_map<std::uint64_t, std::unique_ptr<Lower>>().swap(stripes_[i].nodes);
  }
  return nodes;
}

template <class SignLeaf>
void BandGrid::forEachLeaf(const std::vector<std::unique_ptr<Lower>>& nodes, const SignLeaf& sign) {
  // A lower node holds up to 4,096 leaves (335 on average on the 2048^3 sphere): one task a node.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      for (auto it = nodes[i]->beginChildOn(); it; ++it) sign(*it);
  });
}

openvdb::FloatGrid::Ptr BandGrid::gridOf(std::vector<std::unique_ptr<Lower>>& nodes) const {
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background_);
  grid->setTransform(xform_->copy());
  // The lower nodes hung into upper ones (a few), and those into the root:
  // the tree Tree::addLeaf of every leaf makes, without a descent a leaf.
  std::map<openvdb::Coord, std::unique_ptr<Upper>> uppers;
  for (std::unique_ptr<Lower>& node : nodes) {
    std::unique_ptr<Upper>& upper = uppers[node->origin() & ~openvdb::Int32(Upper::DIM - 1)];
    if (!upper) upper = std::make_unique<Upper>(node->origin(), background_, false);
    upper->addChild(node.release());
  }
  nodes = std::vector<std::unique_ptr<Lower>>();
  for (auto& kv : uppers) grid->tree().root().addChild(kv.second.release());
  // Inside regions with no leaf become inside tiles, as OpenVDB's own level sets have them.
  openvdb::tools::signedFloodFill(grid->tree());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName(header_.gridName.empty() ? std::string("surface") : header_.gridName);
  return grid;
}

openvdb::FloatGrid::Ptr BandGrid::finish() {
  if (signs_ != Signs::Mesh) throw std::logic_error("BandGrid::finish(): the band has no sides (Signs::Octree)");
  std::vector<std::unique_ptr<Lower>> nodes = takeNodes();
  const float w = halfWidth_, voxel = voxel_, background = background_;
  forEachLeaf(nodes, [&](Leaf& leaf) {
    float* v = leaf.buffer().data();
    for (openvdb::Index n = 0; n < Leaf::SIZE; ++n) {
      if (std::fabs(v[n]) < w) {
        v[n] *= voxel;
        leaf.setActiveState(n, true);
      } else {
        v[n] = background;  // signedFloodFill signs it from the active voxels
      }
    }
  });
  return gridOf(nodes);
}

openvdb::FloatGrid::Ptr BandGrid::finish(const SparseBitGrid& inside) {
  if (signs_ != Signs::Octree) throw std::logic_error("BandGrid::finish(inside): the band is signed by the mesh");
  std::vector<std::unique_ptr<Lower>> nodes = takeNodes();
  // Lattice points outside [0, 2^levels) of the domain (its boundary and
  // beyond) are outside: testBlock8 reads them as not in the set.
  const std::array<std::int32_t, 3> origin = header_.domain.origin;
  const float w = halfWidth_, voxel = voxel_, background = background_;
  forEachLeaf(nodes, [&](Leaf& leaf) {
    const openvdb::Coord o = leaf.origin();
    // The leaf's inside bits at once: bits[z] bit 8 y + x.
    std::uint64_t bits[8];
    inside.testBlock8(std::int64_t(o[0]) - origin[0], std::int64_t(o[1]) - origin[1], std::int64_t(o[2]) - origin[2],
                      bits);
    float* v = leaf.buffer().data();
    Leaf::NodeMaskType active;
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y)
        for (int z = 0; z < 8; ++z) {
          const openvdb::Index n = openvdb::Index((x << 6) | (y << 3) | z);  // OpenVDB leaves: z fastest
          const bool in = (bits[z] >> (8 * y + x)) & 1;
          const float d = v[n];
          if (d < w) {
            v[n] = (in ? -d : d) * voxel;
            active.setOn(n);
          } else {
            v[n] = in ? -background : background;
          }
        }
    leaf.setValueMask(active);
  });
  return gridOf(nodes);
}

}  // namespace isoz::levelset
