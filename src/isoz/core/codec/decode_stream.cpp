// decodeStream: a format-2 stream (or a prefix of it) back to the octree and
// the vertex positions.
//
// The top (levels 0..B-1 and level B's leaf bits) decodes first and says
// which level-B cells are bricks. Each brick then decodes on its own, in
// parallel, from its substreams in the 'B' chunks (and 'N' / 'T' for its
// geometry), as far as the bytes go; the bricks are joined into the whole
// octree in breadth-first order (octree/bricks.h), so the result is the same
// for every thread count and equals the encoder's input.
#include <algorithm>
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/codec/decode_bricks.h"
#include "isoz/core/codec/decode_budget.h"
#include "isoz/core/codec/decode_checks.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/level_coding.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {
namespace {

ByteSpan spanOf(const std::uint8_t* data, const ChunkView& v) {
  return ByteSpan{data + v.offset, v.length, v.available};
}

std::string levelName(int l) { return "octree level " + std::to_string(l); }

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
  std::vector<LevelStats> stats;
  DecodedGeometry geometry;
  bool geometryDecoded = false;           // complete octree: its residuals were read
  std::size_t normals = 0, tangents = 0;  // geometry.normals / tangents (kept when a consumer took the brick)
};

// decodeStream, and decodeStreamBricks when `consume` is given.
Decoded decode(const std::uint8_t* data, std::size_t size, const DecodeOptions& options, const BrickConsumer* consume) {
  const bool prefix = options.allowPrefix || options.maxBytes < size;
  if (consume && (prefix || options.region))
    throw std::invalid_argument("decodeStreamBricks decodes whole streams only (no prefix, no region)");
  if (options.maxBytes < size) size = options.maxBytes;
  ParsedStream parsed = parseStream(data, size, prefix);
  Decoded out;
  out.header = parsed.header;
  const StreamHeader& h = out.header;
  const FormatFeatures features = formatFeatures(h);
  const int L = h.domain.levels;
  const int B = h.brickLevel;
  if (h.chunkCount != std::uint32_t(L) && h.chunkCount != std::uint32_t(L) + 2)
    throw FormatError("corrupted stream: header lists " + std::to_string(h.chunkCount) + " chunks; a depth-" +
                      std::to_string(L) + " stream has " + std::to_string(L) + " (octree only) or " +
                      std::to_string(L + 2) + " (with geometry)");
  if (h.rootCorners != 0)
    throw FormatError(
        "corrupted stream: header: the root cell has inside corners (every point on the domain "
        "boundary is outside)");
  for (std::size_t ci = 0; ci < parsed.chunks.size(); ++ci) {
    const ChunkType want = ci < std::size_t(B)    ? ChunkType::OctreeLevel
                           : ci < std::size_t(L)  ? ChunkType::BrickLevel
                           : ci == std::size_t(L) ? ChunkType::GeometryNormal
                                                  : ChunkType::GeometryTangent;
    if (parsed.chunks[ci].type != want)
      throw FormatError("corrupted stream: chunk " + std::to_string(ci + 1) + " should be " + chunkTypeName(want) +
                        " but has type " + std::to_string(int(parsed.chunks[ci].type)));
  }
  if (features.interFrame && !options.inter.signs)
    throw FormatError(
        "this stream is an inter frame of a sequence: it decodes only from its .isozs file, after the "
        "frames before it");
  if (features.geometryReference && h.chunkCount != std::uint32_t(L) + 2)
    throw FormatError("corrupted stream: header: geometry coded against the previous frame, but no geometry chunks");
  if (features.geometryReference && !options.inter.vertices)
    throw FormatError("this inter frame's geometry refers to the previous frame's vertices, which were not given");
  const SignReference* reference = features.interFrame ? options.inter.signs : nullptr;
  out.stats.headerBytes = parsed.headerBytes;
  out.stats.totalBytes = size;
  out.stats.brickLevel = B;
  out.stats.levels.resize(std::size_t(L));
  for (std::size_t ci = 0; ci < parsed.chunks.size() && ci < std::size_t(L); ++ci) {
    const ChunkView& v = parsed.chunks[ci];
    out.stats.levels[ci].chunkBytes = v.offset - v.headerOffset + v.length;
  }
  const auto present = [&](int ci) { return std::size_t(ci) < parsed.chunks.size(); };

  // The top.
  DecodeBudget budget(options, L);
  SignOctree top(h.domain);
  top.level(0).add(OctreeCell{packKey(0, 0, 0), h.rootCorners, CellState::Pending});
  OctreeModels models(features.scheme, reference != nullptr);
  bool topComplete = false;
  {
    OctreeTraversal<RangeDecoder> t(top, nullptr, features.scheme, models);
    t.setReference(reference, h.domain);
    int l = 0;
    for (; l < B && present(l); ++l) {
      const ChunkView& v = parsed.chunks[std::size_t(l)];
      const bool done =
          decodeLevel(t, l, true, spanOf(data, v), levelName(l), out.stats.levels[std::size_t(l)], budget, l);
      if (!done) break;
      out.levelsComplete = l + 1;
    }
    if (out.levelsComplete == B && present(B)) {
      const ChunkView& v = parsed.chunks[std::size_t(B)];
      ByteSpan shared;
      if (readSharedPart(data + v.offset, v.available, v.length, levelName(B), shared)) {
        RangeDecoder coder(shared.data, shared.available, false);
        topComplete = t.leafPass(B, coder);
        out.stats.levels[std::size_t(B)].leafBytes += shared.length;
        if (topComplete) {
          budget.refine(B, t.refinedCells(B));  // the bricks
          checkRefinedCellsHoldSurface(top, B, 0, "the top");
        }
      }
    }
  }

  // The bricks.
  const std::vector<Key> keys = topComplete ? brickKeys(top, B) : std::vector<Key>{};
  const std::size_t nb = keys.size();
  out.stats.bricks = nb;
  std::vector<SubstreamTable> tables;  // per present 'B' chunk with a whole table
  if (topComplete)
    for (int l = B; l < L && present(l); ++l) {
      const ChunkView& v = parsed.chunks[std::size_t(l)];
      tables.push_back(readSubstreams(data + v.offset, v.available, v.length, nb, levelName(l)));
      if (!tables.back().tableComplete) break;
    }
  SubstreamTable normalTable, tangentTable;
  const bool geometryReached = present(L);
  out.hasGeometry = geometryReached;
  std::optional<GeometryParams> params;  // the 'N' chunk's shared part
  if (geometryReached) {
    const ChunkView& v = parsed.chunks[std::size_t(L)];
    normalTable = readSubstreams(data + v.offset, v.available, v.length, nb, "geometry normals");
    if (normalTable.shared.complete() && normalTable.shared.data) {
      if (normalTable.shared.length != GeometryParams::kBytes)
        throw FormatError("corrupted stream: geometry parameters of " + std::to_string(normalTable.shared.length) +
                          " bytes, not " + std::to_string(GeometryParams::kBytes));
      ByteReader r(normalTable.shared.data, normalTable.shared.length, "geometry parameters");
      params = GeometryParams::read(r);
    }
    if (present(L + 1)) {
      const ChunkView& tv = parsed.chunks[std::size_t(L + 1)];
      tangentTable = readSubstreams(data + tv.offset, tv.available, tv.length, nb, "geometry tangents");
    }
  }

  models.freeze();  // each brick forks them (copy-on-write)
  std::vector<BrickResult> bricks(nb);
  std::vector<std::uint8_t> selected(nb, 1);
  if (options.region)
    for (std::size_t b = 0; b < nb; ++b) selected[b] = meets(brickDomain(h.domain, B, keys[b]), *options.region);
  std::atomic<std::size_t> consumedVertices{0};
  // Threads to spare beyond one a brick (a one-brick stream on two cores)
  // decode a brick's normal and tangent substreams at once.
  const int geometryThreads = threadsPerItem(options.threads, nb);
  // Largest bricks first, by their bytes (which track their work).
  std::vector<std::size_t> order;
  {
    std::vector<std::size_t> bytes(nb, 0);
    for (const SubstreamTable* t : {&normalTable, &tangentTable})
      if (t->tableComplete)
        for (std::size_t b = 0; b < nb; ++b) bytes[b] += t->streams[b].length;
    for (const SubstreamTable& t : tables)
      if (t.tableComplete)
        for (std::size_t b = 0; b < nb; ++b) bytes[b] += t.streams[b].length;
    order = heaviestFirst(bytes);
  }
  parallelFor(nb, options.threads, [&](std::size_t k) {
    const std::size_t b = order[k];
    BrickResult& r = bricks[b];
    const Domain domain = brickDomain(h.domain, B, keys[b]);
    r.octree = SignOctree(domain);
    r.octree.level(0).add(OctreeCell{packKey(0, 0, 0), top.find(B, keys[b])->corners, CellState::Refined});
    r.stats.resize(std::size_t(domain.levels));
    if (!selected[b]) return;
    OctreeModels m = models.fork();
    OctreeTraversal<RangeDecoder> t(r.octree, nullptr, features.scheme, m);
    t.setBrick(&top, B, keys[b]);
    t.setReference(reference, h.domain);
    for (int j = 0; j < domain.levels && std::size_t(j) < tables.size(); ++j) {
      const SubstreamTable& table = tables[std::size_t(j)];
      if (!table.tableComplete || !table.streams[b].present()) break;
      const bool done = decodeLevel(t, j, j > 0, table.streams[b], levelName(B + j) + " brick " + std::to_string(b),
                                    r.stats[std::size_t(j)], budget, B + j);
      if (!done) break;
      r.levelsComplete = j + 1;
    }
    const bool whole = r.levelsComplete == domain.levels;
    if (whole) checkRefinedCellsHoldSurface(r.octree, domain.levels, B, "brick " + std::to_string(b));
    if (geometryReached || whole) {
      // Vertices whose residuals did not arrive sit at their predictions
      // (where Dual Contouring would put them too).
      const ByteSpan normal = whole && normalTable.tableComplete ? normalTable.streams[b] : ByteSpan{};
      const ByteSpan tangent = whole && tangentTable.tableComplete ? tangentTable.streams[b] : ByteSpan{};
      const GeometryReference gref =
          brickGeometryReference(features.interFrame ? options.inter : InterReference{}, features, h.domain, domain);
      r.geometry = decodeGeometry(r.octree, features.scheme, params ? &*params : nullptr, normal, tangent, gref,
                                  geometryThreads);
      r.geometryDecoded = whole;
      r.normals = r.geometry.normals, r.tangents = r.geometry.tangents;
    }
    if (!consume) return;
    // A consumer takes each brick as soon as it is decoded; then it is dropped.
    if (!whole) throw FormatError("stream cut short: the octree of brick " + std::to_string(b) + " is incomplete");
    if (parsed.chunks.size() == std::size_t(L) + 2 && !parsed.truncated &&
        (r.geometry.normals != r.geometry.vertices.size() || r.geometry.tangents != r.geometry.vertices.size()))
      throw FormatError("corrupted stream: geometry of brick " + std::to_string(b) +
                        " ends before every vertex is decoded");
    budget.vertices(consumedVertices += r.geometry.vertices.size());
    (*consume)(
        DecodedBrick{b, keys[b], &r.octree, &r.geometry, brickOffset(h.domain, domain), geometryReached, &h, &keys});
    r.octree = SignOctree(domain);
    r.geometry = DecodedGeometry();
  });

  if (!consume) {
    std::vector<const SignOctree*> decoded(nb, nullptr);
    for (std::size_t b = 0; b < nb; ++b)
      if (selected[b]) decoded[b] = &bricks[b].octree;
    checkBrickSeams(B, keys, decoded);
  }

  // Statistics, completeness.
  int brickLevelsComplete = nb == 0 ? 0 : L - B;
  for (std::size_t b = 0; b < nb; ++b) {
    if (!selected[b]) continue;  // no cell of it beyond the brick cell
    ++out.bricksDecoded;
    brickLevelsComplete = std::min(brickLevelsComplete, bricks[b].levelsComplete);
    for (std::size_t j = 0; j < bricks[b].stats.size(); ++j) {
      LevelStats& ls = out.stats.levels[std::size_t(B) + j];
      const LevelStats& bs = bricks[b].stats[j];
      ls.leafBytes += bs.leafBytes, ls.signBytes += bs.signBytes;
    }
  }
  if (nb > 0 && out.bricksDecoded == 0) brickLevelsComplete = 0;
  if (topComplete) {
    // With no brick at all, a level is complete when its chunk is.
    if (nb == 0)
      for (brickLevelsComplete = 0; B + brickLevelsComplete < L && present(B + brickLevelsComplete) &&
                                    parsed.chunks[std::size_t(B + brickLevelsComplete)].complete();)
        ++brickLevelsComplete;
    out.levelsComplete = B + brickLevelsComplete;
  }
  if (geometryReached) {
    out.stats.geometryNormalBytes = parsed.chunks[std::size_t(L)].length;
    out.stats.geometryChunkBytes += parsed.chunks[std::size_t(L)].offset - parsed.chunks[std::size_t(L)].headerOffset +
                                    parsed.chunks[std::size_t(L)].length;
    if (present(L + 1)) {
      const ChunkView& tv = parsed.chunks[std::size_t(L + 1)];
      out.stats.geometryTangentBytes = tv.length;
      out.stats.geometryChunkBytes += tv.offset - tv.headerOffset + tv.length;
    }
  }

  out.surfaceVertices = consumedVertices;
  if (consume) {
    for (std::size_t b = 0; b < nb; ++b)
      out.normalsDecoded += bricks[b].normals, out.tangentsDecoded += bricks[b].tangents;
    out.complete = out.levelsComplete == L && !parsed.truncated && out.bricksDecoded == nb;
    if (!out.complete) throw FormatError("stream cut short: the octree is incomplete");
    out.octree = std::move(top);
    return out;
  }

  // First vertex of each brick cell at the finest level, per brick (before
  // the join consumes the bricks).
  std::vector<std::vector<std::uint32_t>> firstVertex(nb);
  std::vector<Vec3> brickOffset(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const SignOctree& t = bricks[b].octree;
    brickOffset[b] = isoz::brickOffset(h.domain, t.domain());
    if (!selected[b]) continue;
    const DecodedGeometry& g = bricks[b].geometry;
    firstVertex[b].assign(t.level(t.depth()).size(), 0);
    for (std::size_t i = g.vertices.size(); i-- > 0;) firstVertex[b][g.vertices[i].cell] = std::uint32_t(i);
    out.normalsDecoded += g.normals;
    out.tangentsDecoded += g.tangents;
    if (bricks[b].geometryDecoded && parsed.chunks.size() == std::size_t(L) + 2 && !parsed.truncated &&
        (g.normals != g.vertices.size() || g.tangents != g.vertices.size()))
      throw FormatError("corrupted stream: geometry of brick " + std::to_string(b) +
                        " ends before every vertex is decoded");
  }

  // The whole octree, and the vertices in its order.
  std::vector<SignOctree> brickTrees(nb);
  for (std::size_t b = 0; b < nb; ++b) brickTrees[b] = std::move(bricks[b].octree);
  std::vector<std::uint32_t> unitBrick, unitLocal;
  out.octree = joinBricks(top, B, std::move(brickTrees), &unitBrick, &unitLocal);
  if (geometryReached || out.levelsComplete == L) {
    out.vertices = surfaceVertices(out.octree);
    out.surfaceVertices = out.vertices.size();
    budget.vertices(out.vertices.size());
    out.vertexPositions.resize(out.vertices.size());
    for (std::size_t i = 0; i < out.vertices.size(); ++i) {
      const SurfaceVertex& v = out.vertices[i];
      const std::uint32_t b = unitBrick[v.cell];
      const Vec3& o = brickOffset[b];
      const Vec3& p = bricks[b].geometry.positions[firstVertex[b][unitLocal[v.cell]] + v.sheet];
      out.vertexPositions[i] = {p[0] + o[0], p[1] + o[1], p[2] + o[2]};
    }
  }
  out.complete = out.levelsComplete == L && !parsed.truncated && out.bricksDecoded == nb;
  if (!prefix && !options.region && !out.complete) throw FormatError("stream cut short: the octree is incomplete");
  return out;
}

}  // namespace

Decoded decodeStream(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  return decode(data, size, options, nullptr);
}

Decoded decodeStreamBricks(const std::uint8_t* data, std::size_t size, const DecodeOptions& options,
                           const BrickConsumer& consume) {
  return decode(data, size, options, &consume);
}

}  // namespace isoz
