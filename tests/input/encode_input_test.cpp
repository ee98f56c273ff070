// encodeInput and InputSequenceEncoder (encode.h), the one pipeline of the
// command line and Python: their brick-split, low-memory path writes the
// bytes of the plain one (the whole octree, then its vertices, then
// encodeStream), and options are checked before any work.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/encode.h"

using namespace isoz;

namespace {

// Two overlapping balls, a signed distance sampled on n^3 points; `shift`
// moves the first (the frames of a sequence).
std::vector<float> twoBalls(int n, double shift = 0) {
  std::vector<float> v(std::size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double a = std::sqrt((x - 15 - shift) * (x - 15 - shift) + (y - 17) * (y - 17) + (z - 16) * (z - 16)) - 9;
        const double b =
            std::sqrt((x - 24) * (x - 24) + (y - 21 - 0.5 * shift) * (y - 21 - 0.5 * shift) + (z - 20) * (z - 20)) -
            5.5;
        v[(std::size_t(z) * n + y) * n + x] = float(std::min(a, b) + 0.2 * std::sin(0.7 * x + shift));
      }
  return v;
}

InputGrid load(const std::vector<float>& samples, int n) {
  VolumeView view;
  view.data = samples.data();
  view.dims = {n, n, n};
  view.type = SampleType::F32;
  InputOptions o;
  o.iso = 0;
  o.inside = Inside::Below;
  return loadVolume(view, o, "balls");
}

// The plain path: the whole octree, its vertices placed from the samples, one encodeStream.
std::vector<std::uint8_t> plainEncode(const InputGrid& in, const InputEncodeOptions& o, StreamStats* stats) {
  BuiltOctree built = buildOctree(in);
  if (!o.geometry) return encodeStream(built.octree, built.header, o.codec, stats);
  const std::vector<Vec3> positions =
      placeVertices(in, built.octree, surfaceVertices(built.octree), o.placement ? *o.placement : defaultPlacement(in));
  return encodeStream(built.octree, built.header, o.codec, stats, &positions);
}

}  // namespace

TEST_CASE("encodeInput writes the plain path's bytes, and says what it wrote", "[input][encode]") {
  const int n = 40;
  const std::vector<float> samples = twoBalls(n);
  struct Case {
    const char* name;
    int brickLevel;
    bool geometry;
    double error;
    std::optional<Placement> placement;
  };
  for (const Case& c : {Case{"default", -1, true, 0, {}}, Case{"one brick", 0, true, 0, {}},
                        Case{"bricks below level 2, qef", 2, true, 0, Placement::Qef},
                        Case{"--error 0.05", 1, true, 0.05, {}}, Case{"--no-geometry", 2, false, 0, {}}}) {
    INFO(c.name);
    InputEncodeOptions o;
    o.codec.brickLevel = c.brickLevel;
    o.codec.normalError = c.error;
    o.geometry = c.geometry;
    o.placement = c.placement;
    const InputGrid reference = load(samples, n);
    StreamStats plainStats;
    const std::vector<std::uint8_t> plain = plainEncode(reference, o, &plainStats);

    InputGrid in = load(samples, n);
    const EncodedInput out = encodeInput(in, o);
    CHECK(out.bytes == plain);
    CHECK(out.stats.totalBytes == plain.size());
    CHECK(out.stats.geometryChunkBytes == plainStats.geometryChunkBytes);
    CHECK_FALSE(in.grid);  // the samples were released
    const BuiltOctree built = buildOctree(reference);
    CHECK(out.header.domain == built.octree.domain());
    CHECK(out.meshVertices == meshVertexCount(built.octree));
    CHECK(out.surfaceCells == built.octree.surfaceCellCount());
    CHECK(out.placement.has_value() == c.geometry);
    // What a decoder makes of it: the input's octree.
    CHECK(decodeStream(out.bytes.data(), out.bytes.size()).octree == built.octree);
  }
}

TEST_CASE("encodeInput checks the options before it touches the input", "[input][encode]") {
  const int n = 24;
  const std::vector<float> samples = twoBalls(n);
  InputGrid in = load(samples, n);
  InputEncodeOptions o;
  o.codec.normalError = 0.05;
  o.geometry = false;
  CHECK_THROWS_WITH(encodeInput(in, o), "--error needs geometry: it cannot go with --no-geometry");
  CHECK(in.grid);  // untouched
  o.geometry = true;
  o.given.bins = true;
  CHECK_THROWS_WITH(encodeInput(in, o),
                    "--error chooses the bins: give either --error or --bins-tangent/--bins-normal");
  o.given.bins = false;
  o.codec.binsTangent = 1;
  CHECK_THROWS_AS(encodeInput(in, o), std::invalid_argument);
  CHECK_THROWS_AS(InputSequenceEncoder(3, o), std::invalid_argument);
  CHECK(in.grid);
}

TEST_CASE("InputSequenceEncoder writes the sequence of the plain path's frames", "[input][encode][sequence]") {
  const int n = 40;
  InputEncodeOptions o;
  SequenceOptions so;
  so.keyInterval = 3;
  InputSequenceEncoder pipeline(5, o, so);
  SequenceEncoder plain(5, o.codec, so);
  for (int f = 0; f < 5; ++f) {
    const std::vector<float> samples = twoBalls(n, 0.8 * f);
    InputGrid in = load(samples, n);
    const InputGrid reference = load(samples, n);
    const InputSequenceEncoder::Frame frame = pipeline.add(in, /*countVertices=*/true);
    BuiltOctree built = buildOctree(reference);
    const std::vector<Vec3> positions =
        placeVertices(reference, built.octree, surfaceVertices(built.octree), defaultPlacement(reference));
    CHECK(frame.meshVertices == meshVertexCount(built.octree));
    const SequenceFrameStats s = plain.add(std::move(built.octree), built.header, &positions);
    CHECK(frame.stats.key == s.key);
    CHECK(std::string(frame.stats.coding) == s.coding);
    CHECK_FALSE(in.grid);
  }
  CHECK(pipeline.bytes() == plain.bytes());
}
