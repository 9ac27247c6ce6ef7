// Benchmarks of the appearance module, on one core (cv::setNumThreads(1)):
//  - one view recognition of a 128×128 crop (features, mid-features, quantisation, TF-IDF vote)
//    against a model of COIL-20 learned from 8 views per object (synthetic objects without the
//    shared data), and its stages;
//  - the TF-IDF query alone with 10 000 views in the index (COIL views replicated: words seen in
//    at least 3 COIL views stay shared, rarer ones become specific to each replica, as new
//    objects bring new specific words);
//  - dictionary insertion at growing sizes (sub-linear), against an exact linear scan;
//  - the approximate nearest-word search's recall against the exact scan, per search budget,
//    on RootSIFT descriptors of COIL-20 (synthetic objects without the shared data);
//  - memory per stored view (counters).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include <opencv2/core/utility.hpp>

#include "macsi/common/random.h"
#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/perception/appearance/object_dataset.h"
#include "macsi/perception/appearance/test/test_images.h"

namespace macsi::appearance {
namespace {

struct Fixture {
  AppearanceModel model;
  std::vector<std::pair<AppearanceInput, std::string>> training;  // the views learned, labelled
  std::vector<AppearanceInput> queries;  // held-out 128×128 views
  bool coil = false;
};

// The model and queries, built once.
const Fixture& Get() {
  static const std::unique_ptr<Fixture> fixture = [] {
    cv::setNumThreads(1);
    auto f = std::make_unique<Fixture>();
    if (const auto dir = testing::CoilDir()) {
      f->coil = true;
      const ObjectDataset ds = ListObjectDataset(*dir, DatasetLayout::kCoil, 9);
      for (const DatasetImage& img : ds.images) {
        AppearanceInput in;
        ReadDatasetImage(img, ds.layout, &in.bgr, &in.mask);
        if (img.train) f->training.push_back({in, img.label});
        else if (img.view_index % 9 == 4) f->queries.push_back(in);
      }
    } else {
      for (int i = 0; i < 20; ++i) {
        const auto o = testing::MakeSyntheticObject(1000 + i);
        f->training.push_back({{o.bgr, o.mask, {}}, "obj" + std::to_string(i)});
        const auto v = testing::WarpObject(o, 15, 1.0, {2, 2}, 3, i);
        f->queries.push_back({v.bgr, v.mask, {}});
      }
    }
    for (const auto& [in, label] : f->training) f->model.Learn(in, label);
    return f;
  }();
  return *fixture;
}

void MemoryCounters(benchmark::State& state, const AppearanceModel& m) {
  const ModelStats s = m.Stats();
  state.counters["views"] = s.views;
  state.counters["model_bytes_per_view"] = static_cast<double>(s.memory_bytes) / s.views;
  state.counters["postings_per_view"] = static_cast<double>(s.postings) / s.views;
  state.counters["keypoint_words_per_descriptor"] = s.keypoint_word_ratio();
  state.counters["coil"] = Get().coil;
}

void BM_RecognizeView(benchmark::State& state) {
  const Fixture& f = Get();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.model.Recognize(f.queries[i++ % f.queries.size()]));
  }
  MemoryCounters(state, f.model);
}
BENCHMARK(BM_RecognizeView)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ExtractFeatures(benchmark::State& state) {
  const Fixture& f = Get();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.model.Extract(f.queries[i++ % f.queries.size()]));
}
BENCHMARK(BM_ExtractFeatures)->Unit(benchmark::kMillisecond);

void BM_QuantiseAndVote(benchmark::State& state) {
  const Fixture& f = Get();
  std::vector<LowLevelFeatures> feats;
  for (const AppearanceInput& q : f.queries) feats.push_back(f.model.Extract(q));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.model.Recognize(feats[i++ % feats.size()]));
}
BENCHMARK(BM_QuantiseAndVote)->Unit(benchmark::kMillisecond);

void BM_LearnView(benchmark::State& state) {
  const Fixture& f = Get();
  std::vector<LowLevelFeatures> feats;
  for (const AppearanceInput& q : f.queries) feats.push_back(f.model.Extract(q));
  size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    AppearanceModel copy = f.model;
    state.ResumeTiming();
    benchmark::DoNotOptimize(copy.Learn(feats[i++ % feats.size()], "obj1"));
  }
}
BENCHMARK(BM_LearnView)->Unit(benchmark::kMillisecond)->Iterations(30);

// An index of about 10 000 views made of replicas of the model's views.
struct BigIndex {
  InvertedIndex index;
  std::vector<IndexQuery> queries;
  int views = 0;
};

const BigIndex& GetBigIndex() {
  static const std::unique_ptr<BigIndex> big = [] {
    const Fixture& f = Get();
    const RecognitionConfig& rc = f.model.config().recognition;
    auto b = std::make_unique<BigIndex>();
    b->index = InvertedIndex(ScoringChannelWeights(rc), rc.sqrt_counts);
    const std::vector<SparseCounts> views = f.model.ViewCounts();
    uint32_t vocabulary = 0;
    std::vector<int> df;
    for (const SparseCounts& v : views)
      for (const auto& [w, c] : v) {
        vocabulary = std::max(vocabulary, w + 1);
        if (df.size() <= w) df.resize(w + 1, 0);
        ++df[w];
      }
    const int replicas = (10000 + static_cast<int>(views.size()) - 1) / static_cast<int>(views.size());
    uint32_t id = 0;
    for (int r = 0; r < replicas; ++r) {
      for (const SparseCounts& v : views) {
        SparseCounts c;
        for (const auto& [w, n] : v) {
          const uint32_t word = df[w] >= 3 ? w : w + static_cast<uint32_t>(r) * vocabulary;
          b->index.SetWordChannel(word, f.model.index().WordChannel(w));
          c.push_back({word, n});
        }
        std::sort(c.begin(), c.end());
        b->index.AddView(id++, c);
      }
    }
    b->index.Refresh();
    b->views = b->index.num_views();
    std::vector<LowLevelFeatures> feats;
    for (const AppearanceInput& q : f.queries) b->queries.push_back(f.model.Describe(f.model.Extract(q)));
    return b;
  }();
  return *big;
}

void BM_TfIdfQuery10kViews(benchmark::State& state) {
  const BigIndex& b = GetBigIndex();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(b.index.Query(b.queries[i++ % b.queries.size()], 50));
  double touched = 0, words = 0;
  for (const IndexQuery& q : b.queries) {
    words += q.counts.size();
    for (const auto& [w, c] : q.counts) touched += b.index.DocumentFrequency(w);
  }
  state.counters["query_words"] = words / b.queries.size();
  state.counters["postings_per_query"] = touched / b.queries.size();
  state.counters["views"] = b.views;
  state.counters["postings_per_view"] = static_cast<double>(b.index.num_postings()) / b.views;
  state.counters["index_bytes_per_view"] = static_cast<double>(b.index.MemoryBytes()) / b.views;
}
BENCHMARK(BM_TfIdfQuery10kViews)->Unit(benchmark::kMicrosecond);

// Descriptors like SIFT's: unit vectors around cluster centres (one cluster per visual word).
std::vector<float> Descriptor(const std::vector<float>& centres, int dim, Rng& rng) {
  const int c = rng.UniformInt(static_cast<int>(centres.size() / dim));
  std::vector<float> v(dim);
  double n = 0;
  for (int k = 0; k < dim; ++k) v[k] = centres[c * dim + k] + static_cast<float>(rng.Normal(0, 0.02)), n += v[k] * v[k];
  for (float& x : v) x = static_cast<float>(x / std::sqrt(n));
  return v;
}

std::vector<float> Centres(int n, int dim, Rng& rng) {
  std::vector<float> c(static_cast<size_t>(n) * dim);
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int k = 0; k < dim; ++k) c[i * dim + k] = static_cast<float>(std::abs(rng.Normal())), s += c[i * dim + k] * c[i * dim + k];
    for (int k = 0; k < dim; ++k) c[i * dim + k] = static_cast<float>(c[i * dim + k] / std::sqrt(s));
  }
  return c;
}

// Learn (nearest word or new word) into a dictionary already holding state.range(0) words.
void BM_DictionaryLearn(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  Rng rng(42);
  const std::vector<float> centres = Centres(size * 2, 128, rng);
  const AppearanceConfig cfg;
  IncrementalDictionary d(128, cfg.dictionary.sift_word_radius, cfg.dictionary, 1);
  while (static_cast<int>(d.size()) < size) d.Add(Descriptor(centres, 128, rng).data());
  std::vector<std::vector<float>> probes;
  for (int i = 0; i < 512; ++i) probes.push_back(Descriptor(centres, 128, rng));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(d.Learn(probes[i++ % probes.size()].data()));
  state.counters["words"] = d.size();
  state.counters["forests"] = d.num_forests();
}
BENCHMARK(BM_DictionaryLearn)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// The exact linear scan the forests replace, for comparison.
void BM_DictionaryExactScan(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  Rng rng(42);
  const std::vector<float> centres = Centres(size * 2, 128, rng);
  const AppearanceConfig cfg;
  IncrementalDictionary d(128, cfg.dictionary.sift_word_radius, cfg.dictionary, 1);
  while (static_cast<int>(d.size()) < size) d.Add(Descriptor(centres, 128, rng).data());
  const std::vector<float> probe = Descriptor(centres, 128, rng);
  for (auto _ : state) benchmark::DoNotOptimize(d.NearestExact(probe.data()));
}
BENCHMARK(BM_DictionaryExactScan)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// Recall of the nearest-word search with a budget of state.range(0) leaf points per forest: a
// keypoint dictionary learned from the descriptors of the fixture's training views (as a model
// learns them, with that budget), probed with its held-out views' descriptors. recall_at_1: share of
// probes whose found nearest word is the exact one; distance_ratio: found / exact distance, mean.
void BM_DictionaryRecall(benchmark::State& state) {
  struct Descriptors {
    std::vector<cv::Mat> train, probe;  // per image: the training views', the held-out views'
  };
  static const std::unique_ptr<Descriptors> data = [] {
    const Fixture& f = Get();
    auto d = std::make_unique<Descriptors>();
    auto add = [&](const AppearanceInput& in, std::vector<cv::Mat>* out) {
      const LowLevelFeatures features = f.model.Extract(in);
      if (!features.descriptors.empty()) out->push_back(features.descriptors.clone());
    };
    for (const auto& [in, label] : f.training) add(in, &d->train);
    for (const AppearanceInput& in : f.queries) add(in, &d->probe);
    return d;
  }();
  if (data->train.empty() || data->probe.empty()) {
    state.SkipWithError("no keypoint descriptors");
    return;
  }
  AppearanceConfig cfg;
  cfg.dictionary.max_checks = static_cast<int>(state.range(0));
  IncrementalDictionary dict(data->train.front().cols, cfg.dictionary.sift_word_radius, cfg.dictionary, 1);
  for (const cv::Mat& m : data->train)
    for (int r = 0; r < m.rows; ++r) dict.Learn(m.ptr<float>(r));
  int64_t probes = 0, hits = 0;
  double ratio = 0;
  for (const cv::Mat& m : data->probe)
    for (int r = 0; r < m.rows; ++r) {
      const WordMatch exact = dict.NearestExact(m.ptr<float>(r));
      const std::vector<WordMatch> found = dict.Nearest(m.ptr<float>(r), 1);
      ++probes;
      hits += !found.empty() && found[0].word == exact.word;
      ratio += found.empty() || exact.distance <= 0 ? 1.0 : found[0].distance / exact.distance;
    }
  size_t i = 0;
  const cv::Mat& first = data->probe.front();
  for (auto _ : state) benchmark::DoNotOptimize(dict.Nearest(first.ptr<float>(static_cast<int>(i++ % first.rows)), 3));
  state.counters["words"] = dict.size();
  state.counters["forests"] = dict.num_forests();
  state.counters["recall_at_1"] = static_cast<double>(hits) / std::max<int64_t>(1, probes);
  state.counters["distance_ratio"] = ratio / std::max<int64_t>(1, probes);
  state.counters["probes"] = static_cast<double>(probes);
}
BENCHMARK(BM_DictionaryRecall)->Arg(48)->Arg(128)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMicrosecond)->Iterations(2000);

}  // namespace
}  // namespace macsi::appearance

BENCHMARK_MAIN();
