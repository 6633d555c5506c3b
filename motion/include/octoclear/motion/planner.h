#pragma once
/// Motion planning (OMPL inside) for the TAMP loop: arm motions in joint space with the base
/// fixed, straight-line approach/retreat along the grasp axis, base moves on the floor, and the
/// paper's key query: reach(object) tells which movable objects block every way to grasp it.
/// Every call returns a status; none throws for an expected failure (only for misuse, such as
/// an unknown object id or a wrongly sized joint vector).
///
/// Typical TAMP use: one CollisionWorld per scene, one MotionPlanner on it; between calls move,
/// remove, attach or detach objects in the world; call reach() / place() many times.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/motion/collision_world.h"
#include "octoclear/motion/grasps.h"
#include "octoclear/motion/robot_model.h"

namespace octoclear::motion {

enum class ArmPlanStatus {
  Solved,             ///< a collision-free path (or: found, with blockers = none)
  NoIk,               ///< no (collision-free w.r.t. table/self/map) IK solution for any goal
  StartInCollision,   ///< the start collides with the table, itself or the static map
  GoalInCollision,    ///< every goal configuration collides with a fixed obstacle
  Timeout,            ///< the time budget ran out without a path
  Blocked,            ///< paths exist only through movable objects (see blocking ids)
};
/// "Solved", "NoIk", ...
const char* toString(ArmPlanStatus status);

/// A joint-space path of the arm, base fixed (waypoints: arm joints; first = start).
struct ArmPath {
  std::vector<JointVector> waypoints;
  /// Sum of joint-space distances between waypoints (rad/m, continuous joints wrapped).
  double length() const;
  bool empty() const { return waypoints.empty(); }
};

/// Planner settings.
struct PlannerConfig {
  std::string planner = "RRTConnect";  ///< OMPL planner: RRTConnect, RRT, RRTstar, PRM, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL
  /// Nominal budget per planning call, seconds. It is turned into a deterministic work limit
  /// (`max_checks`, or time_limit_s * checks_per_second state validity checks); the wall clock
  /// only caps a call at max(1 s, wall_cap_factor * time_limit_s) (see `time_capped` in the results).
  double time_limit_s = 1.0;
  bool simplify = true;                ///< greedy shortcutting of the found path (deterministic)
  double simplify_time_s = 0.02;       ///< unused (shortcutting is bounded by the path, not time); kept for compatibility
  /// Work limit of one OMPL call, counted in state validity checks (every configuration the
  /// sampler, the motion validator or the direct/ready tries check counts one). 0: derived as
  /// round(time_limit_s * checks_per_second). The same seed and world give the same path on
  /// any machine and under any load while this limit, not the wall-clock cap, ends the call.
  std::int64_t max_checks = 0;
  /// Rate that turns nominal seconds (time_limit_s, ReachRequest/PlaceRequest::avoid_time_s)
  /// into validity checks; about what one 2-core machine core does on a 40-object scene.
  double checks_per_second = 150000.0;
  /// Wall-clock safety cap of one call: max(1 s, wall_cap_factor * time_limit_s). Only a
  /// call this cap ends (result `time_capped`) can differ between runs.
  double wall_cap_factor = 10.0;
  std::uint64_t seed = 1;              ///< OMPL's RNG is seeded with this before every call
  /// Bound on any robot point's displacement between collision checks along a motion, metres.
  /// 1 cm: a link at least 1 cm thick cannot pass a 1 cm obstacle between two checks (the
  /// bound is conservative; real displacements are smaller).
  double max_step_m = 0.01;
  double approach_step_m = 0.005;      ///< Cartesian step of straight-line approach/retreat
  IkConfig ik;                         ///< IK for goals
  /// Range of the tree planners (0: OMPL's default).
  double range = 0.0;
};

/// A plan between configurations with the base fixed.
struct ArmPlanRequest {
  JointVector start;                   ///< arm joints
  std::vector<JointVector> goals;      ///< any of these; or use goal_pose
  std::optional<Pose> goal_pose_W;     ///< TCP goal in W (solved with collision-aware IK)
  CheckOptions check;                  ///< what counts as an obstacle
};

struct ArmPlanResult {
  ArmPlanStatus status = ArmPlanStatus::Timeout;  ///< Timeout: the work limit (or the wall cap) ran out
  ArmPath path;                        ///< start .. goal when Solved
  double planning_time_s = 0.0;        ///< wall time (informative only; never decides anything)
  std::int64_t validity_checks = 0;    ///< work done, in state validity checks
  bool time_capped = false;            ///< the wall-clock safety cap ended the call (result may vary)
};

/// A straight TCP line (approach or retreat), densely checked.
struct LinearResult {
  ArmPlanStatus status = ArmPlanStatus::NoIk;  ///< Solved, NoIk (IK failed along the line),
                                         ///< GoalInCollision (a fixed obstacle on the line),
                                         ///< StartInCollision
  ArmPath path;                          ///< from the start configuration to the end pose
  std::vector<int> object_ids;           ///< movable objects touched along it (not fatal)
};

/// Request of the key query: can the gripper reach a grasp of `object_id`, and if not, what blocks?
struct ReachRequest {
  int object_id = -1;
  GraspFamilies families = GraspFamilies::Side;
  GraspConfig grasp_config;
  std::vector<Grasp> grasps;       ///< explicit candidates; when empty, generated from the families
  std::optional<JointVector> start;  ///< arm start; default: the robot's home
  int paths_per_grasp = 1;         ///< planned paths per grasp (different seeds) while blocked
  /// When no path is free: try to plan around the movable objects, with this nominal budget per
  /// grasp (0 = skip; turned into checks_per_second * avoid_time_s validity checks, so the
  /// result is deterministic), for the `avoid_max_grasps` grasps with the fewest blockers.
  double avoid_time_s = 0.02;
  int avoid_max_grasps = 2;
  /// Check the approach (pre-grasp -> grasp) with the fingers open; the target may touch them.
  bool include_approach = true;
  /// Stop at the first grasp (in candidate order) with a collision-free path; false: evaluate
  /// every grasp and return the shortest free one.
  bool stop_at_first_free = true;
  /// Movable objects that must stay where they are (the caller's objects waiting for this
  /// one): the paths planned with the movable objects ignored avoid these, as fixed obstacles.
  std::vector<int> keep_ids;
  /// When > 0: the grasp configuration must let the gripper lift the object straight up this
  /// far. A grasp at the edge of the workspace that cannot lift is NoIk, one whose lift hits
  /// the table, a wall or the static map GoalInCollision: it could pick the object but never
  /// put it anywhere. Movable objects the arm touches on the way up (the object itself not
  /// attached yet) are blockers of the pick, as on the approach.
  double lift_m = 0.0;
};

/// What one candidate grasp gave.
struct GraspReport {
  Grasp grasp;
  ArmPlanStatus status = ArmPlanStatus::NoIk;
  std::vector<int> blocking_ids;   ///< movable objects on its best path (approach included)
  double path_length = 0.0;
};

struct ReachResult {
  ArmPlanStatus status = ArmPlanStatus::NoIk;  ///< Solved (free path), Blocked (names blockers),
                                         ///< NoIk, StartInCollision, GoalInCollision, Timeout
  std::vector<int> blocking_ids;   ///< of the chosen path, ascending (empty when Solved)
  std::optional<Grasp> grasp;      ///< chosen grasp (Solved or Blocked)
  ArmPath arm_path;                ///< start -> pre-grasp (joint space)
  ArmPath approach_path;           ///< pre-grasp -> grasp (straight TCP line)
  /// arm_path followed by approach_path (one trajectory; the pre-grasp is not repeated).
  ArmPath fullPath() const;
  std::vector<GraspReport> per_grasp;  ///< every candidate, in candidate order
  int motion_planner_calls = 0;
  double planning_time_s = 0.0;
  std::int64_t validity_checks = 0;  ///< work done by the OMPL calls, in state validity checks
  bool time_capped = false;          ///< some call was ended by the wall-clock cap (result may vary)
};

/// Request for a put-down: carry the held object to a put-down pose on the table.
struct PlaceRequest {
  Pose X_WO_goal = Pose::Identity();  ///< object centre at the put-down (upright on the table)
  std::optional<JointVector> start;   ///< default: the robot's home
  /// Extra yaw alternatives of the object about its axis tried at the goal (radians, added to
  /// the goal's yaw; the first entry 0 is the goal itself).
  std::vector<double> yaw_alternatives = {0.0, M_PI / 3, -M_PI / 3, 2 * M_PI / 3, -2 * M_PI / 3, M_PI};
  /// First try the yaw that points the gripper's approach from the arm's base at the
  /// put-down (and, for cylinders, +-30 and +-60 degrees around it), then yaw_alternatives.
  bool aim_from_arm_base = true;
  int paths_per_goal = 1;  ///< unused since put-downs plan around the objects (kept for callers)
  /// Put-down configurations that touch no object are planned to (around the objects) for at
  /// most this many yaws; further yaws are skipped.
  int max_planned_yaws = 2;
  /// Nominal budget of planning around the movable objects per goal (>= 0.005 s); turned into
  /// checks_per_second * avoid_time_s validity checks (deterministic).
  double avoid_time_s = 0.02;
  double lift_m = 0.05;               ///< first lift the object straight up this much (0: no lift)
  bool include_descent = true;        ///< plan to a pre-place above and go straight down
  double descent_m = 0.05;            ///< pre-place height above the put-down
  /// When no path around the objects is found: try a high carry (deterministic, no
  /// sampling): raise the object straight up until its bottom is `carry_clearance_m` above the
  /// tallest movable object, move across at that height, then descend vertically onto the
  /// put-down. Every part is checked against all movable objects.
  bool high_carry = true;
  double carry_clearance_m = 0.03;    ///< gap under the held object while carried high, metres
  /// When > 0: the put-down configuration must let the gripper back off this far along its
  /// approach axis after the release (the arm's reach and joint limits; objects are the
  /// caller's check). A put-down IK solution that cannot is replaced by one from the ready
  /// pose, and the yaw is dropped when that cannot either.
  double retreat_m = 0.0;
};

struct PlaceResult {
  ArmPlanStatus status = ArmPlanStatus::NoIk;
  std::vector<int> blocking_ids;
  Pose X_WO = Pose::Identity();       ///< the chosen put-down pose of the object
  ArmPath lift_path;                  ///< start -> lifted (straight up), empty when lift_m = 0
  ArmPath arm_path;                   ///< lifted -> pre-place
  ArmPath descent_path;               ///< pre-place -> place (straight down)
  /// lift, arm and descent paths joined (shared endpoints not repeated).
  ArmPath fullPath() const;
  int motion_planner_calls = 0;
  double planning_time_s = 0.0;
  std::int64_t validity_checks = 0;  ///< work done by the OMPL calls, in state validity checks
  bool time_capped = false;          ///< some call was ended by the wall-clock cap (result may vary)
};

/// A base move on the floor (SE(2)), arm fixed.
struct BasePlanRequest {
  Pose2D start;
  Pose2D goal;
  JointVector arm;                     ///< arm held at this configuration (default: home)
  /// Bounds of x and y, metres in W. Default: the table grown by 1.5 m on every side.
  std::optional<std::pair<Vec2, Vec2>> bounds;
  bool check_objects = false;          ///< also avoid movable objects (the arm tucked is above them)
};

struct BasePlanResult {
  ArmPlanStatus status = ArmPlanStatus::Timeout;
  std::vector<Pose2D> path;
  double planning_time_s = 0.0;
  std::int64_t validity_checks = 0;  ///< work done, in base-pose validity checks
  bool time_capped = false;          ///< the wall-clock safety cap ended the call (result may vary)
};

class PlaceSearch;
class ReachSearch;

/// Plans on a CollisionWorld; keeps no state between calls except scratch buffers, so the
/// world may be changed freely between calls. Not thread-safe (one planner per thread).
class MotionPlanner {
 public:
  /// The planner keeps a reference to `world`, which must outlive it.
  /// Throws octoclear::Error for an unknown planner name.
  MotionPlanner(CollisionWorld& world, PlannerConfig config = {});
  ~MotionPlanner();

  const PlannerConfig& config() const { return config_; }
  void setConfig(const PlannerConfig& config);
  CollisionWorld& world() { return world_; }

  /// Collision-aware IK for a TCP pose in W (table, self, map, and what options say).
  /// The solution is in result.q when result.status == IkStatus::Solved.
  IkResult ik(const Pose& X_WT, const JointVector& q_seed, const CheckOptions& options) const;

  /// Joint-space plan with the base fixed.
  ArmPlanResult planArm(const ArmPlanRequest& request);
  /// Straight TCP line from the TCP pose of q_start to X_WT_end (same orientation change
  /// interpolated), densely checked against fixed obstacles; objects touched are listed.
  LinearResult planLinear(const JointVector& q_start, const Pose& X_WT_end,
                          const CheckOptions& options);
  /// The key query (see ReachRequest). Throws octoclear::Error for an unknown object id.
  ReachResult reach(const ReachRequest& request);
  /// Put-down of the held object (throws octoclear::Error when nothing is held): lift, then
  /// for each yaw of PlaceRequest (the aimed one first) a pre-place configuration touching no
  /// object, a straight descent touching none, and a path around the objects (or a high
  /// carry). Solved only when every part is free; otherwise Blocked with the objects on the
  /// path planned with the movable objects ignored, or the reason nothing was found.
  PlaceResult place(const PlaceRequest& request);
  /// Base move (SE(2)); the whole robot is checked against the table and the map.
  BasePlanResult planBase(const BasePlanRequest& request);

  /// Names accepted by PlannerConfig::planner.
  static std::vector<std::string> plannerNames();

 private:
  friend class PlaceSearch;  // the stages of place() and reach() (planner.cpp)
  friend class ReachSearch;

  /// One arm plan from `start` to `goal` under `config` (the planner's own configuration is
  /// restored after), its work added to `result`'s motion_planner_calls, validity_checks and
  /// time_capped (a ReachResult or a PlaceResult).
  template <class Result>
  ArmPlanResult planArmCounted(const PlannerConfig& config, const JointVector& start, const JointVector& goal,
                               const CheckOptions& check, Result& result);
  /// The joint waypoints of planLinear's straight TCP line (arm kinematics only: IK from each
  /// waypoint to the next, no jumps); false when the line leaves the arm's reach or limits.
  bool followLine(const JointVector& q_start, const Pose& X_WT_end, std::vector<JointVector>& waypoints) const;
  /// planArm's free goals (the given ones and the IK solution of goal_pose_W) into `goals`; the
  /// status when there is none to plan to (NoIk, GoalInCollision). Throws for a wrong size.
  std::optional<ArmPlanStatus> armGoals(const ArmPlanRequest& request, const CheckOptions& opts,
                                     std::vector<JointVector>& goals) const;

  CollisionWorld& world_;
  PlannerConfig config_;
  /// The IK starts of the targets asked so far (ik()): the kinematics of a target asked again
  /// from the same seed are not solved again, only the collision filter runs again.
  struct IkMemo;
  mutable std::unique_ptr<IkMemo> ik_memo_;
};

}  // namespace octoclear::motion
