#include "isoz/openmesh/gzip_file.h"

#include <unistd.h>  // mkstemps, close
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "isoz/mesh_io.h"

namespace isoz {

TempFile::TempFile(const std::string& extension) {
  std::string pattern = (std::filesystem::temp_directory_path() / "isoz-mesh-XXXXXX").string() + extension;
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), int(extension.size()));
  if (fd < 0) throw MeshIOError("cannot create a temporary file " + pattern + ": " + std::strerror(errno));
  ::close(fd);
  path_ = buf.data();
}

TempFile::~TempFile() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

void gunzipTo(const std::string& from, const std::string& to) {
  gzFile in = gzopen(from.c_str(), "rb");
  if (!in) throw MeshIOError(from + ": cannot open: " + std::strerror(errno ? errno : ENOENT));
  std::unique_ptr<gzFile_s, int (*)(gzFile)> guard(in, gzclose);
  std::ofstream out(to, std::ios::binary | std::ios::trunc);
  if (!out) throw MeshIOError("cannot write the temporary file " + to);
  std::vector<char> buf(1 << 16);
  for (;;) {
    const int n = gzread(in, buf.data(), unsigned(buf.size()));
    if (n < 0) {
      int code = 0;
      const char* msg = gzerror(in, &code);
      throw MeshIOError(from + ": corrupted gzip data (" + (msg ? msg : "zlib error") + ")");
    }
    if (n == 0) break;
    out.write(buf.data(), n);
  }
  // gzread reports a truncated stream only through gzerror once it returns 0.
  int code = 0;
  const char* msg = gzerror(in, &code);
  if (code != Z_OK) throw MeshIOError(from + ": corrupted gzip data (" + (msg ? msg : "zlib error") + ")");
  out.close();
  if (!out) throw MeshIOError("cannot write the temporary file " + to);
}

}  // namespace isoz
