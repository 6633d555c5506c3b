#pragma once
/// The plan validator: replays a plan on the scene, independently of the planner (it shares
/// only the geometry primitives of footprint.h and the collision and kinematics queries of
/// the motion level), and says which step fails and why:
/// - every trajectory starts where the robot is and is free of collisions with the objects
///   where they stand at that step (a pick's final approach segment may touch its object);
/// - every grasp is consistent with the object's pose (the TCP at the end of the pick is the
///   declared grasp, and lies on the object); the held object moves with the gripper;
/// - every put-down is on the table, upright, overlapping nothing, where the gripper left it;
/// - the world after each step is the one the plan claims; the goal holds at the end.
#include <string>
#include <vector>

#include "octoclear/tamp/plan.h"
#include "octoclear/tamp/motion_interface.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// One reason a plan is rejected.
struct ValidationIssue {
  int step = 0;          ///< 1-based action number; 0 for the plan as a whole
  std::string message;
};

/// The validator's verdict.
struct ValidationReport {
  bool valid = false;
  std::vector<ValidationIssue> issues;
  /// "valid" or the first issues, one per line.
  std::string summary() const;
};

/// Tolerances and what the goal is.
struct ValidatorConfig {
  double position_tolerance_m = 2e-3;   ///< poses that must agree
  double angle_tolerance_rad = 0.02;
  double table_height_tolerance_m = 5e-3;  ///< a put-down object's bottom on the table top
  double overlap_gap_m = 0.0;           ///< min clearance between objects after a put-down
  /// Longest TCP travel of a pick's final approach (or a retreat's departure) during which
  /// the gripper may touch its own object, metres.
  double max_contact_travel_m = 0.2;
  bool require_goal = true;             ///< the target held (or in the goal region) at the end
  const GoalRegion* goal_region = nullptr;  ///< when the goal is a region
};

/// Replays `plan` (as read from plan.json) on `scene` with `geometry` supplying the
/// collision and forward-kinematics queries. Never throws for a bad plan (that is an issue);
/// throws octoclear::Error only when the scene itself is unusable.
ValidationReport validatePlan(const world_model::Scene& scene, const PlanResult& plan,
                              const MotionInterface& geometry, const ValidatorConfig& config = {});

}  // namespace octoclear::tamp
