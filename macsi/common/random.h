#pragma once
/// A seeded random generator passed explicitly to whoever needs randomness.
///
/// There is no global RNG in macsi. Streams are derived from a seed and a name so that adding a
/// consumer does not shift the numbers another consumer sees. The distributions are implemented
/// here (not with <random>'s distributions) so that results are identical across standard
/// libraries.

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <string_view>

#include "macsi/common/error.h"

namespace macsi {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}

  /// A generator for a named sub-stream: same (seed, name) -> same stream.
  static Rng Stream(uint64_t seed, std::string_view name) {
    uint64_t h = 1469598103934665603ull ^ seed;
    for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    return Rng(SplitMix(h));
  }

  /// A child generator, deterministic in this generator's state.
  Rng Fork() { return Rng(SplitMix(engine_())); }

  uint64_t NextU64() { return engine_(); }

  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n).
  int UniformInt(int n) { return n <= 1 ? 0 : static_cast<int>(engine_() % static_cast<uint64_t>(n)); }
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  /// Normal with mean 0 and standard deviation 1 (Box-Muller, one value per call).
  double Normal() {
    double u1 = Uniform();
    double u2 = Uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  /// The raw engine, for algorithms that need a URBG (e.g. std::shuffle is not portable: avoid).
  std::mt19937_64& engine() { return engine_; }

  /// The full engine state as text (the standard's operator<< format of mt19937_64), so that a
  /// run can be saved at a step boundary and resumed bit-identically with SetState().
  std::string State() const {
    std::ostringstream os;
    os << engine_;
    return os.str();
  }
  /// Restores a state written by State(); throws macsi::Error if the text is not such a state.
  void SetState(std::string_view state) {
    std::istringstream is{std::string(state)};
    std::mt19937_64 engine;
    is >> engine;
    if (is.fail()) Fail("Rng::SetState: not a mt19937_64 state (", state.size(), " characters)");
    is >> std::ws;
    if (!is.eof()) Fail("Rng::SetState: trailing characters after the mt19937_64 state");
    engine_ = engine;
  }
  friend bool operator==(const Rng& a, const Rng& b) { return a.engine_ == b.engine_; }

 private:
  static uint64_t SplitMix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  std::mt19937_64 engine_;
};

/// Fisher-Yates shuffle with macsi::Rng (portable, unlike std::shuffle).
template <typename Container>
void Shuffle(Container& c, Rng& rng) {
  for (int i = static_cast<int>(c.size()) - 1; i > 0; --i) {
    int j = rng.UniformInt(i + 1);
    using std::swap;
    swap(c[i], c[j]);
  }
}

}  // namespace macsi
