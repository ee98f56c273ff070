#include "isoz/codec.h"

#include <stdexcept>
#include <string>

#include "isoz/core/codec/octree_traversal.h"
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

}  // namespace

std::vector<std::uint8_t> encodeStream(const SignOctree& octree, StreamHeader header, const EncodeOptions& options,
                                       StreamStats* stats) {
  if (!octree.complete()) throw std::invalid_argument("encodeStream needs a complete octree");
  const int L = octree.depth();
  header.domain = octree.domain();
  header.scheme = options.scheme;
  header.rootCorners = octree.level(0)[0].corners;

  SignOctree mirror(octree.domain());
  mirror.level(0).add(OctreeCell{octree.level(0)[0].key, header.rootCorners, CellState::Pending});
  OctreeModels models(options.scheme);
  OctreeTraversal<RangeEncoder> traversal(mirror, &octree, options.scheme, models);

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
    ls.chunkBytes = 1 + varintSize(chunk.payload.size()) + 4 + chunk.payload.size();
    st.levels.push_back(ls);
    chunks.push_back(std::move(chunk));
  }
  if (mirror != octree) throw std::logic_error("encoder mirror differs from the input octree");

  std::vector<std::uint8_t> bytes = writeStream(header, chunks);
  st.totalBytes = bytes.size();
  st.headerBytes = bytes.size();
  for (const auto& ls : st.levels) st.headerBytes -= ls.chunkBytes;
  if (stats) *stats = st;
  return bytes;
}

Decoded decodeStream(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  const bool prefix = options.allowPrefix || options.maxBytes < size;
  if (options.maxBytes < size) size = options.maxBytes;
  ParsedStream parsed = parseStream(data, size, prefix);
  Decoded out;
  out.header = parsed.header;
  const StreamHeader& h = out.header;
  const int L = h.domain.levels;
  if (h.chunkCount < std::uint32_t(L))
    throw FormatError("corrupted stream: header lists " + std::to_string(h.chunkCount) + " chunks, the octree needs " +
                      std::to_string(L));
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
    if (l >= L) break;  // later chunk kinds come with later issues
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
  out.complete = out.levelsComplete == L && !parsed.truncated;
  if (!prefix && !out.complete) throw FormatError("stream cut short: the octree is incomplete");
  return out;
}

}  // namespace isoz
