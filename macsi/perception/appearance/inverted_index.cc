#include "macsi/perception/appearance/inverted_index.h"

#include <algorithm>

#include "macsi/common/error.h"

namespace macsi::appearance {

namespace {

auto PostingBefore() {
  return [](const auto& p, uint32_t v) { return p.view < v; };
}

}  // namespace

InvertedIndex::InvertedIndex(std::vector<float> channel_weights, bool sqrt_counts)
    : weights_(std::move(channel_weights)), sqrt_counts_(sqrt_counts) {
  MACSI_CHECK(!weights_.empty() && weights_.size() <= 255);
  for (float w : weights_) MACSI_CHECK(w > 0, "channel weights must be positive");
}

void InvertedIndex::EnsureWord(uint32_t word) {
  if (word >= postings_.size()) {
    postings_.resize(word + 1);
    idf_.resize(word + 1, 0.f);
    channel_.resize(word + 1, 0);
  }
}

void InvertedIndex::SetWordChannel(uint32_t word, int channel) {
  MACSI_CHECK(channel >= 0 && channel < num_channels(), "channel ", channel);
  EnsureWord(word);
  channel_[word] = static_cast<uint8_t>(channel);
}

void InvertedIndex::AddView(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(!HasView(view), "view ", view, " already indexed");
  if (view >= views_.size()) {
    views_.resize(view + 1);
    norms_.resize(views_.size() * weights_.size(), 0.f);
  }
  views_[view].alive = true;
  ++num_alive_;
  Accumulate(view, counts);
}

void InvertedIndex::Accumulate(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(HasView(view), "view ", view, " is not indexed");
  for (const auto& [word, count] : counts) {
    EnsureWord(word);
    std::vector<Posting>& list = postings_[word];
    auto it = std::lower_bound(list.begin(), list.end(), view, PostingBefore());
    if (it != list.end() && it->view == view) {
      it->count += count;
    } else {
      list.insert(it, {view, count});
      ++num_postings_;
    }
  }
}

void InvertedIndex::RemoveViews(const std::vector<uint32_t>& views) {
  std::vector<bool> drop(views_.size(), false);
  for (uint32_t v : views) {
    if (!HasView(v)) continue;
    drop[v] = true;
    views_[v].alive = false;
    --num_alive_;
  }
  for (std::vector<Posting>& list : postings_) {
    const size_t before = list.size();
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Posting& p) { return drop[p.view]; }),
               list.end());
    num_postings_ -= before - list.size();
  }
}

bool InvertedIndex::ViewHasWord(uint32_t view, uint32_t word) const {
  if (word >= postings_.size()) return false;
  const std::vector<Posting>& list = postings_[word];
  auto it = std::lower_bound(list.begin(), list.end(), view, PostingBefore());
  return it != list.end() && it->view == view;
}

float InvertedIndex::UnknownIdf() const { return std::log((num_alive_ + 1.0f) / 0.5f); }

void InvertedIndex::Refresh() {
  const size_t nc = weights_.size();
  const float n = static_cast<float>(num_alive_);
  std::vector<double> norm2(views_.size() * nc, 0.0);
  for (size_t w = 0; w < postings_.size(); ++w) {
    const std::vector<Posting>& list = postings_[w];
    idf_[w] = std::log((n + 1.0f) / (static_cast<float>(list.size()) + 0.5f));
    for (const Posting& p : list) {
      const double x = Tf(p.count) * idf_[w];
      norm2[p.view * nc + channel_[w]] += x * x;
    }
  }
  norms_.assign(views_.size() * nc, 0.f);
  for (size_t i = 0; i < norm2.size(); ++i) norms_[i] = static_cast<float>(std::sqrt(norm2[i]));
}

std::vector<ViewScore> InvertedIndex::Query(const IndexQuery& query, int max_results,
                                            const std::function<bool(uint32_t)>& filter) const {
  std::vector<ViewScore> out;
  if (num_alive_ == 0) return out;
  const size_t nc = weights_.size();
  std::vector<float> acc(views_.size() * nc, 0.f);
  std::vector<uint8_t> seen(views_.size(), 0);
  std::vector<uint32_t> touched;
  std::vector<double> qnorm2(nc, 0.0);
  const float unknown_idf = UnknownIdf();
  for (const auto& [word, count] : query.counts) {
    const float tq = Tf(count);
    if (word >= postings_.size() || postings_[word].empty()) {
      qnorm2[WordChannel(word)] += static_cast<double>(tq * unknown_idf) * (tq * unknown_idf);
      continue;
    }
    const float idf = idf_[word];
    const float wq = tq * idf;
    const uint8_t c = channel_[word];
    qnorm2[c] += static_cast<double>(wq) * wq;
    const float wq_idf = wq * idf;
    if (!(wq_idf > 0.f)) continue;
    for (const Posting& p : postings_[word]) {
      if (!seen[p.view]) {
        seen[p.view] = 1;
        touched.push_back(p.view);
      }
      acc[p.view * nc + c] += wq_idf * Tf(p.count);
    }
  }
  for (size_t c = 0; c < nc && c < query.unknown.size(); ++c)
    qnorm2[c] += static_cast<double>(Tf(1.f) * unknown_idf) * (Tf(1.f) * unknown_idf) * query.unknown[c];

  // channels the query has evidence in share the score by their weights
  std::vector<float> qnorm(nc, 0.f), share(nc, 0.f);
  double total_weight = 0;
  for (size_t c = 0; c < nc; ++c) {
    qnorm[c] = static_cast<float>(std::sqrt(qnorm2[c]));
    if (qnorm[c] > 0) total_weight += weights_[c];
  }
  if (total_weight <= 0) return out;
  for (size_t c = 0; c < nc; ++c) share[c] = qnorm[c] > 0 ? static_cast<float>(weights_[c] / total_weight) : 0.f;

  out.reserve(touched.size());
  for (uint32_t v : touched) {
    if (filter && !filter(v)) continue;
    float s = 0;
    for (size_t c = 0; c < nc; ++c) {
      const float vn = norms_[v * nc + c];
      if (share[c] > 0 && vn > 0 && acc[v * nc + c] > 0) s += share[c] * acc[v * nc + c] / (qnorm[c] * vn);
    }
    if (s > 0) out.push_back({v, std::min(1.f, s)});
  }
  auto better = [](const ViewScore& a, const ViewScore& b) {
    return a.score > b.score || (a.score == b.score && a.view < b.view);
  };
  if (static_cast<int>(out.size()) > max_results) {
    std::partial_sort(out.begin(), out.begin() + max_results, out.end(), better);
    out.resize(max_results);
  } else {
    std::sort(out.begin(), out.end(), better);
  }
  return out;
}

std::vector<SparseCounts> InvertedIndex::AllViewCounts() const {
  std::vector<SparseCounts> out(views_.size());
  for (size_t w = 0; w < postings_.size(); ++w)
    for (const Posting& p : postings_[w]) out[p.view].push_back({static_cast<uint32_t>(w), p.count});
  return out;
}

size_t InvertedIndex::MemoryBytes() const {
  size_t bytes = postings_.capacity() * sizeof(std::vector<Posting>) + idf_.capacity() * sizeof(float) +
                 channel_.capacity() + views_.capacity() * sizeof(ViewFlag) + norms_.capacity() * sizeof(float);
  for (const auto& list : postings_) bytes += list.capacity() * sizeof(Posting);
  return bytes;
}

}  // namespace macsi::appearance
