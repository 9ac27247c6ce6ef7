#include "macsi/experiments/evaluation/metrics.h"

#include "macsi/common/error.h"

namespace macsi::experiments {

double RecognitionScores::macro_f_measure() const {
  if (per_label.empty()) return 0;
  double s = 0;
  for (const auto& [label, sc] : per_label) s += sc.f_measure();
  return s / per_label.size();
}

RecognitionScores Score(const std::vector<std::string>& truth, const std::vector<std::string>& predicted) {
  MACSI_CHECK(truth.size() == predicted.size());
  RecognitionScores s;
  s.total = static_cast<int>(truth.size());
  for (const auto& t : truth) s.per_label[t];
  for (size_t i = 0; i < truth.size(); ++i) {
    if (predicted[i] == truth[i]) {
      ++s.correct;
      ++s.per_label[truth[i]].true_positives;
    } else {
      ++s.per_label[truth[i]].false_negatives;
      auto it = s.per_label.find(predicted[i]);
      if (!predicted[i].empty() && it != s.per_label.end()) ++it->second.false_positives;
    }
  }
  return s;
}

}  // namespace macsi::experiments
