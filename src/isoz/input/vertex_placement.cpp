#include "isoz/input/vertex_placement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "isoz/core/octree/cell_sheets.h"

namespace isoz {
namespace {

using Accessor = openvdb::FloatGrid::ConstAccessor;

// Solves the symmetric 3x3 system m x = b (Cramer's rule; m is positive definite here).
Vec3 solve3(const double m[3][3], const Vec3& b) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  Vec3 x{};
  for (int c = 0; c < 3; ++c) {
    double t[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = j == c ? b[i] : m[i][j];
    x[c] = (t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
            t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) /
           det;
  }
  return x;
}

// Weight of the pull toward the mass point, relative to one tangent plane:
// small enough to keep corners, large enough to fix flat and degenerate cases.
constexpr double kMassPointWeight = 0.05;

// Crossings stay this far (in cells) from the ends of their edge.
constexpr double kMinCrossing = 1e-3;

}  // namespace

Placement defaultPlacement(const InputGrid& input) {
  return input.source == SourceKind::LevelSet || input.source == SourceKind::Mesh ? Placement::Qef
                                                                                  : Placement::Barycenter;
}

Placement parsePlacement(const std::string& name) {
  if (name == "barycenter") return Placement::Barycenter;
  if (name == "qef") return Placement::Qef;
  throw InputError("unknown vertex placement '" + name + "' (use barycenter or qef)");
}

const char* placementName(Placement placement) { return placement == Placement::Qef ? "qef" : "barycenter"; }

namespace {

// The values a cell's placement reads, gathered once per cell (all its
// sheets share them): the 8 corners, and for QEF their central-difference
// neighbours, i.e. the box [base - 1, base + 2]^3. One probe per 8^3 leaf the
// box meets (at most 8, mostly 1 or 2) and then the leaf's buffer, instead of
// an accessor look-up per value: 24 look-ups a vertex were the largest part
// of a 2048^3 encode's placement. The same values, so the same positions.
class CellValues {
  using Leaf = openvdb::FloatGrid::TreeType::LeafNodeType;

 public:
  CellValues(const Accessor& acc, const openvdb::Coord& base, Placement placement)
      : n_(placement == Placement::Qef ? 4 : 2), margin_(placement == Placement::Qef ? 1 : 0) {
    gather(acc, base.offsetBy(-margin_));
  }
  // The value at base + (dx, dy, dz), each in -margin..1 + margin.
  float at(int dx, int dy, int dz) const { return v_[((dz + margin_) * n_ + dy + margin_) * n_ + dx + margin_]; }

 private:
  void gather(const Accessor& acc, const openvdb::Coord& lo) {
    const openvdb::Coord hi = lo.offsetBy(n_ - 1);
    for (int lz = lo.z() & ~7; lz <= hi.z(); lz += 8)
      for (int ly = lo.y() & ~7; ly <= hi.y(); ly += 8)
        for (int lx = lo.x() & ~7; lx <= hi.x(); lx += 8) {
          const openvdb::Coord o(lx, ly, lz);
          const int x0 = std::max(lo.x(), lx), x1 = std::min(hi.x(), lx + 7);
          const int y0 = std::max(lo.y(), ly), y1 = std::min(hi.y(), ly + 7);
          const int z0 = std::max(lo.z(), lz), z1 = std::min(hi.z(), lz + 7);
          const Leaf* leaf = acc.probeConstLeaf(o);
          // No leaf: a tile (or the background) holds the whole 8^3 region.
          const float* data = leaf ? leaf->buffer().data() : nullptr;
          const float tile = leaf ? 0.0f : acc.getValue(o);
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
              for (int x = x0; x <= x1; ++x)
                v_[((z - lo.z()) * n_ + (y - lo.y())) * n_ + (x - lo.x())] =
                    data ? data[Leaf::coordToOffset(openvdb::Coord(x, y, z))] : tile;
        }
  }
  int n_, margin_;
  float v_[64];
};

// The position (lattice coordinates of the domain) of the vertex of the sheet
// with sign-changing `edges` in the unit cell `key`, from its CellValues.
Vec3 placeVertex(const CellValues& cell, Key key, std::uint16_t edges, double iso, Placement placement) {
  float value[8];
  for (int c = 0; c < 8; ++c) value[c] = cell.at(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  Vec3 points[kCellEdgeCount], normals[kCellEdgeCount];
  int n = 0;
  Vec3 mass{0, 0, 0};
  // Central differences at the corners, each made once (edges share corners).
  // The same numbers as gradientAt's.
  Vec3 cornerGradient[8];
  unsigned haveGradient = 0;
  auto gradient = [&](int c) -> const Vec3& {
    if (!((haveGradient >> c) & 1)) {
      const int x = c & 1, y = (c >> 1) & 1, z = (c >> 2) & 1;
      const float plus[3] = {cell.at(x + 1, y, z), cell.at(x, y + 1, z), cell.at(x, y, z + 1)};
      const float minus[3] = {cell.at(x - 1, y, z), cell.at(x, y - 1, z), cell.at(x, y, z - 1)};
      for (int a = 0; a < 3; ++a) cornerGradient[c][a] = 0.5 * (plus[a] - minus[a]);
      haveGradient |= 1u << c;
    }
    return cornerGradient[c];
  };
  for (int e = 0; e < kCellEdgeCount; ++e) {
    if (!((edges >> e) & 1)) continue;
    const int c0 = edgeCorner0(e), c1 = edgeCorner1(e);
    const double d = double(value[c1]) - double(value[c0]);
    double t = d != 0 ? (iso - double(value[c0])) / d : 0.5;
    // A sample exactly at the iso value would put every vertex around it on
    // that grid point, collapsing faces to zero area: keep crossings inside their edge.
    t = t < kMinCrossing ? kMinCrossing : (t > 1 - kMinCrossing ? 1 - kMinCrossing : t);
    Vec3 p{double(c0 & 1), double((c0 >> 1) & 1), double((c0 >> 2) & 1)};
    p[edgeAxis(e)] = t;
    points[n] = p;
    for (int a = 0; a < 3; ++a) mass[a] += p[a];
    if (placement == Placement::Qef) {
      const Vec3 g0 = gradient(c0), g1 = gradient(c1);
      Vec3 g{};
      for (int a = 0; a < 3; ++a) g[a] = (1 - t) * g0[a] + t * g1[a];
      const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      normals[n] = len > 0 ? Vec3{g[0] / len, g[1] / len, g[2] / len} : Vec3{0, 0, 0};
    }
    ++n;
  }
  for (double& m : mass) m /= n;
  Vec3 p = mass;
  if (placement == Placement::Qef) {
    // Minimise sum (n_i . (x - p_i))^2 + w n |x - mass|^2, solved around the mass point.
    double m[3][3] = {};
    Vec3 b{0, 0, 0};
    for (int k = 0; k < n; ++k) {
      const Vec3& nk = normals[k];
      const double dist =
          nk[0] * (points[k][0] - mass[0]) + nk[1] * (points[k][1] - mass[1]) + nk[2] * (points[k][2] - mass[2]);
      for (int a = 0; a < 3; ++a) {
        for (int c = 0; c < 3; ++c) m[a][c] += nk[a] * nk[c];
        b[a] += nk[a] * dist;
      }
    }
    for (int a = 0; a < 3; ++a) m[a][a] += kMassPointWeight * n;
    const Vec3 dx = solve3(m, b);
    for (int a = 0; a < 3; ++a) p[a] = std::min(1.0, std::max(0.0, mass[a] + dx[a]));
  }
  return {double(keyX(key)) + p[0], double(keyY(key)) + p[1], double(keyZ(key)) + p[2]};
}

// The grid coordinate of unit cell `key`'s first corner.
openvdb::Coord cellBase(const std::array<std::int32_t, 3>& origin, Key key) {
  return openvdb::Coord(origin[0] + int(keyX(key)), origin[1] + int(keyY(key)), origin[2] + int(keyZ(key)));
}

}  // namespace

std::vector<Vec3> placeVertices(const InputGrid& input, const SignOctree& octree,
                                const std::vector<SurfaceVertex>& vertices, Placement placement) {
  std::vector<Vec3> out(vertices.size());
  const OctreeLevel& finest = octree.level(octree.depth());
  const auto& origin = octree.domain().origin;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 1024),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      Accessor acc = input.grid->getConstAccessor();
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Key key = finest[vertices[i].cell].key;
                        out[i] = placeVertex(CellValues(acc, cellBase(origin, key), placement), key, vertices[i].edges,
                                             input.iso, placement);
                      }
                    });
  return out;
}

std::vector<Vec3> placeCellVertices(const InputGrid& input, const Domain& domain, const std::vector<Key>& cells,
                                    const std::vector<std::uint8_t>& corners, Placement placement) {
  // Cells in chunks: a chunk's first vertex is the sum of the sheets before
  // it (no per-cell offsets: this runs beside the grid, at the encoder's peak).
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (cells.size() + kChunk - 1) / kChunk;
  std::vector<std::size_t> first(chunks + 1, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::size_t n = 0;
      for (std::size_t i = c * kChunk; i < std::min(cells.size(), (c + 1) * kChunk); ++i)
        n += cellSheets(corners[i]).count;
      first[c + 1] = n;
    }
  });
  for (std::size_t c = 0; c < chunks; ++c) first[c + 1] += first[c];
  std::vector<Vec3> out(first[chunks]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    Accessor acc = input.grid->getConstAccessor();
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::size_t v = first[c];
      for (std::size_t i = c * kChunk; i < std::min(cells.size(), (c + 1) * kChunk); ++i) {
        const CellSheets& sheets = cellSheets(corners[i]);
        const CellValues values(acc, cellBase(domain.origin, cells[i]), placement);
        for (int s = 0; s < sheets.count; ++s)
          out[v++] = placeVertex(values, cells[i], sheets.edges[s], input.iso, placement);
      }
    }
  });
  return out;
}

}  // namespace isoz
