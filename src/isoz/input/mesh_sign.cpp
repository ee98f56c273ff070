#include "isoz/input/mesh_sign.h"

#include "isoz/input/mesh_coverage.h"

#include <algorithm>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isoz::input {
namespace {

constexpr float kBandHalfWidth = 3.0f;  // voxels, as soupToLevelSet's

std::string shellText(double w) {
  std::ostringstream s;
  s << "a thin shell |distance| <= " << w << " voxel" << (w == 1 ? "" : "s") << " (--shell W sets the half-width)";
  return s.str();
}

// Whether the winding number's inside keeps at least half of the mesh's area
// (a scan with holes keeps all of it, a union all but its inner walls; a soup
// of small sheets next to nothing).
bool keepsEnough(const TriangleSoup& soup, const openvdb::FloatGrid& grid, const InputOptions& options) {
  const InsideTest inside(options.iso.value_or(0.0), options.inside.value_or(Inside::Below));
  return meshCoverage(soup, grid, inside, 2.0, 20000).fraction >= 0.5;
}

// Whether any value of the level set, voxel or tile, active or not, is
// inside (negative); stops at the first.
bool hasInside(const openvdb::FloatGrid& grid) {
  for (auto v = grid.tree().cbeginValueAll(); v; ++v)
    if (*v < 0.0f) return true;
  return false;
}

}  // namespace

SignedMesh signMesh(const TriangleSoup& soup, const InputOptions& options) {
  std::vector<std::array<float, 3>> points(soup.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {soup.points[i][0], soup.points[i][1], soup.points[i][2]};
  std::vector<std::array<std::uint32_t, 3>> triangles(soup.triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (soup.triangles[t][k] >= points.size()) throw InputError("a mesh face refers to a vertex that does not exist");
      triangles[t][k] = soup.triangles[t][k];
    }
  SignedMesh out;
  std::vector<std::array<std::uint32_t, 2>> boundary;
  out.meshClass = classifyMesh(points, triangles, &boundary);
  const std::string cls = "mesh: " + out.meshClass.describe() + ": ";
  MeshSign mode = options.sign;
  if (mode == MeshSign::Auto) mode = out.meshClass.closed() ? MeshSign::Closed : MeshSign::Winding;

  if (mode == MeshSign::Closed) {
    out.grid = soupToLevelSet(soup, options.resolution);
    // An open mesh forced through the flood fill may enclose nothing. An
    // empty surface is data for a grid (a simulation's empty frame), but here
    // it is the wrong sign mode for this mesh: say so, rather than write an
    // empty stream.
    if (!out.meshClass.closed() && !hasInside(*out.grid))
      throw InputError(cls +
                       "OpenVDB's flood fill finds no inside (--sign closed: right only for closed meshes); "
                       "--sign winding or --sign shell encodes an open mesh");
    out.used = MeshSign::Closed;
    out.note = cls + "signed by OpenVDB's flood fill" +
               (out.meshClass.closed() ? "" : " (--sign closed: right only for closed meshes)");
    return out;
  }
  const openvdb::math::Transform::Ptr xform = meshTransform(soup, options.resolution);
  if (mode == MeshSign::Winding) {
    const openvdb::FloatGrid::Ptr band = soupToUnsignedBand(soup, *xform, kBandHalfWidth);
    // The winding number in the band's index space: queries are lattice points.
    std::vector<std::array<float, 3>> indexPoints(points.size());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, points.size(), 65536), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(points[i][0], points[i][1], points[i][2]));
            indexPoints[i] = {float(q[0]), float(q[1]), float(q[2])};
          }
        });
    const WindingNumber winding(indexPoints, triangles);
    std::vector<std::array<WindingNumber::Vec3, 2>> rims(boundary.size());
    for (std::size_t e = 0; e < boundary.size(); ++e)
      for (int k = 0; k < 2; ++k) {
        const std::array<float, 3>& p = indexPoints[boundary[e][k]];
        rims[e][k] = {p[0], p[1], p[2]};
      }
    out.grid = signByWindingNumber(*band, winding, rims, &out.winding);
    if (!out.grid) {
      out.note = cls + "too costly to sign by winding number (large faces overlapping everywhere: more than " +
                 withThousands(out.winding.work) + " terms for " + withThousands(out.winding.bandVoxels) +
                 " band voxels): encoded as " + shellText(options.shellHalfWidth);
    } else if (options.sign == MeshSign::Winding ||
               (out.winding.anyInside() && keepsEnough(soup, *out.grid, options))) {
      out.used = MeshSign::Winding;
      out.note = cls + "signed by winding number";
      if (out.winding.capVoxels > 0) out.note += " (holes closed by caps)";
      if (!out.winding.anyInside()) out.note += ", but it encloses no volume: try --sign shell";
      out.grid->setGridClass(openvdb::GRID_LEVEL_SET);
      return out;
    } else if (out.winding.anyInside()) {
      out.note = cls + "signed by winding number, it keeps less than half its area (a soup of sheets): encoded as " +
                 shellText(options.shellHalfWidth);
    } else {
      out.note = cls + "no volume enclosed (no point has winding number >= 0.5): encoded as " +
                 shellText(options.shellHalfWidth);
    }
  } else {
    out.note = cls + "encoded as " + shellText(options.shellHalfWidth) + " (--sign shell)";
  }
  const float width = std::max(kBandHalfWidth, float(options.shellHalfWidth) + 2.0f);
  const openvdb::FloatGrid::Ptr band = soupToUnsignedBand(soup, *xform, width);
  out.grid = shellFromUnsigned(*band, options.shellHalfWidth);
  out.grid->setGridClass(openvdb::GRID_LEVEL_SET);
  out.used = MeshSign::Shell;
  return out;
}

}  // namespace isoz::input
