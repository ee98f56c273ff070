// PNG files (ISO/IEC 15948): signature, IHDR, IDAT, IEND, each chunk with its
// CRC-32; scanlines filtered (the filter of each row chosen by the usual
// minimum-sum-of-absolute-differences heuristic) and zlib-compressed.
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "isoz/render/render.h"

namespace isoz::render {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}
std::uint32_t getU32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

void putChunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
  putU32(out, std::uint32_t(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + start, uInt(out.size() - start));
  putU32(out, std::uint32_t(crc));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// The PNG predictor of filter type t from the left, up and upper-left bytes.
int predictor(int t, int a, int b, int c) {
  switch (t) {
    case 0:
      return 0;
    case 1:
      return a;
    case 2:
      return b;
    case 3:
      return (a + b) / 2;
    case 4:
      return paeth(a, b, c);
    default:
      throw std::runtime_error("PNG: unknown scanline filter " + std::to_string(t));
  }
}

// Filter type t of one row: out[i] = row[i] - predictor(left, up, upper-left).
void filterRow(int t, const std::uint8_t* row, const std::uint8_t* prev, std::size_t n, int bpp, std::uint8_t* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const int a = i >= std::size_t(bpp) ? row[i - std::size_t(bpp)] : 0;
    const int b = prev ? prev[i] : 0;
    const int c = prev && i >= std::size_t(bpp) ? prev[i - std::size_t(bpp)] : 0;
    out[i] = std::uint8_t(row[i] - predictor(t, a, b, c));
  }
}

void unfilterRow(int t, std::uint8_t* row, const std::uint8_t* prev, std::size_t n, int bpp) {
  for (std::size_t i = 0; i < n; ++i) {
    const int a = i >= std::size_t(bpp) ? row[i - std::size_t(bpp)] : 0;
    const int b = prev ? prev[i] : 0;
    const int c = prev && i >= std::size_t(bpp) ? prev[i - std::size_t(bpp)] : 0;
    row[i] = std::uint8_t(row[i] + predictor(t, a, b, c));
  }
}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image, int level) {
  if (image.width <= 0 || image.height <= 0) throw std::invalid_argument("encodePng: empty image");
  const std::size_t stride = std::size_t(image.width) * 3;
  std::vector<std::uint8_t> raw;
  raw.reserve((stride + 1) * std::size_t(image.height));
  std::vector<std::uint8_t> best(stride), trial(stride);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = &image.rgb[std::size_t(y) * stride];
    const std::uint8_t* prev = y > 0 ? row - stride : nullptr;
    long bestCost = -1;
    int bestType = 0;
    for (int t = 0; t < 5; ++t) {
      filterRow(t, row, prev, stride, 3, trial.data());
      long cost = 0;
      for (std::uint8_t v : trial) cost += v < 128 ? v : 256 - v;
      if (bestCost < 0 || cost < bestCost) bestCost = cost, bestType = t, best.swap(trial);
    }
    raw.push_back(std::uint8_t(bestType));
    raw.insert(raw.end(), best.begin(), best.end());
  }
  uLongf zsize = compressBound(uLong(raw.size()));
  std::vector<std::uint8_t> z(zsize);
  if (compress2(z.data(), &zsize, raw.data(), uLong(raw.size()), level < 0 || level > 9 ? 9 : level) != Z_OK)
    throw std::runtime_error("encodePng: zlib compression failed");
  z.resize(zsize);

  std::vector<std::uint8_t> out(kSignature, kSignature + 8);
  std::vector<std::uint8_t> ihdr;
  putU32(ihdr, std::uint32_t(image.width));
  putU32(ihdr, std::uint32_t(image.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filters, no interlace
  putChunk(out, "IHDR", ihdr.data(), ihdr.size());
  putChunk(out, "IDAT", z.data(), z.size());
  putChunk(out, "IEND", nullptr, 0);
  return out;
}

void writePng(const Image& image, const std::string& path, int level) {
  const std::vector<std::uint8_t> bytes = encodePng(image, level);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!f) throw std::runtime_error("error writing " + path);
}

Image decodePng(const std::uint8_t* data, std::size_t size) {
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) throw std::runtime_error("PNG: bad signature");
  std::size_t pos = 8;
  int width = 0, height = 0, colorType = -1;
  std::vector<std::uint8_t> z;
  bool ended = false;
  while (!ended) {
    if (size - pos < 12) throw std::runtime_error("PNG: truncated chunk");
    const std::uint32_t len = getU32(data + pos);
    if (len > size - pos - 12) throw std::runtime_error("PNG: chunk longer than the file");
    const std::uint8_t* type = data + pos + 4;
    const std::uint8_t* body = type + 4;
    const uLong crc = crc32(0L, type, uInt(len + 4));
    if (std::uint32_t(crc) != getU32(body + len)) throw std::runtime_error("PNG: CRC mismatch");
    if (std::memcmp(type, "IHDR", 4) == 0) {
      if (len != 13) throw std::runtime_error("PNG: bad IHDR");
      width = int(getU32(body));
      height = int(getU32(body + 4));
      colorType = body[9];
      if (body[8] != 8 || (colorType != 2 && colorType != 6) || body[10] != 0 || body[11] != 0 || body[12] != 0)
        throw std::runtime_error("PNG: only 8-bit, non-interlaced RGB or RGBA is read");
      if (width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16))
        throw std::runtime_error("PNG: bad image size");
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      z.insert(z.end(), body, body + len);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      ended = true;
    }
    pos += 12 + len;
  }
  if (colorType < 0) throw std::runtime_error("PNG: no IHDR");
  const int bpp = colorType == 6 ? 4 : 3;
  const std::size_t stride = std::size_t(width) * std::size_t(bpp);
  std::vector<std::uint8_t> raw((stride + 1) * std::size_t(height));
  uLongf rawSize = uLongf(raw.size());
  if (uncompress(raw.data(), &rawSize, z.data(), uLong(z.size())) != Z_OK || rawSize != raw.size())
    throw std::runtime_error("PNG: bad zlib data");
  Image img(width, height);
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = &raw[std::size_t(y) * (stride + 1)];
    unfilterRow(row[0], row + 1, y > 0 ? row + 1 - (stride + 1) : nullptr, stride, bpp);
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = row + 1 + std::size_t(x) * std::size_t(bpp);
      img.set(x, y, {p[0], p[1], p[2]});
    }
  }
  return img;
}

}  // namespace isoz::render
