// `--method optimal` (optimal.h, docs/optimal.md): the blocking graph from the motion level,
// the exact search over it, and the certificate plan that executes the optimum, every step
// held to the validator's rules (the validator itself, run on the step from the world before it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <set>
#include <tuple>
#include <sstream>

#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/optimal.h"
#include "octoclear/tamp/pose_generation.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "grid_query.h"
#include "planned_states.h"

namespace octoclear::tamp {
namespace {

using Clock = std::chrono::steady_clock;

/// One way to pick an object: a grasp base pose, a grasp, the motion level's path there
/// (planned with the movable objects ignored, the target fixed) and the objects it passes.
struct Alternative {
  int object_id = -1;
  Pose2D base;
  GraspCandidate grasp;
  MotionResult reach;
  std::vector<int> blockers;
  std::optional<SweptRegion> swept;  ///< path + the object's volume, lazily
};

bool sameQ(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-6) return false;
  return true;
}

class OptimalRun {
 public:
  OptimalRun(const world_model::Scene& scene, const TampConfig& cfg, MotionInterface& motion, const OptimalConfig& opt)
      : scene_(scene), cfg_(cfg), opt_(opt), motion_(motion) {}

  PlanResult run();

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  long motionCalls() const { return motion_.calls() - calls0_; }
  bool timeUp() const { return elapsed() + cfg_.time_budget_used_s > cfg_.time_budget_s; }
  bool budgetSpent() const { return (cfg_.max_motion_calls > 0 && motionCalls() >= cfg_.max_motion_calls) || timeUp(); }
  std::string budgetReason() const {
    if (cfg_.max_motion_calls > 0 && motionCalls() >= cfg_.max_motion_calls)
      return "the motion budget of " + std::to_string(cfg_.max_motion_calls) + " calls (max_motion_calls) was spent";
    std::ostringstream os;
    os << "the wall-clock safety cap of " << cfg_.time_budget_s << " s (time_budget_s) was hit";
    return os.str();
  }
  /// A seed from the question (run seed, object, base index, grasp index, attempt).
  unsigned seedFor(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t v : {static_cast<std::int64_t>(cfg_.seed), a, b, c, d})
      for (int i = 0; i < 8; ++i) {
        h ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xffu;
        h *= 1099511628211ull;
      }
    return static_cast<unsigned>((h ^ (h >> 32)) & 0xffffffffu);
  }
  /// The motion level's grasp candidates whose TCP lies on the object (the validator's rule;
  /// the loop drops the others too).
  std::vector<GraspCandidate> graspsOf(int id, const Pose& X_WO) const {
    world_model::MovableObject o = *scene_.findObject(id);
    o.X_WO = X_WO;
    const ValidatorConfig rules;
    std::vector<GraspCandidate> kept;
    for (const auto& g : motion_.grasps(o, cfg_.grasps)) {
      const Vec3 p = g.X_OG.translation();
      if (std::abs(p.z()) <= 0.5 * o.shape.height_m + rules.position_tolerance_m &&
          footprintContains(footprintOf(o.shape, Pose::Identity()), p.head<2>(), rules.position_tolerance_m))
        kept.push_back(g);
    }
    return kept;
  }
  /// The validator's verdict on `seg` executed from `from` (nothing held, the arm ready): the
  /// validator replays it on the scene with the objects where `from` has them (those missing
  /// left out) and the base at from.base. Otherwise the committed plan's first `prefix`
  /// actions and `seg` are replayed from the start.
  bool valid(const WorldState& from, std::size_t prefix, const std::vector<PlanAction>& seg, std::string& why) const {
    ValidatorConfig vc;
    vc.require_goal = false;
    PlanResult p;
    p.target_id = target_;
    ValidationReport rep;
    if (!from.held_id && sameQ(from.arm_q, motion_.readyConfiguration())) {
      world_model::Scene s = scene_;
      s.robot.base = from.base;
      std::vector<world_model::MovableObject> objs;
      for (auto o : s.objects) {
        const auto it = from.X_WO.find(o.id);
        if (it == from.X_WO.end()) continue;
        o.X_WO = it->second;
        objs.push_back(o);
      }
      s.objects = std::move(objs);
      p.actions = seg;
      p.initial = from;  // the validator checks that a plan starts from its scene
      rep = validatePlan(s, p, motion_, vc);
    } else {
      p.initial = res_.initial;
      p.actions.assign(res_.actions.begin(), res_.actions.begin() + static_cast<std::ptrdiff_t>(prefix));
      p.actions.insert(p.actions.end(), seg.begin(), seg.end());
      rep = validatePlan(scene_, p, motion_, vc);
    }
    if (!rep.valid) why = rep.summary();
    return rep.valid;
  }
  /// motion_.place, remembered: the certificate attempts of several sets (and their retries)
  /// share prefixes, and the same question (the whole world state, the goal, the query) gets
  /// the same answer from the motion level, so it is asked once.
  MotionResult placeOnce(const WorldState& w, const Pose& X_WO_goal, const MotionQuery& q) {
    std::string key;
    auto put = [&key](const void* p, std::size_t n) { key.append(static_cast<const char*>(p), n); };
    auto putPose = [&](const Pose& X) { put(X.matrix().data(), sizeof(double) * 16); };
    put(&w.base, sizeof(w.base));
    put(w.arm_q.data(), sizeof(double) * w.arm_q.size());
    const int held = w.held_id.value_or(-1);
    put(&held, sizeof(held));
    putPose(w.X_GO);
    for (const auto& [id, X] : w.X_WO) {
      put(&id, sizeof(id));
      putPose(X);
    }
    putPose(X_WO_goal);
    put(&q.seed, sizeof(q.seed));
    put(&q.timeout_s, sizeof(q.timeout_s));
    for (int f : q.fixed_ids) put(&f, sizeof(f));
    const auto it = place_memo_.find(key);
    if (it != place_memo_.end()) return it->second;
    return place_memo_.emplace(std::move(key), motion_.place(w, X_WO_goal, q)).first->second;
  }
  const SweptRegion& sweptOf(Alternative& a) {
    if (!a.swept) {
      SweptRegion r = SweptRegion::overTable(scene_.table, cfg_.ngr_resolution_m);
      r.addObject(scene_.findObject(a.object_id)->shape, initial_.X_WO.at(a.object_id));
      motion_.sweep(a.base, a.reach.trajectory, std::nullopt, r);
      a.swept = std::move(r);
    }
    return *a.swept;
  }
  std::vector<Pose2D> basesOf(int id) const {
    auto b = graspBaseCandidates(scene_.table, scene_.robot.base, initial_.X_WO.at(id).translation(), motion_);
    return b;
  }
  PlanAction pickAction(int id, const WorldState& w, const MotionResult& r) const;
  std::optional<PlanAction> baseMove(const WorldState& w, const Pose2D& goal, const std::string& to,
                                     const std::string& traj) const;
  void expand(int id);
  /// Adds alternatives found with only a few objects standing, the motion level planning
  /// around them (a greedily grown set kept standing); blockers from pathBlockers.
  void keepChain(int id, const Pose2D& base, std::size_t bi, const std::vector<GraspCandidate>& grasps,
                 std::vector<Alternative>& list);
  /// The movable objects a pick path from `base` passes in the initial world (the validator's
  /// split of a pick path: its own object only in the contact part); nullopt when it hits the
  /// table, a wall or the static map.
  std::optional<std::vector<int>> pathBlockers(int id, const Pose2D& base, const ArmTrajectory& t) const;
  /// The blocking graph of the objects asked so far (the others are unknown to the search).
  BlockingGraph graph() const;
  /// Asks the alternatives of `ids` (those not asked yet); false when the budget ran out first.
  bool expandAll(const std::vector<int>& ids);
  bool execute(const ClearanceSolution& s);
  /// No optimal set had a certificate plan: sets grown from the rejected and excluded ones
  /// (run()'s second phase); `sr.accepted` gets the first that has one.
  void growFromRejected(ClearanceSearchResult& sr, bool& complete, int loop_moved, std::vector<std::string>& failures,
                        const std::function<bool(const std::vector<int>&)>& timed);
  /// Fills res_ and rep_ from the search's outcome and the loop's plan (run()'s last phase).
  void settle(const ClearanceSearchResult& sr, bool complete, bool stand_in, int loop_moved, const PlanResult& loop,
              const std::vector<std::string>& failures, double graph_s, RoundRecord rr);
  /// Whether the set of `s` is infeasible in the model with put-downs: one of its objects has
  /// no put-down spot outside a usable path of the target with a free place path in the world
  /// where only the objects outside the set stand (docs/optimal.md). Remembered per set.
  bool excludedByPutDowns(const ClearanceSolution& s);
  /// An order of the set R in which each object has an alternative whose blockers are moved
  /// before it (the target keeps `target_choice`); nullopt when R has none (or an object of R
  /// was not asked).
  std::optional<ClearanceSolution> orderOf(const std::set<int>& R, int target_choice) const;
  /// One attempt of execute; `avoid` gets the put-down spots that blocked a later object.
  /// `waits_for` (object -> objects of the set its put-down needs gone) carries over attempts.
  bool executeOnce(const ClearanceSolution& s, std::map<int, std::set<int>>& waits_for,
                   std::vector<std::pair<int, Pose>>& avoid);
  bool pickObject(int id, int alt_index, const std::set<int>& moved);
  /// Picks `id` again from where this plan put it down for now (from the current base, else
  /// from a base of its alternatives, with a base move); false when no valid pick is found.
  bool repickObject(int id);
  /// Picks the objects put down for now on the target's path (executeOnce) again, once every
  /// other object of the set is moved, and puts them down outside it; false when one fails.
  bool putRelayedDownAgain(const ClearanceSolution& s, const std::vector<int>& relayed);
  PutDownRegion put_down_region_ = PutDownRegion::FullNgr;  ///< the region the next put-downs honour
  int put_down_k_ = 1;  ///< which put-down of the object the next put-down is (its location symbol)
  /// Puts the held object `id` down outside the paths of `remaining` and the spots in
  /// `avoid_`; on failure, `need` gets the blockers of the blocked spot with the fewest when
  /// all of them are in `mine` (objects of the set: still standing, which a different order
  /// can move first, or put down by this plan, whose spots another attempt can avoid), else
  /// stays empty.
  bool putDownObject(int id, const std::vector<std::pair<int, int>>& remaining, std::size_t pick_prefix,
                     const WorldState& before_pick, const std::set<int>& mine, std::vector<int>& need);

  const world_model::Scene& scene_;
  const TampConfig& cfg_;
  const OptimalConfig& opt_;
  MotionInterface& motion_;
  int target_ = -1;
  PlanResult res_;
  WorldState initial_, world_;
  std::string robot_at_ = refs::kRobotInit;
  std::map<int, std::vector<Alternative>> alts_;
  std::set<int> expanded_;
  /// The first pick of each object in the loop's validated plan (path, base, grasp): added to
  /// the object's alternatives when it is asked (OptimalConfig::loop_paths_in_model).
  std::map<int, PlanAction> loop_picks_;
  /// Adds the loop's first pick of `id` as an alternative, its blockers what the path passes
  /// in the initial world.
  void addLoopPick(int id);
  /// Spots (object, pose) where a put-down of this certificate blocked every put-down of a
  /// later object: the next attempt of the same set keeps them free.
  std::vector<std::pair<int, Pose>> avoid_;
  std::map<std::string, MotionResult> place_memo_;
  int failed_put_downs_ = 0;  ///< of the set being executed, over its attempts
  /// The blockers of the blocked spot with the fewest in the last put-down that failed (the
  /// target and the held object never among them).
  std::vector<int> put_down_blockers_;
  /// Of the set executed last: the objects outside it that blocked the cheapest spot of the
  /// put-down that ended it (empty when something else ended it).
  std::vector<int> outside_blockers_;
  std::vector<int> first_rejected_, first_outside_;  ///< the first set rejected, and its outside_blockers_
  int first_target_choice_ = -1;
  /// A set excluded by its put-downs: the object without a put-down and the blockers of its
  /// spot with the fewest (all outside the set; the target and the object never among them).
  struct Exclusion {
    bool excluded = false;
    int object_id = -1;
    std::vector<int> blockers;
    int target_choice = -1;
  };
  std::map<std::vector<int>, Exclusion> exclusions_;
  std::vector<std::vector<int>> excluded_order_;  ///< excluded sets, first found first
  int exclusion_checks_ = 0;
  OptimumReport rep_;
  std::string last_failure_;
  Clock::time_point t0_;
  long calls0_ = 0;
};

PlanAction OptimalRun::pickAction(int id, const WorldState& w, const MotionResult& r) const {
  PlanAction act;
  act.kind = ActionKind::PickUp;
  act.name = "PICKUP";
  act.args = {refs::object(id), refs::kArm, refs::kGripper, robot_at_, refs::graspPose(id), refs::armMotionToGrasp(id),
              refs::initialLocation(id)};
  act.object_id = id;
  act.base = w.base;
  act.arm_trajectory = r.trajectory;
  act.grasp_index = r.grasp_index;
  act.X_OG = r.X_OG;
  act.X_WG = w.X_WO.at(id) * r.X_OG;
  for (const auto& q : r.trajectory.waypoints) act.tcp_path_W.push_back(motion_.tcpPose(w.base, q).translation());
  for (const auto& g : graspsOf(id, w.X_WO.at(id)))
    if (g.index == r.grasp_index) act.grasp_kind = g.kind;
  WorldState after = w;
  after.arm_q = r.trajectory.waypoints.back();
  after.held_id = id;
  // The object sits in the gripper where the arm really ends, as the validator derives it.
  after.X_GO = motion_.tcpPose(w.base, after.arm_q).inverse() * w.X_WO.at(id);
  act.after = after;
  return act;
}

std::optional<PlanAction> OptimalRun::baseMove(const WorldState& w, const Pose2D& goal, const std::string& to,
                                               const std::string& traj) const {
  const BaseMoveResult mb = motion_.moveBase(w, goal);
  if (mb.status != MotionStatus::Ok) return std::nullopt;
  PlanAction act;
  act.kind = ActionKind::MoveBase;
  act.name = "MOVEBASE";
  act.args = {robot_at_, to, traj};
  act.base_from = w.base;
  act.base_to = goal;
  act.base_trajectory = mb.trajectory;
  act.arm_trajectory = mb.arm_before;
  WorldState after = w;
  if (!mb.arm_before.empty()) after.arm_q = mb.arm_before.waypoints.back();
  after.base = goal;
  act.after = after;
  return act;
}

void OptimalRun::expand(int id) {
  expanded_.insert(id);
  auto& list = alts_[id];
  const auto bases = basesOf(id);
  const auto grasps = graspsOf(id, initial_.X_WO.at(id));
  for (std::size_t bi = 0; bi < bases.size(); ++bi) {
    for (std::size_t gi = 0; gi < grasps.size(); ++gi) {
      if (budgetSpent()) return;
      WorldState w = initial_;
      w.base = bases[bi];
      MotionQuery q;
      q.timeout_s = cfg_.motion_timeout_s;
      q.seed = seedFor(id, static_cast<std::int64_t>(bi), static_cast<std::int64_t>(gi), 0);
      if (id != target_) q.fixed_ids = {target_};
      const MotionResult r = motion_.reach(w, id, {grasps[gi]}, q);
      ++rep_.alternatives;
      if (r.status != MotionStatus::Ok && r.status != MotionStatus::Blocked) continue;
      // Held to the validator's rules with its blockers gone: a path that still touches
      // something, or a grasp the validator rejects, is no alternative.
      WorldState cleared = w;
      for (int b : r.blockers) cleared.X_WO.erase(b);
      std::string why;
      const PlanAction pick = pickAction(id, cleared, r);
      if (!valid(cleared, 0, {pick}, why)) continue;
      Alternative a;
      a.object_id = id;
      a.base = bases[bi];
      a.grasp = grasps[gi];
      a.reach = r;
      a.blockers = r.blockers;
      list.push_back(std::move(a));
    }
    if (opt_.shrink_blocker_sets) keepChain(id, bases[bi], bi, grasps, list);
    if (!opt_.all_grasp_bases && !list.empty()) return;  // the loop's base: the first that reaches
  }
}

std::optional<std::vector<int>> OptimalRun::pathBlockers(int id, const Pose2D& base, const ArmTrajectory& t) const {
  // What the pick path touches in the initial world, split as the validator splits it (its own
  // object may be touched only in the contact part); nullopt when it hits something fixed.
  if (t.waypoints.size() < 2 || !t.hasContact()) return std::nullopt;
  WorldState w = initial_;
  w.base = base;
  WorldState without = w;
  without.X_WO.erase(id);
  const auto& wp = t.waypoints;
  std::set<int> ids;
  bool fixed = false;
  auto add = [&](const WorldState& ws, std::size_t a, std::size_t b) {
    if (b <= a) return;
    const PathCheck c = motion_.checkArmPath(ws, ArmTrajectory{{wp.begin() + static_cast<std::ptrdiff_t>(a),
                                                                 wp.begin() + static_cast<std::ptrdiff_t>(b) + 1}});
    ids.insert(c.colliding_ids.begin(), c.colliding_ids.end());
    fixed |= c.hits_static;
  };
  const auto cb = static_cast<std::size_t>(t.contact_begin), ce = static_cast<std::size_t>(t.contact_end);
  add(w, 0, cb);
  add(without, cb, ce);
  add(w, ce, wp.size() - 1);
  if (fixed) return std::nullopt;
  ids.erase(id);
  return std::vector<int>(ids.begin(), ids.end());
}

void OptimalRun::keepChain(int id, const Pose2D& base, std::size_t bi, const std::vector<GraspCandidate>& grasps,
                           std::vector<Alternative>& list) {
  // A path planned with the movables ignored passes whatever lies on it. Ask instead with only
  // a few objects standing (K, plus the target), the motion level planning around them, and
  // keep, greedily, one more of the objects the path passes standing while a free, valid path
  // exists. Every path found is an alternative; its blockers are what it passes in the
  // initial world.
  std::set<int> K;
  auto ask = [&](const std::set<int>& standing) -> std::optional<Alternative> {
    if (budgetSpent()) return std::nullopt;
    WorldState w = initial_;
    w.base = base;
    for (auto it = w.X_WO.begin(); it != w.X_WO.end();)
      it = (it->first == id || it->first == target_ || standing.count(it->first)) ? std::next(it) : w.X_WO.erase(it);
    MotionQuery q;
    q.timeout_s = cfg_.motion_timeout_s;
    q.seed = seedFor(id, static_cast<std::int64_t>(bi), static_cast<std::int64_t>(standing.size()),
                     3 + (standing.empty() ? 0 : *standing.rbegin()));
    // The standing objects are fixed for the planner: its paths go around them.
    for (int k : standing)
      if (k != id) q.fixed_ids.push_back(k);
    if (id != target_) q.fixed_ids.push_back(target_);
    std::sort(q.fixed_ids.begin(), q.fixed_ids.end());
    const MotionResult r = motion_.reach(w, id, grasps, q);
    ++rep_.alternatives;
    std::string why;
    if (r.status != MotionStatus::Ok || !valid(w, 0, {pickAction(id, w, r)}, why)) return std::nullopt;
    const auto blockers = pathBlockers(id, base, r.trajectory);
    if (!blockers) return std::nullopt;
    Alternative a;
    a.object_id = id;
    a.base = base;
    for (const auto& g : grasps)
      if (g.index == r.grasp_index) a.grasp = g;
    a.reach = r;
    a.blockers = *blockers;
    return a;
  };
  std::set<std::set<int>> asked;
  auto askOnce = [&](const std::set<int>& standing) -> std::optional<Alternative> {
    if (!asked.insert(standing).second) return std::nullopt;
    return ask(standing);
  };
  // Greedy from `start`: keep one more of the objects the last path passed standing while a
  // free path exists.
  auto chain = [&](std::set<int> K, std::optional<Alternative> cur) {
    std::set<int> tried;
    for (bool grew = true; grew && cur && !cur->blockers.empty();) {
      grew = false;
      for (int b : cur->blockers) {
        if (b == target_ || tried.count(b)) continue;
        tried.insert(b);
        std::set<int> K2 = K;
        K2.insert(b);
        auto next = askOnce(K2);
        if (!next) continue;
        K = K2;
        list.push_back(*next);
        cur = next;
        grew = true;
        break;
      }
    }
  };
  auto first = askOnce(K);
  if (!first) return;
  list.push_back(*first);
  chain(K, first);
  // Then one chain started from each object the first path passes, standing.
  for (int b : first->blockers) {
    if (b == target_) continue;
    auto start = askOnce({b});
    if (!start) continue;
    list.push_back(*start);
    chain({b}, start);
  }
}

BlockingGraph OptimalRun::graph() const {
  BlockingGraph g;
  g.target_id = target_;
  for (const auto& [o, list] : alts_) {
    auto& v = g.alternatives[o];
    for (const auto& a : list) v.push_back(a.blockers);
  }
  return g;
}

void OptimalRun::addLoopPick(int id) {
  const auto it = loop_picks_.find(id);
  if (it == loop_picks_.end()) return;
  const PlanAction& p = it->second;
  const auto blockers = pathBlockers(id, p.base, p.arm_trajectory);
  if (!blockers) return;
  Alternative a;
  a.object_id = id;
  a.base = p.base;
  bool found = false;
  for (const auto& g : graspsOf(id, initial_.X_WO.at(id)))
    if (g.index == p.grasp_index) {
      a.grasp = g;
      found = true;
    }
  if (!found) return;
  a.reach.status = blockers->empty() ? MotionStatus::Ok : MotionStatus::Blocked;
  a.reach.trajectory = p.arm_trajectory;
  a.reach.grasp_index = p.grasp_index;
  a.reach.X_OG = p.X_OG;
  a.reach.blockers = *blockers;
  a.blockers = *blockers;
  // Held to the validator's rules with its blockers gone, as every alternative.
  WorldState cleared = initial_;
  cleared.base = p.base;
  for (int b : *blockers) cleared.X_WO.erase(b);
  std::string why;
  if (!valid(cleared, 0, {pickAction(id, cleared, a.reach)}, why)) return;
  alts_[id].push_back(std::move(a));
}

bool OptimalRun::expandAll(const std::vector<int>& ids) {
  for (int o : ids) {
    if (expanded_.count(o)) continue;
    if (budgetSpent()) return false;
    expand(o);
    if (!budgetSpent()) addLoopPick(o);
    if (budgetSpent()) {
      alts_.erase(o);  // half asked: leave it unknown (the search treats it as free)
      expanded_.erase(o);
      return false;
    }
  }
  return true;
}

bool OptimalRun::pickObject(int id, int alt_index, const std::set<int>& moved) {
  // The chosen alternative first, then any other whose blockers are gone already.
  std::vector<int> order{alt_index};
  auto& list = alts_.at(id);
  for (std::size_t k = 0; k < list.size(); ++k)
    if (static_cast<int>(k) != alt_index &&
        std::all_of(list[k].blockers.begin(), list[k].blockers.end(), [&](int b) { return moved.count(b) > 0; }))
      order.push_back(static_cast<int>(k));
  for (int k : order) {
    Alternative& a = list[static_cast<std::size_t>(k)];
    for (int attempt = 0; attempt < 2 && !budgetSpent(); ++attempt) {
      std::vector<PlanAction> seg;
      WorldState w = world_;
      std::string sym = robot_at_;
      if (!(w.base == a.base)) {
        const auto mv = baseMove(w, a.base, refs::graspBase(id), refs::baseMotionToGrasp(id));
        if (!mv) break;
        seg.push_back(*mv);
        w = mv->after;
        robot_at_ = refs::graspBase(id);
      }
      MotionResult r = a.reach;
      if (attempt == 1) {
        // The stored path is not free in this world (or the arm is elsewhere): ask again here.
        MotionQuery q;
        q.timeout_s = cfg_.motion_timeout_s;
        q.seed = seedFor(id, k, static_cast<std::int64_t>(res_.actions.size()), 1);
        if (id != target_) q.fixed_ids = {target_};
        r = motion_.reach(w, id, {a.grasp}, q);
        if (r.status != MotionStatus::Ok) {
          robot_at_ = sym;
          break;
        }
      }
      seg.push_back(pickAction(id, w, r));
      std::string why;
      if (valid(world_, res_.actions.size(), seg, why)) {
        for (auto& s : seg) res_.actions.push_back(std::move(s));
        world_ = res_.actions.back().after;
        if (attempt == 0) ++res_.stats.path_reuses;
        return true;
      }
      ++res_.stats.motion_rejected;
      last_failure_ = "the pick of " + refs::object(id) + " failed the validator's rules (" + why + ")";
      robot_at_ = sym;
    }
  }
  if (last_failure_.empty()) last_failure_ = "no path to pick " + refs::object(id);
  return false;
}

bool OptimalRun::putDownObject(int id, const std::vector<std::pair<int, int>>& remaining, std::size_t pick_prefix,
                               const WorldState& before_pick, const std::set<int>& mine, std::vector<int>& need) {
  need.clear();
  put_down_blockers_.clear();
  const auto t_pose = Clock::now();
  // Outside the union of the swept volumes of the paths still to be used (and their objects).
  SweptRegion ngr = SweptRegion::overTable(scene_.table, cfg_.ngr_resolution_m);
  int blocked_id = target_;
  for (const auto& [o, k] : remaining) {
    Alternative& a = alts_.at(o)[static_cast<std::size_t>(k)];
    ngr.unite(sweptOf(a));
    if (blocked_id == target_ && std::find(a.blockers.begin(), a.blockers.end(), id) != a.blockers.end()) blocked_id = o;
  }
  for (const auto& [o, X_WO] : avoid_) ngr.addObject(scene_.findObject(o)->shape, X_WO);
  CandidateQuery q = gridQueryOf(cfg_, opt_.max_put_down_attempts);
  q.ngr = &ngr;
  PutDownRecord rec;
  rec.object_id = id;
  auto cands = putDownCandidates(scene_, world_, id, world_.base, motion_, q, &rec.considered_W);
  for (const auto& c : cands) rec.candidates_W.push_back(c.X_WO.translation().head<2>());
  rec.ngr = ngr;
  res_.put_downs.push_back(std::move(rec));
  res_.stats.pose_generation_s += std::chrono::duration<double>(Clock::now() - t_pose).count();
  const std::string loc = refs::putDownLocation(id, put_down_k_);
  std::vector<PlanAction> picked(res_.actions.begin() + static_cast<std::ptrdiff_t>(pick_prefix), res_.actions.end());
  int tried = 0;
  bool widened = q.ngr_inflate_m <= 0.0;
  for (std::size_t ci = 0; !budgetSpent(); ++ci) {
    if (ci == cands.size() && !widened) {
      // None of them: then the spots that only the inflation margin around the paths took
      // (the validator still holds every later pick to the objects where they stand).
      widened = true;
      CandidateQuery q0 = q;
      q0.ngr_inflate_m = 0.0;
      const auto t_more = Clock::now();
      const auto more = putDownCandidates(scene_, world_, id, world_.base, motion_, q0);
      for (const auto& c : more) {
        const Vec2 p = c.X_WO.translation().head<2>();
        if (std::none_of(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(ci),
                         [&](const PutDownCandidate& d) { return (d.X_WO.translation().head<2>() - p).norm() < 1e-9; })) {
          cands.push_back(c);
          res_.put_downs.back().candidates_W.push_back(p);
        }
      }
      res_.stats.pose_generation_s += std::chrono::duration<double>(Clock::now() - t_more).count();
    }
    if (ci >= cands.size()) break;
    const auto& c = cands[ci];
    ++tried;
    std::vector<PlanAction> seg;
    WorldState w = world_;
    std::string sym = robot_at_;
    if (!(c.base == w.base)) {
      const auto mv = baseMove(w, c.base, refs::putDownBase(loc), refs::baseMotionToPutDown(loc));
      if (!mv) continue;
      seg.push_back(*mv);
      w = mv->after;
      sym = refs::putDownBase(loc);
    }
    MotionQuery mq;
    mq.timeout_s = cfg_.motion_timeout_s;
    // The seed names the question (object, spot), not its rank among the candidates.
    mq.seed = seedFor(id, std::llround(c.X_WO.translation().x() * 1e4), std::llround(c.X_WO.translation().y() * 1e4), 2);
    const MotionResult pl = placeOnce(w, c.X_WO, mq);
    if (pl.status == MotionStatus::Blocked && !pl.blockers.empty() && (need.empty() || pl.blockers.size() < need.size()) &&
        std::all_of(pl.blockers.begin(), pl.blockers.end(), [&](int b) { return mine.count(b) > 0; }))
      need = pl.blockers;
    if (pl.status == MotionStatus::Blocked && !pl.blockers.empty() &&
        (put_down_blockers_.empty() || pl.blockers.size() < put_down_blockers_.size()) &&
        std::none_of(pl.blockers.begin(), pl.blockers.end(), [&](int b) { return b == target_ || b == id; }))
      put_down_blockers_ = pl.blockers;
    if (pl.status != MotionStatus::Ok || pl.trajectory.waypoints.size() < 2) continue;
    PlanAction act;
    act.kind = ActionKind::PutDownForClearance;
    act.name = toString(act.kind);
    act.args = {refs::object(id), refs::object(blocked_id), refs::kArm, refs::kGripper, sym, refs::putDownPose(loc),
                refs::armMotionToPutDown(loc), loc};
    act.object_id = id;
    act.blocked_id = blocked_id;
    act.base = w.base;
    act.arm_trajectory = pl.trajectory;
    act.retreat_trajectory = pl.retreat;
    act.put_down_region = put_down_region_;  // FullNgr: outside every path still to be used
    act.X_WO_put = pl.X_WO_placed;
    act.X_WG = act.X_WO_put * w.X_GO.inverse();
    for (const auto& qq : pl.trajectory.waypoints) act.tcp_path_W.push_back(motion_.tcpPose(w.base, qq).translation());
    for (const auto& qq : pl.retreat.waypoints) act.tcp_path_W.push_back(motion_.tcpPose(w.base, qq).translation());
    WorldState after = w;
    after.X_WO[id] = act.X_WO_put;
    after.held_id.reset();
    after.X_GO = Pose::Identity();
    after.arm_q = !pl.retreat.empty() ? pl.retreat.waypoints.back() : pl.trajectory.waypoints.back();
    act.after = after;
    seg.push_back(act);
    std::vector<PlanAction> whole = picked;
    whole.insert(whole.end(), seg.begin(), seg.end());
    std::string why;
    if (!valid(before_pick, pick_prefix, whole, why)) {
      ++res_.stats.motion_rejected;
      continue;
    }
    robot_at_ = sym;
    for (auto& s : seg) res_.actions.push_back(std::move(s));
    world_ = res_.actions.back().after;
    return true;
  }
  last_failure_ = "none of the " + std::to_string(tried) + " put-down locations outside the paths still to be used " +
                  "could be reached for " + refs::object(id) + " (" + std::to_string(cands.size()) + " candidates)";
  return false;
}

std::optional<ClearanceSolution> OptimalRun::orderOf(const std::set<int>& R, int target_choice) const {
  ClearanceSolution s;
  std::set<int> gone;
  for (bool progress = true; progress && gone.size() < R.size();) {
    progress = false;
    for (int o : R) {
      if (gone.count(o) || !alts_.count(o)) continue;
      const auto& list = alts_.at(o);
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto& b = list[k].blockers;
        if (std::find(b.begin(), b.end(), target_) != b.end() ||
            !std::all_of(b.begin(), b.end(), [&](int x) { return gone.count(x) > 0; }))
          continue;
        gone.insert(o);
        s.order.push_back(o);
        s.choice[o] = static_cast<int>(k);
        progress = true;
        break;
      }
    }
  }
  if (gone.size() < R.size()) return std::nullopt;
  s.choice[target_] = target_choice;
  return s;
}

bool OptimalRun::excludedByPutDowns(const ClearanceSolution& s) {
  if (!opt_.put_down_exclusion || !s.unknown.empty()) return false;
  std::vector<int> key = s.order;
  std::sort(key.begin(), key.end());
  const auto known = exclusions_.find(key);
  if (known != exclusions_.end()) return known->second.excluded;
  if (exclusion_checks_ >= opt_.max_excluded_sets || budgetSpent()) return false;
  ++exclusion_checks_;
  const std::set<int> R(key.begin(), key.end());
  const long calls_at_start = motionCalls();
  // An alternative a plan that moves exactly R can use: its blockers all in R (the others never move).
  auto usable = [&](const Alternative& a) {
    return std::all_of(a.blockers.begin(), a.blockers.end(), [&](int b) { return b != target_ && R.count(b) > 0; });
  };
  std::vector<Alternative*> target_paths;
  for (auto& a : alts_.at(target_))
    if (usable(a)) target_paths.push_back(&a);
  Exclusion ex;
  ex.target_choice = s.choice.count(target_) ? s.choice.at(target_) : -1;
  if (target_paths.empty()) return exclusions_.emplace(key, ex).first->second.excluded;
  // The emptiest world of any plan that moves R: the objects of R gone, every other standing
  // where it stands at first (they never move).
  WorldState w_r = initial_;
  for (int x : R) w_r.X_WO.erase(x);
  CandidateQuery q = gridQueryOf(cfg_, opt_.max_exclusion_spots);
  q.ngr_inflate_m = 0.0;  // touching the inflation margin still leaves the target's path free
  for (int o : s.order) {
    bool can = false, complete = true;
    std::vector<int> fewest;
    std::vector<std::pair<Pose2D, std::vector<double>>> holds;  // (base, grasp configuration) asked
    for (auto& a : alts_.at(o)) {
      if (can || !complete) break;
      if (!usable(a) || a.reach.trajectory.waypoints.empty()) continue;
      const auto& q_grasp = a.reach.trajectory.waypoints.back();
      if (std::any_of(holds.begin(), holds.end(),
                      [&](const auto& h) { return h.first == a.base && sameQ(h.second, q_grasp); }))
        continue;
      holds.emplace_back(a.base, q_grasp);
      WorldState w = w_r;
      w.X_WO[o] = initial_.X_WO.at(o);
      w.base = a.base;
      const WorldState held = pickAction(o, w, a.reach).after;
      std::vector<Vec2> asked;
      for (Alternative* t : target_paths) {
        if (can || !complete) break;
        q.ngr = &sweptOf(*t);
        const auto cands = putDownCandidates(scene_, held, o, held.base, motion_, q);
        if (cands.size() >= q.max_candidates) complete = false;  // the grid may have more spots
        for (const auto& c : cands) {
          const Vec2 p = c.X_WO.translation().head<2>();
          if (std::any_of(asked.begin(), asked.end(), [&](const Vec2& v) { return (v - p).norm() < 1e-9; })) continue;
          asked.push_back(p);
          if (budgetSpent() || motionCalls() - calls_at_start >= opt_.max_exclusion_calls) {
            complete = false;
            break;
          }
          WorldState wp = held;
          if (!(c.base == wp.base)) {
            const auto mv = baseMove(wp, c.base, refs::putDownBase(refs::putDownLocation(o, 1)),
                                     refs::baseMotionToPutDown(refs::putDownLocation(o, 1)));
            if (!mv) continue;
            wp = mv->after;
          }
          MotionQuery mq;
          mq.timeout_s = cfg_.motion_timeout_s;
          mq.seed = seedFor(o, std::llround(p.x() * 1e4), std::llround(p.y() * 1e4), 2);
          const MotionResult pl = placeOnce(wp, c.X_WO, mq);
          if (pl.status == MotionStatus::Ok && pl.trajectory.waypoints.size() >= 2) {
            can = true;
            break;
          }
          if (pl.status == MotionStatus::Blocked && !pl.blockers.empty() && (fewest.empty() || pl.blockers.size() < fewest.size()) &&
              std::none_of(pl.blockers.begin(), pl.blockers.end(), [&](int b) { return b == target_ || b == o; }))
            fewest = pl.blockers;
        }
      }
    }
    if (!can && complete && !holds.empty()) {
      ex.excluded = true;
      ex.object_id = o;
      ex.blockers = fewest;
      excluded_order_.push_back(key);
      break;
    }
  }
  return exclusions_.emplace(key, ex).first->second.excluded;
}

bool OptimalRun::execute(const ClearanceSolution& s) {
  ++rep_.certificate_attempts;
  outside_blockers_.clear();
  avoid_.clear();
  failed_put_downs_ = 0;
  std::map<int, std::set<int>> waits_for;
  // Each retry keeps the spots free that blocked a later put-down; every retry adds at least
  // one spot; at most max_certificate_retries are made and max_failed_put_downs put-downs
  // may fail in all.
  for (int attempt = 0;; ++attempt) {
    std::vector<std::pair<int, Pose>> avoid;
    if (executeOnce(s, waits_for, avoid)) return true;
    if (avoid.empty() || attempt >= opt_.max_certificate_retries || budgetSpent()) return false;
    avoid_.insert(avoid_.end(), avoid.begin(), avoid.end());
  }
}

bool OptimalRun::executeOnce(const ClearanceSolution& s, std::map<int, std::set<int>>& waits_for,
                             std::vector<std::pair<int, Pose>>& avoid) {
  res_.actions.clear();
  res_.put_downs.clear();
  world_ = initial_;
  robot_at_ = refs::kRobotInit;
  last_failure_.clear();
  if (!s.unknown.empty()) {
    last_failure_ = "the optimal set uses " + refs::object(s.unknown.front()) + ", whose paths were not asked (budget)";
    return false;
  }
  if (s.choice.at(target_) < 0) {
    last_failure_ = "the target's paths were not asked (budget)";
    return false;
  }
  // The objects in an order that works for the put-downs too: the next one is the first of
  // the set's order whose pick has an alternative with its blockers gone and whose put-down
  // is not known to need others of the set gone first. When every put-down spot of an object
  // is blocked, and the spot with the fewest blockers is blocked only by objects of the set
  // still standing, its pick is undone and it waits for those (each wait names an object not
  // yet waited for, so this ends).
  std::set<int> moved;
  std::vector<int> pending = s.order;
  std::vector<int> relayed;  // put down on the target's path for now
  auto pickable = [&](int o) -> int {
    const auto& list = alts_.at(o);
    auto gone = [&](int k) {
      const auto& b = list[static_cast<std::size_t>(k)].blockers;
      return std::all_of(b.begin(), b.end(), [&](int x) { return moved.count(x) > 0; });
    };
    const int chosen = s.choice.at(o);
    if (chosen >= 0 && gone(chosen)) return chosen;
    for (std::size_t k = 0; k < list.size(); ++k)
      if (gone(static_cast<int>(k))) return static_cast<int>(k);
    return -1;
  };
  while (!pending.empty()) {
    std::size_t pi = 0;
    int k = -1;
    for (; pi < pending.size(); ++pi) {
      const auto& w = waits_for[pending[pi]];
      if (!std::all_of(w.begin(), w.end(), [&](int x) { return moved.count(x) > 0; })) continue;
      if ((k = pickable(pending[pi])) >= 0) break;
    }
    if (pi == pending.size()) {
      if (last_failure_.empty()) last_failure_ = "no order of the set lets every object be picked and put down";
      return false;
    }
    const int o = pending[pi];
    const std::size_t prefix = res_.actions.size(), downs = res_.put_downs.size();
    const WorldState before = world_;
    const std::string at = robot_at_;
    if (!pickObject(o, k, moved)) return false;
    std::vector<std::pair<int, int>> remaining;
    std::set<int> mine = moved;
    for (int x : pending)
      if (x != o) {
        remaining.emplace_back(x, s.choice.at(x));
        mine.insert(x);
      }
    remaining.emplace_back(target_, s.choice.at(target_));
    std::vector<int> need;
    if (putDownObject(o, remaining, prefix, before, mine, need)) {
      moved.insert(o);
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(pi));
      continue;
    }
    outside_blockers_.clear();
    for (int b : put_down_blockers_)
      if (!mine.count(b)) outside_blockers_.push_back(b);
    // Waiting helps only for objects of the set still standing that can be picked before it.
    const bool can_wait =
        std::any_of(need.begin(), need.end(), [&](int x) { return moved.count(x) > 0 || pickable(x) >= 0; });
    if (!can_wait && opt_.relay_put_downs && !budgetSpent()) {
      // No spot outside the paths still to be used, and none blocked only by objects of the
      // set that can go first: put it down for now outside the paths of the other objects
      // still to be moved (on the target's path, perhaps), and again, outside the target's
      // path, once every other object of the set has been moved (the optimum counts objects,
      // not moves).
      std::vector<std::pair<int, int>> others(remaining.begin(), remaining.end() - 1);
      std::vector<int> unused;
      res_.put_downs.resize(downs);  // the record of the put-down that failed
      put_down_region_ = PutDownRegion::None;
      const bool down = putDownObject(o, others, prefix, before, mine, unused);
      put_down_region_ = PutDownRegion::FullNgr;
      if (down) {
        relayed.push_back(o);
        moved.insert(o);
        pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(pi));
        continue;
      }
    }
    if (need.empty() || budgetSpent() || ++failed_put_downs_ >= opt_.max_failed_put_downs) return false;
    bool put_in_way = false;
    for (int b : need)
      if (moved.count(b)) {
        avoid.emplace_back(b, world_.X_WO.at(b));
        put_in_way = true;
      } else {
        waits_for[o].insert(b);
      }
    if (put_in_way) return false;  // another attempt puts those down elsewhere
    // Undo the pick; the object waits for the objects that block its put-down.
    res_.actions.resize(prefix);
    res_.put_downs.resize(downs);
    world_ = before;
    robot_at_ = at;
  }
  if (!putRelayedDownAgain(s, relayed)) return false;
  return pickObject(target_, s.choice.at(target_), moved);
}

bool OptimalRun::putRelayedDownAgain(const ClearanceSolution& s, const std::vector<int>& relayed) {
  std::set<int> all(s.order.begin(), s.order.end());
  for (int o : relayed) {
    const std::size_t prefix = res_.actions.size();
    const WorldState before = world_;
    if (!repickObject(o)) return false;
    std::vector<int> need;
    put_down_k_ = 2;
    const bool down = putDownObject(o, {{target_, s.choice.at(target_)}}, prefix, before, all, need);
    put_down_k_ = 1;
    if (!down) return false;
  }
  return true;
}

bool OptimalRun::repickObject(int id) {
  std::vector<Pose2D> bases{world_.base};
  for (const auto& a : alts_.at(id))
    if (std::none_of(bases.begin(), bases.end(), [&](const Pose2D& b) { return b == a.base; })) bases.push_back(a.base);
  const auto grasps = graspsOf(id, world_.X_WO.at(id));
  for (std::size_t bi = 0; bi < bases.size() && !budgetSpent(); ++bi) {
    std::vector<PlanAction> seg;
    WorldState w = world_;
    const std::string sym = robot_at_;
    if (!(w.base == bases[bi])) {
      const auto mv = baseMove(w, bases[bi], refs::graspBase(id), refs::baseMotionToGrasp(id));
      if (!mv) continue;
      seg.push_back(*mv);
      w = mv->after;
      robot_at_ = refs::graspBase(id);
    }
    MotionQuery q;
    q.timeout_s = cfg_.motion_timeout_s;
    q.seed = seedFor(id, static_cast<std::int64_t>(bi), static_cast<std::int64_t>(res_.actions.size()), 4);
    q.fixed_ids = {target_};
    const MotionResult r = motion_.reach(w, id, grasps, q);
    if (r.status == MotionStatus::Ok) {
      PlanAction pick = pickAction(id, w, r);
      pick.args.back() = refs::putDownLocation(id, 1);  // picked from where this plan put it
      seg.push_back(pick);
      std::string why;
      if (valid(world_, res_.actions.size(), seg, why)) {
        for (auto& a : seg) res_.actions.push_back(std::move(a));
        world_ = res_.actions.back().after;
        return true;
      }
      ++res_.stats.motion_rejected;
      last_failure_ = "the pick of " + refs::object(id) + " from its first put-down failed the validator's rules (" + why + ")";
    }
    robot_at_ = sym;
  }
  if (last_failure_.empty()) last_failure_ = "no path to pick " + refs::object(id) + " again from its first put-down";
  return false;
}

PlanResult OptimalRun::run() {
  t0_ = Clock::now();
  calls0_ = motion_.calls();
  const std::optional<int> target = cfg_.target_id ? cfg_.target_id : scene_.target_id;
  if (!target) throw Error("no target object: the scene has no target_id and none was given");
  if (!scene_.findObject(*target)) throw Error("target object " + std::to_string(*target) + " is not in the scene");
  if (cfg_.goal_region) throw Error("--method optimal grasps the target; a goal region is not supported with it");
  if (cfg_.grid_rows < 1 || cfg_.grid_cols < 1) throw Error("placement grid rows and cols must be >= 1");
  if (cfg_.max_motion_calls < 0)
    throw Error("max_motion_calls must be >= 0 (0 = unlimited), got " + std::to_string(cfg_.max_motion_calls));
  target_ = *target;
  res_.method = Method::Optimal;
  res_.target_id = target_;
  res_.seed = cfg_.seed;
  res_.motion_name = motion_.name();
  initial_ = initialWorldState(scene_, motion_);
  res_.initial = initial_;

  // The graph is asked lazily: the search treats an object not asked yet as free to pick (a
  // relaxation, so its minimum stays a lower bound); when its optimal set uses such objects,
  // they are asked and the search runs again. An optimal set without unknown objects is
  // optimal for the whole closure too, so only the objects some optimal set of a relaxation
  // used are ever asked. Sets whose certificate plan failed are not tried again.
  RoundRecord rr;
  rr.round = 0;
  std::vector<std::string> failures;  // why the certificate plans of rejected sets failed
  std::set<std::vector<int>> rejected;
  ClearanceSearchResult sr;
  bool complete = true;
  double graph_s = 0.0;
  auto timed = [&](const std::vector<int>& ids) {
    const auto t = Clock::now();
    const bool ok = expandAll(ids);
    graph_s += std::chrono::duration<double>(Clock::now() - t).count();
    return ok;
  };
  // The loop's ngr plan of the same scene and seed, first: a validated plan too, so an upper
  // bound; the search then tries certificate plans only for sets smaller than it. And a check
  // of the model: a plan that moves fewer objects than the lower bound uses paths outside the
  // model, and then nothing is proven.
  int loop_moved = -1;
  PlanResult loop;
  if (opt_.loop_plan && !budgetSpent()) {
    TampConfig lc = cfg_;
    lc.method = Method::Ngr;
    lc.time_budget_used_s = cfg_.time_budget_used_s + elapsed();
    if (cfg_.max_motion_calls > 0) lc.max_motion_calls = std::max(1L, cfg_.max_motion_calls - motionCalls());
    const auto tp = makeEmbeddedTaskPlanner();
    if (opt_.loop_result) {  // planned by the caller with cfg_'s settings
      loop = *opt_.loop_result;
      calls0_ -= loop.stats.motion_planner_calls;
      t0_ -= std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(loop.stats.total_s));
    } else {
      loop = planClearance(scene_, lc, motion_, *tp);
    }
    if (loop.success()) {
      ValidatorConfig vc;
      vc.require_goal = true;
      if (validatePlan(scene_, loop, motion_, vc).valid) loop_moved = loop.stats.obstacles_moved;
    }
    // Its paths belong to the model: each object's first pick, from where the object stood at
    // first (its blockers in the initial world were all moved before it, as in every plan).
    if (loop_moved >= 0 && opt_.loop_paths_in_model)
      for (const auto& a : loop.actions)
        if (a.kind == ActionKind::PickUp && !loop_picks_.count(a.object_id)) loop_picks_.emplace(a.object_id, a);
  }
  bool stand_in = false;  // the search's set had the loop's plan's size or more: that plan stands
  complete = timed({target_});
  for (long nodes = 0; complete;) {
    std::vector<int> unknown;
    ClearanceSearchConfig sc = opt_.search;
    if (sc.max_accept_calls > 0) sc.max_accept_calls += static_cast<int>(rejected.size());
    if (sc.max_nodes > 0) sc.max_nodes = std::max(1L, sc.max_nodes - nodes);
    sr = solveMinimumClearance(graph(), sc, [&](const ClearanceSolution& s) {
      // At most max_accept_calls sets get a certificate attempt over all the searches.
      // No set of the loop's plan's size or more can improve on it: its plan stands for this
      // one, and the search has its lower bound.
      if (loop_moved >= 0 && s.size() >= loop_moved) {
        stand_in = true;
        return true;
      }
      const bool spent = opt_.search.max_accept_calls > 0 && static_cast<int>(rejected.size()) >= opt_.search.max_accept_calls;
      if (spent) return false;
      if (!s.unknown.empty()) {
        unknown = s.unknown;
        return true;  // ask those first, then search again
      }
      std::vector<int> key = s.order;
      std::sort(key.begin(), key.end());
      if (rejected.count(key) || budgetSpent()) return false;
      if (execute(s)) return true;
      if (rejected.empty()) {
        first_rejected_ = key;
        first_outside_ = outside_blockers_;
        first_target_choice_ = s.choice.at(target_);
      }
      rejected.insert(key);
      failures.push_back(last_failure_);
      return false;
    }, [&](const ClearanceSolution& s) { return excludedByPutDowns(s); });
    nodes += sr.nodes;
    sr.nodes = nodes;
    if (unknown.empty()) break;
    sr.accepted.reset();
    complete = timed(unknown);
  }
  growFromRejected(sr, complete, loop_moved, failures, timed);
  settle(sr, complete, stand_in, loop_moved, loop, failures, graph_s, rr);
  return std::move(res_);
}

// No optimal set had a certificate plan: an upper bound from the first rejected set, grown
// by the objects outside it that blocked the put-down that ended its plan (each round asks
// those objects, orders the grown set and tries it; a few rounds at most).
// The sets excluded by a put-down come first, those whose put-down has the fewest blockers
// first: grown by them, a set of the lower bound's size can result.
void OptimalRun::growFromRejected(ClearanceSearchResult& sr, bool& complete, int loop_moved,
                                  std::vector<std::string>& failures,
                                  const std::function<bool(const std::vector<int>&)>& timed) {
  std::vector<std::tuple<std::vector<int>, std::vector<int>, int>> seeds;
  for (const auto& key : excluded_order_) {
    const Exclusion& ex = exclusions_.at(key);
    if (!ex.blockers.empty()) seeds.emplace_back(key, ex.blockers, ex.target_choice);
  }
  std::stable_sort(seeds.begin(), seeds.end(),
                   [](const auto& a, const auto& b) { return std::get<1>(a).size() < std::get<1>(b).size(); });
  if (seeds.size() > static_cast<std::size_t>(std::max(0, opt_.max_grown_excluded)))
    seeds.resize(static_cast<std::size_t>(std::max(0, opt_.max_grown_excluded)));
  if (!first_rejected_.empty()) seeds.emplace_back(first_rejected_, first_outside_, first_target_choice_);
  for (const auto& [seed_set, seed_grow, seed_target] : seeds) {
    if (sr.accepted || !complete || budgetSpent()) break;
    first_target_choice_ = seed_target;
    std::set<int> R(seed_set.begin(), seed_set.end());
    std::vector<int> grow = seed_grow;
    for (int round = 0; round < opt_.max_grown_sets && !grow.empty() && !budgetSpent(); ++round) {
      R.insert(grow.begin(), grow.end());
      if (loop_moved >= 0 && static_cast<int>(R.size()) >= loop_moved) break;  // no better than the loop's plan
      if (!timed(grow)) {
        complete = false;
        break;
      }
      auto s = orderOf(R, first_target_choice_);
      // An object of the grown set whose picks all need objects outside it: add the
      // blockers of its alternative with the fewest, asked first.
      for (int more = 0; !s && more < 3 && !budgetSpent(); ++more) {
        std::vector<int> add;
        for (int o : R) {
          const std::vector<int>* best = nullptr;
          for (const auto& a : alts_.at(o))
            if (std::find(a.blockers.begin(), a.blockers.end(), target_) == a.blockers.end() &&
                (!best || a.blockers.size() < best->size()))
              best = &a.blockers;
          if (best)
            for (int b : *best)
              if (!R.count(b)) add.push_back(b);
        }
        if (add.empty()) break;
        std::sort(add.begin(), add.end());
        add.erase(std::unique(add.begin(), add.end()), add.end());
        R.insert(add.begin(), add.end());
        if (!timed(add)) break;
        s = orderOf(R, first_target_choice_);
      }
      if (!s) break;
      if (execute(*s)) {
        sr.accepted = *s;
        break;
      }
      failures.push_back(last_failure_);
      grow = outside_blockers_;
    }
  }
}

// The result from the search and the loop's plan: the plan that stands, its status, the
// bounds and why they are not proven, and the statistics.
void OptimalRun::settle(const ClearanceSearchResult& sr, bool complete, bool stand_in, int loop_moved,
                        const PlanResult& loop, const std::vector<std::string>& failures, double graph_s,
                        RoundRecord rr) {
  const bool use_loop = loop_moved >= 0 && (stand_in || !sr.accepted || loop_moved < sr.accepted->size());
  res_.stats.motion_planning_s += graph_s;
  rep_.closure_objects = static_cast<int>(alts_.size());
  rep_.search_nodes = sr.nodes;
  rep_.lower_bound = sr.lower_bound;
  std::vector<std::string> why;
  if (!complete) why.push_back("the blocking graph is incomplete (" + budgetReason() + "); objects not asked count as free");
  if (!sr.exhausted) why.push_back("the exact search stopped at its node budget");
  if (use_loop) {
    rep_.upper_bound = loop_moved;
    res_.actions = loop.actions;
    res_.put_downs = loop.put_downs;
    res_.target_path = loop.target_path;
    res_.stats.ngr_relaxed = loop.stats.ngr_relaxed;
    res_.status = PlanStatus::Success;
    res_.reason = "goal reached";
    std::ostringstream os;
    os << "the upper bound is the loop's ngr plan (" << loop_moved << " object(s) to move)";
    if (!failures.empty()) os << "; the certificate plans of the optimal sets failed (first: " << failures.front() << ")";
    why.push_back(os.str());
    rr.outcome = "optimum: " + std::to_string(loop_moved) + " object(s) to move, the loop's ngr plan";
  } else if (sr.accepted) {
    rep_.upper_bound = sr.accepted->size();
    ValidatorConfig vc;
    vc.require_goal = true;
    const ValidationReport v = validatePlan(scene_, res_, motion_, vc);
    if (!v.valid) {
      why.push_back("the certificate plan fails the validator: " + v.summary());
      res_.status = PlanStatus::MotionFailed;
      res_.reason = "the certificate plan fails the validator";
    } else {
      res_.status = PlanStatus::Success;
      res_.reason = "goal reached";
    }
    if (rep_.upper_bound > rep_.lower_bound && !failures.empty())
      why.push_back("the certificate plans of the " + std::to_string(rep_.lower_bound) +
                    "-object sets failed (first: " + failures.front() + ")");
    std::ostringstream os;
    os << "optimum: " << rep_.upper_bound << " object(s) to move";
    for (int o : sr.accepted->order) os << " " << refs::object(o);
    rr.outcome = os.str();
    for (const auto& [o, k] : sr.accepted->choice) {
      if (k < 0) continue;
      for (int b : alts_.at(o)[static_cast<std::size_t>(k)].blockers)
        rr.learned.push_back("(obstructs " + refs::object(b) + " " + refs::armMotionToGrasp(o) + " " + refs::object(o) + ")");
    }
    auto& ta = alts_.at(target_)[static_cast<std::size_t>(sr.accepted->choice.at(target_))];
    res_.target_path = sweptOf(ta);
  } else {
    res_.actions.clear();
    res_.put_downs.clear();
    if (sr.infeasible && complete) {
      res_.status = PlanStatus::TargetUnreachable;
      res_.reason = "no set of objects to move gives the target a path (every alternative passes objects that cannot be cleared)";
      why.push_back("infeasible");
    } else if (budgetSpent() || !complete) {
      const bool calls_spent = cfg_.max_motion_calls > 0 && motionCalls() >= cfg_.max_motion_calls;
      res_.status = !calls_spent && timeUp() ? PlanStatus::Timeout : PlanStatus::BudgetExhausted;
      res_.reason = budgetReason();
      if (complete) why.push_back(budgetReason());
    } else {
      res_.status = PlanStatus::MotionFailed;
      res_.reason = "no certificate plan for the optimal sets tried: " + last_failure_;
      why.push_back(res_.reason);
    }
    rr.outcome = res_.reason;
  }
  res_.rounds.push_back(rr);
  std::map<int, int> downs;
  for (const auto& a : res_.actions)
    if (a.kind == ActionKind::PutDownForClearance || a.kind == ActionKind::PutDownGeneral) ++downs[a.object_id];
  for (const auto& [id, n] : downs) {
    if (id == target_) continue;
    ++res_.stats.obstacles_moved;
    res_.stats.obstacle_moves += n;
    if (n >= 2) ++res_.stats.moved_twice_or_more;
  }
  res_.stats.motion_planner_calls = motionCalls();
  res_.stats.actions = static_cast<int>(res_.actions.size());
  res_.stats.total_s = elapsed();
  res_.time_capped = timeUp();
  rep_.motion_calls = motionCalls();
  if (loop_moved >= 0 && loop_moved < rep_.lower_bound)
    why.push_back("the loop's ngr plan moves " + std::to_string(loop_moved) + " object(s), fewer than the lower bound of " +
                  std::to_string(rep_.lower_bound) + ": its paths lie outside the model");
  rep_.proven = res_.success() && sr.exhausted && complete && rep_.upper_bound == rep_.lower_bound &&
                !(loop_moved >= 0 && loop_moved < rep_.lower_bound);
  for (const auto& w : why) rep_.why_not_proven += (rep_.why_not_proven.empty() ? "" : "; ") + w;
  if (rep_.proven) rep_.why_not_proven.clear();
  res_.optimum = rep_;
}

}  // namespace

PlanResult planOptimal(const world_model::Scene& scene, const TampConfig& config, MotionInterface& motion,
                       const OptimalConfig& optimal) {
  OptimalRun run(scene, config, motion, optimal);
  PlanResult result = run.run();
  result.assumptions = motion.assumptions(plannedStates(result));
  return result;
}

}  // namespace octoclear::tamp
