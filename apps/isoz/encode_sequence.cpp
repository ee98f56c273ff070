// isoz encode --sequence: frames (one input file each) -> one .isozs file.
//
// Frames are read, built and coded one at a time: memory holds the frame
// being coded and the previous frame's octree (the reference), whatever the
// number of frames.
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "batch.h"
#include "command.h"
#include "encode_args.h"
#include "format_util.h"
#include "isoz/encode.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/stream_report.h"
#include "isoz/sequence.h"
#include "process_stats.h"

namespace isoz::cli {

int encodeSequence(const EncodeArgs& a) {
  const std::vector<std::string> inputs = expandInputs(a.inputs);
  if (a.output.empty()) throw UsageError("--sequence writes one file: give it with -o anim.isozs");
  if (a.output.back() == '/') throw UsageError("--sequence writes one file, not a folder: -o anim.isozs");
  for (const std::string& in : inputs) checkOptionsApply(a, in);
  const InputOptions opt = inputOptions(a);
  const InputEncodeOptions options = encodeOptions(a);
  auto progress = [&](const std::string& what) {
    if (options.progress) options.progress(what);
  };

  struct FrameRow {
    std::string input;
    bool key = true;
    std::string coding;  // the candidate chosen (frame_candidates.h)
    std::size_t bytes = 0, octreeBytes = 0, geometryBytes = 0, motionBytes = 0, vertices = 0;
    double seconds = 0;
    bool empty = false;                              // no surface (FrameRow::emptyReason said why)
    std::vector<SequenceCandidateStats> candidates;  // what the encoder weighed
  };
  std::vector<FrameRow> rows;
  std::size_t emptyFrames = 0;
  Stopwatch total;
  SequenceOptions so;
  so.keyInterval = a.keyInterval;
  so.motion = !a.noMotion;
  so.keepCheaper = !a.alwaysInter;
  so.geometryReference = !a.noGeometryReference;
  so.referenceTangents = !a.noReferenceTangents;
  so.tangentFlags = a.tangentFlags;
  so.smoothMotion = !a.noSmoothMotion;
  so.refinedReferences = !a.noRefinedReferences;
  so.clampedTangents = !a.noClampedTangents;
  so.motionBlockLog2 = a.motionBlockLog2;
  try {
    so.validate();  // before the first frame is read; the messages name the options as the command line does
  } catch (const std::invalid_argument& e) { throw UsageError(e.what()); }
  InputSequenceEncoder sequence(std::uint32_t(inputs.size()), options, so);
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    Stopwatch t;
    FrameRow row;
    row.input = inputs[f];
    InputGrid in;
    try {
      in = loadInput(inputs[f], opt);
    } catch (const InputError& e) {
      throw InputError("frame " + std::to_string(f) + " (" + inputs[f] + "): " + e.what());
    }
    const InputSequenceEncoder::Frame frame = sequence.add(in, /*countVertices=*/true);
    const SequenceFrameStats& s = frame.stats;
    row.empty = !frame.emptyReason.empty();
    if (row.empty) ++emptyFrames;
    if (row.empty && !a.json && !a.quiet)
      std::cerr << "isoz: note: frame " << f << " (" << inputs[f] << "): " << frame.emptyReason
                << ": an empty frame (no vertices)\n";
    row.vertices = frame.meshVertices;
    row.key = s.key;
    row.coding = s.coding;
    row.bytes = s.stream.totalBytes;
    row.geometryBytes = s.stream.geometryChunkBytes;
    row.motionBytes = s.motionBytes;
    row.bytes += s.motionBytes;
    row.octreeBytes = row.bytes - row.geometryBytes - row.motionBytes;
    row.candidates = s.candidates;
    row.seconds = t.seconds();
    progress("frame " + std::to_string(f + 1) + "/" + std::to_string(inputs.size()) + " " +
             (s.key ? "key  " : "inter") + " " + bytesText(row.bytes) + ", " + withCommas(row.vertices) +
             " vertices, " + fixed(8.0 * double(row.bytes) / double(std::max<std::size_t>(row.vertices, 1)), 2) +
             " b/v, " + secondsText(row.seconds));
    rows.push_back(row);
  }
  const std::vector<std::uint8_t>& bytes = sequence.bytes();
  {
    std::ofstream out(a.output, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) throw UsageError("cannot write " + a.output);
  }

  std::size_t keys = 0, vertices = 0;
  for (const FrameRow& r : rows) keys += r.key, vertices += r.vertices;
  if (a.json) {
    // Each frame's stream's "header" and "chunks", as `isoz info --json` gives them.
    const ParsedSequence written = parseSequence(bytes.data(), bytes.size());
    nlohmann::json frames = nlohmann::json::array();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const FrameRow& r = rows[k];
      nlohmann::json candidates = nlohmann::json::array();
      for (const SequenceCandidateStats& c : r.candidates) {
        nlohmann::json j = {{"name", c.name}, {"bytes", c.bytes}, {"cost", c.cost}, {"refused", c.refused}};
        if (c.distortion >= 0) {
          j["distortion_vox2"] = c.distortion;
          j["largest_offset_vox"] = c.largestOffset;
          j["beyond_bound"] = c.beyondBound;
          if (c.largestSlide >= 0) j["largest_slide_vox"] = c.largestSlide, j["beyond_slide"] = c.beyondSlide;
          j["zero_area_faces"] = c.zeroAreaFaces;
        }
        candidates.push_back(j);
      }
      frames.push_back({{"input", r.input},
                        {"key", r.key},
                        {"coding", r.coding},
                        {"bytes", r.bytes},
                        {"octree_bytes", r.octreeBytes},
                        {"geometry_bytes", r.geometryBytes},
                        {"motion_bytes", r.motionBytes},
                        {"vertices", r.vertices},
                        {"empty", r.empty},
                        {"bits_per_vertex", 8.0 * double(r.bytes) / double(std::max<std::size_t>(r.vertices, 1))},
                        {"candidates", candidates},
                        {"seconds", r.seconds}});
      const SequenceFrameView& v = written.frames.at(k);
      frames.back().update(report::toJson(parseStream(bytes.data() + v.offset, v.length)));
    }
    std::cout << report::jsonDump(nlohmann::json{{"output", a.output},
                                                 {"bytes", bytes.size()},
                                                 {"frames", frames},
                                                 {"key_interval", a.keyInterval},
                                                 {"seconds", total.seconds()},
                                                 {"peak_memory_bytes", peakMemoryBytes()}},
                                  2)
              << "\n";
    return 0;
  }
  if (a.quiet) return 0;  // -q: no summary either (as zstd -q); --json, asked for, still prints
  std::cout << "frames          " << rows.size() << " (" << keys << " key, " << rows.size() - keys
            << " inter; a key frame every " << a.keyInterval << ")"
            << (emptyFrames ? ", " + std::to_string(emptyFrames) + " of them empty" : std::string()) << "\n"
            << "vertices        " << withCommas(vertices) << " over all frames\n"
            << "rate            " << fixed(8.0 * double(bytes.size()) / double(std::max<std::size_t>(vertices, 1)), 2)
            << " bits/vertex\n"
            << "output          " << a.output << " (" << bytesText(bytes.size()) << ")\n"
            << "time            " << secondsText(total.seconds()) << "\n"
            << "peak memory     " << fixed(peakMemoryBytes() / 1048576.0, 1) << " MiB\n";
  return 0;
}

}  // namespace isoz::cli
