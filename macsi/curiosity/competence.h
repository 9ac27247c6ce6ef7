#pragma once
/// Competence of the recogniser at telling the manipulated object from the others (the paper's
/// Appendix A): computed from the two best-ranked results of recognising the object's view at
/// *post* and the label the robot asked for.

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace macsi::curiosity {

/// One ranked recognition result: the label of a known view, its likelihood and how many views
/// that label has in the recogniser's model.
struct RankedLabel {
  std::string label;
  /// Likelihood of the view, in [0, 1].
  double likelihood = 0.0;
  /// Number of known views of `label` (the paper's n1, n2), >= 0.
  int known_views = 0;
};

/// Which branch of the Appendix A formula applied.
enum class CompetenceCase {
  kBothTarget,    ///< b_g = b1 = b2: gamma = n1 p1 + c1
  kFirstTarget,   ///< b_g = b1, b_g != b2 (or no second): gamma = n1 p1 / (1 + p2) + c1
  kSecondTarget,  ///< b_g != b1, b_g = b2: gamma = n2 p2 / (1 + p1) + c1
  kNeither,       ///< b_g is neither b1 nor b2, or nothing was recognised: gamma = c1
};

/// The name of a case, for logs ("both_target", "first_target", "second_target", "neither").
const char* CompetenceCaseName(CompetenceCase c);

struct CompetenceResult {
  double value = 0.0;
  CompetenceCase branch = CompetenceCase::kNeither;
};

/// gamma(b_g) of Appendix A, with c1 = `c1` (the paper: -1):
///   n1 p1 + c1            if b_g = b1 = b2
///   n1 p1 / (1 + p2) + c1 if b_g = b1 != b2
///   n2 p2 / (1 + p1) + c1 if b_g != b1, b_g = b2
///   c1                    otherwise.
/// `first` and `second` are the recogniser's top-2 results (best first). Missing entries:
/// - no first result (nothing known, or the recogniser answered "unknown"): gamma = c1, and then
///   `second` must be absent too;
/// - no second result (a single candidate): b2 is no label and p2 = 0, so when b_g = b1 the
///   second branch applies with p2 = 0, i.e. gamma = n1 p1 + c1.
/// A label equal to no task (e.g. "unknown") simply never equals b_g.
/// Throws macsi::Error on inconsistent input: a likelihood outside [0, 1] or not finite, a
/// negative view count, p2 > p1, a second result without a first, or b1 = b2 with n1 != n2.
CompetenceResult Competence(const std::optional<RankedLabel>& first,
                            const std::optional<RankedLabel>& second, std::string_view target_label,
                            double c1 = -1.0);

/// The same from the recogniser's whole ranked list (best first): its first two entries, if any.
CompetenceResult Competence(std::span<const RankedLabel> ranked, std::string_view target_label,
                            double c1 = -1.0);

}  // namespace macsi::curiosity
