#pragma once
/// Interest of a (task, strategy) pair: its local competence progress over a sliding window,
/// divided by the strategy's cost (the paper's Appendix A), and the rule used while the pair's
/// history is still shorter than the window.

#include <span>

namespace macsi::curiosity {

/// The Appendix A progress term, without the cost, exactly as printed:
///   |sum_{j=N-d}^{N-d/2} gamma_j - sum_{j=N-d/2}^{N} gamma_j| / d
/// with the history gamma_1..gamma_N (1-based, oldest first), both sums inclusive, d = `window`.
/// Both sums hold gamma_{N-d/2}, which cancels: the formula compares the d/2 oldest with the d/2
/// newest of the last d + 1 competences. Requires an even window >= 2 and N >= d + 1 (so that
/// j = N - d >= 1); throws macsi::Error otherwise.
double WindowProgress(std::span<const double> history, int window);

/// A pair's progress is measurable once its history holds this many competences (a progress is a
/// difference of competences). Below it, the learner gives the pair the interest of its
/// UnmeasuredInterest rule instead of Interest().
inline constexpr int kMinMeasuredSamples = 2;

/// How Interest() reads a history of 2 <= N <= delta competences (from N = delta + 1 on both give
/// the exact formula).
enum class SmallSampleRule {
  /// extend the history backwards with gamma_1 to delta + 1 entries, same delta: the progress
  /// shrunk in proportion to the missing samples
  kPad,
  /// the same formula over the window the samples fill: delta' = the largest even number <= N - 1
  /// (2 for N = 2, the history then extended by gamma_1 once), so a pair is not ranked below a
  /// well-sampled one merely for being sampled less: N = 2 gives |gamma_2 - gamma_1| / 2, N = 3
  /// |gamma_3 - gamma_1| / 2, N = 4 |gamma_4 - gamma_2| / 2
  kWindow,
};

/// "pad" or "window".
const char* SmallSampleRuleName(SmallSampleRule rule);

/// interest(b, sigma) = WindowProgress(R(b, sigma), d) / kappa(sigma), with the small-sample rule
/// for a history shorter than d + 1:
/// - N < 2: 0 (nothing measurable; see kMinMeasuredSamples);
/// - 2 <= N <= d, kPad: the history is extended backwards with its first value gamma_1 to d + 1
///   entries (the pair is taken to have been at its first measured competence before it was
///   tried: no progress is assumed that was not observed) and the same formula with the same d is
///   applied. The result is the progress over the available samples, shrunk in proportion to the
///   missing ones, on the same scale as a full window; it equals the exact formula from N = d + 1
///   on. kWindow: see SmallSampleRule.
/// Requires cost > 0 and finite competences.
double Interest(std::span<const double> history, int window, double cost,
                SmallSampleRule rule = SmallSampleRule::kPad);

}  // namespace macsi::curiosity
