// isoz_render: a small offscreen renderer for pictures of decoded surfaces
// (standard C++ plus zlib for PNG).
//
//   isoz::render::Camera cam = isoz::render::fitCamera(lo, hi, view, 400, 400);
//   isoz::render::Image img = isoz::render::renderMesh(mesh, cam);
//   isoz::render::drawText(img, 8, 8, "12,345 bytes", {0, 0, 0}, 2);
//   isoz::render::writePng(img, "stage.png");
//
// What it does, and no more:
//  * a z-buffered triangle rasteriser (polygons split into fans), flat Lambert
//    shading per polygon with a little ambient light, two-sided (a polygon
//    seen from behind is lit as if it faced the camera), supersampled and box
//    filtered down for smooth edges;
//  * an orthographic camera fitted to a bounding box, looking from an azimuth
//    and an elevation about a chosen up axis;
//  * a built-in 5x7 bitmap font (ASCII 32..126) for labels;
//  * PNG files: 8-bit RGB, adaptive scanline filters, zlib-compressed IDAT,
//    CRC-checked chunks; and a reader for such files (used by the tests).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/vec3.h"

namespace isoz::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

// An 8-bit RGB picture, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes a pixel, row-major

  Image() = default;
  Image(int w, int h, Rgb fill = {255, 255, 255});
  Rgb at(int x, int y) const {
    const std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  void fillRect(int x, int y, int w, int h, Rgb c);
  // Copies `src` with its top-left corner at (x, y), clipped to this image.
  void blit(const Image& src, int x, int y);
};

// Where the camera looks from. The up axis is a world axis (0 = x, 1 = y,
// 2 = z; upSign -1 turns it over). With azimuth 0 and elevation 0 the camera
// looks at the front: for up = y it sits on +z (x to the right), for up = z
// it sits on -y (x to the right), for up = x it sits on -z (y to the right).
// Positive azimuth turns the camera about the up axis towards the right-hand
// axis; positive elevation raises it.
struct View {
  double azimuthDegrees = 30;
  double elevationDegrees = 20;
  int upAxis = 1;
  int upSign = 1;
};

// An orthographic camera: screen x = width/2 + scale * (p - center) . right,
// screen y = height/2 - scale * (p - center) . up, depth = (p - center) . toEye.
struct Camera {
  Vec3 center{0, 0, 0};
  Vec3 right{1, 0, 0}, up{0, 1, 0}, toEye{0, 0, 1};
  double scale = 1;  // pixels per world unit
  int width = 256, height = 256;

  // Screen position (x, y in pixels, y down) and depth (larger = nearer).
  Vec3 project(const Vec3& p) const;
};

// A camera that shows the box [lo, hi] whole, centred, with `margin` (a
// fraction of the smaller image side) left free on every side.
Camera fitCamera(const Vec3& lo, const Vec3& hi, const View& view, int width, int height, double margin = 0.04);
// The same, fitted tightly to the projection of `points` (a mesh's positions,
// say): an oblique view of a box leaves empty corners, this does not.
Camera fitCamera(const std::vector<Vec3>& points, const View& view, int width, int height, double margin = 0.04);

struct Shading {
  Rgb surface{196, 206, 222};
  Rgb background{255, 255, 255};
  double ambient = 0.18;  // light that reaches every face, 0..1
  // Direction towards the light in camera coordinates (right, up, toEye):
  // from above, a little to the left, mostly from the viewer.
  Vec3 light{-0.35, 0.55, 0.76};
  int supersample = 3;  // samples per pixel along each axis (1 = none)
};

struct RenderStats {
  std::size_t triangles = 0;      // triangles rasterised (after fan splitting)
  std::size_t pixelsCovered = 0;  // pixels with any surface sample
  double coverage = 0;            // surface samples / all samples (0..1)
};

// Renders the mesh (world coordinates) as the camera sees it.
Image renderMesh(const PolygonMesh& mesh, const Camera& camera, const Shading& shading = {},
                 RenderStats* stats = nullptr);

// The built-in font: 5x7 glyphs on a 6x10 cell (descenders below the
// baseline), scaled by an integer factor. Characters outside ASCII 32..126
// draw as a hollow box.
constexpr int kGlyphAdvance = 6;
constexpr int kGlyphHeight = 10;
int textWidth(const std::string& text, int scale = 1);
int textHeight(int scale = 1);
// Draws `text` with its top-left corner at (x, y).
void drawText(Image& image, int x, int y, const std::string& text, Rgb color, int scale = 1);
// True if the font has a glyph of its own for `c` (not the hollow box).
bool hasGlyph(char c);

// PNG: 8-bit RGB, non-interlaced. zlib `level` 0..9.
std::vector<std::uint8_t> encodePng(const Image& image, int level = 9);
// Throws std::runtime_error when the file cannot be written.
void writePng(const Image& image, const std::string& path, int level = 9);
// Reads an 8-bit, non-interlaced PNG of colour type 2 (RGB) or 6 (RGBA, alpha
// dropped) with any scanline filters; checks every chunk's CRC. Throws
// std::runtime_error for anything else or a malformed file.
Image decodePng(const std::uint8_t* data, std::size_t size);

}  // namespace isoz::render
