// encodeStream: the whole octree and its geometry as a stream.
//
// The octree is split at the brick level B (octree/bricks.h). The top (levels
// 0..B-1, and the leaf bits of level B that say which level-B cells are
// bricks) is coded as in the paper, one chunk per level. Every brick is then
// coded on its own, in parallel: its levels from a copy of the context models
// as the top left them, its geometry from fresh models. The file interleaves
// the bricks level by level ('B' chunks: one substream per brick), so a
// prefix still refines the whole surface coarse to fine.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/codec/brick_coding.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/level_coding.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/format/header_bits.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/octree/cell_sheets.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {
namespace {

std::size_t varintSize(std::uint64_t v) {
  std::size_t n = 1;
  while (v >= 0x80) v >>= 7, ++n;
  return n;
}

std::size_t chunkSize(const Chunk& c) { return 1 + varintSize(c.payload.size()) + 4 + c.payload.size(); }

// What one brick's coding produced.
struct BrickOutput {
  std::vector<std::vector<std::uint8_t>> levels;  // local level j: the substream of level B + j
  std::vector<LevelStats> stats;
  ResidualRange residuals;  // their extent: the residuals themselves are made again when the geometry is coded
  GeometryStreams geometry;
  std::vector<Vec3> decoded;  // quantised positions, brick-local lattice coordinates
};

// Codes one brick's levels and (when positions are given) computes its
// vertices' residuals: the geometry is coded once the whole stream's
// parameters are known.
BrickOutput encodeBrick(const BrickSplit& split, std::size_t b, const StreamCoding& coding,
                        const EncodeOptions& options, const std::vector<Vec3>* positions, int threads) {
  const SignOctree& brick = split.bricks[b];
  const int depth = brick.depth();
  BrickOutput out;
  out.stats.resize(std::size_t(depth));
  OctreeModels models = coding.brickModels();
  SignOctree mirror = options.verify ? coding.brickStart(split.top, split.keys[b]) : SignOctree();
  OctreeTraversal<RangeEncoder> t =
      options.verify ? coding.brickTraversal<RangeEncoder>(models, split.top, split.keys[b], mirror, &brick)
                     : coding.brickTraversal<RangeEncoder>(models, split.top, split.keys[b], brick);
  // The residuals need only the octree and the positions: with a thread to
  // spare they are made while the octree is coded.
  parallelFor(positions ? 2 : 1, threads, [&](std::size_t task) {
    if (task == 0)
      for (int j = 0; j < depth; ++j) out.levels.push_back(encodeLevel(t, j, j > 0, out.stats[std::size_t(j)]));
    else
      out.residuals = residualRange(geometryResiduals(brick, *positions));
  });
  if (options.verify && mirror != brick)
    throw std::logic_error("encoder mirror differs from brick " + std::to_string(b));
  return out;
}

// Fills in the header for an octree of `domain` cut at brick level B.
void fillHeader(const Domain& domain, std::uint8_t rootCorners, int B, StreamHeader& header,
                const EncodeOptions& options, bool geometry) {
  if (geometry) chooseGeometryParams(options, std::vector<ResidualRange>());  // bad options fail before any work
  header.domain = domain;
  FormatFeatures f;
  f.scheme = options.scheme;
  f.interFrame = options.inter.inter();
  f.geometryReference = geometry && options.inter.vertices != nullptr;
  f.referenceTangents = options.inter.referenceTangents;
  f.tangentFlags = options.inter.tangentFlags;
  f.smoothMotion = options.inter.smooth != nullptr;
  f.refinedReferences = options.inter.refinedReferences;
  f.clampedTangents = options.inter.clampedTangents;
  // Each only with the one it requires, as the stream will say: the coding
  // loops ask these (StreamCoding), the writer writes them.
  header.features = withRequirements(f);
  header.rootCorners = rootCorners;
  // The surface is closed because the domain boundary is outside (a decoder
  // refuses inside signs there as corrupt); the traversal checks the rest.
  if (header.rootCorners != 0)
    throw std::invalid_argument("encodeStream: the octree has inside points on the domain boundary (root corners)");
  header.brickLevel = std::uint8_t(B);
}

// Checks the octree and fills in the header; returns the brick level.
int prepare(const SignOctree& octree, StreamHeader& header, const EncodeOptions& options, bool geometry) {
  options.validate();  // a C++ caller's options are checked as the command line's are
  if (!octree.complete()) throw std::invalid_argument("encodeStream needs a complete octree");
  const int L = octree.depth();
  const int B = options.brickLevel >= 0 ? std::min(options.brickLevel, L - 1)
                                        : chooseBrickLevel(octree, options.brickSurfaceCells);
  fillHeader(octree.domain(), octree.level(0)[0].corners, B, header, options, geometry);
  return B;
}

// Calls visit(b) for every vertex of the whole octree, in its order
// (surfaceVertices): b is the brick of the vertex's unit cell, whose corner
// signs (and so its number of sheets) the brick's own copy of the cell holds.
template <class Visit>
void forEachVertexBrick(const BrickSplit& split, Visit&& visit) {
  if (split.unitCellBrick.empty()) {  // the bricks' unit cells one brick after another
    for (std::uint32_t b = 0; b < split.bricks.size(); ++b) {
      const SignOctree& brick = split.bricks[b];
      for (const OctreeCell& c : brick.level(brick.depth()).cells())
        for (int s = 0; s < cellSheets(c.corners).count; ++s) visit(b);
    }
    return;
  }
  std::vector<std::size_t> cursor(split.bricks.size(), 0);
  for (const std::uint32_t b : split.unitCellBrick) {
    const SignOctree& brick = split.bricks[b];
    const int sheets = cellSheets(brick.level(brick.depth())[cursor[b]++].corners).count;
    for (int s = 0; s < sheets; ++s) visit(b);
  }
}

// Every brick's cells (which track its work), for the schedule.
std::vector<std::size_t> brickCells(const BrickSplit& split) {
  std::vector<std::size_t> cells(split.bricks.size());
  for (std::size_t b = 0; b < cells.size(); ++b) cells[b] = split.bricks[b].cellCount();
  return cells;
}

// The stream of an octree already split into bricks, phase by phase (run());
// `vertexPositions` are the positions of the whole octree's surfaceVertices
// when given (then the stream has geometry).
class SplitEncode {
 public:
  SplitEncode(const BrickSplit& split, const StreamHeader& header, const EncodeOptions& options,
              const std::vector<Vec3>* vertexPositions, std::vector<Vec3>* decodedPositions,
              std::vector<Vec3>* consumedPositions)
      : split_(split),
        header_(header),
        options_(options),
        layout_(header.domain.levels, header.brickLevel, vertexPositions != nullptr),
        coding_(header, options.inter),
        schedule_(brickCells(split), options.threads),
        positions_(vertexPositions),
        decodedPositions_(decodedPositions),
        consumedPositions_(consumedPositions),
        chunks_(layout_.chunkCount()) {}

  std::vector<std::uint8_t> run(StreamStats* stats) {
    placePositions();
    encodeTop();
    encodeBricks();
    writeLevelChunks();
    if (layout_.hasGeometry()) {
      encodeGeometries();
      if (decodedPositions_) gatherDecoded();
    }
    std::vector<std::uint8_t> bytes = writeStream(header_, chunks_);
    st_.totalBytes = bytes.size();
    st_.headerBytes = bytes.size() - st_.geometryChunkBytes;
    for (const auto& ls : st_.levels) st_.headerBytes -= ls.chunkBytes;
    if (stats) *stats = st_;
    return bytes;
  }

 private:
  std::size_t bricks() const { return split_.bricks.size(); }
  void setChunk(std::size_t index, std::vector<std::uint8_t> payload) {
    chunks_[index] = Chunk{layout_.type(index), std::move(payload)};
  }

  // Vertex positions per brick, in brick coordinates (each brick's vertices
  // keep their relative order: splitting is a stable filter). The positions
  // are the encoder's largest arrays after the octree, so no second copy of
  // them all is made where it can be helped:
  // - when the bricks' unit cells come one brick after another in the whole
  //   level (an octree in Morton order, as the builder and the decoders make
  //   them: a brick is a subtree), so do their vertices, and a brick's
  //   positions are cut from the whole ones while it is coded (positionsOf);
  // - otherwise they are sorted into bricks up front, sized exactly (growing
  //   by doubling would hold up to twice them), and the caller's given back
  //   here when it hands them over.
  void placePositions() {
    const std::size_t nb = bricks();
    brickPositions_.resize(nb);
    brickFirst_.assign(nb + 1, 0);
    offset_.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) offset_[b] = brickOffset(header_.domain, split_.bricks[b].domain());
    runs_ = std::is_sorted(split_.unitCellBrick.begin(), split_.unitCellBrick.end());
    if (!layout_.hasGeometry()) return;
    for (std::size_t b = 0; b < nb; ++b) brickFirst_[b + 1] = brickFirst_[b] + surfaceVertexCount(split_.bricks[b]);
    if (brickFirst_[nb] != positions_->size())
      throw std::invalid_argument("encodeStream: " + std::to_string(positions_->size()) + " vertex positions for " +
                                  std::to_string(brickFirst_[nb]) + " surface vertices");
    if (runs_) return;
    for (std::size_t b = 0; b < nb; ++b) brickPositions_[b].reserve(brickFirst_[b + 1] - brickFirst_[b]);
    std::size_t i = 0;
    forEachVertexBrick(split_, [&](std::uint32_t b) {
      const Vec3& p = (*positions_)[i++];
      brickPositions_[b].push_back({p[0] - offset_[b][0], p[1] - offset_[b][1], p[2] - offset_[b][2]});
    });
    releasePositions();
  }
  // The caller's positions are not read again.
  void releasePositions() {
    if (consumedPositions_) std::vector<Vec3>().swap(*consumedPositions_);
    positions_ = nullptr;
  }

  // Brick b's positions: cut from the whole ones into `cut` (runs), else
  // sorted already. Asked twice, for the residuals' extent beside the octree
  // and for the geometry: all bricks' residuals at once would be a third
  // more than the positions.
  const std::vector<Vec3>& positionsOf(std::size_t b, std::vector<Vec3>& cut) const {
    if (!runs_) return brickPositions_[b];
    cut.clear();
    cut.reserve(brickFirst_[b + 1] - brickFirst_[b]);
    for (std::size_t i = brickFirst_[b]; i < brickFirst_[b + 1]; ++i) {
      const Vec3& q = (*positions_)[i];
      cut.push_back({q[0] - offset_[b][0], q[1] - offset_[b][1], q[2] - offset_[b][2]});
    }
    return cut;
  }

  // Brick b's share of the input normals (options.inter.inputNormals, in the
  // whole octree's vertex order), or none.
  std::vector<Vec3> normalsOf(std::size_t b) const {
    std::vector<Vec3> out;
    const std::vector<Vec3>* n = options_.inter.inputNormals;
    if (!n || n->size() != brickFirst_[bricks()]) return out;
    if (runs_)
      return std::vector<Vec3>(n->begin() + std::ptrdiff_t(brickFirst_[b]),
                               n->begin() + std::ptrdiff_t(brickFirst_[b + 1]));
    std::size_t i = 0;
    forEachVertexBrick(split_, [&](std::uint32_t c) {
      if (c == b) out.push_back((*n)[i]);
      ++i;
    });
    return out;
  }

  // The top: levels 0..B-1 (a chunk each), then the leaf bits of level B
  // (the shared part of its chunk).
  void encodeTop() {
    const int B = layout_.brickLevel();
    st_.brickLevel = B;
    st_.bricks = bricks();
    st_.levels.resize(std::size_t(layout_.levels()));
    SignOctree mirror(header_.domain);
    mirror.level(0).add(OctreeCell{split_.top.level(0)[0].key, header_.rootCorners, CellState::Pending});
    {
      OctreeTraversal<RangeEncoder> top = options_.verify ? coding_.topTraversal<RangeEncoder>(mirror, &split_.top)
                                                          : coding_.topTraversal<RangeEncoder>(split_.top);
      for (int l = 0; l < B; ++l)
        setChunk(layout_.levelChunk(l), encodeLevel(top, l, true, st_.levels[std::size_t(l)]));
      RangeEncoder leafCoder;
      top.leafPass(B, leafCoder);
      st_.levels[std::size_t(B)].leafBits += leafCoder.symbols();
      sharedLeaf_ = leafCoder.finish();
      st_.levels[std::size_t(B)].leafBytes += sharedLeaf_.size();
    }
    if (options_.verify && mirror != split_.top)
      throw std::logic_error("encoder mirror differs from the input octree's top");
  }

  // The bricks, each on its own, from the top's models, largest first.
  void encodeBricks() {
    coding_.freezeTop();
    bricks_.resize(bricks());
    schedule_.run([&](std::size_t b) {
      std::vector<Vec3> cut;
      bricks_[b] = encodeBrick(split_, b, coding_, options_, layout_.hasGeometry() ? &positionsOf(b, cut) : nullptr,
                               schedule_.threadsPerBrick());
    });
  }

  // The 'B' chunks: level B + j of every brick, interleaved.
  void writeLevelChunks() {
    const int B = layout_.brickLevel(), L = layout_.levels();
    for (int l = B; l < L; ++l) {
      const std::size_t j = std::size_t(l - B);
      std::vector<std::vector<std::uint8_t>> subs(bricks());
      for (std::size_t b = 0; b < bricks(); ++b) {
        subs[b] = std::move(bricks_[b].levels[j]);
        LevelStats& ls = st_.levels[std::size_t(l)];
        const LevelStats& bs = bricks_[b].stats[j];
        ls.leafBytes += bs.leafBytes, ls.signBytes += bs.signBytes, ls.leafBits += bs.leafBits,
            ls.signBits += bs.signBits;
      }
      setChunk(layout_.levelChunk(l), writeSubstreams(l == B ? sharedLeaf_ : std::vector<std::uint8_t>{}, subs));
    }
    for (int l = 0; l < L; ++l) st_.levels[std::size_t(l)].chunkBytes = chunkSize(chunks_[layout_.levelChunk(l)]);
  }

  // The geometry: one set of parameters for every brick (equal
  // quantisation, whatever the bricks), then each brick's substreams.
  void encodeGeometries() {
    const std::size_t nb = bricks();
    std::vector<ResidualRange> ranges(nb);
    for (std::size_t b = 0; b < nb; ++b) ranges[b] = bricks_[b].residuals;
    const GeometryParams params = chooseGeometryParams(options_, ranges);
    st_.binsTangent = params.binsTangent;
    st_.binsNormal = params.binsNormal;
    schedule_.run([&](std::size_t b) {
      std::vector<Vec3> cut;
      const GeometryResiduals residuals = geometryResiduals(split_.bricks[b], positionsOf(b, cut));
      std::vector<Vec3>().swap(cut);
      std::vector<Vec3>().swap(brickPositions_[b]);
      GeometryReference reference = coding_.geometryReference(split_.bricks[b].domain());
      if (reference.referenceTangents) reference.inputNormals = normalsOf(b);
      bricks_[b].geometry =
          encodeGeometry(split_.bricks[b], coding_.scheme(), params, residuals,
                         decodedPositions_ ? &bricks_[b].decoded : nullptr, reference, schedule_.threadsPerBrick(),
                         BinLambdas{options_.rdoNormal, options_.rdoTangent, options_.rdoReferencedNormal});
    });
    releasePositions();
    ByteWriter shared;
    params.write(shared);
    st_.geometryNormalBytes += shared.bytes().size();
    std::vector<std::vector<std::uint8_t>> normal(nb), tangent(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      normal[b] = std::move(bricks_[b].geometry.normal);
      tangent[b] = std::move(bricks_[b].geometry.tangent);
      st_.geometryNormalBytes += normal[b].size();
      st_.geometryTangentBytes += tangent[b].size();
    }
    setChunk(layout_.normalChunk(), writeSubstreams(shared.bytes(), normal));
    setChunk(layout_.tangentChunk(), writeSubstreams({}, tangent));
    st_.geometryChunkBytes = chunkSize(chunks_[layout_.normalChunk()]) + chunkSize(chunks_[layout_.tangentChunk()]);
  }

  // The decoder's positions, back in the whole octree's vertex order.
  void gatherDecoded() {
    decodedPositions_->clear();
    decodedPositions_->reserve(brickFirst_[bricks()]);
    std::vector<std::size_t> cursor(bricks(), 0);
    forEachVertexBrick(split_, [&](std::uint32_t b) {
      const Vec3& p = bricks_[b].decoded[cursor[b]++];
      decodedPositions_->push_back({p[0] + offset_[b][0], p[1] + offset_[b][1], p[2] + offset_[b][2]});
    });
  }

  const BrickSplit& split_;
  const StreamHeader& header_;
  const EncodeOptions& options_;
  const StreamLayout layout_;
  StreamCoding coding_;
  const BrickSchedule schedule_;
  const std::vector<Vec3>* positions_;  // null once not read again
  std::vector<Vec3>* decodedPositions_;
  std::vector<Vec3>* consumedPositions_;
  std::vector<Chunk> chunks_;  // in the layout's order
  StreamStats st_;
  bool runs_ = false;                              // the bricks' vertices come one brick after another
  std::vector<std::vector<Vec3>> brickPositions_;  // sorted into bricks (when not runs)
  std::vector<std::size_t> brickFirst_;            // runs: brick b's vertices are [brickFirst[b], brickFirst[b + 1])
  std::vector<Vec3> offset_;                       // brick lattice -> whole lattice
  std::vector<std::uint8_t> sharedLeaf_;           // level B's leaf bits
  std::vector<BrickOutput> bricks_;
};

std::vector<std::uint8_t> encodeSplit(const BrickSplit& split, const StreamHeader& header, const EncodeOptions& options,
                                      StreamStats* stats, const std::vector<Vec3>* vertexPositions,
                                      std::vector<Vec3>* decodedPositions,
                                      std::vector<Vec3>* consumedPositions = nullptr) {
  return SplitEncode(split, header, options, vertexPositions, decodedPositions, consumedPositions).run(stats);
}

}  // namespace

std::vector<std::uint8_t> encodeStream(const SignOctree& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, const std::vector<Vec3>* vertexPositions,
                                       std::vector<Vec3>* decodedPositions) {
  const int B = prepare(octree, header, options, vertexPositions != nullptr);
  return encodeSplit(splitIntoBricks(octree, B), header, options, stats, vertexPositions, decodedPositions);
}

std::vector<std::uint8_t> encodeStream(SignOctree&& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, const std::vector<Vec3>* vertexPositions,
                                       std::vector<Vec3>* decodedPositions) {
  const int B = prepare(octree, header, options, vertexPositions != nullptr);
  BrickSplit split = splitIntoBricks(std::move(octree), B);
  octree = SignOctree();
  return encodeSplit(split, header, options, stats, vertexPositions, decodedPositions);
}

std::vector<std::uint8_t> encodeStream(SignOctree&& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, std::vector<Vec3>&& vertexPositions) {
  const int B = prepare(octree, header, options, true);
  BrickSplit split = splitIntoBricks(std::move(octree), B);
  octree = SignOctree();
  std::vector<std::uint8_t> bytes =
      encodeSplit(split, header, options, stats, &vertexPositions, nullptr, &vertexPositions);
  std::vector<Vec3>().swap(vertexPositions);  // left empty, whatever happened above
  return bytes;
}

std::vector<std::uint8_t> encodeStream(BrickSplit&& split, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, std::vector<Vec3>&& vertexPositions) {
  options.validate();
  const SignOctree& top = split.top;
  const int L = top.depth(), B = split.brickLevel;
  if (L < 1 || top.level(0).size() != 1 || B < 0 || B >= L || split.keys.size() != split.bricks.size())
    throw std::invalid_argument("encodeStream: not a brick split of a complete octree");
  if (options.brickLevel >= 0 && std::min(options.brickLevel, L - 1) != B)
    throw std::invalid_argument("encodeStream: the bricks were cut at level " + std::to_string(B) +
                                ", the options ask for level " + std::to_string(options.brickLevel));
  fillHeader(top.domain(), top.level(0)[0].corners, B, header, options, true);
  std::vector<std::uint8_t> bytes =
      encodeSplit(split, header, options, stats, &vertexPositions, nullptr, &vertexPositions);
  std::vector<Vec3>().swap(vertexPositions);
  split = BrickSplit();
  return bytes;
}

}  // namespace isoz
