// Format 2: bricks. Splitting and joining, and streams whose octree is cut
// into bricks at every level a small shape allows: they must decode to the
// encoder's octree and positions exactly, whatever the thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "isoz/codec.h"
#include "isoz/core/codec/decode_checks.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/octree/octree_build.h"
#include "support/implicit_octree.h"
#include "support/octree_prefix.h"
#include "support/quantisation_bound.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// Positions off their predictions by up to 0.3 cells, so the geometry is not trivial.
std::vector<Vec3> jitteredPositions(const SignOctree& octree) {
  const std::vector<std::uint8_t> plain = encodeStream(octree, {});
  std::vector<Vec3> p = decodeStream(plain.data(), plain.size()).vertexPositions;
  if (p.empty()) {
    // No geometry in that stream: start from the unit cells' centres.
    for (const SurfaceVertex& v : surfaceVertices(octree)) {
      const Key k = octree.level(octree.depth())[v.cell].key;
      p.push_back({keyX(k) + 0.5, keyY(k) + 0.5, keyZ(k) + 0.5});
    }
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (Vec3& q : p)
    for (double& c : q) c += off(rng);
  return p;
}

}  // namespace

TEST_CASE("splitting an octree into bricks and joining them gives it back", "[bricks]") {
  const SignOctree octree = implicitOctree(6, gyroid(32, 28, 14));
  for (int B = 0; B < octree.depth(); ++B) {
    CAPTURE(B);
    const BrickSplit s = splitIntoBricks(octree, B);
    REQUIRE(s.bricks.size() == s.keys.size());
    std::size_t cells = s.top.cellCount();
    for (const SignOctree& b : s.bricks) {
      REQUIRE(b.depth() == octree.depth() - B);
      REQUIRE(b.complete());
      cells += b.cellCount() - 1;  // a brick's own cell is a top cell too
    }
    CHECK(cells == octree.cellCount());
    CHECK(s.unitCellBrick.size() == octree.level(octree.depth()).size());
    CHECK(joinBricks(s.top, B, s.bricks) == octree);
    // The six faces the seam check compares, made in one pass, are the
    // faces made one at a time; together they hold every cell on a face.
    for (const SignOctree& b : s.bricks) {
      const auto faces = brickFaces(b);
      std::size_t onFace = 0;
      for (int l = 0; l <= b.depth(); ++l) {
        const std::uint32_t last = (std::uint32_t(1) << l) - 1;
        for (const OctreeCell& c : b.level(l).cells()) {
          const std::array<std::uint32_t, 3> k = unpackKey(c.key);
          onFace += std::count(k.begin(), k.end(), 0u) + std::count(k.begin(), k.end(), last);
        }
      }
      std::size_t inFaces = 0;
      for (int a = 0; a < 3; ++a)
        for (int h = 0; h < 2; ++h) {
          REQUIRE(faces[std::size_t(a)][std::size_t(h)] == brickFace(b, a, h == 1));
          inFaces += faces[std::size_t(a)][std::size_t(h)].cellCount();
        }
      CHECK(inFaces == onFace);
    }
  }
  CHECK_THROWS_AS(splitIntoBricks(octree, octree.depth()), std::invalid_argument);
}

TEST_CASE("a split that consumes the octree gives the copying split, and the encoder the same bytes", "[bricks]") {
  const SignOctree octree = implicitOctree(6, gyroid(32, 28, 14));
  const std::vector<Vec3> positions = jitteredPositions(octree);
  for (int B = 0; B < octree.depth(); ++B) {
    CAPTURE(B);
    const BrickSplit copied = splitIntoBricks(octree, B);
    SignOctree source = octree;
    const BrickSplit consumed = splitIntoBricks(std::move(source), B);
    CHECK(consumed.top == copied.top);
    CHECK(consumed.keys == copied.keys);
    CHECK(consumed.bricks == copied.bricks);
    CHECK(consumed.unitCellBrick == copied.unitCellBrick);
    // The bricks can be looked into (the traversal finds neighbours in them).
    for (const SignOctree& b : consumed.bricks)
      for (const OctreeCell& c : b.level(b.depth()).cells()) REQUIRE(b.find(b.depth(), c.key) != nullptr);

    EncodeOptions opt;
    opt.brickLevel = B;
    std::vector<Vec3> quantisedA, quantisedB;
    StreamStats a, b;
    const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, &a, &positions, &quantisedA);
    SignOctree moved = octree;
    CHECK(encodeStream(std::move(moved), {}, opt, &b, &positions, &quantisedB) == bytes);
    CHECK(moved.cellCount() == 0);
    CHECK(quantisedA == quantisedB);
    CHECK(a.totalBytes == b.totalBytes);
  }
}

TEST_CASE("building the bricks straight from the surface cells gives the split of the whole octree", "[bricks]") {
  // The encoder at scale never holds the whole octree: the builder makes the
  // top and the bricks itself, and the encoder takes them as they are.
  struct Case {
    const char* name;
    int levels;
    InsideFn inside;
  };
  for (const Case& c : std::vector<Case>{
           {"gyroid", 6, gyroid(32, 28, 14)},
           {"two spheres", 7,
            [](int x, int y, int z) { return sphere(30, 40, 50, 20)(x, y, z) || sphere(95, 90, 80, 25)(x, y, z); }},
           {"random signs", 4, randomSigns(5, 0.5, 16)}}) {
    CAPTURE(c.name);
    ImplicitSignSource source(c.levels, c.inside);
    Domain d;
    d.levels = c.levels;
    const SignOctree octree = buildSignOctree(d, source.surfaceCells(), source);
    const std::vector<Vec3> positions = jitteredPositions(octree);
    std::vector<BrickChoice> choices;
    for (int B = 0; B < c.levels; ++B) choices.push_back(BrickChoice{B, 0, 2});
    choices.push_back(BrickChoice{-1, octree.surfaceCellCount() / 8, 1});  // the rule
    choices.push_back(BrickChoice{c.levels + 3, 0, 0});                    // clamped to L - 1
    for (const BrickChoice& choice : choices) {
      CAPTURE(choice.level, choice.surfaceCells, choice.threads);
      const int B =
          choice.level >= 0 ? std::min(choice.level, c.levels - 1) : chooseBrickLevel(octree, choice.surfaceCells);
      BrickSplit built = buildSignOctreeBricks(d, source.surfaceCells(), source, choice);
      const BrickSplit split = splitIntoBricks(octree, B);
      CHECK(built.brickLevel == B);
      CHECK(built.top == split.top);
      CHECK(built.keys == split.keys);
      CHECK(built.bricks == split.bricks);
      CHECK(built.unitCellBrick.empty());
      CHECK(std::is_sorted(split.unitCellBrick.begin(), split.unitCellBrick.end()));  // what empty stands for

      EncodeOptions opt;
      opt.brickLevel = choice.level;
      opt.brickSurfaceCells = choice.surfaceCells;
      const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, nullptr, &positions);
      std::vector<Vec3> moved = positions;
      CHECK(encodeStream(std::move(built), {}, opt, nullptr, std::move(moved)) == bytes);
      CHECK(moved.empty());
    }
    // A split at another level than the options ask for is refused.
    EncodeOptions other;
    other.brickLevel = 1;
    std::vector<Vec3> p = positions;
    CHECK_THROWS_AS(encodeStream(buildSignOctreeBricks(d, source.surfaceCells(), source, BrickChoice{0, 0, 1}), {},
                                 other, nullptr, std::move(p)),
                    std::invalid_argument);
  }
}

TEST_CASE("the brick level follows the surface", "[bricks]") {
  const SignOctree octree = implicitOctree(7, sphere(64.3, 63.1, 62.7, 50.2));
  const std::size_t surface = octree.surfaceCellCount();
  // Bricks of at least the whole surface: one brick.
  CHECK(chooseBrickLevel(octree, surface) == 0);
  // Smaller targets: finer bricks, each holding at least the target on average.
  int previous = 0;
  for (std::size_t target : {surface / 4, surface / 32, surface / 256}) {
    const int B = chooseBrickLevel(octree, target);
    CAPTURE(target, B);
    CHECK(B >= previous);
    if (B > 0) {
      std::size_t refined = 0;
      for (const OctreeCell& c : octree.level(B).cells()) refined += c.state == CellState::Refined;
      CHECK(surface / refined >= target);
    }
    previous = B;
  }
  CHECK(previous >= 2);
}

TEST_CASE(
    "bricked streams decode to the encoder's octree and positions at every brick level, within the quantiser's bound "
    "of the input",
    "[bricks]") {
  struct Case {
    const char* name;
    int levels;
    InsideFn inside;
  };
  const std::vector<Case> cases = {
      {"sphere", 6, sphere(31.3, 32.1, 30.7, 20.2)},
      {"torus across the brick faces", 6, torus(32, 32, 32, 18, 6.5)},
      {"gyroid", 6, gyroid(32, 29, 16)},
      {"box touching the domain boundary", 5, box(0, 0, 0, 20, 32, 9)},
      {"random signs", 4, randomSigns(11, 0.5, 16)},
  };
  for (const Case& c : cases) {
    const SignOctree octree = implicitOctree(c.levels, c.inside);
    const std::vector<Vec3> positions = jitteredPositions(octree);
    const double rmax = residualReach(octree, positions);
    REQUIRE(rmax > 0);
    for (ContextScheme scheme : {ContextScheme::Paper, ContextScheme::Isoz})
      for (int B = 0; B < std::min(octree.depth(), 4); ++B) {
        CAPTURE(c.name, int(scheme), B);
        EncodeOptions opt;
        opt.scheme = scheme;
        opt.brickLevel = B;
        opt.threads = 1;
        StreamStats st;
        std::vector<Vec3> quantised;
        const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, &st, &positions, &quantised);
        CHECK(st.brickLevel == B);
        CHECK(st.totalBytes == bytes.size());
        // Threads and the decoder's mirror change nothing.
        EncodeOptions other = opt;
        other.threads = 3;
        other.verify = true;
        REQUIRE(encodeStream(octree, {}, other, nullptr, &positions) == bytes);
        for (int threads : {1, 3}) {
          DecodeOptions dopt;
          dopt.threads = threads;
          const Decoded d = decodeStream(bytes.data(), bytes.size(), dopt);
          REQUIRE(d.complete);
          CHECK(d.header.brickLevel == B);
          CHECK(d.stats.bricks == st.bricks);
          REQUIRE(d.octree == octree);
          REQUIRE(d.vertexPositions == quantised);
          // Against the input, not the encoder: every brick's vertices.
          REQUIRE(d.vertexPositions.size() == positions.size());
          CHECK(largestDistance(d.vertexPositions, positions) <= quantisationBound(rmax, opt));
          CHECK(d.stats.leafBytes() == st.leafBytes());
          CHECK(d.stats.signBytes() == st.signBytes());
        }
      }
  }
}

TEST_CASE("the stream layout names every chunk a writer writes, and refuses other chunk counts", "[bricks][format]") {
  // docs/FORMAT.md, "Chunks": B 'O' chunks, L - B 'B' chunks, then 'N' and 'T' when the stream has geometry.
  const SignOctree octree = implicitOctree(6, torus(32, 32, 32, 18, 6.5));
  const std::vector<Vec3> positions = jitteredPositions(octree);
  const int L = octree.depth();
  for (int B = 0; B < L; ++B)
    for (bool geometry : {false, true}) {
      CAPTURE(B, geometry);
      EncodeOptions opt;
      opt.brickLevel = B;
      const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, nullptr, geometry ? &positions : nullptr);
      const ParsedStream p = parseStream(bytes.data(), bytes.size());
      const std::string want =
          std::string(std::size_t(B), 'O') + std::string(std::size_t(L - B), 'B') + (geometry ? "NT" : "");
      std::string written, named;
      for (const ChunkView& v : p.chunks) written += char(v.type);
      CHECK(written == want);
      const StreamLayout layout = StreamLayout::of(p.header);
      CHECK(layout.levels() == L);
      CHECK(layout.brickLevel() == B);
      CHECK(layout.hasGeometry() == geometry);
      REQUIRE(layout.chunkCount() == want.size());
      for (std::size_t ci = 0; ci < layout.chunkCount(); ++ci) {
        named += char(layout.type(ci));
        CHECK(layout.level(ci) == (ci < std::size_t(L) ? int(ci) : -1));
        CHECK(layout.chunkName(ci) == (ci < std::size_t(L) ? "octree level " + std::to_string(ci)
                                                           : std::string(chunkTypeName(layout.type(ci)))));
      }
      CHECK(named == want);
      if (geometry)
        CHECK(std::string{char(layout.type(layout.normalChunk())), char(layout.type(layout.tangentChunk()))} == "NT");
      // The prefix through level l ends where its chunk does (the next
      // chunk's header starts there), also in a cut stream that reaches it.
      for (int l = 0; l < L; ++l) {
        CAPTURE(l);
        const std::size_t end = p.chunks[std::size_t(l)].offset + p.chunks[std::size_t(l)].length;
        CHECK(bytesThroughLevel(p, l) == end);
        CHECK((std::size_t(l) + 1 < p.chunks.size() ? p.chunks[std::size_t(l) + 1].headerOffset : bytes.size()) == end);
        const ParsedStream cut = parseStream(bytes.data(), end, true);
        CHECK(bytesThroughLevel(cut, l) == end);
        if (l + 1 < L) CHECK(!bytesThroughLevel(cut, l + 1) == (cut.chunks.size() == std::size_t(l) + 1));
      }
      CHECK(!bytesThroughLevel(p, -1));
      CHECK(!bytesThroughLevel(p, L));
      // Any other chunk count is a corrupt header.
      for (std::uint32_t count : {0u, std::uint32_t(L - 1), std::uint32_t(L + 1), std::uint32_t(L + 3)}) {
        StreamHeader h = p.header;
        h.chunkCount = count;
        CHECK_THROWS_AS(StreamLayout::of(h), FormatError);
      }
    }
}

TEST_CASE("finer bricks cost bytes only at their seams", "[bricks]") {
  // One brick is the paper's single traversal; more bricks resend the points
  // on shared faces and relearn contexts, which must stay a small overhead.
  const SignOctree octree = implicitOctree(7, sphere(64.3, 63.1, 62.7, 50.2));
  const std::vector<Vec3> positions = jitteredPositions(octree);
  EncodeOptions one;
  one.brickLevel = 0;
  StreamStats s0, s1;
  encodeStream(octree, {}, one, &s0, &positions);
  EncodeOptions eight = one;
  eight.brickLevel = 1;
  encodeStream(octree, {}, eight, &s1, &positions);
  CHECK(s1.bricks == 8);
  CHECK(s1.totalBytes > s0.totalBytes);
  CHECK(double(s1.signBytes() + s1.leafBytes()) < 1.15 * double(s0.signBytes() + s0.leafBytes()));
}

TEST_CASE("bricked streams: every cut decodes to cells of the full octree, and damage is reported", "[bricks]") {
  const SignOctree octree = implicitOctree(5, torus(16, 16, 16, 9, 4));
  const std::vector<Vec3> positions = jitteredPositions(octree);
  EncodeOptions opt;
  opt.brickLevel = 1;
  const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, nullptr, &positions);
  const std::size_t headerBytes = parseStream(bytes.data(), bytes.size()).headerBytes;
  // Every cut through the header and the first levels, then every 7th byte.
  for (std::size_t cut = 0; cut < bytes.size(); cut += cut < 400 ? 1 : 7) {
    CAPTURE(cut);
    CHECK_THROWS_AS(decodeStream(bytes.data(), cut), FormatError);
    DecodeOptions prefix;
    prefix.maxBytes = cut;
    Decoded d;
    try {
      d = decodeStream(bytes.data(), bytes.size(), prefix);
    } catch (const FormatError&) {
      REQUIRE(cut < headerBytes);  // only a cut inside the header is an error
      continue;
    }
    CHECK_FALSE(d.complete);
    requireCellsOfFull(d.octree, octree);
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> bad = bytes;
    bad[i] ^= 0x10;
    CAPTURE(i);
    CHECK_THROWS_AS(decodeStream(bad.data(), bad.size()), FormatError);
  }
}
