#pragma once
/// The report of one `octoclear run` (apps only): report.md, report.png (the table from above
/// with the objects, the target, the NGR, the clearance candidates, the chosen put-down spots
/// and the arm's paths numbered by step), run.json and the terminal summary.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run_pipeline.h"

namespace octoclear::apps {

/// Everything one run saw, decided and measured.
struct RunRecord {
  std::string input_kind;      ///< "cloud", "scene" or "generated"
  std::string input;           ///< the file, or "preset paper, 20 objects, seed 1"
  std::string cloud_summary;   ///< "640 x 480 organized, 209,000 finite points" ("" none)
  std::string perception_status = "not_run";  ///< "ok", "no_objects", ..., "not_run"
  std::vector<std::string> perception_warnings;
  std::vector<std::string> suspected_merges;
  /// The walls the plan assumed (scene.table.walls) and where each came from, one sentence
  /// each ("+y: seen, a vertical plane 0.02 m outside the edge ...", "+x: given by --walls").
  std::vector<std::string> walls;
  int ground_truth_objects = -1;  ///< -1: unknown (a recorded cloud)
  world_model::Scene scene;       ///< the scene planned on (perceived or ground truth)
  std::optional<int> target_id;
  std::string target_rule;        ///< how the target was chosen
  std::string method;
  PlanOutcome plan;
  bool planned = false;           ///< the planning step ran
  /// Phases in order with their wall time (ms).
  std::vector<std::pair<std::string, double>> phases;
  std::vector<std::string> files;  ///< written outputs, in order
  int exit_code = 0;
  std::string outcome;             ///< one line: what the run achieved, or why not
};

/// report.md.
std::string runReportMarkdown(const RunRecord& record);
/// run.json: the machine-readable summary the regression tests compare
/// ("format": "octoclear.run/1").
std::string runReportJson(const RunRecord& record);
/// The short terminal summary.
std::string runReportTerminal(const RunRecord& record, const std::filesystem::path& out_dir);
/// Draws report.png. Throws octoclear::Error when it cannot be written.
void writeRunReportImage(const std::filesystem::path& path, const RunRecord& record);

}  // namespace octoclear::apps
