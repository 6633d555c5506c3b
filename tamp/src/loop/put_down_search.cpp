#include "loop/put_down_search.h"

#include <algorithm>
#include <map>

#include "grid_query.h"
#include "loop/ngr.h"
#include "loop/put_down_policy.h"
#include "octoclear/tamp/plan_rules.h"

namespace octoclear::tamp::loop {
namespace {

/// The candidate query of the run's placement grid.
CandidateQuery candidateQuery(const LoopState& s) { return gridQueryOf(s.cfg, s.cfg.max_put_down_attempts); }

/// Spots on a grid over the goal region (refined until one is free), with the base pose each needs.
std::vector<PutDownCandidate> goalCandidates(LoopState& s, int id, PutDownRecord& rec) {
  std::vector<PutDownCandidate> cands;
  const GoalRegion& g = *s.cfg.goal_region;
  const double z = 0.5 * s.scene.findObject(id)->shape.height_m;
  const double yaw = yawOf(s.world.X_WO.at(id));
  // The grid lies inside the region by the validator's position tolerance: the object ends
  // where the arm really leaves it (IK's residual included), up to that far from the spot, so
  // a spot on the region's edge could leave it just outside.
  const double inset = plan_rules::Tolerances{}.position_tolerance_m;
  Vec2 lo = g.min_W, hi = g.max_W;
  for (int k = 0; k < 2; ++k) {
    if (hi[k] - lo[k] > 2.0 * inset) {
      lo[k] += inset;
      hi[k] -= inset;
    } else {
      lo[k] = hi[k] = 0.5 * (lo[k] + hi[k]);
    }
  }
  for (int level = 0; level <= s.cfg.grid_refinements && cands.empty(); ++level) {
    const int n = 4 << level;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const Vec2 p = lo + Vec2((hi.x() - lo.x()) * j / n, (hi.y() - lo.y()) * i / n);
        const Pose X = poseFromXYZYaw(p.x(), p.y(), z, yaw);
        rec.considered_W.push_back(p);
        if (!placementFree(s.scene, s.world, id, X, 0.005, s.cfg.placement_gap_m)) continue;
        PutDownCandidate c;
        c.X_WO = X;
        const Vec3 p3(p.x(), p.y(), z);
        if (s.motion.inWorkspace(s.home, p3)) {
          c.base = s.home;
        } else {
          const auto bases = basePosesFor(s.scene.table, s.home, p, s.motion);
          if (bases.empty()) continue;
          c.base = bases.front();
          c.needs_base_move = true;
        }
        c.grid_level = level;
        cands.push_back(c);
      }
  }
  return cands;
}

/// Spots outside the policy's region (or, when none is free and the policy allows it, outside
/// the target's part of the NGR), in the policy's order.
std::vector<PutDownCandidate> clearanceCandidates(LoopState& s, int id, const std::string& loc, CandidateQuery& q,
                                                  PutDownRecord& rec, bool& relaxed) {
  std::vector<PutDownCandidate> cands;
  SweptRegion ngr;
  if (s.policy.randomOrder()) {
    q.random_order = true;
    q.rng = &s.rng;
  }
  if (auto region = s.policy.region(s, id, loc)) {
    ngr = std::move(*region);
    q.ngr = &ngr;
  }
  cands = putDownCandidates(s.scene, s.world, id, s.world.base, s.motion, q, &rec.considered_W);
  if (cands.empty() && s.policy.relaxesToTargetNgr() && s.cfg.relax_ngr_when_full) {
    ngr = targetAndWaitingNgr(s, id, loc);
    rec.considered_W.clear();
    cands = putDownCandidates(s.scene, s.world, id, s.world.base, s.motion, q, &rec.considered_W);
    relaxed = !cands.empty();
  }
  rec.ngr = ngr;
  q.ngr = nullptr;  // ngr ends here; the fallback's query names its own region
  return cands;
}

/// Asks the motion level for the candidates in turn (each group: workspace, with a base move,
/// the fallback, at most max_put_down_attempts); the first that passes the validator's rules.
std::optional<PendingPutDown> tryCandidates(LoopState& s, int id, const std::vector<PutDownCandidate>& cands,
                                            std::size_t n_primary, PutDownRegion primary, bool allow_base_move,
                                            std::string& why, PutDownBlockers* blockers) {
  const std::vector<int> fixed = s.fixedFor(id);
  int attempts = 0, blocked = 0;
  const auto t_motion = Clock::now();
  std::optional<PendingPutDown> found;
  // Each group (workspace, with a base move, the fallback) gets its own attempts, so that a
  // crowded workspace does not use up the tries before a base move is considered.
  std::map<int, int> group_attempts;
  for (std::size_t ci = 0; ci < cands.size(); ++ci) {
    const auto& c = cands[ci];
    if (s.budgetSpent()) break;
    const int group = ci >= n_primary ? 2 : (c.needs_base_move ? 1 : 0);
    if (group_attempts[group] >= s.cfg.max_put_down_attempts) continue;
    if (!(c.base == s.world.base) && !allow_base_move) continue;
    ++group_attempts[group];
    ++attempts;
    PendingPutDown p;
    p.object_id = id;
    p.candidate = c;
    WorldState w = s.world;
    if (!(c.base == s.world.base)) {
      p.base_move = s.motion.moveBase(s.world, c.base);
      if (p.base_move.status == MotionStatus::Ok && !s.baseConsistent(s.world, p.base_move, c.base)) {
        p.base_move.status = MotionStatus::Unreachable;
        ++s.res.stats.motion_rejected;
      }
      if (p.base_move.status != MotionStatus::Ok) continue;
      w.base = c.base;
      if (!p.base_move.arm_before.empty()) w.arm_q = p.base_move.arm_before.waypoints.back();
    } else {
      p.base_move.status = MotionStatus::Ok;
    }
    p.place = s.motion.place(w, c.X_WO, s.query(w, -1, {}, &c.X_WO));
    if (p.place.status == MotionStatus::Ok && !s.placeConsistent(w, id, p.place)) {
      p.place.status = MotionStatus::Blocked;  // the motion level's answer fails the validator's rules
      ++s.res.stats.motion_rejected;
    }
    if (p.place.status == MotionStatus::Ok) {
      p.world_version = s.world_version;
      p.region = ci >= n_primary ? PutDownRegion::RelaxedToTargetNgr : primary;
      found = p;
      break;
    }
    if (p.place.status == MotionStatus::Blocked) ++blocked;
    if (blockers && p.place.status == MotionStatus::Blocked && !p.place.blockers.empty() &&
        (blockers->cheapest.empty() || p.place.blockers.size() < blockers->cheapest.size())) {
      // Learnable when every blocker may be moved before `id`: not `id`, nothing waiting for it.
      bool movable = true;
      for (int b : p.place.blockers)
        movable &= b != id && std::find(fixed.begin(), fixed.end(), b) == fixed.end();
      if (movable) blockers->cheapest = p.place.blockers;
    }
  }
  s.res.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t_motion).count();
  if (!found)
    why = "none of the " + std::to_string(attempts) + " put-down locations tried for " + refs::object(id) +
          " could be reached (" + std::to_string(blocked) + " blocked)";
  return found;
}

}  // namespace

std::optional<PendingPutDown> choosePutDown(LoopState& s, int id, const std::string& loc, bool allow_base_move,
                                            std::string& why, PutDownBlockers* blockers) {
  const auto t_pose = Clock::now();
  CandidateQuery q = candidateQuery(s);
  const bool to_goal = s.goal.place_in_goal_region && loc == refs::goalLocation(s.goal.target_id);
  PutDownRecord rec;
  rec.object_id = id;
  bool relaxed = false;
  std::vector<PutDownCandidate> cands =
      to_goal ? goalCandidates(s, id, rec) : clearanceCandidates(s, id, loc, q, rec, relaxed);
  // Pose generation stops when the wall-clock budget is spent (the callers end the run with
  // timeout); it makes no motion calls, so the deterministic budget cannot run out here.
  auto spent = [&] {
    if (!s.timeUp()) return false;
    s.res.stats.pose_generation_s += std::chrono::duration<double>(Clock::now() - t_pose).count();
    return true;
  };
  if (spent()) return std::nullopt;
  const PutDownRegion primary = to_goal   ? PutDownRegion::None
                                : relaxed ? PutDownRegion::RelaxedToTargetNgr
                                          : s.policy.regionKind();
  // When every clearance location of the full NGR is taken or unreachable, the target's part
  // of the NGR and the path of the object this put-down clears for still keep those two paths
  // free (recorded as relaxed_target_ngr).
  std::vector<PutDownCandidate> fallback;
  if (!to_goal && s.policy.relaxesToTargetNgr() && s.cfg.relax_ngr_when_full) {
    SweptRegion t_ngr = targetAndWaitingNgr(s, id, loc);
    CandidateQuery q2 = q;
    q2.ngr = &t_ngr;
    for (const auto& c : putDownCandidates(s.scene, s.world, id, s.world.base, s.motion, q2, nullptr)) {
      bool dup = false;
      for (const auto& d : cands) dup |= (d.X_WO.translation() - c.X_WO.translation()).norm() < 1e-9;
      if (!dup) fallback.push_back(c);
    }
  }
  if (spent()) return std::nullopt;
  for (const auto& c : cands) rec.candidates_W.push_back(c.X_WO.translation().head<2>());
  s.res.stats.pose_generation_s += std::chrono::duration<double>(Clock::now() - t_pose).count();
  s.res.put_downs.push_back(std::move(rec));
  if (blockers) blockers->free_spot = !cands.empty();
  if (cands.empty()) {
    why = "no free " + std::string(s.policy.locationKind()) +
          " location on the table for " + refs::object(id);
    return std::nullopt;
  }
  const std::size_t n_primary = cands.size();
  cands.insert(cands.end(), fallback.begin(), fallback.end());
  return tryCandidates(s, id, cands, n_primary, primary, allow_base_move, why, blockers);
}

}  // namespace octoclear::tamp::loop
