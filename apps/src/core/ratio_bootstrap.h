#pragma once
/// The ratio of two methods' mean put-downs with a percentile bootstrap confidence interval
/// (the put-down ratio of `octoclear bench`). Pure and unit-tested on its own: the same input
/// gives the same interval on every machine.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace octoclear::apps {

/// One scene's part of a paired ratio: the put-downs of the compared method and of the
/// reference method (srivastava), each summed over the scene's paired repeats (>= 0).
struct RatioScene {
  double method = 0;
  double reference = 0;
};

/// A ratio of means with its percentile bootstrap interval.
struct RatioInterval {
  int scenes = 0;      ///< scenes resampled
  double ratio = NAN;  ///< sum of method / sum of reference (the ratio of the means over the
                       ///< paired units); NaN when there are no scenes or the reference sum is 0
  double low = NAN;    ///< the interval; NaN when ratio is NaN or scenes < 2; +infinity when
  double high = NAN;   ///< more resamples than the tail had a reference sum of 0 (unbounded)
};

inline constexpr int kRatioBootstrapResamples = 2000;
inline constexpr std::uint64_t kRatioBootstrapSeed = 20240617;

/// A uniform integer in [0, n) (n >= 1) from `rng`, by rejection: the raw 64-bit outputs below
/// 2^64 mod n are drawn again, so that every residue is equally likely. Not a standard
/// distribution, whose algorithm the standard leaves to the library; std::mt19937_64's own
/// output is fixed by the standard, so the numbers are the same on every platform.
std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n);

/// The ratio sum(method) / sum(reference) over `scenes` and its `confidence` interval by a
/// percentile bootstrap over scenes: `resamples` times, draw scenes.size() scenes with
/// replacement (uniformBelow on std::mt19937_64 seeded with `seed`) and take the ratio of their
/// sums, a resample whose reference sum is 0 counting as +infinity; the bounds are the
/// k-th smallest and k-th largest ratio, k = floor((1 - confidence) / 2 * resamples) + 1
/// (the 51st and 1950th of 2000 for 95 %). Deterministic: same input, same output.
RatioInterval bootstrapRatio(const std::vector<RatioScene>& scenes, int resamples = kRatioBootstrapResamples,
                             double confidence = 0.95, std::uint64_t seed = kRatioBootstrapSeed);

}  // namespace octoclear::apps
