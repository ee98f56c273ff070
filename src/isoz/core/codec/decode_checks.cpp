#include "isoz/core/codec/decode_checks.h"

#include <cstdint>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/util/flat_map.h"

namespace isoz {

void checkRefinedCellsHoldSurface(const SignOctree& octree, int deepest, int firstLevel, const std::string& what) {
  // Bottom-up: a cell holds surface when its corners disagree, or (refined)
  // when one of its children does. Children of a level's refined cells are
  // the next level's cells, eight each, in the order of their parents.
  std::vector<std::uint8_t> below, above;
  for (int l = deepest; l >= 0; --l) {
    const OctreeLevel& level = octree.level(l);
    above.assign(level.size(), 0);
    std::size_t child = 0;
    for (std::size_t i = 0; i < level.size(); ++i) {
      const OctreeCell& c = level[i];
      bool surface = !c.homogeneous();
      if (c.state == CellState::Refined) {
        if (l == deepest) {
          surface = true;
        } else {
          if (child + 8 > below.size()) return;  // children not all there (cannot happen for a complete octree)
          for (int k = 0; k < 8; ++k) surface = surface || below[child + std::size_t(k)];
          child += 8;
          if (!surface)
            throw FormatError("corrupted stream: " + what + ": octree level " + std::to_string(firstLevel + l) +
                              " cell " + std::to_string(i) + " is refined but holds no surface");
        }
      }
      above[i] = surface;
    }
    below.swap(above);
  }
}

void checkBrickSeams(int brickLevel, const std::vector<Key>& keys, const std::vector<const SignOctree*>& bricks) {
  checkBrickSeams(brickLevel, keys, [&](std::size_t b, int, bool) { return bricks[b]; });
}

SignOctree brickFace(const SignOctree& brick, int axis, bool high) {
  SignOctree face(brick.domain());
  for (int l = 0; l <= brick.depth(); ++l) {
    const std::uint32_t want = high ? (std::uint32_t(1) << l) - 1 : 0;
    for (const OctreeCell& c : brick.level(l).cells())
      if (unpackKey(c.key)[std::size_t(axis)] == want) face.level(l).add(c);
  }
  return face;
}

std::array<std::array<SignOctree, 2>, 3> brickFaces(const SignOctree& brick) {
  std::array<std::array<SignOctree, 2>, 3> faces;
  for (auto& f : faces) f[0] = SignOctree(brick.domain()), f[1] = SignOctree(brick.domain());
  for (int l = 0; l <= brick.depth(); ++l) {
    const std::uint32_t last = (std::uint32_t(1) << l) - 1;
    for (const OctreeCell& c : brick.level(l).cells()) {
      const std::uint32_t k[3] = {keyX(c.key), keyY(c.key), keyZ(c.key)};
      // Most cells touch no face: one test for all six.
      if (k[0] != 0 && k[1] != 0 && k[2] != 0 && k[0] != last && k[1] != last && k[2] != last) continue;
      for (std::size_t a = 0; a < 3; ++a) {
        if (k[a] == 0) faces[a][0].level(l).add(c);
        if (k[a] == last) faces[a][1].level(l).add(c);
      }
    }
  }
  return faces;
}

std::string brickSeamFailure(int brickLevel, std::size_t lowBrick, std::size_t highBrick, int axis,
                             const SignOctree& high, const SignOctree& low) {
  // Both ways: a point may be a cell corner on one side and lie inside a
  // leaf's face on the other.
  for (int side = 0; side < 2; ++side) {
    const SignOctree& from = side == 0 ? high : low;
    const SignOctree& to = side == 0 ? low : high;
    const int L = from.depth();
    const std::uint32_t size = std::uint32_t(1) << L;
    for (int l = 0; l <= L; ++l) {
      const std::uint32_t face = side == 0 ? (std::uint32_t(1) << l) - 1 : 0;
      const int shift = L - l;
      for (const OctreeCell& c : from.level(l).cells()) {
        const std::uint32_t ck[3] = {keyX(c.key), keyY(c.key), keyZ(c.key)};
        if (ck[axis] != face) continue;
        for (int corner = 0; corner < 8; ++corner) {
          const std::uint32_t d[3] = {std::uint32_t(cornerDx(corner)), std::uint32_t(cornerDy(corner)),
                                      std::uint32_t(cornerDz(corner))};
          if (d[axis] != (side == 0 ? 1u : 0u)) continue;  // the corners on the shared face
          std::uint32_t p[3];
          for (int a = 0; a < 3; ++a) p[a] = (ck[a] + d[a]) << shift;
          p[axis] = side == 0 ? 0 : size;  // the same point in the other brick
          // -1: the other brick does not tell yet (a prefix).
          const int s = to.pointSign(p[0], p[1], p[2]);
          if (s >= 0 && s != ((c.corners >> corner) & 1))
            return "corrupted stream: bricks " + std::to_string(lowBrick) + " and " + std::to_string(highBrick) +
                   " disagree on the sign of a point on their shared face (octree level " +
                   std::to_string(brickLevel + l) + ")";
        }
      }
    }
  }
  return std::string();
}

void checkBrickSeams(int brickLevel, const std::vector<Key>& keys, const BrickFaceOf& faceOf) {
  FlatMap<std::uint32_t> index;
  index.reserve(keys.size());
  for (std::size_t b = 0; b < keys.size(); ++b) index.insert(keys[b], std::uint32_t(b));
  const std::uint32_t last = (std::uint32_t(1) << brickLevel) - 1;
  for (std::size_t b = 0; b < keys.size(); ++b) {
    for (int axis = 0; axis < 3; ++axis) {
      std::uint32_t k[3] = {keyX(keys[b]), keyY(keys[b]), keyZ(keys[b])};
      if (k[axis] == last) continue;
      ++k[axis];
      const std::uint32_t* n = index.find(packKey(k[0], k[1], k[2]));
      if (!n) continue;
      const SignOctree* high = faceOf(b, axis, true);   // b's face towards n
      const SignOctree* low = faceOf(*n, axis, false);  // n's face towards b
      if (!high || !low) continue;
      const std::string failure = brickSeamFailure(brickLevel, b, *n, axis, *high, *low);
      if (!failure.empty()) throw FormatError(failure);
    }
  }
}

}  // namespace isoz
