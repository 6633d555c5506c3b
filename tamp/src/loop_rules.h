#pragma once
// The validator's rules as the clearance loop applies them to every motion answer before it
// binds it (private to tamp/src). The validator keeps its own replay of the same rules.
#include <cmath>

#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp::loop {

/// The validator's rules (validator.h defaults): the loop holds every motion answer to them
/// before binding it, so that the validator never rejects a plan the loop accepted.
inline const ValidatorConfig& rules() {
  static const ValidatorConfig c{};
  return c;
}
inline bool closePose(const Pose& a, const Pose& b) {
  if ((a.translation() - b.translation()).norm() > rules().position_tolerance_m) return false;
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) <= rules().angle_tolerance_rad;
}
inline bool closeBase(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y) <= rules().position_tolerance_m &&
         std::abs(wrapAngle(a.yaw - b.yaw)) <= rules().angle_tolerance_rad;
}
/// True when a TCP position (object frame) lies on the object, as the validator requires.
inline bool tcpOnObject(const world_model::Shape& shape, const Vec3& p_O) {
  return std::abs(p_O.z()) <= 0.5 * shape.height_m + rules().position_tolerance_m &&
         footprintContains(footprintOf(shape, Pose::Identity()), p_O.head<2>(), rules().position_tolerance_m);
}

/// The validator's rule for the part of a path where the gripper may touch its own object:
/// it ends the path or starts it, and the TCP travels at most max_contact_travel_m in it.
inline bool contactAllowed(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t) {
  if (!t.hasContact()) return true;
  const int n = static_cast<int>(t.waypoints.size());
  if (t.contact_end >= n || !(t.contact_end == n - 1 || t.contact_begin == 0)) return false;
  const double d = (motion.tcpPose(base, t.waypoints[t.contact_begin]).translation() -
                    motion.tcpPose(base, t.waypoints[t.contact_end]).translation()).norm();
  return d <= rules().max_contact_travel_m;
}

}  // namespace octoclear::tamp::loop
