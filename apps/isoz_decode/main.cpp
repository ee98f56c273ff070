// isoz-decode: the decoder-only build's command line (standard C++ only).
// Decodes .isoz streams (or prefixes) and .isozs sequences to PLY, OBJ or OFF
// and reports what a file holds; the full build's `isoz` does this and more.
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/decoder.h"
#include "isoz/sequence.h"
#include "isoz/version.h"
#include "mesh_files.h"
#include "stream_info.h"

namespace isoz::decode_cli {
namespace {

// A mistake on the command line: the message, then a pointer to --help.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* const kUsage =
    "isoz-decode: decode .isoz streams and .isozs sequences (the isoz decoder alone: standard C++,\n"
    "no OpenVDB, TBB or OpenMesh). Any prefix of an .isoz file decodes to a watertight surface.\n"
    "\n"
    "Usage:\n"
    "  isoz-decode decode FILE -o OUT [options]   FILE -> mesh file OUT (.ply .obj .off)\n"
    "  isoz-decode info FILE [--json] [options]   what FILE holds, decoded\n"
    "  isoz-decode info FILE --headers [--json]   its header and chunk tables only, no decoding (a cut file too)\n"
    "  isoz-decode --help | --version\n"
    "\n"
    "Options:\n"
    "  -o, --output OUT     decode: .ply (binary unless --ascii), .obj or .off; with --all, a folder\n"
    "  --bytes N            use only the first N bytes of a stream, as a receiver would\n"
    "  --fraction F         use only this fraction (0..1) of a stream\n"
    "  --frame K            a sequence: decode frame K (0-based)\n"
    "  --all                a sequence: decode every frame into the folder OUT (frame_0000.ply ...)\n"
    "  --ascii              write PLY as ascii text\n"
    "  --triangulate        split polygons into triangles (quads along their shorter diagonal)\n"
    "  --threads T          threads decoding bricks (0, the default: all cores); bytes do not depend on it\n"
    "  --max-vertices N     refuse streams that decode to more vertices (default 67108864)\n"
    "  --json               info: one JSON object (the keys of `isoz info --json`, plus faces, bytes,\n"
    "                       complete, levels_complete, normals_decoded)\n"
    "  --checksums          info: add an FNV-1a checksum of the positions (float32, little endian)\n"
    "  --headers            info: read only the framing, the headers and the chunk tables (CRCs checked),\n"
    "                       decode nothing; a file cut short is reported as far as it goes (exit 0), with\n"
    "                       the fields of `isoz info --headers`\n"
    "  -q, --quiet          decode: print nothing\n"
    "\n"
    "Examples:\n"
    "  isoz-decode decode bunny.isoz -o bunny.ply\n"
    "  isoz-decode decode bunny.isoz --bytes 2000 -o coarse.obj\n"
    "  isoz-decode decode fluid.isozs --frame 12 -o frame12.off\n"
    "  isoz-decode info bunny.isoz --json\n";

struct Args {
  std::string command, file, output;
  std::size_t bytes = std::size_t(-1);
  double fraction = -1;
  long long frame = -1;
  bool all = false, ascii = false, triangulate = false, json = false, checksums = false, quiet = false, headers = false;
  int threads = 0;
  std::size_t maxVertices = DecodeOptions().maxVertices;
};

unsigned long long parseCount(const std::string& option, const char* text) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno || end == text || *end || text[0] == '-')
    throw UsageError(option + " takes a non-negative whole number, got '" + text + "'");
  return v;
}

Args parseArgs(int argc, char** argv) {
  Args a;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw UsageError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-o" || arg == "--output")
      a.output = next();
    else if (arg == "--bytes")
      a.bytes = std::size_t(parseCount(arg, next()));
    else if (arg == "--fraction") {
      const char* t = next();
      char* end = nullptr;
      a.fraction = std::strtod(t, &end);
      if (end == t || *end || !(a.fraction >= 0 && a.fraction <= 1))
        throw UsageError("--fraction takes a number in 0..1, got '" + std::string(t) + "'");
    } else if (arg == "--frame")
      a.frame = (long long)parseCount(arg, next());
    else if (arg == "--threads")
      a.threads = int(parseCount(arg, next()));
    else if (arg == "--max-vertices")
      a.maxVertices = std::size_t(parseCount(arg, next()));
    else if (arg == "--all")
      a.all = true;
    else if (arg == "--ascii")
      a.ascii = true;
    else if (arg == "--triangulate")
      a.triangulate = true;
    else if (arg == "--json")
      a.json = true;
    else if (arg == "--checksums")
      a.checksums = true;
    else if (arg == "--headers")
      a.headers = true;
    else if (arg == "-q" || arg == "--quiet")
      a.quiet = true;
    else if (arg.size() > 1 && arg[0] == '-')
      throw UsageError("unknown option " + arg);
    else
      positional.push_back(arg);
  }
  if (positional.size() != 2 || (positional[0] != "decode" && positional[0] != "info"))
    throw UsageError("expected `isoz-decode decode FILE -o OUT` or `isoz-decode info FILE`");
  a.command = positional[0], a.file = positional[1];
  if (a.command == "decode" && a.output.empty()) throw UsageError("decode needs -o OUT (.ply, .obj or .off)");
  if (a.bytes != std::size_t(-1) && a.fraction >= 0) throw UsageError("give at most one of --bytes and --fraction");
  if (a.headers && (a.command != "info" || a.bytes != std::size_t(-1) || a.fraction >= 0 || a.checksums))
    throw UsageError("--headers is for info, and reads the whole file's framing: no --bytes, --fraction, --checksums");
  return a;
}

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void writeSurface(const Args& a, const PolygonMesh& mesh, const std::vector<PolygonMesh>& pieces,
                  const std::string& path) {
  if (a.triangulate) {
    const PolygonMesh t = triangulated(pieces.empty() ? mesh : joinPieces(std::vector<PolygonMesh>(pieces)));
    return writeMeshFile(&t, 1, path, a.ascii);
  }
  if (pieces.empty()) return writeMeshFile(&mesh, 1, path, a.ascii);
  writeMeshFile(pieces.data(), pieces.size(), path, a.ascii);
}

std::string meshLine(const PolygonMesh& mesh, const std::vector<PolygonMesh>& pieces) {
  std::size_t v = mesh.vertexCount(), f = mesh.faceCount();
  for (const PolygonMesh& p : pieces) v += p.vertexCount(), f += p.faceCount();
  return std::to_string(v) + " vertices, " + std::to_string(f) + " faces";
}

int decodeSequence(const Args& a, const std::vector<std::uint8_t>& bytes, const DecodeOptions& options) {
  if (a.bytes != std::size_t(-1) || a.fraction >= 0)
    throw UsageError("a sequence decodes whole frames: --bytes and --fraction do not apply");
  if ((a.frame >= 0) == a.all)
    throw UsageError(a.file +
                     " is a sequence: give --frame K (one frame to -o FILE) or --all (every frame into -o DIR)");
  SequenceDecoder dec(bytes.data(), bytes.size(), options);
  const std::size_t n = dec.frameCount();
  if (a.frame >= 0) {
    if (std::size_t(a.frame) >= n)
      throw UsageError("--frame " + std::to_string(a.frame) + ": " + a.file + " has frames 0.." +
                       std::to_string(n - 1));
    const DecodedSurface& s = dec.frame(std::size_t(a.frame));
    writeSurface(a, s.mesh, {}, a.output);
    if (!a.quiet)
      std::cout << "frame " << a.frame << " of " << n << ": " << meshLine(s.mesh, {}) << " -> " << a.output << "\n";
    return 0;
  }
  std::string dir = a.output;
  if (dir.back() != '/') dir += '/';
  for (std::size_t k = 0; k < n; ++k) {
    const DecodedSurface& s = dec.frame(k);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.ply", k);
    writeSurface(a, s.mesh, {}, dir + name);  // the folder must exist: no <filesystem> needed
    if (!a.quiet) std::cout << dir << name << "  " << meshLine(s.mesh, {}) << "\n";
  }
  return 0;
}

int runDecode(const Args& a) {
  meshFileFormat(a.all ? std::string("x.ply") : a.output);  // a bad extension fails before any decoding
  const std::vector<std::uint8_t> bytes = readFile(a.file);
  DecodeOptions options;
  options.threads = a.threads;
  options.maxVertices = a.maxVertices;
  if (isSequence(bytes.data(), bytes.size())) return decodeSequence(a, bytes, options);
  if (a.frame >= 0 || a.all)
    throw UsageError("--frame and --all are for .isozs sequences; " + a.file + " is one stream");
  std::size_t used = bytes.size();
  if (a.bytes != std::size_t(-1)) used = std::min(a.bytes, bytes.size());
  if (a.fraction >= 0) used = std::size_t(a.fraction * double(bytes.size()));
  DecodedSurface s;
  std::vector<PolygonMesh> pieces;
  if (a.bytes == std::size_t(-1) && a.fraction < 0) {
    // The whole stream, brick by brick: never the whole octree in memory,
    // and the pieces written as they are (the full build's `isoz decode` does the same).
    s = decodeSurfaceByBricks(bytes.data(), bytes.size(), options, &pieces);
  } else {
    options.maxBytes = used, options.allowPrefix = true;
    s = decodeSurface(bytes.data(), bytes.size(), options);
  }
  writeSurface(a, s.mesh, pieces, a.output);
  if (!a.quiet)
    std::cout << "decoded " << used << " of " << bytes.size() << " bytes, octree levels " << s.decoded.levelsComplete
              << "/" << int(s.decoded.header.domain.levels) << ": " << meshLine(s.mesh, pieces) << " -> " << a.output
              << "\n";
  return 0;
}

int runInfo(const Args& a) {
  const std::vector<std::uint8_t> bytes = readFile(a.file);
  InfoRequest r;
  r.file = a.file, r.json = a.json, r.checksums = a.checksums, r.threads = a.threads;
  if (a.headers) return printHeaders(std::cout, r, bytes);
  if (a.bytes != std::size_t(-1)) r.maxBytes = a.bytes;
  if (a.fraction >= 0) r.maxBytes = std::size_t(a.fraction * double(bytes.size()));
  if (isSequence(bytes.data(), bytes.size())) {
    if (r.maxBytes != std::size_t(-1))
      throw UsageError("a sequence's info decodes whole frames: no --bytes, --fraction");
    return printSequenceInfo(std::cout, r, bytes);
  }
  return printStreamInfo(std::cout, r, bytes);
}

}  // namespace
}  // namespace isoz::decode_cli

int main(int argc, char** argv) {
  using namespace isoz::decode_cli;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return std::cout << kUsage, 0;
    if (std::strcmp(argv[i], "--version") == 0)
      return std::cout << "isoz-decode " << isoz::versionString() << " (bitstream " << isoz::formatVersionString()
                       << ", decoder only)\n",
             0;
  }
  try {
    const Args a = parseArgs(argc, argv);
    return a.command == "decode" ? runDecode(a) : runInfo(a);
  } catch (const UsageError& e) {
    std::cerr << "isoz: error: " << e.what() << " (see isoz-decode --help)\n";
  } catch (const std::exception& e) { std::cerr << "isoz: error: " << e.what() << "\n"; }
  return 1;
}
