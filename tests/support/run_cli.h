// Test support: run the isoz binary (ISOZ_BINARY) as a user would.
#pragma once

#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace isoz::test {

struct Run {
  int status = -1;
  std::string out;  // stdout and stderr together
};

// A shell command, stdout and stderr together.
inline Run runShell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline Run runIsoz(const std::string& args) { return runShell(std::string(ISOZ_BINARY) + " " + args); }

// Exactly one line, starting "isoz: error: ", and a failing exit status.
inline void requireOneErrorLine(const Run& r) {
  CAPTURE(r.out);
  REQUIRE(r.status != 0);
  REQUIRE(r.out.rfind("isoz: error: ", 0) == 0);
  REQUIRE(r.out.find('\n') == r.out.size() - 1);
}

// A quiet (-q) run that succeeded: exit status 0 and not a line printed (no
// error, no warning).
inline void requireQuietSuccess(const Run& r) {
  CAPTURE(r.out);
  CHECK(r.status == 0);
  CHECK(r.out.empty());
}

// A scratch path for the CLI's files: $TMPDIR (or /tmp)/name.
inline std::string scratchPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/" + name;
}

}  // namespace isoz::test
