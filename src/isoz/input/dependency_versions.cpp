#include <OpenMesh/Core/System/config.h>
#include <openvdb/version.h>
#include <tbb/version.h>

#include "isoz/version.h"

namespace isoz {

std::string dependencyVersions() {
  return std::string("OpenVDB ") + OPENVDB_LIBRARY_VERSION_STRING + ", oneTBB " + TBB_VERSION_STRING + ", OpenMesh " +
         std::to_string(OM_GET_VER) + "." + std::to_string(OM_GET_MAJ);
}

}  // namespace isoz
