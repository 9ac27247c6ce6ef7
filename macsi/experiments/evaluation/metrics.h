#pragma once
/// Recognition metrics over labelled predictions: accuracy, per-label precision, recall and
/// f-measure (F1). A prediction of "" (no entity found, or unknown) counts as wrong for its image
/// and as no prediction for any label.

#include <map>
#include <string>
#include <vector>

namespace macsi::experiments {

struct LabelScores {
  int true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision() const { return Ratio(true_positives, true_positives + false_positives); }
  double recall() const { return Ratio(true_positives, true_positives + false_negatives); }
  double f_measure() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }

 private:
  static double Ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }
};

struct RecognitionScores {
  int correct = 0;
  int total = 0;
  std::map<std::string, LabelScores> per_label;  ///< every label that occurs in truth
  double accuracy() const { return total > 0 ? static_cast<double>(correct) / total : 0.0; }
  double macro_f_measure() const;
};

/// truth[i] and predicted[i] are the labels of image i.
RecognitionScores Score(const std::vector<std::string>& truth, const std::vector<std::string>& predicted);

}  // namespace macsi::experiments
