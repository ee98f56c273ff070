// Shared bits of the benchmark programs: input options, timing, memory.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "isoz/input.h"
#include "process_stats.h"

namespace isoz::bench {

struct InputArgs {
  std::string path;
  double iso = 0;
  bool isoGiven = false;
  std::string inside;
  int resolution = 256;

  void add(CLI::App& app) {
    app.add_option("input", path, "Input file (.vdb, .raw[.gz], mesh)")->required();
    app.add_option_function<double>(
        "--iso", [this](double v) { iso = v, isoGiven = true; }, "Iso value");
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

// The CLI's own timer and memory reading, so the two report alike.
using cli::peakMemoryBytes;
using cli::Stopwatch;

}  // namespace isoz::bench
