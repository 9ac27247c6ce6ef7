#pragma once
/// An incremental dictionary of visual words (one per low-level feature type).
///
/// Learning a descriptor returns the nearest word when it lies within the dictionary's radius and
/// otherwise makes the descriptor a new word; a word keeps the descriptor that created it. The
/// nearest-word search stays fast as the dictionary grows with the logarithmic method: words live
/// in static randomised k-d forests whose sizes are distinct powers of two times the linear block
/// (like the digits of a binary counter), plus fewer than one block of recent words that are
/// scanned linearly. Adding a word occasionally merges equal-sized forests, so insertion costs
/// O(log² n) amortised and a query searches O(log n) forests. The forest layout depends only on
/// the number of words, so a reloaded dictionary answers exactly like the saved one.

#include <cstdint>
#include <vector>

#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/perception/appearance/binary_io.h"
#include "macsi/perception/appearance/kd_forest.h"

namespace macsi::appearance {

/// A word found for a descriptor.
struct WordMatch {
  uint32_t word = 0;
  float distance = 0;  ///< L2 distance between descriptor and word, descriptor units
};

class IncrementalDictionary {
 public:
  /// dim: descriptor length; radius: L2 distance beyond which a learned descriptor becomes a new
  /// word (descriptor units); index parameters come from config; seed drives the k-d trees.
  IncrementalDictionary(int dim, double radius, const DictionaryConfig& config, uint64_t seed);

  int dim() const { return dim_; }
  double radius() const { return radius_; }
  /// Number of words.
  uint32_t size() const { return static_cast<uint32_t>(words_.size() / dim_); }
  const float* Word(uint32_t id) const { return words_.data() + static_cast<size_t>(id) * dim_; }
  /// Descriptors passed to Learn since the dictionary was created.
  uint64_t learned_descriptors() const { return learned_descriptors_; }

  /// Up to k approximately nearest words, nearest first (empty when the dictionary is empty).
  std::vector<WordMatch> Nearest(const float* descriptor, int k) const;
  /// The nearest word exactly, by a linear scan (for tests and measurements).
  WordMatch NearestExact(const float* descriptor) const;

  /// The nearest word if it lies within the radius, else a new word made of the descriptor.
  /// *created (optional) tells which.
  uint32_t Learn(const float* descriptor, bool* created = nullptr);
  /// Appends a word unconditionally; returns its id.
  uint32_t Add(const float* descriptor);

  /// Number of k-d forests (the set bits of size / linear_block).
  int num_forests() const { return static_cast<int>(forests_.size()); }
  /// Words scanned linearly by every query (fewer than one linear block).
  uint32_t num_linear() const { return size() - indexed_end_; }

  /// Heap memory of words and index, bytes.
  size_t MemoryBytes() const;

  void Serialize(BinaryWriter& out) const;
  /// Reads what Serialize wrote; the radius and index come from the arguments (the model file
  /// stores the config that built the dictionary).
  static IncrementalDictionary Deserialize(BinaryReader& in, double radius,
                                           const DictionaryConfig& config, uint64_t seed);

 private:
  void IndexNewWords();
  KdForest BuildForest(uint32_t begin, uint32_t end) const;

  int dim_;
  double radius_;
  DictionaryConfig config_;
  uint64_t seed_;
  std::vector<float> words_;
  std::vector<KdForest> forests_;  // decreasing sizes, covering [0, indexed_end_)
  uint32_t indexed_end_ = 0;
  uint64_t learned_descriptors_ = 0;
};

}  // namespace macsi::appearance
