#pragma once
/// The plan validator: replays a plan on the scene, independently of the planner (it shares
/// only the geometry primitives of footprint.h, the collision and kinematics queries of the
/// motion level and the rules of plan_rules.h), and says which step breaks which rule:
/// - format: every configuration has the arm's number of joints;
/// - initial-state: the plan starts from the scene (base, objects, arm ready, gripper empty);
/// - joint-limits: every waypoint of every arm trajectory is within the joints' position
///   limits (so is every segment: it is linear in joint space, and continuous joints have none);
///   a trajectory that breaks them is not checked for collisions or contact;
/// - collision / static-collision / self-collision: no arm or base path touches a movable
///   object (a pick's final approach and a retreat's departure may touch their own object, see
///   contact), the table, a wall, the static map, or the robot's own body (the URDF's
///   adjacent-link pairs excluded);
/// - contact: the part where the gripper may touch its own object ends the pick or starts the
///   retreat, and is no longer than the approach the motion level plans (plus a margin);
/// - continuity: every trajectory starts where the last one ended, in joint space and in the
///   TCP's pose, and every base move starts where the base is;
/// - sequence: picks with an empty gripper, put-downs of the held object, no missing motion;
/// - grasp: the TCP at the end of a pick is the declared grasp and lies on the object;
/// - support: no object is picked while another rests on it (stacks are cleared top down);
/// - held-object: the held object moves with the gripper and ends where the plan puts it;
/// - put-down: on the table's support region, upright, at the table top, overlapping nothing;
/// - state: the world after each step is the one the plan claims;
/// - goal: the target is held (or in the goal region) at the end.
#include <string>
#include <vector>

#include "octoclear/tamp/plan.h"
#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/plan_rules.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// The names of the rules (ValidationIssue::rule), as listed in the file comment.
namespace rule {
inline constexpr const char* kFormat = "format";
inline constexpr const char* kInitialState = "initial-state";
inline constexpr const char* kJointLimits = "joint-limits";
inline constexpr const char* kCollision = "collision";
inline constexpr const char* kStaticCollision = "static-collision";
inline constexpr const char* kSelfCollision = "self-collision";
inline constexpr const char* kContact = "contact";
inline constexpr const char* kContinuity = "continuity";
inline constexpr const char* kSequence = "sequence";
inline constexpr const char* kGrasp = "grasp";
inline constexpr const char* kSupport = "support";
inline constexpr const char* kHeldObject = "held-object";
inline constexpr const char* kPutDown = "put-down";
inline constexpr const char* kState = "state";
inline constexpr const char* kGoal = "goal";
}  // namespace rule

/// One reason a plan is rejected.
struct ValidationIssue {
  int step = 0;          ///< 1-based action number; 0 for the plan as a whole
  std::string message;   ///< what is wrong, with the values involved
  std::string rule;      ///< which rule (validator::rule), e.g. "joint-limits"
};

/// The validator's verdict.
struct ValidationReport {
  bool valid = false;
  std::vector<ValidationIssue> issues;
  /// "valid" or the first issues, one per line ("step N [rule]: message").
  std::string summary() const;
  /// Every issue, one per line, in the same form.
  std::string fullText() const;
  /// True when some issue at `step` names `rule`.
  bool names(int step, const std::string& rule) const;
};

/// Tolerances and what the goal is. The tolerance defaults are plan_rules::Tolerances{}'s,
/// which the clearance loop holds every motion answer to.
struct ValidatorConfig {
  double position_tolerance_m = plan_rules::Tolerances{}.position_tolerance_m;  ///< poses that must agree
  double angle_tolerance_rad = plan_rules::Tolerances{}.angle_tolerance_rad;
  double table_height_tolerance_m = 5e-3;  ///< a put-down object's bottom on the table top
  double overlap_gap_m = 0.0;           ///< min clearance between objects after a put-down
  /// Upper bound of the TCP travel in which the gripper may touch its own object (a pick's
  /// final approach, a retreat's departure), metres; the limit applied is the motion level's
  /// own approach (MotionInterface::contactTravelM) plus contact_margin_m, at most this.
  double max_contact_travel_m = plan_rules::Tolerances{}.max_contact_travel_m;
  double contact_margin_m = plan_rules::Tolerances{}.contact_margin_m;  ///< metres
  /// How far past a joint limit a waypoint may be, in the joint's units (rounding only).
  double joint_limit_tolerance = plan_rules::Tolerances{}.joint_limit_tolerance;
  bool require_goal = true;             ///< the target held (or in the goal region) at the end
  const GoalRegion* goal_region = nullptr;  ///< when the goal is a region
  /// The rules' tolerances as plan_rules takes them.
  plan_rules::Tolerances tolerances() const {
    plan_rules::Tolerances t;
    t.position_tolerance_m = position_tolerance_m;
    t.angle_tolerance_rad = angle_tolerance_rad;
    t.max_contact_travel_m = max_contact_travel_m;
    t.contact_margin_m = contact_margin_m;
    t.joint_limit_tolerance = joint_limit_tolerance;
    return t;
  }
};

/// Replays `plan` (as read from plan.json) on `scene` with `geometry` supplying the
/// collision and forward-kinematics queries. Never throws for a bad plan (that is an issue);
/// throws octoclear::Error only when the scene itself is unusable.
ValidationReport validatePlan(const world_model::Scene& scene, const PlanResult& plan,
                              const MotionInterface& geometry, const ValidatorConfig& config = {});

}  // namespace octoclear::tamp
