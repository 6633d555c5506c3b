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

#include "core/ratio_bootstrap.h"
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
