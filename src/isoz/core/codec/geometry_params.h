// Geometry quantisation parameters: bin counts and the global range of each
// local-frame axis, as the normal chunk starts (docs/FORMAT.md, "The geometry
// streams"). Shared by the encoder and the decoder.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// Bin counts and the global range of each frame axis, as the normal chunk starts.
struct GeometryParams {
  int binsTangent = 6, binsNormal = 20;
  std::array<float, 3> lo{}, hi{};
  static constexpr std::size_t kBytes = 2 + 6 * 4;

  int bins(int axis) const { return axis == 2 ? binsNormal : binsTangent; }
  int quantize(int axis, double r) const {
    const double width = double(hi[axis]) - double(lo[axis]);
    if (!(width > 0)) return 0;
    const int q = int(std::floor((r - double(lo[axis])) / width * bins(axis)));
    return q < 0 ? 0 : (q >= bins(axis) ? bins(axis) - 1 : q);
  }
  double dequantize(int axis, int q) const {
    const double width = double(hi[axis]) - double(lo[axis]);
    return double(lo[axis]) + (q + 0.5) * width / bins(axis);
  }
  NormalNeighbourhood neighbourhood(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices,
                                    const std::vector<Vec3>& normals) const {
    return NormalNeighbourhood(
        octree, vertices, normals, [this](int q) { return dequantize(2, q); },
        [this](double r) { return quantize(2, r); }, binsNormal);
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
