#include "octoclear/tamp/motion_interface.h"

namespace octoclear::tamp {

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
