#include "supersampled_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <openvdb/tools/SignedFloodFill.h>

namespace isoz::bench {

Supersampled supersampledNearIso(const openvdb::FloatGrid& grid, double iso, int k) {
  if (k < 2) throw std::runtime_error("supersample: K must be at least 2");
  if (grid.tree().activeTileCount() > 0) throw std::runtime_error("supersample: the grid has active tiles");
  // Far from the surface the fill's values only need the right sign; the
  // band's own half width keeps them of a level set's magnitude.
  const float outside = std::max(std::abs(float(grid.background() - iso)), float(grid.voxelSize()[0]));
  Supersampled out;
  out.grid = openvdb::FloatGrid::create(outside);
  openvdb::math::Transform::Ptr xform = grid.transform().copy();
  xform->preScale(1.0 / k);
  out.grid->setTransform(xform);
  out.grid->setGridClass(grid.getGridClass());
  out.grid->setName(grid.getName());

  auto in = grid.getConstAccessor();
  auto fine = out.grid->getAccessor();
  const double step = 1.0 / k;
  const auto resampleCell = [&](const openvdb::Coord& c) {
    double f[2][2][2];
    bool below = false, above = false;
    for (int dx = 0; dx < 2; ++dx)
      for (int dy = 0; dy < 2; ++dy)
        for (int dz = 0; dz < 2; ++dz) {
          f[dx][dy][dz] = double(in.getValue(c.offsetBy(dx, dy, dz))) - iso;
          (f[dx][dy][dz] < 0 ? below : above) = true;
        }
    if (!(below && above)) return;
    ++out.crossingCells;
    const auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    const openvdb::Coord base(c.x() * k, c.y() * k, c.z() * k);
    for (int i = 0; i <= k; ++i) {
      const double x = i * step;
      for (int j = 0; j <= k; ++j) {
        const double y = j * step;
        for (int l = 0; l <= k; ++l) {
          const double z = l * step;
          const double value = lerp(lerp(lerp(f[0][0][0], f[1][0][0], x), lerp(f[0][1][0], f[1][1][0], x), y),
                                    lerp(lerp(f[0][0][1], f[1][0][1], x), lerp(f[0][1][1], f[1][1][1], x), y), z);
          fine.setValue(base.offsetBy(i, j, l), float(value));
        }
      }
    }
  };
  // Every cell with an active corner, once: from the first of its corners
  // (in the order of `corner`) that is active. A band's crossing cells have
  // all eight active; this also takes a crossing at the band's edge.
  const auto corner = [](int n) { return openvdb::Coord(n >> 2, (n >> 1) & 1, n & 1); };
  for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) {
    for (auto v = leaf->cbeginValueOn(); v; ++v) {
      for (int own = 0; own < 8; ++own) {
        const openvdb::Coord c = v.getCoord() - corner(own);
        bool first = true;
        for (int n = 0; n < own && first; ++n) first = !in.isValueOn(c + corner(n));
        if (first) resampleCell(c);
      }
    }
  }
  openvdb::tools::signedFloodFillWithValues(out.grid->tree(), outside, -outside);
  return out;
}

}  // namespace isoz::bench
