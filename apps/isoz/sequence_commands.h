// isoz decode / isoz info of an .isozs sequence (sequence_commands.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/levelset/level_set_options.h"

namespace isoz::cli {

struct SequenceDecodeArgs {
  std::string file, output;    // output: a mesh or .vdb file (--frame), a folder (--all)
  long long frame = -1;        // --frame K
  bool all = false;            // --all
  std::string format = "ply";  // --all: the files' format
  bool ascii = false, triangulate = false, check = false, quiet = false;
  DecodeOptions options;
  LevelSetOptions levelSet;  // .vdb frames
};

int decodeSequenceFile(const SequenceDecodeArgs& a, const std::vector<std::uint8_t>& bytes);
// headersOnly (--headers): the framing and every frame's header and chunk
// table, a cut file as far as it goes; no frame decoded.
int sequenceInfo(const std::string& file, const std::vector<std::uint8_t>& bytes, bool json, bool headersOnly);

}  // namespace isoz::cli
