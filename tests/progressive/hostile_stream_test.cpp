// Untrusted streams: garbage that gets past the CRCs (mutations whose CRCs
// are recomputed), the decoder's limits, and salvaging a damaged file.
//
// The property: every stream the decoder accepts meshes into a closed
// oriented manifold (a whole stream) or a watertight surface (a prefix); all
// others end in one FormatError. The validity checks that make it hold
// (docs/FORMAT.md, "Validity") must each be met by some mutant, so that none
// of them can go missing unnoticed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>

#include "dc/mesh_checks.h"
#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/format/crc32.h"
#include "isoz/decoder.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

std::vector<std::uint8_t> streamOf(const SignOctree& octree, ContextScheme scheme, int brickLevel) {
  EncodeOptions o;
  o.scheme = scheme;
  o.brickLevel = brickLevel;
  // Positions a little off the unit cells' centres: the geometry chunks are real.
  std::vector<Vec3> p;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (const SurfaceVertex& v : surfaceVertices(octree)) {
    const Key k = octree.level(octree.depth())[v.cell].key;
    p.push_back({keyX(k) + 0.5 + off(rng), keyY(k) + 0.5 + off(rng), keyZ(k) + 0.5 + off(rng)});
  }
  return encodeStream(octree, {}, o, nullptr, &p);
}

// Where the header payload and each chunk's payload sit, with their CRCs.
struct Region {
  std::size_t crcAt, framingFrom, payloadFrom, payloadTo;
};
std::vector<Region> regionsOf(const std::vector<std::uint8_t>& s) {
  std::vector<Region> out;
  ByteReader r(s.data(), s.size(), "test");
  r.skip(6);
  const std::size_t len = std::size_t(r.varint());
  out.push_back({r.offset() + len, 0, r.offset(), r.offset() + len});
  r.skip(len + 4);
  while (r.remaining() > 0) {
    const std::size_t start = r.offset();
    r.u8();
    const std::size_t n = std::size_t(r.varint());
    const std::size_t crcAt = r.offset();
    r.skip(4);
    out.push_back({crcAt, start, r.offset(), r.offset() + n});
    r.skip(n);
  }
  return out;
}

void recomputeCrc(std::vector<std::uint8_t>& s, const Region& g) {
  const std::size_t framingTo = std::min(g.crcAt, g.payloadFrom);
  const std::uint32_t crc = crc32(s.data() + g.payloadFrom, g.payloadTo - g.payloadFrom,
                                  crc32(s.data() + g.framingFrom, framingTo - g.framingFrom));
  for (int i = 0; i < 4; ++i) s[g.crcAt + std::size_t(i)] = std::uint8_t(crc >> (8 * i));
}

// Which validity check refused a stream, from its message.
std::string checkOf(const std::string& message) {
  for (const char* c : {"inside sign on the domain boundary", "root cell has inside corners", "contradicts the leaf",
                        "disagree on the sign", "holds no surface"})
    if (message.find(c) != std::string::npos) return c;
  return "other";
}

}  // namespace

TEST_CASE("mutated streams with recomputed CRCs: one clear error, or a closed manifold", "[hostile]") {
  struct Case {
    const char* name;
    SignOctree octree;
    ContextScheme scheme;
    int brickLevel;
  };
  const Case cases[] = {
      {"gyroid, one brick", implicitOctree(5, gyroid(16, 13, 9)), ContextScheme::Isoz, 0},
      {"gyroid, bricks below level 2", implicitOctree(5, gyroid(16, 13, 9)), ContextScheme::Isoz, 2},
      {"torus, paper contexts", implicitOctree(5, torus(16, 16, 16, 8, 3.5)), ContextScheme::Paper, 1},
  };
  DecodeOptions limits;
  limits.maxVertices = 1 << 16;
  limits.threads = 1;
  std::map<std::string, int> refusedBy;
  int accepted = 0;
  std::mt19937 rng(2024);
  for (const Case& c : cases) {
    const std::vector<std::uint8_t> original = streamOf(c.octree, c.scheme, c.brickLevel);
    const std::vector<Region> regions = regionsOf(original);
    for (int n = 0; n < 400; ++n) {
      std::vector<std::uint8_t> s = original;
      const Region& g = regions[rng() % regions.size()];
      if (g.payloadTo == g.payloadFrom) continue;
      for (int k = 1 + int(rng() % 4); k-- > 0;) {
        std::uint8_t& b = s[g.payloadFrom + rng() % (g.payloadTo - g.payloadFrom)];
        b = rng() % 2 ? std::uint8_t(b ^ (1u << (rng() % 8))) : std::uint8_t(rng());
      }
      recomputeCrc(s, g);
      CAPTURE(c.name, n);
      std::optional<PolygonMesh> whole;
      try {
        const DecodedSurface d = decodeSurface(s.data(), s.size(), limits);
        const MeshTopology t = analyze(d.mesh);
        CAPTURE(t.summary());
        REQUIRE(d.decoded.complete);
        REQUIRE(t.closedOrientedManifold());
        whole = d.mesh;
        ++accepted;
      } catch (const FormatError& e) { ++refusedBy[checkOf(e.what())]; }
      // Brick by brick (its seam check sees the bricks' faces only, each
      // pair as soon as both are decoded, on one thread or two): the same
      // stream is accepted, with the same mesh, or refused.
      for (int threads : {1, 2}) {
        DecodeOptions o = limits;
        o.threads = threads;
        try {
          const DecodedSurface d = decodeSurfaceByBricks(s.data(), s.size(), o);
          REQUIRE(whole);
          REQUIRE(d.mesh.positions == whole->positions);
          REQUIRE(canonicalFaces(d.mesh) == canonicalFaces(*whole));
        } catch (const FormatError& e) {
          CAPTURE(threads, e.what());
          REQUIRE_FALSE(whole);
        }
      }
      // A prefix of the same garbage: watertight, or refused.
      DecodeOptions prefix = limits;
      prefix.maxBytes = rng() % (s.size() + 1);
      try {
        const DecodedSurface d = decodeSurface(s.data(), s.size(), prefix);
        const MeshTopology t = analyze(d.mesh);
        CAPTURE(prefix.maxBytes, t.summary());
        REQUIRE(t.watertight());
      } catch (const FormatError&) {}
    }
  }
  std::string tally = "accepted " + std::to_string(accepted);
  for (const auto& [check, count] : refusedBy) tally += "; " + check + ": " + std::to_string(count);
  INFO(tally);
  CHECK(accepted > 0);
  // Each check had garbage to refuse.
  CHECK(refusedBy["inside sign on the domain boundary"] > 0);
  CHECK(refusedBy["root cell has inside corners"] > 0);
  CHECK(refusedBy["contradicts the leaf"] > 0);
  CHECK(refusedBy["disagree on the sign"] > 0);
  CHECK(refusedBy["holds no surface"] > 0);
}

TEST_CASE("the decoder stops at its limits before making the cells", "[hostile][limits]") {
  const SignOctree octree = implicitOctree(6, gyroid(32, 28, 14));
  const std::vector<std::uint8_t> s = streamOf(octree, ContextScheme::Isoz, 2);
  const std::size_t V = surfaceVertices(octree).size();
  DecodeOptions o;
  o.maxVertices = V;  // exactly enough: the bound per level is never tighter than the mesh
  CHECK(decodeStream(s.data(), s.size(), o).vertices.size() == V);
  o.maxVertices = V - 1;
  CHECK_THROWS_WITH(decodeStream(s.data(), s.size(), o), Catch::Contains("--max-vertices"));
  CHECK_THROWS_AS(decodeStream(s.data(), s.size(), o), LimitError);
  // The cell bound stops it at the first level over it, long before the end.
  o = DecodeOptions();
  o.maxCells = 1000;
  CHECK_THROWS_WITH(decodeStream(s.data(), s.size(), o), Catch::Contains("--max-cells"));
  // Prefixes obey the limits too.
  o = DecodeOptions();
  o.maxVertices = V / 100;
  o.allowPrefix = true;
  CHECK_THROWS_AS(decodeStream(s.data(), s.size(), o), LimitError);
}

TEST_CASE("salvaging a damaged stream keeps its longest intact prefix", "[hostile][salvage]") {
  const SignOctree octree = implicitOctree(5, gyroid(16, 13, 9));
  const std::vector<std::uint8_t> s = streamOf(octree, ContextScheme::Isoz, 1);
  const std::vector<Region> regions = regionsOf(s);
  const std::size_t chunks = regions.size() - 1;

  SECTION("an intact stream decodes whole") {
    const SalvagedSurface r = salvageSurface(s.data(), s.size());
    CHECK_FALSE(r.salvaged);
    CHECK(r.surface.decoded.complete);
  }
  SECTION("a chunk with a bad CRC is dropped with everything after it") {
    for (std::size_t k = 1; k <= chunks; ++k) {
      CAPTURE(k);
      std::vector<std::uint8_t> bad = s;
      bad[regions[k].payloadFrom] ^= 0x10;  // CRC not recomputed
      CHECK_THROWS_AS(decodeSurface(bad.data(), bad.size()), FormatError);
      const SalvagedSurface r = salvageSurface(bad.data(), bad.size());
      CHECK(r.salvaged);
      CHECK(r.error.find("CRC mismatch") != std::string::npos);
      CHECK(r.chunksTotal == chunks);
      CHECK(r.chunksKept == k - 1);
      // docs/FORMAT.md, "Chunks": the octree levels, then the normals and the tangents.
      const int L = r.surface.decoded.header.domain.levels;
      const int last = int(k) - 2;
      CHECK(r.lastChunkKept == (last < 0    ? std::string()
                                : last < L  ? "octree level " + std::to_string(last)
                                : last == L ? std::string("geometry normals")
                                            : std::string("geometry tangents")));
      const std::size_t end = k == 1 ? regions[0].payloadTo + 4 : regions[k - 1].payloadTo;
      CHECK(r.bytesKept == end);
      DecodeOptions prefix;
      prefix.maxBytes = end;
      CHECK(r.surface.decoded.octree == decodeStream(s.data(), s.size(), prefix).octree);
      CHECK(analyze(r.surface.mesh).watertight());
    }
  }
  SECTION("a file cut short keeps all its bytes") {
    const std::size_t cut = s.size() * 2 / 3;
    const SalvagedSurface r = salvageSurface(s.data(), cut);
    CHECK(r.salvaged);
    CHECK(r.bytesKept == cut);
    DecodeOptions prefix;
    prefix.maxBytes = cut;
    CHECK(r.surface.decoded.octree == decodeStream(s.data(), s.size(), prefix).octree);
  }
  SECTION("a corrupt header leaves nothing to salvage") {
    std::vector<std::uint8_t> bad = s;
    bad[regions[0].payloadFrom] ^= 0x01;
    CHECK_THROWS_AS(salvageSurface(bad.data(), bad.size()), FormatError);
  }
}

TEST_CASE("an encoder refuses an octree with inside points on the domain boundary", "[hostile]") {
  // The boundary is what closes the surface, so a decoder refuses inside signs
  // there: the encoder must not write a stream its decoder refuses.
  SignOctree octree = implicitOctree(4, sphere(8, 8, 8, 5));
  SignOctree rootInside = octree;
  rootInside.level(0)[0].corners = 1;
  CHECK_THROWS_AS(encodeStream(rootInside, {}), std::invalid_argument);
  // Point (1, 0, 0) of level 1, on the face y = 0: corner 1 of the root's first child.
  REQUIRE(octree.level(1)[0].key == packKey(0, 0, 0));
  octree.level(1)[0].corners |= 2;
  CHECK_THROWS_WITH(encodeStream(octree, {}), Catch::Contains("domain boundary"));
}

TEST_CASE("a header whose transform is not a number, or too large, is corrupt, and no encoder writes one",
          "[hostile]") {
  const SignOctree octree = implicitOctree(4, torus(8, 8, 8, 4, 1.5));
  StreamHeader header;
  header.transform.affine[0] = 0.75;  // a scale: its f64 sits in the header payload
  std::vector<std::uint8_t> s = encodeStream(octree, header);
  REQUIRE(decodeSurface(s.data(), s.size()).mesh.vertexCount() > 0);
  // Put a NaN where the scale is, and recompute the header's CRC.
  std::uint8_t scale[8];
  const double v = 0.75;
  std::memcpy(scale, &v, 8);
  const Region h = regionsOf(s).front();
  const auto at =
      std::search(s.begin() + std::ptrdiff_t(h.payloadFrom), s.begin() + std::ptrdiff_t(h.payloadTo), scale, scale + 8);
  REQUIRE(at != s.begin() + std::ptrdiff_t(h.payloadTo));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // A NaN, and a finite scale whose world coordinates overflow (fuzz_decode found it).
  for (double bad : {nan, 1.28e307}) {
    std::vector<std::uint8_t> t = s;
    std::memcpy(&t[std::size_t(at - s.begin())], &bad, 8);
    recomputeCrc(t, h);
    for (bool bricks : {false, true}) {
      CAPTURE(bad, bricks);
      try {
        if (bricks)
          decodeSurfaceByBricks(t.data(), t.size());
        else
          decodeSurface(t.data(), t.size());
        FAIL("the transform was accepted");
      } catch (const FormatError& e) {
        CHECK(std::string(e.what()).find("grid transform maps the domain beyond") != std::string::npos);
      }
    }
  }
  header.transform.affine[0] = 1e40;
  CHECK_THROWS_AS(encodeStream(octree, header), std::invalid_argument);
  header.transform.affine[0] = nan;
  CHECK_THROWS_AS(encodeStream(octree, header), std::invalid_argument);
  header.transform.affine[0] = 1;
  header.iso = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(encodeStream(octree, header), std::invalid_argument);
}
