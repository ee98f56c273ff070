// isoz decode: .isoz stream (or a prefix of it) -> mesh file or level set.
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "batch.h"
#include "command.h"
#include "common_options.h"
#include "format_util.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/core/octree/point_signs.h"
#include "isoz/decoder.h"
#include "isoz/levelset/level_set_options.h"
#include "isoz/mesh_io.h"
#include "isoz/openmesh/convert.h"
#include "isoz/sequence.h"
#include "isoz/topology.h"
#include "process_stats.h"
#include "sequence_commands.h"
#include "stream_file.h"
#include "tools_module.h"

namespace isoz::cli {
namespace {

struct DecodeArgs {
  std::string file, output;
  bool ascii = false, triangulate = false, quiet = false, check = false, salvage = false;
  long long bytes = -1;
  int threads = 0;
  std::size_t maxVertices = DecodeOptions().maxVertices, maxCells = 0;
  std::string bbox;
  double fraction = -1;
  int level = -1;
  std::vector<std::string> files;  // as given (a batch when several: batch.h)
  std::string format = "ply";      // a batch's (or a sequence's --all) output format
  long long frame = -1;            // a sequence: --frame K
  bool all = false;                // a sequence: --all
  LevelSetOptions levelSet;        // a .vdb output: --half-width, --background, --no-compress
  bool noCompress = false;
};

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

// Bytes of the prefix that ends with octree level `level` (0 = the root's chunk).
std::size_t bytesThroughLevel(const std::vector<std::uint8_t>& bytes, int level) {
  const ParsedStream p = parseStream(bytes.data(), bytes.size(), true);
  const std::optional<std::size_t> end = isoz::bytesThroughLevel(p, level);
  if (!end)
    throw UsageError("--level must be in 0.." + std::to_string(p.header.domain.levels - 1) +
                     " (the octree level chunks of this stream)");
  return *end;
}

// "x0,y0,z0,x1,y1,z1" in index space (voxels of the input grid).
DecodeOptions::Box parseBox(const std::string& text) {
  DecodeOptions::Box box;
  std::array<double, 6> v{};
  std::istringstream in(text);
  char comma = 0;
  for (int i = 0; i < 6; ++i) {
    if (!(in >> v[std::size_t(i)]) || (i < 5 && (!(in >> comma) || comma != ',')))
      throw UsageError("--bbox takes six numbers x0,y0,z0,x1,y1,z1 (index space), got '" + text + "'");
  }
  if (in.peek() != EOF)
    throw UsageError("--bbox takes six numbers x0,y0,z0,x1,y1,z1 (index space), got '" + text + "'");
  // An inverted box is a slip (a corner typed in the wrong place), not a box
  // to straighten silently: say which axis.
  for (int a = 0; a < 3; ++a) {
    const double lo = v[std::size_t(a)], hi = v[std::size_t(a + 3)];
    if (!(lo <= hi)) {
      const char axis = char('x' + a);
      std::ostringstream o;
      o << "--bbox is inverted along " << axis << ": " << axis << "1 = " << hi << " is below " << axis << "0 = " << lo
        << " (give x0,y0,z0 as the low corner and x1,y1,z1 as the high one)";
      throw UsageError(o.str());
    }
    box.lo[std::size_t(a)] = lo;
    box.hi[std::size_t(a)] = hi;
  }
  return box;
}

// The "decoded ..." line: how much of the stream, and of its geometry, was decoded.
void printDecoded(const Decoded& d, std::size_t used, std::size_t total, bool region) {
  std::cout << "decoded         " << withCommas(used) << " of " << withCommas(total) << " bytes ("
            << fixed(100.0 * double(used) / double(total), 1) << "%), octree levels " << d.levelsComplete << "/"
            << d.header.domain.levels;
  if (d.hasGeometry)
    std::cout << ", geometry " << withCommas(d.tangentsDecoded) << "/" << withCommas(d.surfaceVertices)
              << " vertices (normals " << withCommas(d.normalsDecoded) << ")";
  if (region)
    std::cout << ", bricks " << withCommas(d.bricksDecoded) << "/" << withCommas(d.stats.bricks) << " (--bbox)";
  std::cout << "\n";
}

// How a .vdb output's band was made (mesh_level_set.cpp, band_grid.h).
std::string levelSetLine(const LevelSetOptions& o, bool byOctree) {
  std::string how;
  if (o.halfWidth > kMaxLocalHalfWidth)
    how = "OpenVDB meshToLevelSet of the whole mesh (wider than " + fixed(kMaxLocalHalfWidth, 0) + " voxels)";
  else
    how = byOctree ? "band of the whole mesh, signed by the octree"
                   : "band of the whole mesh, signed by its pseudo-normals (a prefix within the octree's levels, or "
                     "a --bbox region)";
  return "level set       half width " + fixed(o.halfWidth, 1) + " voxels, " + how;
}

// A whole stream to a .vdb level set: decoded, meshed and scan-converted
// brick by brick in the tools module, the mesh never held whole.
int decodeWholeToVdb(const DecodeArgs& a, const std::vector<std::uint8_t>& bytes, const DecodeOptions& opt) {
  const LevelSetWritten w = toolsModule("writing a .vdb level set")
                                .decodeToLevelSetVdb(bytes.data(), bytes.size(), opt, a.levelSet, a.output);
  if (a.quiet) return 0;
  printDecoded(w.surface.decoded, bytes.size(), bytes.size(), false);
  std::cout << "mesh            " << withCommas(w.vertices) << " vertices, " << withCommas(w.faces) << " faces\n"
            << "level set       half width " << fixed(a.levelSet.halfWidth, 1) << " voxels, "
            << (w.local ? "band brick by brick, signed by the octree"
                        : "OpenVDB meshToLevelSet of the whole mesh (wider than " + fixed(kMaxLocalHalfWidth, 0) +
                              " voxels)")
            << ", compression " << w.compression << "\n"
            << "output          " << a.output << "\n"
            << "time            decode + mesh + band " << secondsText(w.decodeSeconds) << ", write "
            << secondsText(w.writeSeconds) << "\n";
  return 0;
}

int runDecode(const DecodeArgs& a) {
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  const int prefixOptions = (a.bytes >= 0) + (a.fraction >= 0) + (a.level >= 0);
  if (prefixOptions > 1) throw UsageError("give at most one of --bytes, --fraction and --level");
  DecodeOptions opt;
  if (a.bytes >= 0) opt.maxBytes = std::size_t(a.bytes);
  if (a.fraction >= 0) opt.maxBytes = std::size_t(a.fraction * double(bytes.size()));
  if (a.level >= 0) opt.maxBytes = bytesThroughLevel(bytes, a.level);
  opt.allowPrefix = prefixOptions > 0;
  opt.threads = a.threads;
  opt.maxVertices = a.maxVertices;
  opt.maxCells = a.maxCells;
  if (!a.bbox.empty()) opt.region = parseBox(a.bbox);
  if (isSequence(bytes.data(), bytes.size())) {
    if (prefixOptions || opt.region || a.salvage)
      throw UsageError(
          "a sequence decodes whole frames: --bytes, --fraction, --level, --bbox and --salvage do not apply");
    SequenceDecodeArgs s;
    s.file = a.file, s.output = a.output, s.frame = a.frame, s.all = a.all, s.format = a.format;
    s.ascii = a.ascii, s.triangulate = a.triangulate, s.check = a.check, s.quiet = a.quiet;
    s.options = opt;
    s.levelSet = a.levelSet;
    return decodeSequenceFile(s, bytes);
  }
  if (a.frame >= 0 || a.all)
    throw UsageError("--frame and --all are for .isozs sequences; " + a.file + " is one stream");
  std::size_t used = std::min(opt.maxBytes, bytes.size());
  const bool toVdb = endsWith(a.output, ".vdb");
  if (toVdb && !a.salvage && !opt.allowPrefix && !opt.region && !a.check) return decodeWholeToVdb(a, bytes, opt);

  Stopwatch t;
  DecodedSurface s;
  std::vector<PolygonMesh> pieces;      // the mesh when non-empty (decodeSurfaceByBricks)
  std::optional<SparseBitGrid> inside;  // the octree's inside points, for a whole stream's .vdb output
  if (a.salvage) {
    SalvagedSurface r = salvageSurface(bytes.data(), bytes.size(), opt);
    if (r.salvaged)
      std::cerr << "isoz: warning: " << r.error << "\n"
                << "isoz: warning: salvaged the first " << withCommas(r.bytesKept) << " of " << withCommas(used)
                << " bytes (" << r.chunksKept << " of " << r.chunksTotal << " chunks whole"
                << (r.lastChunkKept.empty() ? std::string() : ", the last whole one: " + r.lastChunkKept)
                << "); dropped " << withCommas(used - r.bytesKept) << " bytes\n";
    used = r.bytesKept;
    s = std::move(r.surface);
  } else if (!opt.allowPrefix && !opt.region) {
    // The whole stream: never the whole octree, and for a binary PLY the
    // bricks' arrays are written as they are, never joined.
    const bool asPieces =
        (endsWith(a.output, ".ply") || endsWith(a.output, ".ply.gz")) && !a.ascii && !a.triangulate && !a.check;
    // A .vdb level set (here with --check) takes its voxels' signs from the octree (level_set_output.h).
    s = decodeSurfaceByBricks(bytes.data(), bytes.size(), opt, asPieces ? &pieces : nullptr,
                              toVdb ? &inside.emplace() : nullptr);
  } else {
    s = decodeSurface(bytes.data(), bytes.size(), opt);
  }
  // A prefix past the octree's levels (or a salvaged stream) has its whole
  // octree: its level set is signed by it, as a whole decode's. Within the
  // levels, or for a --bbox region (whose octree has no pending cell, but
  // the bricks left out are coarse mixed cells), the octree does not say on
  // which side of a coarse cell's surface a voxel in it lies: the band is
  // signed by the mesh (band_grid.h).
  if (toVdb && !inside && !opt.region && s.decoded.octree.complete()) inside = insidePoints(s.decoded.octree);
  if (toVdb) {
    // The band takes the mesh and the inside points only: the decode's
    // octree, lattice mesh and vertex list go before it is computed.
    s.decoded.octree = SignOctree();
    s.lattice = DualContourMesh();
    s.decoded.vertices = std::vector<SurfaceVertex>();
    s.decoded.vertexPositions = std::vector<Vec3>();
  }
  const double decodeSeconds = t.seconds();
  // The decoder's promise, checked with --check: OpenMesh accepts every
  // face, and the topology is what the signs say.
  std::optional<MeshTopology> topo;
  double checkSeconds = 0;
  if (a.check) {
    t.restart();
    const OpenMeshConversion om = toOpenMesh(s.mesh);
    if (om.rejectedFaces > 0)
      throw std::runtime_error("OpenMesh rejected " + std::to_string(om.rejectedFaces) + " of " +
                               std::to_string(s.mesh.faceCount()) + " faces (a decoder bug: please report it)");
    topo = computeTopology(s.mesh);
    checkSeconds = t.seconds();
  }
  t.restart();
  if (toVdb) {
    toolsModule("writing a .vdb level set")
        .writeLevelSetVdb(s.mesh, s.decoded.header, a.output, inside ? &*inside : nullptr, a.levelSet);
  } else {
    WriteOptions w;
    w.ascii = a.ascii;
    w.triangulate = a.triangulate;
    if (pieces.empty())
      writeMesh(s.mesh, a.output, w);
    else
      writeMesh(pieces, a.output, w);
  }
  std::size_t vertices = s.mesh.vertexCount(), faces = s.mesh.faceCount();
  for (const PolygonMesh& p : pieces) vertices += p.vertexCount(), faces += p.faceCount();
  const double writeSeconds = t.seconds();
  if (a.quiet) return 0;
  printDecoded(s.decoded, used, bytes.size(), bool(opt.region));
  std::cout << "mesh            " << withCommas(vertices) << " vertices, " << withCommas(faces) << " faces";
  if (topo) {
    std::cout << ", " << topo->components << " components";
    if (topo->genus) std::cout << ", genus " << *topo->genus;
    std::cout << "\n"
              << "check           " << (topo->watertight ? "watertight" : "NOT watertight") << ", "
              << (topo->manifold ? "manifold" : "non-manifold") << ", " << s.meshing.faceVertices
              << " doubled edges split";
    if (s.splitVertices) std::cout << ", " << s.splitVertices << " vertices shared by several sheets split";
  }
  std::cout << "\n";
  if (toVdb) std::cout << levelSetLine(a.levelSet, bool(inside)) << "\n";
  std::cout << "output          " << a.output << "\n"
            << "time            decode + mesh " << secondsText(decodeSeconds) << ", write "
            << secondsText(writeSeconds);
  if (topo) std::cout << ", check " << secondsText(checkSeconds);
  std::cout << "\n";
  return 0;
}

BatchCommand decodeBatch(const std::shared_ptr<DecodeArgs>& a) {
  const std::string ext = "." + a->format;
  if (!isMeshFileName("x" + ext) && ext != ".vdb")
    throw UsageError("--format must be ply, obj, off or vdb, optionally with .gz (got '" + a->format + "')");
  auto name = [ext](const std::string& in) {
    std::string stem = in.substr(in.find_last_of('/') + 1);
    if (endsWith(stem, ".isoz")) stem.resize(stem.size() - 5);
    return stem + ext;
  };
  auto run = [a](const std::string& in, const std::string& out) {
    DecodeArgs one = *a;
    one.file = in, one.output = out, one.quiet = true;
    runDecode(one);
  };
  return BatchCommand{"decoded", a->output, name, run, a->quiet, false};
}

}  // namespace

void addDecodeCommand(CommandRegistry& registry) {
  auto a = std::make_shared<DecodeArgs>();
  CLI::App* c = registry.add("decode",
                             "Decode an .isoz file (or a prefix of it) to a mesh (.ply .obj .off, optionally .gz) or "
                             "to an OpenVDB level set (.vdb) in the input's own transform.",
                             [a] {
                               a->levelSet.compress = !a->noCompress;
                               // A .vdb output needs the tools module: say so before any decoding.
                               const bool batch = isBatch(a->files, a->output);
                               if ((batch || a->all) ? a->format == "vdb" : endsWith(a->output, ".vdb"))
                                 toolsModule("writing a .vdb level set");
                               if (!batch || a->all) return a->file = a->files[0], runDecode(*a);
                               return runBatch(expandInputs(a->files), decodeBatch(a));
                             });
  c->add_option("file", a->files,
                "An .isoz file; several files or a quoted pattern ('out/*.isoz') decode a batch "
                "into the folder -o DIR/")
      ->required();
  c->add_option("-o,--output", a->output,
                "Output: .ply (binary unless --ascii), .obj, .off, or .vdb; for a batch, a folder (DIR/)")
      ->required();
  c->add_option("--format", a->format, "A batch's output format: ply, obj, off or vdb (optionally .gz: ply.gz)")
      ->capture_default_str();
  c->add_option("--frame", a->frame, "An .isozs sequence: decode frame K (0-based) to -o FILE")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--all", a->all,
              "An .isozs sequence: decode every frame into the folder -o DIR/ (frame_0000.ply ..., --format)");
  c->add_flag("--ascii", a->ascii, "Write PLY as ascii text");
  c->add_flag("--triangulate", a->triangulate, "Split quads into triangles along their shorter diagonal");
  c->add_option("--bytes", a->bytes, "Decode only the first K bytes, as a receiver would")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--fraction", a->fraction, "Decode only this fraction (0..1) of the file")->check(CLI::Range(0.0, 1.0));
  c->add_option("--level", a->level, "Decode the octree up to and including level chunk L (0-based), no geometry");
  c->add_option("--bbox", a->bbox,
                "Region of interest x0,y0,z0,x1,y1,z1 in index space (voxels of the input grid), low corner "
                "first: decode only the bricks that meet it, the rest stays coarse (still watertight)");
  c->add_option("--threads", a->threads, "Threads decoding bricks, and for a .vdb computing its band (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--max-vertices", a->maxVertices,
                "Refuse streams that decode to more vertices than this, before allocating them (a guard "
                "against hostile files: a few kB can describe billions of cells; a decode needs up to about 330 B "
                "a vertex)")
      ->capture_default_str();
  c->add_option("--max-cells", a->maxCells, "Refuse streams with more octree cells than this (0: 8 x --max-vertices)")
      ->capture_default_str();
  c->add_flag("--salvage", a->salvage,
              "If the file is corrupt or cut short, decode its longest intact prefix (watertight, like any "
              "prefix) and say on stderr what was kept (the bytes, and the last whole chunk by name: 'octree level 5', "
              "'geometry normals') and what was dropped, instead of failing");
  c->add_flag("--check", a->check,
              "Verify the mesh: OpenMesh accepts every face; print components, genus, watertight and manifold");
  c->add_option("--half-width", a->levelSet.halfWidth,
                "A .vdb output: the narrow band's half width in voxels. Up to 7 the band is the exact distance to "
                "the decoded mesh, computed where the mesh is made: brick by brick for a whole stream, signed by "
                "the octree; from the mesh of a prefix (--bytes, --fraction, --level, --salvage) or a --bbox "
                "region, signed by its angle-weighted pseudo-normals. Wider goes through OpenVDB's meshToLevelSet "
                "of the whole mesh (slower, and more memory)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  c->add_option("--background", a->levelSet.background,
                "A .vdb output: the level set's background (outside) value in world units (default: the half "
                "width times the voxel size)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--no-compress", a->noCompress,
              "A .vdb output: write the grid uncompressed (default: OpenVDB's own compression, Blosc when the "
              "library has it, else zip; `isoz --version` names the OpenVDB)");
  addQuietFlag(c, a->quiet);
}

}  // namespace isoz::cli
