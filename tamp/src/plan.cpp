#include "octoclear/tamp/plan.h"

#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

const char* toString(Method m) {
  switch (m) {
    case Method::Ngr: return "ngr";
    case Method::Srivastava: return "srivastava";
    case Method::Dogar: return "dogar";
    case Method::DogarWaiting: return "dogar-waiting";
    case Method::Optimal: return "optimal";
  }
  return "?";
}

Method methodFromString(const std::string& s) {
  if (s == "ngr") return Method::Ngr;
  if (s == "srivastava") return Method::Srivastava;
  if (s == "dogar") return Method::Dogar;
  if (s == "dogar-waiting") return Method::DogarWaiting;
  if (s == "optimal") return Method::Optimal;
  throw Error("unknown method '" + s + "': expected ngr, srivastava, dogar, dogar-waiting or optimal");
}

const char* toString(PutDownRegion r) {
  switch (r) {
    case PutDownRegion::None: return "none";
    case PutDownRegion::FullNgr: return "full_ngr";
    case PutDownRegion::TargetNgr: return "target_ngr";
    case PutDownRegion::TargetAndWaitingNgr: return "target_and_waiting_ngr";
    case PutDownRegion::RelaxedToTargetNgr: return "relaxed_target_ngr";
  }
  return "?";
}

PutDownRegion putDownRegionFromString(const std::string& s) {
  for (PutDownRegion r : {PutDownRegion::None, PutDownRegion::FullNgr, PutDownRegion::TargetNgr,
                          PutDownRegion::TargetAndWaitingNgr, PutDownRegion::RelaxedToTargetNgr})
    if (s == toString(r)) return r;
  throw Error("unknown put-down region '" + s +
              "': expected none, full_ngr, target_ngr, target_and_waiting_ngr or relaxed_target_ngr");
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
    case PlanStatus::Timeout: return "timeout";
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
