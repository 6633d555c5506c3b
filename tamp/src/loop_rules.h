#pragma once
// The rules a plan is held to (plan_rules.h), as the clearance loop applies them to every
// motion answer before it binds it (private to tamp/src): the same decisions the validator
// makes, so that the validator never rejects a plan the loop accepted.
#include <string>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/plan_rules.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp::loop {

using plan_rules::closeBase;
using plan_rules::closePose;
using plan_rules::ContactAt;
using plan_rules::contactAllowed;
using plan_rules::tcpOnObject;
using plan_rules::upright;

/// Why a trajectory leaves the motion level's joint limits ("" when every waypoint is within
/// them; segments are linear in joint space, so the waypoints decide).
inline std::string jointLimitIssue(const MotionInterface& motion, const ArmTrajectory& t) {
  const JointLimits limits = motion.jointLimits();
  for (const auto& q : t.waypoints)
    if (std::string issue = plan_rules::jointLimitIssue(limits, q); !issue.empty()) return issue;
  return {};
}

}  // namespace octoclear::tamp::loop
