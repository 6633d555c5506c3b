#include "loop/binders.h"
#include "loop/put_down_search.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp::loop {

Outcome PutDownBinder::bind(const GroundAction& a, bool clearance, int round, RoundRecord& rr) {
  if (a.args.size() != (clearance ? 8u : 7u))
    throw Error(std::string("task plan: ") + (clearance ? "PUTDOWNFORCLEARANCE needs 8" : "PUTDOWNGENERAL needs 7") +
                " arguments");
  const auto id = refs::objectId(a.args[0]);
  if (!id || !s_.world.held_id || *s_.world.held_id != *id)
    throw Error("task plan: put-down of " + a.args[0] + " which the gripper does not hold");
  const std::string loc = a.args.back();
  std::optional<PendingPutDown> p;
  auto it = s_.pending.find(loc);
  if (it != s_.pending.end() && it->second.object_id == *id && it->second.world_version == s_.world_version &&
      it->second.candidate.base == s_.world.base)
    p = it->second;
  if (!p) {
    std::string why;
    p = choosePutDown(s_, *id, loc, /*allow_base_move=*/false, why);
    if (!p && s_.budgetSpent()) {
      s_.failBudget();
      rr.outcome = s_.res.reason;
      return Outcome::Failed;
    }
    if (!p) {
      s_.fail(PlanStatus::NoClearanceLocation, why);
      rr.outcome = why;
      return Outcome::Failed;
    }
  }
  s_.pending.erase(loc);
  PlanAction act;
  act.kind = clearance ? ActionKind::PutDownForClearance : ActionKind::PutDownGeneral;
  act.name = toString(act.kind);
  act.args = a.args;
  act.round = round;
  act.object_id = *id;
  if (clearance) {
    if (auto t = refs::objectId(a.args[1])) act.blocked_id = *t;
  }
  act.base = s_.world.base;
  act.arm_trajectory = p->place.trajectory;
  act.retreat_trajectory = p->place.retreat;
  act.X_WO_put = p->place.X_WO_placed;
  act.put_down_region = p->region;
  act.X_WG = act.X_WO_put * s_.world.X_GO.inverse();
  act.tcp_path_W = s_.tcpPath(s_.world.base, p->place.trajectory);
  for (const auto& v : s_.tcpPath(s_.world.base, p->place.retreat)) act.tcp_path_W.push_back(v);
  s_.world.X_WO[*id] = act.X_WO_put;
  s_.world.held_id.reset();
  s_.world.X_GO = Pose::Identity();
  if (!p->place.retreat.empty()) s_.world.arm_q = p->place.retreat.waypoints.back();
  else if (!p->place.trajectory.empty()) s_.world.arm_q = p->place.trajectory.waypoints.back();
  ++s_.world_version;
  ++s_.objects_version;
  s_.sym.held.reset();
  s_.sym.location[*id] = loc;
  ++s_.sym.put_downs[*id];
  if (clearance) {
    s_.sym.obstacles.erase(*id);
    for (auto f = s_.sym.clearance.begin(); f != s_.sym.clearance.end();)
      f = std::get<1>(*f) == *id ? s_.sym.clearance.erase(f) : std::next(f);
  }
  s_.probed.erase(*id);
  act.after = s_.world;
  s_.res.actions.push_back(std::move(act));
  return Outcome::Verified;
}

}  // namespace octoclear::tamp::loop
