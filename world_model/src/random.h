#pragma once
// Deterministic random numbers with the same sequence on every platform: std::mt19937_64's
// output is fixed by the standard, but the std distributions are not, so the conversions to
// uniform and normal variates are written here.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace octoclear::world_model::detail {

/// SplitMix64 step: derives independent sub-seeds from one seed.
inline std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Standard normal variates by the ziggurat method (Marsaglia and Tsang, "The Ziggurat Method
/// for Generating Random Variables", J. Statistical Software 5(8), 2000; 128 layers, their
/// constants R and V), drawing 64-bit words from a SplitMix64 counter `state`. About 99 % of
/// draws cost one hash, a compare and a multiply; the distribution is exact.
class ZigguratNormal {
 public:
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer

  ZigguratNormal() {
    auto f = [](double x) { return std::exp(-0.5 * x * x); };
    x_[0] = kV / f(kR);
    x_[1] = kR;
    for (int i = 1; i < kLayers - 1; ++i) x_[i + 1] = std::sqrt(-2.0 * std::log(f(x_[i]) + kV / x_[i]));
    x_[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) f_[i] = f(x_[i]);
  }

  /// One N(0, 1) draw; advances `state`.
  double operator()(std::uint64_t& state) const {
    for (;;) {
      state = splitMix64(state);
      const int i = static_cast<int>(state & (kLayers - 1));
      const double u = static_cast<double>(state >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // [-1, 1)
      const double x = u * x_[i];
      if (std::abs(x) < x_[i + 1]) return x;  // wholly inside the layer below
      if (i == 0) {                           // the tail beyond R (Marsaglia 1964)
        double t, y;
        do {
          state = splitMix64(state);
          t = -std::log(unit(state)) / kR;
          state = splitMix64(state);
          y = -std::log(unit(state));
        } while (2.0 * y < t * t);
        return u < 0.0 ? -(kR + t) : kR + t;
      }
      state = splitMix64(state);
      const double y = f_[i] + unit(state) * (f_[i + 1] - f_[i]);
      if (y < std::exp(-0.5 * x * x)) return x;
    }
  }

  /// The shared instance (tables built once).
  static const ZigguratNormal& instance() {
    static const ZigguratNormal z;
    return z;
  }

 private:
  // Uniform in (0, 1]: never 0, so log() is finite.
  static double unit(std::uint64_t h) { return (static_cast<double>(h >> 11) + 1.0) * (1.0 / 9007199254740992.0); }
  std::array<double, kLayers + 1> x_{};
  std::array<double, kLayers + 1> f_{};
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(splitMix64(seed)) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (rejection sampling, no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x;
    do x = engine_();
    while (x >= limit);
    return x % n;
  }
  /// Standard normal (Box-Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do u1 = uniform();
    while (u1 <= 0.0);
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace octoclear::world_model::detail
