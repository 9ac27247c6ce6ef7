#include "macsi/perception/appearance/kd_forest.h"

#include <algorithm>
#include <limits>
#include <queue>

#include <opencv2/core/hal/hal.hpp>

#include "macsi/common/error.h"

namespace macsi::appearance {

bool KnnList::Offer(float dist2, uint32_t row) {
  if (static_cast<int>(rows_.size()) == k_ && dist2 >= dist2_.back()) return false;
  for (uint32_t r : rows_)
    if (r == row) return false;
  int at = static_cast<int>(rows_.size());
  while (at > 0 && dist2_[at - 1] > dist2) --at;
  dist2_.insert(dist2_.begin() + at, dist2);
  rows_.insert(rows_.begin() + at, row);
  if (static_cast<int>(rows_.size()) > k_) {
    dist2_.pop_back();
    rows_.pop_back();
  }
  return true;
}

float KnnList::Bound() const {
  return static_cast<int>(rows_.size()) < k_ ? std::numeric_limits<float>::infinity()
                                             : dist2_.back();
}

void KdForest::Build(const float* data, int dim, uint32_t begin, uint32_t end, int trees,
                     int leaf_size, Rng& rng) {
  MACSI_CHECK(end >= begin && trees >= 1 && leaf_size >= 1);
  begin_ = begin;
  end_ = end;
  nodes_.clear();
  roots_.clear();
  const uint32_t n = end - begin;
  perm_.resize(static_cast<size_t>(n) * trees);
  for (int t = 0; t < trees; ++t) {
    const int32_t lo = static_cast<int32_t>(t * n);
    for (uint32_t i = 0; i < n; ++i) perm_[lo + i] = begin + i;
    roots_.push_back(BuildNode(data, dim, lo, lo + static_cast<int32_t>(n), leaf_size, rng));
  }
}

int32_t KdForest::BuildNode(const float* data, int dim, int32_t lo, int32_t hi, int leaf_size,
                            Rng& rng) {
  const int32_t id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back({-1, 0.f, lo, hi});
  if (hi - lo <= leaf_size) return id;

  // mean and variance per dimension over an evenly spaced sample of the node's rows
  const int32_t count = hi - lo;
  const int32_t sample = std::min<int32_t>(count, 96);
  std::vector<double> mean(dim, 0.0), var(dim, 0.0);
  for (int32_t s = 0; s < sample; ++s) {
    const float* p = data + static_cast<size_t>(perm_[lo + (int64_t)s * count / sample]) * dim;
    for (int d = 0; d < dim; ++d) mean[d] += p[d];
  }
  for (int d = 0; d < dim; ++d) mean[d] /= sample;
  for (int32_t s = 0; s < sample; ++s) {
    const float* p = data + static_cast<size_t>(perm_[lo + (int64_t)s * count / sample]) * dim;
    for (int d = 0; d < dim; ++d) var[d] += (p[d] - mean[d]) * (p[d] - mean[d]);
  }

  // split on one of the five highest-variance dimensions, drawn at random
  std::vector<int> order(dim);
  for (int d = 0; d < dim; ++d) order[d] = d;
  const int top = std::min(dim, 5);
  std::partial_sort(order.begin(), order.begin() + top, order.end(),
                    [&](int a, int b) { return var[a] > var[b] || (var[a] == var[b] && a < b); });
  const int split_dim = order[rng.UniformInt(top)];
  if (var[split_dim] <= 0) return id;  // identical rows: keep a leaf
  float split = static_cast<float>(mean[split_dim]);

  auto value = [&](uint32_t row) { return data[static_cast<size_t>(row) * dim + split_dim]; };
  uint32_t* first = perm_.data() + lo;
  uint32_t* last = perm_.data() + hi;
  uint32_t* mid = std::partition(first, last, [&](uint32_t r) { return value(r) < split; });
  if (mid == first || mid == last) {
    // the sample mean did not separate the rows: split at the median value instead
    mid = first + count / 2;
    std::nth_element(first, mid, last, [&](uint32_t a, uint32_t b) { return value(a) < value(b); });
    split = value(*mid);
    mid = std::partition(first, last, [&](uint32_t r) { return value(r) < split; });
    if (mid == first || mid == last) return id;
  }
  const int32_t split_at = static_cast<int32_t>(mid - perm_.data());
  const int32_t left = BuildNode(data, dim, lo, split_at, leaf_size, rng);
  const int32_t right = BuildNode(data, dim, split_at, hi, leaf_size, rng);
  nodes_[id] = {split_dim, split, left, right};
  return id;
}

void KdForest::Search(const float* data, int dim, const float* query, int max_checks,
                      KnnList* result) const {
  struct Branch {
    float bound;
    int32_t node;
    bool operator>(const Branch& o) const { return bound > o.bound; }
  };
  std::priority_queue<Branch, std::vector<Branch>, std::greater<Branch>> heap;
  int checks = 0;

  // descend from a node to a leaf, queueing the far sides, then examine the leaf
  auto descend = [&](int32_t node, float bound) {
    while (nodes_[node].dim >= 0) {
      const Node& nd = nodes_[node];
      const float diff = query[nd.dim] - nd.split;
      const int32_t near = diff < 0 ? nd.left : nd.right;
      const int32_t far = diff < 0 ? nd.right : nd.left;
      heap.push({bound + diff * diff, far});
      node = near;
    }
    const Node& leaf = nodes_[node];
    for (int32_t i = leaf.left; i < leaf.right; ++i) {
      const uint32_t row = perm_[i];
      result->Offer(cv::hal::normL2Sqr_(query, data + static_cast<size_t>(row) * dim, dim), row);
      ++checks;
    }
  };

  for (int32_t root : roots_) descend(root, 0.f);
  while (!heap.empty() && checks < max_checks) {
    const Branch b = heap.top();
    heap.pop();
    if (b.bound >= result->Bound()) break;
    descend(b.node, b.bound);
  }
}

size_t KdForest::MemoryBytes() const {
  return nodes_.capacity() * sizeof(Node) + roots_.capacity() * sizeof(int32_t) +
         perm_.capacity() * sizeof(uint32_t);
}

}  // namespace macsi::appearance
