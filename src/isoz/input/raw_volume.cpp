#include "isoz/input/raw_volume.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/input/inside_mask.h"
#include "isoz/input/path_util.h"

namespace isoz::input {
namespace {

using openvdb::Coord;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;

std::vector<std::string> nameTokens(const std::string& path) {
  std::vector<std::string> tokens;
  std::string cur;
  for (char ch : std::filesystem::path(path).filename().string()) {
    if (ch == '_' || ch == '-' || ch == '.') {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
    } else {
      cur += char(std::tolower(static_cast<unsigned char>(ch)));
    }
  }
  if (!cur.empty()) tokens.push_back(cur);
  return tokens;
}

// The value of every point outside the volume: strictly on the outside side
// of iso, the type's extreme where that is outside (0 for u8 at iso 60).
float outsideValue(SampleType type, double iso, const InsideTest& inside) {
  double v;
  const bool above = inside.above();
  switch (type) {
    case SampleType::U8:
      v = above ? 0.0 : 255.0;
      break;
    case SampleType::U16:
      v = above ? 0.0 : 65535.0;
      break;
    case SampleType::I16:
      v = above ? -32768.0 : 32767.0;
      break;
    default:
      v = above ? iso - std::max(1.0, std::fabs(iso)) : iso + std::max(1.0, std::fabs(iso));
      break;
  }
  if (above)
    v = std::min(v, std::floor(iso) - 1);
  else
    v = std::max(v, std::ceil(iso) + 1);
  float f = float(v);
  while (inside(f))
    f = std::nextafter(f, above ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity());
  return f;
}

class GzReader {
 public:
  explicit GzReader(const std::string& path) : path_(path) {
    file_ = gzopen(path.c_str(), "rb");
    if (!file_) throw InputError("cannot open " + path + ": " + std::strerror(errno ? errno : ENOENT));
    gzbuffer(file_, 1 << 18);
  }
  ~GzReader() {
    if (file_) gzclose(file_);
  }
  GzReader(const GzReader&) = delete;
  GzReader& operator=(const GzReader&) = delete;

  // Reads up to n bytes; returns how many (short only at the end of the data).
  std::size_t read(std::uint8_t* out, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
      const unsigned chunk = unsigned(std::min<std::size_t>(n - got, 1u << 30));
      const int r = gzread(file_, out + got, chunk);
      if (r < 0) fail();
      if (r == 0) break;
      got += std::size_t(r);
    }
    if (got < n) {
      int err = Z_OK;
      gzerror(file_, &err);
      if (err != Z_OK && err != Z_STREAM_END) fail();
    }
    total_ += got;
    return got;
  }
  // Bytes that follow what has been read so far.
  std::uint64_t countRest() {
    std::vector<std::uint8_t> buf(1 << 16);
    std::uint64_t before = total_;
    while (read(buf.data(), buf.size()) == buf.size()) {}
    return total_ - before;
  }
  std::uint64_t total() const { return total_; }
  // True for a file that is not gzip-compressed (zlib then reads it as is).
  bool direct() { return gzdirect(file_) == 1; }

 private:
  [[noreturn]] void fail() {
    int err = 0;
    const char* msg = gzerror(file_, &err);
    throw InputError("cannot read " + path_ + ": " + (err == Z_ERRNO ? std::strerror(errno) : msg));
  }
  std::string path_;
  gzFile file_ = nullptr;
  std::uint64_t total_ = 0;
};

// Samples are kept exactly within kMargin voxels of any unit cell with mixed
// corner signs: the crossings on its edges (margin 1) and central-difference
// gradients there (margin 2) then see the file's values. Farther away only
// the sign matters, so blocks become inside tiles or outside background.
constexpr int kMargin = 2;
constexpr int kWindow = 8 + 2 * kMargin;  // z-slices around one slab of leaves
constexpr int kSide = 8 + 2 * kMargin;    // points per axis of a block's neighbourhood

// z-slices z0 - kMargin .. z0 + 8 + kMargin - 1 around the slab z0 .. z0 + 7.
struct Window {
  int nx, ny, nz;
  std::size_t slice;
  std::vector<float> values;       // [p][y][x]
  std::vector<std::uint8_t> sign;  // 1 = inside; 0 outside or outside the volume
  int z0 = 0;

  const float* valuesAt(int p) const { return values.data() + std::size_t(p) * slice; }
  const std::uint8_t* signAt(int p) const { return sign.data() + std::size_t(p) * slice; }
};

}  // namespace

int bytesPerSample(SampleType type) {
  switch (type) {
    case SampleType::U8:
      return 1;
    case SampleType::I16:
    case SampleType::U16:
      return 2;
    case SampleType::F32:
      return 4;
  }
  return 1;
}

const char* sampleTypeName(SampleType type) {
  switch (type) {
    case SampleType::U8:
      return "u8";
    case SampleType::I16:
      return "i16";
    case SampleType::U16:
      return "u16";
    case SampleType::F32:
      return "f32";
  }
  return "?";
}

std::optional<SampleType> parseSampleType(const std::string& token) {
  std::string t;
  for (char ch : token) t += char(std::tolower(static_cast<unsigned char>(ch)));
  if (t == "u8" || t == "uint8") return SampleType::U8;
  if (t == "i16" || t == "int16" || t == "int16le") return SampleType::I16;
  if (t == "u16" || t == "uint16" || t == "uint16le") return SampleType::U16;
  if (t == "f32" || t == "float32" || t == "float32le") return SampleType::F32;
  return std::nullopt;
}

std::optional<std::array<int, 3>> parseRawDims(const std::string& path) {
  std::optional<std::array<int, 3>> found;
  for (const std::string& t : nameTokens(path)) {
    std::array<long long, 3> d{};
    int n = 0;
    std::size_t i = 0;
    bool ok = true;
    while (ok && n < 3) {
      std::size_t j = i;
      while (j < t.size() && std::isdigit(static_cast<unsigned char>(t[j]))) ++j;
      if (j == i || j - i > 9)
        ok = false;
      else
        d[n++] = std::stoll(t.substr(i, j - i));
      if (!ok) break;
      if (n < 3) {
        if (j >= t.size() || t[j] != 'x') ok = false;
        i = j + 1;
      } else if (j != t.size()) {
        ok = false;
      }
    }
    if (ok && n == 3 && d[0] > 0 && d[1] > 0 && d[2] > 0) found = std::array<int, 3>{int(d[0]), int(d[1]), int(d[2])};
  }
  return found;
}

std::optional<SampleType> parseRawType(const std::string& path) {
  std::optional<SampleType> found;
  for (const std::string& t : nameTokens(path))
    if (auto s = parseSampleType(t)) found = s;
  return found;
}

void decodeSamples(const std::uint8_t* b, std::size_t count, SampleType type, float* out) {
  switch (type) {
    case SampleType::U8:
      for (std::size_t i = 0; i < count; ++i) out[i] = float(b[i]);
      break;
    case SampleType::I16:
      for (std::size_t i = 0; i < count; ++i)
        out[i] = float(std::int16_t(std::uint16_t(b[2 * i] | (b[2 * i + 1] << 8))));
      break;
    case SampleType::U16:
      for (std::size_t i = 0; i < count; ++i) out[i] = float(std::uint16_t(b[2 * i] | (b[2 * i + 1] << 8)));
      break;
    case SampleType::F32:
      for (std::size_t i = 0; i < count; ++i) {
        const std::uint32_t u = std::uint32_t(b[4 * i]) | (std::uint32_t(b[4 * i + 1]) << 8) |
                                (std::uint32_t(b[4 * i + 2]) << 16) | (std::uint32_t(b[4 * i + 3]) << 24);
        std::memcpy(out + i, &u, 4);
      }
      break;
  }
}

namespace {

struct SparseVolume {
  openvdb::FloatGrid::Ptr grid;
  bool anyInside = false;
  float lo = 0, hi = 0;  // finite sample range, for messages (lo > hi: none)
};

// One slice's signs (1: inside) and what the volume's checks and messages
// need of it. One pass without branches, so that it vectorises: it was a
// fifth of a one-core bonsai encode as a loop that tested each sample. The
// extremes are taken over the floats' bits made into integers that sort as
// the (finite) floats do: a float minimum does not vectorise without
// fast-math, integers' does.
struct SliceSummary {
  bool finite = true, anyInside = false;
  float lo = 0, hi = 0, insideExtreme = 0;  // lo, hi: meaningful when finite
};
inline std::int32_t sortableBits(float x) {
  std::int32_t i;
  std::memcpy(&i, &x, 4);
  return i ^ ((i >> 31) & 0x7FFFFFFF);  // negative floats: the magnitude bits reversed
}
inline float fromSortableBits(std::int32_t k) {
  const std::int32_t i = k ^ ((k >> 31) & 0x7FFFFFFF);
  float x;
  std::memcpy(&x, &i, 4);
  return x;
}
template <bool kAbove>
SliceSummary summariseSlice(const float* v, std::uint8_t* s, std::size_t n, float bound) {
  constexpr std::int32_t kLowest = std::numeric_limits<std::int32_t>::min(),
                         kHighest = std::numeric_limits<std::int32_t>::max();
  std::int32_t lo = kHighest, hi = kLowest, extreme = kAbove ? kLowest : kHighest;
  std::uint8_t any = 0;
  std::uint32_t nonFinite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = v[i];
    std::uint32_t u;
    std::memcpy(&u, &x, 4);
    nonFinite |= std::uint32_t((u & 0x7F800000u) == 0x7F800000u);  // NaN and both infinities
    const std::uint8_t in = kAbove ? x >= bound : x <= bound;
    s[i] = in;
    any |= in;
    const std::int32_t k = sortableBits(x);
    lo = std::min(lo, k), hi = std::max(hi, k);
    extreme = kAbove ? std::max(extreme, in ? k : kLowest) : std::min(extreme, in ? k : kHighest);
  }
  return SliceSummary{nonFinite == 0, any != 0, fromSortableBits(lo), fromSortableBits(hi), fromSortableBits(extreme)};
}

// The sparse grid of a volume whose z-slices nextSlice(values) delivers in
// order (nx * ny floats each, x fastest). `source` names the volume in messages.
SparseVolume buildSparseVolume(const std::string& source, int nx, int ny, int nz, float background,
                               const InsideTest& inside, const std::function<void(float*)>& nextSlice) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(background);
  openvdb::FloatTree& tree = grid->tree();
  Window w{nx, ny, nz, std::size_t(nx) * std::size_t(ny), {}, {}, 0};
  w.values.assign(kWindow * w.slice, background);
  w.sign.assign(kWindow * w.slice, 0);
  bool anyInside = false;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  float insideExtreme = inside.bound();  // the most inside sample seen: the value of inside tiles

  auto readSlice = [&](int z, int p) {
    float* v = w.values.data() + std::size_t(p) * w.slice;
    std::uint8_t* s = w.sign.data() + std::size_t(p) * w.slice;
    if (z >= nz) {
      std::fill(s, s + w.slice, 0);
      return;
    }
    nextSlice(v);
    const SliceSummary sum = inside.above() ? summariseSlice<true>(v, s, w.slice, inside.bound())
                                            : summariseSlice<false>(v, s, w.slice, inside.bound());
    if (!sum.finite) {
      const std::size_t i = std::size_t(std::find_if(v, v + w.slice, [](float x) { return !std::isfinite(x); }) - v);
      std::ostringstream m;
      m << source << " holds the sample " << v[i] << " at (" << i % std::size_t(nx) << ", " << i / std::size_t(nx)
        << ", " << z << "); isoz needs finite samples";
      throw InputError(m.str());
    }
    lo = std::min(lo, sum.lo), hi = std::max(hi, sum.hi);
    if (sum.anyInside)
      insideExtreme =
          inside.above() ? std::max(insideExtreme, sum.insideExtreme) : std::min(insideExtreme, sum.insideExtreme);
    anyInside |= sum.anyInside;
  };

  const int nbx = (nx + 7) / 8, nby = (ny + 7) / 8;
  std::vector<std::unique_ptr<FloatLeaf>> leaves(std::size_t(nbx) * nby);
  std::vector<std::uint8_t> insideBlock(leaves.size());
  std::vector<Coord> insideTiles;
  std::vector<std::uint8_t> columnAny(w.slice), columnAll(w.slice);

  for (int p = kMargin; p < kWindow; ++p) readSlice(p - kMargin, p);  // slots below kMargin: z < 0, outside
  for (w.z0 = 0; w.z0 < nz; w.z0 += 8) {
    if (w.z0 > 0) {
      // The last 2 * kMargin slices of the previous window are the first of this one.
      std::copy(w.values.begin() + 8 * w.slice, w.values.end(), w.values.begin());
      std::copy(w.sign.begin() + 8 * w.slice, w.sign.end(), w.sign.begin());
      for (int p = 2 * kMargin; p < kWindow; ++p) readSlice(w.z0 - kMargin + p, p);
    }
    // Per column (x, y) of the window: whether any, and whether every one,
    // of its kWindow signs is inside (slices outside the volume hold 0).
    // A block then reads 12 x 12 columns instead of 12^3 signs.
    tbb::parallel_for(tbb::blocked_range<int>(0, ny), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y != r.end(); ++y) {
        std::uint8_t* any = columnAny.data() + std::size_t(y) * nx;
        std::uint8_t* all = columnAll.data() + std::size_t(y) * nx;
        std::fill(any, any + nx, 0);
        std::fill(all, all + nx, 1);
        for (int p = 0; p < kWindow; ++p) {
          const std::uint8_t* s = w.signAt(p) + std::size_t(y) * nx;
          for (int x = 0; x < nx; ++x) any[x] |= s[x], all[x] &= s[x];
        }
      }
    });
    tbb::parallel_for(tbb::blocked_range<int>(0, nby), [&](const tbb::blocked_range<int>& r) {
      for (int by = r.begin(); by != r.end(); ++by)
        for (int bx = 0; bx < nbx; ++bx) {
          // Signs of the block and its kMargin neighbourhood (outside the volume is outside).
          const int x0 = std::max(0, bx * 8 - kMargin), x1 = std::min(nx, bx * 8 + 8 + kMargin);
          const int y0 = std::max(0, by * 8 - kMargin), y1 = std::min(ny, by * 8 + 8 + kMargin);
          std::uint8_t someInside = 0,
                       allInside = x1 - x0 == kSide && y1 - y0 == kSide;  // else a point is outside the volume
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x)
              someInside |= columnAny[std::size_t(y) * nx + x], allInside &= columnAll[std::size_t(y) * nx + x];
          const std::size_t b = std::size_t(by) * nbx + bx;
          insideBlock[b] = allInside;
          if (!someInside || allInside) continue;  // all outside: background; all inside: a tile
          auto leaf = std::make_unique<FloatLeaf>(Coord(bx * 8, by * 8, w.z0), background, false);
          for (int z = 0; z < 8 && w.z0 + z < nz; ++z) {
            const float* v = w.valuesAt(z + kMargin);
            for (int y = by * 8; y < std::min(ny, by * 8 + 8); ++y)
              for (int x = bx * 8; x < std::min(nx, bx * 8 + 8); ++x)
                leaf->setValueOn(FloatLeaf::coordToOffset(Coord(x, y, w.z0 + z)), v[std::size_t(y) * nx + x]);
          }
          leaves[b] = std::move(leaf);
        }
    });
    for (std::size_t b = 0; b < leaves.size(); ++b) {
      if (leaves[b]) tree.addLeaf(leaves[b].release());
      if (insideBlock[b]) insideTiles.push_back(Coord(int(b % nbx) * 8, int(b / nbx) * 8, w.z0));
    }
  }
  for (const Coord& c : insideTiles) tree.addTile(1, c, insideExtreme, true);
  tree.prune();  // lossless: merges equal tiles and constant leaves
  return SparseVolume{grid, anyInside, lo, hi};
}

void checkVolumeOptions(const std::array<int, 3>& dims, const InputOptions& options) {
  if (!options.iso)
    throw InputError("raw volumes need --iso (the iso value of the surface, e.g. --iso 60 for 8-bit CT)");
  if (!std::isfinite(*options.iso)) throw InputError("the iso value must be a finite number");
  for (int d : dims)
    if (d < 1 || d > (1 << kMaxLevels))
      throw InputError("raw volume dimensions must be between 1 and " + std::to_string(1 << kMaxLevels) + ", not " +
                       std::to_string(d));
  if (options.spacing)
    for (double s : *options.spacing)
      if (!(s > 0) || !std::isfinite(s)) throw InputError("the voxel spacing must be positive");
}

// The InputGrid of a built volume (the checks and metadata both readers share).
InputGrid volumeInput(SparseVolume v, const std::array<int, 3>& dims, SampleType type, const InputOptions& options,
                      const std::string& label, const std::string& name) {
  const double iso = *options.iso;
  const Inside insideSide = options.inside.value_or(Inside::Above);
  if (!v.anyInside) {
    // Said here: the sparse grid keeps no samples away from the surface, so it cannot tell the range later.
    std::ostringstream m;
    m << "no sample of " << label << " is inside at iso " << iso << " (inside "
      << (insideSide == Inside::Above ? "above" : "below") << ")";
    if (v.lo <= v.hi) m << "; the samples span [" << v.lo << ", " << v.hi << "]";
    throw InputError(m.str());
  }
  if (options.spacing) {
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.setToScale(openvdb::Vec3d((*options.spacing)[0], (*options.spacing)[1], (*options.spacing)[2]));
    v.grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  }
  InputGrid in;
  in.grid = v.grid;
  in.iso = iso;
  in.inside = insideSide;
  in.source = SourceKind::RawVolume;
  in.name = name;
  in.grid->setName(in.name);
  std::ostringstream s;
  s << "raw volume " << dims[0] << "x" << dims[1] << "x" << dims[2] << " " << sampleTypeName(type) << ", iso " << iso
    << " (inside " << (insideSide == Inside::Above ? "above" : "below") << ")";
  in.description = s.str();
  return in;
}

template <typename T>
void gatherSlice(const VolumeView& v, int z, float* out) {
  const auto* base = static_cast<const unsigned char*>(v.data) + std::ptrdiff_t(z) * v.strides[2];
  tbb::parallel_for(tbb::blocked_range<int>(0, v.dims[1]), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y != r.end(); ++y) {
      const unsigned char* row = base + std::ptrdiff_t(y) * v.strides[1];
      float* o = out + std::size_t(y) * std::size_t(v.dims[0]);
      for (int x = 0; x < v.dims[0]; ++x) {
        T t;
        std::memcpy(&t, row + std::ptrdiff_t(x) * v.strides[0], sizeof(T));
        o[x] = float(t);
      }
    }
  });
}

}  // namespace

InputGrid loadRawVolume(const std::string& path, const InputOptions& options) {
  const std::string file = std::filesystem::path(path).filename().string();
  const auto dims = options.dims ? options.dims : parseRawDims(path);
  if (!dims)
    throw InputError("cannot tell the size of the raw volume " + file +
                     ": give --dims NX,NY,NZ or name the file like name_256x256x128_uint8.raw.gz");
  const auto type = options.type ? options.type : parseRawType(path);
  if (!type)
    throw InputError("cannot tell the sample type of the raw volume " + file +
                     ": give --type u8|i16|u16|f32 or name the file like name_256x256x128_uint8.raw.gz");
  checkVolumeOptions(*dims, options);
  const double iso = *options.iso;
  const int nx = (*dims)[0], ny = (*dims)[1], nz = (*dims)[2];
  const InsideTest inside(iso, options.inside.value_or(Inside::Above));
  const int bps = bytesPerSample(*type);
  const std::uint64_t expected = std::uint64_t(nx) * std::uint64_t(ny) * std::uint64_t(nz) * std::uint64_t(bps);
  auto sizeError = [&](std::uint64_t actual) {
    std::ostringstream s;
    s << file << " holds " << actual << " bytes of samples, but " << nx << "x" << ny << "x" << nz << " "
      << sampleTypeName(*type) << " needs " << expected << " (NX*NY*NZ*" << bps << "); check --dims and --type";
    return InputError(s.str());
  };

  GzReader reader(path);
  if (reader.direct()) {
    // An uncompressed file tells its size up front: fail before reading anything.
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    if (!ec && size != expected) throw sizeError(size);
  }
  const std::size_t slice = std::size_t(nx) * std::size_t(ny);
  std::vector<std::uint8_t> raw(slice * std::size_t(bps));
  SparseVolume v = buildSparseVolume(path, nx, ny, nz, outsideValue(*type, iso, inside), inside, [&](float* out) {
    const std::size_t got = reader.read(raw.data(), raw.size());
    if (got != raw.size()) throw sizeError(reader.total());
    decodeSamples(raw.data(), slice, *type, out);
  });
  if (reader.total() != expected) throw sizeError(reader.total());
  if (const std::uint64_t extra = reader.countRest()) throw sizeError(expected + extra);
  return volumeInput(std::move(v), *dims, *type, options, file, fileStem(path));
}

}  // namespace isoz::input

namespace isoz {

InputGrid loadVolume(const VolumeView& volume, const InputOptions& options, const std::string& name) {
  using namespace input;
  if (!volume.data) throw InputError("the volume has no samples");
  checkVolumeOptions(volume.dims, options);
  VolumeView v = volume;
  const std::ptrdiff_t bps = bytesPerSample(v.type);
  if (v.strides == std::array<std::ptrdiff_t, 3>{0, 0, 0})
    v.strides = {bps, bps * v.dims[0], bps * v.dims[0] * v.dims[1]};
  const InsideTest inside(*options.iso, options.inside.value_or(Inside::Above));
  int z = 0;
  SparseVolume built;
  try {
    built = buildSparseVolume("the volume", v.dims[0], v.dims[1], v.dims[2], outsideValue(v.type, *options.iso, inside),
                              inside, [&](float* out) {
                                switch (v.type) {
                                  case SampleType::U8:
                                    gatherSlice<std::uint8_t>(v, z, out);
                                    break;
                                  case SampleType::I16:
                                    gatherSlice<std::int16_t>(v, z, out);
                                    break;
                                  case SampleType::U16:
                                    gatherSlice<std::uint16_t>(v, z, out);
                                    break;
                                  case SampleType::F32:
                                    gatherSlice<float>(v, z, out);
                                    break;
                                }
                                ++z;
                              });
  } catch (const std::bad_alloc&) { throw InputError("out of memory while building the grid of " + name); }
  return volumeInput(std::move(built), v.dims, v.type, options, name, name);
}

}  // namespace isoz
