// isoz render: pictures of an .isoz stream's surface at several prefixes,
// side by side, each labelled with its byte count and distortion (paper
// Figures 1 and 5).
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "common_options.h"
#include "format_util.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/decoder.h"
#include "isoz/distance.h"
#include "isoz/mesh_io.h"
#include "isoz/render/render.h"
#include "process_stats.h"
#include "stream_file.h"

namespace isoz::cli {
namespace {

struct RenderArgs {
  std::string file, output, reference, title, bytes = "L3,L5,L6,L7,100%";
  std::string size = "360x360", view = "30,20", up = "y";
  int columns = 0;
  std::size_t samples = 30000;
  bool quiet = false;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

double parseNumber(const std::string& s, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) { throw UsageError(what + ": '" + s + "' is not a number"); }
}

// "12000" bytes, "25%" of the file, "L5" the end of octree level chunk 5, "end".
std::size_t parsePrefix(const std::string& s, const std::vector<std::uint8_t>& bytes, const ParsedStream& p) {
  if (s == "end") return bytes.size();
  if (s[0] == 'L' || s[0] == 'l') {
    const double l = parseNumber(s.substr(1), "--bytes");
    const int L = p.header.domain.levels;
    const std::optional<std::size_t> end =
        l >= 0 && l < L && l == double(int(l)) ? bytesThroughLevel(p, int(l)) : std::nullopt;
    if (!end) throw UsageError("--bytes: " + s + ": octree levels of this stream are L0..L" + std::to_string(L - 1));
    return *end;
  }
  if (s.back() == '%') {
    const double f = parseNumber(s.substr(0, s.size() - 1), "--bytes");
    if (f < 0 || f > 100) throw UsageError("--bytes: " + s + ": a percentage must be in 0..100");
    return std::size_t(f / 100 * double(bytes.size()) + 0.5);
  }
  const double k = parseNumber(s, "--bytes");
  if (k < 0 || k != double(std::size_t(k))) throw UsageError("--bytes: " + s + " is not a byte count");
  return std::min(bytes.size(), std::size_t(k));
}

render::View parseView(const std::string& view, const std::string& up) {
  render::View v;
  const std::vector<std::string> parts = split(view, ',');
  if (parts.size() != 2) throw UsageError("--view takes azimuth,elevation in degrees, e.g. 30,20");
  v.azimuthDegrees = parseNumber(parts[0], "--view");
  v.elevationDegrees = parseNumber(parts[1], "--view");
  std::string u = up;
  v.upSign = 1;
  if (!u.empty() && (u[0] == '-' || u[0] == '+')) v.upSign = u[0] == '-' ? -1 : 1, u = u.substr(1);
  if (u == "x")
    v.upAxis = 0;
  else if (u == "y")
    v.upAxis = 1;
  else if (u == "z")
    v.upAxis = 2;
  else
    throw UsageError("--up must be x, y or z, optionally with a sign (-z)");
  return v;
}

std::string stem(const std::string& path) {
  std::string s = path.substr(path.find_last_of("/\\") + 1);
  const std::size_t dot = s.find('.');
  return dot == std::string::npos || dot == 0 ? s : s.substr(0, dot);
}

int runRender(const RenderArgs& a) {
  Stopwatch total;
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());
  int W = 0, H = 0;
  {
    const std::vector<std::string> wh = split(a.size, 'x');
    if (wh.size() != 2) throw UsageError("--size takes WIDTHxHEIGHT in pixels, e.g. 360x360");
    W = int(parseNumber(wh[0], "--size"));
    H = int(parseNumber(wh[1], "--size"));
    if (W < 64 || H < 64 || W > 4096 || H > 4096) throw UsageError("--size: each side must be in 64..4096 pixels");
  }
  const render::View view = parseView(a.view, a.up);
  std::vector<std::size_t> prefixes;
  for (const std::string& s : split(a.bytes, ',')) prefixes.push_back(parsePrefix(s, bytes, parsed));
  if (prefixes.empty()) throw UsageError("--bytes needs at least one prefix");
  if (prefixes.size() > 32) throw UsageError("--bytes: at most 32 pictures");

  const PolygonMesh full = decodeSurface(bytes.data(), bytes.size()).mesh;
  PolygonMesh reference;
  std::string referenceName = "full decode";
  if (!a.reference.empty()) {
    reference = readMesh(a.reference);
    referenceName = a.reference.substr(a.reference.find_last_of("/\\") + 1);
  }
  const PolygonMesh& ref = a.reference.empty() ? full : reference;
  // One camera for every picture, fitted to the final surface, so the stages compare.
  const render::Camera camera = render::fitCamera(full.positions, view, W, H, 0.04);
  DistanceOptions dopt;
  dopt.samples = a.samples;
  dopt.dropDegenerateFaces = true;

  const int n = int(prefixes.size());
  const int cols = a.columns > 0 ? std::min(a.columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  const int pad = 10, titleH = 52, labelH = 58;
  render::Image sheet(pad + cols * (W + pad), titleH + rows * (H + labelH + pad));
  const render::Rgb ink{20, 20, 20}, grey{90, 90, 90};
  const std::string title =
      a.title.empty() ? (parsed.header.gridName.empty() ? stem(a.file) : parsed.header.gridName) : a.title;
  render::drawText(sheet, pad, 10, title, ink, 2);
  // The longest subtitle that fits.
  for (const std::string& sub :
       {"progressive decoding of " + withCommas(bytes.size()) + " bytes; distortion: RMS distance to the " +
            referenceName + " in 1e-4 of its bbox diagonal",
        withCommas(bytes.size()) + " bytes; RMS distance to the " + referenceName + ", 1e-4 of bbox diagonal",
        withCommas(bytes.size()) + " bytes; RMS vs " + referenceName}) {
    if (render::textWidth(sub, 1) <= sheet.width - 2 * pad || sub.find(" vs ") != std::string::npos) {
      render::drawText(sheet, pad, 34, sub, grey, 1);
      break;
    }
  }
  double renderSeconds = 0, metroSeconds = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = prefixes[std::size_t(i)];
    DecodeOptions opt;
    opt.maxBytes = k;
    opt.allowPrefix = true;
    const DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
    const int x = pad + (i % cols) * (W + pad), y = titleH + (i / cols) * (H + labelH + pad);
    std::string line2 = "no surface yet";
    if (s.mesh.faceCount() > 0) {
      Stopwatch t;
      const render::Image img = render::renderMesh(s.mesh, camera);
      renderSeconds += t.seconds();
      sheet.blit(img, x, y);
      try {
        const DistanceReport r = surfaceDistance(s.mesh, ref, dopt);
        metroSeconds += r.seconds;
        line2 = "RMS " + fixed(r.symmetric.rms_e4, r.symmetric.rms_e4 < 10 ? 2 : 1) + " x1e-4";
      } catch (const std::invalid_argument&) { line2 = "RMS n/a (no area)"; }
    } else {
      sheet.fillRect(x, y, W, H, {245, 245, 245});
    }
    const std::string line1 = withCommas(k) + " B (" + fixed(100.0 * double(k) / double(bytes.size()), 1) + "%)";
    std::string line3 = "octree " + std::to_string(s.decoded.levelsComplete) + "/" +
                        std::to_string(s.decoded.header.domain.levels) + " levels";
    if (s.decoded.hasGeometry && s.decoded.levelsComplete == s.decoded.header.domain.levels &&
        !s.decoded.vertices.empty()) {
      const double nv = double(s.decoded.vertices.size());
      line3 = "octree " + std::to_string(s.decoded.levelsComplete) + "/" +
              std::to_string(s.decoded.header.domain.levels) + ", normals " +
              fixed(100.0 * double(s.decoded.normalsDecoded) / nv, 0) + "%, tangents " +
              fixed(100.0 * double(s.decoded.tangentsDecoded) / nv, 0) + "%";
    }
    render::drawText(sheet, x, y + H + 6, line1, ink, 2);
    render::drawText(sheet, x, y + H + 28, line2, ink, 2);
    render::drawText(sheet, x, y + H + 48, line3, grey, 1);
    if (!a.quiet)
      std::cout << std::setw(12) << withCommas(k) << " B  " << line2 << "  (" << line3 << ", "
                << withCommas(s.mesh.faceCount()) << " faces)\n";
  }
  render::writePng(sheet, a.output);
  if (!a.quiet)
    std::cout << "output          " << a.output << " (" << sheet.width << "x" << sheet.height << ")\n"
              << "time            " << secondsText(total.seconds()) << " (rasterising " << secondsText(renderSeconds)
              << ", Metro " << secondsText(metroSeconds) << ")\n";
  return 0;
}

}  // namespace

void addRenderCommand(CommandRegistry& registry) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* c = registry.add(
      "render",
      "Flat-shaded pictures of the surface that prefixes of an .isoz stream decode to, side by side in one PNG, "
      "each labelled with its size in bytes, its distortion (RMS Metro distance to the full decode or to "
      "--reference, in 1e-4 of the reference's bounding-box diagonal) and how much of the octree and geometry "
      "arrived: the paper's Figure 1. Every picture uses the same orthographic camera, fitted to the full "
      "surface.\n"
      "Example (the horse's up axis is z; meshes differ, try --up x|y|z):\n"
      "  isoz render horse.isoz --bytes L4,L5,L6,L7,60%,end -o stages.png --up z --view -60,15 --size 300x300",
      [a] { return runRender(*a); });
  c->add_option("file", a->file, "An .isoz file")->required();
  c->add_option("-o,--output", a->output, "Output PNG file")->required();
  c->add_option("--bytes", a->bytes,
                "Comma-separated prefixes, one picture each: K (bytes), P% (of the file), Lk (end of octree level "
                "chunk k, 0-based), end (the whole file). Default L3,L5,L6,L7,100%");
  c->add_option("--size", a->size, "Size of each picture, WIDTHxHEIGHT pixels. Default 360x360");
  c->add_option("--view", a->view,
                "Camera direction azimuth,elevation in degrees about the up axis (0,0 looks at the front). "
                "Default 30,20");
  c->add_option("--up", a->up, "World axis that points up in the pictures: x, y, z, -x, -y or -z. Default y");
  c->add_option("--columns", a->columns, "Pictures per row (default: all in one row)");
  c->add_option("-r,--reference", a->reference,
                "Reference mesh for the distortion (default: the stream's full decode)");
  addMetroSamplesOption(c, a->samples, "Metro samples per direction for each label (plus every vertex). Default 30000");
  c->add_option("--title", a->title, "Title above the pictures (default: the grid name or the file name)");
  addQuietFlag(c, a->quiet);
}

}  // namespace isoz::cli
