// Test support: an analytic sphere as an independent reference for what the
// CLI decodes. The input is a float32 raw volume of the exact signed distance
// r - |p - c| (inside above iso 0, voxel 1, index = world); a decoded mesh is
// compared with the sphere itself, not with another isoz decode.
//
// The bound on a decoded vertex's distance to the sphere, in voxels:
// - Placement (barycenter, the default for raw volumes): each edge crossing is
//   the root of the linear interpolation of f = |p - c| - r along a unit edge;
//   f is convex along a line with f'' <= 1 / |p - c| <= 1 / (r - 1) on an edge
//   that crosses, so the chord lies above f by at most g = 1 / (8 (r - 1)),
//   and at the crossing |f| <= g. The vertex is the mean of crossings in one
//   unit cell: f(mean) <= g by convexity, and the mean of points within g of
//   the sphere inside a cell (diameter sqrt(3)) is at most the sagitta
//   r - sqrt(r^2 - 3 / 4) plus g inside.
//   Crossings kept 1e-3 of an edge from its ends add 1e-3.
// - Quantisation (`--error E`, README): within E along the normal axis and
//   3 x 2.5 E along each tangent axis (the optimised tangent bins), so
//   |decoded - input| <= sqrt(E^2 + 2 (7.5 E)^2).
// - The written mesh rounds to float: |x| 2^-24 per coordinate.
// The RMS bound: the placement bound (as a largest) plus the RMS of an error
// uniform in its bin: the bins are 2 E (normal) and 5 E (tangent) wide, so
// 2 E / sqrt(12) and, with the optimised bins' excess (at most 1.5 x the
// uniform RMS on the tangent axes, source_distance.h), 1.5 x 5 E / sqrt(12).
// A whole-voxel shift moves the radial distance of most vertices by a good
// part of a voxel (RMS h / sqrt(3)): far past both bounds at small E.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoz::test {

struct AnalyticSphere {
  std::array<double, 3> c{19.3, 20.6, 18.8};
  double r = 12.3;
  int n = 40;  // samples per axis

  double distance(const std::array<double, 3>& p) const {
    return std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2])) - r;
  }
  std::string fileName() const {
    return "sphere_" + std::to_string(n) + "x" + std::to_string(n) + "x" + std::to_string(n) + "_float32le.raw";
  }
  // The raw volume (x fastest), little-endian float32 (the test hosts are).
  void writeRaw(const std::string& path) const {
    std::vector<float> f(std::size_t(n) * n * n);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          f[(std::size_t(z) * n + y) * n + x] = float(-distance({double(x), y + 0.0, z + 0.0}));
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(f.data()), std::streamsize(f.size() * 4));
  }
  double placementBound() const { return r - std::sqrt(r * r - 0.75) + 1 / (8 * (r - 1)) + 1e-3; }
  static double quantisationBound(double e) { return std::sqrt(e * e + 2 * (7.5 * e) * (7.5 * e)); }
  static double quantisationRms(double e) {
    const double n = 2 * e / std::sqrt(12.0), t = 1.5 * 5 * e / std::sqrt(12.0);
    return std::sqrt(n * n + 2 * t * t);
  }
  double rounding() const { return std::sqrt(3.0) * (n + 1) * std::ldexp(1.0, -24); }
};

// A UV sphere of `rings` x 2 `rings` quads (as triangles) inscribed in the
// sphere, as an ASCII OFF reference mesh; every point of the sphere is within
// inscribedGap() of it (a face's circumradius is below its diagonal d, and a
// cap of radius d on a sphere of radius r is d^2 / r deep at most).
inline void writeUvSphereOff(const AnalyticSphere& s, const std::string& path, int rings) {
  std::ofstream f(path);
  const int segments = 2 * rings;
  f << "OFF\n" << 2 + (rings - 1) * segments << " " << 2 * segments * (rings - 1) << " 0\n";
  f.precision(17);
  f << s.c[0] << " " << s.c[1] << " " << s.c[2] + s.r << "\n" << s.c[0] << " " << s.c[1] << " " << s.c[2] - s.r << "\n";
  const double pi = std::acos(-1.0);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double t = pi * i / rings, p = 2 * pi * j / segments;
      f << s.c[0] + s.r * std::sin(t) * std::cos(p) << " " << s.c[1] + s.r * std::sin(t) * std::sin(p) << " "
        << s.c[2] + s.r * std::cos(t) << "\n";
    }
  auto at = [&](int i, int j) { return 2 + (i - 1) * segments + (j % segments); };  // ring i in 1..rings-1
  for (int j = 0; j < segments; ++j) {
    f << "3 0 " << at(1, j) << " " << at(1, j + 1) << "\n";
    f << "3 1 " << at(rings - 1, j + 1) << " " << at(rings - 1, j) << "\n";
    for (int i = 1; i + 1 < rings; ++i) {
      f << "3 " << at(i, j) << " " << at(i + 1, j) << " " << at(i + 1, j + 1) << "\n";
      f << "3 " << at(i, j) << " " << at(i + 1, j + 1) << " " << at(i, j + 1) << "\n";
    }
  }
}
inline double inscribedGap(const AnalyticSphere& s, int rings) {
  const double d = std::sqrt(2.0) * std::acos(-1.0) * s.r / rings;  // a face's diagonal, at most
  return d * d / s.r;
}

// The vertices of an ASCII OFF file (what `isoz decode -o x.off` writes).
inline std::vector<std::array<double, 3>> readOffVertices(const std::string& path) {
  std::ifstream f(path);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  if (!(f >> magic >> nv >> nf >> ne) || magic != "OFF") throw std::runtime_error("not an OFF file: " + path);
  std::vector<std::array<double, 3>> v(nv);
  for (auto& p : v)
    if (!(f >> p[0] >> p[1] >> p[2])) throw std::runtime_error("short OFF file: " + path);
  return v;
}

struct RadialErrors {
  double max = 0, rms = 0;
};
inline RadialErrors radialErrors(const AnalyticSphere& s, const std::vector<std::array<double, 3>>& v) {
  RadialErrors e;
  double sum = 0;
  for (const auto& p : v) {
    const double d = std::fabs(s.distance(p));
    e.max = std::max(e.max, d);
    sum += d * d;
  }
  e.rms = v.empty() ? 0 : std::sqrt(sum / double(v.size()));
  return e;
}

}  // namespace isoz::test
