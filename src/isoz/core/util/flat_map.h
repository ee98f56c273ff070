// Open-addressing hash map from Key to a small value, for the sparse octree.
//
// std::unordered_map costs a node allocation per entry; the octree holds
// millions of cells and points, so a flat table with linear probing is both
// smaller and several times faster. Keys are 64-bit values other than ~0
// (the octree's packed cell and point keys, cell_key.h), never erased.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace isoz {

template <class Value>
class FlatMap {
 public:
  using Key = std::uint64_t;
  static constexpr Key kEmpty = ~Key(0);

  FlatMap() { clear(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap * 7 < n * 10) cap <<= 1;
    if (cap > slots_.size()) rehash(cap);
  }
  void clear() {
    slots_.assign(16, Slot{kEmpty, Value()});
    size_ = 0;
  }

  // Inserts (key, value) if key is absent. Returns a pointer to the stored
  // value and whether it was inserted.
  std::pair<Value*, bool> insert(Key key, const Value& value) {
    if ((size_ + 1) * 10 > slots_.size() * 7) rehash(slots_.size() * 2);
    Slot& s = slots_[slot(key)];
    if (s.key == key) return {&s.value, false};
    s.key = key;
    s.value = value;
    ++size_;
    return {&s.value, true};
  }

  const Value* find(Key key) const {
    const Slot& s = slots_[slot(key)];
    return s.key == key ? &s.value : nullptr;
  }
  Value* find(Key key) {
    Slot& s = slots_[slot(key)];
    return s.key == key ? &s.value : nullptr;
  }
  bool contains(Key key) const { return find(key) != nullptr; }

  template <class F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_)
      if (s.key != kEmpty) f(s.key, s.value);
  }

 private:
  // Key and value side by side: one cache line per probe.
  struct Slot {
    Key key;
    Value value;
  };

  // Mixes a key into a well-spread 64-bit hash (splitmix64 finaliser):
  // packed coordinates differ in a few low bits of each field.
  static constexpr std::uint64_t hashKey(Key k) {
    k += 0x9e3779b97f4a7c15ull;
    k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ull;
    k = (k ^ (k >> 27)) * 0x94d049bb133111ebull;
    return k ^ (k >> 31);
  }

  std::size_t slot(Key key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = std::size_t(hashKey(key)) & mask;
    while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & mask;
    return i;
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity, Slot{kEmpty, Value()});
    old.swap(slots_);
    size_ = 0;
    for (const Slot& s : old)
      if (s.key != kEmpty) insert(s.key, s.value);
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace isoz
