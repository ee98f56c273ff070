#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "isoz/codec.h"
#include "isoz/core/codec/octree_contexts.h"
#include "support/octree_prefix.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

struct Case {
  const char* name;
  int levels;
  InsideFn inside;
};

std::vector<Case> cases() {
  return {
      {"sphere", 6, sphere(31.3, 32.1, 30.7, 20.2)},
      {"torus", 6, torus(32, 32, 32, 18, 6.5)},
      {"nested shells", 6, nestedShells(32.2, 6, 14, 24)},
      {"gyroid", 6, gyroid(32, 29, 16)},
      {"box touching the domain boundary", 5, box(0, 0, 0, 20, 32, 9)},
      {"single voxel", 4, box(5, 9, 3, 5, 9, 3)},
      {"random signs", 4, randomSigns(11, 0.5, 16)},
  };
}

}  // namespace

TEST_CASE("every stream decodes to exactly the encoder's octree and signs", "[codec]") {
  for (const Case& c : cases()) {
    const SignOctree octree = implicitOctree(c.levels, c.inside);
    REQUIRE(octree.complete());
    REQUIRE(octree.surfaceCellCount() > 0);
    for (ContextScheme scheme : {ContextScheme::Paper, ContextScheme::Isoz}) {
      CAPTURE(c.name, int(scheme));
      StreamHeader meta;
      meta.iso = 0.25;
      meta.gridName = c.name;
      EncodeOptions opt;
      opt.scheme = scheme;
      StreamStats st;
      std::vector<std::uint8_t> bytes = encodeStream(octree, meta, opt, &st);
      CHECK(st.totalBytes == bytes.size());
      // Encoding with the decoder's reconstruction alongside (and its check)
      // writes the very same bytes.
      EncodeOptions verified = opt;
      verified.verify = true;
      REQUIRE(encodeStream(octree, meta, verified) == bytes);
      Decoded d = decodeStream(bytes.data(), bytes.size());
      CHECK(d.complete);
      CHECK(d.header.gridName == c.name);
      CHECK(d.header.iso == 0.25);
      REQUIRE(d.octree == octree);
      CHECK(d.stats.leafBytes() == st.leafBytes());
      CHECK(d.stats.signBytes() == st.signBytes());
      // The sign of every grid point agrees with the shape.
      ImplicitSignSource src(c.levels, c.inside);
      const int n = 1 << c.levels;
      for (int z = 0; z <= n; ++z)
        for (int y = 0; y <= n; ++y)
          for (int x = 0; x <= n; ++x)
            if (d.octree.pointSign(x, y, z) != int(src.sign(x, y, z))) {
              FAIL("sign differs at " << x << "," << y << "," << z);
            }
    }
  }
}

TEST_CASE("the isoz contexts spend fewer bytes than the paper's on smooth shapes", "[codec]") {
  const SignOctree octree = implicitOctree(7, sphere(64.3, 63.1, 62.7, 45.2));
  StreamStats paper, ours;
  encodeStream(octree, {}, {ContextScheme::Paper}, &paper);
  encodeStream(octree, {}, {ContextScheme::Isoz}, &ours);
  CHECK(ours.signBytes() + ours.leafBytes() < paper.signBytes() + paper.leafBytes());
}

TEST_CASE("a cut or corrupted stream is reported, never crashes", "[codec]") {
  const SignOctree octree = implicitOctree(5, torus(16, 16, 16, 9, 4));
  const std::vector<std::uint8_t> bytes = encodeStream(octree, {});
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    CAPTURE(cut);
    CHECK_THROWS_AS(decodeStream(bytes.data(), cut), FormatError);
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> bad = bytes;
    bad[i] ^= 0x10;
    CAPTURE(i);
    CHECK_THROWS_AS(decodeStream(bad.data(), bad.size()), FormatError);
  }
}

TEST_CASE("a prefix decodes to an octree that agrees with the full one", "[codec]") {
  const SignOctree octree = implicitOctree(6, gyroid(32, 28, 14));
  const std::vector<std::uint8_t> bytes = encodeStream(octree, {});
  const int n = 64;
  for (std::size_t cut : {std::size_t(40), bytes.size() / 5, bytes.size() / 2, bytes.size() - 3, bytes.size()}) {
    CAPTURE(cut);
    DecodeOptions opt;
    opt.maxBytes = cut;
    Decoded d = decodeStream(bytes.data(), bytes.size(), opt);
    CHECK(d.complete == (cut == bytes.size()));
    // Every cell it has is a cell of the full octree, with the same corners.
    requireCellsOfFull(d.octree, octree);
    // Every sign it claims to know is right.
    for (int z = 0; z <= n; z += 3)
      for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) {
          int s = d.octree.pointSign(x, y, z);
          if (s >= 0) REQUIRE(s == octree.pointSign(x, y, z));
        }
  }
}

TEST_CASE("the octree builder: any order of surface cells gives one octree, and bad cell lists are refused",
          "[codec]") {
  const int levels = 5;
  const ImplicitSignSource src(levels, gyroid(16, 13, 8));
  Domain d;
  d.levels = levels;
  const std::vector<Key> cells = src.surfaceCells();
  const SignOctree octree = buildSignOctree(d, cells, src);
  REQUIRE(octree.surfaceCellCount() == cells.size());
  // Shuffled, with duplicates: the same octree.
  std::vector<Key> shuffled = cells;
  shuffled.insert(shuffled.end(), cells.begin(), cells.begin() + std::ptrdiff_t(cells.size() / 3));
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(5));
  CHECK(buildSignOctree(d, shuffled, src) == octree);
  // Every level in Morton order, every refined cell followed by its 8 children.
  for (int l = 0; l < levels; ++l) {
    std::size_t child = 0;
    for (const OctreeCell& c : octree.level(l).cells()) {
      if (c.state != CellState::Refined) continue;
      for (int k = 0; k < 8; ++k) REQUIRE(octree.level(l + 1)[child++].key == childKey(c.key, k));
    }
    CHECK(child == octree.level(l + 1).size());
  }
  // A surface cell missing, one outside the domain, one that is not a surface cell.
  std::vector<Key> missing(cells.begin() + 1, cells.end());
  CHECK_THROWS_AS(buildSignOctree(d, missing, src), std::invalid_argument);
  std::vector<Key> outside = cells;
  outside.push_back(packKey(1u << levels, 3, 3));
  CHECK_THROWS_WITH(buildSignOctree(d, outside, src), Catch::Contains("outside the octree domain"));
  std::vector<Key> extra = cells;
  extra.push_back(packKey(1, 1, 1));  // next to the boundary: all its corners outside
  CHECK_THROWS_WITH(buildSignOctree(d, extra, src), Catch::Contains("disagree"));
}

TEST_CASE("SignOctree::complete: every point's sign is known, not merely no cell Pending", "[codec]") {
  const SignOctree whole = implicitOctree(4, sphere(8.2, 7.9, 8.1, 5.3));
  REQUIRE(whole.complete());
  CHECK_FALSE(SignOctree().complete());
  CHECK_FALSE(SignOctree(whole.domain()).complete());  // no root
  // Each level's cells kept up to level l, none beyond: the refined cells of
  // level l have no children (what a --bbox decode leaves of a brick).
  for (int l = 0; l < whole.depth(); ++l) {
    CAPTURE(l);
    SignOctree coarse(whole.domain());
    for (int k = 0; k <= l; ++k)
      for (const OctreeCell& c : whole.level(k).cells()) coarse.level(k).add(c);
    CHECK_FALSE(coarse.complete());
  }
  // One cell not decided.
  SignOctree pending = whole;
  pending.level(whole.depth())[0].state = CellState::Pending;
  CHECK_FALSE(pending.complete());
}

TEST_CASE("referenceSignContext from masks is its definition: the 7 other corners counted one by one", "[codec]") {
  // The definition over bytes (a known corner agrees when its sign is the
  // reference's there), against the masks' popcounts, on random grids with
  // random known points, for every child, corner and level.
  std::mt19937 rng(33);
  std::uniform_int_distribution<std::uint32_t> bits(0, (1u << 27) - 1);
  std::size_t cases = 0, locallyRight = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // Sparse and dense known sets, so that every count 0..7 occurs.
    std::uint32_t known = bits(rng);
    if (trial % 3 == 0) known &= bits(rng);
    if (trial % 3 == 1) known |= bits(rng);
    const std::uint32_t sign = bits(rng), ref = trial % 5 == 0 ? sign ^ (bits(rng) & bits(rng) & bits(rng)) : bits(rng);
    // What the traversal holds: the signs of the known points only.
    const std::uint32_t inside = sign & known;
    std::uint8_t knownBytes[27], signBytes[27], refBytes[27];
    for (int i = 0; i < 27; ++i) {
      knownBytes[i] = std::uint8_t((known >> i) & 1);
      // An unknown point's byte is whatever it is (never read).
      signBytes[i] = std::uint8_t(knownBytes[i] ? (sign >> i) & 1 : (trial + i) & 1);
      refBytes[i] = std::uint8_t((ref >> i) & 1);
    }
    for (int ch = 0; ch < 8; ++ch)
      for (int k = 0; k < 8; ++k)
        for (int fromBottom = 0; fromBottom < 6; fromBottom += 2) {
          int agree = 0, disagree = 0;
          for (int j = 0; j < 8; ++j) {
            if (j == k) continue;
            const int i = ChildGrid::of(ch, j);
            if (!knownBytes[i]) continue;
            (signBytes[i] == refBytes[i] ? agree : disagree) += 1;
          }
          const int r = refBytes[ChildGrid::of(ch, k)];
          const int level = std::min(fromBottom, 3);
          const bool right = disagree == 0 && agree > 0;
          const ReferenceSignContext got = referenceSignContext(known, inside, ch, k, ref, fromBottom);
          REQUIRE(got.context == std::size_t(r + 2 * agree + 16 * disagree + 128 * level));
          REQUIRE(got.mixerSet == std::size_t(level * 4 + r + 2 * int(right)));
          REQUIRE(got.context < kReferenceSignContexts);
          REQUIRE(got.mixerSet < kReferenceSignMixerSets);
          ++cases;
          locallyRight += right;
        }
  }
  REQUIRE(cases == 4000u * 8 * 8 * 3);
  REQUIRE(locallyRight > cases / 50);  // the trials with few disagreements reach that branch
}
