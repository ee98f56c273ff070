// Zero-area faces of a candidate's decoded mesh (core/sequence/zero_area_faces.h):
// which faces count, and that the frame choice refuses a candidate that
// decodes to one where another does not.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/core/sequence/zero_area_faces.h"
#include "support/sphere_frames.h"

namespace isoz::test {

TEST_CASE("zero-area faces: points on one line, and only those, count", "[sequence][zero-area]") {
  // Points exactly on a line (as decoded vertices are where reference
  // tangents put them: equal coordinates): lattice-sized origins, small
  // integer directions, steps of 1/16, all exact in double.
  std::mt19937 rng{7};
  std::uniform_int_distribution<int> u(-300, 300), t(-3, 3), k(-32, 32);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 o{u(rng) + 0.5, double(u(rng)), u(rng) + 0.25}, d{double(t(rng)), double(t(rng)), double(t(rng))};
    Vec3 p[5];
    for (Vec3& q : p) {
      const double s = k(rng) / 16.0;
      q = {o[0] + s * d[0], o[1] + s * d[1], o[2] + s * d[2]};
    }
    INFO("trial " << trial);
    CHECK(onOneLine(p, 5));
    CHECK(onOneLine(p, 2));
    // One point a thousandth of a voxel off the line: a face with area.
    const Vec3 off{d[1] - d[2], d[2] - d[0], d[0] - d[1]};  // perpendicular to d
    const double l = std::sqrt(off[0] * off[0] + off[1] * off[1] + off[2] * off[2]);
    if (l < 0.1) continue;
    for (int a = 0; a < 3; ++a) p[trial % 5][std::size_t(a)] += 1e-3 * off[std::size_t(a)] / l;
    CHECK_FALSE(onOneLine(p, 5));
  }
  const Vec3 same[3] = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
  CHECK(onOneLine(same, 3));
  // The quad liquid frame 19 decoded to (lattice coordinates).
  const Vec3 quad[4] = {{264.5, 76.5, 56.0}, {265.679, 76.5, 56.0}, {265.1667, 76.5, 56.0}, {263.9357, 76.5, 56.0}};
  CHECK(onOneLine(quad, 4));
}

TEST_CASE("zero-area faces: the decoded vertices replace the first ones, the others keep theirs",
          "[sequence][zero-area]") {
  PolygonMesh m;
  for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}, Vec3{2, 2, 0}}) m.addVertex(p);
  m.addFace({0, 1, 2, 3});
  m.addFace({1, 4, 2});
  CHECK(zeroAreaFaces(m, {}) == 0);
  // Vertices 0-3 decoded onto the x axis: the quad has no area; the
  // triangle keeps vertex 4 at (2, 2, 0), off that line.
  const std::vector<Vec3> decoded{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {2, 0, 0}};
  CHECK(zeroAreaFaces(m, decoded) == 1);
  m.positions[4] = {5, 0, 0};
  CHECK(zeroAreaFaces(m, decoded) == 2);
}

TEST_CASE("zero-area faces: the frame choice refuses a candidate that decodes to one, where another has fewer",
          "[sequence][zero-area]") {
  const SignOctree octree = sphereOctree({31.3, 30.7, 32.2}, 12);
  const StreamHeader h;
  const EncodeOptions options;
  FrameTrials::Frame frame{octree, h, options, nullptr};
  frame.cost.bound = 0.25;
  FrameTrials trials(frame);
  auto candidate = [](const char* name, std::size_t bytes, std::size_t zeroArea, double largest = 0) {
    Distortion d;
    d.zeroAreaFaces = zeroArea;
    d.largest = largest;
    return Candidate{name, [bytes](FrameTrials&) { return std::optional<std::size_t>(bytes); },
                     [name](FrameTrials&) {
                       FrameCoding c;
                       c.name = name;
                       return c;
                     },
                     [d](FrameTrials&) { return std::optional<Distortion>(d); }};
  };
  auto chosen = [&](std::vector<Candidate> list) {
    std::vector<CandidateReport> report;
    const std::string name = chooseCoding(list, trials, &report).name;
    for (const CandidateReport& r : report) CHECK(r.refused == (r.name != name && r.distortion->zeroAreaFaces > 0));
    return name;
  };
  CHECK(chosen({candidate("cheap", 100, 2), candidate("dear", 120, 0)}) == "dear");
  CHECK(chosen({candidate("cheap", 100, 0), candidate("dear", 120, 0)}) == "cheap");
  // Where every candidate has one, the fewest win (one is always kept).
  CHECK(chosen({candidate("cheap", 100, 3), candidate("dear", 120, 1)}) == "dear");
  // The bound is weighed first: a candidate it refuses does not set the fewest.
  std::vector<CandidateReport> report;
  const FrameCoding c =
      chooseCoding({candidate("cheap", 100, 1), candidate("far", 90, 0, /*largest=*/9)}, trials, &report);
  CHECK(std::string(c.name) == "cheap");
  REQUIRE(report.size() == 2);
  CHECK(report[1].refused);
}

}  // namespace isoz::test
