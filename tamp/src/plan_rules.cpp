#include "octoclear/tamp/plan_rules.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "octoclear/tamp/footprint.h"

namespace octoclear::tamp::plan_rules {

bool closePose(const Pose& a, const Pose& b, const Tolerances& tol) {
  if (!((a.translation() - b.translation()).norm() <= tol.position_tolerance_m)) return false;
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) <= tol.angle_tolerance_rad;
}

bool closeBase(const Pose2D& a, const Pose2D& b, const Tolerances& tol) {
  return std::hypot(a.x - b.x, a.y - b.y) <= tol.position_tolerance_m &&
         std::abs(wrapAngle(a.yaw - b.yaw)) <= tol.angle_tolerance_rad;
}

bool sameConfiguration(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= 1e-6)) return false;
  return true;
}

bool tcpOnObject(const world_model::Shape& shape, const Vec3& p_O, const Tolerances& tol) {
  return std::abs(p_O.z()) <= 0.5 * shape.height_m + tol.position_tolerance_m &&
         footprintContains(footprintOf(shape, Pose::Identity()), p_O.head<2>(), tol.position_tolerance_m);
}

bool upright(const Pose& X_WO, const Tolerances& tol) {
  return X_WO.linear().col(2).z() >= std::cos(tol.angle_tolerance_rad);
}

double contactTravelLimitM(const MotionInterface& motion, const Tolerances& tol) {
  return std::min(tol.max_contact_travel_m, motion.contactTravelM() + tol.contact_margin_m);
}

double tcpTravelM(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, int first, int last) {
  double d = 0.0;
  for (int i = first; i < last; ++i)
    d += (motion.tcpPose(base, t.waypoints[static_cast<std::size_t>(i + 1)]).translation() -
          motion.tcpPose(base, t.waypoints[static_cast<std::size_t>(i)]).translation())
             .norm();
  return d;
}

std::string contactIssue(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, ContactAt at,
                         const Tolerances& tol) {
  if (!t.hasContact()) return {};  // none declared: the whole path is checked against every object
  const int n = static_cast<int>(t.waypoints.size());
  std::ostringstream os;
  if (t.contact_end >= n) {
    os << "the contact segment [" << t.contact_begin << ", " << t.contact_end << "] is not a part of the "
       << n << " waypoints";
    return os.str();
  }
  if (at == ContactAt::End && t.contact_end != n - 1) {
    os << "the contact segment [" << t.contact_begin << ", " << t.contact_end << "] must end the path (waypoint "
       << n - 1 << ")";
    return os.str();
  }
  if (at == ContactAt::Start && t.contact_begin != 0) {
    os << "the contact segment [" << t.contact_begin << ", " << t.contact_end << "] must start the path (waypoint 0)";
    return os.str();
  }
  const double d = tcpTravelM(motion, base, t, t.contact_begin, t.contact_end);
  const double limit = contactTravelLimitM(motion, tol);
  if (!(d <= limit)) {
    os << "the gripper travels " << d << " m in contact with its object (at most " << limit << " m: the "
       << motion.contactTravelM() << " m approach planned plus " << tol.contact_margin_m << " m)";
    return os.str();
  }
  return {};
}

bool contactAllowed(const MotionInterface& motion, const Pose2D& base, const ArmTrajectory& t, ContactAt at,
                    const Tolerances& tol) {
  return contactIssue(motion, base, t, at, tol).empty();
}

std::string jointLimitIssue(const JointLimits& limits, const std::vector<double>& q, const Tolerances& tol) {
  for (std::size_t i = 0; i < q.size() && i < limits.names.size(); ++i) {
    if (limits.continuous[i]) continue;
    if (q[i] < limits.lower[i] - tol.joint_limit_tolerance || q[i] > limits.upper[i] + tol.joint_limit_tolerance) {
      std::ostringstream os;
      os << "joint " << limits.names[i] << " at " << q[i] << " is outside its limits [" << limits.lower[i] << ", "
         << limits.upper[i] << "]";
      return os.str();
    }
  }
  return {};
}

}  // namespace octoclear::tamp::plan_rules
