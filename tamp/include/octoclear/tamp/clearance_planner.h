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
#include "octoclear/tamp/optimal_report.h"
#include "octoclear/tamp/problem.h"
#include "octoclear/tamp/swept_region.h"
#include "octoclear/tamp/task_planner.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// How obstacles are put down; everything else is shared.
enum class Method {
  Ngr,         ///< the paper's: clearance locations outside the full NGR
  Srivastava,  ///< baseline: plain put-down at a random free placement location, no obstacle facts
  Dogar,       ///< NGR made of the target's part only
  Optimal,     ///< the exact optimum with a certificate plan (optimal.h, planOptimal)
};
/// "ngr", "srivastava", "dogar", "optimal".
const char* toString(Method m);
/// Parses "ngr", "srivastava", "dogar", "optimal". Throws octoclear::Error naming the value otherwise.
Method methodFromString(const std::string& s);
/// Parses "side", "top", "all". Throws octoclear::Error otherwise.
GraspSet graspSetFromString(const std::string& s);
/// "side", "top", "all".
const char* toString(GraspSet g);

/// An axis-aligned goal region on the table (W, metres) where the target must be put down.
struct GoalRegion {
  Vec2 min_W = Vec2::Zero();
  Vec2 max_W = Vec2::Zero();
};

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
  /// Wall-clock safety cap for the whole run, seconds. Only a guard against a hung machine:
  /// hitting it ends the run with budget_exhausted and sets PlanResult::time_capped (results
  /// then depend on machine load).
  double time_budget_s = 120.0;
  int max_replans = 60;                   ///< replanning rounds after the first
  double task_planner_timeout_s = 10.0;   ///< per task-planner call
  double motion_timeout_s = 0.5;          ///< per motion-planner call
  // Placement grid (paper 3.3): r x c with margin m, refined where nothing is free.
  int grid_rows = 4;
  int grid_cols = 4;
  double grid_margin_m = 0.05;
  int grid_refinements = 3;
  double placement_gap_m = 0.01;          ///< min clearance of a put-down object to others
  /// Candidate put-downs tried per action and group (workspace, base move, relaxed NGR). 16
  /// gave up on crowded counters where the first spots' paths were all blocked (seeds 30057,
  /// 40022); 48 found a free one there.
  int max_put_down_attempts = 48;
  // NGR.
  double ngr_resolution_m = 0.01;
  double ngr_inflate_m = 0.005;           ///< margin between a put-down object and the NGR
  /// ngr: when obstacles are learned, also plan (movables ignored) the path to each of them,
  /// learning their own blockers at once; these paths make up NGR_obstacles.
  bool probe_obstacle_paths = true;
  /// When no clearance location avoids the whole NGR, fall back to one that avoids the
  /// target's part (counted in stats.ngr_relaxed) instead of failing.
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
  /// How often one fact obstructs(b, traj, x) may be dropped by a re-check (it can be learned
  /// again when a later pick of x finds b in the way): bounds the loop.
  int max_obstruction_drops = 2;
  /// After planning, fold consecutive MOVEBASE actions of the plan into one and drop base
  /// moves that end where they start ("no move needed"); counted in stats.base_moves_merged.
  bool compact_base_moves = true;
  /// When base moves are folded, ask the motion level once for a direct path (kept when it
  /// passes the validator's check and is shorter than the concatenated one).
  bool replan_merged_base_moves = true;
  std::optional<GoalRegion> goal_region;  ///< goal: target put down there (default: grasped)
  std::string export_pddl_dir;            ///< when set: domain + problem of every round written there
};

/// How a run ended.
enum class PlanStatus {
  Success,               ///< the goal holds after the verified plan
  TargetUnreachable,     ///< no grasp of the target is reachable even with every object moved
  ObstacleUnreachable,   ///< an obstacle that must be moved cannot be grasped itself
  NoClearanceLocation,   ///< nowhere to put an obstacle down
  TaskPlannerFailed,     ///< the task planner found no plan (unsolvable or timed out)
  BudgetExhausted,       ///< the motion-call budget was spent (or the wall-clock cap hit)
  ReplanLimit,           ///< too many replanning rounds
  MotionFailed,          ///< a base move or other motion failed for another reason
};
/// The status as plan.json writes it: "success", "target_unreachable", ...
const char* toString(PlanStatus s);

/// The four actions of the clearance domain.
enum class ActionKind { MoveBase, PickUp, PutDownGeneral, PutDownForClearance };
/// The PDDL action name in upper case: "MOVEBASE", "PICKUP", ...
const char* toString(ActionKind k);

/// One verified action with every reference bound.
struct PlanAction {
  ActionKind kind = ActionKind::MoveBase;
  std::string name;                  ///< the PDDL action name, e.g. "PICKUP"
  std::vector<std::string> args;     ///< its reference arguments, upper case
  int round = 0;                     ///< replanning round it was verified in
  int object_id = -1;                ///< picked or put-down object
  int blocked_id = -1;               ///< PutDownForClearance: the object it was blocking
  // MoveBase
  Pose2D base_from, base_to;
  BaseTrajectory base_trajectory;
  // PickUp / PutDown
  Pose2D base;                       ///< base pose during the arm motion
  ArmTrajectory arm_trajectory;      ///< PickUp: ready -> grasp; PutDown: grasp -> put-down;
                                     ///< MoveBase: arm motion before driving (may be empty)
  ArmTrajectory retreat_trajectory;  ///< PutDown: put-down -> ready, gripper empty
  int grasp_index = -1;
  std::string grasp_kind;
  Pose X_OG = Pose::Identity();      ///< PickUp: the grasp (TCP in object frame)
  Pose X_WG = Pose::Identity();      ///< TCP at the grasp or the put-down
  Pose X_WO_put = Pose::Identity();  ///< PutDown: where the object is put
  std::vector<Vec3> tcp_path_W;      ///< TCP positions along the arm motion (for pictures)
  WorldState after;                  ///< the world after this action
};

/// Statistics of one run.
struct PlanStats {
  int obstacles_moved = 0;          ///< distinct objects other than the target put down
  int moved_twice_or_more = 0;      ///< distinct objects put down two or more times
  int obstacle_moves = 0;           ///< put-downs of objects other than the target (repeats count)
  int replanning_rounds = 0;        ///< task-planner rounds after the first
  int task_planner_calls = 0;
  long motion_planner_calls = 0;
  int path_reuses = 0;              ///< picks that reused a stored collision-free path
  int ngr_relaxed = 0;              ///< put-downs that had to fall back to the target's NGR
  int motion_rejected = 0;          ///< motion answers that failed the validator's checks (retried)
  int paths_around_cleared = 0;     ///< ngr: paths planned again around obstacles already cleared (so none is moved twice)
  int cycles_broken = 0;            ///< obstacles left in place because every path to them passed an object waiting for them
  int obstruction_rechecks = 0;     ///< reaches asked before moving an obstacle (recheck_obstructions)
  int obstructions_dropped = 0;     ///< obstructs facts dropped by those re-checks
  int base_moves_merged = 0;        ///< MOVEBASE actions folded into a neighbour or dropped (compaction)
  int grasp_base_queries = 0;       ///< drive_around: reaches asked from an object's other grasp bases on its first question
  int grasp_bases_chosen = 0;       ///< objects picked from another grasp base because fewer objects were in the way
  int actions = 0;
  double task_planning_s = 0.0;
  double motion_planning_s = 0.0;
  double pose_generation_s = 0.0;   ///< grids, NGR, candidates
  double total_s = 0.0;
};

/// What one round did (for reports and the exported PDDL).
struct RoundRecord {
  int round = 0;
  int planned_actions = 0;
  int verified_actions = 0;
  std::string outcome;              ///< "goal reached", "PICKUP OBJECT1 blocked by OBJECT36", ...
  std::vector<std::string> learned; ///< facts added after this round
};

/// Geometry kept for pictures: the NGR used at a put-down and the candidates it allowed.
struct PutDownRecord {
  int object_id = -1;
  SweptRegion ngr;
  std::vector<Vec2> considered_W;   ///< grid points looked at
  std::vector<Vec2> candidates_W;   ///< those free and outside the NGR
};

/// The outcome of planClearance: status and reason, the verified plan, statistics.
struct PlanResult {
  PlanStatus status = PlanStatus::TaskPlannerFailed;
  std::string reason;               ///< one sentence, for the terminal
  Method method = Method::Ngr;
  int target_id = -1;
  std::uint64_t seed = 0;
  std::string motion_name;
  std::vector<PlanAction> actions;  ///< the verified plan, in execution order
  std::vector<RoundRecord> rounds;
  std::vector<PutDownRecord> put_downs;
  SweptRegion target_path;          ///< swept volume of the path to the target (+ its volume)
  WorldState initial;
  PlanStats stats;
  /// True when the wall-clock safety cap (TampConfig::time_budget_s) ended the run: the result
  /// then depends on the machine's load, not only on the inputs.
  bool time_capped = false;
  /// What the plan assumes about space nobody has seen (MotionInterface::assumptions), e.g.
  /// "space hidden by OBJECT3 assumed free after it was moved: 120 voxels".
  std::vector<std::string> assumptions;
  /// Method::Optimal only: the bounds on the optimum and their certificate.
  std::optional<OptimumReport> optimum;
  bool success() const { return status == PlanStatus::Success; }
};

/// Runs Algorithm 1 on `scene`. The target is config.target_id or scene.target_id.
/// Throws octoclear::Error on bad input (no target, unknown target id, bad config);
/// every planning outcome is a status in the result.
PlanResult planClearance(const world_model::Scene& scene, const TampConfig& config,
                         MotionInterface& motion, TaskPlanner& task_planner);

/// The initial world state of a scene for a motion level (base, ready arm, object poses).
WorldState initialWorldState(const world_model::Scene& scene, const MotionInterface& motion);

}  // namespace octoclear::tamp
