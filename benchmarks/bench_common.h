// Shared bits of the benchmark programs: input options, timing, memory.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <fstream>
#include <string>

#include "isoz/input.h"

namespace isoz::bench {

struct InputArgs {
  std::string path;
  double iso = 0;
  bool isoGiven = false;
  std::string inside;
  int resolution = 256;

  void add(CLI::App& app) {
    app.add_option("input", path, "Input file (.vdb, .raw[.gz], mesh)")->required();
    app.add_option_function<double>("--iso", [this](double v) { iso = v, isoGiven = true; }, "Iso value");
    app.add_option("--inside", inside, "below | above")->check(CLI::IsMember({"below", "above"}));
    app.add_option("--resolution", resolution, "Mesh inputs: voxels along the longest side");
  }
  InputOptions options() const {
    InputOptions o;
    if (isoGiven) o.iso = iso;
    if (!inside.empty()) o.inside = inside == "below" ? Inside::Below : Inside::Above;
    o.resolution = resolution;
    return o;
  }
};

class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void restart() { start_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

inline std::uint64_t peakMemoryBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      std::uint64_t kb = 0;
      status >> kb;
      return kb * 1024;
    }
    std::getline(status, key);
  }
  return 0;
}

}  // namespace isoz::bench
