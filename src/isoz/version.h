// Library and bitstream versions.
#pragma once

#include <string>

#include "isoz/core/format/stream_format.h"

namespace isoz {

constexpr int kVersionMajor = 0;
constexpr int kVersionMinor = 1;
constexpr int kVersionPatch = 0;

inline std::string versionString() {
  return std::to_string(kVersionMajor) + "." + std::to_string(kVersionMinor) + "." + std::to_string(kVersionPatch);
}
inline std::string formatVersionString() { return std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor); }

// Versions of OpenVDB, TBB and OpenMesh this build links (isoz library, not core).
std::string dependencyVersions();

}  // namespace isoz
