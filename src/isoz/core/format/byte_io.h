// Little-endian and varint serialisation for the stream format.
//
// ByteReader never reads past its end: every read checks the bound and throws
// FormatError, so a corrupted length can never make the decoder crash.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoz {

// A stream that is not a valid isoz stream (corrupted, cut short, or of an
// unknown version). The message says what and where.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  std::vector<std::uint8_t>& bytes() { return out_; }
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(std::uint8_t(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    for (int i = 0; i < 8; ++i) out_.push_back(std::uint8_t(b >> (8 * i)));
  }
  void f32(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    u32(b);
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(std::uint8_t(v | 0x80));
      v >>= 7;
    }
    out_.push_back(std::uint8_t(v));
  }
  void svarint(std::int64_t v) { varint((std::uint64_t(v) << 1) ^ std::uint64_t(v >> 63)); }
  void string(const std::string& s) {
    varint(s.size());
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void bytes(const std::vector<std::uint8_t>& b) { out_.insert(out_.end(), b.begin(), b.end()); }

 private:
  std::vector<std::uint8_t> out_;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size, std::string what)
      : p_(data), end_(data + size), begin_(data), what_(std::move(what)) {}

  std::size_t offset() const { return std::size_t(p_ - begin_); }
  std::size_t remaining() const { return std::size_t(end_ - p_); }
  const std::uint8_t* cursor() const { return p_; }

  std::uint8_t u8() {
    need(1);
    return *p_++;
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(p_[i]) << (8 * i);
    p_ += 4;
    return v;
  }
  double f64() {
    need(8);
    std::uint64_t b = 0;
    for (int i = 0; i < 8; ++i) b |= std::uint64_t(p_[i]) << (8 * i);
    p_ += 8;
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  float f32() {
    std::uint32_t b = u32();
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      std::uint8_t b = u8();
      v |= std::uint64_t(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    throw FormatError(what_ + ": malformed varint at byte " + std::to_string(offset()));
  }
  std::int64_t svarint() {
    std::uint64_t u = varint();
    return std::int64_t(u >> 1) ^ -std::int64_t(u & 1);
  }
  std::string string(std::size_t maxSize = 4096) {
    std::uint64_t n = varint();
    if (n > maxSize) throw FormatError(what_ + ": string of " + std::to_string(n) + " bytes is too long");
    need(std::size_t(n));
    std::string s(reinterpret_cast<const char*>(p_), std::size_t(n));
    p_ += n;
    return s;
  }
  void skip(std::size_t n) {
    need(n);
    p_ += n;
  }

 private:
  void need(std::size_t n) const {
    if (remaining() < n)
      throw FormatError(what_ + ": truncated (needs " + std::to_string(n) + " more bytes at byte " +
                        std::to_string(offset()) + ", " + std::to_string(remaining()) + " left)");
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  const std::uint8_t* begin_;
  std::string what_;
};

}  // namespace isoz
