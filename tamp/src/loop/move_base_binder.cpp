#include "loop/binders.h"
#include "loop/put_down_search.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp::loop {

Outcome MoveBaseBinder::bind(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr) {
  const GroundAction& a = plan[i];
  if (a.args.size() != 3) throw Error("task plan: MOVEBASE needs 3 arguments");
  const std::string& to = a.args[1];
  Pose2D goal = s_.home;
  if (to.rfind("ROBOT_GP_", 0) == 0) {
    if (auto id = refs::objectId(to.substr(9)); id && s_.world.X_WO.count(*id)) goal = s_.graspBase(*id);
  }
  BaseMoveResult mb;
  bool have_move = false;
  if (to.rfind("ROBOT_PDP_", 0) == 0) {
    const std::string loc = to.substr(10);
    // The put-down that follows decides where the base goes.
    int obj = s_.sym.held ? *s_.sym.held : -1;
    for (std::size_t k = i + 1; k < plan.size(); ++k)
      if (!plan[k].args.empty() && plan[k].args.back() == loc) {
        if (auto id = refs::objectId(plan[k].args[0])) obj = *id;
        break;
      }
    if (obj < 0) {
      s_.fail(PlanStatus::TaskPlannerFailed, "task plan moves the base to put down " + loc + " holding nothing");
      return Outcome::Failed;
    }
    std::string why;
    std::optional<PendingPutDown> p;
    const auto ahead = s_.pending.find(loc);
    if (ahead != s_.pending.end() && ahead->second.object_id == obj && ahead->second.world_version == s_.world_version)
      p = ahead->second;  // chosen before the pick, in this very world
    else
      p = choosePutDown(s_, obj, loc, /*allow_base_move=*/true, why);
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
    goal = p->candidate.base;
    mb = p->base_move;
    have_move = true;
    s_.pending[loc] = *p;
  }
  if (!have_move) {
    const auto t = Clock::now();
    mb = s_.motion.moveBase(s_.world, goal);
    if (mb.status == MotionStatus::Ok && !s_.baseConsistent(s_.world, mb, goal)) {
      mb.status = MotionStatus::Unreachable;
      mb.message = "the base path found touches the table or does not join the start and the goal";
      ++s_.res.stats.motion_rejected;
    }
    s_.res.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
  }
  if (mb.status != MotionStatus::Ok) {
    if (to.rfind("ROBOT_GP_", 0) == 0) {
      const auto id = refs::objectId(to.substr(9));
      if (id && s_.grasp_bases.count(*id) && s_.grasp_bases[*id].size() > 1) {
        // That base pose cannot be reached: try the next one for this object.
        s_.grasp_bases[*id].erase(s_.grasp_bases[*id].begin());
        rr.outcome = "MOVEBASE to " + to + " failed (" + mb.message + "); trying another base pose";
        return Outcome::Replan;
      }
    }
    s_.fail(PlanStatus::MotionFailed, "base move to " + to + " failed: " + mb.message);
    return Outcome::Failed;
  }
  PlanAction act;
  act.kind = ActionKind::MoveBase;
  act.name = "MOVEBASE";
  act.args = a.args;
  act.round = round;
  act.base_from = s_.world.base;
  act.base_to = goal;
  act.base_trajectory = mb.trajectory;
  act.arm_trajectory = mb.arm_before;
  if (!mb.arm_before.empty()) s_.world.arm_q = mb.arm_before.waypoints.back();
  s_.world.base = goal;
  s_.sym.robot_at = to;
  act.after = s_.world;
  s_.res.actions.push_back(std::move(act));
  // A base move keeps a pending put-down valid (it was planned from this very base).
  for (auto& [loc, p] : s_.pending) p.world_version = s_.world_version + 1;
  ++s_.world_version;
  return Outcome::Verified;
}

}  // namespace octoclear::tamp::loop
