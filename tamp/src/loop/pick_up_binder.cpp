#include "loop/binders.h"

#include <algorithm>
#include <sstream>

#include "loop/put_down_search.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp::loop {

Outcome PickUpBinder::bind(const GroundAction& a, const std::optional<std::string>& put_down_loc, int round,
                           RoundRecord& rr) {
  if (a.args.size() != 7) throw Error("task plan: PICKUP needs 7 arguments");
  const auto id = refs::objectId(a.args[0]);
  if (!id || !s_.scene.findObject(*id)) throw Error("task plan: PICKUP of unknown object " + a.args[0]);
  if (!(s_.world.base == s_.graspBase(*id))) {
    // ROBOT_GP_<obj> got a new value after a failed pick (the robot already stands at that
    // symbol): move there first.
    std::vector<GroundAction> mv{{"MOVEBASE", {s_.sym.robot_at, refs::graspBase(*id), refs::baseMotionToGrasp(*id)}}};
    const Outcome o = move_base_.bind(mv, 0, round, rr);
    if (o != Outcome::Verified) return o;
  }
  bool moved_base = false;
  const MotionResult r = pickPath(*id, moved_base);
  if (moved_base && r.status == MotionStatus::Ok) {
    rr.outcome = "PICKUP " + a.args[0] + " has a free path from another base pose; moving there";
    return Outcome::Replan;
  }
  if (r.status == MotionStatus::Blocked) {
    std::ostringstream os;
    os << "PICKUP " << a.args[0] << " blocked by";
    for (int b : r.blockers) os << " " << refs::object(b);
    if (moved_base) os << " (from another base pose, where the fewest objects are in the way)";
    rr.outcome = os.str();
    learner_.learn(*id, r, rr);
    return Outcome::Replan;
  }
  if (r.status == MotionStatus::Unreachable && s_.grasp_bases.count(*id) && s_.grasp_bases[*id].size() > 1) {
    // Not from this base: stand elsewhere and plan again.
    s_.grasp_bases[*id].erase(s_.grasp_bases[*id].begin());
    rr.outcome = "PICKUP " + a.args[0] + " out of reach from this base; trying another base pose";
    return Outcome::Replan;
  }
  if (r.status == MotionStatus::Unreachable && *id != s_.goal.target_id && breakCycle(a, *id, r, rr))
    return Outcome::Replan;
  if (r.status == MotionStatus::Unreachable && *id != s_.goal.target_id && !s_.unmovable.count(*id)) {
    markUnmovable(a, *id, r, rr);
    return Outcome::Replan;
  }
  if (r.status != MotionStatus::Ok) {
    failPick(a, *id, r);
    rr.outcome = s_.res.reason;
    return Outcome::Failed;
  }
  if (put_down_loc && s_.cfg.clear_put_down_blockers && *id != s_.goal.target_id)
    if (const auto o = probePutDown(a, *id, r, *put_down_loc, rr)) return *o;
  return apply(a, round, *id, r);
}

std::optional<Outcome> PickUpBinder::probePutDown(const GroundAction& a, int id, const MotionResult& r,
                                                  const std::string& loc, RoundRecord& rr) {
  // The world as the pick will leave it (apply): id held where the arm ends.
  const WorldState now = s_.world;
  const long version = s_.world_version;
  s_.world.arm_q = r.trajectory.waypoints.back();
  s_.world.held_id = id;
  s_.world.X_GO = s_.motion.tcpPose(s_.world.base, s_.world.arm_q).inverse() * s_.world.X_WO.at(id);
  ++s_.world_version;
  std::string why;
  PutDownBlockers blockers;
  const std::optional<PendingPutDown> p = choosePutDown(s_, id, loc, /*allow_base_move=*/true, why, &blockers);
  s_.world = now;
  s_.world_version = version;
  if (p) {
    s_.pending[loc] = *p;  // the base move and the put-down after the pick take it
    return std::nullopt;
  }
  if (s_.budgetSpent()) {
    s_.failBudget();
    rr.outcome = s_.res.reason;
    return Outcome::Failed;
  }
  if (!blockers.cheapest.empty() && s_.put_down_learnings[id] < s_.cfg.max_put_down_blocker_learnings) {
    ++s_.put_down_learnings[id];
    ++s_.res.stats.put_down_blockers_learned;
    std::ostringstream os;
    os << "PICKUP " << a.args[0] << ": no put-down spot can be reached (" << why << "); the spot with the fewest blockers is blocked by";
    for (int b : blockers.cheapest) {
      os << " " << refs::object(b);
      s_.put_down_obstructs.insert({b, id});
    }
    rr.outcome = os.str() + ", which are cleared first";
    // Where the blockers stand is no clearance location while `id` stands where it is: an
    // object put back there would block its way off the table again.
    const Pose& X_WO_id = s_.world.X_WO.at(id);
    auto it = s_.put_down_blocked_spots.find(id);
    if (it == s_.put_down_blocked_spots.end() || !samePose(it->second.first, X_WO_id))
      it = s_.put_down_blocked_spots
               .insert_or_assign(id, std::make_pair(X_WO_id, SweptRegion::overTable(s_.scene.table, s_.cfg.ngr_resolution_m)))
               .first;
    for (int b : blockers.cheapest) it->second.second.addObject(s_.scene.findObject(b)->shape, s_.world.X_WO.at(b));
    learner_.addObstructs(id, blockers.cheapest, rr);
    return Outcome::Replan;
  }
  // Nowhere to put it down: it is not picked, so the robot never holds what it cannot put down.
  s_.fail(PlanStatus::NoClearanceLocation, why + " (" + a.args[0] + " was not picked up)");
  rr.outcome = s_.res.reason;
  return Outcome::Failed;
}

MotionResult PickUpBinder::pickPath(int id, bool& moved_base) {
  MotionResult r;
  auto it = s_.paths.find(id);
  if (it != s_.paths.end() && samePose(it->second.X_WO, s_.world.X_WO.at(id)) && it->second.base == s_.world.base &&
      s_.pickPathFree(id, it->second.result.trajectory) &&
      s_.pickGraspIssue(id, it->second.result, s_.world.base).empty()) {
    r = it->second.result;
    r.status = MotionStatus::Ok;
    r.blockers.clear();
    ++s_.res.stats.path_reuses;
  } else {
    for (int attempt = 0; attempt < 3; ++attempt) {
      r = s_.timedReach(id);
      if (!(s_.world.base == s_.graspBase(id))) {
        moved_base = true;  // another grasp base has fewer objects in the way
        break;
      }
      if (r.status != MotionStatus::Ok) break;
      // Hold the motion level's answer to the validator's rules; objects it touches after all
      // count as blockers, unless they wait for this object (then plan again, once).
      if (const std::string issue = s_.pickGraspIssue(id, r, s_.world.base); !issue.empty()) {
        // Breaks the validator's grasp rules: plan again (another seed), else unreachable.
        ++s_.res.stats.motion_rejected;
        r.status = MotionStatus::Unreachable;
        r.message = issue;
        continue;
      }
      const PathCheck c = s_.pickPathCheck(id, r.trajectory);
      if (c.free()) break;
      ++s_.res.stats.motion_rejected;
      const std::vector<int> fixed = s_.fixedFor(id);
      // The object itself touched before the approach, an object waiting for this one, or
      // the table: not a blocker to learn; plan again.
      bool cyclic = c.colliding_ids.empty();
      for (int b : c.colliding_ids)
        cyclic |= b == id || std::find(fixed.begin(), fixed.end(), b) != fixed.end();
      if (!cyclic) {
        r.status = MotionStatus::Blocked;
        r.blockers = c.colliding_ids;
        break;
      }
      r.status = MotionStatus::Unreachable;
      r.message = "the paths found touch objects that must stay, or the table";
    }
  }
  return r;
}

bool PickUpBinder::breakCycle(const GroundAction& a, int id, const MotionResult& r, RoundRecord& rr) {
  // A cycle: every path to this obstacle passes an object that waits (directly or through
  // others) for it to be moved. Break it at this obstacle: the objects it was learned to
  // obstruct get paths that avoid it, and it is moved only if it blocks something else.
  bool cycle = false;
  for (int b : r.fixed_in_way) cycle |= !s_.unmovable.count(b);
  std::set<int> waiting;
  for (const auto& [b, t, o] : s_.sym.obstructs)
    if (b == id) waiting.insert(o);
  if (cycle && !waiting.empty()) {
    std::string names, in_way;
    for (int o : waiting) {
      s_.avoid[o].insert(id);
      names += (names.empty() ? "" : ", ") + refs::object(o);
      learner_.dropObstructs(id, o, refs::object(o) + "'s path will avoid " + a.args[0], rr);
      s_.paths.erase(o);
      s_.probed.erase(o);
    }
    for (int b : r.fixed_in_way) in_way += (in_way.empty() ? "" : ", ") + refs::object(b);
    learner_.forgetIfFree(id, rr);
    learner_.reprobe(waiting, rr);
    ++s_.res.stats.cycles_broken;
    rr.outcome = "PICKUP " + a.args[0] + ": every path to it passes " + in_way +
                 ", which must stay while it is there; the paths to " + names + " will avoid it";
    return true;
  }
  return false;
}

void PickUpBinder::markUnmovable(const GroundAction& a, int id, const MotionResult& r, RoundRecord& rr) {
  // An obstacle that cannot be grasped stays where it is: forget what it obstructs, and let
  // the paths to those objects avoid it (they are planned again).
  s_.unmovable.insert(id);
  std::set<int> affected;
  for (auto f = s_.sym.obstructs.begin(); f != s_.sym.obstructs.end();) {
    if (std::get<0>(*f) == id) {
      affected.insert(std::get<2>(*f));
      f = s_.sym.obstructs.erase(f);
    } else {
      ++f;
    }
  }
  s_.sym.obstacles.erase(id);
  for (auto f = s_.sym.clearance.begin(); f != s_.sym.clearance.end();)
    f = std::get<1>(*f) == id ? s_.sym.clearance.erase(f) : std::next(f);
  for (int o : affected) {
    s_.paths.erase(o);
    s_.probed.erase(o);
  }
  learner_.reprobe(affected, rr);
  rr.outcome = "PICKUP " + a.args[0] + " impossible (" + std::string(toString(r.status)) +
               "); it stays, the paths past it are planned again";
  rr.learned.push_back("unmovable " + a.args[0]);
}

void PickUpBinder::failPick(const GroundAction& a, int id, const MotionResult& r) {
  const bool is_target = id == s_.goal.target_id;
  const std::string detail = std::string(toString(r.status)) + (r.message.empty() ? "" : ": " + r.message);
  if (r.status == MotionStatus::Timeout) {
    s_.fail(PlanStatus::MotionFailed, "the motion planner timed out on " + a.args[0] + " (" + detail + ")");
  } else if (is_target && !s_.unmovable.empty()) {
    std::string names;
    for (int u : s_.unmovable) names += (names.empty() ? "" : ", ") + refs::object(u);
    s_.fail(PlanStatus::ObstacleUnreachable, "the target " + a.args[0] + " cannot be reached without moving " + names +
                                              ", which cannot be grasped (" + detail + ")");
  } else {
    s_.fail(is_target ? PlanStatus::TargetUnreachable : PlanStatus::ObstacleUnreachable,
         (is_target ? "the target " : "the obstacle ") + a.args[0] +
             " cannot be grasped even with every other object moved (" + detail + ")");
  }
}

Outcome PickUpBinder::apply(const GroundAction& a, int round, int id, const MotionResult& r) {
  PlanAction act;
  act.kind = ActionKind::PickUp;
  act.name = "PICKUP";
  act.args = a.args;
  act.round = round;
  act.object_id = id;
  act.base = s_.world.base;
  act.arm_trajectory = r.trajectory;
  act.grasp_index = r.grasp_index;
  for (const auto& g : s_.graspsOf(id))
    if (g.index == r.grasp_index) act.grasp_kind = g.kind;
  act.X_OG = r.X_OG;
  act.X_WG = s_.world.X_WO.at(id) * r.X_OG;
  act.tcp_path_W = s_.tcpPath(s_.world.base, r.trajectory);
  s_.world.arm_q = r.trajectory.waypoints.back();
  s_.world.held_id = id;
  // The object sits in the gripper where the arm really ends (IK's residual included), as the
  // validator derives it, not at the nominal grasp.
  s_.world.X_GO = s_.motion.tcpPose(s_.world.base, s_.world.arm_q).inverse() * s_.world.X_WO.at(id);
  ++s_.world_version;
  ++s_.objects_version;
  s_.sym.held = id;
  s_.sym.location.erase(id);
  for (auto f = s_.sym.obstructs.begin(); f != s_.sym.obstructs.end();)
    f = std::get<0>(*f) == id ? s_.sym.obstructs.erase(f) : std::next(f);
  act.after = s_.world;
  s_.res.actions.push_back(std::move(act));
  return Outcome::Verified;
}

}  // namespace octoclear::tamp::loop
