#pragma once
/// The benchmark driver behind `octoclear bench` (apps only): the job list, parallel workers,
/// the journal that makes a run resumable, runs.csv, and the progress display.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run_common.h"
#include "run_pipeline.h"

namespace octoclear::apps {

struct BenchConfig {
  std::vector<int> objects{15, 20, 25, 30, 35, 40};
  int scenes = 50;
  std::vector<std::string> methods{"ngr", "srivastava", "dogar"};
  bool perceive = false;
  std::string preset = "paper";
  std::uint64_t seed_base = 0;
  int jobs = 1;
  /// Plannings of every (scene, method), each with its own planning seed (benchPlanSeed); the
  /// scene is the same for all of them.
  int repeats = 1;
  PlanningOptions planning;
  std::filesystem::path out;
  ExistingOutput existing = ExistingOutput::Refuse;
  std::string command_line;  ///< recorded in summary.md
};

/// The planning seed of repeat `repeat` (0-based) of a scene whose seed is `scene_seed`:
/// scene_seed + 1000003 * repeat, so repeat 0 plans with the scene's own seed (a bench with one
/// repeat is the bench without repeats) and every repeat of a scene has a seed of its own.
std::uint64_t benchPlanSeed(std::uint64_t scene_seed, int repeat);

/// The columns of runs.csv, in order. Columns whose name starts with "t_" are measured wall
/// times; "host" names the machine: these are the only columns that may differ between two
/// runs of the same command.
const std::vector<std::string>& runColumns();

/// A row as CSV fields (in runColumns() order).
std::vector<std::string> rowFields(const RunRow& row);
/// Parses fields back (throws octoclear::Error naming `source` on a malformed row).
RunRow rowFromFields(const std::vector<std::string>& fields, const std::string& source);

/// Runs the benchmark: writes bench.json, runs.journal (one flushed line per finished job),
/// and at the end runs.csv, summary.md and summary.png. Returns an ExitCode: 0 when every job
/// ran (failed plans are data, not errors), 1 when interrupted (resume with --resume),
/// 3 when a job hit an internal error. Throws octoclear::Error on bad input.
int runBench(const BenchConfig& config);

}  // namespace octoclear::apps
