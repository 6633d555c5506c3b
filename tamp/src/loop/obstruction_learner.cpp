#include "loop/obstruction_learner.h"

#include <algorithm>

#include "loop/put_down_policy.h"

namespace octoclear::tamp::loop {

std::size_t ObstructionLearner::chainCost(const std::vector<int>& ids, int x) const {
  // The objects moved for x alone: the given ones and, transitively, what obstructs them, as
  // long as each waits for nothing but x and this chain. An object also needed elsewhere is
  // moved anyway and costs nothing here.
  std::set<int> chain(ids.begin(), ids.end());
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [b, t, o] : s_.sym.obstructs)
      if (chain.count(o) && !chain.count(b) && b != x) grew |= chain.insert(b).second;
  }
  std::size_t n = 0;
  for (int b : chain) {
    bool only_here = true;
    for (const auto& [o, t, w] : s_.sym.obstructs)
      if (o == b && w != x && !chain.count(w)) only_here = false;
    if (only_here) ++n;
  }
  return n;
}

void ObstructionLearner::addObstructs(int obj, const std::vector<int>& blockers, RoundRecord& rr) {
  for (int b : blockers) {
    const std::string traj = refs::armMotionToGrasp(obj);
    if (s_.sym.obstructs.insert({b, traj, obj}).second)
      rr.learned.push_back("(obstructs " + refs::object(b) + " " + traj + " " + refs::object(obj) + ")");
    if (!s_.policy.learnsObstacleFacts()) continue;
    if (s_.sym.obstacles.insert(b).second) rr.learned.push_back("(obstacle " + refs::object(b) + ")");
    const std::string loc = s_.sym.nextPutDownLocation(b);
    if (s_.sym.clearance.insert({loc, b, obj}).second)
      rr.learned.push_back("(isClearanceLocation " + loc + " " + refs::object(b) + " " + refs::object(obj) + ")");
  }
}

void ObstructionLearner::learn(int id, const MotionResult& r, RoundRecord& rr) {
  auto addFacts = [&](int obj, const std::vector<int>& blockers) { addObstructs(obj, blockers, rr); };
  addFacts(id, r.blockers);
  if (!s_.policy.probesObstaclePaths() || !s_.cfg.probe_obstacle_paths) return;
  // NGR_obstacles needs the path to every known obstacle: plan it now (movables ignored),
  // which also tells which objects block it in turn. Facts are added as soon as they are
  // known, so each later probe avoids the objects already waiting for it (no cycles).
  std::vector<int> to_probe = r.blockers;
  for (std::size_t i = 0; i < to_probe.size(); ++i) {
    const int b = to_probe[i];
    if (s_.probed.count(b) || !s_.sym.location.count(b) || s_.unmovable.count(b)) continue;
    s_.probed.insert(b);
    if (s_.budgetSpent()) return;
    MotionResult pr = s_.timedReach(b);
    // Out of reach from its first base pose, or every path from there passes an object that
    // must stay: its pick will stand at the next base (doPickUp tries the next base before it
    // treats a cycle), so the NGR needs the path from there.
    while (pr.status == MotionStatus::Unreachable && s_.grasp_bases.count(b) && s_.grasp_bases[b].size() > 1 &&
           !s_.budgetSpent()) {
      s_.grasp_bases[b].erase(s_.grasp_bases[b].begin());
      pr = s_.timedReach(b);
    }
    if (pr.status != MotionStatus::Blocked) continue;
    addFacts(b, pr.blockers);
    to_probe.insert(to_probe.end(), pr.blockers.begin(), pr.blockers.end());
  }
}

void ObstructionLearner::reprobe(const std::set<int>& ids, RoundRecord& rr) {
  // The NGR needs the new paths before anything is put down (else an obstacle could be
  // cleared onto one of them): plan them now and learn what blocks them.
  for (int o : ids) {
    if (!s_.sym.location.count(o) || !s_.world.X_WO.count(o) || s_.budgetSpent()) continue;
    const MotionResult pr = s_.timedReach(o);
    if (pr.status == MotionStatus::Blocked) learn(o, pr, rr);
  }
}

void ObstructionLearner::dropObstructs(int b, int x, const std::string& why, RoundRecord& rr) {
  for (auto f = s_.sym.obstructs.begin(); f != s_.sym.obstructs.end();) {
    if (std::get<0>(*f) == b && std::get<2>(*f) == x) {
      rr.learned.push_back("dropped (obstructs " + refs::object(b) + " " + std::get<1>(*f) + " " + refs::object(x) +
                           "): " + why);
      f = s_.sym.obstructs.erase(f);
      ++s_.drops[{b, x}];
      ++s_.res.stats.obstructions_dropped;
    } else {
      ++f;
    }
  }
  for (auto f = s_.sym.clearance.begin(); f != s_.sym.clearance.end();)
    f = (std::get<1>(*f) == b && std::get<2>(*f) == x) ? s_.sym.clearance.erase(f) : std::next(f);
}

void ObstructionLearner::forgetIfFree(int b, RoundRecord& rr) {
  if (b == s_.goal.target_id) return;
  for (const auto& f : s_.sym.obstructs)
    if (std::get<0>(f) == b) return;
  if (s_.sym.obstacles.erase(b)) rr.learned.push_back("dropped (obstacle " + refs::object(b) + ")");
  for (auto f = s_.sym.clearance.begin(); f != s_.sym.clearance.end();)
    f = std::get<1>(*f) == b ? s_.sym.clearance.erase(f) : std::next(f);
  // Nobody needs b moved any more: what blocks b's own path no longer matters either.
  std::set<int> blockers;
  for (const auto& [o, t, x] : s_.sym.obstructs)
    if (x == b) blockers.insert(o);
  for (int o : blockers) dropObstructs(o, b, refs::object(b) + " need not be moved any more", rr);
  for (int o : blockers) forgetIfFree(o, rr);
}

Outcome ObstructionLearner::recheckObstructions(int c, RoundRecord& rr) {
  if (!s_.cfg.recheck_obstructions || c == s_.goal.target_id) return Outcome::Verified;
  bool ever_dropped = false;
  for (const auto& [k, n] : s_.drops) ever_dropped |= k.first == c;
  std::set<int> waiting;  // objects c was learned to obstruct
  for (const auto& [b, t, o] : s_.sym.obstructs)
    if (b == c) waiting.insert(o);
  if (waiting.empty()) {
    // Its facts were dropped earlier in this round's plan: the pick is of no use now.
    if (!ever_dropped) return Outcome::Verified;
    rr.outcome = refs::object(c) + " need not be moved any more (its obstructs facts were dropped)";
    return Outcome::Replan;
  }
  const std::size_t learned_before = rr.learned.size();
  std::vector<std::string> freed;
  std::set<int> visiting{c};
  if (!recheckFacts(c, freed, visiting, rr)) {
    s_.failBudget();
    rr.outcome = s_.res.reason;
    return Outcome::Failed;
  }
  if (rr.learned.size() == learned_before) return Outcome::Verified;  // nothing changed: pick c
  std::string names;
  for (const auto& n : freed) names += (names.empty() ? "" : ", ") + n;
  bool still = false;
  for (const auto& f : s_.sym.obstructs) still |= std::get<0>(f) == c;
  rr.outcome = "before moving " + refs::object(c) + ": " + names + " moved no more (re-checked in the current world)" +
               (still ? "; replanning with the updated facts" : "; it stays");
  return Outcome::Replan;
}

bool ObstructionLearner::recheckFacts(int c, std::vector<std::string>& freed, std::set<int>& visiting, RoundRecord& rr) {
  auto waitingFor = [&](int b) {
    std::set<int> out;
    for (const auto& [o, t, x] : s_.sym.obstructs)
      if (o == b) out.insert(x);
    return out;
  };
  // First, top down: do the obstacles c is moved for still have to be moved themselves? An
  // obstacle that need not move any more takes the facts about its own path with it.
  for (int x : waitingFor(c))
    if (x != s_.goal.target_id && !visiting.count(x)) {
      visiting.insert(x);
      if (!recheckFacts(x, freed, visiting, rr)) return false;
    }
  const std::set<int> waiting = waitingFor(c);
  for (int x : waiting)
    if (!recheckOne(c, x, freed, rr)) return false;
  return true;
}

bool ObstructionLearner::recheckOne(int c, int x, std::vector<std::string>& freed, RoundRecord& rr) {
  if (!s_.sym.location.count(x) || !s_.world.X_WO.count(x)) return true;  // x is held: nothing to ask
  if (s_.put_down_obstructs.count({c, x})) return true;  // c blocks x's put-down, not its pick path
  auto& asked = s_.asked[{c, x}];
  if (asked.first && asked.second == s_.objects_version) return true;  // same world, same answer
  if (s_.drops[{c, x}] >= s_.cfg.max_obstruction_drops) return true;
  if (s_.budgetSpent()) return false;
  asked = {true, s_.objects_version};
  // The objects that will be moved anyway: every other object known to obstruct something,
  // except x itself and those waiting for x (they stay until x is gone).
  const std::vector<int> fixed = s_.fixedFor(x);
  std::set<int> movers;
  for (const auto& [b, t, o] : s_.sym.obstructs)
    if (b != c && b != x && s_.sym.location.count(b) && s_.world.X_WO.count(b) &&
        std::find(fixed.begin(), fixed.end(), b) == fixed.end())
      movers.insert(b);
  // ngr leaves an obstacle where it was cleared to: the path is asked around those too.
  std::vector<int> keep = {c};
  if (s_.policy.keepsClearedObstaclesStanding())
    for (const auto& [b, n] : s_.sym.put_downs)
      if (n > 0 && b != x && b != s_.goal.target_id && s_.world.X_WO.count(b) && !movers.count(b)) keep.push_back(b);
  RecheckAnswer a;
  if (!askWithout(c, x, movers, keep, a)) return true;
  preferCheaper(c, x, movers, keep, a);
  acceptPath(c, x, a, freed, rr);
  return true;
}

bool ObstructionLearner::askWithout(int c, int x, const std::set<int>& movers, const std::vector<int>& keep,
                                    RecheckAnswer& a) {
  // A reach with c in place and those movers gone: if x's path then needs c no more, the
  // movers it touches (already to be moved) replace c as x's blockers.
  // Then, if that finds nothing, a reach in the world as it stands (a path free of every
  // object now, the question a pick of x would ask). Both from x's grasp base; with
  // drive_around also the first question from x's other grasp base poses (a base move
  // instead of moving c).
  MotionResult& r = a.r;
  PathCheck& pc = a.pc;
  bool ok = false;
  std::vector<std::pair<Pose2D, bool>> asks = {{s_.graspBase(x), true}};  // base, movers taken away
  if (!movers.empty()) asks.push_back({s_.graspBase(x), false});
  if (s_.cfg.drive_around) {
    const std::vector<Pose2D> bases = s_.grasp_bases[x];
    for (std::size_t k = 1; k < bases.size(); ++k) asks.push_back({bases[k], true});
  }
  WorldState& w = a.w;
  w = s_.world;
  for (std::size_t ai = 0; ai < asks.size() && !ok; ++ai) {
    if (ai > 0 && s_.budgetSpent()) break;
    w = s_.world;
    w.base = asks[ai].first;
    if (asks[ai].second)
      for (int b : movers) w.X_WO.erase(b);
    const MotionQuery q = s_.query(w, x, keep);
    const auto t = Clock::now();
    r = s_.motion.reach(w, x, s_.graspsOf(x), q);
    s_.res.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
    ++s_.res.stats.obstruction_rechecks;
    if (r.status != MotionStatus::Ok || !s_.pickGraspIssue(x, r, w.base).empty()) continue;
    // What the path touches in the real world, by the validator's rules.
    pc = s_.pickPathCheck(x, r.trajectory, w.base);
    if (pc.hits_static) continue;
    ok = true;
    for (int b : pc.colliding_ids) ok &= b != c && movers.count(b) > 0;
  }
  return ok;
}

void ObstructionLearner::preferCheaper(int c, int x, const std::set<int>& movers, const std::vector<int>& keep,
                                       RecheckAnswer& a) {
  MotionResult& r = a.r;
  PathCheck& pc = a.pc;
  WorldState& w = a.w;
  bool& keep_c = a.keep_c;
  // The other way about: when this path, which leaves c standing, needs a longer chain of
  // moves than c does (what it touches needs other objects moved in turn), ask for a path
  // with c gone and those objects standing. The cheaper answer wins (else the first
  // question asked would decide, and two objects could be cleared where one would do).
  const std::size_t cost_without_c = chainCost(pc.colliding_ids, x);
  if (cost_without_c > chainCost({c}, x) && !s_.budgetSpent()) {
    WorldState wb = s_.world;
    wb.base = s_.graspBase(x);
    wb.X_WO.erase(c);
    for (int b : movers)
      if (std::find(pc.colliding_ids.begin(), pc.colliding_ids.end(), b) == pc.colliding_ids.end()) wb.X_WO.erase(b);
    std::vector<int> keep_b = pc.colliding_ids;
    for (int b : keep)
      if (b != c) keep_b.push_back(b);
    const auto t = Clock::now();
    MotionResult rb = s_.motion.reach(wb, x, s_.graspsOf(x), s_.query(wb, x, keep_b));
    s_.res.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
    ++s_.res.stats.obstruction_rechecks;
    if (rb.status == MotionStatus::Ok && s_.pickGraspIssue(x, rb, wb.base).empty()) {
      const PathCheck pb = s_.pickPathCheck(x, rb.trajectory, wb.base);
      bool okb = !pb.hits_static;
      for (int b : pb.colliding_ids) okb &= b == c || movers.count(b) > 0;
      if (okb && chainCost(pb.colliding_ids, x) < cost_without_c) {
        r = std::move(rb);
        pc = pb;
        w = wb;
        keep_c = true;
      }
    }
  }
}

void ObstructionLearner::acceptPath(int c, int x, const RecheckAnswer& a, std::vector<std::string>& freed,
                                    RoundRecord& rr) {
  const MotionResult& r = a.r;
  const PathCheck& pc = a.pc;
  const WorldState& w = a.w;
  const bool keep_c = a.keep_c;
  if (!(w.base == s_.graspBase(x))) {
    // drive_around: x is picked from that base now, first in its list.
    auto& list = s_.grasp_bases[x];
    const auto it = std::find(list.begin(), list.end(), w.base);
    if (it != list.end()) std::rotate(list.begin(), it, it + 1);
  }
  // Accepted: x is picked along this path (and the NGR keeps it free).
  StoredPath p;
  p.X_WO = s_.world.X_WO.at(x);
  p.base = w.base;
  p.result = r;
  if (!pc.colliding_ids.empty()) {
    p.result.status = MotionStatus::Blocked;
    p.result.blockers = pc.colliding_ids;
  }
  s_.paths[x] = std::move(p);
  const std::set<int> now(pc.colliding_ids.begin(), pc.colliding_ids.end());
  std::set<int> before;
  for (const auto& [b, tr, o] : s_.sym.obstructs)
    if (o == x && !s_.put_down_obstructs.count({b, x})) before.insert(b);
  const std::string why = keep_c     ? refs::object(x) + "'s path with " + refs::object(c) +
                                           " moved needs fewer objects moved than one around it"
                          : now.empty() ? refs::object(x) + "'s path is free now without moving it"
                                        : refs::object(x) + "'s path now needs only objects moved anyway";
  addObstructs(x, pc.colliding_ids, rr);
  for (int b : before)
    if (!now.count(b)) dropObstructs(b, x, why, rr);
  for (int b : before)
    if (!now.count(b)) forgetIfFree(b, rr);
  if (!keep_c) {
    freed.push_back(refs::object(x) + " needs " + refs::object(c));
  } else {
    for (int b : before)
      if (!now.count(b)) freed.push_back(refs::object(x) + " needs " + refs::object(b));
  }
}

}  // namespace octoclear::tamp::loop
