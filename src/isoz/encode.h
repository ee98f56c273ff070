// isoz public API: one entry point from a loaded input to a stream (OpenVDB, TBB).
//
//   isoz::InputGrid in = isoz::loadInput("bunny.vdb", {});
//   isoz::EncodedInput out = isoz::encodeInput(in, {});   // out.bytes: the .isoz stream
//
// What `isoz encode`, the Python module (isoz.encode) and their sequence
// forms run: the options are checked once (EncodeOptions::validate), the
// vertices are placed from the surface cells, the samples are released, and
// the octree is built as its top and bricks and coded from them: the
// samples and the octree are never held at once, nor the octree whole.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/sequence.h"

namespace isoz {

struct InputEncodeOptions {
  EncodeOptions codec;
  bool geometry = true;                // false: the octree only (isoz encode --no-geometry)
  std::optional<Placement> placement;  // default: defaultPlacement(input)
  // What the caller set explicitly and how it names the options, for the
  // checks and their messages (EncodeOptions::validate). geometry is taken
  // from above.
  EncodeOptions::Given given;
  // Called with one line before each long step ("building the sign octree ...", "encoding").
  std::function<void(const std::string&)> progress;

  // codec.validate(given, with geometry as above); std::invalid_argument.
  void validate() const;
};

struct EncodedInput {
  std::vector<std::uint8_t> bytes;  // the stream
  StreamStats stats;
  StreamHeader header;                 // as written (domain and context scheme filled in)
  std::optional<Placement> placement;  // how the vertices were placed (none without geometry)
  std::size_t meshVertices = 0;        // the decoded mesh's vertex count (the rate's denominator)
  std::size_t surfaceCells = 0;        // unit cells the surface crosses
  std::string emptyReason;             // BuildStats::emptyReason: why the surface is empty, if it is
  struct Seconds {
    double build = 0, place = 0, mesh = 0, encode = 0;  // mesh: meshing to count meshVertices
  } seconds;
};

// Checks the options, then builds, places and codes `input`. Releases
// input.grid (resets it; other references keep the samples) as soon as the
// vertices are placed. Throws std::invalid_argument for bad options and
// InputError for an input buildOctree refuses; an empty surface is coded
// (emptyReason says why it is empty).
EncodedInput encodeInput(InputGrid& input, const InputEncodeOptions& options);

// A sequence of loaded inputs (.isozs): each frame is built whole (the next
// frame is coded against its octree), coded and dropped.
class InputSequenceEncoder {
 public:
  // Checks the options (as encodeInput) and the sequence's (std::invalid_argument).
  InputSequenceEncoder(std::uint32_t frameCount, const InputEncodeOptions& options,
                       const SequenceOptions& sequence = {});

  struct Frame {
    SequenceFrameStats stats;
    std::size_t meshVertices = 0;  // counted only when countVertices
    std::string emptyReason;       // BuildStats::emptyReason: why the frame's surface is empty, if it is
  };
  // Codes the next frame; releases input.grid as encodeInput does.
  Frame add(InputGrid& input, bool countVertices = false);
  std::uint32_t framesAdded() const { return encoder_.framesAdded(); }
  // The file; std::logic_error before every announced frame was added.
  const std::vector<std::uint8_t>& bytes() const { return encoder_.bytes(); }

 private:
  InputEncodeOptions options_;
  SequenceEncoder encoder_;
};

}  // namespace isoz
