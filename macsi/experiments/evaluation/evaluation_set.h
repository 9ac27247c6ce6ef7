#pragma once
/// The evaluation database of experiment III-B as the evaluation uses it: each whole RGB-D image
/// goes through the normal still-scene perception once (the features of its object are cached;
/// they do not depend on the learned model), then every evaluation recognises the cached features
/// with the current model. The prediction for an image is the top-1 label of its object entity;
/// no entity or "unknown" counts as wrong. Only evaluation reads labels.json.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "macsi/experiments/evaluation/metrics.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/perception/appearance/appearance_model.h"

namespace macsi::experiments {

struct EvaluationResult {
  std::vector<std::string> truth;      ///< per image
  std::vector<std::string> predicted;  ///< per image, "" when nothing was recognised
  RecognitionScores scores;
  /// Per image, the label of the best entity even when the best view's likelihood is below the
  /// recogniser's unknown threshold, so the prediction without that threshold ("" when no
  /// entity or no view), and the best view's likelihood (0 then): tells an image taken for
  /// another object from one seen too weakly.
  std::vector<std::string> closest;
  std::vector<double> likelihood;
  int closed_set_correct = 0;  ///< images whose closest label is the true one (>= scores.correct)
};

class EvaluationSet {
 public:
  /// Loads DIR (see macsi/caregiver/evaluation_database.h for the layout) and perceives every
  /// image; home_hands are the robot's hand positions at rest (robot frame) when the database was
  /// recorded. Throws macsi::Error naming the file on a missing or corrupt database.
  EvaluationSet(const std::filesystem::path& dir, const appearance::AppearanceModel& feature_extractor,
                const StillSceneConfig& config, const std::vector<Vec3>& home_hands);

  /// Recognises every image with the current model (const: the model is not changed).
  EvaluationResult Evaluate(const appearance::AppearanceModel& model) const;

  int size() const { return static_cast<int>(labels_.size()); }
  /// Images in which perception found no object entity.
  int images_without_object() const { return without_object_; }
  const std::vector<std::string>& labels() const { return labels_; }

 private:
  std::vector<std::string> labels_;
  std::vector<std::optional<appearance::LowLevelFeatures>> features_;
  int without_object_ = 0;
};

/// An evaluation as the experiments log it: {"correct", "total", "f_measure": {label: F1} for
/// every label of `labels`, "predicted": [per image], "closed_set_correct", "closest": [per
/// image], "likelihood": [per image]}.
nlohmann::json EvaluationJson(const EvaluationResult& result, const std::vector<std::string>& labels);

}  // namespace macsi::experiments
