#include "octoclear/tamp/plan.h"

#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

const char* toString(Method m) {
  switch (m) {
    case Method::Ngr: return "ngr";
    case Method::Srivastava: return "srivastava";
    case Method::Dogar: return "dogar";
    case Method::Optimal: return "optimal";
  }
  return "?";
}

Method methodFromString(const std::string& s) {
  if (s == "ngr") return Method::Ngr;
  if (s == "srivastava") return Method::Srivastava;
  if (s == "dogar") return Method::Dogar;
  if (s == "optimal") return Method::Optimal;
  throw Error("unknown method '" + s + "': expected ngr, srivastava, dogar or optimal");
}

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Success: return "success";
    case PlanStatus::TargetUnreachable: return "target_unreachable";
    case PlanStatus::ObstacleUnreachable: return "obstacle_unreachable";
    case PlanStatus::NoClearanceLocation: return "no_clearance_location";
    case PlanStatus::TaskPlannerFailed: return "task_planner_failed";
    case PlanStatus::BudgetExhausted: return "budget_exhausted";
    case PlanStatus::ReplanLimit: return "replan_limit";
    case PlanStatus::MotionFailed: return "motion_failed";
  }
  return "?";
}

const char* toString(ActionKind k) {
  switch (k) {
    case ActionKind::MoveBase: return "MOVEBASE";
    case ActionKind::PickUp: return "PICKUP";
    case ActionKind::PutDownGeneral: return "PUTDOWNGENERAL";
    case ActionKind::PutDownForClearance: return "PUTDOWNFORCLEARANCE";
  }
  return "?";
}

}  // namespace octoclear::tamp
