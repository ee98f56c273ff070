// isoz_render: camera fitting, rasterising, the label font and PNG files.
#include "isoz/render/render.h"

#include <unistd.h>
#include <zlib.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

using namespace isoz;
using namespace isoz::render;

namespace {

// An axis-aligned box as 6 outward quads.
PolygonMesh boxMesh(const Vec3& lo, const Vec3& hi) {
  PolygonMesh m;
  for (int c = 0; c < 8; ++c) m.addVertex({c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]});
  m.addFace({0, 2, 3, 1});  // z = lo
  m.addFace({4, 5, 7, 6});  // z = hi
  m.addFace({0, 1, 5, 4});  // y = lo
  m.addFace({2, 6, 7, 3});  // y = hi
  m.addFace({0, 4, 6, 2});  // x = lo
  m.addFace({1, 3, 7, 5});  // x = hi
  return m;
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

}  // namespace

TEST_CASE("a cube seen face-on covers the fitted square", "[render]") {
  const PolygonMesh cube = boxMesh({-1, -1, -1}, {1, 1, 1});
  View front;
  front.azimuthDegrees = 0;
  front.elevationDegrees = 0;
  const Camera cam = fitCamera({-1, -1, -1}, {1, 1, 1}, front, 200, 160, 0.05);
  // 5% of 160 = 8 pixels free on each side: the square is 144 pixels wide.
  CHECK(cam.scale == Approx(72));
  RenderStats st;
  Shading sh;
  const Image img = renderMesh(cube, cam, sh, &st);
  CHECK(img.width == 200);
  CHECK(img.height == 160);
  CHECK(st.triangles == 12);
  CHECK(st.coverage == Approx(144.0 * 144.0 / (200.0 * 160.0)).epsilon(0.01));
  // The front face (normal +z, towards the camera) is lit by ambient + Lambert.
  const double l =
      sh.light[2] / std::sqrt(sh.light[0] * sh.light[0] + sh.light[1] * sh.light[1] + sh.light[2] * sh.light[2]);
  const double i = sh.ambient + (1 - sh.ambient) * l;
  const Rgb c = img.at(100, 80);
  CHECK(std::abs(int(c.r) - int(std::lround(sh.surface.r * i))) <= 1);
  CHECK(std::abs(int(c.g) - int(std::lround(sh.surface.g * i))) <= 1);
  CHECK(std::abs(int(c.b) - int(std::lround(sh.surface.b * i))) <= 1);
  CHECK(img.at(2, 2) == sh.background);
  CHECK(img.at(100, 4) == sh.background);
  CHECK(img.at(100, 155) == sh.background);
}

TEST_CASE("an oblique cube shows three faces in three shades and fills its fitted extent", "[render]") {
  const PolygonMesh cube = boxMesh({0, 0, 0}, {2, 2, 2});
  View v;  // 30 degrees azimuth, 20 elevation
  const Camera cam = fitCamera(cube.positions, v, 240, 240, 0.04);
  RenderStats st;
  const Image img = renderMesh(cube, cam, {}, &st);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      colours.insert((std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b);
    }
  // Background, three faces, and blended edge pixels.
  CHECK(colours.size() >= 4);
  // Three shades: each face the camera sees (n . toEye > 0) is flat-shaded in
  // surface * min(1, ambient + (1 - ambient) max(0, n . light)), to +-1 for
  // rounding. An orthographic view gives a face a share |n . toEye| / sum of
  // the projected area; only pixels within a pixel of its outline (at most
  // 2 x its projected perimeter in pixels, one band inside and one outside)
  // may blend with a neighbour, so at least share * covered - 2 * perimeter
  // pixels have exactly its shade.
  {
    const Shading sh;
    const double ln = std::sqrt(sh.light[0] * sh.light[0] + sh.light[1] * sh.light[1] + sh.light[2] * sh.light[2]);
    Vec3 lightWorld{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      lightWorld[k] = (sh.light[0] * cam.right[k] + sh.light[1] * cam.up[k] + sh.light[2] * cam.toEye[k]) / ln;
    const int faceAxis[6] = {2, 2, 1, 1, 0, 0}, faceSign[6] = {-1, 1, -1, 1, -1, 1};  // boxMesh's face order
    struct Seen {
      Rgb colour;
      double share, perimeter;
    };
    std::vector<Seen> seen;
    double sum = 0;
    for (int f = 0; f < 6; ++f) {
      const double facing = faceSign[f] * cam.toEye[faceAxis[f]];
      if (facing <= 0) continue;
      const double i =
          std::min(1.0, sh.ambient + (1 - sh.ambient) * std::max(0.0, faceSign[f] * lightWorld[faceAxis[f]]));
      const Rgb c{std::uint8_t(std::lround(sh.surface.r * i)), std::uint8_t(std::lround(sh.surface.g * i)),
                  std::uint8_t(std::lround(sh.surface.b * i))};
      double perimeter = 0;
      const std::uint32_t* fv = cube.face(std::size_t(f));
      for (int k = 0; k < 4; ++k) {
        const Vec3 a = cam.project(cube.positions[fv[k]]), b = cam.project(cube.positions[fv[(k + 1) % 4]]);
        perimeter += std::hypot(a[0] - b[0], a[1] - b[1]);
      }
      seen.push_back({c, facing, perimeter});
      sum += facing;
    }
    REQUIRE(seen.size() == 3);
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = a + 1; b < 3; ++b) {
        const Rgb &x = seen[a].colour, &y = seen[b].colour;
        REQUIRE(std::max({std::abs(x.r - y.r), std::abs(x.g - y.g), std::abs(x.b - y.b)}) > 2);  // distinguishable
      }
    for (const Seen& f : seen) {
      std::size_t count = 0;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          const Rgb c = img.at(x, y);
          count +=
              std::abs(c.r - f.colour.r) <= 1 && std::abs(c.g - f.colour.g) <= 1 && std::abs(c.b - f.colour.b) <= 1;
        }
      CAPTURE(f.share / sum, f.perimeter, count, st.pixelsCovered);
      CHECK(double(count) >= f.share / sum * double(st.pixelsCovered) - 2 * f.perimeter);
      CHECK(double(count) <= f.share / sum * double(st.pixelsCovered) + 2 * f.perimeter);
    }
  }
  // The silhouette touches the margin on the wider axis: some pixel in the
  // first covered column is 4% of 240 ~ 10 pixels from the edge.
  int firstX = img.width;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) != Rgb{255, 255, 255}) firstX = std::min(firstX, x);
  CHECK(firstX >= 8);
  CHECK(firstX <= 13);  // a silhouette corner covers few samples
  CHECK(st.coverage > 0.35);
  CHECK(st.coverage < 0.85);
}

TEST_CASE("the z-buffer keeps the nearest surface whatever the drawing order", "[render]") {
  // A far quad facing the camera and a near tilted quad in front of it.
  for (int order = 0; order < 2; ++order) {
    PolygonMesh m;
    auto farQuad = [&] {
      const std::uint32_t a = m.addVertex({-1, -1, -1}), b = m.addVertex({1, -1, -1}), c = m.addVertex({1, 1, -1}),
                          d = m.addVertex({-1, 1, -1});
      m.addFace({a, b, c, d});
    };
    auto nearQuad = [&] {
      const std::uint32_t a = m.addVertex({-0.5, -0.5, 0.5}), b = m.addVertex({0.5, -0.5, 0.5}),
                          c = m.addVertex({0.5, 0.5, 0}), d = m.addVertex({-0.5, 0.5, 0});
      m.addFace({a, b, c, d});
    };
    if (order == 0)
      farQuad(), nearQuad();
    else
      nearQuad(), farQuad();
    View front;
    front.azimuthDegrees = 0;
    front.elevationDegrees = 0;
    Shading sh;
    sh.supersample = 1;
    const Camera cam = fitCamera({-1, -1, -1}, {1, 1, 1}, front, 100, 100, 0);
    const Image img = renderMesh(m, cam, sh);
    PolygonMesh onlyNear;
    for (const Vec3& p : {Vec3{-0.5, -0.5, 0.5}, Vec3{0.5, -0.5, 0.5}, Vec3{0.5, 0.5, 0}, Vec3{-0.5, 0.5, 0}})
      onlyNear.addVertex(p);
    onlyNear.addFace({0, 1, 2, 3});
    const Image ref = renderMesh(onlyNear, cam, sh);
    CHECK(img.at(50, 50) == ref.at(50, 50));
    CHECK(img.at(50, 50) != img.at(5, 5));  // the far quad has another shade
  }
}

TEST_CASE("PNG files round-trip and are well formed", "[render][png]") {
  Image img(37, 23);
  std::mt19937 rng(5);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      img.set(x, y,
              y < 10 ? Rgb{std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng())}
                     : Rgb{std::uint8_t(x * 7), std::uint8_t(y * 11), 128});
  const std::vector<std::uint8_t> png = encodePng(img);
  // Signature, IHDR (13 bytes: size, 8-bit RGB), IDAT, IEND.
  REQUIRE(png.size() > 8 + 25 + 12 + 12);
  CHECK(
      std::equal(png.begin(), png.begin() + 8, std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', 13, 10, 26, 10}.begin()));
  CHECK(be32(&png[8]) == 13);
  CHECK(std::string(png.begin() + 12, png.begin() + 16) == "IHDR");
  CHECK(be32(&png[16]) == 37);
  CHECK(be32(&png[20]) == 23);
  CHECK(png[24] == 8);
  CHECK(png[25] == 2);
  CHECK(be32(&png[29]) == std::uint32_t(crc32(0, &png[12], 17)));
  CHECK(std::string(png.end() - 8, png.end() - 4) == "IEND");
  // IDAT inflates to one filter byte (0..4) and 3 bytes a pixel per row.
  const std::size_t idat = 33;
  CHECK(std::string(png.begin() + std::ptrdiff_t(idat) + 4, png.begin() + std::ptrdiff_t(idat) + 8) == "IDAT");
  const std::uint32_t len = be32(&png[idat]);
  std::vector<std::uint8_t> raw(23 * (1 + 37 * 3));
  uLongf rawLen = uLongf(raw.size());
  REQUIRE(uncompress(raw.data(), &rawLen, &png[idat + 8], len) == Z_OK);
  CHECK(rawLen == raw.size());
  for (int y = 0; y < 23; ++y) CHECK(raw[std::size_t(y) * (1 + 37 * 3)] <= 4);
  // And back.
  const Image back = decodePng(png.data(), png.size());
  CHECK(back.width == img.width);
  CHECK(back.height == img.height);
  CHECK(back.rgb == img.rgb);
  // A flipped bit is caught by the CRC.
  std::vector<std::uint8_t> bad = png;
  bad[idat + 10] ^= 1;
  CHECK_THROWS(decodePng(bad.data(), bad.size()));
  CHECK_THROWS(decodePng(png.data(), 20));
}

TEST_CASE("writePng writes a file that reads back", "[render][png]") {
  Image img(16, 9, {10, 200, 30});
  img.fillRect(4, 2, 5, 3, {250, 0, 0});
  const std::string path = "isoz_render_test_" + std::to_string(::getpid()) + ".png";
  writePng(img, path);
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  const Image back = decodePng(bytes.data(), bytes.size());
  CHECK(back.rgb == img.rgb);
  CHECK(back.at(5, 3) == Rgb{250, 0, 0});
  CHECK_THROWS(writePng(img, "/nonexistent-dir/x.png"));
}

TEST_CASE("the label font has every printable ASCII glyph and renders it inside its cell", "[render][font]") {
  std::set<std::vector<std::uint8_t>> shapes;
  for (int c = 32; c < 127; ++c) {
    CHECK(hasGlyph(char(c)));
    Image img(kGlyphAdvance * 2, kGlyphHeight * 2, {255, 255, 255});
    drawText(img, 0, 0, std::string(1, char(c)), {0, 0, 0}, 2);
    std::size_t ink = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (img.at(x, y) == Rgb{0, 0, 0}) {
          ++ink;
          CHECK(x < 10);  // 5 columns x scale 2
          CHECK(y < 18);  // 9 rows x scale 2
        }
    CHECK((c == ' ' ? ink == 0 : ink > 0));
    shapes.insert(img.rgb);
  }
  CHECK(shapes.size() == 95);  // no two glyphs alike
  CHECK_FALSE(hasGlyph('\t'));
  CHECK(textWidth("abc", 2) == (3 * kGlyphAdvance - 1) * 2);
  CHECK(textWidth("", 3) == 0);
  CHECK(textHeight(3) == 3 * kGlyphHeight);
  // "0" and "8" differ only in their middle row: the font is legible, not blobs.
  Image zero(5, 7), eight(5, 7);
  drawText(zero, 0, 0, "0", {0, 0, 0});
  drawText(eight, 0, 0, "8", {0, 0, 0});
  CHECK(zero.rgb != eight.rgb);
  CHECK((zero.at(2, 3) != eight.at(2, 3) || zero.at(1, 3) != eight.at(1, 3)));
  // Text is clipped at the image border, not wrapped.
  Image small(8, 8);
  drawText(small, 4, 4, "WWW", {0, 0, 0}, 3);
  CHECK(small.at(0, 0) == Rgb{255, 255, 255});
}
