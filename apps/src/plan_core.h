#pragma once
/// What `octoclear plan` and planScene() (run, bench) share: the TAMP configuration of the
/// command line's options, and the validation of a plan as written (apps only).
#include <cstdint>
#include <memory>
#include <string>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/static_map.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene.h"
#include "run_pipeline.h"

namespace octoclear::apps {

/// The TAMP configuration of a planning run from the command line's options: method, grasps,
/// seed, budgets, drive-around and the scene's target. Throws octoclear::Error for an unknown
/// method or grasp set.
tamp::TampConfig tampConfigOf(const world_model::Scene& scene, const std::string& method, std::uint64_t seed,
                              const PlanningOptions& planning);

/// Validates a plan as written (`plan_json`, read back as the file `source`) on a fresh motion
/// level of kind `motion` (with `static_map`, may be null): what a reader of the file gets.
tamp::ValidationReport validateWrittenPlan(const world_model::Scene& scene, const std::string& plan_json,
                                           const std::string& source, const std::string& motion, std::uint64_t seed,
                                           std::shared_ptr<const tamp::StaticMap> static_map,
                                           const tamp::ValidatorConfig& config);

}  // namespace octoclear::apps
