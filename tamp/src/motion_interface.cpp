#include "octoclear/tamp/motion_interface.h"

#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

GraspSet graspSetFromString(const std::string& s) {
  if (s == "side") return GraspSet::Side;
  if (s == "top") return GraspSet::Top;
  if (s == "all") return GraspSet::All;
  throw Error("unknown grasp set '" + s + "': expected side, top or all");
}

const char* toString(GraspSet g) {
  switch (g) {
    case GraspSet::Side: return "side";
    case GraspSet::Top: return "top";
    case GraspSet::All: return "all";
  }
  return "?";
}

const char* toString(MotionStatus s) {
  switch (s) {
    case MotionStatus::Ok: return "ok";
    case MotionStatus::Blocked: return "blocked";
    case MotionStatus::Unreachable: return "unreachable";
    case MotionStatus::Timeout: return "timeout";
  }
  return "?";
}

}  // namespace octoclear::tamp
