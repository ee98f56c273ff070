// Cut planning, CSV and SVG of rate-distortion curves.
#include "isoz/progressive/rd_curve.h"

#include <catch2/catch.hpp>
#include <sstream>

#include "progressive/progressive_support.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::vector<RdPoint> fakeCurve(const std::vector<RdCut>& cuts, std::size_t total) {
  std::vector<RdPoint> pts;
  for (const RdCut& c : cuts) {
    RdPoint p;
    p.bytes = c.bytes;
    p.fraction = double(c.bytes) / double(total);
    p.rms_e4 = 1000.0 / double(c.bytes);
    p.max_e4 = 5000.0 / double(c.bytes);
    p.faces = c.bytes * 3;
    p.vertices = c.bytes * 3;
    p.phase = c.phase;
    p.level = c.level;
    p.chunkEnd = c.chunkEnd;
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

TEST_CASE("r/d cuts: every chunk end and a dozen points inside each chunk", "[rd]") {
  const TestStream t = syntheticStream(6, sphere(31.3, 32.6, 30.2, 20.5));
  const ParsedStream p = parseStream(t.bytes.data(), t.bytes.size());
  const std::vector<RdCut> cuts = planRdCuts(t.bytes.data(), t.bytes.size(), 12);
  REQUIRE(p.chunks.size() == 8);  // 6 levels + normals + tangents
  for (std::size_t i = 1; i < cuts.size(); ++i) CHECK(cuts[i - 1].bytes < cuts[i].bytes);
  for (std::size_t i = 0; i < p.chunks.size(); ++i) {
    const ChunkView& c = p.chunks[i];
    const std::size_t end = c.offset + c.length;
    std::size_t inner = 0;
    bool sawEnd = false;
    for (const RdCut& cut : cuts) {
      if (cut.chunk != int(i)) continue;
      CHECK(cut.bytes > c.offset);
      CHECK(cut.bytes <= end);
      CHECK(cut.level == (i < 6 ? int(i) : -1));
      CHECK(cut.phase == (i < 6 ? RdPhase::Octree : i == 6 ? RdPhase::Normals : RdPhase::Tangents));
      if (cut.bytes == end) {
        sawEnd = true;
        CHECK(cut.chunkEnd);
      } else {
        ++inner;
        CHECK_FALSE(cut.chunkEnd);
      }
    }
    CHECK(sawEnd);
    CHECK(inner == std::min<std::size_t>(12, c.length - 1));
  }
  CHECK(cuts.back().bytes == t.bytes.size());
  CHECK(planRdCuts(t.bytes.data(), t.bytes.size(), 0).size() == p.chunks.size());
}

TEST_CASE("r/d CSV has the documented columns", "[rd]") {
  const TestStream t = syntheticStream(5, torus(16, 16, 16, 9, 3.5));
  const std::vector<RdCut> cuts = planRdCuts(t.bytes.data(), t.bytes.size(), 3);
  std::ostringstream out;
  writeRdCsv(out, fakeCurve(cuts, t.bytes.size()));
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  CHECK(line ==
        "bytes,fraction,levels_complete,vertices_with_geometry,rms_e4,max_e4,vertices,faces,tangents_decoded,phase,"
        "level,chunk_end");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    CHECK(count(line, ",") == 11);
  }
  CHECK(rows == cuts.size());
  CHECK(out.str().find("\n" + std::to_string(t.bytes.size()) + ",1,") != std::string::npos);
}

TEST_CASE("r/d SVG: a labelled semi-log plot", "[rd]") {
  const TestStream t = syntheticStream(6, sphere(31.3, 32.6, 30.2, 20.5));
  const ParsedStream p = parseStream(t.bytes.data(), t.bytes.size());
  const std::vector<RdCut> cuts = planRdCuts(t.bytes.data(), t.bytes.size(), 12);
  RdPlotInfo info;
  info.model = "sphere <synthetic> & co";
  info.totalBytes = t.bytes.size();
  info.octreeBytes = p.chunks[5].offset + p.chunks[5].length;
  info.levels = 6;
  const std::string svg = rdSvg(fakeCurve(cuts, t.bytes.size()), info);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\"") != std::string::npos);
  CHECK(svg.substr(svg.size() - 7) == "</svg>\n");
  CHECK(svg.find("sphere &lt;synthetic&gt; &amp; co") != std::string::npos);
  CHECK(svg.find("<synthetic>") == std::string::npos);
  CHECK(svg.find("bytes received (log scale)") != std::string::npos);
  CHECK(svg.find("distortion (\xC3\x97"
                 "1e-4 of bbox diagonal)") != std::string::npos);
  CHECK(count(svg, "<polyline") == 3);                               // RMS, Hausdorff, geometry close-up
  CHECK(svg.find("stroke-dasharray=\"6,4\"") != std::string::npos);  // Hausdorff dashed
  // Level ends on the RMS scale are labelled; the first ones are far above it (arrows and a note).
  for (int l = 3; l < 6; ++l) CHECK(svg.find(">L" + std::to_string(l) + "<") != std::string::npos);
  CHECK(svg.find("above the scale") != std::string::npos);
  CHECK(svg.find(">1k<") != std::string::npos);  // decade tick labels
  CHECK(count(svg, "<text") == count(svg, "</text>"));
  // Without geometry: no close-up, no shading.
  const TestStream plain = syntheticStream(6, sphere(31.3, 32.6, 30.2, 20.5), ContextScheme::Isoz, false);
  info.totalBytes = info.octreeBytes = plain.bytes.size();
  const std::string svg2 =
      rdSvg(fakeCurve(planRdCuts(plain.bytes.data(), plain.bytes.size(), 12), plain.bytes.size()), info);
  CHECK(count(svg2, "<polyline") == 2);
  CHECK(svg2.find("close-up") == std::string::npos);
  // No points at all still gives a document that says so.
  CHECK(rdSvg({}, info).find("no prefix") != std::string::npos);
}
