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
  /// `bench --shard I/N`: this run does shard shard_index (1..shard_count) of the jobs; 1/1 is
  /// the whole bench. A shard writes bench.json, runs.journal, runs.csv and shard.json, and
  /// `bench merge` makes the summary of all shards.
  int shard_index = 1;
  int shard_count = 1;
};

/// The shard (1..shard_count) that runs the jobs of scene `scene` (0-based) of the size at
/// position `size_position` of the size list: the scenes in job order dealt round-robin, so
/// that a scene's methods and repeats (which share its generation and perception) stay
/// together and every shard gets a mix of sizes.
int benchShardOf(int size_position, int scene, int scenes_per_size, int shard_count);

/// Parses `--shard I/N` (1 <= I <= N). Throws octoclear::Error.
std::pair<int, int> parseBenchShard(const std::string& text);

/// `bench merge`: combines the outputs of the shards of one bench.
struct BenchMergeConfig {
  std::vector<std::filesystem::path> shards;  ///< the shards' --out directories
  std::filesystem::path out;
  bool overwrite = false;
  std::string command_line;  ///< recorded in summary.md
};

/// Checks that `shards` are the complete set of shards of one bench (same settings, every shard
/// 1..N once, every job once) and writes bench.json, runs.csv, summary.md and summary.png into
/// out, identical to a one-machine run of the same settings but for the time columns, host and
/// command line. Returns kExitOk; throws octoclear::Error naming the shard that does not fit.
int runBenchMerge(const BenchMergeConfig& config);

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
