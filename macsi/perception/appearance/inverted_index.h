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
  bool HasView(uint32_t view) const { return view < views_.size() && views_[view].alive; }
  /// Whether word occurs in view (binary search in the word's postings).
  bool ViewHasWord(uint32_t view, uint32_t word) const;

  /// Recomputes IDF for every word and the per-channel norms of every view.
  void Refresh();

  /// The best views for a query, by descending score, at most max_results, scores > 0 only.
  /// filter (optional) restricts the candidate views.
  std::vector<ViewScore> Query(const IndexQuery& query, int max_results,
                               const std::function<bool(uint32_t)>& filter = nullptr) const;

  /// Every (word, count) of every view id, sorted by word (a scan of all postings: for saving).
  std::vector<SparseCounts> AllViewCounts() const;

  int num_views() const { return num_alive_; }
  size_t num_words() const { return postings_.size(); }
  size_t num_postings() const { return num_postings_; }
  /// Heap memory, bytes.
  size_t MemoryBytes() const;

 private:
  struct Posting {
    uint32_t view;
    float count;
  };
  float Tf(float count) const { return sqrt_counts_ ? std::sqrt(count) : count; }
  float UnknownIdf() const;
  void EnsureWord(uint32_t word);

  std::vector<float> weights_;
  bool sqrt_counts_;
  std::vector<std::vector<Posting>> postings_;  // by word, sorted by view
  std::vector<float> idf_;                      // by word
  std::vector<uint8_t> channel_;                // by word
  std::vector<float> norms_;                    // by view id × channel
  struct ViewFlag {
    bool alive = false;
  };
  std::vector<ViewFlag> views_;
  int num_alive_ = 0;
  size_t num_postings_ = 0;
};

}  // namespace macsi::appearance
