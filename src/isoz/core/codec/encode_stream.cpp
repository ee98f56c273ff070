// encodeStream: the whole octree and its geometry as a format-2 stream.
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
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/level_coding.h"
#include "isoz/core/codec/surface_vertices.h"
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
BrickOutput encodeBrick(const BrickSplit& split, std::size_t b, const OctreeModels& topModels,
                        const EncodeOptions& options, const std::vector<Vec3>* positions, int threads) {
  const SignOctree& brick = split.bricks[b];
  const int depth = brick.depth();
  BrickOutput out;
  out.stats.resize(std::size_t(depth));
  OctreeModels models = topModels.fork();
  SignOctree mirror(brick.domain());
  mirror.level(0).add(brick.level(0)[0]);  // the brick cell: refined, corners from the top
  OctreeTraversal<RangeEncoder> t = options.verify
                                        ? OctreeTraversal<RangeEncoder>(mirror, &brick, options.scheme, models)
                                        : OctreeTraversal<RangeEncoder>(brick, options.scheme, models);
  t.setBrick(&split.top, split.top.depth() - depth, split.keys[b]);
  t.setReference(options.inter.signs, split.top.domain());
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
  header.scheme = options.scheme;
  header.interFrame = options.inter.inter();
  header.geometryReference = header.interFrame && geometry && options.inter.vertices != nullptr;
  header.referenceTangents = header.geometryReference && options.inter.referenceTangents;
  header.rootCorners = rootCorners;
  // The surface is closed because the domain boundary is outside (a decoder
  // refuses inside signs there as corrupt); the traversal checks the rest.
  if (header.rootCorners != 0)
    throw std::invalid_argument("encodeStream: the octree has inside points on the domain boundary (root corners)");
  header.brickLevel = std::uint8_t(B);
}

// Checks the octree and fills in the header; returns the brick level.
int prepare(const SignOctree& octree, StreamHeader& header, const EncodeOptions& options, bool geometry) {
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

// The stream of an octree already split into bricks; `vertexPositions` are
// the positions of the whole octree's surfaceVertices when given.
std::vector<std::uint8_t> encodeSplit(const BrickSplit& split, const StreamHeader& header, const EncodeOptions& options,
                                      StreamStats* stats, const std::vector<Vec3>* vertexPositions,
                                      std::vector<Vec3>* decodedPositions,
                                      std::vector<Vec3>* consumedPositions = nullptr) {
  const Domain domain = header.domain;
  const int L = domain.levels;
  const int B = header.brickLevel;
  const std::size_t nb = split.bricks.size();

  // Vertex positions per brick, in brick coordinates (each brick's vertices
  // keep their relative order: splitting is a stable filter). The positions
  // are the encoder's largest arrays after the octree, so no second copy of
  // them all is made where it can be helped:
  // - when the bricks' unit cells come one brick after another in the whole
  //   level (an octree in Morton order, as the builder and the decoders make
  //   them: a brick is a subtree), so do their vertices, and a brick's
  //   positions are cut from the whole ones while it is coded;
  // - otherwise they are sorted into bricks up front, sized exactly (growing
  //   by doubling would hold up to twice them), and the caller's given back
  //   here when it hands them over.
  const bool geometry = vertexPositions != nullptr;
  std::vector<std::vector<Vec3>> brickPositions(nb);
  std::vector<std::size_t> brickFirst(nb + 1, 0);  // runs: brick b's vertices are [brickFirst[b], brickFirst[b + 1])
  std::vector<Vec3> offset(nb);
  for (std::size_t b = 0; b < nb; ++b) offset[b] = brickOffset(domain, split.bricks[b].domain());
  const bool runs = std::is_sorted(split.unitCellBrick.begin(), split.unitCellBrick.end());
  if (geometry) {
    for (std::size_t b = 0; b < nb; ++b) brickFirst[b + 1] = brickFirst[b] + surfaceVertexCount(split.bricks[b]);
    if (brickFirst[nb] != vertexPositions->size())
      throw std::invalid_argument("encodeStream: " + std::to_string(vertexPositions->size()) +
                                  " vertex positions for " + std::to_string(brickFirst[nb]) + " surface vertices");
    if (!runs) {
      for (std::size_t b = 0; b < nb; ++b) brickPositions[b].reserve(brickFirst[b + 1] - brickFirst[b]);
      std::size_t i = 0;
      forEachVertexBrick(split, [&](std::uint32_t b) {
        const Vec3& p = (*vertexPositions)[i++];
        brickPositions[b].push_back({p[0] - offset[b][0], p[1] - offset[b][1], p[2] - offset[b][2]});
      });
      if (consumedPositions) std::vector<Vec3>().swap(*consumedPositions);
      vertexPositions = nullptr;
    }
  }

  // The top: levels 0..B-1, then the leaf bits of level B.
  std::vector<Chunk> chunks;
  StreamStats st;
  st.brickLevel = B;
  st.bricks = nb;
  st.levels.resize(std::size_t(L));
  OctreeModels models(options.scheme, options.inter.inter());
  SignOctree mirror(domain);
  mirror.level(0).add(OctreeCell{split.top.level(0)[0].key, header.rootCorners, CellState::Pending});
  std::vector<std::uint8_t> sharedLeaf;
  {
    OctreeTraversal<RangeEncoder> top = options.verify
                                            ? OctreeTraversal<RangeEncoder>(mirror, &split.top, options.scheme, models)
                                            : OctreeTraversal<RangeEncoder>(split.top, options.scheme, models);
    top.setReference(options.inter.signs, domain);
    for (int l = 0; l < B; ++l)
      chunks.push_back(Chunk{ChunkType::OctreeLevel, encodeLevel(top, l, true, st.levels[std::size_t(l)])});
    RangeEncoder leafCoder;
    top.leafPass(B, leafCoder);
    st.levels[std::size_t(B)].leafBits += leafCoder.symbols();
    sharedLeaf = leafCoder.finish();
    st.levels[std::size_t(B)].leafBytes += sharedLeaf.size();
  }
  if (options.verify && mirror != split.top)
    throw std::logic_error("encoder mirror differs from the input octree's top");

  // The bricks, each on its own, from the top's models (shared until written).
  models.freeze();
  std::vector<BrickOutput> bricks(nb);
  // Threads to spare beyond one a brick (a one-brick stream on two cores)
  // work inside a brick: its residuals beside its octree, its two geometry
  // substreams at once.
  const int geometryThreads = threadsPerItem(options.threads, nb);
  // Brick b's positions: cut from the whole ones into `cut` (runs), else
  // sorted already. Asked twice, for the residuals' extent beside the octree
  // and for the geometry: all bricks' residuals at once would be a third
  // more than the positions.
  auto positionsOf = [&](std::size_t b, std::vector<Vec3>& cut) -> const std::vector<Vec3>& {
    if (!runs) return brickPositions[b];
    cut.clear();
    cut.reserve(brickFirst[b + 1] - brickFirst[b]);
    for (std::size_t i = brickFirst[b]; i < brickFirst[b + 1]; ++i) {
      const Vec3& q = (*vertexPositions)[i];
      cut.push_back({q[0] - offset[b][0], q[1] - offset[b][1], q[2] - offset[b][2]});
    }
    return cut;
  };
  // Largest bricks first, by their cells.
  std::vector<std::size_t> cells(nb);
  for (std::size_t b = 0; b < nb; ++b) cells[b] = split.bricks[b].cellCount();
  const std::vector<std::size_t> order = heaviestFirst(cells);
  parallelFor(nb, options.threads, [&](std::size_t k) {
    const std::size_t b = order[k];
    std::vector<Vec3> cut;
    bricks[b] = encodeBrick(split, b, models, options, geometry ? &positionsOf(b, cut) : nullptr, geometryThreads);
  });

  for (int l = B; l < L; ++l) {
    const std::size_t j = std::size_t(l - B);
    std::vector<std::vector<std::uint8_t>> subs(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      subs[b] = std::move(bricks[b].levels[j]);
      LevelStats& ls = st.levels[std::size_t(l)];
      const LevelStats& bs = bricks[b].stats[j];
      ls.leafBytes += bs.leafBytes, ls.signBytes += bs.signBytes, ls.leafBits += bs.leafBits,
          ls.signBits += bs.signBits;
    }
    chunks.push_back(
        Chunk{ChunkType::BrickLevel, writeSubstreams(l == B ? sharedLeaf : std::vector<std::uint8_t>{}, subs)});
  }
  for (std::size_t l = 0; l < std::size_t(L); ++l) st.levels[l].chunkBytes = chunkSize(chunks[l]);

  if (geometry) {
    // One set of parameters for every brick (equal quantisation, whatever the bricks).
    std::vector<ResidualRange> ranges(nb);
    for (std::size_t b = 0; b < nb; ++b) ranges[b] = bricks[b].residuals;
    const GeometryParams params = chooseGeometryParams(options, ranges);
    st.binsTangent = params.binsTangent;
    st.binsNormal = params.binsNormal;
    const FormatFeatures features = formatFeatures(header);
    parallelFor(nb, options.threads, [&](std::size_t k) {
      const std::size_t b = order[k];
      const GeometryReference reference =
          brickGeometryReference(options.inter, features, domain, split.bricks[b].domain());
      std::vector<Vec3> cut;
      const GeometryResiduals residuals = geometryResiduals(split.bricks[b], positionsOf(b, cut));
      std::vector<Vec3>().swap(cut);
      std::vector<Vec3>().swap(brickPositions[b]);
      bricks[b].geometry = encodeGeometry(split.bricks[b], features.scheme, params, residuals,
                                          decodedPositions ? &bricks[b].decoded : nullptr, reference, geometryThreads,
                                          {options.rdoNormal, options.rdoTangent});
    });
    if (consumedPositions) std::vector<Vec3>().swap(*consumedPositions);
    vertexPositions = nullptr;
    ByteWriter shared;
    params.write(shared);
    st.geometryNormalBytes += shared.bytes().size();
    std::vector<std::vector<std::uint8_t>> normal(nb), tangent(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      normal[b] = std::move(bricks[b].geometry.normal);
      tangent[b] = std::move(bricks[b].geometry.tangent);
      st.geometryNormalBytes += normal[b].size();
      st.geometryTangentBytes += tangent[b].size();
    }
    chunks.push_back(Chunk{ChunkType::GeometryNormal, writeSubstreams(shared.bytes(), normal)});
    chunks.push_back(Chunk{ChunkType::GeometryTangent, writeSubstreams({}, tangent)});
    st.geometryChunkBytes = chunkSize(chunks[chunks.size() - 2]) + chunkSize(chunks.back());
    if (decodedPositions) {
      // Back to the whole octree's vertex order.
      decodedPositions->clear();
      decodedPositions->reserve(brickFirst[nb]);
      std::vector<std::size_t> cursor(nb, 0);
      forEachVertexBrick(split, [&](std::uint32_t b) {
        const Vec3& p = bricks[b].decoded[cursor[b]++];
        decodedPositions->push_back({p[0] + offset[b][0], p[1] + offset[b][1], p[2] + offset[b][2]});
      });
    }
  }

  std::vector<std::uint8_t> bytes = writeStream(header, chunks);
  st.totalBytes = bytes.size();
  st.headerBytes = bytes.size() - st.geometryChunkBytes;
  for (const auto& ls : st.levels) st.headerBytes -= ls.chunkBytes;
  if (stats) *stats = st;
  return bytes;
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
