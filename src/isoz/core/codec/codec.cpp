#include "isoz/codec.h"

#include <stdexcept>
#include <string>

#include <cmath>

#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/octree_traversal.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/entropy/range_coder.h"

namespace isoz {

std::size_t StreamStats::leafBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.leafBytes;
  return n;
}
std::size_t StreamStats::signBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.signBytes;
  return n;
}
std::uint64_t StreamStats::leafBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.leafBits;
  return n;
}
std::uint64_t StreamStats::signBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.signBits;
  return n;
}

namespace {

// Varint length of a leaf stream, then the leaf and sign streams.
std::vector<std::uint8_t> levelPayload(const std::vector<std::uint8_t>& leaf, const std::vector<std::uint8_t>& sign) {
  ByteWriter w;
  w.varint(leaf.size());
  w.bytes(leaf);
  w.bytes(sign);
  return std::move(w.bytes());
}

std::size_t varintSize(std::uint64_t v) {
  std::size_t n = 1;
  while (v >= 0x80) v >>= 7, ++n;
  return n;
}

std::size_t chunkSize(const Chunk& c) { return 1 + varintSize(c.payload.size()) + 4 + c.payload.size(); }

// Lattice coordinates of the minimum corner of a finest-level cell.
Vec3 cellOrigin(const SignOctree& octree, std::uint32_t cell) {
  const Key k = octree.level(octree.depth())[cell].key;
  return {double(keyX(k)), double(keyY(k)), double(keyZ(k))};
}

// Position of a vertex from its (dequantised) residual in its local frame.
Vec3 placeVertex(const SignOctree& octree, const SurfaceVertex& v, const LocalFrame& frame, const Vec3& residual) {
  const Vec3 o = cellOrigin(octree, v.cell);
  const Vec3 p = frame.toCell(residual);
  return {o[0] + p[0], o[1] + p[1], o[2] + p[2]};
}

std::vector<Vec3> frameNormals(const std::vector<SurfaceVertex>& vertices, SheetFrameCache& frames) {
  std::vector<Vec3> normals(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) normals[i] = frames.get(vertices[i].corners, vertices[i].edges).axis[2];
  return normals;
}

float floatBelow(double v) {
  float f = float(v);
  return double(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float floatAbove(double v) {
  float f = float(v);
  return double(f) < v ? std::nextafter(f, INFINITY) : f;
}

// Codes the vertex positions as two chunks; fills `decoded` with what a decoder reconstructs.
void encodeGeometry(const SignOctree& octree, const EncodeOptions& options, const std::vector<Vec3>& positions,
                    std::vector<Chunk>& chunks, StreamStats& st, std::vector<Vec3>* decoded) {
  if (options.binsTangent < 2 || options.binsTangent > 255 || options.binsNormal < 2 || options.binsNormal > 255)
    throw std::invalid_argument("geometry bins must be in 2..255");
  if (!(options.normalError >= 0) || !(options.tangentError >= 0) || !std::isfinite(options.normalError) ||
      !std::isfinite(options.tangentError))
    throw std::invalid_argument("geometry errors must be finite and positive (0: use the bins)");
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  if (vertices.size() != positions.size())
    throw std::invalid_argument("encodeStream: " + std::to_string(positions.size()) + " vertex positions for " +
                                std::to_string(vertices.size()) + " surface vertices");
  SheetFrameCache frames;
  std::vector<Vec3> residual(vertices.size());
  GeometryParams params;
  params.binsTangent = options.binsTangent;
  params.binsNormal = options.binsNormal;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const SurfaceVertex& v = vertices[i];
    const Vec3 o = cellOrigin(octree, v.cell);
    residual[i] = frames.get(v.corners, v.edges)
                      .toLocal({positions[i][0] - o[0], positions[i][1] - o[1], positions[i][2] - o[2]});
    for (int a = 0; a < 3; ++a) {
      lo[a] = i == 0 ? residual[i][a] : std::min(lo[a], residual[i][a]);
      hi[a] = i == 0 ? residual[i][a] : std::max(hi[a], residual[i][a]);
    }
  }
  if (options.normalError > 0)
    params.chooseForError(options.normalError,
                          options.tangentError > 0 ? options.tangentError : tangentErrorFor(options.normalError),
                          {std::max(-lo[0], hi[0]), std::max(-lo[1], hi[1]), std::max(-lo[2], hi[2])});
  else
    for (int a = 0; a < 3; ++a) params.lo[a] = floatBelow(lo[a]), params.hi[a] = floatAbove(hi[a]);
  std::vector<std::uint8_t> q[3];
  for (int a = 0; a < 3; ++a) {
    q[a].resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) q[a][i] = std::uint8_t(params.quantize(a, residual[i][a]));
  }
  GeometryModels models(options.scheme, params.binsTangent, params.binsNormal);
  GeometryTraversal<RangeEncoder> traversal(options.scheme, params.binsTangent, params.binsNormal, models);
  const std::vector<Vec3> normals = frameNormals(vertices, frames);
  const NormalNeighbourhood neighbourhood = params.neighbourhood(octree, vertices, normals);
  RangeEncoder normalCoder, tangentCoder;
  traversal.normalPass(normalCoder, vertices, q[2], &neighbourhood);
  traversal.tangentPass(tangentCoder, vertices, q[0], q[1]);
  ByteWriter n;
  params.write(n);
  n.bytes(normalCoder.finish());
  Chunk normal{ChunkType::GeometryNormal, std::move(n.bytes())};
  Chunk tangent{ChunkType::GeometryTangent, tangentCoder.finish()};
  st.geometryNormalBytes = normal.payload.size();
  st.geometryTangentBytes = tangent.payload.size();
  st.geometryChunkBytes = chunkSize(normal) + chunkSize(tangent);
  st.binsTangent = params.binsTangent;
  st.binsNormal = params.binsNormal;
  chunks.push_back(std::move(normal));
  chunks.push_back(std::move(tangent));
  if (decoded) {
    decoded->resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
      (*decoded)[i] = placeVertex(octree, vertices[i], frames.get(vertices[i].corners, vertices[i].edges),
                                  {params.dequantize(0, q[0][i]), params.dequantize(1, q[1][i]),
                                   params.dequantize(2, q[2][i])});
  }
}

}  // namespace

std::vector<std::uint8_t> encodeStream(const SignOctree& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats, const std::vector<Vec3>* vertexPositions,
                                       std::vector<Vec3>* decodedPositions) {
  if (!octree.complete()) throw std::invalid_argument("encodeStream needs a complete octree");
  const int L = octree.depth();
  header.domain = octree.domain();
  header.scheme = options.scheme;
  header.rootCorners = octree.level(0)[0].corners;

  SignOctree mirror(octree.domain());
  mirror.level(0).add(OctreeCell{octree.level(0)[0].key, header.rootCorners, CellState::Pending});
  OctreeModels models(options.scheme);
  OctreeTraversal<RangeEncoder> traversal = options.verify
                                                ? OctreeTraversal<RangeEncoder>(mirror, &octree, options.scheme, models)
                                                : OctreeTraversal<RangeEncoder>(octree, options.scheme, models);

  std::vector<Chunk> chunks;
  StreamStats st;
  for (int l = 0; l < L; ++l) {
    RangeEncoder leafCoder, signCoder;
    traversal.leafPass(l, leafCoder);
    traversal.signPass(l, signCoder);
    LevelStats ls;
    ls.leafBits = leafCoder.symbols();
    ls.signBits = signCoder.symbols();
    std::vector<std::uint8_t> leaf = leafCoder.finish(), sign = signCoder.finish();
    ls.leafBytes = leaf.size();
    ls.signBytes = sign.size();
    Chunk chunk{ChunkType::OctreeLevel, levelPayload(leaf, sign)};
    ls.chunkBytes = chunkSize(chunk);
    st.levels.push_back(ls);
    chunks.push_back(std::move(chunk));
  }
  if (options.verify && mirror != octree) throw std::logic_error("encoder mirror differs from the input octree");
  if (vertexPositions) encodeGeometry(octree, options, *vertexPositions, chunks, st, decodedPositions);

  std::vector<std::uint8_t> bytes = writeStream(header, chunks);
  st.totalBytes = bytes.size();
  st.headerBytes = bytes.size() - st.geometryChunkBytes;
  for (const auto& ls : st.levels) st.headerBytes -= ls.chunkBytes;
  if (stats) *stats = st;
  return bytes;
}

namespace {

// Decodes the geometry chunks that follow a complete octree, as far as they go.
// Vertices without residuals stay at their predicted positions.
void decodeGeometry(const std::uint8_t* data, const ParsedStream& parsed, Decoded& out) {
  const SignOctree& octree = out.octree;
  const int L = octree.depth();
  out.vertices = surfaceVertices(octree);
  const std::size_t n = out.vertices.size();
  SheetFrameCache frames;
  std::vector<std::uint8_t> q[3];
  for (auto& a : q) a.assign(n, 0);
  GeometryParams params;
  std::size_t ci = std::size_t(L);
  bool haveParams = false;
  if (ci < parsed.chunks.size() && parsed.chunks[ci].type == ChunkType::GeometryNormal) {
    out.hasGeometry = true;
    const ChunkView& view = parsed.chunks[ci];
    ByteReader r(data + view.offset, view.available, "geometry normals");
    if (view.available >= GeometryParams::kBytes) {
      params = GeometryParams::read(r);
      haveParams = true;
      out.stats.geometryNormalBytes = view.length;
      out.stats.geometryChunkBytes += view.offset - view.headerOffset + view.length;
      GeometryModels models(out.header.scheme, params.binsTangent, params.binsNormal);
      GeometryTraversal<RangeDecoder> traversal(out.header.scheme, params.binsTangent, params.binsNormal, models);
      const std::vector<Vec3> normals = frameNormals(out.vertices, frames);
      const NormalNeighbourhood neighbourhood = params.neighbourhood(octree, out.vertices, normals);
      RangeDecoder coder(r.cursor(), r.remaining(), !view.complete());
      out.normalsDecoded = traversal.normalPass(coder, out.vertices, q[2], &neighbourhood);
      if (out.normalsDecoded == n && view.complete() && ci + 1 < parsed.chunks.size() &&
          parsed.chunks[ci + 1].type == ChunkType::GeometryTangent) {
        const ChunkView& tv = parsed.chunks[ci + 1];
        out.stats.geometryTangentBytes = tv.length;
        out.stats.geometryChunkBytes += tv.offset - tv.headerOffset + tv.length;
        RangeDecoder tcoder(data + tv.offset, tv.available, !tv.complete());
        out.tangentsDecoded = traversal.tangentPass(tcoder, out.vertices, q[0], q[1]);
      }
    }
  } else if (ci < parsed.chunks.size()) {
    throw FormatError("corrupted stream: unexpected " + std::string(chunkTypeName(parsed.chunks[ci].type)) +
                      " chunk after the octree");
  }
  if (out.hasGeometry && parsed.chunks.size() == std::size_t(L) + 2 && !parsed.truncated &&
      (out.normalsDecoded != n || out.tangentsDecoded != n))
    throw FormatError("corrupted stream: geometry chunks end before every vertex is decoded");
  out.vertexPositions.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 r{0, 0, 0};
    if (haveParams && i < out.normalsDecoded) r[2] = params.dequantize(2, q[2][i]);
    if (haveParams && i < out.tangentsDecoded) r[0] = params.dequantize(0, q[0][i]), r[1] = params.dequantize(1, q[1][i]);
    const SurfaceVertex& v = out.vertices[i];
    out.vertexPositions[i] = placeVertex(octree, v, frames.get(v.corners, v.edges), r);
  }
}

}  // namespace

Decoded decodeStream(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  const bool prefix = options.allowPrefix || options.maxBytes < size;
  if (options.maxBytes < size) size = options.maxBytes;
  ParsedStream parsed = parseStream(data, size, prefix);
  Decoded out;
  out.header = parsed.header;
  const StreamHeader& h = out.header;
  const int L = h.domain.levels;
  if (h.chunkCount != std::uint32_t(L) && h.chunkCount != std::uint32_t(L) + 2)
    throw FormatError("corrupted stream: header lists " + std::to_string(h.chunkCount) + " chunks; a depth-" +
                      std::to_string(L) + " stream has " + std::to_string(L) + " (octree only) or " +
                      std::to_string(L + 2) + " (with geometry)");
  out.stats.headerBytes = parsed.headerBytes;
  out.stats.totalBytes = size;

  out.octree = SignOctree(h.domain);
  SignOctree& tree = out.octree;
  tree.level(0).add(OctreeCell{packKey(0, 0, 0), h.rootCorners, CellState::Pending});
  OctreeModels models(h.scheme);
  OctreeTraversal<RangeDecoder> traversal(tree, nullptr, h.scheme, models);

  std::size_t cells = 1;
  bool going = true;
  for (std::size_t ci = 0; ci < parsed.chunks.size() && going; ++ci) {
    const ChunkView& view = parsed.chunks[ci];
    const int l = int(ci);
    if (l >= L) break;  // the geometry chunks: decodeGeometry reads them
    if (view.type != ChunkType::OctreeLevel)
      throw FormatError("corrupted stream: chunk " + std::to_string(ci + 1) + " should be octree level " +
                        std::to_string(l) + " but has type " + std::to_string(int(view.type)));
    ByteReader r(data + view.offset, view.available, "octree level " + std::to_string(l));
    std::uint64_t leafLen;
    try {
      leafLen = r.varint();
    } catch (const FormatError&) {
      if (!view.complete()) break;  // cut inside the chunk's first bytes
      throw;
    }
    if (view.complete() && leafLen > r.remaining())
      throw FormatError("corrupted stream: octree level " + std::to_string(l) + " leaf stream longer than its chunk");
    const std::size_t leafAvail = std::size_t(std::min<std::uint64_t>(leafLen, r.remaining()));
    const bool leafCut = leafAvail < leafLen;
    RangeDecoder leafCoder(r.cursor(), leafAvail, leafCut);
    LevelStats ls;
    ls.leafBytes = std::size_t(leafLen);
    ls.chunkBytes = view.offset - view.headerOffset + view.length;
    ls.signBytes = view.length - (r.offset() + std::size_t(leafLen));
    going = traversal.leafPass(l, leafCoder);
    if (going) {
      const std::uint8_t* signData = r.cursor() + leafAvail;
      const std::size_t signAvail = r.remaining() - leafAvail;
      RangeDecoder signCoder(signData, signAvail, !view.complete());
      going = traversal.signPass(l, signCoder);
    }
    cells += tree.level(l + 1).size();
    if (cells > options.maxCells)
      throw FormatError("corrupted stream: more than " + std::to_string(options.maxCells) + " octree cells");
    out.stats.levels.push_back(ls);
    if (going && view.complete()) out.levelsComplete = l + 1;
    else going = false;
  }
  if (out.levelsComplete == L) decodeGeometry(data, parsed, out);
  out.complete = out.levelsComplete == L && !parsed.truncated;
  if (!prefix && !out.complete) throw FormatError("stream cut short: the octree is incomplete");
  return out;
}

}  // namespace isoz
