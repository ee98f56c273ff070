// Everything that needs tools/MeshToVolume.h, kept in this one translation unit.
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/input/grid_transform.h"
#include "isoz/input/level_set_output.h"
#include "isoz/input/mesh_input.h"
#include "isoz/input/narrow_band.h"

namespace isoz {
namespace input {

openvdb::math::Transform::Ptr meshTransform(const TriangleSoup& soup, int resolution) {
  openvdb::initialize();
  // Bounding box of the vertices the triangles use (files may carry unreferenced ones).
  openvdb::Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const openvdb::Vec3I& t : soup.triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= soup.points.size()) throw InputError("a mesh face refers to a vertex that does not exist");
      const openvdb::Vec3s& p = soup.points[t[k]];
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(p[a])) throw InputError("the mesh has a vertex with a non-finite coordinate");
        lo[a] = std::min(lo[a], double(p[a]));
        hi[a] = std::max(hi[a], double(p[a]));
      }
    }
  const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(longest > 0)) throw InputError("the mesh is degenerate: its bounding box has no extent");
  const double voxel = longest / (resolution - 2);
  // Index = (world - lo) / voxel + 0.5: the box's corner falls between
  // lattice points, so no vertex sits exactly on one.
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  xform->postTranslate(lo - openvdb::Vec3d(0.5 * voxel));
  return xform;
}

openvdb::FloatGrid::Ptr soupToLevelSet(const TriangleSoup& soup, int resolution) {
  const openvdb::math::Transform::Ptr xform = meshTransform(soup, resolution);
  auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, soup.points, soup.triangles, 3.0f);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return grid;
}

openvdb::FloatGrid::Ptr soupToUnsignedBand(const TriangleSoup& soup, const openvdb::math::Transform& xform,
                                           float halfWidth) {
  // Index-space points, as meshToVolume takes them.
  std::vector<openvdb::Vec3s> points(soup.points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 65536), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) points[i] = openvdb::Vec3s(xform.worldToIndex(soup.points[i]));
  });
  openvdb::util::NullInterrupter interrupter;
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> mesh(points, soup.triangles);
  return openvdb::tools::meshToVolume<openvdb::FloatGrid>(interrupter, mesh, xform, halfWidth, halfWidth,
                                                          openvdb::tools::UNSIGNED_DISTANCE_FIELD);
}

}  // namespace input

namespace {

constexpr float kHalfWidth = 3.0f;

// The level set from narrow_band.h's distances, signed by the stream's own
// lattice signs; null when the triangles are too coarse for it.
openvdb::FloatGrid::Ptr bandLevelSet(const PolygonMesh& mesh, const StreamHeader& header,
                                     const openvdb::math::Transform& xform, const SparseBitGrid& inside) {
  if (!xform.hasUniformScale()) return nullptr;
  std::vector<std::array<float, 3>> points(mesh.positions.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 65536), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3& p = mesh.positions[i];
      const openvdb::Vec3d q = xform.worldToIndex(openvdb::Vec3d(p[0], p[1], p[2]));
      points[i] = {float(q[0]), float(q[1]), float(q[2])};
    }
  });
  // Each polygon fanned from the vertex whose diagonals are shortest (a
  // quad: along its shorter diagonal), as triangulated() does; distances
  // need no check that a diagonal is not already an edge.
  std::vector<std::array<std::uint32_t, 3>> triangles;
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
  std::optional<input::NarrowBand> band = input::narrowBandDistances(points, triangles, kHalfWidth);
  if (!band) return nullptr;
  const float voxel = float(xform.voxelSize()[0]);
  const float background = kHalfWidth * voxel;
  const std::array<std::int32_t, 3> origin = header.domain.origin;
  const std::int64_t extent = std::int64_t(1) << header.domain.levels;  // lattice points >= this are on the boundary: outside
  auto isInside = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    x -= origin[0], y -= origin[1], z -= origin[2];
    if (x < 0 || y < 0 || z < 0 || x >= extent || y >= extent || z >= extent) return false;
    return inside.test(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
  };
  using Leaf = openvdb::FloatTree::LeafNodeType;
  const std::size_t blocks = band->blockOrigins.size();
  std::vector<std::unique_ptr<Leaf>> leaves(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      const std::array<std::int32_t, 3>& o = band->blockOrigins[b];
      const float* d = &band->distance[b * input::NarrowBand::kBlockPoints];
      bool active = false;
      for (int k = 0; k < input::NarrowBand::kBlockPoints && !active; ++k) active = std::isfinite(d[k]);
      if (!active) continue;
      auto leaf = std::make_unique<Leaf>(openvdb::Coord(o[0], o[1], o[2]), background);
      for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
          for (int x = 0; x < 8; ++x) {
            const float dist = d[x + 8 * y + 64 * z];
            const bool in = isInside(o[0] + x, o[1] + y, o[2] + z);
            const openvdb::Index n = openvdb::Index((x << 6) | (y << 3) | z);  // OpenVDB leaves: z fastest
            if (std::isfinite(dist)) leaf->setValueOn(n, (in ? -dist : dist) * voxel);
            else leaf->setValueOff(n, in ? -background : background);
          }
      leaves[b] = std::move(leaf);
    }
  });
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  grid->setTransform(xform.copy());
  for (std::unique_ptr<Leaf>& leaf : leaves)
    if (leaf) grid->tree().addLeaf(leaf.release());
  // Inside regions with no leaf become inside tiles, as OpenVDB's own level sets have them.
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

}  // namespace

openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header,
                                     const SparseBitGrid* insidePoints) {
  openvdb::initialize();
  openvdb::math::Transform::Ptr xform = input::vdbTransform(header.transform);
  // Scan-converting under the stream's own index-to-world map puts the output
  // on the input's voxels: same voxel size, origin and orientation.
  if (worldMesh.faceCount() == 0) throw std::invalid_argument("cannot write a level set of a mesh without faces");
  openvdb::FloatGrid::Ptr grid = insidePoints ? bandLevelSet(worldMesh, header, *xform, *insidePoints) : nullptr;
  if (!grid) {
    const PolygonMesh tri = triangulated(worldMesh);
    if (tri.faceCount() == 0) throw std::invalid_argument("cannot write a level set of a mesh without faces");
    std::vector<openvdb::Vec3s> points;
    points.reserve(tri.positions.size());
    for (const Vec3& p : tri.positions) points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(tri.faceCount());
    for (std::size_t f = 0; f < tri.faceCount(); ++f) {
      const std::uint32_t* v = tri.face(f);
      triangles.emplace_back(v[0], v[1], v[2]);
    }
    grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, triangles, kHalfWidth);
  }
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName(header.gridName.empty() ? std::string("surface") : header.gridName);
  return grid;
}

void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                      const SparseBitGrid* insidePoints) {
  const openvdb::FloatGrid::Ptr grid = levelSetGrid(worldMesh, header, insidePoints);
  try {
    openvdb::io::File file(path);
    file.write(openvdb::GridCPtrVec{grid});
    file.close();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
}

}  // namespace isoz
