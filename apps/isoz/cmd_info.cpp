// isoz info: what an .isoz file holds, decoded and measured.
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "command.h"
#include "format_util.h"
#include "isoz/decoder.h"
#include "isoz/report/headers_fields.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/stream_layout_fields.h"
#include "isoz/report/stream_report.h"
#include "isoz/sequence.h"
#include "sequence_commands.h"
#include "stream_file.h"

namespace isoz::cli {
namespace {

struct InfoArgs {
  std::string file;
  bool json = false;
  bool headers = false;  // --headers: the header and chunk table only, a cut file too
};

// --headers of an .isoz file: parsed as a prefix, decoded not at all.
int streamHeadersInfo(const InfoArgs& a, const std::vector<std::uint8_t>& bytes) {
  const ParsedStream p = parseStream(bytes.data(), bytes.size(), true);
  if (a.json) {
    report::JsonBuilder b;  // the fields isoz-decode's --headers prints too
    b.beginObject();
    report::writeStreamHeaders(b, a.file, bytes.size(), p);
    b.endObject();
    std::cout << report::jsonDump(b.take(), 2) << "\n";
    return 0;
  }
  std::cout << report::streamHeadersText(a.file, bytes.size(), p);  // as isoz-decode's --headers prints it
  return 0;
}

int runInfo(const InfoArgs& a) {
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  if (isSequence(bytes.data(), bytes.size())) return sequenceInfo(a.file, bytes, a.json, a.headers);
  if (a.headers) return streamHeadersInfo(a, bytes);
  const DecodedSurface surface = decodeSurface(bytes.data(), bytes.size());
  const Decoded& d = surface.decoded;
  report::StreamSummary s;
  s.header = d.header;
  s.stats = d.stats;
  s.vertices = surface.mesh.vertexCount();
  s.layout = parseStream(bytes.data(), bytes.size());  // whole and intact: the decode refused anything else
  if (a.json) {
    std::cout << report::jsonDump(toJson(s), 2) << "\n";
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
            << "contexts        " << schemeName(h.features.scheme)
            << (h.features.scheme == ContextScheme::Isoz ? " (mixed geometry, ranked bins)" : "") << "\n"
            << "header          " << report::streamLayoutLine(*s.layout) << "\n";
  printRateTable(std::cout, s);
  return 0;
}

}  // namespace

void addInfoCommand(CommandRegistry& registry) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* c =
      registry.add("info", "Decode an .isoz file (or an .isozs sequence) and report its contents, sizes and rates.",
                   [a] { return runInfo(*a); });
  c->add_option("file", a->file,
                "An .isoz file, or an .isozs sequence (every frame is decoded). A file cut short is an error "
                "(one line, exit 1) unless --headers is given; a corrupt one always is")
      ->required();
  c->add_flag("--json", a->json,
              "One JSON object: vertices (of the final mesh), levels, bytes_total/sign/leaf/geometry/header, "
              "bits_per_vertex {connectivity, sign, leaf, geometry, total}, per_level, and what the stream's "
              "header and chunk table say: header {format_version, format_minor, levels, brick_level, scheme, "
              "contexts_byte, contexts_bits [names], features_field, features_bits [names], chunk_count, bytes}, "
              "chunks [{type, name, offset, bytes, bytes_present, complete}]. A sequence: bytes, frame_count, "
              "complete, key_frames, vertices, bits_per_vertex, and frames [{frame, kind (key or inter), key, "
              "empty (no vertices), offset, bytes, motion_bytes, motion_block_bytes, motion_field_bytes, "
              "stream_bytes, stream_bytes_present, complete, vertices, bits_per_vertex, header, chunks}]");
  c->add_flag("--headers", a->headers,
              "Read only the framing, the headers and the chunk tables (their CRCs checked), decode nothing: "
              "no vertices, bits_per_vertex or empty. A file cut short is reported as far as it goes, with "
              "complete false (a frame cut in its stream header has no header and no chunks), exit status 0; "
              "a corrupt byte (a CRC that fails) is still one error line and exit status 1");
}

}  // namespace isoz::cli
