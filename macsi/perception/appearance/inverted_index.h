#pragma once
/// The inverted index of views over mid-feature words, scored by TF-IDF (paper §II-D, as in
/// DBoW2's database): each word lists the views it occurs in with its count there; a query
/// accumulates, for every view sharing a word with it, the product of their TF-IDF weights.
///
/// Words fall into channels (e.g. keypoint geometry, colour) that weigh in separately: the score
/// of a view is the weighted mean, over the channels the query has features in, of the cosine
/// between the query's and the view's TF-IDF vectors restricted to the channel; it lies in
/// [0, 1]. IDF depends on the number of views, so the weights are refreshed explicitly (Refresh)
/// after a batch of changes; Query is const and reads them as they are.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace macsi::appearance {

/// Counts of mid-feature words, sorted by word id, ids unique.
using SparseCounts = std::vector<std::pair<uint32_t, float>>;

/// A query: counts of known words, and per channel the mass of mid-features that are in no
/// dictionary (they weigh in the query's norm with the largest IDF, so unfamiliar evidence
/// lowers every score).
struct IndexQuery {
  SparseCounts counts;
  std::vector<float> unknown;  ///< per channel (missing entries count as 0)
};

struct ViewScore {
  uint32_t view = 0;
  float score = 0;  ///< weighted mean of per-channel cosines, [0, 1]
};

class InvertedIndex {
 public:
  /// channel_weights: one weight > 0 per channel; sqrt_counts: TF is the square root of a count
  /// (damps repeated structures).
  explicit InvertedIndex(std::vector<float> channel_weights = {1.f}, bool sqrt_counts = true);

  int num_channels() const { return static_cast<int>(weights_.size()); }
  /// Declares the channel of a word (before the word is used; words default to channel 0).
  void SetWordChannel(uint32_t word, int channel);
  int WordChannel(uint32_t word) const { return word < channel_.size() ? channel_[word] : 0; }

  /// Adds a view with a new id (ids index a dense table: keep them small).
  void AddView(uint32_t view, const SparseCounts& counts);
  /// Adds counts to an existing view.
  void Accumulate(uint32_t view, const SparseCounts& counts);
  /// Removes views and their postings (one pass over the postings).
  void RemoveViews(const std::vector<uint32_t>& views);
  bool HasView(uint32_t view) const { return view < alive_.size() && alive_[view]; }
  /// Whether word occurs in view (binary search in the word's postings).
  bool ViewHasWord(uint32_t view, uint32_t word) const;

  /// Recomputes IDF for every word and the per-channel norms of every view.
  void Refresh();

  /// The best views for a query, by descending score, at most max_results, scores > 0 only.
  /// filter (optional) restricts the candidate views.
  std::vector<ViewScore> Query(const IndexQuery& query, int max_results,
                               const std::function<bool(uint32_t)>& filter = nullptr) const;

  /// Every (word, count) of every view id, sorted by word (a scan of all postings). Counts are
  /// recovered from the stored TF values, so they may differ from the added ones by rounding.
  std::vector<SparseCounts> AllViewCounts() const;
  /// Every (word, stored TF value) of every view id, sorted by word: what RestoreView takes
  /// back exactly (for saving).
  std::vector<SparseCounts> AllViewTf() const;
  /// Adds a view with a new id from AllViewTf's values.
  void RestoreView(uint32_t view, const SparseCounts& tf_values);

  int num_views() const { return num_alive_; }
  size_t num_words() const { return first_.size(); }
  size_t num_postings() const { return num_postings_; }
  /// Number of views word occurs in.
  uint32_t DocumentFrequency(uint32_t word) const;
  /// Heap memory, bytes.
  size_t MemoryBytes() const;

 private:
  static constexpr uint32_t kNoView = 0xffffffffu;
  struct Posting {
    uint32_t view;
    float tf;  // TF of the view's count of the word (stored transformed: queries need no sqrt)
  };
  float Tf(float count) const { return sqrt_counts_ ? std::sqrt(count) : count; }
  float Count(float tf) const { return sqrt_counts_ ? tf * tf : tf; }
  float Idf(uint32_t df) const { return idf_by_df_[std::min<size_t>(df, idf_by_df_.size() - 1)]; }
  void EnsureWord(uint32_t word);
  /// Adds count to the view's count of word (raw: tf is stored as given, for RestoreView).
  void Add(uint32_t word, uint32_t view, float count, bool raw = false);
  /// Calls f(posting) for each posting of word, by increasing view.
  template <typename F>
  void ForEachPosting(uint32_t word, F&& f) const {
    if (first_[word].view == kNoView) return;
    f(first_[word]);
    if (rest_[word])
      for (const Posting& p : lists_[rest_[word] - 1]) f(p);
  }

  std::vector<float> weights_;
  bool sqrt_counts_;
  // Most mid-feature words occur in a single view: each word keeps its first posting (the
  // smallest view id) inline and only words seen in several views own a list for the others.
  std::vector<Posting> first_;               // by word; view kNoView when it has no posting
  std::vector<uint32_t> rest_;               // by word; 0, or 1 + index into lists_
  std::vector<std::vector<Posting>> lists_;  // the other postings, sorted by view
  std::vector<uint8_t> channel_;             // by word
  std::vector<float> idf_by_df_;             // IDF of a document frequency, as of Refresh
  std::vector<float> norms_;                 // by view id × channel
  std::vector<uint8_t> alive_;               // by view id
  int num_alive_ = 0;
  size_t num_postings_ = 0;
};

}  // namespace macsi::appearance
