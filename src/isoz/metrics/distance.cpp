// isoz::surfaceDistance: mesh checks, Metro-style sampling, TBB-parallel
// closest-point queries and the statistics (see isoz/distance.h).
#include "isoz/distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/metrics/closest_point.h"
#include "isoz/metrics/triangle_index.h"

namespace isoz {
namespace {

using metrics::Triangle;
using metrics::TriangleIndex;
using Edge = std::array<std::uint32_t, 2>;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("isoz::surfaceDistance: " + what); }

// ---------------------------------------------------------------------------
// Deterministic random numbers: a counter-based hash (splitmix64's finalizer),
// so every triangle's samples depend only on (seed, stream, index), never on
// the thread schedule.

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double unit(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return double(mix(mix(seed ^ mix(stream)) + index) >> 11) * 0x1p-53;
}
enum Stream : std::uint64_t { kFaceOffset = 1, kFaceJitterX, kFaceJitterY, kEdgeOffset, kEdgeJitter };

// Roberts' R2 sequence (plastic number g): a 2-D Kronecker sequence with good
// stratification for every prefix length.
constexpr double kPlastic = 1.32471795724474602596;
constexpr double kAlpha1 = 1 / kPlastic;
constexpr double kAlpha2 = 1 / (kPlastic * kPlastic);
double frac(double x) { return x - std::floor(x); }

// Systematic sampling: item i of a list with cumulative measure cum (cum[0] = 0)
// gets floor or ceil of scale × its measure; the counts add up to scale × total.
std::size_t systematicCount(const std::vector<double>& cum, std::size_t i, double scale, double offset) {
  const double hi = std::floor(cum[i + 1] * scale + offset), lo = std::floor(cum[i] * scale + offset);
  return hi > lo ? std::size_t(hi - lo) : 0;
}

// ---------------------------------------------------------------------------
// A mesh as the distance sees it: its triangles, their cumulative area, the
// vertices and unique edges they use, with cumulative edge length. A face of
// no area is kept as what it is, a segment or a point: its triangles (of no
// area, so no face samples) are in the list, so its vertices and edges are
// sampled and its points are found by the closest-point queries.

struct Prepared {
  const std::vector<Vec3>* positions = nullptr;
  std::vector<Triangle> triangles;
  std::vector<double> cumArea{0};
  std::vector<std::uint32_t> vertices;
  std::vector<Edge> edges;
  std::vector<double> cumLength{0};
  Vec3 lo{}, hi{};
  MeshSummary summary;
};

Prepared prepare(const PolygonMesh& mesh, const char* name, const DistanceOptions& options) {
  const std::string who = std::string("mesh ") + name;
  const auto& fs = mesh.faceStart;
  if (fs.empty() || fs.front() != 0 || fs.back() != mesh.faceVertices.size())
    fail(who + ": faceStart must start at 0 and end at faceVertices.size()");
  for (std::size_t f = 0; f + 1 < fs.size(); ++f)
    if (fs[f + 1] < fs[f]) fail(who + ": faceStart is not non-decreasing at face " + std::to_string(f));
  if (mesh.faceCount() == 0) fail(who + " is empty (no faces)");
  const std::size_t nv = mesh.positions.size();
  std::vector<char> referenced(nv, 0);
  for (std::size_t i = 0; i < mesh.faceVertices.size(); ++i) {
    const std::uint32_t v = mesh.faceVertices[i];
    if (v >= nv)
      fail(who + ": vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " vertices)");
    referenced[v] = 1;
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (referenced[v] && !(std::isfinite(mesh.positions[v][0]) && std::isfinite(mesh.positions[v][1]) &&
                           std::isfinite(mesh.positions[v][2])))
      fail(who + ": vertex " + std::to_string(v) + " has a non-finite coordinate");

  Prepared out;
  out.positions = &mesh.positions;
  const auto& P = mesh.positions;
  // triangulated() turns a face of n >= 3 vertices into n - 2 consecutive
  // triangles and skips smaller ones; walk both in step.
  const PolygonMesh tri = triangulated(mesh);
  std::size_t t = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::size_t n = mesh.faceSize(f);
    std::size_t kept = 0;
    const std::size_t first = t;
    for (std::size_t k = 0; n >= 3 && k < n - 2; ++k, ++t) {
      const std::uint32_t* v = tri.face(t);
      const Vec3 &a = P[v[0]], &b = P[v[1]], &c = P[v[2]];
      const Vec3 n2 = metrics::cross(metrics::sub(b, a), metrics::sub(c, a));
      const double twice = std::sqrt(metrics::dot(n2, n2));
      const double longest2 = std::max({metrics::distance2(a, b), metrics::distance2(b, c), metrics::distance2(c, a)});
      // Zero area up to rounding: height / longest edge below ~4 ulps.
      if (!(twice > 4 * std::numeric_limits<double>::epsilon() * longest2)) continue;
      out.triangles.push_back({v[0], v[1], v[2]});
      out.cumArea.push_back(out.cumArea.back() + 0.5 * twice);
      ++kept;
      ++out.summary.triangles;
    }
    if (kept == 0) {
      if (options.dropDegenerateFaces) {
        ++out.summary.droppedFaces;
        continue;
      }
      // A segment or a point: its triangles, or (fewer than 3 vertices) one
      // triangle repeating its last vertex; none for a face of no vertex.
      const std::uint32_t* v = mesh.face(f);
      if (n >= 3)
        for (std::size_t k = first; k < t; ++k)
          out.triangles.push_back({tri.face(k)[0], tri.face(k)[1], tri.face(k)[2]});
      else if (n > 0)
        out.triangles.push_back({v[0], v[n - 1], v[n - 1]});
      for (std::size_t k = out.cumArea.size(); k <= out.triangles.size(); ++k)
        out.cumArea.push_back(out.cumArea.back());
      ++out.summary.zeroAreaFaces;
    }
    ++out.summary.faces;
  }
  if (out.summary.triangles == 0) fail(who + " has no face with positive area");
  out.summary.area = out.cumArea.back();

  std::vector<char> used(nv, 0);
  std::vector<std::uint64_t> keys;
  keys.reserve(out.triangles.size() * 3);
  for (const Triangle& tr : out.triangles)
    for (int k = 0; k < 3; ++k) {
      used[tr[k]] = 1;
      const std::uint32_t u = tr[k], w = tr[(k + 1) % 3];
      keys.push_back(std::uint64_t(std::min(u, w)) << 32 | std::max(u, w));
    }
  out.lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  out.hi = {-out.lo[0], -out.lo[1], -out.lo[2]};
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) {
      out.vertices.push_back(std::uint32_t(v));
      for (int k = 0; k < 3; ++k) out.lo[k] = std::min(out.lo[k], P[v][k]), out.hi[k] = std::max(out.hi[k], P[v][k]);
    }
  out.summary.diagonal = std::sqrt(metrics::distance2(out.lo, out.hi));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  out.edges.reserve(keys.size());
  out.cumLength.reserve(keys.size() + 1);
  for (std::uint64_t key : keys) {
    const Edge e{std::uint32_t(key >> 32), std::uint32_t(key)};
    out.edges.push_back(e);
    out.cumLength.push_back(out.cumLength.back() + std::sqrt(metrics::distance2(P[e[0]], P[e[1]])));
  }
  return out;
}

// ---------------------------------------------------------------------------
// One direction: sample `from`, query `to`.

struct Accumulator {
  double sum = 0, sum2 = 0;  // face samples only
  double min = std::numeric_limits<double>::infinity(), max = 0;
  std::size_t vertex = 0, edge = 0, face = 0;

  void add(double d) {
    min = std::min(min, d);
    max = std::max(max, d);
  }
  void merge(const Accumulator& o) {
    sum += o.sum, sum2 += o.sum2;
    min = std::min(min, o.min), max = std::max(max, o.max);
    vertex += o.vertex, edge += o.edge, face += o.face;
  }
};

// Runs body(item, accumulator, query) over [0, count) in fixed blocks, each
// with its own accumulator and closest-point hint chain, then merges the
// blocks in order: the result does not depend on the thread schedule.
template <class Body>
Accumulator forBlocks(std::size_t count, std::size_t block, const TriangleIndex& index, Body body) {
  const std::size_t blocks = (count + block - 1) / block;
  std::vector<Accumulator> acc(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      Vec3 hint{};
      bool haveHint = false;
      auto query = [&](const Vec3& q) {
        const TriangleIndex::Hit h = index.closest(q, haveHint ? &hint : nullptr);
        hint = h.point;
        haveHint = true;
        return std::sqrt(h.distance2);
      };
      const std::size_t end = std::min(count, (b + 1) * block);
      for (std::size_t i = b * block; i < end; ++i) body(i, acc[b], query);
    }
  });
  Accumulator total;
  for (const Accumulator& a : acc) total.merge(a);
  return total;
}

Accumulator measure(const Prepared& from, const TriangleIndex& to, std::size_t budget, const DistanceOptions& o) {
  const std::vector<Vec3>& P = *from.positions;
  const std::size_t nVertex = o.vertexSamples ? from.vertices.size() : 0;
  const std::size_t nEdge = o.edgeSamples ? budget / 5 : 0;
  const std::size_t nFace =
      std::max(budget > nVertex + nEdge ? budget - nVertex - nEdge : 0, std::max<std::size_t>(1, budget / 2));
  Accumulator total;

  if (nVertex) {
    total.merge(forBlocks(nVertex, 1024, to, [&](std::size_t i, Accumulator& acc, auto& query) {
      acc.add(query(P[from.vertices[i]]));
      ++acc.vertex;
    }));
  }
  if (nEdge) {
    const double scale = double(nEdge) / from.cumLength.back();
    const double offset = unit(o.seed, kEdgeOffset, 0);
    total.merge(forBlocks(from.edges.size(), 512, to, [&](std::size_t e, Accumulator& acc, auto& query) {
      const std::size_t n = systematicCount(from.cumLength, e, scale, offset);
      if (!n) return;
      const Vec3& a = P[from.edges[e][0]];
      const Vec3 d = metrics::sub(P[from.edges[e][1]], a);
      const double jitter = unit(o.seed, kEdgeJitter, e);
      for (std::size_t k = 0; k < n; ++k) acc.add(query(metrics::madd(a, (double(k) + jitter) / double(n), d)));
      acc.edge += n;
    }));
  }
  {
    const double scale = double(nFace) / from.cumArea.back();
    const double offset = unit(o.seed, kFaceOffset, 0);
    total.merge(forBlocks(from.triangles.size(), 256, to, [&](std::size_t t, Accumulator& acc, auto& query) {
      const std::size_t n = systematicCount(from.cumArea, t, scale, offset);
      if (!n) return;
      const Triangle& tr = from.triangles[t];
      const Vec3 &a = P[tr[0]], &b = P[tr[1]], &c = P[tr[2]];
      const double ox = unit(o.seed, kFaceJitterX, t), oy = unit(o.seed, kFaceJitterY, t);
      for (std::size_t k = 0; k < n; ++k) {
        // Uniform on the triangle: (x, y) in the unit square, square-root warp.
        const double x = frac(ox + double(k) * kAlpha1), y = frac(oy + double(k) * kAlpha2);
        const double s = std::sqrt(x), wb = s * (1 - y), wc = s * y, wa = 1 - s;
        const Vec3 q{wa * a[0] + wb * b[0] + wc * c[0], wa * a[1] + wb * b[1] + wc * c[1],
                     wa * a[2] + wb * b[2] + wc * c[2]};
        const double dist = query(q);
        acc.add(dist);
        acc.sum += dist;
        acc.sum2 += dist * dist;
      }
      acc.face += n;
    }));
  }
  return total;
}

DistanceStats toStats(const Accumulator& a) {
  DistanceStats s;
  s.vertexSamples = a.vertex;
  s.edgeSamples = a.edge;
  s.faceSamples = a.face;
  s.samples = a.vertex + a.edge + a.face;
  s.min = s.samples ? a.min : 0;
  s.max = a.max;
  s.mean = a.face ? a.sum / double(a.face) : 0;
  s.rms = a.face ? std::sqrt(a.sum2 / double(a.face)) : 0;
  return s;
}

void setRelative(DistanceStats& s, double diagonal) {
  s.mean_e4 = s.mean / diagonal * 1e4;
  s.rms_e4 = s.rms / diagonal * 1e4;
  s.max_e4 = s.max / diagonal * 1e4;
}

}  // namespace

DistanceReport surfaceDistance(const PolygonMesh& meshA, const PolygonMesh& meshB, const DistanceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.samples == 0 && !(std::isfinite(options.samplesPerTriangle) && options.samplesPerTriangle > 0))
    fail("DistanceOptions::samplesPerTriangle must be positive");
  if (options.diagonal == DistanceOptions::Diagonal::Explicit &&
      !(std::isfinite(options.explicitDiagonal) && options.explicitDiagonal > 0))
    fail("DistanceOptions::explicitDiagonal must be positive with Diagonal::Explicit");

  const Prepared A = prepare(meshA, "A", options), B = prepare(meshB, "B", options);

  DistanceReport report;
  report.a = A.summary;
  report.b = B.summary;
  Vec3 lo, hi, origin;
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min(A.lo[k], B.lo[k]);
    hi[k] = std::max(A.hi[k], B.hi[k]);
    origin[k] = 0.5 * (lo[k] + hi[k]);
  }
  const double extent = 0.5 * std::sqrt(metrics::distance2(lo, hi));
  switch (options.diagonal) {
    case DistanceOptions::Diagonal::B:
      report.diagonal = B.summary.diagonal;
      break;
    case DistanceOptions::Diagonal::A:
      report.diagonal = A.summary.diagonal;
      break;
    case DistanceOptions::Diagonal::Union:
      report.diagonal = 2 * extent;
      break;
    case DistanceOptions::Diagonal::Explicit:
      report.diagonal = options.explicitDiagonal;
      break;
  }

  std::size_t budget = options.samples;
  if (budget == 0) {
    const double n = std::ceil(options.samplesPerTriangle * double(std::max(A.summary.triangles, B.summary.triangles)));
    if (!(n < 1e15)) fail("DistanceOptions::samplesPerTriangle is too large");
    budget = std::max<std::size_t>(1, std::size_t(n));
  }

  const TriangleIndex indexA(*A.positions, A.triangles, origin, extent);
  const TriangleIndex indexB(*B.positions, B.triangles, origin, extent);
  report.aToB = toStats(measure(A, indexB, budget, options));
  report.bToA = toStats(measure(B, indexA, budget, options));

  DistanceStats& s = report.symmetric;
  const DistanceStats &ab = report.aToB, &ba = report.bToA;
  s.min = std::min(ab.min, ba.min);
  s.mean = std::max(ab.mean, ba.mean);
  s.rms = std::max(ab.rms, ba.rms);
  s.max = std::max(ab.max, ba.max);
  s.samples = ab.samples + ba.samples;
  s.vertexSamples = ab.vertexSamples + ba.vertexSamples;
  s.edgeSamples = ab.edgeSamples + ba.edgeSamples;
  s.faceSamples = ab.faceSamples + ba.faceSamples;
  for (DistanceStats* d : {&report.aToB, &report.bToA, &report.symmetric}) setRelative(*d, report.diagonal);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace isoz
