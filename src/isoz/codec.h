// isoz public API: the octree codec (standard C++ only).
//
//   std::vector<uint8_t> bytes = isoz::encodeStream(octree, header);
//   isoz::Decoded d = isoz::decodeStream(bytes.data(), bytes.size());
//   assert(d.octree == octree);
//
// The input side that turns OpenVDB grids into a SignOctree is in input.h.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/octree/surface_vertex.h"
#include "isoz/core/reference/inter_reference.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// Sizes of the parts of a stream, in bytes unless said otherwise.
struct LevelStats {
  std::size_t leafBytes = 0;   // leaf bits of this level's cells
  std::size_t signBytes = 0;   // signs of the next level's points
  std::size_t chunkBytes = 0;  // the whole chunk, with its framing
  std::uint64_t leafBits = 0;  // number of leaf symbols coded
  std::uint64_t signBits = 0;  // number of sign symbols coded
};

struct StreamStats {
  int brickLevel = 0;      // B: levels >= B are coded per brick
  std::size_t bricks = 0;  // refined level-B cells (independent substreams per level)
  std::size_t headerBytes = 0;
  std::size_t totalBytes = 0;
  std::vector<LevelStats> levels;        // one per octree level chunk (0 .. L-1), summed over bricks
  std::size_t geometryNormalBytes = 0;   // normal-pass stream (with its 26-byte parameters)
  std::size_t geometryTangentBytes = 0;  // tangent-pass stream
  std::size_t geometryChunkBytes = 0;    // both geometry chunks with their framing
  int binsTangent = 0, binsNormal = 0;   // the geometry bins used (encoder side; 0 without geometry)

  std::size_t geometryBytes() const { return geometryNormalBytes + geometryTangentBytes; }

  std::size_t leafBytes() const;
  std::size_t signBytes() const;
  std::uint64_t leafBits() const;
  std::uint64_t signBits() const;
};

struct EncodeOptions {
  ContextScheme scheme = ContextScheme::Isoz;
  // Quantisation bins of the two tangent residuals and of the normal one
  // (2..255 each). Tangent errors slide along the surface and cost little
  // distortion, normal ones do not: 6 / 20 gives lower distortion than the
  // paper's 8 / 16 at about the same rate (docs/notes/2026-12-benchmark-rounds.md, bins sweep).
  int binsTangent = 6;
  int binsNormal = 20;
  // The quality knob (isoz encode --error): when > 0, the largest quantisation
  // error along the normal, in voxels. The bins then follow from it and from
  // the residuals' range (GeometryParams::chooseForError: odd counts, bins
  // centred on the prediction), overriding binsTangent / binsNormal. The
  // tangent error is tangentError when > 0, else tangentErrorFor(normalError).
  double normalError = 0;
  double tangentError = 0;
  // Rate-distortion optimised bins (the isoz scheme only): a residual takes a
  // bin next to its nearest when that saves more bits than lambda x the added
  // squared error in bin widths; 0 keeps the nearest bin. A tangent error
  // slides along the surface, so the tangents gain and the normals do not;
  // 16 is the best lambda of a sweep (docs/notes/2026-12-24-figures-from-comments.md).
  // With it, a tangent residual is within 3 x the tangent error (the nearest
  // bin's neighbour at most).
  double rdoNormal = 0;
  double rdoTangent = 16;
  // The same for the normal bins of an inter frame's vertices that take
  // their reference's tangents (referenced_normal_rdo.h): where they lie
  // along the surface gives their distance to it a floor that the normal bin
  // cannot lower, so precision below it costs bits for nothing. 16: the
  // tangents' lambda (docs/notes/2026-12-24-format-3.4.md, "2026-12-25").
  double rdoReferencedNormal = 16;
  // Rebuild the octree as the decoder will while encoding, and compare it with
  // the input (throws std::logic_error on a mismatch). Costs a decode's octree
  // rebuild on top of the encode; the tests check the same by decoding.
  bool verify = false;
  // Brick level B: -1 chooses it from the surface, the finest
  // level whose refined cells hold >= brickSurfaceCells unit surface cells
  // each on average (so a 257^3 scan is one brick and a 2048^3 level set
  // dozens); 0 is one brick. Bricks are coded and decoded independently.
  // Why 100,000: docs/ARCHITECTURE.md, "Bricks".
  int brickLevel = -1;
  std::size_t brickSurfaceCells = 100000;
  // Threads coding bricks (0: all cores). The bytes do not depend on it.
  int threads = 0;
  // An inter frame of a sequence (sequence.h, core/sequence/sequence_codec.cpp):
  // the contexts also see the previous frame (inter_reference.h), and the
  // stream is marked so (StreamHeader::features: interFrame, geometryReference).
  // Empty for a stand-alone stream.
  InterReference inter;

  // The one home of the encoder's option checks (the command line, the
  // Python module, the input pipeline, encode.h, and encodeStream itself
  // all call it; the command line has no range checks of its own): throws
  // std::invalid_argument, one line naming the option as `given` spells it,
  // for a value out of range or a combination that cannot be honoured.
  struct Given;
  void validate(const Given& given) const;
  void validate() const;  // as given by a C++ caller: geometry coded, nothing set but what differs from the default
};

// What validate() needs to know of the caller besides the values: what the
// user set (a bin count set together with an error is a conflict, since the
// error chooses the bins; an error set to 0 is out of range, not "unset"),
// whether vertex positions will be coded, and the names of the options in
// the caller's language (default: the command line's).
struct EncodeOptions::Given {
  bool error = false;    // normalError was set (else it is set when nonzero)
  bool bins = false;     // binsTangent or binsNormal was set
  bool geometry = true;  // vertex positions will be coded
  struct Names {
    const char* error = "--error";
    const char* binsTangent = "--bins-tangent";
    const char* binsNormal = "--bins-normal";
    const char* bins = "--bins-tangent/--bins-normal";
    const char* noGeometry = "--no-geometry";
    const char* brickLevel = "--brick-level";
    const char* threads = "--threads";
  } names;
};

// Encodes a complete octree. `header` supplies the metadata (transform, iso,
// inside convention, grid name, source); domain, root signs, scheme and chunk
// count are filled in here. `vertexPositions`, when given, are the positions
// (lattice coordinates) of surfaceVertices(octree), in that order: they are
// coded as geometry residuals. `decodedPositions`, when given, receives what a
// decoder will reconstruct from them (the quantised positions).
// Throws std::invalid_argument for an incomplete octree, a wrong vertex count
// or options that EncodeOptions::validate() refuses.
std::vector<std::uint8_t> encodeStream(const SignOctree& octree, StreamHeader header, const EncodeOptions& options = {},
                                       StreamStats* stats = nullptr, const std::vector<Vec3>* vertexPositions = nullptr,
                                       std::vector<Vec3>* decodedPositions = nullptr);
// The same bytes, consuming the octree (left empty): it is cut into the
// bricks as they are made instead of copied, which halves the encoder's peak.
std::vector<std::uint8_t> encodeStream(SignOctree&& octree, StreamHeader header, const EncodeOptions& options = {},
                                       StreamStats* stats = nullptr, const std::vector<Vec3>* vertexPositions = nullptr,
                                       std::vector<Vec3>* decodedPositions = nullptr);
// The same bytes, consuming the octree and the vertex positions (both left
// empty): the positions are given back as soon as they are split into the
// bricks, which lowers the peak of a large encode
// (docs/notes/2026-12-24-figures-from-comments.md).
std::vector<std::uint8_t> encodeStream(SignOctree&& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, std::vector<Vec3>&& vertexPositions);
struct BrickSplit;  // isoz/core/octree/bricks.h
// The same bytes from an octree built as its top and bricks
// (buildSignOctreeBricks, with the options' brick level or rule), consuming
// it and the positions: the encoder at scale never holds the whole octree.
// The split is trusted to be complete; a brick level other than the one
// options.brickLevel asks for is std::invalid_argument.
std::vector<std::uint8_t> encodeStream(BrickSplit&& split, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, std::vector<Vec3>&& vertexPositions);

struct DecodeOptions {
  // Decode a prefix: a stream cut anywhere after its header is not an error;
  // decoding stops at the last reliably decoded bit.
  bool allowPrefix = false;
  // Use only the first maxBytes bytes of the buffer (implies allowPrefix).
  std::size_t maxBytes = std::numeric_limits<std::size_t>::max();
  // Bounds against hostile streams (decode_budget.h): past one, decoding
  // stops with a LimitError before it allocates, whatever the stream claims.
  // maxVertices: mesh vertices of the finest level (the default, 2^26 = 67 M,
  // leaves room above the largest surface of the shared data, the 2048^3
  // sphere level set). maxCells: octree cells over all levels; 0 is 8 x
  // maxVertices, well above what real surfaces have
  // (docs/notes/2026-12-24-figures-from-comments.md).
  std::size_t maxVertices = std::size_t(1) << 26;
  std::size_t maxCells = 0;
  // Threads decoding bricks (0: all cores). The result does not depend on it.
  int threads = 0;
  // Region of interest, in the grid's index space (inclusive box): only the
  // bricks that meet it are decoded; the rest stay coarse (their brick-level
  // cell), so the surface is still watertight. Not set: every brick.
  struct Box {
    std::array<double, 3> lo{}, hi{};
  };
  std::optional<Box> region;
  // The previous frame, for an inter frame of a sequence (which does not
  // decode without it; its geometry needs inter.vertices when the stream's
  // geometry refers to them). Ignored for other streams.
  InterReference inter;
};

struct Decoded {
  StreamHeader header;
  SignOctree octree;
  StreamStats stats;
  bool complete = false;                // every chunk decoded
  int levelsComplete = 0;               // octree level chunks fully decoded (in every brick decoded)
  std::size_t bricksDecoded = 0;        // bricks decoded (all unless DecodeOptions::region)
  bool hasGeometry = false;             // the stream carries geometry chunks
  std::vector<SurfaceVertex> vertices;  // surface vertices of the finest level (once geometry chunks are reached)
  std::size_t surfaceVertices = 0;      // their number (also when decodeStreamBricks keeps none)
  std::vector<Vec3> vertexPositions;    // their positions, lattice coordinates
  std::size_t normalsDecoded = 0;       // vertices whose normal residual arrived
  std::size_t tangentsDecoded = 0;      // ... and whose tangent residuals arrived
};

// A stream that needs more than DecodeOptions' limits allow. It may be valid
// (the message says which limit to raise); it is a FormatError so that every
// caller that handles bad streams handles it too.
class LimitError : public FormatError {
 public:
  using FormatError::FormatError;
};

// Throws FormatError on a corrupted stream, and on a truncated one unless
// allowPrefix (or maxBytes) says a prefix is expected; LimitError past a limit.
// A stream is corrupt, besides bad framing and CRCs, when it describes what no
// encoder writes (docs/FORMAT.md, "Validity"): an inside sign on the domain
// boundary, a sign that contradicts a leaf or a neighbouring brick, a refined
// cell with no surface below it. So every octree it accepts meshes into a
// closed manifold.
Decoded decodeStream(const std::uint8_t* data, std::size_t size, const DecodeOptions& options = {});

}  // namespace isoz
