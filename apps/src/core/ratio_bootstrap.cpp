#include "ratio_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octoclear::apps {

std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  for (;;) {
    const std::uint64_t x = rng();
    if (x >= threshold) return x % n;
  }
}

RatioInterval bootstrapRatio(const std::vector<RatioScene>& scenes, int resamples, double confidence,
                             std::uint64_t seed) {
  RatioInterval out;
  out.scenes = static_cast<int>(scenes.size());
  double sum_m = 0, sum_r = 0;
  for (const auto& s : scenes) {
    sum_m += s.method;
    sum_r += s.reference;
  }
  if (scenes.empty() || !(sum_r > 0)) return out;
  out.ratio = sum_m / sum_r;
  if (scenes.size() < 2 || resamples < 1) return out;
  std::mt19937_64 rng(seed);
  const std::uint64_t n = scenes.size();
  std::vector<double> ratios;
  ratios.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    double m = 0, r = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      const RatioScene& s = scenes[uniformBelow(rng, n)];
      m += s.method;
      r += s.reference;
    }
    ratios.push_back(r > 0 ? m / r : std::numeric_limits<double>::infinity());
  }
  std::sort(ratios.begin(), ratios.end());
  const double tail = (1.0 - confidence) / 2.0 * resamples;
  const std::size_t k = std::min(static_cast<std::size_t>(std::max(0.0, std::floor(tail + 1e-9))),
                                 ratios.size() - 1);
  out.low = ratios[std::min(k, ratios.size() - 1 - k)];
  out.high = ratios[std::max(k, ratios.size() - 1 - k)];
  return out;
}

}  // namespace octoclear::apps
