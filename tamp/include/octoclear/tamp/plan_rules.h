#pragma once
/// The rules a plan is held to, in one place: the plan validator (validator.h) applies them
/// to a plan it replays, and the clearance loop applies the same ones to every motion answer
/// before it binds it, so that the validator never rejects a plan the loop accepted. Only the
/// decisions live here (what counts as the same pose, as a grasp on the object, as allowed
/// contact); each side keeps its own replay and geometry.
#include <string>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp::plan_rules {

/// The tolerances of the rules; ValidatorConfig's defaults are these.
struct Tolerances {
  double position_tolerance_m = 2e-3;  ///< two positions that must agree
  double angle_tolerance_rad = 0.02;   ///< two orientations that must agree
  /// Upper bound of the TCP travel, metres, in which the gripper may touch its own object,
  /// whatever the motion level: the longest approach any motion level plans (the robot's 0.10 m
  /// pre-grasp) plus contact_margin_m.
  double max_contact_travel_m = 0.11;
  /// Added to the motion level's own approach distance (MotionInterface::contactTravelM()),
  /// metres: its IK and interpolation residuals.
  double contact_margin_m = 0.01;
  /// How far a joint may be past its limit, in the joint's units (rad or m): rounding only.
  double joint_limit_tolerance = 1e-6;
};

/// True when the two poses agree within the position and angle tolerances.
bool closePose(const Pose& a, const Pose& b, const Tolerances& tol = {});
/// True when the two base poses agree within the position and angle tolerances.
bool closeBase(const Pose2D& a, const Pose2D& b, const Tolerances& tol = {});
/// True when the two configurations are the same (every joint within 1e-6).
bool sameConfiguration(const std::vector<double>& a, const std::vector<double>& b);
/// True when a TCP position p_O (in the object's frame) lies on the object: within its
/// footprint and its height, up to the position tolerance.
bool tcpOnObject(const world_model::Shape& shape, const Vec3& p_O, const Tolerances& tol = {});
/// True when an object standing at X_WO is upright (its z axis within the angle tolerance of W's).
bool upright(const Pose& X_WO, const Tolerances& tol = {});

/// Where a trajectory's contact segment must lie: at the end of a pick (the final approach),
/// at the start of a retreat (the departure).
enum class ContactAt { End, Start };
/// The longest TCP travel in contact allowed with `motion`, metres:
/// min(max_contact_travel_m, motion.contactTravelM() + contact_margin_m).
double contactTravelLimitM(const MotionInterface& motion, const Tolerances& tol = {});
/// The TCP's travel along waypoints first..last (the polyline through their TCP positions),
/// the base at `base`, metres.
double tcpTravelM(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, int first, int last);
/// Why the contact segment of `t` is not allowed ("" when it is, or when there is none): it
/// must lie at `at` and the TCP travel in it at most contactTravelLimitM().
std::string contactIssue(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, ContactAt at,
                         const Tolerances& tol = {});
/// contactIssue(...).empty().
bool contactAllowed(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, ContactAt at,
                    const Tolerances& tol = {});

/// Why configuration q is outside `limits` ("" when it is within): the first joint past its
/// limit, with its value and limit.
std::string jointLimitIssue(const JointLimits& limits, const std::vector<double>& q, const Tolerances& tol = {});

}  // namespace octoclear::tamp::plan_rules
