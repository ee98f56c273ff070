// Meshes made in code for the winding-number and open-mesh tests: spheres
// (closed, with a cap cut off, inside out), single faces, soups, fans.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace isoz::test {

struct TestMesh {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  void append(const TestMesh& m) {
    const std::uint32_t base = std::uint32_t(points.size());
    points.insert(points.end(), m.points.begin(), m.points.end());
    for (auto t : m.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  void flip() {
    for (auto& t : triangles) std::swap(t[1], t[2]);
  }
  // As an ASCII OFF file.
  std::string off() const {
    std::string s = "OFF\n" + std::to_string(points.size()) + " " + std::to_string(triangles.size()) + " 0\n";
    for (auto& p : points) s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    for (auto& t : triangles)
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    return s;
  }
};

// Outward-oriented UV sphere with shared vertices (closed, manifold). Rings
// whose polar angle is below capAngle (radians from the +z pole) are left
// out: capAngle > 0 cuts a round hole of that angular radius.
inline TestMesh uvSphere(double radius, std::array<double, 3> centre, int rings, int segments, double capAngle = 0) {
  const double pi = 3.14159265358979323846;
  TestMesh m;
  // Vertex rows: row 0 is the north pole (or the hole's rim), row `rings` the south pole.
  int firstRing = 0;
  while (capAngle > 0 && firstRing < rings && pi * firstRing / rings < capAngle) ++firstRing;
  const bool open = firstRing > 0;
  auto at = [&](double theta, double phi) {
    return std::array<float, 3>{float(centre[0] + radius * std::sin(theta) * std::cos(phi)),
                                float(centre[1] + radius * std::sin(theta) * std::sin(phi)),
                                float(centre[2] + radius * std::cos(theta))};
  };
  std::uint32_t north = 0;
  if (!open) m.points.push_back(at(0, 0)), firstRing = 1;
  const std::uint32_t ringBase = std::uint32_t(m.points.size());
  for (int r = firstRing; r < rings; ++r)
    for (int s = 0; s < segments; ++s) m.points.push_back(at(pi * r / rings, 2 * pi * s / segments));
  const std::uint32_t south = std::uint32_t(m.points.size());
  m.points.push_back(at(pi, 0));
  const int rows = rings - firstRing;
  auto v = [&](int row, int s) { return ringBase + std::uint32_t(row * segments + (s % segments)); };
  if (!open)
    for (int s = 0; s < segments; ++s) m.triangles.push_back({north, v(0, s), v(0, s + 1)});
  for (int row = 0; row + 1 < rows; ++row)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({v(row, s), v(row + 1, s), v(row + 1, s + 1)});
      m.triangles.push_back({v(row, s), v(row + 1, s + 1), v(row, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.triangles.push_back({v(rows - 1, s), south, v(rows - 1, s + 1)});
  return m;
}

// One triangle in the plane z = 0.
inline TestMesh singleFace() {
  TestMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.3f, 0.9f, 0}};
  m.triangles = {{0, 1, 2}};
  return m;
}

}  // namespace isoz::test
