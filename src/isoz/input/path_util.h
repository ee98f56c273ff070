// File-name helpers shared by the input readers.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace isoz::input {

inline std::string lowerCase(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline bool hasGzSuffix(const std::string& path) {
  const std::string ext = lowerCase(std::filesystem::path(path).extension().string());
  return ext == ".gz";
}

// Lower-case extension, looking through a trailing ".gz": "a.PLY.gz" -> ".ply".
inline std::string innerExtension(const std::string& path) {
  std::filesystem::path p = std::filesystem::path(path).filename();
  if (hasGzSuffix(path)) p = p.stem();
  return lowerCase(p.extension().string());
}

// File name without ".gz" and the format extension: "dir/engine_256x256x128_uint8.raw.gz" ->
// "engine_256x256x128_uint8".
inline std::string fileStem(const std::string& path) {
  std::filesystem::path p = std::filesystem::path(path).filename();
  if (hasGzSuffix(path)) p = p.stem();
  return p.stem().string();
}

}  // namespace isoz::input
