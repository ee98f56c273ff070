// Options that several commands declare alike, so that their names, checks
// and help say the same everywhere.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

namespace isoz::cli {

// -q,--quiet (decode, encode, rd, render), as zstd -q: `also` ends its help
// (encode: what --json still prints).
inline CLI::Option* addQuietFlag(CLI::App* c, bool& quiet, const std::string& also = "") {
  return c->add_flag("-q,--quiet", quiet,
                     "Print nothing but warnings and errors: no progress lines, no summary" + also);
}

// --samples of the commands that measure prefixes' Metro distances (rd,
// render): per direction, 100 to 10^8.
inline CLI::Option* addMetroSamplesOption(CLI::App* c, std::size_t& samples, const std::string& help) {
  return c->add_option("--samples", samples, help)->check(CLI::Range(std::size_t(100), std::size_t(100000000)));
}

}  // namespace isoz::cli
