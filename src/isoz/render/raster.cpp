// The z-buffered triangle rasteriser behind renderMesh.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "isoz/render/render.h"

namespace isoz::render {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}

struct Target {
  int w, h;
  std::vector<float> depth;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint8_t> covered;
};

void rasterTriangle(Target& t, const Vec3& a, const Vec3& b, const Vec3& c, Rgb color) {
  // Signed doubled area; either orientation is drawn (two-sided).
  const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  if (!(std::fabs(area) > 1e-12)) return;
  const double inv = 1.0 / area;
  const int x0 = std::max(0, int(std::floor(std::min({a[0], b[0], c[0]}))));
  const int x1 = std::min(t.w - 1, int(std::ceil(std::max({a[0], b[0], c[0]}))));
  const int y0 = std::max(0, int(std::floor(std::min({a[1], b[1], c[1]}))));
  const int y1 = std::min(t.h - 1, int(std::ceil(std::max({a[1], b[1], c[1]}))));
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      // Barycentric weights of the pixel centre; inclusive edges so that
      // neighbouring triangles leave no crack.
      const double wa = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) * inv;
      const double wb = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) * inv;
      const double wc = 1.0 - wa - wb;
      if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
      const float z = float(wa * a[2] + wb * b[2] + wc * c[2]);
      const std::size_t i = std::size_t(y) * std::size_t(t.w) + std::size_t(x);
      if (t.covered[i] && z <= t.depth[i]) continue;
      t.depth[i] = z;
      t.covered[i] = 1;
      t.rgb[3 * i] = color.r, t.rgb[3 * i + 1] = color.g, t.rgb[3 * i + 2] = color.b;
    }
  }
}

}  // namespace

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("image size must not be negative");
  rgb.resize(std::size_t(w) * std::size_t(h) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) rgb[i] = fill.r, rgb[i + 1] = fill.g, rgb[i + 2] = fill.b;
}

void Image::fillRect(int x, int y, int w, int h, Rgb c) {
  for (int j = std::max(0, y); j < std::min(height, y + h); ++j)
    for (int i = std::max(0, x); i < std::min(width, x + w); ++i) set(i, j, c);
}

void Image::blit(const Image& src, int x, int y) {
  for (int j = 0; j < src.height; ++j)
    for (int i = 0; i < src.width; ++i) set(x + i, y + j, src.at(i, j));
}

Vec3 Camera::project(const Vec3& p) const {
  const Vec3 q = sub(p, center);
  return {width * 0.5 + scale * dot(q, right), height * 0.5 - scale * dot(q, up), dot(q, toEye)};
}

namespace {

// The camera's axes for a view (scale and centre still to be fitted).
Camera orientedCamera(const View& view, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("fitCamera: image size must be positive");
  if (view.upAxis < 0 || view.upAxis > 2) throw std::invalid_argument("fitCamera: up axis must be 0, 1 or 2");
  Vec3 up{0, 0, 0}, side{0, 0, 0};
  up[std::size_t(view.upAxis)] = view.upSign < 0 ? -1 : 1;
  side[view.upAxis == 0 ? 1 : 0] = 1;  // x to the right, or y when x is up
  const Vec3 front = cross(side, up);
  const double az = view.azimuthDegrees * M_PI / 180, el = view.elevationDegrees * M_PI / 180;
  Camera cam;
  cam.width = width;
  cam.height = height;
  for (int k = 0; k < 3; ++k)
    cam.toEye[k] = std::cos(el) * (std::cos(az) * front[k] + std::sin(az) * side[k]) + std::sin(el) * up[k];
  cam.toEye = normalized(cam.toEye);
  cam.right = normalized(cross(up, cam.toEye));
  if (dot(cam.right, cam.right) == 0) cam.right = side;  // looking straight along the up axis
  cam.up = cross(cam.toEye, cam.right);
  return cam;
}

// Centre and scale so that the points' projection fills the image minus the margin.
Camera fitTo(Camera cam, const Vec3* points, std::size_t count, double margin) {
  if (count == 0) return cam;
  double rx0 = 1e300, rx1 = -1e300, ry0 = 1e300, ry1 = -1e300;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = dot(points[i], cam.right), y = dot(points[i], cam.up);
    rx0 = std::min(rx0, x), rx1 = std::max(rx1, x), ry0 = std::min(ry0, y), ry1 = std::max(ry1, y);
  }
  const double free = 2 * margin * std::min(cam.width, cam.height);
  const double sx = rx1 > rx0 ? (cam.width - free) / (rx1 - rx0) : 1e300;
  const double sy = ry1 > ry0 ? (cam.height - free) / (ry1 - ry0) : 1e300;
  cam.scale = std::min(sx, sy);
  if (!(cam.scale < 1e300) || !(cam.scale > 0)) cam.scale = 1;
  // The centre: the middle of the projected extent (depth: the mean, which changes nothing on screen).
  double depth = 0;
  for (std::size_t i = 0; i < count; ++i) depth += dot(points[i], cam.toEye) / double(count);
  const double cx = (rx0 + rx1) / 2, cy = (ry0 + ry1) / 2;
  for (int k = 0; k < 3; ++k) cam.center[k] = cx * cam.right[k] + cy * cam.up[k] + depth * cam.toEye[k];
  return cam;
}

}  // namespace

Camera fitCamera(const Vec3& lo, const Vec3& hi, const View& view, int width, int height, double margin) {
  Vec3 corners[8];
  for (int c = 0; c < 8; ++c) corners[c] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
  return fitTo(orientedCamera(view, width, height), corners, 8, margin);
}

Camera fitCamera(const std::vector<Vec3>& points, const View& view, int width, int height, double margin) {
  return fitTo(orientedCamera(view, width, height), points.data(), points.size(), margin);
}

Image renderMesh(const PolygonMesh& mesh, const Camera& camera, const Shading& shading, RenderStats* stats) {
  const int ss = std::max(1, shading.supersample);
  Camera hi = camera;
  hi.width = camera.width * ss;
  hi.height = camera.height * ss;
  hi.scale = camera.scale * ss;
  Target t{hi.width, hi.height, {}, {}, {}};
  const std::size_t n = std::size_t(t.w) * std::size_t(t.h);
  t.depth.assign(n, -std::numeric_limits<float>::infinity());
  t.covered.assign(n, 0);
  t.rgb.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    t.rgb[3 * i] = shading.background.r, t.rgb[3 * i + 1] = shading.background.g,
              t.rgb[3 * i + 2] = shading.background.b;

  const Vec3 l = normalized(shading.light);
  Vec3 lightWorld{0, 0, 0};
  for (int k = 0; k < 3; ++k) lightWorld[k] = l[0] * camera.right[k] + l[1] * camera.up[k] + l[2] * camera.toEye[k];
  std::vector<Vec3> screen(mesh.positions.size());
  for (std::size_t v = 0; v < screen.size(); ++v) screen[v] = hi.project(mesh.positions[v]);

  std::size_t triangles = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::size_t k = mesh.faceSize(f);
    if (k < 3) continue;
    Vec3 nrm = normalized(newellNormal(mesh, f));                       // robust for non-planar quads
    if (dot(nrm, camera.toEye) < 0) nrm = {-nrm[0], -nrm[1], -nrm[2]};  // two-sided
    const double lambert = std::max(0.0, dot(nrm, lightWorld));
    const double i = std::min(1.0, shading.ambient + (1 - shading.ambient) * lambert);
    const Rgb c{std::uint8_t(std::lround(shading.surface.r * i)), std::uint8_t(std::lround(shading.surface.g * i)),
                std::uint8_t(std::lround(shading.surface.b * i))};
    // Future: a view-dependent decoder would cull faces outside the frustum here.
    const std::uint32_t* v = mesh.face(f);
    for (std::size_t j = 1; j + 1 < k; ++j) {
      rasterTriangle(t, screen[v[0]], screen[v[j]], screen[v[j + 1]], c);
      ++triangles;
    }
  }

  // Box filter down to the output size.
  Image out(camera.width, camera.height);
  std::size_t coveredSamples = 0, pixelsCovered = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      unsigned sum[3] = {0, 0, 0};
      bool any = false;
      for (int dy = 0; dy < ss; ++dy)
        for (int dx = 0; dx < ss; ++dx) {
          const std::size_t i = std::size_t(y * ss + dy) * std::size_t(t.w) + std::size_t(x * ss + dx);
          for (int c = 0; c < 3; ++c) sum[c] += t.rgb[3 * i + std::size_t(c)];
          coveredSamples += t.covered[i];
          any = any || t.covered[i];
        }
      const unsigned d = unsigned(ss * ss);
      out.set(
          x, y,
          {std::uint8_t((sum[0] + d / 2) / d), std::uint8_t((sum[1] + d / 2) / d), std::uint8_t((sum[2] + d / 2) / d)});
      pixelsCovered += any;
    }
  if (stats) {
    stats->triangles = triangles;
    stats->pixelsCovered = pixelsCovered;
    stats->coverage = n ? double(coveredSamples) / double(n) : 0;
  }
  return out;
}

}  // namespace isoz::render
