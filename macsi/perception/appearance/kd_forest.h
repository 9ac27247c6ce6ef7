#pragma once
/// A static forest of randomised k-d trees over a contiguous range of rows of a row-major float
/// matrix, searched best-bin-first with a budget of examined points (approximate k nearest
/// neighbours under the L2 distance). The forest stores only row indices: the caller owns the
/// data and passes it to Search, so the data may grow (and move) between searches.

#include <cstdint>
#include <vector>

#include "macsi/common/random.h"

namespace macsi::appearance {

/// The k best (squared distance, row) pairs seen so far, ascending, without duplicate rows.
class KnnList {
 public:
  explicit KnnList(int k) : k_(k) {}
  /// Offers a candidate; returns false when it was not kept.
  bool Offer(float dist2, uint32_t row);
  /// The squared distance a candidate must beat to be kept (infinity until k are held).
  float Bound() const;
  int size() const { return static_cast<int>(rows_.size()); }
  float dist2(int i) const { return dist2_[i]; }
  uint32_t row(int i) const { return rows_[i]; }

 private:
  int k_;
  std::vector<float> dist2_;
  std::vector<uint32_t> rows_;
};

class KdForest {
 public:
  KdForest() = default;

  /// Builds `trees` trees over rows [begin, end) of data (dim floats per row). Split dimensions
  /// are drawn among the highest-variance ones with rng, so the forest is deterministic in it.
  void Build(const float* data, int dim, uint32_t begin, uint32_t end, int trees, int leaf_size,
             Rng& rng);

  /// Adds approximate nearest neighbours of query to result, examining about max_checks rows.
  void Search(const float* data, int dim, const float* query, int max_checks,
              KnnList* result) const;

  uint32_t begin() const { return begin_; }
  uint32_t end() const { return end_; }
  /// Heap memory held by the index (not the data), bytes.
  size_t MemoryBytes() const;

 private:
  struct Node {
    int32_t dim;    // split dimension, or -1 for a leaf
    float split;    // rows with value < split go left
    int32_t left;   // child node, or first position in perm_ for a leaf
    int32_t right;  // child node, or one past the last position for a leaf
  };
  int32_t BuildNode(const float* data, int dim, int32_t lo, int32_t hi, int leaf_size, Rng& rng);

  uint32_t begin_ = 0, end_ = 0;
  std::vector<Node> nodes_;
  std::vector<int32_t> roots_;
  std::vector<uint32_t> perm_;  // one permutation of the rows per tree, concatenated
};

}  // namespace macsi::appearance
