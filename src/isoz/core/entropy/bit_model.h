// Adaptive probability of a binary symbol in one context.
//
// The estimate follows the Krichevsky–Trofimov rule while few symbols have
// been seen (p <- p + (bit - p) / (n + 2) reproduces (ones + 1/2) / (n + 1)
// exactly), then settles to an exponential window of kMaxCount symbols, so
// sparse contexts learn fast and busy ones track slow drift.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace isoz {

namespace detail {
// kRate[n] = 2^16 / (n + 2): the step of the estimate after n symbols.
constexpr int kMaxCount = 255;
struct RateTable {
  std::array<std::uint32_t, kMaxCount + 1> r{};
  constexpr RateTable() {
    for (int n = 0; n <= kMaxCount; ++n) r[n] = std::uint32_t(65536.0 / (n + 2.0));
  }
};
inline constexpr RateTable kRate{};
}  // namespace detail

class BitModel {
 public:
  static constexpr int kProbBits = 16;
  static constexpr std::uint32_t kOne = 1u << kProbBits;
  static constexpr std::uint16_t kMaxCount = detail::kMaxCount;

  // Probability that the next bit is 1, in units of 2^-16, in [kMinP, kOne - kMinP].
  std::uint32_t p1() const { return p1_; }

  void update(int bit) {
    const std::int32_t target = bit ? std::int32_t(kOne) : 0;
    const std::int32_t p = std::int32_t(p1_);
    std::int32_t next = p + std::int32_t((std::int64_t(target - p) * detail::kRate.r[count_]) >> 16);
    next = next < kMinP ? kMinP : (next > std::int32_t(kOne) - kMinP ? std::int32_t(kOne) - kMinP : next);
    p1_ = std::uint16_t(next);
    if (count_ < kMaxCount) ++count_;
  }

 private:
  static constexpr std::int32_t kMinP = 31;  // ~2^-11: bounds the cost of a surprise

  std::uint16_t p1_ = kOne / 2;
  std::uint16_t count_ = 0;
};

// A fixed-size table of models whose copies share memory until written. The
// octree's sign models are 560 k contexts (2.2 MB), and every brick starts
// from the top's: copying them whole made a brick cost milliseconds even when
// it touches a few hundred contexts, and let a stream of many tiny bricks
// cost time out of proportion to its size. Here the table is blocks of 1024
// models, allocated on their first write; fork() shares the blocks
// (copy-on-write), and a shared block is copied on the first write to it.
//
// The first kIndexedBlocks blocks are found through an array, the blocks past
// them through a hash map of the blocks written: a table may be vast (a
// stream with 255 bins a residual, valid or garbage, gives the geometry one
// table of 4.3 G models), and an array of its 4.2 M blocks took 100 MB,
// cleared for every frame however few models the stream touched
// (docs/notes/2026-12-24-sequence-fuzz-speed.md). So a table costs memory and
// time for the blocks it touches, whatever its size.
//
//   models.freeze();                            // once, after the last write to `models`
//   parallel: BitModelTable mine = models.fork();   // any thread; O(blocks touched)
class BitModelTable {
 public:
  static constexpr int kBlockBits = 10;
  static constexpr std::size_t kBlock = std::size_t(1) << kBlockBits;
  // 16 M models (an array of 384 KB): up to 63 bins a residual (isoz's
  // defaults are 6 / 20) every geometry table has all its blocks in it.
  static constexpr std::size_t kIndexedBlocks = std::size_t(1) << 14;

  // No memory is taken until a block is first written: a decode touching a
  // few hundred contexts (a small or garbage stream) costs what it touches.
  explicit BitModelTable(std::size_t n)
      : n_(n), blocks_(std::min((n + kBlock - 1) / kBlock, kIndexedBlocks)), writable_(blocks_.size()) {}
  BitModelTable(BitModelTable&&) noexcept = default;
  BitModelTable& operator=(BitModelTable&&) noexcept = default;
  BitModelTable(const BitModelTable&) = delete;  // fork() says what it costs
  BitModelTable& operator=(const BitModelTable&) = delete;

  // Makes every block shared, so that fork() may be called from any thread;
  // a later write to this table copies the block it writes to, as for a fork.
  void freeze() {
    std::fill(writable_.begin(), writable_.end(), nullptr);
    for (auto& [k, far] : far_) far.writable = nullptr;
  }

  // A table holding the same models (freeze() first).
  BitModelTable fork() const {
    bool frozen = true;
    for (BitModel* w : writable_) frozen = frozen && !w;
    for (const auto& [k, far] : far_) frozen = frozen && !far.writable;
    if (!frozen) throw std::logic_error("BitModelTable::fork() needs freeze() after the last write");
    BitModelTable t;
    t.n_ = n_;
    t.blocks_ = blocks_;
    t.writable_.assign(blocks_.size(), nullptr);
    t.far_ = far_;
    return t;
  }

  std::size_t size() const { return n_; }
  BitModel& operator[](std::size_t i) {
    const std::size_t k = i >> kBlockBits;
    BitModel* b = k < writable_.size() ? writable_[k] : nullptr;
    if (!b) b = own(k);
    return b[i & (kBlock - 1)];
  }
  const BitModel& operator[](std::size_t i) const {
    static const BitModel fresh{};
    const std::size_t k = i >> kBlockBits;
    const BitModel* b = nullptr;
    if (k < blocks_.size()) {
      b = blocks_[k].get();
    } else if (const auto far = far_.find(k); far != far_.end()) {
      b = far->second.block.get();
    }
    return b ? b[i & (kBlock - 1)] : fresh;
  }

  // The n models i, i+1, ..., i+n-1 for writing, contiguous: n must be a
  // power of two <= kBlock and i a multiple of n, so they share one block.
  // Inline, with the check's throw out of line: the geometry passes ask for
  // 3-6 groups a vertex, so the call shows in a decode's profile
  // (docs/notes/2026-12-24-figures-from-comments.md).
  __attribute__((always_inline)) BitModel* group(std::size_t i, std::size_t n) {
    if (__builtin_expect(n == 0 || n > kBlock || (n & (n - 1)) != 0 || (i & (n - 1)) != 0 || i + n > n_, 0))
      notAGroup();
    return &(*this)[i];
  }

 private:
  // A block past the array: null until written, as in blocks_ / writable_.
  struct FarBlock {
    std::shared_ptr<BitModel[]> block;
    BitModel* writable = nullptr;
  };

  [[noreturn]] __attribute__((noinline, cold)) static void notAGroup() {
    throw std::logic_error("BitModelTable::group: not an aligned power-of-two group");
  }
  BitModelTable() = default;
  std::size_t blockSize(std::size_t k) const { return std::min(kBlock, n_ - k * kBlock); }
  // Block k for writing (not yet writable through the array).
  BitModel* own(std::size_t k) {
    if (k < blocks_.size()) return writable_[k] = ownBlock(blocks_[k], k);
    FarBlock& far = far_[k];
    if (!far.writable) far.writable = ownBlock(far.block, k);
    return far.writable;
  }
  // Block k, held in `block`, made this table's to write: allocated if never
  // written, copied first unless this table is its only holder (use_count is
  // exact here: every other holder keeps its reference while this table
  // lives, so a count of 1 cannot hide another holder).
  BitModel* ownBlock(std::shared_ptr<BitModel[]>& block, std::size_t k) {
    if (!block) {
      block = std::shared_ptr<BitModel[]>(new BitModel[blockSize(k)]);
    } else if (block.use_count() != 1) {
      std::shared_ptr<BitModel[]> copy(new BitModel[blockSize(k)]);
      std::memcpy(static_cast<void*>(copy.get()), block.get(), blockSize(k) * sizeof(BitModel));
      block = std::move(copy);
    }
    return block.get();
  }

  static_assert(std::is_trivially_copyable_v<BitModel>, "blocks are copied with memcpy");
  std::size_t n_ = 0;
  std::vector<std::shared_ptr<BitModel[]>> blocks_;  // the first kIndexedBlocks; null: never written, all fresh models
  std::vector<BitModel*> writable_;                  // null: not (yet) written through this table
  std::unordered_map<std::size_t, FarBlock> far_;    // the blocks past them that were written
};

}  // namespace isoz
