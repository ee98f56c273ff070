// Open-addressing hash map from Key to a small value, for the sparse octree.
//
// std::unordered_map costs a node allocation per entry; the octree holds
// millions of cells and points, so a flat table with linear probing is both
// smaller and several times faster. Keys are never erased.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/cell_key.h"

namespace isoz {

template <class Value>
class FlatMap {
 public:
  static constexpr Key kEmpty = ~Key(0);

  FlatMap() { clear(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap * 7 < n * 10) cap <<= 1;
    if (cap > keys_.size()) rehash(cap);
  }
  void clear() {
    keys_.assign(16, kEmpty);
    values_.assign(16, Value());
    size_ = 0;
  }

  // Inserts (key, value) if key is absent. Returns a pointer to the stored
  // value and whether it was inserted.
  std::pair<Value*, bool> insert(Key key, const Value& value) {
    if ((size_ + 1) * 10 > keys_.size() * 7) rehash(keys_.size() * 2);
    std::size_t i = slot(key);
    if (keys_[i] == key) return {&values_[i], false};
    keys_[i] = key;
    values_[i] = value;
    ++size_;
    return {&values_[i], true};
  }

  const Value* find(Key key) const {
    std::size_t i = slot(key);
    return keys_[i] == key ? &values_[i] : nullptr;
  }
  Value* find(Key key) {
    std::size_t i = slot(key);
    return keys_[i] == key ? &values_[i] : nullptr;
  }
  bool contains(Key key) const { return find(key) != nullptr; }

  template <class F>
  void forEach(F&& f) const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kEmpty) f(keys_[i], values_[i]);
  }

 private:
  std::size_t slot(Key key) const {
    std::size_t mask = keys_.size() - 1;
    std::size_t i = std::size_t(hashKey(key)) & mask;
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask;
    return i;
  }
  void rehash(std::size_t capacity) {
    std::vector<Key> oldKeys(capacity, kEmpty);
    std::vector<Value> oldValues(capacity);
    oldKeys.swap(keys_);
    oldValues.swap(values_);
    size_ = 0;
    for (std::size_t i = 0; i < oldKeys.size(); ++i)
      if (oldKeys[i] != kEmpty) insert(oldKeys[i], oldValues[i]);
  }

  std::vector<Key> keys_;
  std::vector<Value> values_;
  std::size_t size_ = 0;
};

}  // namespace isoz
