#pragma once
/// The motion level as the TAMP loop sees it: a small interface that the real motion module
/// (motion_adapter.h) and scripted fakes (tests, point_arm_motion.h) implement.
///
/// Conventions. Every arm motion that picks starts from the arm's *ready* configuration; a
/// pick ends at the grasp configuration with the object attached; a put-down goes from the
/// grasp configuration to the put-down configuration with the object held, then the arm
/// retreats to ready with the gripper empty. A base move may first bring the arm back to
/// ready (BaseMoveResult::arm_before; with a held object: lifted first). Joint values
/// are in the units of the arm's joints (radians, metres); poses are in W.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/tamp/swept_region.h"
#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// An arm path: joint configurations in order, the base fixed, linear in joint space between
/// waypoints. Empty when nothing moves. The waypoints contact_begin .. contact_end (indices,
/// -1 when none) bound the part where the gripper may touch the action's own object: a pick's
/// final approach, a put-down's first retreat.
struct ArmTrajectory {
  std::vector<std::vector<double>> waypoints;
  int contact_begin = -1;
  int contact_end = -1;
  bool empty() const { return waypoints.empty(); }
  bool hasContact() const { return contact_begin >= 0 && contact_end > contact_begin; }
};

/// A base path on the floor: base poses in order, the arm fixed. Empty when nothing moves.
struct BaseTrajectory {
  std::vector<Pose2D> waypoints;
  bool empty() const { return waypoints.empty(); }
};

/// Which grasp families to generate (the paper's experiment: side only).
enum class GraspSet { Side, Top, All };
/// "side", "top", "all".
const char* toString(GraspSet g);
/// Parses "side", "top", "all". Throws octoclear::Error otherwise.
GraspSet graspSetFromString(const std::string& s);

/// One candidate grasp: the tool centre point's pose in the object's frame.
struct GraspCandidate {
  int index = 0;            ///< stable index among the object's candidates
  std::string kind;         ///< "side" or "top"
  Pose X_OG = Pose::Identity();
};

/// The concrete state of the world the motion level is asked about: the base, the arm, where
/// every movable object stands (by id) and what the gripper holds.
struct WorldState {
  Pose2D base;
  std::vector<double> arm_q;             ///< current arm configuration
  std::map<int, Pose> X_WO;              ///< every movable object's pose (a held one: where it is now)
  std::optional<int> held_id;            ///< object in the gripper
  Pose X_GO = Pose::Identity();          ///< held object in the TCP frame
};

/// Outcome of a motion query.
enum class MotionStatus {
  Ok,           ///< a collision-free motion was found
  Blocked,      ///< a motion exists when movable objects are ignored; `blockers` are in the way
  Unreachable,  ///< no motion even with every movable object ignored (no IK, out of reach)
  Timeout,      ///< the planner ran out of time
};

/// "ok", "blocked", "unreachable", "timeout".
const char* toString(MotionStatus s);

/// Options of one reach or place query.
struct MotionQuery {
  /// Movable objects the path must not pass through even when movables are ignored (the
  /// objects waiting for this one to be moved, so that no cycle is reported).
  std::vector<int> fixed_ids;
  /// Seed of the query's random choices (the loop derives it from the run's seed).
  unsigned seed = 0;
  double timeout_s = 0.5;
};

/// The answer of a reach (pick) or place (put-down) query.
struct MotionResult {
  MotionStatus status = MotionStatus::Unreachable;
  std::vector<int> blockers;      ///< sorted ids of movable objects in the way (Blocked)
  ArmTrajectory trajectory;       ///< the found path (also when Blocked: the one through blockers)
  ArmTrajectory retreat;          ///< place only: put-down configuration back to ready
  int grasp_index = -1;           ///< reach only: the candidate used
  Pose X_OG = Pose::Identity();   ///< reach only: the grasp used (TCP in object frame)
  Pose X_WO_placed = Pose::Identity();  ///< place only: where the object ends up (as asked, or
                                        ///< an alternative yaw the motion level chose)
  std::string message;            ///< why, for Unreachable/Timeout
  /// reach only, Unreachable: the objects that must stay (MotionQuery::fixed_ids) that every
  /// path found passes; empty when the object is out of reach whatever stands around it.
  std::vector<int> fixed_in_way;
};

/// The answer of a base move.
struct BaseMoveResult {
  MotionStatus status = MotionStatus::Unreachable;
  /// Arm motion before driving, the base still at the start (a held object lifted off the
  /// table and the arm brought back to ready, so that nothing is dragged across the table).
  /// Empty when the arm stays as it is.
  ArmTrajectory arm_before;
  BaseTrajectory trajectory;     ///< driven with the arm at the end of arm_before (or as it was)
  std::string message;
};

/// What a path touches: ids of movable objects it collides with, and whether it hits the
/// table, one of its walls or the static map.
/// `hits_static` covers every fixed obstacle, the robot's own body included; `hits_self` and
/// `hits_scene` say which (a motion level that cannot tell leaves both false).
struct PathCheck {
  std::vector<int> colliding_ids;
  bool hits_static = false;
  bool hits_self = false;    ///< a link (or the held object) touches the robot's own body
  bool hits_scene = false;   ///< the table, a wall or the static map is touched
  std::string self_contact;  ///< when hits_self: which parts touch, e.g. "r_forearm_link and base_link"
  bool free() const { return colliding_ids.empty() && !hits_static; }
};

/// Position limits of the arm's joints (the URDF's for a robot), in the joints' units
/// (radians, metres). A continuous joint has none. Empty when the motion level has no joints
/// with limits.
struct JointLimits {
  std::vector<std::string> names;  ///< joint names, in configuration order
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<bool> continuous;    ///< true: no limit (wraps around)
  bool empty() const { return names.empty(); }
};

/// The motion level. Implementations are constructed for one Scene (table, static map, object
/// shapes); object poses come with every query in a WorldState. Expected failures are
/// statuses; misuse (unknown object id) throws octoclear::Error.
class MotionInterface {
 public:
  virtual ~MotionInterface() = default;
  /// A short name for reports ("motion", "point-arm", ...).
  virtual std::string name() const = 0;
  /// The arm's ready configuration.
  virtual std::vector<double> readyConfiguration() const = 0;
  /// Candidate grasps for an object (paper 3.3: n rotations about the object's axis).
  virtual std::vector<GraspCandidate> grasps(const world_model::MovableObject& object,
                                             GraspSet set) const = 0;
  /// Plans from `state` (gripper empty, arm ready) to grasp `object_id` with one of `grasps`.
  /// Ok: a collision-free path. Blocked: with movable objects ignored (except
  /// query.fixed_ids) a path exists; the one touching the fewest objects is returned with
  /// them as blockers.
  virtual MotionResult reach(const WorldState& state, int object_id,
                             const std::vector<GraspCandidate>& grasps,
                             const MotionQuery& query) = 0;
  /// Plans from `state` (object held, arm at its grasp) to put the held object down at
  /// X_WO_goal (its pose on the table), then back to ready. Same statuses as reach.
  virtual MotionResult place(const WorldState& state, const Pose& X_WO_goal,
                             const MotionQuery& query) = 0;
  /// Moves the base to `goal`, the held object carried; the arm may first move to ready
  /// (BaseMoveResult::arm_before).
  virtual BaseMoveResult moveBase(const WorldState& state, const Pose2D& goal) = 0;
  /// True when the arm can reach point p_W (in W) from base pose `base` (the workspace).
  virtual bool inWorkspace(const Pose2D& base, const Vec3& p_W) const = 0;

  // Primitives the planner's NGR and the validator use.
  /// Adds the space swept by the arm (and the held object, if any) along `trajectory` from
  /// `base` into `region`.
  virtual void sweep(const Pose2D& base, const ArmTrajectory& trajectory,
                     const std::optional<std::pair<world_model::Shape, Pose>>& held_X_GO,
                     SweptRegion& region) const = 0;
  /// Tool centre point in W for an arm configuration with the base at `base` (forward kinematics).
  virtual Pose tcpPose(const Pose2D& base, const std::vector<double>& q) const = 0;
  /// What the arm (with state's held object attached) touches along `trajectory`, objects
  /// where `state` says they are; the held object itself is never reported.
  virtual PathCheck checkArmPath(const WorldState& state, const ArmTrajectory& trajectory) const = 0;
  /// What the robot touches moving its base along `trajectory`.
  virtual PathCheck checkBasePath(const WorldState& state, const BaseTrajectory& trajectory) const = 0;
  /// The assumptions a plan passing through `states` rests on (e.g. space hidden by an object
  /// assumed free once it was moved), one readable sentence each, in a fixed order. Default:
  /// none (a motion level that knows the whole scene).
  virtual std::vector<std::string> assumptions(const std::vector<WorldState>& states) const {
    (void)states;
    return {};
  }
  /// Number of planner calls made so far (reach, place, moveBase).
  virtual long calls() const = 0;

  // What the validator checks plans against (plan_rules.h); defaults suit a motion level
  // without joints or approach of its own.
  /// The arm's joint position limits. Default: none (empty).
  virtual JointLimits jointLimits() const { return {}; }
  /// The longest straight TCP travel, metres, of the approach (pre-grasp to grasp) or the
  /// departure (release to back-off) this motion level plans: the part of a path in which the
  /// gripper may touch its own object. Default 0.10 m (the robot's pre-grasp distance).
  virtual double contactTravelM() const { return 0.10; }
};

}  // namespace octoclear::tamp
