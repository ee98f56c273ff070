#include "batch.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "command.h"
#include "format_util.h"
#include "isoz/report/json_builder.h"
#include "process_stats.h"

namespace isoz::cli {
namespace {

namespace fs = std::filesystem;

bool isPattern(const std::string& s) {
  std::error_code ec;
  return s.find_first_of("*?[") != std::string::npos && !fs::exists(s, ec);
}

std::uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : std::uint64_t(n);
}

}  // namespace

std::vector<std::string> expandInputs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (!isPattern(a)) {
      out.push_back(a);
      continue;
    }
    glob_t g{};
    const int r = glob(a.c_str(), 0, nullptr, &g);
    std::vector<std::string> matches(g.gl_pathv, g.gl_pathv + (r == 0 ? g.gl_pathc : 0));
    globfree(&g);
    if (matches.empty()) throw UsageError("no file matches " + a);
    std::sort(matches.begin(), matches.end());
    out.insert(out.end(), matches.begin(), matches.end());
  }
  return out;
}

bool isBatch(const std::vector<std::string>& args, const std::string& output) {
  std::error_code ec;
  return args.size() > 1 || std::any_of(args.begin(), args.end(), isPattern) ||
         (!output.empty() && (output.back() == '/' || fs::is_directory(output, ec)));
}

int runBatch(const std::vector<std::string>& inputs, const BatchCommand& c) {
  if (c.outDir.empty()) throw UsageError("a batch needs -o FOLDER/ for its outputs");
  std::map<std::string, std::string> seen;  // output -> input
  std::vector<std::string> outputs;
  for (const std::string& in : inputs) {
    const std::string out = (fs::path(c.outDir) / c.outputName(in)).string();
    const auto [it, fresh] = seen.emplace(out, in);
    if (!fresh)
      throw UsageError(it->second + " and " + in + " would both write " + out + ": give them different names");
    outputs.push_back(out);
  }
  std::error_code ec;
  fs::create_directories(c.outDir, ec);
  if (!fs::is_directory(c.outDir, ec)) throw UsageError("cannot create the folder " + c.outDir);

  Stopwatch total;
  std::uint64_t bytesIn = 0, bytesOut = 0;
  std::size_t failed = 0;
  nlohmann::json files = nlohmann::json::array();
  const std::size_t width = std::to_string(inputs.size()).size();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string& in = inputs[i];
    const std::string& out = outputs[i];
    std::string index = std::to_string(i + 1);
    index = "[" + std::string(width - index.size(), ' ') + index + "/" + std::to_string(inputs.size()) + "]";
    Stopwatch t;
    try {
      c.run(in, out);
    } catch (const std::exception& e) {
      ++failed;
      std::cerr << "isoz: error: " << in << ": " << e.what() << "\n";
      if (c.json) files.push_back({{"input", in}, {"error", e.what()}});
      continue;
    }
    const double seconds = t.seconds();
    const std::uint64_t a = fileSize(in), b = fileSize(out);
    bytesIn += a;
    bytesOut += b;
    if (c.json) {
      files.push_back({{"input", in}, {"output", out}, {"bytes_in", a}, {"bytes_out", b}, {"seconds", seconds}});
    } else if (!c.quiet) {
      std::cout << index << " " << in << " -> " << out << "  " << withCommas(a) << " B -> " << withCommas(b) << " B ("
                << (b ? fixed(double(a) / double(b), 2) : std::string("-")) << " : 1), " << secondsText(seconds)
                << std::endl;
    }
  }
  const double seconds = total.seconds();
  const std::size_t done = inputs.size() - failed;
  if (c.json) {
    std::cout << report::jsonDump(nlohmann::json{{"files", files},
                                                 {"succeeded", done},
                                                 {"failed", failed},
                                                 {"bytes_in", bytesIn},
                                                 {"bytes_out", bytesOut},
                                                 {"seconds", seconds}},
                                  2)
              << "\n";
  } else if (!c.quiet) {  // -q: the failures were said one by one, on stderr
    std::cout << c.verb << " " << done << " of " << inputs.size() << " files: " << withCommas(bytesIn) << " B -> "
              << withCommas(bytesOut) << " B (ratio " << (bytesOut ? fixed(double(bytesIn) / double(bytesOut), 2) : "-")
              << " : 1), " << secondsText(seconds);
    if (failed) std::cout << "; " << failed << " failed";
    std::cout << "\n";
  }
  return failed ? 1 : 0;
}

}  // namespace isoz::cli
