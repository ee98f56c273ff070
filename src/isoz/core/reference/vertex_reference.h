// The previous frame's decoded vertices, as an inter frame's geometry sees them.
//
// An inter frame whose stream says so (docs/FORMAT.md, "Sequences") codes
// each vertex's residual bins in contexts that also hold the bins the
// previous frame's vertex in the same index-space unit cell would have in
// this vertex's local frame: where the surface moved little, they are the
// same bins. Geometry is lossy, so the reference is what the decoder has:
// the previous frame's *decoded* positions (the encoder takes them from
// encodeStream's decodedPositions).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/octree/surface_vertex.h"
#include "isoz/core/util/lattice_bits.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

class VertexReference {
 public:
  VertexReference() = default;
  // `vertices`: surfaceVertices(frame); `positions`: their decoded positions
  // (lattice coordinates of the frame's domain), as many.
  // `layout`: LatticeBits' (Auto: dense bits up to 512^3 where the frame has cells enough).
  VertexReference(const SignOctree& frame, const std::vector<SurfaceVertex>& vertices,
                  const std::vector<Vec3>& positions, LatticeBits::Layout layout = LatticeBits::Layout::Auto);

  // The frame's vertices in the unit cell whose minimum corner is index-space
  // point (x, y, z): how many (0 when none), and in *first the index of the
  // first of them (the others follow it) for position().
  int cellVertices(std::int64_t x, std::int64_t y, std::int64_t z, std::size_t* first) const {
    x -= origin_[0], y -= origin_[1], z -= origin_[2];
    if (x < 0 || y < 0 || z < 0 || x >= size_ || y >= size_ || z >= size_) return 0;
    const std::int64_t r = occupied_.rank(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
    if (r < 0) return 0;
    const std::uint32_t c = cells_[std::size_t(r)];
    *first = c & kIndexMask;
    return int(c >> kCountShift);
  }
  // Vertex i's decoded position, in index space.
  const Vec3& position(std::size_t i) const { return positions_[i]; }

  // Which of the 27 unit cells (x + dx, y + dy, z + dz), d in -1..1, hold
  // vertices: bit (dx + 1) + 3 (dy + 1) + 9 (dz + 1).
  std::uint32_t neighbourhood(std::int64_t x, std::int64_t y, std::int64_t z) const {
    x -= origin_[0], y -= origin_[1], z -= origin_[2];
    if (x >= 1 && y >= 1 && z >= 1 && x + 1 < size_ && y + 1 < size_ && z + 1 < size_) {
      const std::uint32_t p[3] = {std::uint32_t(x - 1), std::uint32_t(y - 1), std::uint32_t(z - 1)};
      return occupied_.grid27(p, 1);
    }
    std::uint32_t out = 0;  // at the domain's edge: cells outside it hold nothing
    for (int i = 0; i < 27; ++i) {
      const std::int64_t cx = x + i % 3 - 1, cy = y + i / 3 % 3 - 1, cz = z + i / 9 - 1;
      if (cx < 0 || cy < 0 || cz < 0 || cx >= size_ || cy >= size_ || cz >= size_) continue;
      if (occupied_.test(std::uint32_t(cx), std::uint32_t(cy), std::uint32_t(cz))) out |= 1u << i;
    }
    return out;
  }
  std::size_t size() const { return positions_.size(); }

 private:
  static constexpr int kCountShift = 29;  // a cell holds at most kMaxSheetsPerCell (4) vertices
  static constexpr std::uint32_t kIndexMask = (1u << kCountShift) - 1;
  std::array<std::int64_t, 3> origin_{};
  std::int64_t size_ = 0;
  LatticeBits occupied_;              // cells holding vertices
  std::vector<std::uint32_t> cells_;  // by occupied_.rank: count << 29 | first vertex
  std::vector<Vec3> positions_;       // index space
};

}  // namespace isoz
