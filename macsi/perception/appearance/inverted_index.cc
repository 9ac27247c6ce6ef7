#include "macsi/perception/appearance/inverted_index.h"

#include <algorithm>
#include <cmath>

#include "macsi/common/error.h"

namespace macsi::appearance {

void InvertedIndex::EnsureWord(uint32_t word) {
  if (word >= postings_.size()) {
    postings_.resize(word + 1);
    idf_.resize(word + 1, 0.f);
  }
}

void InvertedIndex::AddView(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(!HasView(view), "view ", view, " already indexed");
  if (view >= views_.size()) views_.resize(view + 1);
  views_[view].alive = true;
  ++num_alive_;
  Accumulate(view, counts);
}

void InvertedIndex::Accumulate(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(HasView(view), "view ", view, " is not indexed");
  for (const auto& [word, count] : counts) {
    EnsureWord(word);
    std::vector<Posting>& list = postings_[word];
    auto it = std::lower_bound(list.begin(), list.end(), view,
                               [](const Posting& p, uint32_t v) { return p.view < v; });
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
    views_[v] = ViewEntry{};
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
  auto it = std::lower_bound(list.begin(), list.end(), view,
                             [](const Posting& p, uint32_t v) { return p.view < v; });
  return it != list.end() && it->view == view;
}

float InvertedIndex::UnknownIdf() const {
  return std::log((num_alive_ + 1.0f) / 0.5f);
}

void InvertedIndex::Refresh() {
  const float n = static_cast<float>(num_alive_);
  std::vector<double> norm2(views_.size(), 0.0);
  for (size_t w = 0; w < postings_.size(); ++w) {
    const std::vector<Posting>& list = postings_[w];
    idf_[w] = std::log((n + 1.0f) / (static_cast<float>(list.size()) + 0.5f));
    for (const Posting& p : list) {
      const double x = Tf(p.count) * idf_[w];
      norm2[p.view] += x * x;
    }
  }
  for (size_t v = 0; v < views_.size(); ++v)
    views_[v].norm = views_[v].alive ? static_cast<float>(std::sqrt(norm2[v])) : 0.f;
}

std::vector<ViewScore> InvertedIndex::Query(const SparseCounts& query, float unknown_count,
                                            int max_results,
                                            const std::function<bool(uint32_t)>& filter) const {
  std::vector<ViewScore> out;
  if (num_alive_ == 0) return out;
  std::vector<float> acc(views_.size(), 0.f);
  std::vector<uint32_t> touched;
  double qnorm2 = 0;
  for (const auto& [word, count] : query) {
    const float tq = Tf(count);
    if (word >= postings_.size() || postings_[word].empty()) {
      const float idf = UnknownIdf();
      qnorm2 += static_cast<double>(tq * idf) * (tq * idf);
      continue;
    }
    const float idf = idf_[word];
    const float wq = tq * idf;
    qnorm2 += static_cast<double>(wq) * wq;
    const float wq_idf = wq * idf;
    if (!(wq_idf > 0.f)) continue;
    for (const Posting& p : postings_[word]) {
      if (acc[p.view] == 0.f) touched.push_back(p.view);
      acc[p.view] += wq_idf * Tf(p.count);
    }
  }
  const float unknown_idf = UnknownIdf();
  qnorm2 += static_cast<double>(Tf(1.f) * unknown_idf) * (Tf(1.f) * unknown_idf) * unknown_count;
  if (qnorm2 <= 0) return out;
  const float qnorm = static_cast<float>(std::sqrt(qnorm2));
  out.reserve(touched.size());
  for (uint32_t v : touched) {
    if (acc[v] <= 0.f || views_[v].norm <= 0.f) continue;
    if (filter && !filter(v)) continue;
    out.push_back({v, std::min(1.f, acc[v] / (qnorm * views_[v].norm))});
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
                 views_.capacity() * sizeof(ViewEntry);
  for (const auto& list : postings_) bytes += list.capacity() * sizeof(Posting);
  return bytes;
}

}  // namespace macsi::appearance
