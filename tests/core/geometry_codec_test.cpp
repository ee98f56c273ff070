#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "isoz/codec.h"
#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/cell_sheets.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// A position for each surface vertex: its predicted point moved by a random
// offset that stays inside the cell.
std::vector<Vec3> jitteredPositions(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Vec3> out;
  for (const SurfaceVertex& v : vertices) {
    const Key k = octree.level(octree.depth())[v.cell].key;
    const LocalFrame f = computeSheetFrame(v.corners, v.edges);
    Vec3 p = f.origin;
    for (double& c : p) c = std::min(1.0, std::max(0.0, c + u(rng)));
    out.push_back({keyX(k) + p[0], keyY(k) + p[1], keyZ(k) + p[2]});
  }
  return out;
}

double maxDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::sqrt((a[i][0] - b[i][0]) * (a[i][0] - b[i][0]) + (a[i][1] - b[i][1]) * (a[i][1] - b[i][1]) +
                              (a[i][2] - b[i][2]) * (a[i][2] - b[i][2])));
  return m;
}

}  // namespace

TEST_CASE("local frames are orthonormal, with the normal pointing outward", "[geometry]") {
  for (int corners = 1; corners < 255; ++corners) {
    const std::uint16_t edges = changingEdges(std::uint8_t(corners));
    const LocalFrame f = computeSheetFrame(std::uint8_t(corners), edges);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double d = f.axis[a][0] * f.axis[b][0] + f.axis[a][1] * f.axis[b][1] + f.axis[a][2] * f.axis[b][2];
        REQUIRE(d == Approx(a == b ? 1.0 : 0.0).margin(1e-12));
      }
    // Right-handed: x cross y = z.
    const auto& x = f.axis[0];
    const auto& y = f.axis[1];
    REQUIRE(x[1] * y[2] - x[2] * y[1] == Approx(f.axis[2][0]).margin(1e-12));
    // Round trip cell <-> local.
    const Vec3 p{0.2, 0.7, 0.4};
    const Vec3 q = f.toCell(f.toLocal(p));
    for (int a = 0; a < 3; ++a) REQUIRE(q[a] == Approx(p[a]).margin(1e-12));
  }
  // One inside corner at the origin: the normal points away from it.
  const LocalFrame f = computeSheetFrame(0x01, changingEdges(0x01));
  CHECK(f.axis[2][0] > 0.5);
  CHECK(f.axis[2][1] > 0.5);
  CHECK(f.axis[2][2] > 0.5);
}

TEST_CASE("geometry round-trips: the decoder reconstructs the encoder's quantised positions", "[geometry]") {
  const std::vector<std::pair<int, InsideFn>> shapes = {
      {5, sphere(20.3, 21.1, 19.7, 12.2)}, {5, gyroid(16, 14, 9)}, {4, randomSigns(5, 0.5, 16)}};
  for (const auto& [levels, shape] : shapes) {
    const SignOctree octree = implicitOctree(levels, shape);
    const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
    const std::vector<Vec3> actual = jitteredPositions(octree, vertices, 9);
    // The paper's contexts and the isoz scheme's mixed ones; decoded on one
    // thread and on two (mixed: the tangent pass follows the normal pass in
    // the other thread).
    for (const ContextScheme scheme : {ContextScheme::Paper, ContextScheme::Isoz})
      for (int threads : {1, 2}) {
        EncodeOptions opt;
        opt.scheme = scheme;
        opt.binsTangent = 8;
        opt.binsNormal = 16;
        opt.threads = threads;
        StreamStats st;
        std::vector<Vec3> quantised;
        const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, &st, &actual, &quantised);
        CHECK(st.geometryBytes() > 0);
        DecodeOptions dopt;
        dopt.threads = threads;
        const Decoded d = decodeStream(bytes.data(), bytes.size(), dopt);
        CHECK(d.header.features.scheme == scheme);
        REQUIRE(d.hasGeometry);
        REQUIRE(d.octree == octree);
        REQUIRE(d.vertexPositions.size() == actual.size());
        CHECK(d.normalsDecoded == actual.size());
        CHECK(d.tangentsDecoded == actual.size());
        CHECK(d.vertexPositions == quantised);  // bit-exact
        // Quantisation error is at most half a bin on each frame axis; ranges
        // here are below 1.3 cells (offsets of 0.3 per axis around the prediction).
        const double bound = 0.5 * std::sqrt(2 * (1.3 / 8) * (1.3 / 8) + (1.3 / 16) * (1.3 / 16));
        CHECK(maxDistance(d.vertexPositions, actual) <= bound);
      }
  }
}

TEST_CASE("more bins give smaller geometry errors and more bytes", "[geometry]") {
  const SignOctree octree = implicitOctree(5, torus(16, 16, 16, 9, 4.5));
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  const std::vector<Vec3> actual = jitteredPositions(octree, vertices, 4);
  double previousError = 1e9;
  std::size_t previousBytes = 0;
  for (int bins : {4, 8, 16, 32}) {
    EncodeOptions opt;
    opt.binsTangent = bins;
    opt.binsNormal = bins;
    StreamStats st;
    std::vector<Vec3> quantised;
    encodeStream(octree, {}, opt, &st, &actual, &quantised);
    const double err = maxDistance(quantised, actual);
    CAPTURE(bins, err, st.geometryBytes());
    CHECK(err < previousError);
    CHECK(st.geometryBytes() > previousBytes);
    previousError = err;
    previousBytes = st.geometryBytes();
  }
}

TEST_CASE("error knob (--error): every normal residual within E, tangents within the rule's error, and it round-trips",
          "[geometry]") {
  const SignOctree octree = implicitOctree(5, gyroid(16, 14, 9));
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  const std::vector<Vec3> actual = jitteredPositions(octree, vertices, 7);
  std::size_t previousBytes = ~std::size_t(0);
  bool savedSomewhere = false;
  for (double e : {0.005, 0.01, 0.03, 0.1, 0.4}) {
    std::size_t nearestBytes = 0;
    // The paper's contexts; the isoz scheme with nearest bins; with the
    // default rate-distortion optimised tangent bins (a neighbouring bin
    // at most: within 3 x the tangent error; the normal bins stay nearest).
    for (int variant = 0; variant < 3; ++variant) {
      const ContextScheme scheme = variant == 0 ? ContextScheme::Paper : ContextScheme::Isoz;
      EncodeOptions opt;
      opt.scheme = scheme;
      opt.normalError = e;
      if (variant == 1) opt.rdoTangent = 0;
      StreamStats st;
      std::vector<Vec3> quantised;
      const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt, &st, &actual, &quantised);
      CAPTURE(e, st.binsTangent, st.binsNormal, st.geometryBytes());
      CHECK(st.binsTangent % 2 == 1);  // mid-tread: a bin centred on the prediction
      CHECK(st.binsNormal % 2 == 1);
      const Decoded d = decodeStream(bytes.data(), bytes.size());
      REQUIRE(d.vertexPositions == quantised);  // bit-exact
      const double et = e * 2.5;                // tangentErrorFor
      for (std::size_t i = 0; i < vertices.size(); ++i) {
        const LocalFrame f = computeSheetFrame(vertices[i].corners, vertices[i].edges);
        Vec3 delta;
        for (int a = 0; a < 3; ++a) delta[a] = quantised[i][a] - actual[i][a];
        const Vec3 local = f.toLocal({f.origin[0] + delta[0], f.origin[1] + delta[1], f.origin[2] + delta[2]});
        REQUIRE(std::fabs(local[2]) <= e * (1 + 1e-6));
        const double bound = variant == 2 ? 3 * et : et;
        if (st.binsTangent < 255) REQUIRE(std::max(std::fabs(local[0]), std::fabs(local[1])) <= bound * (1 + 1e-6));
      }
      if (variant == 1) nearestBytes = st.geometryBytes();
      if (variant == 2) {
        CHECK(st.geometryBytes() <= nearestBytes);  // what the optimisation is for
        savedSomewhere = savedSomewhere || st.geometryBytes() < nearestBytes;
        CHECK(st.geometryBytes() < previousBytes);
        previousBytes = st.geometryBytes();
      }
    }
  }
  CHECK(savedSomewhere);
  EncodeOptions bad;
  bad.normalError = -1;
  CHECK_THROWS_AS(encodeStream(octree, {}, bad, nullptr, &actual), std::invalid_argument);
}

TEST_CASE("a prefix that ends inside the geometry uses the residuals received so far", "[geometry]") {
  const SignOctree octree = implicitOctree(5, sphere(16.2, 15.7, 16.4, 11));
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  const std::vector<Vec3> actual = jitteredPositions(octree, vertices, 2);
  std::vector<Vec3> quantised;
  const std::vector<std::uint8_t> bytes = encodeStream(octree, {}, {}, nullptr, &actual, &quantised);
  const Decoded full = decodeStream(bytes.data(), bytes.size());
  // Find where the geometry starts: the size of an octree-only stream is a lower bound.
  const std::size_t octreeOnly = encodeStream(octree, {}).size();
  std::size_t previousNormals = 0, previousTangents = 0;
  const std::size_t step = std::max<std::size_t>(1, (bytes.size() - octreeOnly) / 25);
  for (std::size_t cut = octreeOnly;; cut = std::min(bytes.size(), cut + step)) {
    DecodeOptions opt;
    opt.maxBytes = cut;
    opt.threads = 1 + int(cut % 2);  // two: the tangent pass follows the normal pass in another thread
    const Decoded d = decodeStream(bytes.data(), bytes.size(), opt);
    REQUIRE(d.octree == octree);
    REQUIRE(d.vertexPositions.size() == vertices.size());
    CHECK(d.normalsDecoded >= previousNormals);
    CHECK(d.tangentsDecoded >= previousTangents);
    previousNormals = d.normalsDecoded;
    previousTangents = d.tangentsDecoded;
    // Every vertex whose residuals all arrived is exactly where the full decode puts it.
    for (std::size_t i = 0; i < d.tangentsDecoded; ++i) REQUIRE(d.vertexPositions[i] == full.vertexPositions[i]);
    if (cut == bytes.size()) break;
  }
  CHECK(previousTangents == vertices.size());
}

TEST_CASE("geometry chunks with a wrong vertex count are refused", "[geometry]") {
  const SignOctree octree = implicitOctree(4, sphere(8, 8, 8, 5));
  std::vector<Vec3> tooFew(3);
  CHECK_THROWS_AS(encodeStream(octree, {}, {}, nullptr, &tooFew), std::invalid_argument);
}

TEST_CASE("a vertex's earlier face neighbours: the Morton search finds what a table of all cells does", "[geometry]") {
  // Octree levels are in Morton order: a child's code extends its parent's by
  // the child index (the search relies on it, the table does not).
  std::mt19937 rng(3);
  for (int t = 0; t < 1000; ++t) {
    const Key k = packKey(rng() % (1u << 20), rng() % (1u << 20), rng() % (1u << 20));
    for (int c = 0; c < 8; ++c) REQUIRE(mortonCode(childKey(k, c)) == mortonCode(k) * 8 + std::uint64_t(c));
    REQUIRE(keyFromMorton(mortonCode(k)) == k);  // the inverse (the encoder sorts surface cells by code)
  }
  static_assert(keyFromMorton(mortonCode(packKey(kKeyMask, 0, kKeyMask))) == packKey(kKeyMask, 0, kKeyMask));
  for (const auto& [levels, shape] : std::vector<std::pair<int, InsideFn>>{
           {5, gyroid(16, 14, 9)}, {6, sphere(31.2, 30.1, 33.4, 21.7)}, {4, randomSigns(7, 0.5, 16)}}) {
    const SignOctree octree = implicitOctree(levels, shape);
    for (int l = 0; l <= octree.depth(); ++l)
      for (std::size_t i = 1; i < octree.level(l).size(); ++i)
        REQUIRE(mortonCode(octree.level(l)[i - 1].key) < mortonCode(octree.level(l)[i].key));
    const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
    const OctreeLevel& finest = octree.level(octree.depth());
    // Independently: each unit cell's first vertex, by a std::map.
    std::map<Key, std::uint32_t> first;
    for (std::size_t i = 0; i < vertices.size(); ++i) first.emplace(finest[vertices[i].cell].key, std::uint32_t(i));
    std::vector<std::uint32_t> expected(vertices.size() * 3, kNoNeighbour);
    std::size_t found = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Key k = finest[vertices[i].cell].key;
      for (int a = 0; a < 3; ++a) {
        std::uint32_t c[3] = {keyX(k), keyY(k), keyZ(k)};
        if (c[a] == 0) continue;
        --c[a];
        const auto it = first.find(packKey(c[0], c[1], c[2]));
        if (it != first.end() && it->second < i) expected[i * 3 + std::size_t(a)] = it->second, ++found;
      }
    }
    CHECK(found > vertices.size());  // most vertices have earlier neighbours
    CHECK(earlierFaceNeighbours(octree, vertices) == expected);
    // The same vertices in another order take the table's way; it agrees.
    std::vector<SurfaceVertex> reversed(vertices.rbegin(), vertices.rend());
    std::map<Key, std::uint32_t> firstReversed;
    for (std::size_t i = 0; i < reversed.size(); ++i)
      firstReversed.emplace(finest[reversed[i].cell].key, std::uint32_t(i));
    const std::vector<std::uint32_t> got = earlierFaceNeighbours(octree, reversed);
    for (std::size_t i = 0; i < reversed.size(); ++i) {
      const Key k = finest[reversed[i].cell].key;
      for (int a = 0; a < 3; ++a) {
        std::uint32_t c[3] = {keyX(k), keyY(k), keyZ(k)};
        std::uint32_t want = kNoNeighbour;
        if (c[a] > 0) {
          --c[a];
          const auto it = firstReversed.find(packKey(c[0], c[1], c[2]));
          if (it != firstReversed.end() && it->second < i) want = it->second;
        }
        REQUIRE(got[i * 3 + std::size_t(a)] == want);
      }
    }
  }
}

TEST_CASE("a residual's bin is clamped, whatever a hostile range makes of the quotient", "[geometry]") {
  // Found by fuzz_decode: a tiny range put (r - lo) / width x bins beyond int.
  const AxisQuantizer q{0.0, 1e-300, 21};
  CHECK(q(1e10) == 20);
  CHECK(q(-1e10) == 0);
  CHECK(q(std::nan("")) == 0);
  CHECK(q(INFINITY) == 20);
  const AxisQuantizer normal{-0.5, 1.0, 20};
  for (int b = 0; b < 20; ++b) CHECK(normal(-0.5 + (b + 0.5) / 20) == b);
  CHECK(AxisQuantizer{0.0, 0.0, 7}(3.0) == 0);  // an empty range: bin 0
}

TEST_CASE("ranked bins: ranks order the bins by distance from the prediction, and map back", "[geometry]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 300.0);
  for (int bins = 2; bins <= 255; ++bins) {
    // The rank code's nodes fit a bin tree's (the model tables keep their sizes).
    const RankCode code(bins);
    CHECK(code.qmax + (1 << code.k) <= (1 << binBits(bins)));
    CHECK(((code.qmax + 1) << code.k) >= bins);  // every rank is reachable
    for (int trial = 0; trial < 8; ++trial) {
      const double p = trial == 0 ? std::nan("") : (trial == 1 ? double(bins) : u(rng));
      const BinOrder order(p, bins);
      const double q = std::isnan(p) ? 0.0 : std::min(std::max(p, 0.0), double(bins));
      std::vector<int> seen(std::size_t(bins), 0);
      double last = -1;
      for (int r = 0; r < bins; ++r) {
        const int b = order.at(r);
        REQUIRE(b >= 0);
        REQUIRE(b < bins);
        CHECK(order.rankOf(b) == r);
        ++seen[std::size_t(b)];
        // Nearest first: the distances of the bins' centres never fall
        // (ties: the side of p's half first, which this does not check).
        const double d = std::fabs(b + 0.5 - q);
        CHECK(d >= last - 1e-9);
        last = std::max(last, d);
      }
      for (int s : seen) CHECK(s == 1);
    }
  }
}
