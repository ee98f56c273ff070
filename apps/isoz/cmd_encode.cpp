// isoz encode: input grid -> sign octree -> .isoz stream.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "batch.h"
#include "command.h"
#include "common_options.h"
#include "encode_args.h"
#include "format_util.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/encode.h"
#include "isoz/input.h"
#include "isoz/input/option_scope.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/stream_report.h"
#include "list_grids.h"
#include "process_stats.h"

namespace isoz::cli {
namespace {

std::string errorText(double e) {
  std::ostringstream o;
  o << e;
  return o.str();
}

std::array<int, 3> parseDims(const std::string& text) {
  std::array<int, 3> d{};
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> d[0] >> c1 >> d[1] >> c2 >> d[2]) || c1 != ',' || c2 != ',' || d[0] < 1 || d[1] < 1 || d[2] < 1 ||
      in.peek() != EOF)
    throw UsageError("--dims takes three positive integers NX,NY,NZ (got '" + text + "')");
  return d;
}

SampleType parseType(const std::string& t) {
  if (t == "u8") return SampleType::U8;
  if (t == "i16") return SampleType::I16;
  if (t == "u16") return SampleType::U16;
  if (t == "f32") return SampleType::F32;
  throw UsageError("--type must be u8, i16, u16 or f32 (got '" + t + "')");
}

std::string defaultOutput(const std::string& input) {
  std::string name = input.substr(input.find_last_of('/') + 1);
  for (const char* ext : {".gz", ".raw", ".vdb", ".ply", ".obj", ".off", ".stl"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      name.resize(name.size() - e.size());
  }
  return name + ".isoz";
}

}  // namespace

InputOptions inputOptions(const EncodeArgs& a) {
  InputOptions opt;
  opt.gridName = a.grid;
  if (a.isoGiven) opt.iso = a.iso;
  if (!a.inside.empty()) opt.inside = a.inside == "below" ? Inside::Below : Inside::Above;
  if (!a.dims.empty()) opt.dims = parseDims(a.dims);
  if (!a.type.empty()) opt.type = parseType(a.type);
  opt.resolution = a.resolution;
  if (a.sign == "closed")
    opt.sign = MeshSign::Closed;
  else if (a.sign == "winding")
    opt.sign = MeshSign::Winding;
  else if (a.sign == "shell")
    opt.sign = MeshSign::Shell;
  if (a.shellGiven && a.sign != "shell" && a.sign != "auto")
    throw UsageError("--shell sets the half-width of a shell: it goes with --sign shell or auto, not --sign " + a.sign);
  opt.shellHalfWidth = a.shell;
  if (a.vdbInProcess) {
    opt.vdbLimits.reset();
  } else {
    opt.vdbLimits->memoryBytes = std::uint64_t(a.vdbMemoryMiB * double(1 << 20));
    opt.vdbLimits->cpuSeconds = a.vdbSeconds;
  }
  return opt;
}

InputEncodeOptions encodeOptions(const EncodeArgs& a) {
  InputEncodeOptions o;
  EncodeOptions& enc = o.codec;
  enc.scheme = a.contexts == "paper" ? ContextScheme::Paper : ContextScheme::Isoz;
  enc.binsTangent = a.binsTangent;
  enc.binsNormal = a.binsNormal;
  if (a.nearestBins) enc.rdoTangent = 0, enc.rdoReferencedNormal = 0;
  enc.brickLevel = a.brickLevel;
  enc.threads = a.threads;
  if (a.errorGiven) enc.normalError = a.error;
  o.geometry = !a.noGeometry;
  if (!a.placement.empty()) o.placement = parsePlacement(a.placement);
  o.given.error = a.errorGiven;
  o.given.bins = a.binsGiven;
  try {
    o.validate();  // the messages name the options as the command line spells them (the default)
  } catch (const std::invalid_argument& e) { throw UsageError(e.what()); }
  if (!a.quiet && !a.json) o.progress = [](const std::string& what) { std::cerr << "isoz: " << what << "\n"; };
  return o;
}

void checkOptionsApply(const EncodeArgs& a, const std::string& path) {
  auto need = [&](bool given, InputKind kind, const char* option) {
    if (!given) return;
    try {
      input::requireOptionKind(path, kind, option);
    } catch (const InputError& e) { throw UsageError(e.what()); }
  };
  need(!a.grid.empty(), InputKind::Vdb, "--grid");
  need(a.listGrids, InputKind::Vdb, "--list-grids");
  need(!a.dims.empty(), InputKind::Raw, "--dims");
  need(!a.type.empty(), InputKind::Raw, "--type");
  need(a.resolutionGiven, InputKind::Mesh, "--resolution");
  need(a.signGiven, InputKind::Mesh, "--sign");
  need(a.shellGiven, InputKind::Mesh, "--shell");
}

namespace {

int runEncode(const EncodeArgs& a) {
  checkOptionsApply(a, a.input);
  const InputOptions opt = inputOptions(a);
  const InputEncodeOptions options = encodeOptions(a);
  const EncodeOptions& enc = options.codec;
  const std::string output = a.output.empty() ? defaultOutput(a.input) : a.output;
  auto progress = [&](const std::string& what) {
    if (options.progress) options.progress(what);
  };

  Stopwatch total;
  Stopwatch t;
  progress("loading " + a.input);
  InputGrid in = loadInput(a.input, opt);
  for (const std::string& note : in.notes) progress(note);
  for (const std::string& warning : in.warnings) {
    if (a.strict) throw InputError(warning + " (--strict)");
    std::cerr << "isoz: warning: " << (a.batch ? a.input + ": " : std::string()) << warning << "\n";
  }
  const double loadSeconds = t.seconds();
  const EncodedInput out = encodeInput(in, options);
  // Not an error: an empty frame of a simulation is data, and its stream
  // decodes to an empty mesh; but a user who expected a surface (a wrong
  // --iso, the wrong grid) has to hear of it, even with -q.
  if (!out.emptyReason.empty() && !a.json)
    std::cerr << "isoz: note: " << (a.batch ? a.input + ": " : std::string()) << out.emptyReason
              << ": the stream holds an empty surface (no vertices)\n";
  const std::vector<std::uint8_t>& bytes = out.bytes;
  const StreamStats& stats = out.stats;
  {
    std::ofstream f(output, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!f) throw UsageError("cannot write " + output);
  }
  if (a.batch) return 0;
  if (a.quiet && !a.json) return 0;  // -q: no summary either (as zstd -q); --json, asked for, still prints

  const Domain& d = out.header.domain;
  const char* placement = out.placement ? placementName(*out.placement) : "none";
  report::StreamSummary s;
  s.header = out.header;
  s.stats = stats;
  s.vertices = out.meshVertices;
  if (a.json) {
    s.layout = parseStream(bytes.data(), bytes.size());  // "header" and "chunks", as `isoz info --json`
    nlohmann::json j = toJson(s);
    j["output"] = output;
    j["seconds"] = {{"load", loadSeconds},          {"build", out.seconds.build}, {"place", out.seconds.place},
                    {"encode", out.seconds.encode}, {"mesh", out.seconds.mesh},   {"total", total.seconds()}};
    j["placement"] = placement;
    j["bins"] = {{"tangent", stats.binsTangent}, {"normal", stats.binsNormal}};
    if (enc.normalError > 0) j["error"] = {{"normal", enc.normalError}, {"tangent", tangentErrorFor(enc.normalError)}};
    j["surface_cells"] = out.surfaceCells;
    if (in.coverage) j["coverage"] = *in.coverage;
    j["notes"] =
        in.notes;  // what stderr says without --json: the grid taken, a fog volume's defaults, the mesh's class
    if (!out.emptyReason.empty()) j["notes"].push_back(out.emptyReason + ": the stream holds an empty surface");
    j["empty"] = !out.emptyReason.empty();
    j["peak_memory_bytes"] = peakMemoryBytes();
    std::cout << report::jsonDump(j, 2) << "\n";
    return 0;
  }
  std::cout << "input           " << a.input << "\n"
            << "                " << in.description << "\n"
            << "domain          " << d.pointsPerAxis() << "^3 points (" << d.levels << " levels), origin ("
            << d.origin[0] << ", " << d.origin[1] << ", " << d.origin[2] << ")\n"
            << "contexts        " << schemeName(enc.scheme) << "\n"
            << "geometry        "
            << (a.noGeometry ? std::string("none (--no-geometry)")
                             : std::string(placement) + " placement, " + std::to_string(stats.binsTangent) +
                                   " tangent / " + std::to_string(stats.binsNormal) + " normal bins" +
                                   (enc.normalError > 0 ? " (--error " + errorText(enc.normalError) + " voxel)" : ""))
            << "\n";
  if (in.coverage)
    std::cout << "coverage        " << fixed(100 * *in.coverage, 1)
              << "% of the mesh's area within 2 voxels of the encoded surface\n";
  printRateTable(std::cout, s);
  std::cout << "output          " << output << " (" << bytesText(bytes.size()) << ")\n"
            << "time            load " << secondsText(loadSeconds) << ", octree " << secondsText(out.seconds.build)
            << ", vertices " << secondsText(out.seconds.place) << ", encode " << secondsText(out.seconds.encode)
            << " (meshing to count V: " << secondsText(out.seconds.mesh) << ")\n"
            << "peak memory     " << fixed(peakMemoryBytes() / 1048576.0, 1) << " MiB\n";
  return 0;
}

}  // namespace

void addEncodeCommand(CommandRegistry& registry) {
  auto a = std::make_shared<EncodeArgs>();
  CLI::App* c = registry.add("encode",
                             "Compress an isosurface: a .vdb grid, a raw volume (.raw/.raw.gz) or a mesh "
                             "(.ply/.obj/.off/.stl[.gz], scan-converted).",
                             [a] {
                               if (a->listGrids) return listGrids(*a);
                               if (a->sequence) return encodeSequence(*a);
                               if (!isBatch(a->inputs, a->output)) return a->input = a->inputs[0], runEncode(*a);
                               BatchCommand b{"encoded",
                                              a->output,
                                              [](const std::string& in) { return defaultOutput(in); },
                                              [a](const std::string& in, const std::string& out) {
                                                EncodeArgs one = *a;
                                                one.input = in, one.output = out, one.batch = true, one.quiet = true;
                                                runEncode(one);
                                              },
                                              a->quiet,
                                              a->json};
                               const std::vector<std::string> inputs = expandInputs(a->inputs);
                               // A usage error before any file, not a failure of each file.
                               for (const std::string& in : inputs) checkOptionsApply(*a, in);
                               encodeOptions(*a);
                               return runBatch(inputs, b);
                             });
  c->add_option("input", a->inputs,
                "Input file(s): .vdb, .raw[.gz], .ply/.obj/.off/.stl[.gz]; several files or a quoted pattern "
                "('frames/*.vdb') encode a batch into the folder -o DIR/")
      ->required();
  c->add_option("-o,--output", a->output,
                "Output .isoz file (default: input name with .isoz, here); for a batch, a folder (DIR/)");
  c->add_option("--grid", a->grid,
                ".vdb: name of the float grid to use (default: the first level set, else the first float grid; "
                "stderr says which was taken and which skipped; --list-grids shows them all)");
  c->add_flag("--list-grids", a->listGrids,
              ".vdb: list the file's grids (name, class, type, voxel size, active voxels; * marks the default) "
              "and exit without encoding");
  c->add_option_function<double>(
      "--iso", [a](double v) { a->iso = v, a->isoGiven = true; },
      "Iso value (default 0 for level sets, other .vdb grids and meshes, 0.5 for fog "
      "volumes; required for raw volumes)");
  c->add_option("--inside", a->inside,
                "Which side is inside: 'below' (value <= iso; level sets) or 'above' (value >= iso; CT "
                "material, fog volumes). Default: below for level sets, other .vdb grids and meshes, above for fog "
                "volumes and raw volumes")
      ->check(CLI::IsMember({"below", "above"}));
  c->add_option("--dims", a->dims, "Raw volumes: NX,NY,NZ (default: from a name like engine_256x256x128_uint8.raw.gz)");
  c->add_option("--type", a->type, "Raw volumes: sample type u8|i16|u16|f32, little endian (default: from the name)");
  c->add_option("--resolution", a->resolution, "Meshes: voxels along the longest bounding-box side")
      ->capture_default_str()
      ->check(CLI::Range(8, 1 << 20))
      ->each([a](const std::string&) { a->resolutionGiven = true; });
  c->add_option("--sign", a->sign,
                "Meshes: how the inside is found. 'auto' (default): a closed, consistently oriented mesh by "
                "OpenVDB's flood fill; an open, non-manifold or inconsistently oriented one (a scan with holes, a "
                "soup) by the generalized winding number (inside where |w| >= 0.5; holes are closed by caps); a "
                "sheet that encloses nothing (a single face, a terrain) as a thin shell. 'closed', 'winding' or "
                "'shell' forces one. One stderr line says which was taken. A point cloud (a PLY or OBJ with "
                "vertices and no faces) needs per-point normals and is always signed by its point winding number")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "closed", "winding", "shell"}))
      ->each([a](const std::string&) { a->signGiven = true; });
  c->add_option_function<double>(
       "--shell", [a](double v) { a->shell = v, a->shellGiven = true; },
       "Meshes: half-width in voxels of the shell |distance| <= W that encodes a sheet "
       "(default 0.5)")
      ->check(CLI::Range(0.05, 16.0));
  c->add_flag("--strict", a->strict,
              "Meshes: fail when less than 99% of the mesh's area lies within 2 voxels of the encoded surface "
              "(by default a warning names the share; 'coverage' in --json)");
  c->add_option("--vdb-memory", a->vdbMemoryMiB,
                ".vdb: memory OpenVDB may use to read the file, in MiB (default 0: 1024 + 32 x the file size). "
                "isoz reads a .vdb first in a child process held to this and --vdb-seconds, because OpenVDB "
                "trusts the sizes a corrupt file states")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--vdb-seconds", a->vdbSeconds,
                ".vdb: CPU seconds OpenVDB may take to read the file (default 0: 2 + 1 per 10 MB of file)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--vdb-trusted", a->vdbInProcess,
              ".vdb: the file is trusted: read it once, in this process, with no limits (saves the second read)");
  c->add_option("--contexts", a->contexts,
                "Octree context models: 'isoz' (default; knows which neighbours are known, infers signs from "
                "leaves) or 'paper' (exactly Lee et al. 2003)")
      ->capture_default_str()
      ->check(CLI::IsMember({"isoz", "paper"}));
  c->add_option("--placement", a->placement,
                "Vertex placement: 'qef' (Dual Contouring's quadric, keeps sharp features; default for level "
                "sets and meshes) or 'barycenter' (mean of the edge crossings; default for scalar volumes)")
      ->check(CLI::IsMember({"qef", "barycenter"}));
  c->add_option_function<double>(
      "--error", [a](double v) { a->error = v, a->errorGiven = true; },
      "Quality knob: the largest quantisation error along the surface normal, in voxels (0.002..1; the default bins "
      "are about 0.025; "
      "smaller is finer and larger). Tangent errors are 2.5x it; the bins follow (odd counts, "
      "centred on the prediction). Replaces --bins-*. Levels and what they give: benchmarks/README.md");
  c->add_flag("--nearest-bins", a->nearestBins,
              "Code every residual in its nearest bin. By default a tangent residual may take the bin next to it "
              "when that saves more bits than it adds error (about 2% smaller at equal distortion; tangent errors "
              "then stay within 3x their bound, normal errors within --error; in a sequence's inter frames a vertex "
              "that takes the previous frame's position along the surface may likewise take the normal bin next to "
              "its nearest, within 3x --error)");
  // The ranges of the encoder's options are EncodeOptions::validate's and
  // SequenceOptions::validate's alone (one message for the command line, Python
  // and C++): no CLI11 checks of their own here.
  c->add_option("--bins-tangent", a->binsTangent, "Expert: quantisation bins of the two tangent residuals (2..255)")
      ->capture_default_str()
      ->each([a](const std::string&) { a->binsGiven = true; });
  c->add_option("--bins-normal", a->binsNormal, "Expert: quantisation bins of the normal residual (2..255)")
      ->capture_default_str()
      ->each([a](const std::string&) { a->binsGiven = true; });
  c->add_flag("--no-geometry", a->noGeometry,
              "Send the octree only: vertices decode at their predicted positions (connectivity rate only)");
  c->add_option("--brick-level", a->brickLevel,
                "Octree level B below which bricks (independent subtrees) are coded apart, for parallel and "
                "region-of-interest decoding (0..19); -1 picks it from the surface (about 100k surface cells a "
                "brick), 0 is one brick")
      ->capture_default_str();
  c->add_option("--threads", a->threads,
                "Threads coding bricks (0: all cores, the default); the bytes do not depend on it");
  c->add_flag("--sequence", a->sequence,
              "The inputs are the frames of an animation, in order (e.g. 'frames/*.vdb', sorted by name): write one "
              ".isozs sequence (-o anim.isozs) whose frames are coded against the frame before them. A frame with "
              "nothing inside (an empty grid: no liquid yet, or drained) is an empty frame, said in a note");
  c->add_option("--key-interval", a->keyInterval,
                "--sequence: a key frame (coded alone, where decoding can start) every this many frames; 1 codes "
                "every frame alone")
      ->capture_default_str();
  c->add_flag("--no-motion", a->noMotion,
              "--sequence: send no block motion (by default each inter frame sends, per block of about 16 voxels, "
              "the displacement that aligns the previous frame with it, and its signs and vertices are coded "
              "against the previous frame moved by it)");
  c->add_flag("--always-inter", a->alwaysInter,
              "--sequence: code every frame between key frames against the one before it, even where it is smaller "
              "coded alone (by default isoz codes each inter frame both ways, and the inter octree with its vertices "
              "coded as a key frame's, and keeps the one of least bytes + lambda x squared distance of its vertices to "
              "the input along the surface normal, lambda = 0.25 / error^2 bytes per voxel^2; a way that puts a vertex "
              "more than 0.25 voxel (or the normal bin's width) off the input surface is refused where another does "
              "not; --json lists every way weighed)");
  c->add_flag("--no-geometry-reference", a->noGeometryReference,
              "--sequence: code an inter frame's vertex positions as a key frame's are, instead of in contexts that "
              "also see the previous frame's vertex in the same voxel");
  c->add_flag("--no-reference-tangents", a->noReferenceTangents,
              "--sequence: code every inter-frame vertex's position along the surface (format 3.0 inter frames). "
              "By default a vertex whose voxel (moved by the motion) held a vertex of the previous decoded frame "
              "takes its position along the surface from that vertex and codes only its offset along the normal "
              "(format 3.1: fewer bytes at the same distance to the input). A frame where that would put a vertex "
              "off the input surface (see --always-inter) sends every vertex's position along the surface instead");
  c->add_flag("--tangent-flags", a->tangentFlags,
              "--sequence, experimental: where the previous frame's position along the surface would put a few "
              "vertices off the input surface, or slide them along it farther than 4x the tangent error (at least "
              "0.25 voxel; 0.5 at --error 0.05), flag those vertices to send their own (format 3.2) instead of "
              "sending every vertex's; with the smooth motion field the flagged frame is weighed with a field too. "
              "Off by default: it does not pay on the measured sequences (docs/notes/2026-12-24-flags-and-field.md)");
  c->add_flag("--no-smooth-motion", a->noSmoothMotion,
              "--sequence: do not weigh inter frames with a smooth motion field. By default each inter frame with "
              "reference tangents is also coded with a coarse displacement field (a vector every 32 voxels, 1/8 "
              "voxel steps, ~100-200 bytes a frame) that moves the previous decoded surface to predict each "
              "referenced vertex's offset along the normal (format 3.2), and keeps that coding where it costs less "
              "(the same vertex positions, fewer bytes)");
  c->add_flag("--no-refined-references", a->noRefinedReferences,
              "--sequence: do not weigh inter frames with refined references (format 3.3). By default each inter "
              "frame with the smooth motion field is also coded with sharper contexts for the referenced vertices' "
              "offsets along the normal, and a vertex whose voxel did not hold a previous vertex but a neighbouring "
              "voxel did takes its position along the surface from that one too; kept where it costs less at the "
              "distance it gives (frames without it keep format 3.2's bytes)");
  c->add_flag("--no-clamped-tangents", a->noClampedTangents,
              "--sequence: let a vertex that takes its position along the surface from the previous frame lie "
              "outside its own voxel (format 3.3's placement). By default such a vertex is kept inside its voxel, "
              "1/1024 voxel from its faces (format 3.4), so a surface that moves along itself cannot carry it away "
              "(a bounded slide; no zero-area faces from such vertices)");
  c->add_option("--motion-block", a->motionBlockLog2,
                "--sequence, expert: motion blocks of 2^N voxels a side (0..20; -1: about 16, at most 33 blocks a "
                "side)")
      ->capture_default_str();
  c->add_flag("--json", a->json, "Print the summary as one JSON object");
  addQuietFlag(c, a->quiet, " (--json still prints its object)");
}

}  // namespace isoz::cli
