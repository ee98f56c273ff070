// What a decoded level set looks like (isoz decode -o x.vdb --half-width W
// --background B --no-compress; isoz.decode_to_grid). Plain C++: the isoz
// executable passes it to its tools module, which links OpenVDB.
#pragma once

#include <optional>

namespace isoz {

struct LevelSetOptions {
  float halfWidth = 3.0f;            // the narrow band's half width, in voxels
  std::optional<double> background;  // world units; halfWidth voxels when unset
  bool compress = true;              // OpenVDB's default file compression (Blosc when built with it, else zip)
};

// The widest half width the band of a whole decode is computed for brick by
// brick (narrow_band.h: halfWidth + the widest triangle / 2 <= 8 voxels);
// wider bands go through OpenVDB's meshToLevelSet of the whole mesh.
constexpr float kMaxLocalHalfWidth = 5.0f;

}  // namespace isoz
