#pragma once
/// Incremental appearance learning and recognition of entities (paper §II-D).
///
/// An AppearanceModel holds two incremental dictionaries of low-level words (keypoint
/// descriptors, superpixel colours), a dictionary of mid-feature words (pairs and triples of
/// low-level words with their quantised geometry), the views (occurrence counts of mid-feature
/// words) in a TF-IDF inverted index, and the entities (labelled multi-view models: how often
/// each of their views was observed).
///
/// Recognition is const: it quantises with the existing words only and never creates words or
/// views, so evaluating on held-out images cannot leak into the model. Learning is a separate
/// call; at *post* the experiment recognises first, then learns.
///
/// Typical use by the experiment (masks from perception/motion, labels from the caregiver):
///   AppearanceModel model(config);
///   Recognition r = model.Recognize({frame.bgr, entity_mask, frame.depth});
///   // r.views[0], r.views[1]: (label, likelihood, label_views) = (b1, p1, n1), (b2, p2, n2)
///   model.Learn({frame.bgr, entity_mask, frame.depth}, "bear");
///   model.LearnConnected({frame.bgr, region_mask, hand_mask, frame.depth}, "bear", "robot_hand");
///   model.Save("appearance.model");

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/perception/appearance/incremental_dictionary.h"
#include "macsi/perception/appearance/inverted_index.h"
#include "macsi/perception/appearance/key_table.h"
#include "macsi/perception/appearance/low_level_features.h"
#include "macsi/perception/appearance/mid_features.h"

namespace macsi::appearance {

/// One known view matching a query.
struct ViewMatch {
  uint32_t view = 0;         ///< view id (stable across save/load)
  uint32_t entity = 0;       ///< id of the entity the view belongs to
  std::string label;         ///< the entity's label b
  /// p in [0, 1]: TF-IDF cosine of query and view, averaged over the scoring channels (keypoint
  /// geometry, keypoint-colour, colour) with the recognition weights
  double likelihood = 0;
  /// The view's share of the evidence: its likelihood divided by the sum of the likelihoods of
  /// every candidate view the query scored (the 50 best, or max_results if more), in [0, 1]. A
  /// query that matches one view far better than the others gives it a probability near 1 even
  /// when the cosine itself is low (an object with few keypoints); two equally matching views
  /// share it.
  double probability = 0;
  int label_views = 0;       ///< n: the number of known views of that label
};

/// One known entity matching a query (entity recognition from its views).
struct EntityMatch {
  uint32_t entity = 0;
  std::string label;
  /// [0, 1]: 1 - (1 - p1)(1 - p2) over the likelihoods of the entity's two best-matching views
  /// (a view between two learned poses resembles both)
  double likelihood = 0;
  int views = 0;          ///< known views of the entity
};

/// The answer to a recognition query.
struct Recognition {
  std::vector<ViewMatch> views;       ///< best first; the top two feed the competence formula
  std::vector<EntityMatch> entities;  ///< best first (entity recognition from the views)
  bool unknown = true;  ///< nothing known matches (no view, or best view likelihood below threshold)
  int keypoints = 0;    ///< low-level features of the query
  int superpixels = 0;
  int mid_features = 0;        ///< mid-feature occurrences of the query
  int known_mid_features = 0;  ///< ... whose word is in the mid-feature dictionary

  /// The label of the best entity, or "" when unknown.
  std::string BestLabel() const { return unknown || entities.empty() ? std::string() : entities[0].label; }
  /// The likelihood of the best view (0 when there is none).
  double BestLikelihood() const { return views.empty() ? 0.0 : views[0].likelihood; }
};

/// What learning did.
struct LearnOutcome {
  bool learned = false; ///< false when the input had no usable feature (nothing was changed)
  uint32_t view = 0;    ///< the view created or updated
  uint32_t entity = 0;  ///< the entity it belongs to
  std::string label;    ///< the entity's label (generated for an unlabelled new entity)
  bool new_view = false;
  bool new_entity = false;
  double likelihood = 0;  ///< best likelihood of a view of that entity before learning
  int new_keypoint_words = 0;
  int new_colour_words = 0;
  int new_mid_words = 0;
  int features = 0;  ///< keypoints + superpixels used
};

/// A proto-object made of connected entities, e.g. an object held by a hand.
struct ConnectedInput {
  cv::Mat bgr;          ///< CV_8UC3 image (or CV_8UC1)
  cv::Mat region_mask;  ///< CV_8UC1, the whole proto-object (object and hand)
  cv::Mat hand_mask;    ///< CV_8UC1, the connected hand's pixels if known; may be empty
  cv::Mat depth;        ///< optional CV_32F depth, metres
};

/// One entity found inside a connected region by double-check recognition.
struct RegionPart {
  Recognition recognition;
  bool hand = false;  ///< the part is the hand mask's (only with a hand mask)
  int keypoints = 0;
  int superpixels = 0;
};

struct ConnectedRecognition {
  /// With a hand mask: the object part, then the hand part. Without one: one part per entity
  /// found, in the order they were found (a single part when the region is one entity).
  std::vector<RegionPart> parts;
};

struct ConnectedLearnOutcome {
  LearnOutcome object;   ///< learning of the object's part
  bool hand_learned = false;
  LearnOutcome hand;     ///< learning of the hand's part (when requested and possible)
  int object_features = 0;  ///< keypoints + superpixels given to the object
  int hand_features = 0;    ///< keypoints + superpixels attributed to the hand
};

/// Sizes of the model.
struct ModelStats {
  int views = 0;
  int entities = 0;
  uint32_t keypoint_words = 0;
  uint32_t colour_words = 0;
  uint32_t mid_words = 0;
  uint64_t learned_keypoint_descriptors = 0;  ///< descriptors ever passed to the keypoint dictionary
  uint64_t learned_colours = 0;
  size_t postings = 0;       ///< (mid-word, view) pairs in the inverted index
  size_t memory_bytes = 0;   ///< heap memory of the whole model, bytes
  /// keypoint words / keypoint descriptors learned: 1 would mean no quantisation at all.
  double keypoint_word_ratio() const {
    return learned_keypoint_descriptors ? double(keypoint_words) / learned_keypoint_descriptors : 0;
  }
};

/// The weights of the inverted index's scoring channels (keypoint, keypoint-colour, colour), in
/// that order.
std::vector<float> ScoringChannelWeights(const RecognitionConfig& config);

class AppearanceModel {
 public:
  /// Validates config (throws macsi::Error on an out-of-range field).
  explicit AppearanceModel(AppearanceConfig config = {});

  const AppearanceConfig& config() const { return config_; }

  /// Low-level features of the entity under input.mask (no model state involved).
  LowLevelFeatures Extract(const AppearanceInput& input) const;

  /// Ranked views and entities for an entity; never changes the model.
  Recognition Recognize(const AppearanceInput& input) const;
  Recognition Recognize(const LowLevelFeatures& features) const;

  /// Recognition among the views of one label only (e.g. to re-identify a tracked entity whose
  /// label is known); empty views when the label is unknown.
  Recognition RecognizeLabel(const AppearanceInput& input, std::string_view label) const;
  Recognition RecognizeLabel(const LowLevelFeatures& features, std::string_view label) const;

  /// Learns a view of the entity labelled label: the best view of that label is reinforced when
  /// its likelihood reaches recognition.new_view_likelihood, otherwise a new view is created;
  /// descriptors without a word within the radius become new words. An empty label learns
  /// without supervision: the view joins the best entity when its best view reaches
  /// recognition.same_entity_likelihood, else it starts a new entity named "entity_<id>".
  LearnOutcome Learn(const AppearanceInput& input, std::string_view label);
  LearnOutcome Learn(const LowLevelFeatures& features, std::string_view label);

  /// Double-check recognition of a region made of connected entities (e.g. an object held by a
  /// hand). With a hand mask, the region off the hand and the hand are recognised separately,
  /// each on its own normalised crop. Without one, the best entity is recognised, the keypoints
  /// its views explain become its seeds, the rest is recognised among the other entities, and so
  /// on (up to recognition.max_parts); the region is then split between the entities by nearest
  /// seed and each part is recognised on its own crop.
  ConnectedRecognition RecognizeConnected(const ConnectedInput& input) const;

  /// Updates object_label's model from a region where the object is connected to a hand (the
  /// robot's own actions): the hand mask, or without one the part of the region that hand_label's
  /// views explain (split by nearest seed), is kept out of the object's views, and so are the
  /// keypoints of the object's part that the hand's views mostly explain. Recognised views are
  /// reinforced and new views created as in Learn. With learn_hand and a non-empty hand_label,
  /// the hand's part also updates the hand's model.
  ConnectedLearnOutcome LearnConnected(const ConnectedInput& input, std::string_view object_label,
                                       std::string_view hand_label, bool learn_hand = false);

  /// Removes the entity labelled label and all its views; false when there is none. Low-level
  /// and mid-feature words stay (they are shared vocabulary); words no view uses any more stop
  /// mattering to recognition.
  bool Forget(std::string_view label);

  /// The mid-feature word counts a query made of these features would vote with (known words,
  /// and per scoring channel the mass of unknown mid-features).
  IndexQuery Describe(const LowLevelFeatures& features) const;
  /// The mid-feature word counts of every stored view, by view id (empty for forgotten views).
  std::vector<SparseCounts> ViewCounts() const { return index_.AllViewCounts(); }

  /// The inverted index of views (read-only, for measurements).
  const InvertedIndex& index() const { return index_; }

  /// Labels of the known entities, sorted.
  std::vector<std::string> Labels() const;
  /// Known views of the entity labelled label (0 if unknown label).
  int ViewsOfLabel(std::string_view label) const;
  ModelStats Stats() const;

  /// The versioned binary form of the whole model (config, dictionaries, views, entities).
  std::string Serialize() const;
  /// Reads Serialize's output; context names the source in error messages. Throws macsi::Error
  /// on a wrong magic number, an unsupported version, truncation or a checksum mismatch.
  static AppearanceModel Deserialize(std::string_view bytes, const std::string& context);
  /// Atomic save: an interrupted save leaves the previous file intact.
  void Save(const std::filesystem::path& path) const;
  static AppearanceModel Load(const std::filesystem::path& path);

 private:
  struct ViewRecord {
    uint32_t entity = 0;
    uint32_t observations = 0;  ///< times the view was learned (created or reinforced)
    bool alive = false;
  };
  struct EntityRecord {
    std::string label;
    std::vector<std::pair<uint32_t, uint32_t>> view_counts;  ///< (view, observations)
    bool alive = false;
  };
  /// A query prepared from features: its mid-features, their words and the sparse counts.
  struct Query {
    std::vector<MidFeature> mids;
    std::vector<int64_t> mid_words;  ///< per mid-feature occurrence, -1 when unknown
    IndexQuery index;
  };

  /// Features of a region holding several connected entities (larger crop).
  LowLevelFeatures ExtractWhole(const AppearanceInput& input) const;
  /// Learn, with the features of other samplings of the same crop added to the view that f
  /// chooses (crop.learn_phase_shifts, learn_turns_deg).
  LearnOutcome LearnFeatures(const LowLevelFeatures& f, const std::vector<LowLevelFeatures>& resampled,
                             std::string_view label);
  FeatureWords QueryWords(const LowLevelFeatures& f) const;
  Query PrepareQuery(const LowLevelFeatures& f) const;
  Recognition RecognizeFiltered(const LowLevelFeatures& f,
                                const std::function<bool(uint32_t)>& view_filter) const;
  /// Per keypoint: the keypoint mid-features (pairs, triples, keypoint-colour) it is part of,
  /// and how many of them occur in a view of entity.
  void KeypointEvidence(const LowLevelFeatures& f, const Query& q, uint32_t entity, std::vector<int>* total,
                        std::vector<int>* explained) const;
  int64_t FindEntity(std::string_view label) const;
  int EntityViews(uint32_t entity) const;

  AppearanceConfig config_;
  IncrementalDictionary keypoint_words_;
  IncrementalDictionary colour_words_;
  KeyTable mid_ids_;                ///< mid-feature key <-> mid word
  std::vector<uint8_t> mid_kinds_;  ///< mid word -> MidFeatureKind
  InvertedIndex index_;
  std::vector<ViewRecord> views_;      ///< by view id
  std::vector<EntityRecord> entities_; ///< by entity id
};

}  // namespace macsi::appearance
