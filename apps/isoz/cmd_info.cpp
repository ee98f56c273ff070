// isoz info: what an .isoz file holds, decoded and measured.
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "command.h"
#include "format_util.h"
#include "isoz/decoder.h"
#include "isoz/report/stream_report.h"
#include "isoz/sequence.h"
#include "sequence_commands.h"
#include "stream_file.h"

namespace isoz::cli {
namespace {

struct InfoArgs {
  std::string file;
  bool json = false;
};

int runInfo(const InfoArgs& a) {
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  if (isSequence(bytes.data(), bytes.size())) return sequenceInfo(a.file, bytes, a.json);
  const DecodedSurface surface = decodeSurface(bytes.data(), bytes.size());
  const Decoded& d = surface.decoded;
  report::StreamSummary s;
  s.header = d.header;
  s.stats = d.stats;
  s.vertices = surface.mesh.vertexCount();
  if (a.json) {
    std::cout << toJson(s).dump(2) << "\n";
    return 0;
  }
  const StreamHeader& h = d.header;
  const auto& A = h.transform.affine;
  std::cout << "file            " << a.file << " (isoz bitstream " << int(h.versionMajor) << "." << int(h.versionMinor)
            << ")\n"
            << "grid            " << (h.gridName.empty() ? "(unnamed)" : h.gridName) << ", " << sourceName(h.source)
            << "\n"
            << "iso             " << h.iso << " (inside " << insideName(h.inside) << ")\n"
            << "domain          " << h.domain.pointsPerAxis() << "^3 points (" << h.domain.levels
            << " levels), origin (" << h.domain.origin[0] << ", " << h.domain.origin[1] << ", " << h.domain.origin[2]
            << ")\n"
            << "voxel size      " << A[0] << " x " << A[5] << " x " << A[10]
            << (h.transform.isScaleTranslate() ? "" : " (general affine transform)") << "\n"
            << "contexts        " << schemeName(h.scheme)
            << (h.scheme == ContextScheme::Isoz ? " (mixed geometry, ranked bins)" : "") << "\n";
  printRateTable(std::cout, s);
  return 0;
}

}  // namespace

void addInfoCommand(CommandRegistry& registry) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* c =
      registry.add("info", "Decode an .isoz file (or an .isozs sequence) and report its contents, sizes and rates.",
                   [a] { return runInfo(*a); });
  c->add_option("file", a->file, "An .isoz file, or an .isozs sequence (every frame is decoded)")->required();
  c->add_flag("--json", a->json,
              "One JSON object: vertices (of the final mesh), levels, bytes_total/sign/leaf/geometry/header, "
              "bits_per_vertex {connectivity, sign, leaf, geometry, total}, per_level. A sequence: bytes, "
              "key_frames, vertices, bits_per_vertex, and frames [{frame, key, bytes, motion_bytes, stream_bytes, "
              "vertices, bits_per_vertex}]");
}

}  // namespace isoz::cli
