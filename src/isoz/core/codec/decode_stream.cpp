// decodeStream: a stream (or a prefix of it) back to the octree and the
// vertex positions.
//
// The top (levels 0..B-1 and level B's leaf bits) decodes first and says
// which level-B cells are bricks. Each brick then decodes on its own, in
// parallel, from its substreams in the 'B' chunks (and 'N' / 'T' for its
// geometry), as far as the bytes go; the bricks are joined into the whole
// octree in breadth-first order (octree/bricks.h), so the result is the same
// for every thread count and equals the encoder's input.
//
// StreamDecode::run lists the phases. The consumer mode (decodeStreamBricks)
// shares all but the last: each brick is handed over as soon as it is
// decoded, instead of joined.
#include <algorithm>
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/codec/brick_coding.h"
#include "isoz/core/codec/decode_bricks.h"
#include "isoz/core/codec/decode_budget.h"
#include "isoz/core/codec/decode_checks.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/level_coding.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/format/stream_layout.h"
#include "isoz/core/octree/bricks.h"

namespace isoz {
namespace {

// Does the brick with this domain meet the region (index space, inclusive)?
bool meets(const Domain& brick, const DecodeOptions::Box& box) {
  const double size = double(std::uint64_t(1) << brick.levels);
  for (int a = 0; a < 3; ++a)
    if (double(brick.origin[a]) + size < box.lo[a] || double(brick.origin[a]) > box.hi[a]) return false;
  return true;
}

// One brick's decode.
struct BrickResult {
  SignOctree octree;
  int levelsComplete = 0;  // local levels fully decoded
  bool whole = false;      // every local level
  std::vector<LevelStats> stats;
  DecodedGeometry geometry;
  bool geometryDecoded = false;           // complete octree: its residuals were read
  std::size_t normals = 0, tangents = 0;  // geometry.normals / tangents (kept when a consumer took the brick)
};

// The whole bytes (a stream cut to options.maxBytes, in prefix mode).
ParsedStream parse(const std::uint8_t* data, std::size_t size, bool prefix, const DecodeOptions& options,
                   const BrickConsumer* consume) {
  if (consume && (prefix || options.region))
    throw std::invalid_argument("decodeStreamBricks decodes whole streams only (no prefix, no region)");
  return parseStream(data, std::min(size, options.maxBytes), prefix);
}

// One decode, phase by phase (run()).
class StreamDecode {
 public:
  StreamDecode(const std::uint8_t* data, std::size_t size, const DecodeOptions& options, const BrickConsumer* consume)
      : data_(data),
        options_(options),
        consume_(consume),
        prefix_(options.allowPrefix || options.maxBytes < size),
        parsed_(parse(data, size, prefix_, options, consume)),
        layout_(StreamLayout::of(parsed_.header)),
        coding_(parsed_.header, options.inter),
        budget_(options, layout_.levels()),
        top_(parsed_.header.domain) {
    out_.header = parsed_.header;
    out_.stats.totalBytes = std::min(size, options.maxBytes);
  }

  Decoded run() {
    validate();
    beginStats();
    decodeTop();
    readTables();
    decodeBricks();
    if (!consume_) checkBrickSeams(layout_.brickLevel(), keys_, decodedBricks());
    addBrickStats();
    out_.surfaceVertices = consumedVertices_;
    return consume_ ? finishConsumed() : join();
  }

 private:
  const StreamHeader& header() const { return out_.header; }
  bool present(std::size_t chunk) const { return chunk < parsed_.chunks.size(); }
  ByteSpan span(std::size_t chunk) const {
    const ChunkView& v = parsed_.chunks[chunk];
    return ByteSpan{data_ + v.offset, v.length, v.available};
  }
  SubstreamTable table(std::size_t chunk, std::size_t count) const {
    const ChunkView& v = parsed_.chunks[chunk];
    return readSubstreams(data_ + v.offset, v.available, v.length, count, layout_.chunkName(chunk));
  }
  bool geometryChunksWhole() const { return parsed_.chunks.size() == layout_.chunkCount() && layout_.hasGeometry(); }

  // The header and the chunk types against the layout, and what an inter
  // frame needs from the options. (The chunk count was checked by the layout.)
  void validate() const {
    const StreamHeader& h = header();
    const FormatFeatures& features = coding_.features();
    if (h.rootCorners != 0)
      throw FormatError(
          "corrupted stream: header: the root cell has inside corners (every point on the domain "
          "boundary is outside)");
    for (std::size_t ci = 0; ci < parsed_.chunks.size(); ++ci) {
      const ChunkType want = layout_.type(ci);
      if (parsed_.chunks[ci].type != want)
        throw FormatError("corrupted stream: chunk " + std::to_string(ci + 1) + " should be " + chunkTypeName(want) +
                          " but has type " + std::to_string(int(parsed_.chunks[ci].type)));
    }
    if (features.interFrame && !options_.inter.signs)
      throw FormatError(
          "this stream is an inter frame of a sequence: it decodes only from its .isozs file, after the "
          "frames before it");
    if (features.geometryReference && !layout_.hasGeometry())
      throw FormatError("corrupted stream: header: geometry coded against the previous frame, but no geometry chunks");
    if (features.geometryReference && !options_.inter.vertices)
      throw FormatError("this inter frame's geometry refers to the previous frame's vertices, which were not given");
    if (features.smoothMotion && !options_.inter.smooth)
      throw FormatError("this inter frame's geometry needs its smooth motion field, which was not given");
  }

  // Each level's chunk bytes; the coded bytes are added as they are decoded.
  void beginStats() {
    out_.stats.headerBytes = parsed_.headerBytes;
    out_.stats.brickLevel = layout_.brickLevel();
    out_.stats.levels.resize(std::size_t(layout_.levels()));
    for (std::size_t ci = 0; ci < parsed_.chunks.size() && layout_.isLevel(ci); ++ci) {
      const ChunkView& v = parsed_.chunks[ci];
      out_.stats.levels[ci].chunkBytes = v.offset - v.headerOffset + v.length;
    }
  }

  // Levels 0..B-1, then the leaf bits of level B (the shared part of its
  // 'B' chunk), which say which level-B cells are bricks.
  void decodeTop() {
    const int B = layout_.brickLevel();
    top_.level(0).add(OctreeCell{packKey(0, 0, 0), header().rootCorners, CellState::Pending});
    OctreeTraversal<RangeDecoder> t = coding_.topTraversal<RangeDecoder>(top_, nullptr);
    for (int l = 0; l < B && present(layout_.levelChunk(l)); ++l) {
      if (!decodeLevel(t, l, true, span(layout_.levelChunk(l)), layout_.chunkName(layout_.levelChunk(l)),
                       out_.stats.levels[std::size_t(l)], budget_, l))
        return;
      out_.levelsComplete = l + 1;
    }
    const std::size_t leafChunk = layout_.levelChunk(B);
    if (out_.levelsComplete != B || !present(leafChunk)) return;
    const ChunkView& v = parsed_.chunks[leafChunk];
    ByteSpan shared;
    if (!readSharedPart(data_ + v.offset, v.available, v.length, layout_.chunkName(leafChunk), shared)) return;
    RangeDecoder coder(shared.data, shared.available, false);
    topComplete_ = t.leafPass(B, coder);
    out_.stats.levels[std::size_t(B)].leafBytes += shared.length;
    if (!topComplete_) return;
    budget_.refine(B, t.refinedCells(B));  // the bricks
    checkRefinedCellsHoldSurface(top_, B, 0, "the top");
  }

  // The bricks (once the top is whole), the substream tables of the present
  // 'B' chunks, and of the geometry chunks with the geometry parameters.
  void readTables() {
    keys_ = topComplete_ ? brickKeys(top_, layout_.brickLevel()) : std::vector<Key>{};
    const std::size_t nb = keys_.size();
    out_.stats.bricks = nb;
    if (topComplete_)
      for (int l = layout_.brickLevel(); l < layout_.levels() && present(layout_.levelChunk(l)); ++l) {
        levelTables_.push_back(table(layout_.levelChunk(l), nb));
        if (!levelTables_.back().tableComplete) break;
      }
    geometryReached_ = present(layout_.normalChunk());
    out_.hasGeometry = geometryReached_;
    if (!geometryReached_) return;
    normalTable_ = table(layout_.normalChunk(), nb);
    const ByteSpan& shared = normalTable_.shared;
    if (shared.complete() && shared.data) {
      if (shared.length != GeometryParams::kBytes)
        throw FormatError("corrupted stream: geometry parameters of " + std::to_string(shared.length) + " bytes, not " +
                          std::to_string(GeometryParams::kBytes));
      ByteReader r(shared.data, shared.length, "geometry parameters");
      params_ = GeometryParams::read(r);
    }
    if (present(layout_.tangentChunk())) tangentTable_ = table(layout_.tangentChunk(), nb);
  }

  // Every brick's bytes (which track its work), for the schedule.
  std::vector<std::size_t> brickBytes() const {
    std::vector<std::size_t> bytes(keys_.size(), 0);
    for (const SubstreamTable* t : {&normalTable_, &tangentTable_})
      if (t->tableComplete)
        for (std::size_t b = 0; b < bytes.size(); ++b) bytes[b] += t->streams[b].length;
    for (const SubstreamTable& t : levelTables_)
      if (t.tableComplete)
        for (std::size_t b = 0; b < bytes.size(); ++b) bytes[b] += t.streams[b].length;
    return bytes;
  }

  // Every brick in the region, in parallel, largest first; each handed to
  // the consumer as soon as it is decoded.
  void decodeBricks() {
    const std::size_t nb = keys_.size();
    coding_.freezeTop();
    bricks_.resize(nb);
    selected_.assign(nb, 1);
    if (options_.region)
      for (std::size_t b = 0; b < nb; ++b)
        selected_[b] = meets(brickDomain(header().domain, layout_.brickLevel(), keys_[b]), *options_.region);
    const BrickSchedule schedule(brickBytes(), options_.threads);
    geometryThreads_ = schedule.threadsPerBrick();
    schedule.run([&](std::size_t b) {
      decodeBrick(b);
      if (consume_ && selected_[b]) handOver(b);
    });
  }

  // Brick b's levels as far as its substreams go, then its geometry.
  void decodeBrick(std::size_t b) {
    BrickResult& r = bricks_[b];
    const int B = layout_.brickLevel();
    r.octree = coding_.brickStart(top_, keys_[b]);
    const int depth = r.octree.domain().levels;
    r.stats.resize(std::size_t(depth));
    if (!selected_[b]) return;
    OctreeModels models = coding_.brickModels();
    OctreeTraversal<RangeDecoder> t = coding_.brickTraversal<RangeDecoder>(models, top_, keys_[b], r.octree, nullptr);
    for (int j = 0; j < depth && std::size_t(j) < levelTables_.size(); ++j) {
      const SubstreamTable& table = levelTables_[std::size_t(j)];
      if (!table.tableComplete || !table.streams[b].present()) break;
      if (!decodeLevel(t, j, j > 0, table.streams[b],
                       layout_.chunkName(layout_.levelChunk(B + j)) + " brick " + std::to_string(b),
                       r.stats[std::size_t(j)], budget_, B + j))
        break;
      r.levelsComplete = j + 1;
    }
    r.whole = r.levelsComplete == depth;
    if (r.whole) checkRefinedCellsHoldSurface(r.octree, depth, B, "brick " + std::to_string(b));
    if (!geometryReached_ && !r.whole) return;
    // Vertices whose residuals did not arrive sit at their predictions
    // (where Dual Contouring would put them too).
    const ByteSpan normal = r.whole && normalTable_.tableComplete ? normalTable_.streams[b] : ByteSpan{};
    const ByteSpan tangent = r.whole && tangentTable_.tableComplete ? tangentTable_.streams[b] : ByteSpan{};
    r.geometry = decodeGeometry(r.octree, coding_.scheme(), params_ ? &*params_ : nullptr, normal, tangent,
                                coding_.geometryReference(r.octree.domain()), geometryThreads_);
    r.geometryDecoded = r.whole;
    r.normals = r.geometry.normals, r.tangents = r.geometry.tangents;
  }

  // A whole stream's brick must have every vertex's residuals.
  void checkGeometryWhole(const BrickResult& r, std::size_t b) const {
    const DecodedGeometry& g = r.geometry;
    if (r.geometryDecoded && geometryChunksWhole() && !parsed_.truncated &&
        (g.normals != g.vertices.size() || g.tangents != g.vertices.size()))
      throw FormatError("corrupted stream: geometry of brick " + std::to_string(b) +
                        " ends before every vertex is decoded");
  }

  // The consumer mode: brick b to the consumer, then dropped.
  void handOver(std::size_t b) {
    BrickResult& r = bricks_[b];
    if (!r.whole) throw FormatError("stream cut short: the octree of brick " + std::to_string(b) + " is incomplete");
    checkGeometryWhole(r, b);
    budget_.vertices(consumedVertices_ += r.geometry.vertices.size());
    const Domain domain = r.octree.domain();
    (*consume_)(DecodedBrick{b, keys_[b], &r.octree, &r.geometry, brickOffset(header().domain, domain),
                             geometryReached_, &header(), &keys_});
    r.octree = SignOctree(domain);
    r.geometry = DecodedGeometry();
  }

  std::vector<const SignOctree*> decodedBricks() const {
    std::vector<const SignOctree*> decoded(keys_.size(), nullptr);
    for (std::size_t b = 0; b < keys_.size(); ++b)
      if (selected_[b]) decoded[b] = &bricks_[b].octree;
    return decoded;
  }

  // The bricks' bytes into the level statistics, and how many levels are complete.
  void addBrickStats() {
    const int L = layout_.levels(), B = layout_.brickLevel();
    const std::size_t nb = keys_.size();
    int brickLevelsComplete = nb == 0 ? 0 : L - B;
    for (std::size_t b = 0; b < nb; ++b) {
      if (!selected_[b]) continue;  // no cell of it beyond the brick cell
      ++out_.bricksDecoded;
      brickLevelsComplete = std::min(brickLevelsComplete, bricks_[b].levelsComplete);
      for (std::size_t j = 0; j < bricks_[b].stats.size(); ++j) {
        LevelStats& ls = out_.stats.levels[std::size_t(B) + j];
        const LevelStats& bs = bricks_[b].stats[j];
        ls.leafBytes += bs.leafBytes, ls.signBytes += bs.signBytes;
      }
    }
    if (nb > 0 && out_.bricksDecoded == 0) brickLevelsComplete = 0;
    if (topComplete_) {
      // With no brick at all, a level is complete when its chunk is.
      if (nb == 0)
        for (brickLevelsComplete = 0; B + brickLevelsComplete < L &&
                                      present(layout_.levelChunk(B + brickLevelsComplete)) &&
                                      parsed_.chunks[layout_.levelChunk(B + brickLevelsComplete)].complete();)
          ++brickLevelsComplete;
      out_.levelsComplete = B + brickLevelsComplete;
    }
    if (!geometryReached_) return;
    for (const std::size_t ci : {layout_.normalChunk(), layout_.tangentChunk()}) {
      if (!present(ci)) continue;
      const ChunkView& v = parsed_.chunks[ci];
      (ci == layout_.normalChunk() ? out_.stats.geometryNormalBytes : out_.stats.geometryTangentBytes) = v.length;
      out_.stats.geometryChunkBytes += v.offset - v.headerOffset + v.length;
    }
  }

  bool complete() const {
    return out_.levelsComplete == layout_.levels() && !parsed_.truncated && out_.bricksDecoded == keys_.size();
  }

  // The consumer mode's result: the top, and the counts.
  Decoded finishConsumed() {
    for (const BrickResult& r : bricks_) out_.normalsDecoded += r.normals, out_.tangentsDecoded += r.tangents;
    out_.complete = complete();
    if (!out_.complete) throw FormatError("stream cut short: the octree is incomplete");
    out_.octree = std::move(top_);
    return std::move(out_);
  }

  // The whole octree, and the vertices in its order.
  Decoded join() {
    const std::size_t nb = keys_.size();
    // First vertex of each brick cell at the finest level, per brick (before
    // the join consumes the bricks).
    std::vector<std::vector<std::uint32_t>> firstVertex(nb);
    std::vector<Vec3> offset(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const SignOctree& t = bricks_[b].octree;
      offset[b] = brickOffset(header().domain, t.domain());
      if (!selected_[b]) continue;
      const DecodedGeometry& g = bricks_[b].geometry;
      firstVertex[b].assign(t.level(t.depth()).size(), 0);
      for (std::size_t i = g.vertices.size(); i-- > 0;) firstVertex[b][g.vertices[i].cell] = std::uint32_t(i);
      out_.normalsDecoded += g.normals;
      out_.tangentsDecoded += g.tangents;
      checkGeometryWhole(bricks_[b], b);
    }
    std::vector<SignOctree> brickTrees(nb);
    for (std::size_t b = 0; b < nb; ++b) brickTrees[b] = std::move(bricks_[b].octree);
    std::vector<std::uint32_t> unitBrick, unitLocal;
    out_.octree = joinBricks(top_, layout_.brickLevel(), std::move(brickTrees), &unitBrick, &unitLocal);
    if (geometryReached_ || out_.levelsComplete == layout_.levels()) {
      out_.vertices = surfaceVertices(out_.octree);
      out_.surfaceVertices = out_.vertices.size();
      budget_.vertices(out_.vertices.size());
      out_.vertexPositions.resize(out_.vertices.size());
      for (std::size_t i = 0; i < out_.vertices.size(); ++i) {
        const SurfaceVertex& v = out_.vertices[i];
        const std::uint32_t b = unitBrick[v.cell];
        const Vec3& o = offset[b];
        const Vec3& p = bricks_[b].geometry.positions[firstVertex[b][unitLocal[v.cell]] + v.sheet];
        out_.vertexPositions[i] = {p[0] + o[0], p[1] + o[1], p[2] + o[2]};
      }
    }
    out_.complete = complete();
    if (!prefix_ && !options_.region && !out_.complete) throw FormatError("stream cut short: the octree is incomplete");
    return std::move(out_);
  }

  const std::uint8_t* data_;
  const DecodeOptions& options_;
  const BrickConsumer* consume_;
  const bool prefix_;
  const ParsedStream parsed_;
  const StreamLayout layout_;
  StreamCoding coding_;
  DecodeBudget budget_;
  Decoded out_;
  SignOctree top_;
  bool topComplete_ = false;
  std::vector<Key> keys_;                    // the bricks' level-B cells (once the top is whole)
  std::vector<SubstreamTable> levelTables_;  // per present 'B' chunk with a whole table
  bool geometryReached_ = false;             // the 'N' chunk is present
  SubstreamTable normalTable_, tangentTable_;
  std::optional<GeometryParams> params_;  // the 'N' chunk's shared part
  std::vector<BrickResult> bricks_;
  std::vector<std::uint8_t> selected_;  // in the region
  int geometryThreads_ = 1;
  std::atomic<std::size_t> consumedVertices_{0};
};

}  // namespace

Decoded decodeStream(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  return StreamDecode(data, size, options, nullptr).run();
}

Decoded decodeStreamBricks(const std::uint8_t* data, std::size_t size, const DecodeOptions& options,
                           const BrickConsumer& consume) {
  return StreamDecode(data, size, options, &consume).run();
}

}  // namespace isoz
