#pragma once
// Portable random numbers for the scene generator. The standard library's distributions
// (std::uniform_real_distribution, std::normal_distribution, ...) are implementation-defined, so
// the same seed gives different scenes with libstdc++ and libc++. This class derives every value
// from the raw output of std::mt19937_64, whose sequence the standard fixes exactly, so a seed
// names the same scene on every platform.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace reconplan::scene {

class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [lo, hi] (inclusive), without modulo bias (rejection sampling).
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi) {
    if (hi <= lo) return lo;
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    std::uint64_t r = engine_();
    while (r >= limit) r = engine_();
    return lo + static_cast<std::int64_t>(r % span);
  }
  /// True with probability p.
  bool chance(double p) { return uniform01() < p; }
  /// Normal distribution by the Box-Muller transform (one value per call, two engine draws).
  double normal(double mean, double stddev) {
    const double u1 = 1.0 - uniform01();  // (0, 1]: log is finite
    const double u2 = uniform01();
    return mean + stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// Index drawn with probability proportional to weights[i] (weights ≥ 0, not all zero).
  std::size_t weighted_index(const std::vector<double>& weights) {
    double total = 0.0;
    for (double w : weights) total += w;
    double r = uniform(0.0, total);
    for (std::size_t i = 0; i < weights.size(); ++i) {
      if (r < weights[i]) return i;
      r -= weights[i];
    }
    for (std::size_t i = weights.size(); i-- > 0;)
      if (weights[i] > 0.0) return i;
    return 0;
  }
  /// Fisher-Yates shuffle with uniform_int.
  template <typename T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i)
      std::swap(items[i - 1], items[static_cast<std::size_t>(uniform_int(0, static_cast<std::int64_t>(i) - 1))]);
  }

 private:
  std::mt19937_64 engine_;
};

/// Rounds to a multiple of `step` (the generator snaps dimensions to 5 cm so that every shared
/// vertex is computed from identical numbers and no two distinct vertices are closer than that).
inline double snap(double value, double step = 0.05) { return std::round(value / step) * step; }

}  // namespace reconplan::scene
