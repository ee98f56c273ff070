// encodeInput and InputSequenceEncoder (encode.h): the one pipeline from a
// loaded input to a stream, for the command line, Python and sequences.
#include "isoz/encode.h"

#include <chrono>
#include <utility>

#include "isoz/core/mesh/dual_contour.h"

namespace isoz {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void say(const InputEncodeOptions& options, const std::string& what) {
  if (options.progress) options.progress(what);
}

const InputEncodeOptions& checked(const InputEncodeOptions& options) {
  options.validate();
  return options;
}

}  // namespace

void InputEncodeOptions::validate() const {
  EncodeOptions::Given g = given;
  g.geometry = geometry;
  codec.validate(g);
}

EncodedInput encodeInput(InputGrid& input, const InputEncodeOptions& options) {
  options.validate();
  EncodedInput out;
  auto start = std::chrono::steady_clock::now();
  if (!options.geometry) {
    say(options, "building the sign octree");
    BuiltOctree built = buildOctree(input);
    input.grid.reset();  // the samples are not needed any more: give their memory back before coding
    out.seconds.build = secondsSince(start);
    start = std::chrono::steady_clock::now();
    out.meshVertices = meshVertexCount(built.octree);
    out.seconds.mesh = secondsSince(start);
    out.header = built.header;
    out.header.domain = built.octree.domain();
    out.surfaceCells = built.octree.surfaceCellCount();
    out.emptyReason = built.stats.emptyReason;
    say(options, "encoding");
    start = std::chrono::steady_clock::now();
    // The octree is consumed: cut into bricks rather than copied.
    out.bytes = encodeStream(std::move(built.octree), built.header, options.codec, &out.stats);
  } else {
    // The vertices are placed from the surface cells, then the samples are
    // released, then the octree is built as bricks: never the samples and
    // the octree at once, nor the octree whole.
    const Placement placement = options.placement ? *options.placement : defaultPlacement(input);
    out.placement = placement;
    say(options, std::string("building the sign octree and placing vertices (") + placementName(placement) + ")");
    std::vector<Vec3> positions;
    const EncodeOptions& c = options.codec;
    BuiltBricks bricks =
        buildBricksAndPlace(input, placement, BrickChoice{c.brickLevel, c.brickSurfaceCells, c.threads}, positions);
    input.grid.reset();
    out.seconds.place = bricks.stats.placeSeconds;
    out.seconds.mesh = bricks.countSeconds;
    out.seconds.build = secondsSince(start) - out.seconds.place - out.seconds.mesh;
    out.meshVertices = bricks.meshVertices;
    out.header = bricks.header;
    out.header.domain = bricks.split.top.domain();
    out.surfaceCells = bricks.stats.surfaceCells;
    out.emptyReason = bricks.stats.emptyReason;
    say(options, "encoding");
    start = std::chrono::steady_clock::now();
    out.bytes = encodeStream(std::move(bricks.split), bricks.header, c, &out.stats, std::move(positions));
  }
  out.seconds.encode = secondsSince(start);
  out.header.features.scheme = options.codec.scheme;
  return out;
}

InputSequenceEncoder::InputSequenceEncoder(std::uint32_t frameCount, const InputEncodeOptions& options,
                                           const SequenceOptions& sequence)
    : options_(checked(options)), encoder_(frameCount, options.codec, sequence) {}

InputSequenceEncoder::Frame InputSequenceEncoder::add(InputGrid& input, bool countVertices) {
  Frame out;
  std::vector<Vec3> positions;
  BuiltOctree built =
      options_.geometry
          ? buildOctreeAndPlace(input, options_.placement ? *options_.placement : defaultPlacement(input), positions)
          : buildOctree(input);
  input.grid.reset();
  out.emptyReason = built.stats.emptyReason;
  if (countVertices) out.meshVertices = meshVertexCount(built.octree);
  out.stats = encoder_.add(std::move(built.octree), built.header, options_.geometry ? &positions : nullptr);
  return out;
}

}  // namespace isoz
