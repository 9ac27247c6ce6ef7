#include "macsi/curiosity/interest.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "macsi/common/error.h"

namespace macsi::curiosity {

namespace {

void CheckWindow(int window) {
  if (window < 2 || window % 2 != 0)
    Fail("interest: window delta = ", window, " (expected an even integer >= 2)");
}

}  // namespace

double WindowProgress(std::span<const double> history, int window) {
  CheckWindow(window);
  const int n = static_cast<int>(history.size());
  if (n < window + 1)
    Fail("interest: WindowProgress needs at least delta + 1 = ", window + 1,
         " competences, got ", n);
  // gamma_j (1-based) is history[j - 1]
  auto gamma = [&](int j) { return history[static_cast<size_t>(j - 1)]; };
  const int half = window / 2;
  double older = 0.0;
  for (int j = n - window; j <= n - half; ++j) older += gamma(j);
  double newer = 0.0;
  for (int j = n - half; j <= n; ++j) newer += gamma(j);
  return std::abs(older - newer) / window;
}

const char* SmallSampleRuleName(SmallSampleRule rule) { return rule == SmallSampleRule::kWindow ? "window" : "pad"; }

double Interest(std::span<const double> history, int window, double cost, SmallSampleRule rule) {
  CheckWindow(window);
  if (!(cost > 0.0) || !std::isfinite(cost))
    Fail("interest: strategy cost kappa = ", cost, " (expected a finite number > 0)");
  for (double g : history)
    if (!std::isfinite(g)) Fail("interest: competence ", g, " is not a finite number");
  const size_t n = history.size();
  if (n < static_cast<size_t>(kMinMeasuredSamples)) return 0.0;
  if (n >= static_cast<size_t>(window) + 1) return WindowProgress(history, window) / cost;

  // small-sample rule: pad at the front with gamma_1 up to d + 1 entries, d = delta or the
  // window the samples fill
  const int d = rule == SmallSampleRule::kPad ? window : std::max(2, static_cast<int>(n - 1) / 2 * 2);
  if (n >= static_cast<size_t>(d) + 1) return WindowProgress(history, d) / cost;
  std::vector<double> padded(static_cast<size_t>(d) + 1 - n, history.front());
  padded.insert(padded.end(), history.begin(), history.end());
  return WindowProgress(padded, d) / cost;
}

}  // namespace macsi::curiosity
