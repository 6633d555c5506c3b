#pragma once
/// The TAMP core of octoclear: the paper's Algorithm 1. A task plan over references is
/// computed from the symbolic state; each action is then given concrete poses (pose
/// generation) and checked by the motion level; verified actions are bound and kept, and on
/// an obstruction the facts learned from the motion level (obstacle, obstructs,
/// isClearanceLocation) are added and the task planner is asked again from the state after
/// the verified prefix. Put-down locations of obstacles avoid the Negative Goal Region.
///
///   PlanResult r = planClearance(scene, config, motion, task_planner);
///   if (r.status == PlanStatus::Success) writePlanJson(...), validatePlan(...)
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/plan.h"
#include "octoclear/tamp/problem.h"
#include "octoclear/tamp/swept_region.h"
#include "octoclear/tamp/task_planner.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// Everything one run of planClearance needs; every field has a default (units in the names).
struct TampConfig {
  Method method = Method::Ngr;
  GraspSet grasps = GraspSet::Side;       ///< paper's experiment: side grasps only
  std::uint64_t seed = 0;                 ///< every random choice derives from it
  std::optional<int> target_id;           ///< default: the scene's target_id
  /// Deterministic work budget: motion-level calls (reach, place, base move; counted with
  /// MotionInterface::calls()) the whole run may make; 0 = unlimited. When spent the run ends
  /// with budget_exhausted and a reason naming this budget. Same inputs, same outcome.
  long max_motion_calls = 4000;
  /// Wall-clock budget of the whole run, seconds, checked in the search, in pose generation
  /// and between motion calls: running out ends the run with the status timeout and sets
  /// PlanResult::time_capped (results then depend on machine load).
  double time_budget_s = 120.0;
  /// Seconds of time_budget_s the caller spent before the run (loading the scene, building the
  /// motion level), so that the budget covers the whole command.
  double time_budget_used_s = 0.0;
  int max_replans = 60;                   ///< replanning rounds after the first
  double task_planner_timeout_s = 10.0;   ///< per task-planner call
  double motion_timeout_s = 0.5;          ///< per motion-planner call
  // Placement grid (paper 3.3): r x c with margin m, refined where nothing is free.
  int grid_rows = 4;
  int grid_cols = 4;
  double grid_margin_m = 0.05;
  int grid_refinements = 3;
  double placement_gap_m = 0.01;          ///< min clearance of a put-down object to others
  /// Candidate put-downs tried per action and group (workspace, base move, relaxed NGR): on
  /// crowded counters the first spots' paths can all be blocked.
  int max_put_down_attempts = 48;
  // NGR.
  double ngr_resolution_m = 0.01;
  double ngr_inflate_m = 0.005;           ///< margin between a put-down object and the NGR
  /// ngr: when obstacles are learned, also plan (movables ignored) the path to each of them,
  /// learning their own blockers at once; these paths make up NGR_obstacles.
  bool probe_obstacle_paths = true;
  /// When no clearance location avoids the whole NGR, fall back to one that avoids the
  /// target's part and the path of the object the put-down clears for (recorded per put-down
  /// as relaxed_target_ngr, counted in stats.ngr_relaxed) instead of failing.
  bool relax_ngr_when_full = true;
  /// Before an obstacle C is picked, ask the motion level (a reach from the current world,
  /// C kept in place) whether each object C was learned to obstruct still needs C moved; drop
  /// the obstructs facts that no longer hold and replan instead of moving C. A path's known
  /// blockers only shrink this way; see max_obstruction_drops for relearned facts.
  bool recheck_obstructions = true;
  /// Drive rather than clear. (1) The first time an object's path is asked for where it
  /// stands and it is blocked from its first grasp base pose, ask from its other grasp bases
  /// too and stand where the fewest objects are in the way (ties: the earlier base, the home
  /// side first). (2) With the re-check: also ask whether the object waiting for C can be
  /// picked without C from another of its grasp base poses, and drive there instead of moving
  /// C. Fewer obstacles moved, more base moves. Off in the paper's experiment, whose robot
  /// clears from where it stands.
  bool drive_around = false;
  /// The grasp base pose of each object's first path where it stands (the target's and every
  /// obstacle's path, whose swept volumes make up the NGR): when that path is blocked from the
  /// object's first grasp base, ask from its other grasp bases on the robot's own side of the
  /// table too (a base move along that edge) and stand where the fewest objects are in the way
  /// (ties: the earlier base). Every method; drive_around also asks from the other sides.
  /// On by default; off: each object's first grasp base only.
  bool grasp_base_by_blockers = true;
  /// How often one fact obstructs(b, traj, x) may be dropped by a re-check (it can be learned
  /// again when a later pick of x finds b in the way): bounds the loop.
  int max_obstruction_drops = 2;
  /// Before an obstacle C is picked, its put-down is planned in the world the pick will leave
  /// (C held); the answer is kept for the put-down, so no motion call is spent twice. When
  /// every spot tried is blocked by movable objects, the blockers of the spot with the fewest
  /// are learned as obstructs(b, LARM_MP_C, C) (with obstacle(b) and its clearance fact for
  /// methods that learn obstacles), so that the task planner clears them before picking C.
  /// When no spot can be had, C is not picked (the robot is never left holding an object it
  /// cannot put down) and the run ends no_clearance_location.
  bool clear_put_down_blockers = true;
  /// How often put-down blockers may be learned for one object: bounds the loop.
  int max_put_down_blocker_learnings = 2;
  /// After planning, fold consecutive MOVEBASE actions of the plan into one and drop base
  /// moves that end where they start ("no move needed"); counted in stats.base_moves_merged.
  bool compact_base_moves = true;
  /// When base moves are folded, ask the motion level once for a direct path (kept when it
  /// passes the validator's check and is shorter than the concatenated one).
  bool replan_merged_base_moves = true;
  std::optional<GoalRegion> goal_region;  ///< goal: target put down there (default: grasped)
  std::string export_pddl_dir;            ///< when set: domain + problem of every round written there
};

/// Runs Algorithm 1 on `scene`. The target is config.target_id or scene.target_id.
/// Throws octoclear::Error on bad input (no target, unknown target id, bad config);
/// every planning outcome is a status in the result.
PlanResult planClearance(const world_model::Scene& scene, const TampConfig& config,
                         MotionInterface& motion, TaskPlanner& task_planner);

/// The initial world state of a scene for a motion level (base, ready arm, object poses).
WorldState initialWorldState(const world_model::Scene& scene, const MotionInterface& motion);

}  // namespace octoclear::tamp
