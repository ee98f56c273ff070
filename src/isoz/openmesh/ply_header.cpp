#include "isoz/openmesh/ply_header.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "isoz/mesh_io.h"

namespace isoz {
namespace {

bool knownType(const std::string& t) {
  static const char* types[] = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                                "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  for (const char* k : types)
    if (t == k) return true;
  return false;
}

}  // namespace

void checkPlyHeader(const std::string& path, const std::string& shownName) {
  constexpr std::size_t kMaxHeader = 64 * 1024;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshIOError(shownName + ": cannot open it");
  std::error_code ec;
  const std::uintmax_t fileSize = std::filesystem::file_size(path, ec);
  std::vector<char> buf(kMaxHeader);
  in.read(buf.data(), std::streamsize(buf.size()));
  const std::string head(buf.data(), std::size_t(in.gcount()));
  std::size_t at = 0;
  int lineNo = 0;
  bool haveElement = false;
  auto fail = [&](const std::string& why) {
    throw MeshIOError(shownName + ": malformed PLY header, line " + std::to_string(lineNo) + ": " + why);
  };
  for (;;) {
    const std::size_t end = head.find('\n', at);
    ++lineNo;
    if (end == std::string::npos) fail("no end_header in the first 64 kB");
    std::string line = head.substr(at, end - at);
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (unsigned char c : line)
      if (c < 0x20 && c != '\t') fail("a control character");
    std::istringstream words(line);
    std::string w;
    words >> w;
    if (lineNo == 1) {
      if (line != "ply") fail("the file does not start with 'ply'");
      continue;
    }
    if (lineNo == 2) {
      std::string format, version;
      words >> format >> version;
      // PLY has one version; OpenMesh 9's reader loops for ever on a version
      // that is not a number.
      std::string extra;
      if (w != "format" || (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") ||
          version != "1.0" || (words >> extra))
        fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      continue;
    }
    if (w == "comment" || w == "obj_info" || w.empty()) continue;
    if (w == "end_header") return;
    if (w == "element") {
      std::string name, count, extra;
      words >> name >> count;
      if (name.empty() || count.empty() || (words >> extra)) fail("expected 'element NAME COUNT'");
      for (char c : count)
        if (c < '0' || c > '9') fail("element count '" + count + "' is not a whole number");
      // Every element takes at least one byte of the file.
      if (count.size() > 19 || (!ec && std::stoull(count) > fileSize))
        fail("element count " + count + " is more than the file's " + std::to_string(fileSize) + " bytes can hold");
      haveElement = true;
      continue;
    }
    if (w == "property") {
      if (!haveElement) fail("a property before any element");
      std::string type, a, b, extra;
      words >> type;
      if (type == "list") {
        words >> a >> b;
        std::string name;
        words >> name;
        if (!knownType(a) || !knownType(b) || name.empty() || (words >> extra))
          fail("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
      } else {
        words >> a;
        if (!knownType(type) || a.empty() || (words >> extra)) fail("expected 'property TYPE NAME'");
      }
      continue;
    }
    fail("unknown keyword '" + w + "'");
  }
}

}  // namespace isoz
