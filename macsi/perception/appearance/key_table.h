#pragma once
/// A compact map from 64-bit mid-feature keys to dense ids 0, 1, 2, ... (ids in insertion
/// order): open addressing with linear probing over a power-of-two table of 32-bit slots, load
/// at most one half. About 8 + 8..16 bytes per key, a third of std::unordered_map's.

#include <cstdint>
#include <utility>
#include <vector>

namespace macsi::appearance {

class KeyTable {
 public:
  /// The id of key, or -1.
  int64_t Find(uint64_t key) const {
    if (slots_.empty()) return -1;
    for (size_t i = Home(key);; i = (i + 1) & (slots_.size() - 1)) {
      const uint32_t s = slots_[i];
      if (s == 0) return -1;
      if (keys_[s - 1] == key) return s - 1;
    }
  }
  /// The id of key, inserting it with the next id if absent; second is true when inserted.
  std::pair<uint32_t, bool> Insert(uint64_t key) {
    if (2 * (keys_.size() + 1) > slots_.size()) Grow();
    for (size_t i = Home(key);; i = (i + 1) & (slots_.size() - 1)) {
      const uint32_t s = slots_[i];
      if (s == 0) {
        keys_.push_back(key);
        slots_[i] = static_cast<uint32_t>(keys_.size());
        return {static_cast<uint32_t>(keys_.size() - 1), true};
      }
      if (keys_[s - 1] == key) return {s - 1, false};
    }
  }
  size_t size() const { return keys_.size(); }
  /// Keys by id.
  const std::vector<uint64_t>& keys() const { return keys_; }
  size_t MemoryBytes() const { return keys_.capacity() * sizeof(uint64_t) + slots_.capacity() * sizeof(uint32_t); }

 private:
  size_t Home(uint64_t key) const {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdull;
    key ^= key >> 33;
    return static_cast<size_t>(key) & (slots_.size() - 1);
  }
  void Grow() {
    std::vector<uint32_t> old;
    old.swap(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), 0);
    for (uint32_t s : old) {
      if (s == 0) continue;
      size_t i = Home(keys_[s - 1]);
      while (slots_[i] != 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = s;
    }
  }

  std::vector<uint64_t> keys_;
  std::vector<uint32_t> slots_;  // 0 = empty, else id + 1
};

}  // namespace macsi::appearance
