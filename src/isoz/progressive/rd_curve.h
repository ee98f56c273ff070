// Rate-distortion curves of a progressive stream (standard C++ only).
//
// Where to cut a stream to measure it (planRdCuts), the measured points as
// CSV (writeRdCsv), and a hand-written SVG plot in the style of Figure 4 of
// Lee, Desbrun & Schroeder 2003 (rdSvg): distortion against bytes received on
// a logarithmic byte axis, the RMS curve with a close-up of the geometry
// phase, the Hausdorff distance in a panel of its own, level ends marked.
// Measuring the distortion itself (decode + Metro distance) is the caller's
// job: `isoz rd` does it with isoz/decoder.h and isoz/distance.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "isoz/core/format/stream_format.h"

namespace isoz {

// Which part of the stream a cut ends in.
enum class RdPhase : std::uint8_t {
  Header,    // before the first octree chunk is complete enough to show anything
  Octree,    // inside (or at the end of) an octree level chunk
  Normals,   // inside the normal-residual geometry chunk
  Tangents,  // inside the tangent-residual geometry chunk
};
const char* rdPhaseName(RdPhase phase);  // "header", "octree", "normals", "tangents"

struct RdCut {
  std::size_t bytes = 0;  // prefix length
  RdPhase phase = RdPhase::Header;
  int chunk = -1;         // index of the chunk the prefix ends in (-1: in the header)
  int level = -1;         // octree level of that chunk (-1 for geometry chunks)
  bool chunkEnd = false;  // the prefix ends exactly where the chunk ends
};

// Every chunk end, plus `perChunk` prefixes spread evenly inside each chunk
// (fewer where a chunk has fewer bytes), sorted by length, no length twice.
// The stream must be whole (it is parsed with allowPrefix to tolerate a cut
// tail, which then contributes its part like any chunk).
std::vector<RdCut> planRdCuts(const std::uint8_t* data, std::size_t size, int perChunk = 12);

// One measured prefix.
struct RdPoint {
  std::size_t bytes = 0;
  double fraction = 0;                   // bytes / stream size
  int levelsComplete = 0;                // octree level chunks fully decoded
  std::size_t verticesWithGeometry = 0;  // vertices whose first (normal) residual arrived
  std::size_t tangentsDecoded = 0;       // ... and whose tangent residuals arrived too
  double rms_e4 = 0, max_e4 = 0;         // symmetric Metro RMS and Hausdorff, 1e-4 of the reference's bbox diagonal
  std::size_t vertices = 0, faces = 0;   // of the decoded mesh
  RdPhase phase = RdPhase::Octree;
  int level = -1;         // octree level chunk the prefix ends in (-1: geometry)
  bool chunkEnd = false;  // at the end of a chunk (an octree level end is marked in the plot)
};

// Header line, then one line per point. Columns: bytes, fraction,
// levels_complete, vertices_with_geometry, rms_e4, max_e4, vertices, faces,
// tangents_decoded, phase, level, chunk_end.
void writeRdCsv(std::ostream& out, const std::vector<RdPoint>& points);

struct RdPlotInfo {
  std::string model;  // shown in the title
  std::string note;   // a second line under the title (reference, sampling), may be empty
  std::size_t totalBytes = 0;
  std::size_t octreeBytes = 0;  // where the geometry phase starts (== totalBytes without geometry)
  int levels = 0;
};

// A self-contained SVG document (about 960 x 760 px).
std::string rdSvg(const std::vector<RdPoint>& points, const RdPlotInfo& info);

}  // namespace isoz
