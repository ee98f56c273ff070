// Test support: paths into the shared data set (ISOZ_SHARED_DATA). A data test
// never skips: a missing file fails it, with the path and how to fix it.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

namespace isoz::test {

// ISOZ_SHARED_DATA/relative, not checked: for the CLI tests, which hand the
// path to isoz (a missing file is then the CLI's error, which they see).
inline std::string sharedDataPath(const std::string& relative) {
  return std::string(ISOZ_SHARED_DATA) + "/" + relative;
}

// ISOZ_SHARED_DATA/relative; fails the test case when the file is not there.
inline std::string sharedData(const std::string& relative) {
  const std::string path = sharedDataPath(relative);
  if (!std::filesystem::exists(path))
    FAIL("shared data file " << path << " is missing (configure with -DISOZ_SHARED_DATA=/path/to/shared/data)");
  return path;
}

}  // namespace isoz::test
