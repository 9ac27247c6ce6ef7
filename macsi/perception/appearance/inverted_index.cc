#include "macsi/perception/appearance/inverted_index.h"

#include "macsi/common/error.h"

namespace macsi::appearance {

InvertedIndex::InvertedIndex(std::vector<float> channel_weights, bool sqrt_counts)
    : weights_(std::move(channel_weights)), sqrt_counts_(sqrt_counts), idf_by_df_(1, 0.f) {
  MACSI_CHECK(!weights_.empty() && weights_.size() <= 255);
  for (float w : weights_) MACSI_CHECK(w > 0, "channel weights must be positive");
}

void InvertedIndex::EnsureWord(uint32_t word) {
  if (word >= first_.size()) {
    first_.resize(word + 1, Posting{kNoView, 0.f});
    rest_.resize(word + 1, 0);
    channel_.resize(word + 1, 0);
  }
}

void InvertedIndex::SetWordChannel(uint32_t word, int channel) {
  MACSI_CHECK(channel >= 0 && channel < num_channels(), "channel ", channel);
  EnsureWord(word);
  channel_[word] = static_cast<uint8_t>(channel);
}

uint32_t InvertedIndex::DocumentFrequency(uint32_t word) const {
  if (word >= first_.size() || first_[word].view == kNoView) return 0;
  return 1 + (rest_[word] ? static_cast<uint32_t>(lists_[rest_[word] - 1].size()) : 0u);
}

void InvertedIndex::AddView(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(!HasView(view), "view ", view, " already indexed");
  if (view >= alive_.size()) alive_.resize(view + 1, 0);
  alive_[view] = 1;
  ++num_alive_;
  Accumulate(view, counts);
}

void InvertedIndex::Add(uint32_t word, uint32_t view, float count, bool raw) {
  EnsureWord(word);
  const float tf = raw ? count : Tf(count);
  Posting& first = first_[word];
  if (first.view == kNoView) {
    first = {view, tf};
    ++num_postings_;
    return;
  }
  if (first.view == view) {
    first.tf = Tf(Count(first.tf) + count);
    return;
  }
  if (!rest_[word]) {
    lists_.emplace_back();
    rest_[word] = static_cast<uint32_t>(lists_.size());
  }
  std::vector<Posting>& list = lists_[rest_[word] - 1];
  if (view < first.view) {
    // the new posting becomes the first one; the old first one leads the list
    list.insert(list.begin(), first);
    first = {view, tf};
    ++num_postings_;
    return;
  }
  auto it = std::lower_bound(list.begin(), list.end(), view, [](const Posting& p, uint32_t v) { return p.view < v; });
  if (it != list.end() && it->view == view) {
    it->tf = Tf(Count(it->tf) + count);
  } else {
    list.insert(it, {view, tf});
    ++num_postings_;
  }
}

void InvertedIndex::Accumulate(uint32_t view, const SparseCounts& counts) {
  MACSI_CHECK(HasView(view), "view ", view, " is not indexed");
  for (const auto& [word, count] : counts) Add(word, view, count);
}

void InvertedIndex::RemoveViews(const std::vector<uint32_t>& views) {
  std::vector<uint8_t> drop(alive_.size(), 0);
  for (uint32_t v : views) {
    if (!HasView(v)) continue;
    drop[v] = 1;
    alive_[v] = 0;
    --num_alive_;
  }
  std::vector<Posting> kept;
  for (uint32_t w = 0; w < first_.size(); ++w) {
    kept.clear();
    ForEachPosting(w, [&](const Posting& p) {
      if (!drop[p.view]) kept.push_back(p);
    });
    num_postings_ -= DocumentFrequency(w) - kept.size();
    first_[w] = kept.empty() ? Posting{kNoView, 0.f} : kept[0];
    if (rest_[w]) lists_[rest_[w] - 1].assign(kept.begin() + std::min<size_t>(1, kept.size()), kept.end());
  }
}

bool InvertedIndex::ViewHasWord(uint32_t view, uint32_t word) const {
  if (word >= first_.size() || first_[word].view == kNoView) return false;
  if (first_[word].view == view) return true;
  if (!rest_[word] || view < first_[word].view) return false;
  const std::vector<Posting>& list = lists_[rest_[word] - 1];
  auto it = std::lower_bound(list.begin(), list.end(), view, [](const Posting& p, uint32_t v) { return p.view < v; });
  return it != list.end() && it->view == view;
}

void InvertedIndex::Refresh() {
  const size_t nc = weights_.size();
  const double n = num_alive_;
  // IDF for every possible document frequency (the last entry serves unknown words: df 0)
  idf_by_df_.assign(static_cast<size_t>(num_alive_) + 2, 0.f);
  for (size_t df = 0; df < idf_by_df_.size(); ++df)
    idf_by_df_[df] = static_cast<float>(std::log((n + 1.0) / (static_cast<double>(df) + 0.5)));
  std::vector<double> norm2(alive_.size() * nc, 0.0);
  for (uint32_t w = 0; w < first_.size(); ++w) {
    const float idf = Idf(DocumentFrequency(w));
    const uint8_t c = channel_[w];
    ForEachPosting(w, [&](const Posting& p) {
      const double x = p.tf * idf;
      norm2[p.view * nc + c] += x * x;
    });
  }
  norms_.assign(alive_.size() * nc, 0.f);
  for (size_t i = 0; i < norm2.size(); ++i) norms_[i] = static_cast<float>(std::sqrt(norm2[i]));
}

std::vector<ViewScore> InvertedIndex::Query(const IndexQuery& query, int max_results,
                                            const std::function<bool(uint32_t)>& filter) const {
  std::vector<ViewScore> out;
  if (num_alive_ == 0) return out;
  const size_t nc = weights_.size();
  const size_t num_views = std::min(alive_.size(), norms_.size() / nc);
  // dense accumulators, one array per channel: common words walk long posting lists in view
  // order, so the writes stay sequential
  std::vector<float> acc(num_views * nc, 0.f);
  std::vector<double> qnorm2(nc, 0.0);
  const float unknown_idf = Idf(0);
  for (const auto& [word, count] : query.counts) {
    const float tq = Tf(count);
    const uint32_t df = DocumentFrequency(word);
    if (df == 0) {
      qnorm2[WordChannel(word)] += static_cast<double>(tq * unknown_idf) * (tq * unknown_idf);
      continue;
    }
    const float idf = Idf(df);
    const float wq = tq * idf;
    const uint8_t c = channel_[word];
    qnorm2[c] += static_cast<double>(wq) * wq;
    const float wq_idf = wq * idf;
    float* a = acc.data() + c * num_views;
    const Posting& first = first_[word];
    if (first.view < num_views) a[first.view] += wq_idf * first.tf;
    if (rest_[word]) {
      const std::vector<Posting>& list = lists_[rest_[word] - 1];
      if (list.back().view < num_views) {
        for (const Posting& p : list) a[p.view] += wq_idf * p.tf;
      } else {
        for (const Posting& p : list)
          if (p.view < num_views) a[p.view] += wq_idf * p.tf;  // later views: not refreshed yet
      }
    }
  }
  for (size_t c = 0; c < nc && c < query.unknown.size(); ++c)
    qnorm2[c] += static_cast<double>(Tf(1.f) * unknown_idf) * (Tf(1.f) * unknown_idf) * query.unknown[c];

  // the channels the query has evidence in share the score by their weights
  std::vector<float> scale(nc, 0.f);
  double total_weight = 0;
  for (size_t c = 0; c < nc; ++c)
    if (qnorm2[c] > 0) total_weight += weights_[c];
  if (total_weight <= 0) return out;
  for (size_t c = 0; c < nc; ++c)
    if (qnorm2[c] > 0) scale[c] = static_cast<float>(weights_[c] / total_weight / std::sqrt(qnorm2[c]));

  for (uint32_t v = 0; v < num_views; ++v) {
    float s = 0;
    for (size_t c = 0; c < nc; ++c) {
      const float x = acc[c * num_views + v];
      if (x > 0) s += scale[c] * x / norms_[v * nc + c];
    }
    if (s > 0 && (!filter || filter(v))) out.push_back({v, std::min(1.f, s)});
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
  std::vector<SparseCounts> out(alive_.size());
  for (uint32_t w = 0; w < first_.size(); ++w)
    ForEachPosting(w, [&](const Posting& p) { out[p.view].push_back({w, Count(p.tf)}); });
  return out;
}

std::vector<SparseCounts> InvertedIndex::AllViewTf() const {
  std::vector<SparseCounts> out(alive_.size());
  for (uint32_t w = 0; w < first_.size(); ++w)
    ForEachPosting(w, [&](const Posting& p) { out[p.view].push_back({w, p.tf}); });
  return out;
}

void InvertedIndex::RestoreView(uint32_t view, const SparseCounts& tf_values) {
  MACSI_CHECK(!HasView(view), "view ", view, " already indexed");
  if (view >= alive_.size()) alive_.resize(view + 1, 0);
  alive_[view] = 1;
  ++num_alive_;
  for (const auto& [word, tf] : tf_values) Add(word, view, tf, /*raw=*/true);
}

size_t InvertedIndex::MemoryBytes() const {
  size_t bytes = first_.capacity() * sizeof(Posting) + rest_.capacity() * sizeof(uint32_t) +
                 lists_.capacity() * sizeof(std::vector<Posting>) + channel_.capacity() +
                 idf_by_df_.capacity() * sizeof(float) + norms_.capacity() * sizeof(float) + alive_.capacity();
  for (const auto& list : lists_) bytes += list.capacity() * sizeof(Posting);
  return bytes;
}

}  // namespace macsi::appearance
