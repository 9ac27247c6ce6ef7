#include "macsi/perception/appearance/appearance_model.h"

#include <algorithm>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

namespace macsi::appearance {

namespace {

constexpr char kMagic[8] = {'M', 'A', 'C', 'S', 'I', 'A', 'P', 'M'};
constexpr uint32_t kFormatVersion = 1;

uint64_t Fnv1a(std::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Sparse counts from (word, weight) contributions: sorted by word, repeats summed.
SparseCounts ToSparse(SparseCounts contributions) {
  std::sort(contributions.begin(), contributions.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  SparseCounts out;
  for (const auto& [word, w] : contributions) {
    if (!out.empty() && out.back().first == word) out.back().second += w;
    else out.push_back({word, w});
  }
  return out;
}

// The mid-feature occurrences come in runs that share kind and members (one geometric instance,
// several word combinations with soft assignment): calls f(begin, end) for each run.
template <typename F>
void ForEachInstance(const std::vector<MidFeature>& mids, F&& f) {
  size_t b = 0;
  while (b < mids.size()) {
    size_t e = b + 1;
    while (e < mids.size() && mids[e].kind == mids[b].kind && mids[e].members == mids[b].members) ++e;
    f(b, e);
    b = e;
  }
}

// Scoring channel of a kind of mid-feature.
int Channel(MidFeatureKind kind) {
  switch (kind) {
    case MidFeatureKind::kKeypointPair:
    case MidFeatureKind::kKeypointTriple:
      return 0;
    case MidFeatureKind::kKeypointColour:
      return 1;
    case MidFeatureKind::kColourPair:
    case MidFeatureKind::kColourTriple:
      return 2;
  }
  return 0;
}


}  // namespace

std::vector<float> ScoringChannelWeights(const RecognitionConfig& rc) {
  return {static_cast<float>(rc.keypoint_weight), static_cast<float>(rc.keypoint_colour_weight),
          static_cast<float>(rc.colour_weight)};
}

AppearanceModel::AppearanceModel(AppearanceConfig config)
    : config_((config.Validate(), config)),
      keypoint_words_(DescriptorDim(config_.keypoints.type),
                      config_.keypoints.type == KeypointType::kOrb
                          ? std::sqrt(config_.dictionary.orb_word_radius)
                          : config_.dictionary.sift_word_radius,
                      config_.dictionary, Rng::Stream(config_.seed, "keypoint_words").NextU64()),
      colour_words_(3, config_.dictionary.colour_word_radius, config_.dictionary,
                    Rng::Stream(config_.seed, "colour_words").NextU64()),
      index_(ScoringChannelWeights(config_.recognition), config_.recognition.sqrt_counts) {}

LowLevelFeatures AppearanceModel::Extract(const AppearanceInput& input) const {
  return ExtractLowLevelFeatures(input, config_);
}

LowLevelFeatures AppearanceModel::ExtractWhole(const AppearanceInput& input) const {
  AppearanceConfig c = config_;
  c.crop.size_px = static_cast<int>(std::lround(c.crop.size_px * c.recognition.connected_crop_scale));
  return ExtractLowLevelFeatures(input, c);
}

FeatureWords AppearanceModel::QueryWords(const LowLevelFeatures& f) const {
  const RecognitionConfig& rc = config_.recognition;
  FeatureWords w;
  auto pick = [&](const IncrementalDictionary& dict, const float* d, std::vector<uint32_t>* out) {
    const std::vector<WordMatch> m = dict.Nearest(d, rc.query_words);
    if (m.empty()) return;
    const double limit = std::min(dict.radius() * rc.query_radius_factor, m[0].distance * rc.query_word_slack);
    for (const WordMatch& wm : m)
      if (wm.distance <= limit) out->push_back(wm.word);
  };
  w.keypoint.resize(f.keypoints.size());
  if (f.descriptors.cols == keypoint_words_.dim())
    for (int i = 0; i < f.descriptors.rows; ++i) pick(keypoint_words_, f.descriptors.ptr<float>(i), &w.keypoint[i]);
  w.superpixel.resize(f.superpixels.size());
  for (size_t s = 0; s < f.superpixels.size(); ++s)
    pick(colour_words_, &f.superpixels[s].lab[0], &w.superpixel[s]);
  return w;
}

AppearanceModel::Query AppearanceModel::PrepareQuery(const LowLevelFeatures& f) const {
  Query q;
  q.mids = ComputeMidFeatures(f, QueryWords(f), config_.mid);
  q.mid_words.assign(q.mids.size(), -1);
  SparseCounts acc;
  acc.reserve(q.mids.size());
  ForEachInstance(q.mids, [&](size_t b, size_t e) {
    int known = 0;
    for (size_t i = b; i < e; ++i) {
      const int64_t id = mid_ids_.Find(q.mids[i].key);
      if (id < 0) continue;
      q.mid_words[i] = id;
      ++known;
    }
    if (known == 0) {
      const size_t c = static_cast<size_t>(Channel(q.mids[b].kind));
      if (q.index.unknown.size() <= c) q.index.unknown.resize(c + 1, 0.f);
      q.index.unknown[c] += 1.f;
      return;
    }
    const float share = config_.recognition.split_soft_votes ? 1.f / known : 1.f;
    for (size_t i = b; i < e; ++i)
      if (q.mid_words[i] >= 0) acc.push_back({static_cast<uint32_t>(q.mid_words[i]), share * q.mids[i].weight});
  });
  q.index.counts = ToSparse(std::move(acc));
  return q;
}

IndexQuery AppearanceModel::Describe(const LowLevelFeatures& features) const {
  return PrepareQuery(features).index;
}

Recognition AppearanceModel::Recognize(const AppearanceInput& input) const {
  return Recognize(Extract(input));
}

Recognition AppearanceModel::Recognize(const LowLevelFeatures& features) const {
  return RecognizeFiltered(features, nullptr);
}

Recognition AppearanceModel::RecognizeLabel(const AppearanceInput& input, std::string_view label) const {
  return RecognizeLabel(Extract(input), label);
}

Recognition AppearanceModel::RecognizeLabel(const LowLevelFeatures& features, std::string_view label) const {
  const int64_t e = FindEntity(label);
  if (e < 0) {
    Recognition none;
    none.keypoints = static_cast<int>(features.keypoints.size());
    none.superpixels = static_cast<int>(features.superpixels.size());
    return none;
  }
  return RecognizeFiltered(features, [&](uint32_t v) { return views_[v].entity == static_cast<uint32_t>(e); });
}

Recognition AppearanceModel::RecognizeFiltered(const LowLevelFeatures& f,
                                               const std::function<bool(uint32_t)>& filter) const {
  Recognition r;
  r.keypoints = static_cast<int>(f.keypoints.size());
  r.superpixels = static_cast<int>(f.superpixels.size());
  const Query q = PrepareQuery(f);
  r.mid_features = static_cast<int>(q.mids.size());
  r.known_mid_features = static_cast<int>(std::count_if(q.mid_words.begin(), q.mid_words.end(),
                                                        [](int64_t w) { return w >= 0; }));
  const int max_results = config_.recognition.max_results;
  // more candidates than returned views, so that the entity ranking sees several per entity
  const std::vector<ViewScore> scores = index_.Query(q.index, std::max(50, max_results), filter);
  // entity likelihood: the entity is seen when either of its two best-matching views is (a
  // query between two learned poses resembles both), 1 - (1 - p1)(1 - p2)
  std::vector<int> entity_slot(entities_.size(), -1), entity_hits(entities_.size(), 0);
  double evidence = 0.0;
  for (const ViewScore& s : scores) evidence += s.score;
  for (const ViewScore& s : scores) {
    const ViewRecord& v = views_[s.view];
    const EntityRecord& e = entities_[v.entity];
    if (static_cast<int>(r.views.size()) < max_results)
      r.views.push_back({s.view, v.entity, e.label, s.score, evidence > 0.0 ? s.score / evidence : 0.0,
                         EntityViews(v.entity)});
    if (entity_slot[v.entity] < 0) {
      entity_slot[v.entity] = static_cast<int>(r.entities.size());
      r.entities.push_back({v.entity, e.label, s.score, EntityViews(v.entity)});
    } else if (entity_hits[v.entity] == 1) {
      double& p = r.entities[entity_slot[v.entity]].likelihood;
      p = 1.0 - (1.0 - p) * (1.0 - s.score);
    }
    ++entity_hits[v.entity];
  }
  std::stable_sort(r.entities.begin(), r.entities.end(),
                   [](const EntityMatch& a, const EntityMatch& b) { return a.likelihood > b.likelihood; });
  r.unknown = r.views.empty() || r.views[0].likelihood < config_.recognition.unknown_likelihood;
  return r;
}

LearnOutcome AppearanceModel::Learn(const AppearanceInput& input, std::string_view label) {
  const LowLevelFeatures f = Extract(input);
  static const cv::Point2d kPhases[3] = {{0.5, 0}, {0, 0.5}, {0.5, 0.5}};
  std::vector<LowLevelFeatures> resampled;
  const CropConfig& c = config_.crop;
  for (int k = 0; k < c.learn_phase_shifts; ++k) resampled.push_back(ExtractLowLevelFeatures(input, config_, {kPhases[k]}));
  if (c.learn_turns_deg > 0)
    for (int k = 1; k <= c.learn_turn_steps; ++k)
      for (double sign : {-1.0, 1.0})
        resampled.push_back(ExtractLowLevelFeatures(input, config_, {{0, 0}, sign * k * c.learn_turns_deg}));
  return LearnFeatures(f, resampled, label);
}

LearnOutcome AppearanceModel::Learn(const LowLevelFeatures& f, std::string_view label) {
  return LearnFeatures(f, {}, label);
}

LearnOutcome AppearanceModel::LearnFeatures(const LowLevelFeatures& f, const std::vector<LowLevelFeatures>& resampled,
                                            std::string_view label) {
  LearnOutcome out;
  out.features = f.num_features();
  if (f.descriptors.rows > 0 && f.descriptors.cols != keypoint_words_.dim())
    Fail("appearance learning: descriptors of length ", f.descriptors.cols, " but the model uses ",
         KeypointTypeName(config_.keypoints.type), " (", keypoint_words_.dim(), ")");
  {
    // features too sparse to make any mid-feature: leave the model untouched
    FeatureWords any;
    any.keypoint.assign(f.keypoints.size(), {0});
    any.superpixel.assign(f.superpixels.size(), {0});
    if (ComputeMidFeatures(f, any, config_.mid).empty()) return out;
  }

  // which view to update, decided with the words known before learning
  const double threshold = config_.recognition.new_view_likelihood;
  int64_t entity = label.empty() ? -1 : FindEntity(label);
  int64_t target_view = -1;
  if (entity >= 0) {
    const uint32_t e = static_cast<uint32_t>(entity);
    const Recognition own = RecognizeFiltered(f, [&](uint32_t v) { return views_[v].entity == e; });
    if (!own.views.empty()) {
      out.likelihood = own.views[0].likelihood;
      if (own.views[0].likelihood >= threshold) target_view = own.views[0].view;
    }
  } else if (label.empty()) {
    const Recognition r = Recognize(f);
    if (!r.unknown && r.views[0].likelihood >= config_.recognition.same_entity_likelihood) {
      entity = r.views[0].entity;
      out.likelihood = r.views[0].likelihood;
      if (r.views[0].likelihood >= threshold) target_view = r.views[0].view;
    }
  }

  // quantise with word creation: the crop, then its other samplings into the same counts
  SparseCounts acc;
  auto quantise = [&](const LowLevelFeatures& g) {
    FeatureWords words;
    words.keypoint.resize(g.keypoints.size());
    for (int i = 0; i < g.descriptors.rows; ++i) {
      bool created = false;
      words.keypoint[i] = {keypoint_words_.Learn(g.descriptors.ptr<float>(i), &created)};
      out.new_keypoint_words += created;
    }
    words.superpixel.resize(g.superpixels.size());
    for (size_t s = 0; s < g.superpixels.size(); ++s) {
      bool created = false;
      words.superpixel[s] = {colour_words_.Learn(&g.superpixels[s].lab[0], &created)};
      out.new_colour_words += created;
    }
    for (const MidFeature& m : ComputeMidFeatures(g, words, config_.mid)) {
      const auto [id, inserted] = mid_ids_.Insert(m.key);
      if (inserted) {
        mid_kinds_.push_back(static_cast<uint8_t>(m.kind));
        index_.SetWordChannel(id, Channel(m.kind));
        ++out.new_mid_words;
      }
      acc.push_back({id, m.weight});
    }
  };
  quantise(f);
  MACSI_CHECK(!acc.empty());
  for (const LowLevelFeatures& g : resampled) quantise(g);

  if (entity < 0) {
    entity = static_cast<int64_t>(entities_.size());
    EntityRecord rec;
    rec.label = label;
    if (label.empty()) {
      rec.label = "entity_" + std::to_string(entity);
      while (FindEntity(rec.label) >= 0) rec.label += "'";  // a caregiver's label took the name
    }
    rec.alive = true;
    entities_.push_back(std::move(rec));
    out.new_entity = true;
  }
  const uint32_t e = static_cast<uint32_t>(entity);
  const SparseCounts counts = ToSparse(std::move(acc));
  uint32_t view;
  if (target_view >= 0) {
    view = static_cast<uint32_t>(target_view);
    index_.Accumulate(view, counts);
  } else {
    view = static_cast<uint32_t>(views_.size());
    views_.push_back({e, 0, true});
    index_.AddView(view, counts);
    out.new_view = true;
  }
  views_[view].observations += 1;
  auto& vc = entities_[e].view_counts;
  auto it = std::find_if(vc.begin(), vc.end(), [&](const auto& p) { return p.first == view; });
  if (it == vc.end()) vc.push_back({view, 1});
  else it->second += 1;
  index_.Refresh();

  out.learned = true;
  out.view = view;
  out.entity = e;
  out.label = entities_[e].label;
  return out;
}

void AppearanceModel::KeypointEvidence(const LowLevelFeatures& f, const Query& q, uint32_t entity,
                                       std::vector<int>* total, std::vector<int>* explained) const {
  total->assign(f.keypoints.size(), 0);
  explained->assign(f.keypoints.size(), 0);
  const auto& vc = entities_[entity].view_counts;
  const int nk = static_cast<int>(f.keypoints.size());
  ForEachInstance(q.mids, [&](size_t b, size_t e) {
    const MidFeatureKind kind = q.mids[b].kind;
    if (kind != MidFeatureKind::kKeypointPair && kind != MidFeatureKind::kKeypointTriple &&
        kind != MidFeatureKind::kKeypointColour)
      return;
    bool hit = false;
    for (size_t i = b; i < e && !hit; ++i) {
      if (q.mid_words[i] < 0) continue;
      for (const auto& [view, count] : vc)
        if (index_.ViewHasWord(view, static_cast<uint32_t>(q.mid_words[i]))) {
          hit = true;
          break;
        }
    }
    for (int32_t m : q.mids[b].members) {
      if (m < 0 || m >= nk) continue;
      ++(*total)[m];
      if (hit) ++(*explained)[m];
    }
  });
}

namespace {

// Splits region among parts by the nearest seed keypoint (a Voronoi partition of the region's
// pixels); keypoint_part is -1 for keypoints that are no seed. Returns one mask per part.
std::vector<cv::Mat> SplitRegion(const cv::Mat& region, const LowLevelFeatures& f,
                                 const std::vector<int>& keypoint_part, int parts) {
  cv::Mat src(region.size(), CV_8UC1, cv::Scalar(255));
  std::vector<cv::Point> seeds;
  std::vector<int> seed_part;
  for (size_t i = 0; i < f.keypoints.size(); ++i) {
    if (keypoint_part[i] < 0) continue;
    const cv::Point p(std::clamp(static_cast<int>(std::lround(f.keypoints[i].x)), 0, region.cols - 1),
                      std::clamp(static_cast<int>(std::lround(f.keypoints[i].y)), 0, region.rows - 1));
    src.at<uint8_t>(p) = 0;
    seeds.push_back(p);
    seed_part.push_back(keypoint_part[i]);
  }
  std::vector<cv::Mat> masks(parts);
  for (cv::Mat& m : masks) m = cv::Mat(region.size(), CV_8UC1, cv::Scalar(0));
  if (seeds.empty()) return masks;
  cv::Mat dist, labels;
  cv::distanceTransform(src, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  // each seed pixel carries its own label; map labels to parts (the first seed on a pixel wins)
  double max_label = 0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  std::vector<int> part_of_label(static_cast<size_t>(max_label) + 1, -1);
  for (size_t s = 0; s < seeds.size(); ++s) {
    int& slot = part_of_label[labels.at<int>(seeds[s])];
    if (slot < 0) slot = seed_part[s];
  }
  for (int y = 0; y < region.rows; ++y) {
    const uint8_t* r = region.ptr<uint8_t>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (!r[x]) continue;
      const int part = part_of_label[l[x]];
      if (part >= 0) masks[part].at<uint8_t>(y, x) = 255;
    }
  }
  return masks;
}

cv::Mat UnionMask(const ConnectedInput& in) {
  if (in.region_mask.empty()) Fail("connected input: the region mask is empty");
  if (in.region_mask.type() != CV_8UC1 || in.region_mask.size() != in.bgr.size())
    Fail("connected input: region mask must be CV_8UC1 of the image size");
  cv::Mat region = in.region_mask != 0;
  if (!in.hand_mask.empty()) {
    if (in.hand_mask.size() != region.size() || in.hand_mask.type() != CV_8UC1)
      Fail("connected input: hand mask must be CV_8UC1 of the region mask's size");
    region |= (in.hand_mask != 0);
  }
  return region;
}

// The region without the hand: the hand mask grown by a few pixels is removed, so that
// keypoints straddling the boundary go neither way.
cv::Mat WithoutHand(const cv::Mat& region, const cv::Mat& hand, int grow_px) {
  cv::Mat grown = hand != 0;
  if (grow_px > 0)
    cv::dilate(grown, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow_px + 1, 2 * grow_px + 1)));
  return region & ~grown;
}

}  // namespace

ConnectedRecognition AppearanceModel::RecognizeConnected(const ConnectedInput& in) const {
  ConnectedRecognition out;
  const cv::Mat region = UnionMask(in);
  auto add_part = [&](const cv::Mat& mask, bool hand) {
    if (cv::countNonZero(mask) == 0) return;
    const LowLevelFeatures part = Extract({in.bgr, mask, in.depth});
    if (part.num_features() == 0) return;
    RegionPart p;
    p.hand = hand;
    p.keypoints = static_cast<int>(part.keypoints.size());
    p.superpixels = static_cast<int>(part.superpixels.size());
    p.recognition = Recognize(part);
    out.parts.push_back(std::move(p));
  };

  if (!in.hand_mask.empty()) {
    add_part(WithoutHand(region, in.hand_mask, 2), false);
    add_part(region & (in.hand_mask != 0), true);
    return out;
  }

  // explain away: recognise, take the keypoints the best entity's views explain as its seeds,
  // recognise what is left among the other entities, and so on; then split the region between
  // the entities by nearest seed and recognise each part on its own crop
  const LowLevelFeatures f = ExtractWhole({in.bgr, region, in.depth});
  const Query q = PrepareQuery(f);
  const RecognitionConfig& rc = config_.recognition;
  std::vector<int> part_of(f.keypoints.size(), -1);
  std::vector<uint32_t> found;
  for (int part = 0; part < rc.max_parts; ++part) {
    std::vector<bool> free_kp(f.keypoints.size()), all_sp(f.superpixels.size(), true);
    int free = 0;
    for (size_t i = 0; i < part_of.size(); ++i) free += (free_kp[i] = part_of[i] < 0);
    if (part > 0 && free + static_cast<int>(f.superpixels.size()) < rc.min_part_features) break;
    const Recognition r = RecognizeFiltered(SelectFeatures(f, free_kp, all_sp), [&](uint32_t v) {
      return std::find(found.begin(), found.end(), views_[v].entity) == found.end();
    });
    if (r.unknown) break;
    const uint32_t entity = r.views[0].entity;
    std::vector<int> total, explained;
    KeypointEvidence(f, q, entity, &total, &explained);
    int seeds = 0;
    for (size_t i = 0; i < part_of.size(); ++i) seeds += part_of[i] < 0 && explained[i] > 0;
    if (part > 0 && seeds < rc.min_part_seeds) break;
    for (size_t i = 0; i < part_of.size(); ++i)
      if (part_of[i] < 0 && explained[i] > 0) part_of[i] = part;
    found.push_back(entity);
  }
  if (found.size() <= 1) {
    add_part(region, false);
    return out;
  }
  for (const cv::Mat& mask : SplitRegion(region, f, part_of, static_cast<int>(found.size()))) add_part(mask, false);
  return out;
}

ConnectedLearnOutcome AppearanceModel::LearnConnected(const ConnectedInput& in, std::string_view object_label,
                                                      std::string_view hand_label, bool learn_hand) {
  if (object_label.empty()) Fail("connected learning: the object needs a label");
  ConnectedLearnOutcome out;
  const cv::Mat region = UnionMask(in);
  const int64_t hand_entity = hand_label.empty() ? -1 : FindEntity(hand_label);
  cv::Mat object_mask, hand_mask;
  if (!in.hand_mask.empty()) {
    object_mask = WithoutHand(region, in.hand_mask, 2);
    hand_mask = region & (in.hand_mask != 0);
  } else if (hand_entity >= 0) {
    // no mask: the hand's seeds are the keypoints its views explain; the object's are those its
    // own views explain when it is known, else every keypoint the hand explains nothing of
    const LowLevelFeatures f = ExtractWhole({in.bgr, region, in.depth});
    const Query q = PrepareQuery(f);
    std::vector<int> total, hand_ev, obj_ev;
    KeypointEvidence(f, q, static_cast<uint32_t>(hand_entity), &total, &hand_ev);
    const int64_t object_entity = FindEntity(object_label);
    if (object_entity >= 0) KeypointEvidence(f, q, static_cast<uint32_t>(object_entity), &total, &obj_ev);
    std::vector<int> part_of(f.keypoints.size(), -1);
    for (size_t i = 0; i < part_of.size(); ++i) {
      if (hand_ev[i] > 0 && (obj_ev.empty() || hand_ev[i] > obj_ev[i])) part_of[i] = 1;
      else if (obj_ev.empty() ? total[i] > 0 && hand_ev[i] == 0 : obj_ev[i] > 0) part_of[i] = 0;
    }
    const std::vector<cv::Mat> masks = SplitRegion(region, f, part_of, 2);
    const bool any_hand = std::count(part_of.begin(), part_of.end(), 1) >= config_.recognition.min_part_seeds;
    object_mask = any_hand ? masks[0] : region;
    hand_mask = any_hand ? masks[1] : cv::Mat(region.size(), CV_8UC1, cv::Scalar(0));
  } else {
    object_mask = region;
    hand_mask = cv::Mat(region.size(), CV_8UC1, cv::Scalar(0));
  }

  LowLevelFeatures object = Extract({in.bgr, object_mask, in.depth});
  if (hand_entity >= 0 && !object.keypoints.empty()) {
    // what the hand's views still explain in the object's part (a loose mask) stays out
    std::vector<int> total, ev;
    KeypointEvidence(object, PrepareQuery(object), static_cast<uint32_t>(hand_entity), &total, &ev);
    std::vector<bool> keep_kp(object.keypoints.size()), keep_sp(object.superpixels.size(), true);
    for (size_t i = 0; i < keep_kp.size(); ++i) keep_kp[i] = !(total[i] > 0 && 2 * ev[i] > total[i]);
    object = SelectFeatures(object, keep_kp, keep_sp);
  }
  out.object_features = object.num_features();
  out.object = Learn(object, object_label);
  if (cv::countNonZero(hand_mask) > 0) {
    const LowLevelFeatures hand = Extract({in.bgr, hand_mask, in.depth});
    out.hand_features = hand.num_features();
    if (learn_hand && !hand_label.empty() && hand.num_features() > 0) {
      out.hand = Learn(hand, hand_label);
      out.hand_learned = out.hand.learned;
    }
  }
  return out;
}

int64_t AppearanceModel::FindEntity(std::string_view label) const {
  for (size_t e = 0; e < entities_.size(); ++e)
    if (entities_[e].alive && entities_[e].label == label) return static_cast<int64_t>(e);
  return -1;
}

int AppearanceModel::EntityViews(uint32_t entity) const {
  return static_cast<int>(entities_[entity].view_counts.size());
}

bool AppearanceModel::Forget(std::string_view label) {
  const int64_t e = FindEntity(label);
  if (e < 0) return false;
  std::vector<uint32_t> drop;
  for (const auto& [view, count] : entities_[e].view_counts) {
    drop.push_back(view);
    views_[view] = ViewRecord{};
  }
  index_.RemoveViews(drop);
  index_.Refresh();
  entities_[e] = EntityRecord{};
  return true;
}

std::vector<std::string> AppearanceModel::Labels() const {
  std::vector<std::string> out;
  for (const EntityRecord& e : entities_)
    if (e.alive) out.push_back(e.label);
  std::sort(out.begin(), out.end());
  return out;
}

int AppearanceModel::ViewsOfLabel(std::string_view label) const {
  const int64_t e = FindEntity(label);
  return e < 0 ? 0 : EntityViews(static_cast<uint32_t>(e));
}

ModelStats AppearanceModel::Stats() const {
  ModelStats s;
  s.views = index_.num_views();
  s.entities = static_cast<int>(std::count_if(entities_.begin(), entities_.end(),
                                              [](const EntityRecord& e) { return e.alive; }));
  s.keypoint_words = keypoint_words_.size();
  s.colour_words = colour_words_.size();
  s.mid_words = static_cast<uint32_t>(mid_ids_.size());
  s.learned_keypoint_descriptors = keypoint_words_.learned_descriptors();
  s.learned_colours = colour_words_.learned_descriptors();
  s.postings = index_.num_postings();
  size_t entity_bytes = entities_.capacity() * sizeof(EntityRecord);
  for (const EntityRecord& e : entities_)
    entity_bytes += e.label.capacity() + e.view_counts.capacity() * sizeof(e.view_counts[0]);
  s.memory_bytes = keypoint_words_.MemoryBytes() + colour_words_.MemoryBytes() + index_.MemoryBytes() +
                   mid_ids_.MemoryBytes() + mid_kinds_.capacity() +
                   views_.capacity() * sizeof(ViewRecord) + entity_bytes;
  return s;
}

std::string AppearanceModel::Serialize() const {
  BinaryWriter p;
  p.PutString(AppearanceConfigToYaml(config_));
  keypoint_words_.Serialize(p);
  colour_words_.Serialize(p);
  p.PutVector(mid_ids_.keys());
  p.PutVector(mid_kinds_);
  const std::vector<SparseCounts> counts = index_.AllViewTf();
  p.Put<uint32_t>(static_cast<uint32_t>(views_.size()));
  for (size_t v = 0; v < views_.size(); ++v) {
    p.Put<uint8_t>(views_[v].alive ? 1 : 0);
    p.Put<uint32_t>(views_[v].entity);
    p.Put<uint32_t>(views_[v].observations);
    const SparseCounts empty;
    const SparseCounts& c = v < counts.size() ? counts[v] : empty;
    p.Put<uint32_t>(static_cast<uint32_t>(c.size()));
    for (const auto& [word, count] : c) {
      p.Put<uint32_t>(word);
      p.Put<float>(count);
    }
  }
  p.Put<uint32_t>(static_cast<uint32_t>(entities_.size()));
  for (const EntityRecord& e : entities_) {
    p.Put<uint8_t>(e.alive ? 1 : 0);
    p.PutString(e.label);
    p.Put<uint32_t>(static_cast<uint32_t>(e.view_counts.size()));
    for (const auto& [view, count] : e.view_counts) {
      p.Put<uint32_t>(view);
      p.Put<uint32_t>(count);
    }
  }

  BinaryWriter file;
  file.PutBytes(kMagic, sizeof(kMagic));
  file.Put<uint32_t>(kFormatVersion);
  file.Put<uint64_t>(p.bytes().size());
  file.Put<uint64_t>(Fnv1a(p.bytes()));
  file.PutBytes(p.bytes().data(), p.bytes().size());
  return std::move(file.bytes());
}

AppearanceModel AppearanceModel::Deserialize(std::string_view bytes, const std::string& context) {
  BinaryReader header(bytes, context);
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    Fail(context, ": not a macsi appearance model (bad magic number)");
  for (size_t i = 0; i < sizeof(kMagic); ++i) header.Get<char>("magic number");
  const uint32_t version = header.Get<uint32_t>("format version");
  if (version != kFormatVersion)
    Fail(context, ": appearance model format version ", version, " is not supported (this build reads ",
         kFormatVersion, ")");
  const uint64_t size = header.Get<uint64_t>("payload size");
  const uint64_t checksum = header.Get<uint64_t>("checksum");
  if (header.remaining() < size)
    Fail(context, ": truncated model: payload of ", size, " bytes but only ", header.remaining(),
         " present");
  if (header.remaining() > size)
    Fail(context, ": corrupt model: ", header.remaining() - size, " unexpected bytes after the payload");
  const std::string_view payload = bytes.substr(header.position(), size);
  if (Fnv1a(payload) != checksum) Fail(context, ": corrupt model: checksum mismatch");

  BinaryReader in(payload, context);
  const std::string yaml = in.GetString("config");
  YamlReader yr(LoadYamlString(yaml, context + " (stored config)"), context + " (stored config)");
  AppearanceModel m(ReadAppearanceConfig(yr));
  m.keypoint_words_ = IncrementalDictionary::Deserialize(
      in, m.keypoint_words_.radius(), m.config_.dictionary,
      Rng::Stream(m.config_.seed, "keypoint_words").NextU64());
  if (m.keypoint_words_.dim() != DescriptorDim(m.config_.keypoints.type))
    Fail(context, ": corrupt model: keypoint dictionary dimension ", m.keypoint_words_.dim());
  m.colour_words_ = IncrementalDictionary::Deserialize(in, m.colour_words_.radius(), m.config_.dictionary,
                                                       Rng::Stream(m.config_.seed, "colour_words").NextU64());
  if (m.colour_words_.dim() != 3) Fail(context, ": corrupt model: colour dictionary dimension");
  const std::vector<uint64_t> keys = in.GetVector<uint64_t>("mid-feature keys");
  m.mid_kinds_ = in.GetVector<uint8_t>("mid-feature kinds");
  if (m.mid_kinds_.size() != keys.size())
    Fail(context, ": corrupt model: ", m.mid_kinds_.size(), " mid-feature kinds for ", keys.size(), " keys");
  for (uint64_t key : keys)
    if (!m.mid_ids_.Insert(key).second) Fail(context, ": corrupt model: duplicate mid-feature key");
  for (size_t i = 0; i < m.mid_kinds_.size(); ++i) {
    const uint8_t k = m.mid_kinds_[i];
    if (k < 1 || k > 5) Fail(context, ": corrupt model: mid-feature kind ", int(k));
    m.index_.SetWordChannel(static_cast<uint32_t>(i), Channel(static_cast<MidFeatureKind>(k)));
  }

  const uint32_t num_views = in.Get<uint32_t>("view count");
  in.CheckAtMost(num_views, in.remaining(), "view count");
  m.views_.resize(num_views);
  std::vector<SparseCounts> counts(num_views);
  for (uint32_t v = 0; v < num_views; ++v) {
    ViewRecord& rec = m.views_[v];
    rec.alive = in.Get<uint8_t>("view flag") != 0;
    rec.entity = in.Get<uint32_t>("view entity");
    rec.observations = in.Get<uint32_t>("view observations");
    const uint32_t n = in.Get<uint32_t>("view size");
    in.CheckAtMost(n, in.remaining() / 8, "view size");
    counts[v].resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t word = in.Get<uint32_t>("view word");
      in.CheckIndex(word, m.mid_ids_.size(), "view word");
      counts[v][i] = {word, in.Get<float>("view term frequency")};
    }
  }
  const uint32_t num_entities = in.Get<uint32_t>("entity count");
  in.CheckAtMost(num_entities, in.remaining(), "entity count");
  m.entities_.resize(num_entities);
  for (EntityRecord& e : m.entities_) {
    e.alive = in.Get<uint8_t>("entity flag") != 0;
    e.label = in.GetString("entity label");
    const uint32_t n = in.Get<uint32_t>("entity view count");
    in.CheckAtMost(n, in.remaining() / 8, "entity view count");
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t view = in.Get<uint32_t>("entity view");
      in.CheckIndex(view, num_views, "entity view");
      e.view_counts.push_back({view, in.Get<uint32_t>("entity view observations")});
    }
  }
  if (in.remaining() != 0) Fail(context, ": corrupt model: ", in.remaining(), " bytes left over");
  for (uint32_t v = 0; v < num_views; ++v) {
    if (!m.views_[v].alive) continue;
    in.CheckIndex(m.views_[v].entity, num_entities, "view entity");
    m.index_.RestoreView(v, counts[v]);
  }
  m.index_.Refresh();
  return m;
}

void AppearanceModel::Save(const std::filesystem::path& path) const { WriteFileAtomic(path, Serialize()); }

AppearanceModel AppearanceModel::Load(const std::filesystem::path& path) {
  return Deserialize(ReadFile(path), path.string());
}

}  // namespace macsi::appearance
