#include "loop/loop_state.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "loop/put_down_policy.h"
#include "loop_rules.h"

namespace octoclear::tamp::loop {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

bool samePose(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() < 1e-9 &&
         (a.linear() - b.linear()).norm() < 1e-9;
}

LoopState::LoopState(const world_model::Scene& scene_in, const TampConfig& cfg_in, MotionInterface& motion_in,
                     const PutDownPolicy& policy_in)
    : scene(scene_in), cfg(cfg_in), motion(motion_in), policy(policy_in),
      rng(cfg_in.seed * 0x9E3779B97F4A7C15ull + 17) {}

std::vector<int> LoopState::fixedFor(int id) const {
  // Every object waiting (directly or transitively) for `id` to be moved, and the target.
  std::set<int> out, frontier{id};
  while (!frontier.empty()) {
    std::set<int> next;
    for (const auto& [b, t, o] : sym.obstructs)
      if (frontier.count(b) && !out.count(o) && o != id) {
        out.insert(o);
        next.insert(o);
      }
    frontier = next;
  }
  if (id != goal.target_id) out.insert(goal.target_id);
  for (int u : unmovable)
    if (u != id) out.insert(u);
  if (auto a = avoid.find(id); a != avoid.end()) out.insert(a->second.begin(), a->second.end());
  return {out.begin(), out.end()};
}

PathCheck LoopState::pickPathCheck(int id, const ArmTrajectory& t, const Pose2D& base) const {
  PathCheck out;
  if (t.waypoints.size() < 2 || !t.hasContact() || t.waypoints.front() != world.arm_q) {
    out.hits_static = true;
    return out;
  }
  WorldState now = world;
  now.base = base;
  const auto& w = t.waypoints;
  ArmTrajectory before{{w.begin(), w.begin() + t.contact_begin + 1}};
  ArmTrajectory contact{{w.begin() + t.contact_begin, w.begin() + t.contact_end + 1}};
  ArmTrajectory after{{w.begin() + t.contact_end, w.end()}};
  WorldState without = now;
  without.X_WO.erase(id);
  std::set<int> ids;
  auto add = [&](const PathCheck& c) {
    ids.insert(c.colliding_ids.begin(), c.colliding_ids.end());
    out.hits_static |= c.hits_static;
  };
  if (before.waypoints.size() >= 2) add(motion.checkArmPath(now, before));
  add(motion.checkArmPath(without, contact));
  if (after.waypoints.size() >= 2) add(motion.checkArmPath(now, after));
  out.colliding_ids.assign(ids.begin(), ids.end());
  return out;
}

std::string LoopState::pickGraspIssue(int id, const MotionResult& r, const Pose2D& base) const {
  const ArmTrajectory& t = r.trajectory;
  if (t.waypoints.size() < 2) return "the pick has no arm trajectory";
  if (!contactAllowed(motion, base, t, ContactAt::End))
    return "the contact segment is misplaced or longer than the validator allows";
  if (std::string issue = jointLimitIssue(motion, t); !issue.empty()) return "the pick leaves the joint limits: " + issue;
  const Pose X_WG = motion.tcpPose(base, t.waypoints.back());
  const Pose& X_WO = world.X_WO.at(id);
  if (!closePose(X_WO.inverse() * X_WG, r.X_OG)) return "the arm ends away from the declared grasp (IK residual)";
  if (!tcpOnObject(scene.findObject(id)->shape, X_WO.inverse() * X_WG.translation()))
    return "the grasp is not on the object";
  return {};
}

bool LoopState::placeConsistent(const WorldState& w, int id, const MotionResult& pl) const {
  const auto& shape = scene.findObject(id)->shape;
  if (pl.trajectory.waypoints.size() < 2 || pl.trajectory.waypoints.front() != w.arm_q) return false;
  if (!motion.checkArmPath(w, pl.trajectory).free()) return false;
  // Where the gripper really leaves the object (the validator's derivation) must be the
  // declared put-down pose, position and orientation, upright on the table top.
  const Pose X_put = motion.tcpPose(w.base, pl.trajectory.waypoints.back()) * w.X_GO;
  if ((X_put.translation() - pl.X_WO_placed.translation()).norm() > 1e-3) return false;
  if (!closePose(X_put, pl.X_WO_placed)) return false;
  if (!upright(pl.X_WO_placed)) return false;
  if (!jointLimitIssue(motion, pl.trajectory).empty() || !jointLimitIssue(motion, pl.retreat).empty()) return false;
  if (std::abs(X_put.translation().z() - 0.5 * shape.height_m) > 4.9e-3) return false;
  if (std::abs(pl.X_WO_placed.translation().z() - 0.5 * shape.height_m) > 4.9e-3) return false;
  if (!placementFree(scene, w, id, pl.X_WO_placed, 0.0, 0.0)) return false;
  if (pl.retreat.empty()) return true;
  WorldState placed = w;
  placed.held_id.reset();
  placed.X_WO[id] = pl.X_WO_placed;
  const auto& r = pl.retreat.waypoints;
  if (r.front() != pl.trajectory.waypoints.back()) return false;
  if (!pl.retreat.hasContact()) return motion.checkArmPath(placed, pl.retreat).free();
  if (!contactAllowed(motion, w.base, pl.retreat, ContactAt::Start)) return false;
  WorldState without = placed;
  without.X_WO.erase(id);
  ArmTrajectory before{{r.begin(), r.begin() + pl.retreat.contact_begin + 1}};
  ArmTrajectory contact{{r.begin() + pl.retreat.contact_begin, r.begin() + pl.retreat.contact_end + 1}};
  ArmTrajectory rest{{r.begin() + pl.retreat.contact_end, r.end()}};
  return (before.waypoints.size() < 2 || motion.checkArmPath(placed, before).free()) &&
         motion.checkArmPath(without, contact).free() &&
         (rest.waypoints.size() < 2 || motion.checkArmPath(placed, rest).free());
}

MotionResult LoopState::timedReach(int id) {
  const auto t = Clock::now();
  WorldState w = world;
  w.base = graspBase(id);
  MotionResult r = motion.reach(w, id, graspsOf(id), query(w, id));
  // The first question about an object where it stands: when its path from the first grasp
  // base is blocked (or there is none), ask from its other grasp bases too and stand where
  // the fewest objects are in the way. Ties keep the earlier base (the home side first).
  // Without drive_around (grasp_base_by_blockers), only the bases on the home side: the robot
  // still clears from the side of the table it works from.
  const bool choose_base = cfg.drive_around || cfg.grasp_base_by_blockers;
  if (choose_base && r.status != MotionStatus::Ok && r.status != MotionStatus::Timeout) {
    auto& bases = grasp_bases[id];
    const auto seen = based.find(id);
    if (bases.size() > 1 && (seen == based.end() || !samePose(seen->second, world.X_WO.at(id)))) {
      based[id] = world.X_WO.at(id);
      auto cost = [](const MotionResult& m) {
        return m.status == MotionStatus::Ok        ? std::size_t{0}
               : m.status == MotionStatus::Blocked ? m.blockers.size()
                                                   : std::numeric_limits<std::size_t>::max();
      };
      std::size_t best = 0;
      for (std::size_t k = 1; k < bases.size() && cost(r) > 0 && !budgetSpent(); ++k) {
        if (!cfg.drive_around && std::abs(wrapAngle(bases[k].yaw - home.yaw)) > 1e-6) continue;
        WorldState wk = world;
        wk.base = bases[k];
        MotionResult rk = motion.reach(wk, id, graspsOf(id), query(wk, id));
        ++res.stats.grasp_base_queries;
        if (rk.status == MotionStatus::Timeout || cost(rk) >= cost(r)) continue;
        r = std::move(rk);
        best = k;
      }
      if (best > 0) {
        std::rotate(bases.begin(), bases.begin() + static_cast<std::ptrdiff_t>(best),
                    bases.begin() + static_cast<std::ptrdiff_t>(best) + 1);
        w.base = bases.front();
        ++res.stats.grasp_bases_chosen;
      }
    }
  }
  // The paper's method leaves an obstacle where it was cleared to: a path that would need one
  // moved again (the NGR could not know this path: it was found later, from another base or
  // around a cycle) is planned again with the cleared obstacles standing, and kept when one
  // exists.
  std::vector<int> cleared;
  for (int pass = 0; pass < 3 && policy.keepsClearedObstaclesStanding() && r.status == MotionStatus::Blocked; ++pass) {
    bool more = false;
    for (int b : r.blockers)
      if (b != goal.target_id && sym.put_downs.count(b) && sym.put_downs.at(b) > 0 &&
          std::find(cleared.begin(), cleared.end(), b) == cleared.end()) {
        cleared.push_back(b);
        more = true;
      }
    if (!more || budgetSpent()) break;
    MotionResult around = motion.reach(w, id, graspsOf(id), query(w, id, cleared));
    if (around.status != MotionStatus::Ok && around.status != MotionStatus::Blocked) break;
    r = std::move(around);
    ++res.stats.paths_around_cleared;
  }
  res.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
  if (r.status == MotionStatus::Ok || r.status == MotionStatus::Blocked) {
    StoredPath p;
    p.X_WO = world.X_WO.at(id);
    p.base = w.base;
    p.result = r;
    paths[id] = std::move(p);
  }
  return r;
}

const Pose2D& LoopState::graspBase(int id) {
  auto it = grasp_bases.find(id);
  if (it == grasp_bases.end() || it->second.empty()) {
    const auto c = graspBaseCandidates(scene.table, home, world.X_WO.at(id).translation(), motion);
    it = grasp_bases.insert_or_assign(id, c).first;
  }
  return it->second.front();
}

}  // namespace octoclear::tamp::loop
