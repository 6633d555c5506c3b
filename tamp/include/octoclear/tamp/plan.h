#pragma once
/// What a run of the clearance loop produces: the verified plan (PlanAction), its statistics
/// (PlanStats), the rounds of Algorithm 1 (RoundRecord), the put-down geometry kept for
/// pictures (PutDownRecord) and the outcome (PlanResult). The planner (clearance_planner.h)
/// writes it; the validator (validator.h) and the plan files (plan_io.h) read it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/optimal_report.h"
#include "octoclear/tamp/swept_region.h"

namespace octoclear::tamp {

/// How obstacles are put down; everything else is shared.
enum class Method {
  Ngr,         ///< the paper's: clearance locations outside the full NGR
  Srivastava,  ///< baseline: plain put-down at a random free placement location, no obstacle facts
  Dogar,       ///< baseline (Dogar and Srinivasa 2012): the NGR is the target's part only
  /// The target's part of the NGR plus the path and volume of the obstacle the put-down
  /// clears for (the obstacle waiting for it).
  DogarWaiting,
  Optimal,     ///< the exact optimum with a certificate plan (optimal.h, planOptimal)
};
/// "ngr", "srivastava", "dogar", "dogar-waiting", "optimal".
const char* toString(Method m);
/// Parses "ngr", "srivastava", "dogar", "dogar-waiting", "optimal". Throws octoclear::Error
/// naming the value otherwise.
Method methodFromString(const std::string& s);

/// Which region admitted a put-down spot (the spot lies outside it).
enum class PutDownRegion {
  None,                 ///< no region: a method without an NGR (srivastava), or the goal region
  FullNgr,              ///< the full NGR: the target's part and every known obstacle's (ngr)
  TargetNgr,            ///< the target's part of the NGR only (dogar)
  TargetAndWaitingNgr,  ///< the target's part and the waiting obstacle's (dogar-waiting)
  /// Relaxed: no spot outside the method's region was free or reachable, so the target's part
  /// and the path of the object the put-down clears for admitted it (TampConfig::relax_ngr_when_full).
  RelaxedToTargetNgr,
};
/// "none", "full_ngr", "target_ngr", "target_and_waiting_ngr", "relaxed_target_ngr".
const char* toString(PutDownRegion r);
/// Parses the names toString(PutDownRegion) writes. Throws octoclear::Error otherwise.
PutDownRegion putDownRegionFromString(const std::string& s);

/// An axis-aligned goal region on the table (W, metres) where the target must be put down.
struct GoalRegion {
  Vec2 min_W = Vec2::Zero();
  Vec2 max_W = Vec2::Zero();
};

/// How a run ended.
enum class PlanStatus {
  Success,               ///< the goal holds after the verified plan
  TargetUnreachable,     ///< no grasp of the target is reachable even with every object moved
  ObstacleUnreachable,   ///< an obstacle that must be moved cannot be grasped itself
  NoClearanceLocation,   ///< nowhere to put an obstacle down
  TaskPlannerFailed,     ///< the task planner found no plan (unsolvable or timed out)
  BudgetExhausted,       ///< the deterministic motion-call budget (max_motion_calls) was spent
  ReplanLimit,           ///< too many replanning rounds
  MotionFailed,          ///< a base move or other motion failed for another reason
  Timeout,               ///< the wall-clock budget (time_budget_s) ran out: search, pose generation or drawing
};
/// Every status, in declaration order (readers look names up here).
inline constexpr PlanStatus kAllPlanStatuses[] = {
    PlanStatus::Success,         PlanStatus::TargetUnreachable, PlanStatus::ObstacleUnreachable,
    PlanStatus::NoClearanceLocation, PlanStatus::TaskPlannerFailed, PlanStatus::BudgetExhausted,
    PlanStatus::ReplanLimit,     PlanStatus::MotionFailed,      PlanStatus::Timeout};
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
  PutDownRegion put_down_region = PutDownRegion::None;  ///< PutDown: the region that admitted the spot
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
  /// Put-down actions of the plan whose spot only the target's part of the NGR admitted
  /// (put_down_region relaxed_target_ngr): the full NGR had no free or reachable spot.
  int ngr_relaxed = 0;
  /// Put-down paths found blocked by movable objects before a pick: their blockers learned as
  /// obstructs facts of the object to be picked (TampConfig::clear_put_down_blockers).
  int put_down_blockers_learned = 0;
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

}  // namespace octoclear::tamp
