// Which STL a file is. Binary STL: an 80-byte header, a uint32 triangle count
// N, 50 bytes per triangle: exactly 84 + 50 x N bytes. ASCII STL: "solid",
// then one "facet" per triangle. Many binary exporters begin the header with
// "solid" too, so the size decides, not the word (as OpenMesh's reader also
// decides). OpenMesh's reader merges corners with equal coordinates into
// shared vertices (a binary STL shares none) and passes on no triangle with
// two equal corners: the counts here tell how many it left out.
#pragma once

#include <cstdint>
#include <string>

namespace isoz {

struct StlLayout {
  bool binary = false;
  std::uint64_t triangles = 0;  // binary: the stated count; ASCII: the "facet" keywords
};

// Throws MeshIOError (naming `shownName`) for an empty file, or one that is
// neither binary by its size nor ASCII by its first word.
StlLayout stlLayout(const std::string& file, const std::string& shownName);

}  // namespace isoz
