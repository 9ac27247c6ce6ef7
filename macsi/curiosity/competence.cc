#include "macsi/curiosity/competence.h"

#include <cmath>

#include "macsi/common/error.h"

namespace macsi::curiosity {

namespace {

void CheckRanked(const RankedLabel& r, const char* which) {
  if (!std::isfinite(r.likelihood) || r.likelihood < 0.0 || r.likelihood > 1.0)
    Fail("Competence: ", which, " result '", r.label, "' has likelihood ", r.likelihood,
         " (expected a number in [0, 1])");
  if (r.known_views < 0)
    Fail("Competence: ", which, " result '", r.label, "' has ", r.known_views,
         " known views (expected >= 0)");
}

}  // namespace

const char* CompetenceCaseName(CompetenceCase c) {
  switch (c) {
    case CompetenceCase::kBothTarget: return "both_target";
    case CompetenceCase::kFirstTarget: return "first_target";
    case CompetenceCase::kSecondTarget: return "second_target";
    case CompetenceCase::kNeither: return "neither";
  }
  return "?";
}

CompetenceResult Competence(const std::optional<RankedLabel>& first,
                            const std::optional<RankedLabel>& second, std::string_view target_label,
                            double c1) {
  if (!std::isfinite(c1)) Fail("Competence: c1 = ", c1, " (expected a finite number)");
  if (target_label.empty()) Fail("Competence: empty label for the manipulated object");
  if (!first) {
    if (second) Fail("Competence: a second result '", second->label, "' without a first one");
    return {c1, CompetenceCase::kNeither};
  }
  CheckRanked(*first, "first");
  if (second) {
    CheckRanked(*second, "second");
    if (second->likelihood > first->likelihood)
      Fail("Competence: results not ranked: p2 = ", second->likelihood, " > p1 = ",
           first->likelihood);
    if (second->label == first->label && second->known_views != first->known_views)
      Fail("Competence: both results have label '", first->label, "' but n1 = ",
           first->known_views, " != n2 = ", second->known_views);
  }
  const double p1 = first->likelihood;
  const double n1 = first->known_views;
  const bool target_first = first->label == target_label;
  const bool target_second = second && second->label == target_label;

  // the four branches of Appendix A; a missing second result is no label with p2 = 0
  if (target_first && target_second) return {n1 * p1 + c1, CompetenceCase::kBothTarget};
  if (target_first) {
    const double p2 = second ? second->likelihood : 0.0;
    return {n1 * p1 / (1.0 + p2) + c1, CompetenceCase::kFirstTarget};
  }
  if (target_second) {
    const double p2 = second->likelihood;
    const double n2 = second->known_views;
    return {n2 * p2 / (1.0 + p1) + c1, CompetenceCase::kSecondTarget};
  }
  return {c1, CompetenceCase::kNeither};
}

CompetenceResult Competence(std::span<const RankedLabel> ranked, std::string_view target_label,
                            double c1) {
  std::optional<RankedLabel> first, second;
  if (ranked.size() >= 1) first = ranked[0];
  if (ranked.size() >= 2) second = ranked[1];
  return Competence(first, second, target_label, c1);
}

}  // namespace macsi::curiosity
