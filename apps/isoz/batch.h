// Batches of files for `isoz encode` and `isoz decode`:
//
//   isoz encode frames/*.vdb -o out/          # the shell expands the pattern
//   isoz encode 'frames/*.vdb' -o out/        # isoz expands it (no argument-list limit)
//   isoz decode out/*.isoz -o meshes/ --format obj
//
// A command works on a batch when it is given several inputs, a quoted
// pattern, or an output that names a folder (ends with '/' or exists as one).
// Each file prints one line (bytes in, bytes out, ratio, time); a summary
// follows. A file that fails prints its error and the batch goes on; the exit
// status is then 1.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace isoz::cli {

// The inputs as given, with every argument holding * ? or [ that is not an
// existing file expanded by glob(3), sorted. Throws UsageError for a pattern
// that matches nothing.
std::vector<std::string> expandInputs(const std::vector<std::string>& args);

// True when `isoz encode/decode` gets several inputs, a pattern, or an output folder.
bool isBatch(const std::vector<std::string>& args, const std::string& output);

struct BatchCommand {
  std::string verb;    // "encoded", "decoded": the summary's wording
  std::string outDir;  // -o
  // The output file name (no folder) for an input: "frame_001.isoz".
  std::function<std::string(const std::string& input)> outputName;
  // Processes one file (prints nothing on stdout; throws on failure).
  std::function<void(const std::string& input, const std::string& output)> run;
  bool quiet = false;  // no per-file lines (the summary is still printed)
  bool json = false;   // one JSON object: files [{input, output, bytes_in, bytes_out, seconds}] and totals
};

// Runs the batch; returns the exit status. Creates outDir if needed. Two
// inputs that would write the same output are refused before anything runs.
int runBatch(const std::vector<std::string>& inputs, const BatchCommand& command);

}  // namespace isoz::cli
