#pragma once
/// The benchmark's summary (apps only): summary.md (a table like the paper's Table 1, with the
/// paper's own figures beside the measured ones), summary.png (obstacles moved and moved-twice
/// against the number of objects, one line per method) and a short terminal table.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "run_pipeline.h"

namespace octoclear::apps {

struct SummaryInput {
  std::vector<RunRow> rows;
  std::vector<int> sizes;
  std::vector<std::string> methods;
  bool perceive = false;
  std::string preset;
  int scenes = 0;
  int repeats = 1;  ///< plannings of every (scene, method) (`bench --repeats`)
  std::string command_line;
  double wall_s = NAN;  ///< NaN when the run was resumed (wall time not meaningful)
  int jobs = 1;
  std::string host;
};

/// Statistics of one (size, method) cell.
struct CellStats {
  int runs = 0, planned = 0, validated = 0;
  double moved_mean = NAN, moved_std = NAN;        ///< over validated runs
  double twice_mean = NAN, twice_std = NAN;        ///< over validated runs
  double moves_mean = NAN, moves_std = NAN;        ///< put-downs of obstacles, validated runs
  int twice_max = 0;
  double replans_mean = NAN;
  double total_ms_median = NAN, plan_ms_median = NAN, total_ms_max = NAN;
};

/// The statistics of the rows of one size and method (sample standard deviation, n - 1).
CellStats cellStats(const std::vector<RunRow>& rows, int size, const std::string& method);

// ---- The ratio of two methods' mean put-downs, with a bootstrap confidence interval ----
// Pure and header-only (unit-tested on its own): the same input gives the same interval on
// every machine.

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
inline std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  for (;;) {
    const std::uint64_t x = rng();
    if (x >= threshold) return x % n;
  }
}

/// The ratio sum(method) / sum(reference) over `scenes` and its `confidence` interval by a
/// percentile bootstrap over scenes: `resamples` times, draw scenes.size() scenes with
/// replacement (uniformBelow on std::mt19937_64 seeded with `seed`) and take the ratio of their
/// sums, a resample whose reference sum is 0 counting as +infinity; the bounds are the
/// k-th smallest and k-th largest ratio, k = floor((1 - confidence) / 2 * resamples) + 1
/// (the 51st and 1950th of 2000 for 95 %). Deterministic: same input, same output.
inline RatioInterval bootstrapRatio(const std::vector<RatioScene>& scenes,
                                    int resamples = kRatioBootstrapResamples,
                                    double confidence = 0.95,
                                    std::uint64_t seed = kRatioBootstrapSeed) {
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

/// A paired comparison at one size: only the units where every method of `methods` produced a
/// validated plan, so that no method's mean leaves out the scenes it failed (the hard ones). A
/// unit is a (scene, repeat): with `bench --repeats` each repeat of a scene pairs on its own.
struct PairedStats {
  int units = 0;                    ///< (scene, repeat) units where all methods were validated
  int scenes = 0;                   ///< distinct scenes among them
  std::vector<double> moved_mean;   ///< per method (order of `methods`), NaN when units == 0
  std::vector<double> twice_mean;
  std::vector<double> moves_mean;   ///< put-downs of obstacles, repeats counted
  /// Per method: its mean put-downs over srivastava's on these units, with a 95 % bootstrap
  /// interval over scenes (bootstrapRatio). Empty when srivastava is not among `methods`.
  std::vector<RatioInterval> moves_ratio;
};

/// The paired statistics of the rows of one size over `methods`.
PairedStats pairedStats(const std::vector<RunRow>& rows, int size, const std::vector<std::string>& methods);

/// The paper's Table 1 figure for `method` at `size`, when the paper gives one.
std::optional<double> paperObstaclesMoved(const std::string& method, int size);

std::string summaryMarkdown(const SummaryInput& in);
std::string summaryTerminal(const SummaryInput& in);
/// Draws summary.png (OpenCV). Throws octoclear::Error when it cannot be written.
void writeSummaryImage(const std::filesystem::path& path, const SummaryInput& in);

}  // namespace octoclear::apps
