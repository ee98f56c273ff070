// Time sequences: every frame decodes to exactly its input, in any order,
// inter frames are smaller than the same frames coded alone, and a damaged
// sequence is refused (or, cut, decodes up to the cut) without a crash.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/reference/vertex_reference.h"
#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/quantisation_bound.h"
#include "support/shapes.h"

namespace isoz::test {
namespace {

// Frame f of a shape moving slowly: a torus sliding along x and growing,
// with a sphere that drifts towards it (so a component meets another).
InsideFn movingShape(int f) {
  const InsideFn t = torus(26 + 0.3 * f, 32, 30, 14 + 0.1 * f, 5);
  const InsideFn s = sphere(40, 40 - 0.4 * f, 36, 7);
  return [=](int x, int y, int z) { return t(x, y, z) || s(x, y, z); };
}

// An octree whose domain starts at `origin` in index space: `inside` is in
// index coordinates, so frames with different domains show the same shape.
SignOctree octreeAt(int levels, std::array<std::int32_t, 3> origin, InsideFn inside) {
  Domain d;
  d.levels = levels;
  d.origin = origin;
  ImplicitSignSource src(levels,
                         [=](int x, int y, int z) { return inside(x + origin[0], y + origin[1], z + origin[2]); });
  return buildSignOctree(d, src.surfaceCells(), src);
}

struct Frames {
  std::vector<SignOctree> octrees;
  std::vector<std::vector<Vec3>> positions;  // the encoder's vertex positions
};

Frames makeFrames(int count, bool moveDomain) {
  Frames out;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (int f = 0; f < count; ++f) {
    const std::array<std::int32_t, 3> origin =
        moveDomain ? std::array<std::int32_t, 3>{f - 3, -2 * f, 1} : std::array<std::int32_t, 3>{0, 0, 0};
    out.octrees.push_back(octreeAt(6, origin, movingShape(f)));
    std::vector<Vec3> p;
    for (const SurfaceVertex& v : surfaceVertices(out.octrees.back())) {
      (void)v;
      p.push_back({0, 0, 0});
    }
    out.positions.push_back(std::move(p));
  }
  return out;
}

// Vertex positions near the predicted ones (what decodeStream gives without
// residuals), moved by up to `amplitude` cells along each axis.
std::vector<Vec3> jittered(const SignOctree& octree, std::uint32_t seed, double amplitude = 0.3) {
  StreamHeader h;
  const std::vector<std::uint8_t> plain = encodeStream(octree, h);
  std::vector<Vec3> p = decodeStream(plain.data(), plain.size()).vertexPositions;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-amplitude, amplitude);
  for (Vec3& v : p)
    for (double& c : v) c += off(rng);
  return p;
}

std::vector<std::uint8_t> encodeFrames(const Frames& frames, int keyInterval, bool geometry,
                                       std::vector<SequenceFrameStats>* stats = nullptr,
                                       std::vector<std::vector<Vec3>>* decoded = nullptr, bool motion = false,
                                       bool keepCheaper = true, bool geometryReference = true,
                                       const EncodeOptions& options = {}, bool referenceTangents = false) {
  SequenceOptions so;
  so.clampedTangents = false;  // 3.1-3.3's placement, which these tests pin (3.4's: clamped_tangents_test.cpp)
  so.keyInterval = keyInterval;
  so.motion = motion;
  so.keepCheaper = keepCheaper;
  so.geometryReference = geometryReference;
  // The tests above the reference tangents' own (at the end) are about the
  // tangent bins of format 3.0's inter frames.
  so.referenceTangents = referenceTangents;
  so.smoothMotion = false;  // format 3.2's field has its own tests (smooth_motion_sequence_test.cpp)
  SequenceEncoder enc(std::uint32_t(frames.octrees.size()), options, so);
  for (std::size_t f = 0; f < frames.octrees.size(); ++f) {
    StreamHeader h;
    h.gridName = "frame";
    std::vector<Vec3> d;
    const SequenceFrameStats s = enc.add(frames.octrees[f], h, geometry ? &frames.positions[f] : nullptr, &d);
    if (stats) stats->push_back(s);
    if (decoded) decoded->push_back(d);
  }
  return enc.bytes();
}

// Every residual in its nearest bin: then switches that change only the
// contexts keep every vertex (the default rate-distortion optimised tangent
// bins follow the models, which they change).
EncodeOptions nearestBins() {
  EncodeOptions o;
  o.rdoTangent = 0;
  return o;
}

Frames framesWithGeometry(int count, bool moveDomain) {
  Frames fr = makeFrames(count, moveDomain);
  for (std::size_t f = 0; f < fr.octrees.size(); ++f) fr.positions[f] = jittered(fr.octrees[f], std::uint32_t(f));
  return fr;
}

// Vertex positions that follow a smooth field fixed in index space (the
// predicted positions moved by it): where the surface stays, its vertices
// stay, as a simulation's do.
Frames framesWithSmoothGeometry(int count) {
  Frames fr = makeFrames(count, false);
  for (std::size_t f = 0; f < fr.octrees.size(); ++f) {
    StreamHeader h;
    const std::vector<std::uint8_t> plain = encodeStream(fr.octrees[f], h);
    fr.positions[f] = decodeStream(plain.data(), plain.size()).vertexPositions;
    for (Vec3& v : fr.positions[f]) {
      const Vec3 p = v;
      v[0] += 0.3 * std::sin(0.35 * p[1] + 0.2 * p[2]);
      v[1] += 0.3 * std::sin(0.3 * p[2] + 0.25 * p[0]);
      v[2] += 0.3 * std::sin(0.4 * p[0] + 0.15 * p[1]);
    }
  }
  return fr;
}

// Two frames of one shape, the second translated by `shift`, with vertices
// off their predictions by a smooth field that moves with the shape.
Frames translatedWithGeometry(const std::array<int, 3>& shift) {
  const InsideFn shape = movingShape(0);
  Frames fr;
  for (int f = 0; f < 2; ++f) {
    const std::array<int, 3> s = {f * shift[0], f * shift[1], f * shift[2]};
    fr.octrees.push_back(
        octreeAt(6, {0, 0, 0}, [=](int x, int y, int z) { return shape(x - s[0], y - s[1], z - s[2]); }));
    StreamHeader h;
    const std::vector<std::uint8_t> plain = encodeStream(fr.octrees.back(), h);
    std::vector<Vec3> p = decodeStream(plain.data(), plain.size()).vertexPositions;
    for (Vec3& v : p) {
      const Vec3 q{v[0] - s[0], v[1] - s[1], v[2] - s[2]};  // where this point of the shape was in frame 0
      v[0] += 0.3 * std::sin(0.35 * q[1] + 0.2 * q[2]);
      v[1] += 0.3 * std::sin(0.3 * q[2] + 0.25 * q[0]);
      v[2] += 0.3 * std::sin(0.4 * q[0] + 0.15 * q[1]);
    }
    fr.positions.push_back(std::move(p));
  }
  return fr;
}

// The quantiser's bound (support/quantisation_bound.h) on |decoded - input|
// of each frame's vertices, lattice units.
std::vector<double> inputBounds(const Frames& fr, const EncodeOptions& o = {}) {
  std::vector<double> out;
  for (std::size_t f = 0; f < fr.octrees.size(); ++f)
    out.push_back(quantisationBound(residualReach(fr.octrees[f], fr.positions[f]), o));
  return out;
}

// Frame k's decoded vertices against the frame's INPUT positions.
void checkAgainstInput(const Frames& fr, std::size_t k, const std::vector<Vec3>& decoded, double bound) {
  REQUIRE(decoded.size() == fr.positions[k].size());
  const double largest = largestDistance(decoded, fr.positions[k]);
  INFO("frame " << k << ": decoded vertices at most " << largest << " from the input (bound " << bound << ")");
  CHECK(largest <= bound);
}

}  // namespace

TEST_CASE("every frame of a sequence decodes to its input, in any order", "[sequence]") {
  for (bool moveDomain : {false, true})
    for (int keyInterval : {1, 3, 100})
      for (bool motion : {false, true})
        for (bool keepCheaper : {false, true})
          for (bool geometryReference : {true, false}) {
            if ((motion || !keepCheaper || !geometryReference) && keyInterval != 3) continue;
            INFO("domain moves: " << moveDomain << ", key interval " << keyInterval << ", motion " << motion
                                  << ", keep the cheaper " << keepCheaper << ", geometry reference "
                                  << geometryReference);
            const Frames fr = framesWithGeometry(5, moveDomain);
            const std::vector<double> bounds = inputBounds(fr);
            std::vector<SequenceFrameStats> stats;
            std::vector<std::vector<Vec3>> decodedPositions;
            const std::vector<std::uint8_t> bytes =
                encodeFrames(fr, keyInterval, true, &stats, &decodedPositions, motion, keepCheaper, geometryReference);
            std::vector<std::size_t> keyOf(stats.size());
            for (std::size_t f = 0; f < stats.size(); ++f) {
              if (f % std::size_t(keyInterval) == 0 || !keepCheaper)
                CHECK(stats[f].key == (f % std::size_t(keyInterval) == 0));
              keyOf[f] = stats[f].key ? f : keyOf[f - 1];
            }

            SequenceDecoder dec(bytes.data(), bytes.size());
            REQUIRE(dec.frameCount() == 5);
            // In order, then backwards, then skipping: the same frames.
            for (std::size_t k : {0, 1, 2, 3, 4, 4, 3, 1, 4, 0, 2}) {
              INFO("frame " << k);
              const DecodedSurface& s = dec.frame(k);
              CHECK(s.decoded.complete);
              CHECK(s.decoded.octree == fr.octrees[k]);
              CHECK(s.decoded.header.features.interFrame == !stats[k].key);
              CHECK(s.decoded.vertexPositions == decodedPositions[k]);
              checkAgainstInput(fr, k, s.decoded.vertexPositions, bounds[k]);
              CHECK(dec.keyFrameOf(k) == keyOf[k]);
              CHECK((dec.container().frames[k].motionLength > 0) == (motion && !stats[k].key));
              // (Keeping the cheaper may also code an inter frame's vertices as a key frame's.)
              CHECK(s.decoded.header.features.geometryReference == stats[k].geometryReference);
              if (!geometryReference || stats[k].key) CHECK_FALSE(stats[k].geometryReference);
              if (geometryReference && !keepCheaper) CHECK(stats[k].geometryReference == !stats[k].key);
            }
          }
}

TEST_CASE("a frame kept alone, or with key-frame geometry, is referred to with its own decoded vertices",
          "[sequence]") {
  // Frame 1 (random signs) is unlike frame 0, so coding its vertices against
  // frame 0's costs more than coding them as a key frame's (the frame goes
  // alone, or keeps the inter octree with key-frame geometry); their rate-
  // distortion optimised tangent bins then differ from those of the coding
  // against frame 0 (the models differ), and frame 2 must refer to the
  // vertices of the coding that was kept.
  Frames fr;
  const std::vector<InsideFn> shapes = {randomSigns(1, 0.5, 32), randomSigns(2, 0.5, 32), randomSigns(2, 0.5, 32)};
  // Frame 2 repeats frame 1, vertices too: it codes them against frame 1's.
  for (std::size_t f = 0; f < shapes.size(); ++f) {
    fr.octrees.push_back(octreeAt(5, {0, 0, 0}, shapes[f]));
    fr.positions.push_back(jittered(fr.octrees.back(), std::uint32_t(f == 2 ? 11 : 10 + f)));
  }
  std::vector<SequenceFrameStats> stats;
  std::vector<std::vector<Vec3>> decodedPositions;
  const std::vector<std::uint8_t> bytes = encodeFrames(fr, 100, true, &stats, &decodedPositions, false, true, true);
  REQUIRE_FALSE(stats[1].geometryReference);  // alone or key-frame geometry, though not on the key interval
  REQUIRE(stats[2].geometryReference);
  SequenceDecoder dec(bytes.data(), bytes.size());
  const std::vector<double> bounds = inputBounds(fr);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("frame " << k);
    CHECK(dec.frame(k).decoded.vertexPositions == decodedPositions[k]);
    checkAgainstInput(fr, k, dec.frame(k).decoded.vertexPositions, bounds[k]);
  }
  // The inter coding of frame 1 would have decoded elsewhere: what the check above is about.
  std::vector<std::vector<Vec3>> interPositions;
  encodeFrames(fr, 100, true, nullptr, &interPositions, false, false, true);
  CHECK(interPositions[1] != decodedPositions[1]);
}

TEST_CASE("block motion: found for a translated shape, and coded losslessly", "[sequence]") {
  const InsideFn shape = movingShape(0);
  const std::array<int, 3> shift = {5, -3, 2};
  const SignOctree before = octreeAt(6, {0, 0, 0}, shape);
  const SignOctree after =
      octreeAt(6, {0, 0, 0}, [&](int x, int y, int z) { return shape(x - shift[0], y - shift[1], z - shift[2]); });
  const MotionField m = estimateMotion(after, SignReference(before), 3);
  // The reference's point p - shift is the current frame's p.
  std::size_t blocks = 0, right = 0;
  const std::array<int, 3> want = {-shift[0], -shift[1], -shift[2]};
  for (const OctreeCell& c : after.level(6).cells()) {
    if (c.homogeneous()) continue;
    ++blocks;
    right += m.at(keyX(c.key), keyY(c.key), keyZ(c.key)) == want;
  }
  INFO(right << " of " << blocks << " surface cells see the shift");
  CHECK(right * 4 >= blocks * 3);
  const std::vector<std::uint8_t> bytes = encodeMotion(m);
  CHECK(decodeMotion(bytes.data(), bytes.size(), after.domain()) == m);
  // With it, the shifted frame costs less than coded alone.
  StreamHeader h;
  StreamStats alone, inter;
  encodeStream(after, h, {}, &alone);
  const SignReference ref(before, &m);
  EncodeOptions o;
  o.inter.signs = &ref;
  const std::vector<std::uint8_t> stream = encodeStream(after, h, o, &inter);
  INFO("alone " << alone.totalBytes << " B, inter " << inter.totalBytes << " + " << bytes.size() << " B of motion");
  CHECK(inter.totalBytes + bytes.size() < alone.totalBytes);
  DecodeOptions d;
  d.inter.signs = &ref;
  CHECK(decodeStream(stream.data(), stream.size(), d).octree == after);
  // Garbage motion is refused, never a crash.
  for (std::size_t n = 0; n < 64; ++n) {
    std::vector<std::uint8_t> junk(n, std::uint8_t(0xA7 + n));
    if (!junk.empty()) junk[0] = std::uint8_t(n % 8);
    try {
      decodeMotion(junk.data(), junk.size(), after.domain());
    } catch (const FormatError&) {}
  }
}

TEST_CASE("inter frames of a slow motion cost less than the same frames coded alone", "[sequence]") {
  const Frames fr = makeFrames(8, false);
  std::vector<SequenceFrameStats> intra, inter;
  encodeFrames(fr, 1, false, &intra);
  encodeFrames(fr, 100, false, &inter, nullptr, false, /*keepCheaper=*/false);
  std::size_t intraBytes = 0, interBytes = 0;
  for (std::size_t f = 1; f < fr.octrees.size(); ++f) {
    intraBytes += intra[f].stream.signBytes() + intra[f].stream.leafBytes();
    interBytes += inter[f].stream.signBytes() + inter[f].stream.leafBytes();
  }
  INFO("octree bytes of frames 1..7: intra " << intraBytes << ", inter " << interBytes);
  CHECK(interBytes < intraBytes * 92 / 100);
  // Frame 0 is a key frame either way: the same bytes.
  CHECK(inter[0].stream.totalBytes == intra[0].stream.totalBytes);
}

TEST_CASE("referenced vertices' tangent bins are optimised by rate and distortion, as intra ones are", "[sequence]") {
  // Where the surface stays, a bin next to the nearest may be the
  // reference's, and cost far less: the default encoder takes it when that
  // saves more bits than its error costs (EncodeOptions::rdoTangent).
  const Frames fr = framesWithSmoothGeometry(8);
  std::vector<SequenceFrameStats> nearest, optimised;
  std::vector<std::vector<Vec3>> nearestPositions, optimisedPositions;
  encodeFrames(fr, 100, true, &nearest, &nearestPositions, false, false, true, nearestBins());
  const std::vector<std::uint8_t> bytes =
      encodeFrames(fr, 100, true, &optimised, &optimisedPositions, false, false, true);
  std::size_t nearestBytes = 0, optimisedBytes = 0, moved = 0;
  for (std::size_t f = 1; f < fr.octrees.size(); ++f) {
    REQUIRE(optimised[f].geometryReference);
    nearestBytes += nearest[f].stream.geometryChunkBytes;
    optimisedBytes += optimised[f].stream.geometryChunkBytes;
    REQUIRE(optimisedPositions[f].size() == nearestPositions[f].size());
    // One tangent bin at most from the nearest, along one or both tangent
    // axes: a bin is at most 2 rmax / Bt wide (support/quantisation_bound.h).
    const double rmax = residualReach(fr.octrees[f], fr.positions[f]);
    const double oneBin = std::sqrt(2.0) * 2 * rmax / EncodeOptions{}.binsTangent * (1 + 1e-6);
    double largest = 0;
    for (std::size_t i = 0; i < nearestPositions[f].size(); ++i) {
      const double d = distance(optimisedPositions[f][i], nearestPositions[f][i]);
      moved += d > 0;
      largest = std::max(largest, d);
    }
    INFO("frame " << f << ": optimised bins at most " << largest << " from the nearest (one bin: " << oneBin << ")");
    CHECK(largest <= oneBin);
  }
  INFO("geometry bytes of frames 1..7: nearest bins " << nearestBytes << ", optimised " << optimisedBytes << "; "
                                                      << moved << " vertices moved");
  CHECK(optimisedBytes < nearestBytes * 95 / 100);
  CHECK(moved > 0);
  SequenceDecoder dec(bytes.data(), bytes.size());
  const std::vector<double> bounds = inputBounds(fr), nearestBounds = inputBounds(fr, nearestBins());
  for (std::size_t k = 0; k < fr.octrees.size(); ++k) {
    CHECK(dec.frame(k).decoded.vertexPositions == optimisedPositions[k]);
    checkAgainstInput(fr, k, dec.frame(k).decoded.vertexPositions, bounds[k]);
    checkAgainstInput(fr, k, nearestPositions[k], nearestBounds[k]);
  }
}

TEST_CASE("inter frames' geometry costs less against the previous frame's vertices", "[sequence]") {
  const Frames fr = framesWithSmoothGeometry(8);
  std::vector<SequenceFrameStats> plain, predicted;
  std::vector<std::vector<Vec3>> plainPositions, predictedPositions;
  encodeFrames(fr, 100, true, &plain, &plainPositions, false, false, /*geometryReference=*/false, nearestBins());
  const std::vector<std::uint8_t> bytes = encodeFrames(fr, 100, true, &predicted, &predictedPositions, false, false,
                                                       /*geometryReference=*/true, nearestBins());
  std::size_t plainBytes = 0, predictedBytes = 0;
  for (std::size_t f = 1; f < fr.octrees.size(); ++f) {
    plainBytes += plain[f].stream.geometryChunkBytes;
    predictedBytes += predicted[f].stream.geometryChunkBytes;
    // Only the contexts differ: the same quantised positions.
    CHECK(plainPositions[f] == predictedPositions[f]);
  }
  INFO("geometry bytes of frames 1..7: coded as in a key frame " << plainBytes << ", predicted " << predictedBytes);
  CHECK(predictedBytes < plainBytes * 90 / 100);
  SequenceDecoder dec(bytes.data(), bytes.size());
  const std::vector<double> bounds = inputBounds(fr, nearestBins());
  for (std::size_t k = 0; k < fr.octrees.size(); ++k) {
    CHECK(dec.frame(k).decoded.vertexPositions == predictedPositions[k]);
    checkAgainstInput(fr, k, dec.frame(k).decoded.vertexPositions, bounds[k]);
  }
}

TEST_CASE("the moved reference's grid27 is its sign() at each of the 27 points, across blocks and edges",
          "[sequence]") {
  // Random block motion (small blocks, so grids straddle 2 to 8 of them, and
  // displacements that carry points over the domain's edge) on a frame whose
  // domain is not at the index origin.
  const SignOctree frame = octreeAt(6, {3, -2, 1}, movingShape(2));
  std::mt19937 rng(11);
  MotionField m = MotionField::forDomain(frame.domain(), 2);
  std::uniform_int_distribution<int> v(-9, 9);
  for (auto& d : m.vectors) d = {std::int8_t(v(rng)), std::int8_t(v(rng)), std::int8_t(v(rng))};
  const SignReference ref(frame, &m);
  std::uniform_int_distribution<int> at(-6, 70), mask(0, (1 << 27) - 1);
  std::size_t compared = 0, inside = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::int64_t h = std::int64_t(1) << (trial % 4);
    const std::int64_t x = at(rng), y = at(rng), z = at(rng);
    const std::uint32_t points = trial % 3 ? std::uint32_t(mask(rng)) : (1u << 27) - 1;
    std::uint8_t out[27];
    std::fill(out, out + 27, std::uint8_t(7));
    ref.grid27(x, y, z, h, out, points);
    for (int i = 0; i < 27; ++i) {
      const int want = points >> i & 1 ? ref.sign(x + i % 3 * h, y + i / 3 % 3 * h, z + i / 9 * h) : 7;
      if (out[i] != want) FAIL("point " << i << " of the grid at (" << x << ", " << y << ", " << z << ") step " << h);
      ++compared;
      inside += want == 1;
    }
  }
  CHECK(compared == 4000 * 27);
  CHECK(inside > 1000);  // the grids meet the shape, not only empty space
}

TEST_CASE("the vertex reference moves with the block motion", "[sequence]") {
  const Frames fr = translatedWithGeometry({5, -3, 2});
  std::vector<SequenceFrameStats> still, moved;
  std::vector<std::vector<Vec3>> stillPositions, movedPositions;
  encodeFrames(fr, 100, true, &still, &stillPositions, /*motion=*/false, false, true, nearestBins());
  const std::vector<std::uint8_t> bytes =
      encodeFrames(fr, 100, true, &moved, &movedPositions, /*motion=*/true, false, true, nearestBins());
  INFO("frame 1 geometry: reference at the same point "
       << still[1].stream.geometryChunkBytes << " B, moved by the motion " << moved[1].stream.geometryChunkBytes
       << " B");
  CHECK(moved[1].stream.geometryChunkBytes * 100 < still[1].stream.geometryChunkBytes * 25);
  CHECK(stillPositions[1] == movedPositions[1]);
  SequenceDecoder dec(bytes.data(), bytes.size());
  CHECK(dec.frame(1).decoded.vertexPositions == movedPositions[1]);
  checkAgainstInput(fr, 1, dec.frame(1).decoded.vertexPositions, inputBounds(fr, nearestBins())[1]);
}

TEST_CASE("the references answer alike in dense bits and in a sparse grid: every point, across blocks and edges",
          "[sequence][reference]") {
  // A frame of 64^3 away from the index origin, with motion blocks of 8 (the
  // displacements random, some pushing points past the frame's domain), asked
  // at every point of a box larger than the domain.
  const SignOctree frame = octreeAt(6, {3, -5, 2}, movingShape(4));
  MotionField motion = MotionField::forDomain(frame.domain(), 3);
  std::mt19937 rng(5);
  for (auto& v : motion.vectors)
    for (auto& c : v) c = std::int8_t(int(rng() % 15) - 7);
  const MotionField* none = nullptr;
  const MotionField* moved = &motion;
  for (const MotionField* m : {none, moved}) {
    const SignReference dense(frame, m), sparse(frame, m, LatticeBits::Layout::Sparse);
    const std::int64_t lo[3] = {3 - 4, -5 - 4, 2 - 4};
    for (std::int64_t z = lo[2]; z < lo[2] + 72; ++z)
      for (std::int64_t y = lo[1]; y < lo[1] + 72; ++y)
        for (std::int64_t x = lo[0]; x < lo[0] + 72; ++x) {
          CAPTURE(x, y, z);
          REQUIRE(dense.sign(x, y, z) == sparse.sign(x, y, z));
        }
    int straddling = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const std::int64_t h = std::int64_t(1) << (rng() % 4);
      const std::int64_t p[3] = {lo[0] + std::int64_t(rng() % 72), lo[1] + std::int64_t(rng() % 72),
                                 lo[2] + std::int64_t(rng() % 72)};
      const std::uint32_t points = trial % 2 ? (1u << 27) - 1 : std::uint32_t(rng()) & ((1u << 27) - 1);
      std::uint8_t a[27], b[27], one[27];
      std::fill(a, a + 27, 9), std::fill(b, b + 27, 9);
      dense.grid27(p[0], p[1], p[2], h, a, points);
      sparse.grid27(p[0], p[1], p[2], h, b, points);
      if (m && motion.block(p[0], p[1], p[2]) != motion.block(p[0] + 2 * h, p[1] + 2 * h, p[2] + 2 * h)) ++straddling;
      for (int i = 0; i < 27; ++i) {
        CAPTURE(trial, p[0], p[1], p[2], h, i);
        REQUIRE(a[i] == b[i]);
        one[i] = std::uint8_t(dense.sign(p[0] + (i % 3) * h, p[1] + (i / 3 % 3) * h, p[2] + (i / 9) * h));
        REQUIRE(a[i] == ((points >> i) & 1 ? one[i] : 9));
      }
    }
    if (m) CHECK(straddling > 1000);
  }

  // The vertex reference: the same vertices in each unit cell, and the same
  // neighbourhoods, at every cell of a box larger than the domain.
  const std::vector<SurfaceVertex> vertices = surfaceVertices(frame);
  REQUIRE(vertices.size() > 100);
  const std::vector<Vec3> positions = jittered(frame, 3);
  const VertexReference dense(frame, vertices, positions),
      sparse(frame, vertices, positions, LatticeBits::Layout::Sparse);
  std::size_t found = 0;
  for (std::int64_t z = -1; z < 68; ++z)
    for (std::int64_t y = -7; y < 62; ++y)
      for (std::int64_t x = 1; x < 70; ++x) {
        CAPTURE(x, y, z);
        std::size_t fa = 0, fb = 0;
        const int na = dense.cellVertices(x, y, z, &fa), nb = sparse.cellVertices(x, y, z, &fb);
        REQUIRE(na == nb);
        if (na > 0) REQUIRE(fa == fb);
        found += std::size_t(na);
        REQUIRE(dense.neighbourhood(x, y, z) == sparse.neighbourhood(x, y, z));
      }
  CHECK(found == vertices.size());
}

TEST_CASE("an inter frame does not decode without its sequence", "[sequence]") {
  const Frames fr = makeFrames(2, false);
  const std::vector<std::uint8_t> bytes = encodeFrames(fr, 100, false, nullptr, nullptr, false, false);
  const ParsedSequence p = parseSequence(bytes.data(), bytes.size());
  REQUIRE(p.frames.size() == 2);
  REQUIRE(p.frames[1].kind == FrameKind::Inter);
  const std::uint8_t* inter = bytes.data() + p.frames[1].offset;
  CHECK(inter[4] == kFormatMajor);
  try {
    decodeStream(inter, p.frames[1].length);
    FAIL("an inter frame decoded alone");
  } catch (const FormatError& e) {
    CHECK(std::string(e.what()).find("inter frame of a sequence") != std::string::npos);
  }
  // A key frame is an ordinary stream.
  CHECK(decodeStream(bytes.data() + p.frames[0].offset, p.frames[0].length).octree == fr.octrees[0]);

  // With geometry coded against the previous frame's vertices (bit 6 of the
  // contexts byte), the octree reference alone is not enough.
  const Frames g = framesWithGeometry(2, false);
  const std::vector<std::uint8_t> withGeometry =
      encodeFrames(g, 100, true, nullptr, nullptr, false, false, true, nearestBins());
  const ParsedSequence q = parseSequence(withGeometry.data(), withGeometry.size());
  REQUIRE(q.frames.size() == 2);
  const std::uint8_t* second = withGeometry.data() + q.frames[1].offset;
  CHECK(second[4] == kFormatMajor);
  const Decoded first = decodeStream(withGeometry.data() + q.frames[0].offset, q.frames[0].length);
  const SignReference ref(first.octree);
  DecodeOptions o;
  o.inter.signs = &ref;
  try {
    decodeStream(second, q.frames[1].length, o);
    FAIL("an inter frame decoded without the previous frame's vertices");
  } catch (const FormatError& e) {
    CHECK(std::string(e.what()).find("previous frame's vertices") != std::string::npos);
  }
  const VertexReference vertices(first.octree, first.vertices, first.vertexPositions);
  o.inter.vertices = &vertices;
  CHECK(decodeStream(second, q.frames[1].length, o).octree == g.octrees[1]);
}

TEST_CASE("a cut sequence decodes up to the cut, and a damaged one is refused", "[sequence]") {
  const Frames fr = framesWithGeometry(4, false);
  const std::vector<std::uint8_t> bytes = encodeFrames(fr, 100, true, nullptr, nullptr, false, false);
  const ParsedSequence whole = parseSequence(bytes.data(), bytes.size());
  REQUIRE(whole.frames.size() == 4);

  SECTION("cut") {
    const std::size_t cuts[] = {whole.frames[2].offset + whole.frames[2].length / 2, whole.frames[3].offset - 2,
                                bytes.size() - 1};
    for (std::size_t cut : cuts) {
      INFO("cut at byte " << cut << " of " << bytes.size());
      CHECK_THROWS_AS(SequenceDecoder(bytes.data(), cut), FormatError);
      DecodeOptions o;
      o.allowPrefix = true;
      SequenceDecoder dec(bytes.data(), cut, o);
      CHECK(dec.container().truncated);
      for (std::size_t k = 0; k + 1 < dec.frameCount(); ++k) CHECK(dec.frame(k).decoded.octree == fr.octrees[k]);
      const DecodedSurface& last = dec.frame(dec.frameCount() - 1);
      if (dec.container().frames.back().complete()) CHECK(last.decoded.complete);
      // Watertight: every edge of the mesh has exactly two polygons.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
      for (std::size_t p = 0; p < last.mesh.faceCount(); ++p) {
        const std::uint32_t* poly = last.mesh.face(p);
        const std::size_t n = last.mesh.faceSize(p);
        for (std::size_t i = 0; i < n; ++i) {
          std::uint32_t a = poly[i], b = poly[(i + 1) % n];
          if (a > b) std::swap(a, b);
          ++edges[{a, b}];
        }
      }
      for (const auto& e : edges) REQUIRE(e.second == 2);
    }
  }

  SECTION("bytes flipped all over the file: refused, never a crash") {
    constexpr std::size_t kStride = 53;  // a spread of the file's bytes (each flip decodes up to 4 frames)
    std::size_t refused = 0;
    for (std::size_t i = 0; i < bytes.size(); i += kStride) {
      std::vector<std::uint8_t> bad = bytes;
      bad[i] ^= 0x5A;
      try {
        SequenceDecoder dec(bad.data(), bad.size());
        for (std::size_t k = 0; k < dec.frameCount(); ++k) dec.frame(k);
      } catch (const FormatError&) { ++refused; }
    }
    // Every byte is covered by a CRC (framing, or the frame's own stream).
    CHECK(refused == (bytes.size() + kStride - 1) / kStride);
  }

  SECTION("a key frame marked inter, and an inter frame marked key") {
    for (std::size_t f : {std::size_t(1), std::size_t(0)}) {
      std::vector<std::uint8_t> bad = bytes;
      bad[whole.frames[f].recordOffset] ^= 1;
      CHECK_THROWS_AS(SequenceDecoder(bad.data(), bad.size()).frame(3), FormatError);
    }
  }
}

TEST_CASE(
    "an inter frame is kept as the smallest of three codings: against the previous vertices, with key-frame geometry, "
    "or alone",
    "[sequence]") {
  // Frame 1's vertices at their predicted positions after a frame 0 jittered
  // at random: the previous frame's vertices are noise to frame 1's sharp
  // intra contexts (only mixing weights learnt from nothing), while the
  // octree moves little. (With vertices jittered anew in every frame, the
  // rate-distortion optimised tangent bins of referenced vertices make the
  // vertex reference the smallest.)
  Frames fr = framesWithGeometry(3, false);
  fr.positions[1] = jittered(fr.octrees[1], 1, 0.0);
  const std::vector<double> bounds = inputBounds(fr);
  auto sizes = [&](int keyInterval, bool keepCheaper, bool geometryReference, std::vector<SequenceFrameStats>& stats) {
    std::vector<std::vector<Vec3>> decoded;
    const std::vector<std::uint8_t> bytes =
        encodeFrames(fr, keyInterval, true, &stats, &decoded, false, keepCheaper, geometryReference);
    SequenceDecoder dec(bytes.data(), bytes.size());
    for (std::size_t k = 0; k < fr.octrees.size(); ++k) {
      CHECK(dec.frame(k).decoded.vertexPositions == decoded[k]);
      checkAgainstInput(fr, k, dec.frame(k).decoded.vertexPositions, bounds[k]);
    }
    std::vector<std::size_t> out;
    for (const SequenceFrameStats& s : stats) out.push_back(s.stream.totalBytes + s.motionBytes);
    return out;
  };
  std::vector<SequenceFrameStats> chosen, againstVertices, keyGeometry, alone;
  const std::vector<std::size_t> c = sizes(100, true, true, chosen);
  const std::vector<std::size_t> a = sizes(100, false, true, againstVertices);
  const std::vector<std::size_t> g = sizes(100, false, false, keyGeometry);
  const std::vector<std::size_t> k = sizes(1, true, true, alone);
  // Frame 1 follows the same frame 0 in every run.
  CAPTURE(c[1], a[1], g[1], k[1]);
  CHECK(c[1] == std::min({a[1], g[1], k[1]}));
  CHECK(againstVertices[1].geometryReference);
  CHECK_FALSE(keyGeometry[1].geometryReference);
  // Here the key-frame geometry wins: an inter frame without the vertex reference.
  CHECK(g[1] < a[1]);
  CHECK(g[1] < k[1]);
  CHECK_FALSE(chosen[1].key);
  CHECK_FALSE(chosen[1].geometryReference);
}

// The candidates of a frame (frame_candidates.h): the size each states,
// some derived from the streams coded before it, is the size its coding
// has; and the frame takes the first of the fewest bytes.
TEST_CASE("sequence: each candidate's stated size is its coding's, and the frame takes the smallest",
          "[sequence][candidates]") {
  const Frames fr = framesWithSmoothGeometry(2);
  for (bool referToVertices : {true, false}) {
    for (bool withGeometry : {true, false}) {
      if (referToVertices && !withGeometry) continue;
      INFO("vertex reference " << referToVertices << ", geometry " << withGeometry);
      const EncodeOptions options;
      StreamHeader h;
      std::vector<Vec3> decoded0;
      encodeStream(fr.octrees[0], h, options, nullptr, &fr.positions[0], &decoded0);
      const SignReference signs(fr.octrees[0]);
      const VertexReference vertices(fr.octrees[0], surfaceVertices(fr.octrees[0]), decoded0);
      FrameTrials::Frame frame{fr.octrees[1], h, options, withGeometry ? &fr.positions[1] : nullptr};
      frame.wantDecoded = true;
      frame.signs = &signs;
      frame.vertices = referToVertices ? &vertices : nullptr;
      frame.motionBytes = 7;  // any: inter candidates count it, intra ones do not
      const std::vector<Candidate> candidates = frameCandidates(frame, /*keepCheaper=*/true);
      REQUIRE(candidates.size() == (referToVertices ? 3u : 2u));
      std::size_t smallest = std::size_t(-1);
      for (const Candidate& c : candidates) {
        INFO(c.name);
        FrameTrials stated(frame), coded(frame);
        const std::optional<std::size_t> bytes = c.bytes(stated);
        REQUIRE(bytes);
        const FrameCoding coding = c.code(coded);
        CHECK(std::string(coding.name) == c.name);
        CHECK(*bytes == coding.stream.size() + (coding.key ? 0 : frame.motionBytes));
        CHECK(coding.stats.totalBytes == coding.stream.size());
        if (withGeometry) CHECK(coding.decoded.size() == fr.positions[1].size());
        smallest = std::min(smallest, *bytes);
      }
      FrameTrials trials(frame);
      const FrameCoding chosen = chooseCoding(candidates, trials);
      CHECK(chosen.stream.size() + (chosen.key ? 0 : frame.motionBytes) == smallest);
    }
  }
}

TEST_CASE("sequence: the choice takes the first candidate of fewest bytes and codes only it",
          "[sequence][candidates]") {
  const SignOctree octree = octreeAt(4, {0, 0, 0}, sphere(8, 8, 8, 5));
  const StreamHeader h;
  const EncodeOptions options;
  FrameTrials trials(FrameTrials::Frame{octree, h, options, nullptr});
  std::vector<std::string> coded;
  auto candidate = [&](const char* name, std::optional<std::size_t> bytes) {
    return Candidate{name, [bytes](FrameTrials&) { return bytes; },
                     [&coded, name](FrameTrials&) {
                       coded.push_back(name);
                       FrameCoding c;
                       c.name = name;
                       return c;
                     }};
  };
  CHECK(std::string(
            chooseCoding({candidate("a", 9), candidate("b", 5), candidate("c", 5), candidate("d", 7)}, trials).name) ==
        "b");
  CHECK(std::string(chooseCoding({candidate("none", std::nullopt), candidate("e", 100)}, trials).name) == "e");
  CHECK(coded == std::vector<std::string>{"b", "e"});
  CHECK_THROWS_AS(chooseCoding({candidate("none", std::nullopt)}, trials), std::logic_error);
  // A key frame has one way: alone.
  const std::vector<Candidate> key = frameCandidates(trials.frame(), true);
  REQUIRE(key.size() == 1);
  CHECK(std::string(key[0].name) == "intra");
}

TEST_CASE("sequence: the stats name the coding each frame took", "[sequence][candidates]") {
  const Frames fr = framesWithSmoothGeometry(6);
  for (bool keepCheaper : {true, false}) {
    std::vector<SequenceFrameStats> stats;
    encodeFrames(fr, 3, true, &stats, nullptr, true, keepCheaper);
    for (std::size_t k = 0; k < stats.size(); ++k) {
      INFO("frame " << k << ", keepCheaper " << keepCheaper);
      const std::string coding = stats[k].coding;
      CHECK(stats[k].key == (coding == "intra"));
      if (k % 3 == 0) CHECK(coding == "intra");
      CHECK(stats[k].geometryReference == (coding == "inter"));
      if (!keepCheaper && k % 3 != 0) CHECK(coding == "inter");
    }
  }
}

}  // namespace isoz::test

namespace isoz::test {
namespace {

// A sphere of radius 12 moving 0.4 voxel a frame along (1, 0.5, 0.25), its
// vertices on the exact sphere (the predicted positions, jittered by up to
// 0.3 voxel as a fitted vertex lies anywhere along the surface in its cell,
// projected onto it): the distance of a decoded vertex to the input surface
// is then known exactly, whatever its tangent position.
struct MovingSphere {
  static Vec3 centre(int f) { return {31.3 + 0.4 * f, 30.7 + 0.2 * f, 32.2 + 0.1 * f}; }
  static constexpr double kRadius = 12;
  static Frames frames(int count) {
    Frames fr;
    for (int f = 0; f < count; ++f) {
      const Vec3 c = centre(f);
      fr.octrees.push_back(octreeAt(6, {0, 0, 0}, sphere(c[0], c[1], c[2], kRadius)));
      StreamHeader h;
      const std::vector<std::uint8_t> plain = encodeStream(fr.octrees.back(), h);
      std::vector<Vec3> p = decodeStream(plain.data(), plain.size()).vertexPositions;
      std::mt19937 rng{std::uint32_t(f)};
      std::uniform_real_distribution<double> off(-0.3, 0.3);
      for (Vec3& v : p) {
        for (double& x : v) x += off(rng);
        const Vec3 d{v[0] - c[0], v[1] - c[1], v[2] - c[2]};
        const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int a = 0; a < 3; ++a) v[a] = c[a] + d[a] * kRadius / n;
      }
      fr.positions.push_back(std::move(p));
    }
    return fr;
  }
  // The largest distance of frame f's vertices to its sphere.
  static double offSurface(int f, const std::vector<Vec3>& vertices) {
    const Vec3 c = centre(f);
    double largest = 0;
    for (const Vec3& v : vertices) {
      const double d =
          std::sqrt((v[0] - c[0]) * (v[0] - c[0]) + (v[1] - c[1]) * (v[1] - c[1]) + (v[2] - c[2]) * (v[2] - c[2]));
      largest = std::max(largest, std::fabs(d - kRadius));
    }
    return largest;
  }
};

}  // namespace

TEST_CASE(
    "reference tangents: inter frames code no tangent bins for referenced vertices, stay on the surface, "
    "and decode to the encoder's vertices",
    "[sequence]") {
  const int count = 6;
  const Frames fr = MovingSphere::frames(count);
  EncodeOptions o;
  o.normalError = 0.05;  // normal bins 0.1 voxel wide; tangent bins 0.25
  std::vector<SequenceFrameStats> plainStats, stats;
  std::vector<std::vector<Vec3>> plainDecoded, decoded;
  encodeFrames(fr, 100, true, &plainStats, &plainDecoded, true, false, true, o, /*referenceTangents=*/false);
  const std::vector<std::uint8_t> bytes =
      encodeFrames(fr, 100, true, &stats, &decoded, true, false, true, o, /*referenceTangents=*/true);
  SequenceDecoder dec(bytes.data(), bytes.size());
  std::size_t plainGeometry = 0, geometry = 0;
  for (int f = 0; f < count; ++f) {
    INFO("frame " << f);
    const DecodedSurface& s = dec.frame(std::size_t(f));
    // Exact topology, and the decoder places every vertex where the encoder did.
    CHECK(s.decoded.octree == fr.octrees[std::size_t(f)]);
    REQUIRE(s.decoded.vertexPositions.size() == decoded[std::size_t(f)].size());
    CHECK(largestDistance(s.decoded.vertexPositions, decoded[std::size_t(f)]) == 0.0);
    CHECK(s.decoded.header.features.referenceTangents == (f > 0));
    CHECK(int(s.decoded.header.versionMinor) == (f > 0 ? 1 : 0));  // a key frame keeps 3.0's bytes
    // On the sphere: the normal bin's half width, plus the plane's sag over
    // the tangent offset (under 1.5 voxels: 1.5^2 / (2 R) < 0.1). Coding the
    // vertex's own normal coordinate at the reference's tangents instead
    // (no plane fit) puts vertices ~0.3 voxel off.
    const double off = MovingSphere::offSurface(f, s.decoded.vertexPositions);
    const double plainOff = MovingSphere::offSurface(f, plainDecoded[std::size_t(f)]);
    INFO("largest distance to the sphere " << off << " voxel (with tangent bins " << plainOff << ")");
    CHECK(off <= 0.05 + 0.1);
    if (f > 0) {
      plainGeometry += plainStats[std::size_t(f)].stream.geometryChunkBytes;
      geometry += stats[std::size_t(f)].stream.geometryChunkBytes;
    }
  }
  // No tangent bins for most vertices: far fewer geometry bytes.
  INFO("inter geometry " << geometry << " B, with tangent bins " << plainGeometry << " B");
  CHECK(double(geometry) < 0.8 * double(plainGeometry));
}

}  // namespace isoz::test

namespace isoz::test {

TEST_CASE("SequenceOptions::validate: the one rule of each option, in the caller's words", "[sequence][options]") {
  auto refusal = [](const SequenceOptions& o, const SequenceOptions::Names& names = SequenceOptions::Names{}) {
    try {
      o.validate(names);
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string();
  };
  SequenceOptions o;
  CHECK(refusal(o) == "");
  for (int k : {1, 30, 1 << 30}) {
    o.keyInterval = k;
    CHECK(refusal(o) == "");
  }
  o.keyInterval = 0;
  CHECK(refusal(o) == "--key-interval must be at least 1 (got 0)");
  CHECK(refusal(o, {"key_interval", "motion_block"}) == "key_interval must be at least 1 (got 0)");
  // SequenceEncoder refuses with the same line before any frame.
  std::string refused;
  try {
    SequenceEncoder enc(2, EncodeOptions{}, o);
  } catch (const std::invalid_argument& e) { refused = e.what(); }
  CHECK(refused == "--key-interval must be at least 1 (got 0)");
  o.keyInterval = 30;
  for (int b : {-1, 0, 4, 20}) {
    o.motionBlockLog2 = b;
    CHECK(refusal(o) == "");
  }
  o.motionBlockLog2 = 21;
  CHECK(refusal(o) == "--motion-block must be -1 (about 16 voxels) or 0..20 (got 21)");
  o.motionBlockLog2 = -2;
  CHECK(refusal(o) == "--motion-block must be -1 (about 16 voxels) or 0..20 (got -2)");
}

}  // namespace isoz::test
