#include "isoz/progressive/rd_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>

#include "isoz/core/format/stream_layout.h"

namespace isoz {

const char* rdPhaseName(RdPhase phase) {
  switch (phase) {
    case RdPhase::Header:
      return "header";
    case RdPhase::Octree:
      return "octree";
    case RdPhase::Normals:
      return "normals";
    case RdPhase::Tangents:
      return "tangents";
  }
  return "?";
}

std::vector<RdCut> planRdCuts(const std::uint8_t* data, std::size_t size, int perChunk) {
  const ParsedStream p = parseStream(data, size, true);
  const StreamLayout layout = StreamLayout::of(p.header);
  std::map<std::size_t, RdCut> cuts;  // by length; a chunk end wins over an inner point
  for (std::size_t i = 0; i < p.chunks.size(); ++i) {
    const ChunkView& c = p.chunks[i];
    RdCut cut;
    cut.chunk = int(i);
    cut.level = layout.level(i);
    cut.phase = layout.isLevel(i)                             ? RdPhase::Octree
                : layout.type(i) == ChunkType::GeometryNormal ? RdPhase::Normals
                                                              : RdPhase::Tangents;
    const std::size_t end = c.offset + c.available;
    // Inner points: spread over the payload (a cut in the chunk's framing
    // decodes like the previous chunk's end).
    for (int j = 1; j <= perChunk; ++j) {
      const std::size_t b = c.offset + std::size_t(std::llround(double(j) * double(c.available) / (perChunk + 1)));
      if (b <= c.offset || b >= end) continue;
      cut.bytes = b;
      cut.chunkEnd = false;
      cuts.emplace(b, cut);
    }
    cut.bytes = end;
    cut.chunkEnd = c.complete();
    cuts[end] = cut;
  }
  std::vector<RdCut> out;
  out.reserve(cuts.size());
  for (const auto& kv : cuts) out.push_back(kv.second);
  return out;
}

void writeRdCsv(std::ostream& out, const std::vector<RdPoint>& points) {
  out << "bytes,fraction,levels_complete,vertices_with_geometry,rms_e4,max_e4,vertices,faces,tangents_decoded,phase,"
         "level,chunk_end\n";
  const auto flags = out.flags();
  const auto precision = out.precision();
  for (const RdPoint& p : points) {
    out << p.bytes << ',' << std::setprecision(6) << p.fraction << ',' << p.levelsComplete << ','
        << p.verticesWithGeometry << ',' << std::setprecision(8) << p.rms_e4 << ',' << p.max_e4 << ',' << p.vertices
        << ',' << p.faces << ',' << p.tangentsDecoded << ',' << rdPhaseName(p.phase) << ',' << p.level << ','
        << (p.chunkEnd ? 1 : 0) << '\n';
  }
  out.flags(flags);
  out.precision(precision);
}

namespace {

std::string xmlEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

std::string num(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// "950", "1k", "20k", "1.5M": byte counts for tick labels.
std::string bytesLabel(double b) {
  auto trim = [](std::string s) {
    if (s.find('.') != std::string::npos) {
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    return s;
  };
  if (b >= 1e6) return trim(num(b / 1e6, 2)) + "M";
  if (b >= 1e3) return trim(num(b / 1e3, 1)) + "k";
  return trim(num(b, 0));
}

std::string withCommas(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

// A "nice" step for about `count` intervals over [0, hi].
double niceStep(double hi, int count) {
  if (!(hi > 0)) return 1;
  const double raw = hi / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 2.5 ? 2.5 : f <= 5 ? 5 : 10) * mag;
}

// Decimals that show a tick step exactly enough.
int stepDecimals(double step) {
  int d = 0;
  while (d < 6 && std::fabs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6) ++d;
  return d;
}

// One rectangular plot area and its data-to-pixel maps.
struct Frame {
  double x0, y0, w, h;  // pixels
  bool logX;
  double xa, xb;  // data range (bytes)
  double ya, yb;  // data range (distortion)
  double px(double x) const {
    const double t = logX ? (std::log10(x) - std::log10(xa)) / (std::log10(xb) - std::log10(xa)) : (x - xa) / (xb - xa);
    return x0 + t * w;
  }
  bool logY = false;
  double py(double y) const {
    if (logY) {
      if (!(y > 0)) return y0 + h;  // zero distortion: the bottom edge
      return y0 + h - (std::log10(y) - std::log10(ya)) / (std::log10(yb) - std::log10(ya)) * h;
    }
    return y0 + h - (y - ya) / (yb - ya) * h;
  }
  bool insideX(double x) const { return x >= xa * (1 - 1e-9) && x <= xb * (1 + 1e-9); }
};

class Svg {
 public:
  std::ostringstream s;
  void line(double x1, double y1, double x2, double y2, const std::string& style) {
    s << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\"" << num(y2) << "\" "
      << style << "/>\n";
  }
  void text(double x, double y, const std::string& t, const std::string& style) {
    s << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" " << style << ">" << xmlEscape(t) << "</text>\n";
  }
  void rect(double x, double y, double w, double h, const std::string& style) {
    s << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h) << "\" "
      << style << "/>\n";
  }
};

const char* kAxis = "stroke=\"#222\" stroke-width=\"1\"";
const char* kGrid = "stroke=\"#ddd\" stroke-width=\"0.7\"";
const char* kTickText = "font-size=\"11\" fill=\"#333\"";

// Axes, grid lines and tick labels of a frame.
// Bytes [shadeA, shadeB) get a light background (the geometry phase).
void drawAxes(Svg& g, const Frame& f, const std::string& xTitle, const std::string& yTitle, bool minorLabels,
              double shadeA = 0, double shadeB = 0) {
  g.rect(f.x0, f.y0, f.w, f.h, "fill=\"white\" stroke=\"#222\" stroke-width=\"1\"");
  if (shadeB > shadeA) {
    const double a = f.px(std::max(shadeA, f.xa)), b = f.px(std::min(shadeB, f.xb));
    g.rect(a, f.y0, b - a, f.h, "fill=\"#fff4d6\" stroke=\"none\"");
  }
  // x ticks
  if (f.logX) {
    const int d0 = int(std::floor(std::log10(f.xa) + 1e-9)), d1 = int(std::ceil(std::log10(f.xb) - 1e-9));
    for (int d = d0; d <= d1; ++d)
      for (int m = 1; m <= 9; ++m) {
        const double x = m * std::pow(10.0, d);
        if (!f.insideX(x)) continue;
        const double X = f.px(x);
        if (m == 1) {
          g.line(X, f.y0, X, f.y0 + f.h, kGrid);
          g.line(X, f.y0 + f.h, X, f.y0 + f.h + 6, kAxis);
          g.text(X, f.y0 + f.h + 19, bytesLabel(x), std::string(kTickText) + " text-anchor=\"middle\"");
        } else {
          g.line(X, f.y0 + f.h, X, f.y0 + f.h + 3, kAxis);
          if (minorLabels && (m == 2 || m == 5))
            g.text(X, f.y0 + f.h + 17, bytesLabel(x), "font-size=\"9\" fill=\"#777\" text-anchor=\"middle\"");
        }
      }
  } else {
    const double step = niceStep(f.xb - f.xa, 5);
    for (double x = std::ceil(f.xa / step) * step; x <= f.xb * (1 + 1e-9); x += step) {
      const double X = f.px(x);
      g.line(X, f.y0, X, f.y0 + f.h, kGrid);
      g.line(X, f.y0 + f.h, X, f.y0 + f.h + 4, kAxis);
      g.text(X, f.y0 + f.h + 15, bytesLabel(x), "font-size=\"10\" fill=\"#333\" text-anchor=\"middle\"");
    }
  }
  // y ticks
  if (f.logY) {
    const int d0 = int(std::floor(std::log10(f.ya) + 1e-9)), d1 = int(std::ceil(std::log10(f.yb) - 1e-9));
    for (int d = d0; d <= d1; ++d)
      for (int m = 1; m <= 9; ++m) {
        const double y = m * std::pow(10.0, d);
        if (y < f.ya * (1 - 1e-9) || y > f.yb * (1 + 1e-9)) continue;
        const double Y = f.py(y);
        if (m == 1) {
          g.line(f.x0, Y, f.x0 + f.w, Y, kGrid);
          g.line(f.x0 - 5, Y, f.x0, Y, kAxis);
          g.text(f.x0 - 8, Y + 4, d < 0 ? num(y, -d) : num(y, 0), std::string(kTickText) + " text-anchor=\"end\"");
        } else {
          g.line(f.x0 - 3, Y, f.x0, Y, kAxis);
        }
      }
  } else {
    const double step = niceStep(f.yb - f.ya, 5);
    const int dec = stepDecimals(step);
    for (double y = f.ya; y <= f.yb * (1 + 1e-9) + 1e-12; y += step) {
      const double Y = f.py(y);
      g.line(f.x0, Y, f.x0 + f.w, Y, kGrid);
      g.line(f.x0 - 5, Y, f.x0, Y, kAxis);
      g.text(f.x0 - 8, Y + 4, num(y, dec), std::string(kTickText) + " text-anchor=\"end\"");
    }
  }
  g.rect(f.x0, f.y0, f.w, f.h, "fill=\"none\" stroke=\"#222\" stroke-width=\"1\"");
  if (!xTitle.empty())
    g.text(f.x0 + f.w / 2, f.y0 + f.h + 38, xTitle, "font-size=\"13\" fill=\"#111\" text-anchor=\"middle\"");
  if (!yTitle.empty()) {
    const double cx = f.x0 - 52, cy = f.y0 + f.h / 2;
    g.s << "<text x=\"" << num(cx) << "\" y=\"" << num(cy) << "\" font-size=\"13\" fill=\"#111\" "
        << "text-anchor=\"middle\" transform=\"rotate(-90 " << num(cx) << " " << num(cy) << ")\">" << xmlEscape(yTitle)
        << "</text>\n";
  }
}

// A polyline through the points inside the frame's x range, y clipped to the frame.
void drawCurve(Svg& g, const Frame& f, const std::vector<RdPoint>& pts, bool hausdorff, const std::string& style) {
  g.s << "<polyline fill=\"none\" " << style << " points=\"";
  for (const RdPoint& p : pts) {
    if (!f.insideX(double(p.bytes))) continue;
    const double v = hausdorff ? p.max_e4 : p.rms_e4;
    const double Y = std::max(f.y0, std::min(f.y0 + f.h, f.py(v)));
    g.s << num(f.px(double(p.bytes))) << "," << num(Y) << " ";
  }
  g.s << "\"/>\n";
}

void drawDots(Svg& g, const Frame& f, const std::vector<RdPoint>& pts, bool hausdorff, const std::string& color,
              bool labels) {
  for (const RdPoint& p : pts) {
    if (!f.insideX(double(p.bytes))) continue;
    const double v = hausdorff ? p.max_e4 : p.rms_e4;
    const double X = f.px(double(p.bytes)), Y = f.py(v);
    if (Y < f.y0 - 0.5 || Y > f.y0 + f.h + 0.5) continue;
    const bool levelEnd = p.chunkEnd && p.phase == RdPhase::Octree;
    const bool geometryEnd = p.chunkEnd && p.phase != RdPhase::Octree;
    if (levelEnd || geometryEnd) {
      g.s << "<circle cx=\"" << num(X) << "\" cy=\"" << num(Y) << "\" r=\"4.5\" fill=\"white\" stroke=\"" << color
          << "\" stroke-width=\"1.8\"/>\n";
      if (labels) {
        const std::string t = levelEnd ? "L" + std::to_string(p.level) : p.phase == RdPhase::Normals ? "N" : "T";
        g.text(X + 5, Y - 7, t, "font-size=\"10\" fill=\"#444\"");
      }
    } else {
      g.s << "<circle cx=\"" << num(X) << "\" cy=\"" << num(Y) << "\" r=\"1.8\" fill=\"" << color << "\"/>\n";
    }
  }
}

double maxOf(const std::vector<RdPoint>& pts, bool hausdorff, std::size_t fromBytes = 0) {
  double m = 0;
  for (const RdPoint& p : pts)
    if (p.bytes >= fromBytes) m = std::max(m, hausdorff ? p.max_e4 : p.rms_e4);
  return m;
}

}  // namespace

std::string rdSvg(const std::vector<RdPoint>& points, const RdPlotInfo& info) {
  const double W = 960, H = 780;
  Svg g;
  g.s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
      << " " << H << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  g.text(W / 2, 28, "Rate-distortion: " + info.model, "font-size=\"19\" font-weight=\"bold\" text-anchor=\"middle\"");
  std::string sub = withCommas(info.totalBytes) + " bytes in all: " + std::to_string(info.levels) + " octree levels (" +
                    withCommas(info.octreeBytes) + " bytes)";
  if (info.totalBytes > info.octreeBytes)
    sub += " + geometry (" + withCommas(info.totalBytes - info.octreeBytes) + " bytes)";
  g.text(W / 2, 48, sub, "font-size=\"12\" fill=\"#444\" text-anchor=\"middle\"");
  if (!info.note.empty()) g.text(W / 2, 64, info.note, "font-size=\"11\" fill=\"#666\" text-anchor=\"middle\"");

  if (points.empty()) {
    g.text(W / 2, H / 2, "no prefix of this stream decodes to a surface", "font-size=\"14\" text-anchor=\"middle\"");
    g.s << "</svg>\n";
    return g.s.str();
  }
  // Log byte axis from the 1-2-5 step below the first point to the one above the last.
  const double bmin = double(points.front().bytes), bmax = double(std::max(info.totalBytes, points.back().bytes));
  auto step125 = [](double v, bool up) {
    const double d = std::pow(10.0, std::floor(std::log10(v)));
    const double m[4] = {1, 2, 5, 10};
    if (up) {
      for (double f : m)
        if (f * d >= v * (1 - 1e-12)) return f * d;
      return 10 * d;
    }
    for (int i = 3; i >= 0; --i)
      if (m[i] * d <= v * (1 + 1e-12)) return m[i] * d;
    return d;
  };
  const double xa = step125(std::max(1.0, bmin), false);
  double xb = step125(bmax, true);
  if (xb <= xa) xb = xa * 10;
  const bool fewDecades = std::log10(xb / xa) <= 3.01;

  const std::string rmsColor = "#1f5fbf", hdColor = "#c0392b";
  Frame top{90, 90, 830, 360, true, xa, xb, 0, 1};
  // The first prefixes (a handful of coarse cells) are far off; scaling the
  // RMS axis to them would flatten everything after. The scale starts at the
  // first prefix whose mesh has 1% of the final face count; earlier points
  // are drawn as arrows on the top edge (the Hausdorff panel shows them all).
  std::size_t scaleFrom = 0;
  for (const RdPoint& p : points)
    if (p.faces * 100 >= points.back().faces) {
      scaleFrom = p.bytes;
      break;
    }
  const double rmsTop = maxOf(points, false, scaleFrom) * 1.05;
  top.yb = niceStep(rmsTop, 5) * 5;
  if (rmsTop > top.yb) top.yb += niceStep(top.yb, 5);
  std::size_t offScale = 0;
  double offMax = 0;
  for (const RdPoint& p : points)
    if (p.rms_e4 > top.yb) ++offScale, offMax = std::max(offMax, p.rms_e4);
  // Hausdorff on a log axis: it falls by orders of magnitude, and its late
  // values (where the surface is right but a few spots are not) matter.
  Frame bottom{90, 540, 830, 170, true, xa, xb, 1, 10};
  bottom.logY = true;
  {
    double lo = 0, hi = 0;
    for (const RdPoint& p : points)
      if (p.max_e4 > 0) lo = lo > 0 ? std::min(lo, p.max_e4) : p.max_e4, hi = std::max(hi, p.max_e4);
    if (hi > 0) {
      bottom.ya = std::pow(10.0, std::floor(std::log10(lo)));
      bottom.yb = std::pow(10.0, std::ceil(std::log10(hi)));
      if (bottom.yb <= bottom.ya) bottom.yb = bottom.ya * 10;
    }
  }
  if (!(top.yb > 0)) top.yb = 1;

  const std::string yTitle =
      "distortion (\xC3\x97"
      "1e-4 of bbox diagonal)";
  const double shadeEnd = info.totalBytes > info.octreeBytes ? double(info.totalBytes) : 0.0;
  drawAxes(g, top, "bytes received (log scale)", yTitle, fewDecades, double(info.octreeBytes), shadeEnd);
  drawAxes(g, bottom, "bytes received (log scale)",
           "\xC3\x97"
           "1e-4 of diagonal (log)",
           fewDecades, double(info.octreeBytes), shadeEnd);
  // Level-end guides in the top panel.
  for (const RdPoint& p : points)
    if (p.chunkEnd && p.phase == RdPhase::Octree)
      g.line(top.px(double(p.bytes)), top.y0, top.px(double(p.bytes)), top.y0 + top.h,
             "stroke=\"#bbb\" stroke-width=\"0.6\" stroke-dasharray=\"2,3\"");
  drawCurve(g, top, points, false, "stroke=\"" + rmsColor + "\" stroke-width=\"2\"");
  drawDots(g, top, points, false, rmsColor, true);
  if (offScale) {
    for (const RdPoint& p : points)
      if (p.rms_e4 > top.yb) {
        const double X = top.px(double(p.bytes)), Y = top.y0 + 2;
        g.s << "<path d=\"M" << num(X - 4) << "," << num(Y + 8) << " L" << num(X) << "," << num(Y) << " L" << num(X + 4)
            << "," << num(Y + 8) << " Z\" fill=\"" << rmsColor << "\"/>\n";
      }
    g.text(top.x0 + 250, top.y0 - 8,
           "(\xE2\x96\xB2 " + std::to_string(offScale) + (offScale == 1 ? " early prefix" : " early prefixes") +
               " above the scale, up to " + num(offMax, 0) + ")",
           "font-size=\"11\" fill=\"#444\"");
  }
  drawCurve(g, bottom, points, true, "stroke=\"" + hdColor + "\" stroke-width=\"1.8\" stroke-dasharray=\"6,4\"");
  drawDots(g, bottom, points, true, hdColor, false);
  // Panel titles and legend.
  g.text(top.x0, top.y0 - 8, "RMS distance (symmetric, Metro)",
         "font-size=\"13\" font-weight=\"bold\" fill=\"" + rmsColor + "\"");
  g.text(bottom.x0, bottom.y0 - 8, "Hausdorff distance (symmetric maximum)",
         "font-size=\"13\" font-weight=\"bold\" fill=\"" + hdColor + "\"");
  {
    // Legend, right-aligned on the Hausdorff panel's title row: it holds for both panels.
    const double ly = bottom.y0 - 12, lx = bottom.x0 + bottom.w - 440;
    g.s << "<circle cx=\"" << num(lx) << "\" cy=\"" << num(ly - 4) << "\" r=\"4.5\" fill=\"white\" stroke=\"#555\" "
        << "stroke-width=\"1.8\"/>\n";
    g.text(lx + 9, ly, "end of octree level Lk (N, T: geometry chunks)", "font-size=\"11\" fill=\"#333\"");
    g.rect(lx + 268, ly - 9, 12, 10, "fill=\"#fff4d6\" stroke=\"#e6cf8f\"");
    g.text(lx + 285, ly, "geometry phase (residuals)", "font-size=\"11\" fill=\"#333\"");
  }

  // Inset: close-up of the geometry phase on a linear byte axis (as the paper's Figure 4).
  std::vector<RdPoint> geo;
  for (const RdPoint& p : points)
    if (p.bytes >= info.octreeBytes && info.totalBytes > info.octreeBytes) geo.push_back(p);
  if (geo.size() >= 3) {
    Frame in{600, 112, 300, 150, false, double(info.octreeBytes), double(info.totalBytes), 0, 1};
    const double hi = maxOf(geo, false) * 1.08;
    in.yb = niceStep(hi, 4) * 4;
    if (hi > in.yb) in.yb += niceStep(in.yb, 4);
    if (!(in.yb > 0)) in.yb = 1;
    g.rect(in.x0 - 48, in.y0 - 20, in.w + 60, in.h + 60, "fill=\"white\" stroke=\"#aaa\"");
    drawAxes(g, in, "", "", false);
    g.text(in.x0 + in.w / 2, in.y0 - 6, "geometry phase close-up (linear bytes)",
           "font-size=\"11\" fill=\"#333\" text-anchor=\"middle\"");
    drawCurve(g, in, geo, false, "stroke=\"" + rmsColor + "\" stroke-width=\"1.8\"");
    drawDots(g, in, geo, false, rmsColor, true);
  }
  g.s << "</svg>\n";
  return g.s.str();
}

}  // namespace isoz
