// Geometry quantisation parameters: bin counts and the global range of each
// local-frame axis, as the normal chunk starts (docs/FORMAT.md, "The geometry
// streams"). Shared by the encoder and the decoder.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// The tangent error that goes with a normal error (both in voxels) when only
// the normal one is asked for: the rule from the sweep in docs/notes/2026-12-benchmark-rounds.md.
inline double tangentErrorFor(double normalError) { return 2.5 * normalError; }

// Bin counts and the global range of each frame axis, as the normal chunk starts.
struct GeometryParams {
  int binsTangent = 6, binsNormal = 20;
  std::array<float, 3> lo{}, hi{};
  static constexpr std::size_t kBytes = 2 + 6 * 4;

  int bins(int axis) const { return axis == 2 ? binsNormal : binsTangent; }
  AxisQuantizer quantizer(int axis) const {
    return {double(lo[std::size_t(axis)]), double(hi[std::size_t(axis)]) - double(lo[std::size_t(axis)]), bins(axis)};
  }
  int quantize(int axis, double r) const { return quantizer(axis)(r); }
  std::vector<double> values(int axis) const {
    std::vector<double> v(std::size_t(bins(axis)));
    for (int q = 0; q < bins(axis); ++q) v[std::size_t(q)] = dequantize(axis, q);
    return v;
  }
  double dequantize(int axis, int q) const {
    const double width = double(hi[axis]) - double(lo[axis]);
    return double(lo[axis]) + (q + 0.5) * width / bins(axis);
  }
  // neighbours: earlierFaceNeighbours of the vertices; frames: theirs (both kept by reference).
  NormalNeighbourhood neighbourhood(const std::vector<std::uint32_t>& neighbours, const VertexFrames& frames) const {
    return NormalNeighbourhood(neighbours, frames, values(2), quantizer(2));
  }
  TangentNeighbourhood tangentNeighbourhood(const std::vector<std::uint32_t>& neighbours,
                                            const VertexFrames& frames) const {
    return TangentNeighbourhood(neighbours, frames, {values(0), values(1)}, {quantizer(0), quantizer(1)});
  }
  // Bins and ranges for a largest quantisation error: `normalError` along the
  // normal, `tangentError` along each tangent, in voxels (lattice units), given
  // the largest |residual| of each axis. Every axis gets an odd number of bins
  // of width 2 x its error, centred on the prediction (a mid-tread quantiser:
  // the middle bin decodes to the predicted position exactly), at least 3 and
  // at most 255 (wider bins then, covering the residuals). The two tangent axes
  // share one bin count and width. The decoder needs nothing new: the bins and
  // ranges are sent as always.
  void chooseForError(double normalError, double tangentError, const std::array<double, 3>& maxAbs) {
    auto bins = [](double m, double width) {
      const double k = std::ceil(std::max(0.0, m / width - 0.5));
      return k >= 127 ? 255 : std::max(3, 2 * int(k) + 1);
    };
    auto set = [this](int a, int b, double width) {
      lo[std::size_t(a)] = float(-0.5 * b * width);
      hi[std::size_t(a)] = float(0.5 * b * width);
    };
    binsNormal = bins(maxAbs[2], 2 * normalError);
    set(2, binsNormal, binsNormal == 255 ? std::max(2 * normalError, 2 * maxAbs[2] / 254.0) : 2 * normalError);
    binsTangent = std::max(bins(maxAbs[0], 2 * tangentError), bins(maxAbs[1], 2 * tangentError));
    const double wt =
        binsTangent == 255 ? std::max(2 * tangentError, 2 * std::max(maxAbs[0], maxAbs[1]) / 254.0) : 2 * tangentError;
    set(0, binsTangent, wt);
    set(1, binsTangent, wt);
  }
  void write(ByteWriter& w) const {
    w.u8(std::uint8_t(binsTangent));
    w.u8(std::uint8_t(binsNormal));
    for (float v : lo) w.f32(v);
    for (float v : hi) w.f32(v);
  }
  static GeometryParams read(ByteReader& r) {
    GeometryParams p;
    p.binsTangent = r.u8();
    p.binsNormal = r.u8();
    for (float& v : p.lo) v = r.f32();
    for (float& v : p.hi) v = r.f32();
    if (p.binsTangent < 2 || p.binsNormal < 2) throw FormatError("corrupted stream: geometry bin count below 2");
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(p.lo[a]) || !std::isfinite(p.hi[a]) || p.hi[a] < p.lo[a])
        throw FormatError("corrupted stream: invalid geometry range");
    return p;
  }
};

}  // namespace isoz
