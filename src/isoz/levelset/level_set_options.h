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

// The widest half width the band is computed for locally (band_grid.h):
// narrow_band.h's blocks need halfWidth + the widest triangle / 2 <= 8
// voxels, and a whole decode's triangles are under 2 voxels wide (a quad's
// corners lie in the four cells around an edge), so up to 7 they go in as
// they are; wider triangles are cut (split_triangles.h). Wider bands go
// through OpenVDB's meshToLevelSet of the whole mesh.
constexpr float kMaxLocalHalfWidth = 7.0f;

}  // namespace isoz
