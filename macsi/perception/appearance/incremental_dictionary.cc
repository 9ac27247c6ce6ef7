#include "macsi/perception/appearance/incremental_dictionary.h"

#include <cmath>
#include <limits>
#include <string>

#include <opencv2/core/hal/hal.hpp>

#include "macsi/common/error.h"

namespace macsi::appearance {

IncrementalDictionary::IncrementalDictionary(int dim, double radius,
                                             const DictionaryConfig& config, uint64_t seed)
    : dim_(dim), radius_(radius), config_(config), seed_(seed) {
  MACSI_CHECK(dim > 0 && radius > 0);
}

std::vector<WordMatch> IncrementalDictionary::Nearest(const float* descriptor, int k) const {
  KnnList knn(k);
  for (const KdForest& f : forests_) f.Search(words_.data(), dim_, descriptor, config_.max_checks, &knn);
  for (uint32_t w = indexed_end_; w < size(); ++w)
    knn.Offer(cv::hal::normL2Sqr_(descriptor, Word(w), dim_), w);
  std::vector<WordMatch> out(knn.size());
  for (int i = 0; i < knn.size(); ++i) out[i] = {knn.row(i), std::sqrt(knn.dist2(i))};
  return out;
}

WordMatch IncrementalDictionary::NearestExact(const float* descriptor) const {
  WordMatch best{0, std::numeric_limits<float>::infinity()};
  for (uint32_t w = 0; w < size(); ++w) {
    const float d2 = cv::hal::normL2Sqr_(descriptor, Word(w), dim_);
    if (d2 < best.distance) best = {w, d2};
  }
  if (size() > 0) best.distance = std::sqrt(best.distance);
  return best;
}

uint32_t IncrementalDictionary::Learn(const float* descriptor, bool* created) {
  ++learned_descriptors_;
  const std::vector<WordMatch> nearest = Nearest(descriptor, 1);
  if (!nearest.empty() && nearest[0].distance <= radius_) {
    if (created) *created = false;
    return nearest[0].word;
  }
  if (created) *created = true;
  return Add(descriptor);
}

uint32_t IncrementalDictionary::Add(const float* descriptor) {
  const uint32_t id = size();
  words_.insert(words_.end(), descriptor, descriptor + dim_);
  IndexNewWords();
  return id;
}

KdForest IncrementalDictionary::BuildForest(uint32_t begin, uint32_t end) const {
  // the seed depends only on the forest's range: the layout is a function of the word count
  Rng rng = Rng::Stream(seed_, "kd" + std::to_string(begin) + "-" + std::to_string(end));
  KdForest f;
  f.Build(words_.data(), dim_, begin, end, config_.trees, config_.leaf_size, rng);
  return f;
}

void IncrementalDictionary::IndexNewWords() {
  const uint32_t block = static_cast<uint32_t>(config_.linear_block);
  if (size() - indexed_end_ < block) return;
  // a new forest of one block, then merge equal sizes like carries of a binary counter
  uint32_t begin = indexed_end_;
  uint32_t end = indexed_end_ + block;
  while (!forests_.empty() &&
         forests_.back().end() - forests_.back().begin() == end - begin) {
    begin = forests_.back().begin();
    forests_.pop_back();
  }
  forests_.push_back(BuildForest(begin, end));
  indexed_end_ = end;
}

size_t IncrementalDictionary::MemoryBytes() const {
  size_t bytes = words_.capacity() * sizeof(float) + forests_.capacity() * sizeof(KdForest);
  for (const KdForest& f : forests_) bytes += f.MemoryBytes();
  return bytes;
}

void IncrementalDictionary::Serialize(BinaryWriter& out) const {
  out.Put<int32_t>(dim_);
  out.Put<uint64_t>(learned_descriptors_);
  out.PutVector(words_);
}

IncrementalDictionary IncrementalDictionary::Deserialize(BinaryReader& in, double radius,
                                                         const DictionaryConfig& config,
                                                         uint64_t seed) {
  const int32_t dim = in.Get<int32_t>("dictionary dimension");
  if (dim < 1 || dim > 4096) Fail(in.context(), ": corrupt model: dictionary dimension ", dim);
  IncrementalDictionary d(dim, radius, config, seed);
  d.learned_descriptors_ = in.Get<uint64_t>("dictionary descriptor count");
  std::vector<float> words = in.GetVector<float>("dictionary words");
  if (words.size() % dim != 0)
    Fail(in.context(), ": corrupt model: dictionary of ", words.size(),
         " floats is not a multiple of dimension ", dim);
  // rebuild the forests exactly as incremental insertion would have left them
  const uint32_t n = static_cast<uint32_t>(words.size() / dim);
  d.words_ = std::move(words);
  const uint32_t block = static_cast<uint32_t>(config.linear_block);
  uint32_t blocks = n / block;
  uint32_t begin = 0;
  for (int bit = 31; bit >= 0; --bit) {
    const uint32_t units = 1u << bit;
    if (blocks & units) {
      const uint32_t end = begin + units * block;
      d.forests_.push_back(d.BuildForest(begin, end));
      begin = end;
    }
  }
  d.indexed_end_ = begin;
  return d;
}

}  // namespace macsi::appearance
