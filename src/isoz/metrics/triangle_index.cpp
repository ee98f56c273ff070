#include "isoz/metrics/triangle_index.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "isoz/metrics/closest_point.h"

namespace isoz::metrics {
namespace {

struct Query {
  const std::vector<Vec3>* positions;
  const std::vector<Triangle>* triangles;
  Vec3 q;
  double best2;
  Vec3 bestPoint;
  std::uint32_t bestTriangle;
  float margin;
};

// The BVH is in float: the query sphere's radius is the best exact distance
// so far, rounded up and widened by a margin that covers the float rounding of
// the vertices, of the query point and of the box tests (all well below
// 1e-6 × extent), so no triangle that could be closer is culled.
inline float searchRadius(double distance, float margin) { return float(distance * (1 + 1e-6)) + margin; }

bool pointQueryCallback(RTCPointQueryFunctionArguments* args) {
  Query& s = *static_cast<Query*>(args->userPtr);
  const Triangle& t = (*s.triangles)[args->primID];
  const std::vector<Vec3>& p = *s.positions;
  const Vec3 c = closestPointOnTriangle(s.q, p[t[0]], p[t[1]], p[t[2]]);
  const double d2 = distance2(s.q, c);
  if (!(d2 < s.best2)) return false;
  s.best2 = d2;
  s.bestPoint = c;
  s.bestTriangle = args->primID;
  // Only ever shrink the radius (growing it is undefined behaviour in Embree).
  const float r = searchRadius(std::sqrt(d2), s.margin);
  if (r < args->query->radius) {
    args->query->radius = r;
    return true;
  }
  return false;
}

void onEmbreeError(void* userPtr, RTCError, const char* message) {
  auto* text = static_cast<std::string*>(userPtr);
  if (text->empty() && message) *text = message;
}

}  // namespace

struct TriangleIndex::Impl {
  const std::vector<Vec3>* positions = nullptr;
  const std::vector<Triangle>* triangles = nullptr;
  Vec3 origin{};
  float margin = 0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) {
    const RTCError e = device ? rtcGetDeviceError(device) : RTC_ERROR_UNKNOWN;
    if (e != RTC_ERROR_NONE || !error.empty())
      throw std::runtime_error(std::string("isoz::surfaceDistance: Embree ") + what + " failed" +
                               (error.empty() ? std::string() : ": " + error));
  }
};

TriangleIndex::TriangleIndex(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles,
                             const Vec3& origin, double extent)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.positions = &positions;
  m.triangles = &triangles;
  m.origin = origin;
  m.margin = float(1e-6 * extent) + std::numeric_limits<float>::min();
  if (triangles.empty()) throw std::invalid_argument("isoz::surfaceDistance: no triangles to index");
  if (triangles.size() > std::size_t(std::numeric_limits<unsigned>::max()))
    throw std::invalid_argument("isoz::surfaceDistance: too many triangles");

  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("isoz::surfaceDistance: cannot create an Embree device");
  rtcSetDeviceErrorFunction(m.device, onEmbreeError, &m.error);
  m.scene = rtcNewScene(m.device);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  if (!v || !idx) {
    rtcReleaseGeometry(g);
    m.check("buffer allocation");
  }
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = float(positions[i][k] - origin[k]);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = triangles[i][k];
  rtcCommitGeometry(g);
  rtcAttachGeometry(m.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(m.scene);
  m.check("BVH build");
}

TriangleIndex::~TriangleIndex() = default;

TriangleIndex::Hit TriangleIndex::closest(const Vec3& q, const Vec3* hint) const {
  const Impl& m = *impl_;
  Query s{m.positions, m.triangles, q, std::numeric_limits<double>::infinity(), q, 0, m.margin};
  RTCPointQuery pq;
  pq.x = float(q[0] - m.origin[0]);
  pq.y = float(q[1] - m.origin[1]);
  pq.z = float(q[2] - m.origin[2]);
  pq.time = 0;
  pq.radius = hint ? searchRadius(std::sqrt(distance2(q, *hint)), m.margin) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(m.scene, &pq, &context, pointQueryCallback, &s);
  if (!(s.best2 < std::numeric_limits<double>::infinity()) && hint) {
    // Cannot happen with a hint on the surface; stay correct regardless.
    pq.radius = std::numeric_limits<float>::infinity();
    rtcInitPointQueryContext(&context);
    rtcPointQuery(m.scene, &pq, &context, pointQueryCallback, &s);
  }
  return {s.bestPoint, s.best2, s.bestTriangle};
}

}  // namespace isoz::metrics
