#include "macsi/experiments/evaluation/evaluation_set.h"

#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

namespace macsi::experiments {

namespace fs = std::filesystem;

EvaluationSet::EvaluationSet(const fs::path& dir, const appearance::AppearanceModel& extractor,
                             const StillSceneConfig& config, const std::vector<Vec3>& home_hands) {
  const fs::path labels_file = dir / "labels.json";
  if (!fs::exists(labels_file))
    Fail("evaluation database ", dir.string(), ": no labels.json (missing or interrupted recording)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFile(labels_file));
  } catch (const nlohmann::json::exception& e) {
    Fail(labels_file.string(), ": not valid JSON: ", e.what());
  }
  if (!j.contains("images") || !j["images"].is_array()) Fail(labels_file.string(), ": expected {\"images\": [...]}");
  for (const auto& item : j["images"]) {
    if (!item.contains("image") || !item.contains("object"))
      Fail(labels_file.string(), ": every entry needs \"image\" and \"object\"");
    const std::string name = item["image"].get<std::string>();
    const RgbdFrame frame = ReadRgbdFrame(dir / name);
    if (!frame.has_depth()) Fail("evaluation database ", (dir / name).string(), ": no depth.png");
    const StillScene scene = ObserveStillScene(frame, nullptr, home_hands, config);
    labels_.push_back(item["object"].get<std::string>());
    if (const ObjectCandidate* o = scene.largest()) {
      features_.push_back(extractor.Extract(AppearanceInputOf(frame, *o)));
    } else {
      features_.push_back(std::nullopt);
      ++without_object_;
    }
  }
  if (labels_.empty()) Fail("evaluation database ", dir.string(), ": no images");
}

EvaluationResult EvaluationSet::Evaluate(const appearance::AppearanceModel& model) const {
  EvaluationResult r;
  r.truth = labels_;
  r.predicted.resize(labels_.size());
  r.closest.resize(labels_.size());
  r.likelihood.assign(labels_.size(), 0.0);
  for (size_t i = 0; i < labels_.size(); ++i) {
    if (!features_[i]) continue;
    const appearance::Recognition rec = model.Recognize(*features_[i]);
    r.predicted[i] = rec.BestLabel();
    if (!rec.entities.empty()) r.closest[i] = rec.entities[0].label;
    r.likelihood[i] = rec.BestLikelihood();
    if (!r.closest[i].empty() && r.closest[i] == labels_[i]) ++r.closed_set_correct;
  }
  r.scores = Score(r.truth, r.predicted);
  return r;
}

nlohmann::json EvaluationJson(const EvaluationResult& r, const std::vector<std::string>& labels) {
  nlohmann::json f = nlohmann::json::object();
  for (const auto& l : labels) {
    auto it = r.scores.per_label.find(l);
    f[l] = it == r.scores.per_label.end() ? 0.0 : it->second.f_measure();
  }
  return {{"correct", r.scores.correct}, {"total", r.scores.total}, {"f_measure", f}, {"predicted", r.predicted},
          {"closed_set_correct", r.closed_set_correct}, {"closest", r.closest}, {"likelihood", r.likelihood}};
}

}  // namespace macsi::experiments
