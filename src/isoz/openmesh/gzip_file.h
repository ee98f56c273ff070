// Gzip'd mesh files go through a temporary file: the mesh readers (OpenMesh's
// and ours) read files, not streams. Shared by isoz_openmesh and isoz_input.
#pragma once

#include <string>

namespace isoz {

// A unique file in the temporary directory with the given extension (".ply"),
// deleted when this goes out of scope. Throws MeshIOError.
class TempFile {
 public:
  explicit TempFile(const std::string& extension);
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Inflates the gzip file `from` into `to`. Throws MeshIOError naming the file
// when it cannot be read, is not gzip, is cut short, or `to` cannot be written.
void gunzipTo(const std::string& from, const std::string& to);

}  // namespace isoz
