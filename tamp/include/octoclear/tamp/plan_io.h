#pragma once
/// The plan's files: plan.json ("format": "octoclear.plan/1": status, the actions in
/// execution order with every reference bound and the world after each, statistics, the
/// rounds of Algorithm 1), the readable listing in the style of the paper's Fig. 13
/// (plan.txt) and the top-view picture (plan.png).
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "octoclear/tamp/plan.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

inline constexpr const char* kPlanFormat = "octoclear.plan/1";
/// planFromJson refuses a joint value or an angle beyond +-this (radians or metres): no joint
/// of an arm turns 160 times, and the checks that step along a trajectory stay bounded.
/// Coordinates in W are bounded like a scene's (world_model::kMaxSceneExtentM).
inline constexpr double kMaxPlanJointValue = 1000.0;

/// The JSON text of a plan. Doubles are written round-trip; keys in a fixed order. With
/// `include_timing` false the "time_s" statistics are left out, so that the same scene, config
/// and seed give byte-identical files.
std::string planToJson(const PlanResult& plan, bool include_timing = true);

/// Reads plan JSON back (everything the validator needs). Throws octoclear::Error naming
/// `source` and the field on a malformed file: a missing field, a value of the wrong type,
/// an integer out of its type's range, a coordinate or joint value beyond the bounds above.
PlanResult planFromJson(const std::string& text, const std::string& source = "plan.json");

/// The listing in the style of the paper's Fig. 13: goal, then each action with its
/// references and, indented, the values bound to them.
/// With `include_timing` false the run's time is left out (reruns give the same text).
std::string planListing(const world_model::Scene& scene, const PlanResult& plan, bool include_timing = true);

/// How plan.png is drawn.
struct PictureConfig {
  /// Scale; halved until the picture is at most about 8000 pixels on a side.
  int pixels_per_m = 500;
  /// Drawing stops, writing nothing, once the steady clock passes this; none: no deadline.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Draws the table from above: the objects (target red, moved obstacles orange, their
/// put-down spots outlined), the NGR of the last clearance put-down (shaded), the clearance
/// candidates (dots), the arm's TCP paths numbered by step. Writes a PNG atomically.
/// Returns false, having written nothing, when config.deadline passed before the picture was
/// done. Throws octoclear::Error when the file cannot be written or the view is too wide.
[[nodiscard]] bool writePlanPicture(const std::filesystem::path& png, const world_model::Scene& scene,
                                    const PlanResult& plan, const PictureConfig& config = {});

}  // namespace octoclear::tamp
