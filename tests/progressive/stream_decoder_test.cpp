// StreamDecoder: bytes in any chunking give exactly the one-shot prefix decode.
#include "isoz/stream_decoder.h"

#include <catch2/catch.hpp>

#include "progressive/progressive_support.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

TEST_CASE("a byte at a time, the stream decoder matches decodeSurface at every prefix", "[stream_decoder]") {
  const TestStream t = syntheticStream(4, sphere(8.2, 7.6, 8.4, 5.3));
  const std::vector<std::uint8_t>& bytes = t.bytes;
  const std::size_t headerBytes = parseStream(bytes.data(), bytes.size()).headerBytes;
  StreamDecoder dec;
  CHECK(dec.bytesReceived() == 0);
  CHECK_FALSE(dec.headerReceived());
  CHECK(dec.current().mesh.faceCount() == 0);
  for (std::size_t k = 1; k <= bytes.size(); ++k) {
    INFO("prefix of " << k << " bytes");
    dec.append(&bytes[k - 1], 1);
    CHECK(dec.bytesReceived() == k);
    CHECK(dec.headerReceived() == (k >= headerBytes));
    CHECK(dec.stale());
    const DecodedSurface& s = dec.current();
    CHECK_FALSE(dec.stale());
    if (k < headerBytes) {
      CHECK(s.mesh.faceCount() == 0);
      continue;
    }
    DecodeOptions opt;
    opt.maxBytes = k;
    const DecodedSurface once = decodeSurface(bytes.data(), bytes.size(), opt);
    CHECK(sameMesh(s.mesh, once.mesh));
    CHECK(sameMesh(s.lattice.mesh, once.lattice.mesh));
    CHECK(s.decoded.octree == once.decoded.octree);
    CHECK(s.decoded.levelsComplete == once.decoded.levelsComplete);
    CHECK(s.decoded.normalsDecoded == once.decoded.normalsDecoded);
    CHECK(s.decoded.tangentsDecoded == once.decoded.tangentsDecoded);
    CHECK(dec.complete() == (k == bytes.size()));
  }
  // Work was saved: not every byte needed Dual Contouring.
  // One decode per rebuild, also when it remeshes.
  CHECK(dec.decodes() == bytes.size() - headerBytes + 1);
  CHECK(dec.meshings() < dec.decodes());
  CHECK(dec.repositionings() > 0);
}

TEST_CASE("the stream decoder rebuilds only when bytes arrived", "[stream_decoder]") {
  const TestStream t = syntheticStream(5, torus(16, 16, 16, 9, 3.5));
  StreamDecoder dec;
  dec.append(t.bytes.data(), t.bytes.size() / 3);
  const DecodedSurface* first = &dec.current();
  const std::size_t decodes = dec.decodes();
  CHECK(&dec.current() == first);
  CHECK(dec.decodes() == decodes);
  dec.append(nullptr, 0);
  CHECK_FALSE(dec.stale());
  dec.append(t.bytes.data() + t.bytes.size() / 3, t.bytes.size() - t.bytes.size() / 3);
  CHECK(dec.stale());
  dec.current();
  CHECK(dec.decodes() > decodes);
  CHECK(dec.complete());
  const DecodedSurface full = decodeSurface(t.bytes.data(), t.bytes.size());
  CHECK(sameMesh(dec.current().mesh, full.mesh));
}

TEST_CASE("bytes past the end of the stream are ignored", "[stream_decoder]") {
  const TestStream t = syntheticStream(4, box(3, 4, 5, 11, 12, 10));
  StreamDecoder dec;
  dec.append(t.bytes);
  const std::vector<std::uint8_t> junk{1, 2, 3, 4, 5};
  dec.append(junk);
  CHECK(dec.bytesReceived() == t.bytes.size() + junk.size());
  const DecodedSurface full = decodeSurface(t.bytes.data(), t.bytes.size());
  CHECK(sameMesh(dec.current().mesh, full.mesh));
  CHECK(dec.complete());
}

TEST_CASE("the stream decoder rejects what is not an isoz stream", "[stream_decoder]") {
  StreamDecoder dec;
  const std::uint8_t notIsoz[] = {'P', 'K', 3, 4, 0, 0};
  dec.append(notIsoz, 3);
  CHECK(dec.current().mesh.faceCount() == 0);  // three bytes could still be anything
  dec.append(notIsoz + 3, 3);
  CHECK_THROWS_AS(dec.current(), FormatError);
  CHECK_THROWS_AS(dec.current(), FormatError);

  // A corrupted chunk that has arrived whole is reported.
  TestStream t = syntheticStream(4, sphere(8, 8, 8, 5));
  const std::vector<std::size_t> ends = chunkEnds(t.bytes);
  t.bytes[ends[2] - 1] ^= 0x40;  // last payload byte of level chunk 2
  StreamDecoder bad;
  bad.append(t.bytes.data(), ends[1]);
  CHECK_NOTHROW(bad.current());
  bad.append(t.bytes.data() + ends[1], ends[2] - ends[1]);
  CHECK_THROWS_AS(bad.current(), FormatError);
}
