#include "isoz/core/sequence/zero_area_faces.h"

#include <cstdint>
#include <limits>

namespace isoz {
namespace {

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double length2(const Vec3& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; }

}  // namespace

bool onOneLine(const Vec3* p, std::size_t n) {
  if (n < 3) return true;
  std::size_t far = 0;
  double far2 = 0;
  for (std::size_t k = 1; k < n; ++k)
    if (const double d2 = length2(minus(p[k], p[0])); d2 > far2) far2 = d2, far = k;
  if (!(far2 > 0)) return true;  // one point
  const Vec3 d = minus(p[far], p[0]);
  for (std::size_t k = 1; k < n; ++k) {
    const Vec3 e = minus(p[k], p[0]);
    const Vec3 c{d[1] * e[2] - d[2] * e[1], d[2] * e[0] - d[0] * e[2], d[0] * e[1] - d[1] * e[0]};
    // |d x e| is twice the area of (p0, p_far, p_k); its longest edge is |d|.
    if (length2(c) > 16 * std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon() * far2 * far2)
      return false;
  }
  return true;
}

std::size_t zeroAreaFaces(const PolygonMesh& faces, const std::vector<Vec3>& decoded) {
  std::size_t count = 0;
  std::vector<Vec3> corner;
  for (std::size_t f = 0; f < faces.faceCount(); ++f) {
    const std::uint32_t* v = faces.face(f);
    const std::size_t k = faces.faceSize(f);
    corner.resize(k);
    for (std::size_t j = 0; j < k; ++j) corner[j] = v[j] < decoded.size() ? decoded[v[j]] : faces.positions[v[j]];
    count += onOneLine(corner.data(), k);
  }
  return count;
}

}  // namespace isoz
