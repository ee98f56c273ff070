#include "isoz/core/mesh/sign_topology.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>

namespace isoz {
namespace {

// Written without cell_sheets.h on purpose: corners and faces by their
// coordinates.
bool inside(std::uint8_t m, int c) { return (m >> c) & 1; }

struct Groups {
  std::array<int, 8> id{};  // group representative per corner
  int find(int c) {
    while (id[c] != c) c = id[c] = id[id[c]];
    return c;
  }
  void join(int a, int b) { id[find(a)] = find(b); }
  Groups() { std::iota(id.begin(), id.end(), 0); }
};

// Unit cell corners c, d joined by an edge differ in exactly one bit.
bool edgeAdjacent(int c, int d) {
  const int x = c ^ d;
  return x == 1 || x == 2 || x == 4;
}

Groups insideGroups(std::uint8_t m) {
  Groups g;
  for (int c = 0; c < 8; ++c)
    for (int d = c + 1; d < 8; ++d)
      if (edgeAdjacent(c, d) && inside(m, c) && inside(m, d)) g.join(c, d);
  return g;
}

Groups outsideGroups(std::uint8_t m) {
  Groups g;
  for (int c = 0; c < 8; ++c)
    for (int d = c + 1; d < 8; ++d) {
      if (inside(m, c) || inside(m, d)) continue;
      const int x = c ^ d;
      // Edge neighbours, or face diagonals (two bits differ): on that face
      // the other two corners are c ^ b1 and c ^ b2; if both are inside the
      // face is ambiguous and the outside corners are joined across it, and
      // otherwise they are joined through an outside corner anyway.
      const bool faceDiagonal = x == 3 || x == 5 || x == 6;
      if (edgeAdjacent(c, d) || faceDiagonal) g.join(c, d);
    }
  return g;
}

int countGroups(std::uint8_t m, bool in, Groups g) {
  int n = 0;
  for (int c = 0; c < 8; ++c)
    if (inside(m, c) == in && g.find(c) == c) ++n;
  return n;
}

struct CellTerms {
  std::array<std::int32_t, 256> eighths{};  // 8 * (chi share + loops - groups)
  CellTerms() {
    for (int m = 0; m < 256; ++m) {
      const std::uint8_t s = std::uint8_t(m);
      int n0 = 0, n1 = 0, n2 = 0, n3 = s == 0xFF;
      for (int c = 0; c < 8; ++c) n0 += inside(s, c);
      for (int c = 0; c < 8; ++c)
        for (int d = c + 1; d < 8; ++d)
          if (edgeAdjacent(c, d) && inside(s, c) && inside(s, d)) ++n1;
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          bool all = true;
          for (int c = 0; c < 8; ++c)
            if (((c >> axis) & 1) == side) all = all && inside(s, c);
          n2 += all;
        }
      // Homogeneous cells hold no surface: no correction (a full cell's
      // single corner group is its cube, already in the complex).
      const int correction = (s == 0 || s == 0xFF) ? 0 : cellLoopCount(s) - cellInsideGroups(s);
      eighths[m] = n0 - 2 * n1 + 4 * n2 - 8 * n3 + 8 * correction;
    }
  }
};

const CellTerms& cellTerms() {
  static const CellTerms t;
  return t;
}

}  // namespace

int cellInsideGroups(std::uint8_t corners) { return countGroups(corners, true, insideGroups(corners)); }
int cellOutsideGroups(std::uint8_t corners) { return countGroups(corners, false, outsideGroups(corners)); }

int cellLoopCount(std::uint8_t corners) {
  Groups in = insideGroups(corners), out = outsideGroups(corners);
  // Adjacent pairs: an edge with an inside and an outside end.
  bool pair[8][8] = {};
  int n = 0;
  for (int c = 0; c < 8; ++c)
    for (int d = 0; d < 8; ++d)
      if (edgeAdjacent(c, d) && inside(corners, c) && !inside(corners, d)) {
        const int a = in.find(c), b = out.find(d);
        if (!pair[a][b]) pair[a][b] = true, ++n;
      }
  return n;
}

std::int64_t insideEulerCharacteristic(const SignOctree& octree) {
  if (octree.depth() < 1) return 0;
  const CellTerms& t = cellTerms();
  std::int64_t eighths = 0;
  for (const OctreeCell& c : octree.level(octree.depth()).cells()) eighths += t.eighths[c.corners];
  if (eighths % 8) throw std::logic_error("Euler characteristic is not an integer: the domain boundary is not outside");
  return eighths / 8;
}

SignGrid denseSigns(const SignOctree& octree) {
  SignGrid g;
  if (octree.depth() < 1) return g;
  const int L = octree.depth();
  g.n = octree.domain().pointsPerAxis();
  g.sign.assign(std::size_t(g.n) * g.n * g.n, 0);
  for (int l = 0; l <= L; ++l) {
    const int shift = L - l;
    const std::uint32_t size = std::uint32_t(1) << shift;
    for (const OctreeCell& c : octree.level(l).cells()) {
      const std::uint32_t x0 = keyX(c.key) << shift, y0 = keyY(c.key) << shift, z0 = keyZ(c.key) << shift;
      if (c.state == CellState::Leaf && c.corners == 0xFF) {
        for (std::uint32_t z = z0; z <= z0 + size; ++z)
          for (std::uint32_t y = y0; y <= y0 + size; ++y)
            std::fill_n(g.sign.begin() + std::ptrdiff_t((std::size_t(z) * g.n + y) * g.n + x0), size + 1, 1);
      } else if (c.corners) {
        for (int k = 0; k < 8; ++k)
          if ((c.corners >> k) & 1)
            g.sign[(std::size_t(z0 + (k >> 2) * size) * g.n + y0 + ((k >> 1) & 1) * size) * g.n + x0 + (k & 1) * size] =
                1;
      }
    }
  }
  return g;
}

std::int64_t insideEulerCharacteristicBruteForce(const SignGrid& g) {
  const std::int64_t n = g.n;
  std::int64_t lo[3] = {n, n, n}, hi[3] = {-1, -1, -1};
  for (std::int64_t z = 0; z < n; ++z)
    for (std::int64_t y = 0; y < n; ++y)
      for (std::int64_t x = 0; x < n; ++x)
        if (g.at(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z))) {
          const std::int64_t p[3] = {x, y, z};
          for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
        }
  if (hi[0] < 0) return 0;
  auto s = [&](std::int64_t x, std::int64_t y, std::int64_t z) -> int {
    if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) return 0;
    return g.at(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
  };
  std::int64_t chi = 0;
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        if (!s(x, y, z)) continue;
        chi += 1;  // the point
        const bool ex = s(x + 1, y, z), ey = s(x, y + 1, z), ez = s(x, y, z + 1);
        chi -= ex + ey + ez;  // edges starting here
        const bool fxy = ex && ey && s(x + 1, y + 1, z);
        const bool fxz = ex && ez && s(x + 1, y, z + 1);
        const bool fyz = ey && ez && s(x, y + 1, z + 1);
        chi += fxy + fxz + fyz;                              // squares with this lowest corner
        chi -= fxy && fxz && fyz && s(x + 1, y + 1, z + 1);  // the cube
      }
  // Surface cells: loops - inside corner groups.
  for (std::int64_t z = lo[2] - 1; z <= hi[2]; ++z)
    for (std::int64_t y = lo[1] - 1; y <= hi[1]; ++y)
      for (std::int64_t x = lo[0] - 1; x <= hi[0]; ++x) {
        std::uint8_t m = 0;
        for (int c = 0; c < 8; ++c) m |= std::uint8_t(s(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)) << c);
        if (m != 0 && m != 0xFF) chi += cellLoopCount(m) - cellInsideGroups(m);
      }
  return chi;
}

SignComponents signComponents(const SignGrid& g) {
  const std::size_t n = g.n, total = n * n * n;
  std::vector<std::uint32_t> parent(total);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  // Offsets with a positive first nonzero coordinate: 3 face neighbours (6-
  // adjacency) and 6 edge (face-diagonal) neighbours (the rest of 18).
  struct Off {
    int dx, dy, dz;
  };
  std::vector<Off> face, diag;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nz = (dx != 0) + (dy != 0) + (dz != 0);
        const bool positive = dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0)));
        if (!positive) continue;
        if (nz == 1) face.push_back({dx, dy, dz});
        if (nz == 2) diag.push_back({dx, dy, dz});
      }
  const std::int64_t N = std::int64_t(n);
  for (std::int64_t z = 0; z < N; ++z)
    for (std::int64_t y = 0; y < N; ++y)
      for (std::int64_t x = 0; x < N; ++x) {
        const std::uint32_t i = std::uint32_t((z * N + y) * N + x);
        const std::uint8_t s = g.sign[i];
        auto visit = [&](const Off& o) {
          const std::int64_t a = x + o.dx, b = y + o.dy, c = z + o.dz;
          if (a < 0 || b < 0 || c < 0 || a >= N || b >= N || c >= N) return;
          const std::uint32_t j = std::uint32_t((c * N + b) * N + a);
          if (g.sign[j] == s) join(i, j);
        };
        for (const Off& o : face) visit(o);
        if (!s)
          for (const Off& o : diag) visit(o);
      }
  SignComponents out;
  for (std::size_t i = 0; i < total; ++i)
    if (find(std::uint32_t(i)) == i) ++(g.sign[i] ? out.inside : out.outside);
  out.surfaces = out.outside ? out.inside + out.outside - 1 : out.inside;
  return out;
}

}  // namespace isoz
