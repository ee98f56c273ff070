// Everything that needs tools/MeshToVolume.h, kept in this one translation unit.
#include <atomic>
#include <cmath>
#include <stdexcept>

#include <openvdb/io/File.h>
#include <openvdb/tools/MeshToVolume.h>

#include "isoz/levelset/band_grid.h"
#include "isoz/levelset/level_set_output.h"
#include "isoz/levelset/mesh_pieces.h"
#include "isoz/levelset/parallel_leaf_write.h"
#include "isoz/levelset/vdb_transform.h"

namespace isoz {
namespace {

// The level set of an empty surface (a simulation's frame before the liquid
// is emitted, or after it drained): no voxels, only the outside background,
// the one meshToLevelSet would have (half width voxels) unless one is given.
// What OpenVDB's tools and solvers make of an empty level set, and what
// isoz encodes back to an empty surface.
openvdb::FloatGrid::Ptr emptyLevelSet(const openvdb::math::Transform& xform, float halfWidth,
                                      const std::optional<double>& background) {
  const float outside = background ? float(*background) : halfWidth * float(xform.voxelSize()[0]);
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(outside);
  grid->setTransform(xform.copy());
  return grid;
}

openvdb::FloatGrid::Ptr meshToLevelSet(const PolygonMesh& worldMesh, const openvdb::math::Transform& xform,
                                       float halfWidth, const std::optional<double>& background) {
  const PolygonMesh tri = triangulated(worldMesh);
  if (tri.faceCount() == 0) return emptyLevelSet(xform, halfWidth, background);
  std::vector<openvdb::Vec3s> points;
  points.reserve(tri.positions.size());
  for (const Vec3& p : tri.positions) points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(tri.faceCount());
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* v = tri.face(f);
    triangles.emplace_back(v[0], v[1], v[2]);
  }
  openvdb::FloatGrid::Ptr grid =
      openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(xform, points, triangles, halfWidth);
  if (background) {
    // meshToLevelSet's background is the half width; a user's replaces it in inactive values.
    const float now = float(*background);
    for (auto it = grid->tree().beginValueOff(); it; ++it) it.setValue(*it < 0 ? -now : now);
    grid->tree().root().setBackground(now, false);
  }
  return grid;
}

void nameLevelSet(openvdb::FloatGrid& grid, const StreamHeader& header) {
  grid.setGridClass(openvdb::GRID_LEVEL_SET);
  grid.setName(header.gridName.empty() ? std::string("surface") : header.gridName);
}

// Every band is local up to kMaxLocalHalfWidth (band_grid.h), whatever the transform.
bool bandIsLocal(const LevelSetOptions& options) { return options.halfWidth <= kMaxLocalHalfWidth; }

void checkOptions(const LevelSetOptions& options) {
  if (!(options.halfWidth > 0) || !std::isfinite(options.halfWidth))
    throw std::invalid_argument("the level set's half width must be a positive number of voxels");
  if (options.background && !(*options.background > 0 && std::isfinite(*options.background)))
    throw std::invalid_argument("the level set's background must be a positive distance");
}

}  // namespace

openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header,
                                     const SparseBitGrid* insidePoints, const LevelSetOptions& options) {
  openvdb::initialize();
  checkOptions(options);
  // Scan-converting under the stream's own index-to-world map puts the output
  // on the input's voxels: same voxel size, origin and orientation.
  openvdb::math::Transform::Ptr xform = levelset::vdbTransform(header.transform);
  if (worldMesh.faceCount() == 0) {  // an empty frame: background only
    openvdb::FloatGrid::Ptr grid = emptyLevelSet(*xform, options.halfWidth, options.background);
    nameLevelSet(*grid, header);
    return grid;
  }
  if (bandIsLocal(options)) {
    using Signs = levelset::BandGrid::Signs;
    if (!insidePoints) {
      levelset::BandGrid band(header, options, Signs::Mesh);
      band.add(worldMesh);  // one piece: whole vertex rings, as the pseudo-normals need
      return band.finish();
    }
    levelset::BandGrid band(header, options, Signs::Octree);
    levelset::addInPieces(band, worldMesh);  // a few faces at a time: no pseudo-normals
    return band.finish(*insidePoints);
  }
  openvdb::FloatGrid::Ptr grid = meshToLevelSet(worldMesh, *xform, options.halfWidth, options.background);
  nameLevelSet(*grid, header);
  return grid;
}

DecodedLevelSet decodeLevelSet(const std::uint8_t* data, std::size_t size, const DecodeOptions& decodeOptions,
                               const LevelSetOptions& options) {
  openvdb::initialize();
  checkOptions(options);
  DecodedLevelSet out;
  const StreamHeader header = parseStreamHeader(data, size);
  const openvdb::math::Transform::Ptr xform = levelset::vdbTransform(header.transform);
  if (bandIsLocal(options)) {
    levelset::BandGrid band(header, options);
    std::atomic<std::size_t> faces{0};
    SparseBitGrid inside;
    out.surface = decodeSurfaceToSink(
        data, size,
        [&](PolygonMesh&& piece) {
          faces += piece.faceCount();
          band.add(piece);
          piece = PolygonMesh();  // dropped as soon as its band is in
        },
        decodeOptions, &inside);
    out.faces = faces;
    out.vertices = out.surface.decoded.surfaceVertices + out.surface.meshing.faceVertices;
    if (out.faces == 0) {
      out.grid = emptyLevelSet(*xform, options.halfWidth, options.background);
      nameLevelSet(*out.grid, out.surface.decoded.header);
    } else {
      out.grid = band.finish(inside);
    }
    return out;
  }
  // Wider than the local search: the whole mesh, scan-converted by OpenVDB.
  out.local = false;
  out.surface = decodeSurfaceByBricks(data, size, decodeOptions);
  out.vertices = out.surface.mesh.vertexCount();
  out.faces = out.surface.mesh.faceCount();
  out.grid = meshToLevelSet(out.surface.mesh, *xform, options.halfWidth, options.background);
  nameLevelSet(*out.grid, out.surface.decoded.header);
  out.surface.mesh = PolygonMesh();
  return out;
}

std::string levelSetCompression(const LevelSetOptions& options) {
  if (!options.compress) return "none";
  return openvdb::io::Archive::hasBloscCompression() ? "blosc" : "zip";
}

void writeLevelSetFile(const openvdb::FloatGrid::Ptr& grid, const std::string& path, const LevelSetOptions& options) {
  try {
    openvdb::io::File file(path);
    // OpenVDB's own default (io::Archive::DEFAULT_COMPRESSION_FLAGS), named so that it is what we say.
    if (!options.compress)
      file.setCompression(openvdb::io::COMPRESS_NONE);
    else if (openvdb::io::Archive::hasBloscCompression())
      file.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    else
      file.setCompression(openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK);
    // The same bytes as file.write({grid}), the leaves serialised in parallel.
    file.write(openvdb::GridCPtrVec{std::make_shared<levelset::ParallelWriteGrid>(*grid)});
    file.close();
  } catch (const std::exception& e) { throw std::runtime_error("cannot write " + path + ": " + e.what()); }
}

void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                      const SparseBitGrid* insidePoints, const LevelSetOptions& options) {
  const openvdb::FloatGrid::Ptr grid = levelSetGrid(worldMesh, header, insidePoints, options);
  writeLevelSetFile(grid, path, options);
  grid->tree().clear();  // the leaves freed in parallel (Tree::clear), not one by one by the destructor
}

}  // namespace isoz
