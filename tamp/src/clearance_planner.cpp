#include "octoclear/tamp/clearance_planner.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/optimal.h"
#include "octoclear/tamp/pose_generation.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/atomic_file.h"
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

GraspSet graspSetFromString(const std::string& s) {
  if (s == "side") return GraspSet::Side;
  if (s == "top") return GraspSet::Top;
  if (s == "all") return GraspSet::All;
  throw Error("unknown grasp set '" + s + "': expected side, top or all");
}

const char* toString(GraspSet g) {
  switch (g) {
    case GraspSet::Side: return "side";
    case GraspSet::Top: return "top";
    case GraspSet::All: return "all";
  }
  return "?";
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

const char* toString(TaskPlan::Status s) {
  switch (s) {
    case TaskPlan::Status::Solved: return "solved";
    case TaskPlan::Status::Unsolvable: return "unsolvable";
    case TaskPlan::Status::Timeout: return "timeout";
    case TaskPlan::Status::Failed: return "failed";
  }
  return "?";
}

WorldState initialWorldState(const world_model::Scene& scene, const MotionInterface& motion) {
  WorldState w;
  w.base = scene.robot.base;
  w.arm_q = motion.readyConfiguration();
  for (const auto& o : scene.objects) w.X_WO[o.id] = o.X_WO;
  return w;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

bool samePose(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() < 1e-9 &&
         (a.linear() - b.linear()).norm() < 1e-9;
}

/// The validator's rules (validator.h defaults): the loop holds every motion answer to them
/// before binding it, so that the validator never rejects a plan the loop accepted.
const ValidatorConfig& rules() {
  static const ValidatorConfig c{};
  return c;
}
bool closePose(const Pose& a, const Pose& b) {
  if ((a.translation() - b.translation()).norm() > rules().position_tolerance_m) return false;
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) <= rules().angle_tolerance_rad;
}
bool closeBase(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y) <= rules().position_tolerance_m &&
         std::abs(wrapAngle(a.yaw - b.yaw)) <= rules().angle_tolerance_rad;
}
/// True when a TCP position (object frame) lies on the object, as the validator requires.
bool tcpOnObject(const world_model::Shape& shape, const Vec3& p_O) {
  return std::abs(p_O.z()) <= 0.5 * shape.height_m + rules().position_tolerance_m &&
         footprintContains(footprintOf(shape, Pose::Identity()), p_O.head<2>(), rules().position_tolerance_m);
}

/// A path to an object found with the movable objects ignored (kept for the NGR and reused
/// when it has become free).
struct StoredPath {
  Pose X_WO;
  Pose2D base;
  MotionResult result;
  std::optional<SweptRegion> swept;  // path + object volume, lazily
};

/// A put-down chosen ahead (at the MoveBase before it).
struct PendingPutDown {
  int object_id = -1;
  PutDownCandidate candidate;
  BaseMoveResult base_move;
  MotionResult place;
  long world_version = 0;
};

enum class Outcome { Verified, Replan, Failed };

class Run {
 public:
  Run(const world_model::Scene& scene, const TampConfig& cfg, MotionInterface& motion, TaskPlanner& tp)
      : scene_(scene), cfg_(cfg), motion_(motion), tp_(tp), rng_(cfg.seed * 0x9E3779B97F4A7C15ull + 17) {}

  PlanResult run();

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  bool goalHolds() const {
    if (goal_.place_in_goal_region) {
      auto it = sym_.location.find(goal_.target_id);
      return it != sym_.location.end() && it->second == refs::goalLocation(goal_.target_id);
    }
    return sym_.held && *sym_.held == goal_.target_id;
  }
  void fail(PlanStatus s, std::string reason) {
    res_.status = s;
    res_.reason = std::move(reason);
  }
  long motionCalls() const { return motion_.calls() - calls0_; }
  /// True when the deterministic budget (motion calls) is spent or the wall-clock cap is hit.
  bool budgetSpent() const {
    return (cfg_.max_motion_calls > 0 && motionCalls() >= cfg_.max_motion_calls) || elapsed() > cfg_.time_budget_s;
  }
  /// Ends the run with budget_exhausted, naming the budget that was spent.
  void failBudget() {
    if (cfg_.max_motion_calls > 0 && motionCalls() >= cfg_.max_motion_calls) {
      fail(PlanStatus::BudgetExhausted, "the motion budget of " + std::to_string(cfg_.max_motion_calls) +
                                            " motion-planner calls (max_motion_calls) was spent");
    } else {
      res_.time_capped = true;
      std::ostringstream os;
      os << "the wall-clock safety cap of " << cfg_.time_budget_s << " s (time_budget_s) was hit after "
         << motionCalls() << " motion-planner calls";
      fail(PlanStatus::BudgetExhausted, os.str());
    }
  }
  /// A motion query about object `object_id` (-1: a put-down at X_goal) in the world `w`.
  /// Its seed comes from the question itself (the run's seed, the object, the world it is
  /// asked in, the objects that must stay, the goal), so that runs which ask the same question
  /// (two methods before their put-downs differ) get the same answer; asking the same
  /// question again gets a fresh seed.
  MotionQuery query(const WorldState& w, int object_id, const std::vector<int>& extra_fixed = {},
                    const Pose* X_goal = nullptr) {
    MotionQuery q;
    q.timeout_s = cfg_.motion_timeout_s;
    if (object_id >= 0) q.fixed_ids = fixedFor(object_id);
    q.fixed_ids.insert(q.fixed_ids.end(), extra_fixed.begin(), extra_fixed.end());
    std::sort(q.fixed_ids.begin(), q.fixed_ids.end());
    q.fixed_ids.erase(std::unique(q.fixed_ids.begin(), q.fixed_ids.end()), q.fixed_ids.end());
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the question
    auto mix = [&h](std::int64_t v) {
      for (int i = 0; i < 8; ++i) {
        h ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xffu;
        h *= 1099511628211ull;
      }
    };
    auto quant = [](double x) { return static_cast<std::int64_t>(std::llround(x * 1e4)); };  // 0.1 mm, 0.1 mrad
    auto mixPose = [&](const Pose& X) {
      for (int k = 0; k < 3; ++k) mix(quant(X.translation()[k]));
      mix(quant(yawOf(X)));
    };
    mix(static_cast<std::int64_t>(cfg_.seed));
    mix(object_id);
    mix(quant(w.base.x));
    mix(quant(w.base.y));
    mix(quant(w.base.yaw));
    for (double a : w.arm_q) mix(quant(a));
    for (const auto& [id, X] : w.X_WO) {
      mix(id);
      mixPose(X);
    }
    mix(w.held_id ? *w.held_id : -1);
    for (int f : q.fixed_ids) mix(f);
    if (X_goal) mixPose(*X_goal);
    const std::uint64_t n = questions_[h]++;
    q.seed = static_cast<unsigned>(((h ^ (h >> 32)) + 7919ull * n) & 0xffffffffu);
    return q;
  }
  /// The motion level's grasp candidates of an object where it stands now, without those
  /// whose TCP is not on the object (the validator rejects such a grasp: e.g. a side grasp's
  /// TCP height above a flat box). Generated again once the object has moved: the candidates
  /// are spread about W's axes, so an object put down turned has other ones in its own frame.
  const std::vector<GraspCandidate>& graspsOf(int id) {
    world_model::MovableObject o = *scene_.findObject(id);
    if (auto w = world_.X_WO.find(id); w != world_.X_WO.end()) o.X_WO = w->second;
    auto it = grasps_.find(id);
    if (it != grasps_.end() && samePose(it->second.first, o.X_WO)) return it->second.second;
    std::vector<GraspCandidate> kept;
    for (const auto& g : motion_.grasps(o, cfg_.grasps))
      if (tcpOnObject(o.shape, g.X_OG.translation())) kept.push_back(g);
    auto& slot = grasps_[id];
    slot = {o.X_WO, std::move(kept)};
    return slot.second;
  }
  /// Why a pick answer breaks the validator's grasp rules ("" when it does not): the contact
  /// segment where the validator allows it and short enough, the arm ending at the declared
  /// grasp, the TCP on the object.
  std::string pickGraspIssue(int id, const MotionResult& r, const Pose2D& base) const;
  std::vector<int> fixedFor(int id) const;
  std::vector<Vec3> tcpPath(const Pose2D& base, const ArmTrajectory& t) const {
    std::vector<Vec3> out;
    for (const auto& q : t.waypoints) out.push_back(motion_.tcpPose(base, q).translation());
    return out;
  }
  bool pickPathFree(int id, const ArmTrajectory& t) const { return pickPathCheck(id, t).free(); }
  /// What a pick path touches, with the validator's rules (its own object only in the contact
  /// part), the robot at its current base.
  PathCheck pickPathCheck(int id, const ArmTrajectory& t) const { return pickPathCheck(id, t, world_.base); }
  /// The same with the base at `base` (the arm and the objects as they are now).
  PathCheck pickPathCheck(int id, const ArmTrajectory& t, const Pose2D& base) const;
  /// True when a put-down (path with the object held, the put-down pose, the retreat) passes
  /// the validator's rules in the world `w` (object held, base set).
  bool placeConsistent(const WorldState& w, int id, const MotionResult& place) const;
  /// The validator's rule for the part of a path where the gripper may touch its own object:
  /// it ends the path or starts it, and the TCP travels at most max_contact_travel_m in it.
  bool contactAllowed(const Pose2D& base, const ArmTrajectory& t) const;
  /// True when a base move (its arm motion first, then the drive) passes the validator's
  /// checks: the arm motion starts where the arm is and touches nothing, the drive joins the
  /// start and `goal` and touches nothing.
  bool baseConsistent(const WorldState& w, const BaseMoveResult& mb, const Pose2D& goal) const {
    WorldState driven = w;
    if (!mb.arm_before.empty()) {
      if (mb.arm_before.waypoints.front() != w.arm_q || !motion_.checkArmPath(w, mb.arm_before).free()) return false;
      driven.arm_q = mb.arm_before.waypoints.back();
    }
    if (mb.trajectory.empty()) return closeBase(w.base, goal);
    return closeBase(mb.trajectory.waypoints.front(), w.base) && closeBase(mb.trajectory.waypoints.back(), goal) &&
           motion_.checkBasePath(driven, mb.trajectory).free();
  }
  const SweptRegion& sweptOf(int id);
  SweptRegion targetNgr();
  SweptRegion fullNgr(int exclude_id);
  MotionResult timedReach(int id);
  void learn(int id, const MotionResult& r, RoundRecord& rr);
  /// Before obstacle `c` is moved: for every object X that `c` was learned to obstruct, asks
  /// the motion level (a reach from the current world, `c` kept in place) whether X's path
  /// still needs `c` moved. Facts that no longer hold are dropped (recorded in rr.learned).
  /// Replan when `c` obstructs nothing any more, else Verified (go on with the plan).
  Outcome recheckObstructions(int c, RoundRecord& rr);
  /// The re-check of the facts obstructs(c, _, x) (recheckObstructions), after those of the
  /// obstacles x themselves (top down, each object once: `visiting`); false when the budget ran out.
  bool recheckFacts(int c, std::vector<std::string>& freed, std::set<int>& visiting, RoundRecord& rr);
  /// How many objects would be moved for x alone to clear `ids`: those of them, and of what
  /// obstructs them in turn, that wait for nothing but x and this chain.
  std::size_t chainCost(const std::vector<int>& ids, int x) const;
  /// Drops obstacle(b) and b's clearance facts once b obstructs nothing.
  void forgetIfFree(int b, RoundRecord& rr);
  /// Adds obstructs(b, LARM_MP_obj, obj) for each blocker b, with obstacle(b) and
  /// isClearanceLocation(TABLE1_LOCb.., b, obj) unless the method learns no obstacles.
  void addObstructs(int obj, const std::vector<int>& blockers, RoundRecord& rr);
  /// Removes obstructs(b, ., x), recorded in rr.learned with `why`, and counts the drop.
  void dropObstructs(int b, int x, const std::string& why, RoundRecord& rr);
  /// Plans the paths to `ids` again (they changed: an obstacle on them has to stay) and learns
  /// their blockers, so that the NGR of the next put-downs keeps the new paths free.
  void reprobe(const std::set<int>& ids, RoundRecord& rr);
  std::optional<PendingPutDown> choosePutDown(int id, const std::string& loc, bool allow_base_move,
                                              std::string& why);
  Outcome verify(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr);
  Outcome doMoveBase(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr);
  Outcome doPickUp(const GroundAction& a, int round, RoundRecord& rr);
  Outcome doPutDown(const GroundAction& a, bool clearance, int round, RoundRecord& rr);
  void exportRound(int round, const std::string& problem);
  /// Folds each run of consecutive MOVEBASE actions of the verified plan into one (from the
  /// first's start to the last's goal) and drops moves that end where they start.
  void compactBaseMoves();
  /// The base pose ROBOT_GP_OBJECT<id> stands for: the home base when the object is in its
  /// workspace, else one at the nearest table edge that reaches it.
  const Pose2D& graspBase(int id);

  const world_model::Scene& scene_;
  const TampConfig& cfg_;
  MotionInterface& motion_;
  TaskPlanner& tp_;
  std::mt19937_64 rng_;
  PlanResult res_;
  WorldState world_;
  long world_version_ = 0;
  /// Bumped whenever an object leaves or reaches the table (picks, put-downs).
  long objects_version_ = 0;
  /// objects_version_ at which a re-check of obstructs(c, ., x) was last made, per (c, x).
  std::map<std::pair<int, int>, std::pair<bool, long>> asked_;
  /// How often obstructs(b, traj, x) was dropped by a re-check, per (b, x): bounds relearning.
  std::map<std::pair<int, int>, int> drops_;
  SymbolicState sym_;
  GoalSpec goal_;
  Pose2D home_;
  std::map<int, StoredPath> paths_;
  std::map<int, std::pair<Pose, std::vector<GraspCandidate>>> grasps_;  ///< per object: where, and its grasps there
  std::map<std::string, PendingPutDown> pending_;
  std::set<int> probed_;
  /// Objects whose grasp bases were compared (timedReach), with the pose they were compared at.
  std::map<int, Pose> based_;
  std::map<int, std::vector<Pose2D>> grasp_bases_;  ///< candidate base poses per object, first = current
  /// Paths to an object avoid these: objects that cannot be moved while it stands (every path
  /// to them passes it, or something waiting for it). A cycle broken, not an unmovable object.
  std::map<int, std::set<int>> avoid_;
  std::set<int> unmovable_;  ///< obstacles that turned out ungraspable: paths must avoid them
  Clock::time_point t0_;
  long calls0_ = 0;
  std::map<std::uint64_t, std::uint64_t> questions_;  ///< motion questions asked so far (query())
};

std::size_t Run::chainCost(const std::vector<int>& ids, int x) const {
  // The objects moved for x alone: the given ones and, transitively, what obstructs them, as
  // long as each waits for nothing but x and this chain. An object also needed elsewhere is
  // moved anyway and costs nothing here.
  std::set<int> chain(ids.begin(), ids.end());
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [b, t, o] : sym_.obstructs)
      if (chain.count(o) && !chain.count(b) && b != x) grew |= chain.insert(b).second;
  }
  std::size_t n = 0;
  for (int b : chain) {
    bool only_here = true;
    for (const auto& [o, t, w] : sym_.obstructs)
      if (o == b && w != x && !chain.count(w)) only_here = false;
    if (only_here) ++n;
  }
  return n;
}

std::vector<int> Run::fixedFor(int id) const {
  // Every object waiting (directly or transitively) for `id` to be moved, and the target.
  std::set<int> out, frontier{id};
  while (!frontier.empty()) {
    std::set<int> next;
    for (const auto& [b, t, o] : sym_.obstructs)
      if (frontier.count(b) && !out.count(o) && o != id) {
        out.insert(o);
        next.insert(o);
      }
    frontier = next;
  }
  if (id != goal_.target_id) out.insert(goal_.target_id);
  for (int u : unmovable_)
    if (u != id) out.insert(u);
  if (auto a = avoid_.find(id); a != avoid_.end()) out.insert(a->second.begin(), a->second.end());
  return {out.begin(), out.end()};
}

PathCheck Run::pickPathCheck(int id, const ArmTrajectory& t, const Pose2D& base) const {
  PathCheck out;
  if (t.waypoints.size() < 2 || !t.hasContact() || t.waypoints.front() != world_.arm_q) {
    out.hits_static = true;
    return out;
  }
  WorldState now = world_;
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
  if (before.waypoints.size() >= 2) add(motion_.checkArmPath(now, before));
  add(motion_.checkArmPath(without, contact));
  if (after.waypoints.size() >= 2) add(motion_.checkArmPath(now, after));
  out.colliding_ids.assign(ids.begin(), ids.end());
  return out;
}

bool Run::contactAllowed(const Pose2D& base, const ArmTrajectory& t) const {
  if (!t.hasContact()) return true;
  const int n = static_cast<int>(t.waypoints.size());
  if (t.contact_end >= n || !(t.contact_end == n - 1 || t.contact_begin == 0)) return false;
  const double d = (motion_.tcpPose(base, t.waypoints[t.contact_begin]).translation() -
                    motion_.tcpPose(base, t.waypoints[t.contact_end]).translation()).norm();
  return d <= rules().max_contact_travel_m;
}

std::string Run::pickGraspIssue(int id, const MotionResult& r, const Pose2D& base) const {
  const ArmTrajectory& t = r.trajectory;
  if (t.waypoints.size() < 2) return "the pick has no arm trajectory";
  if (!contactAllowed(base, t)) return "the contact segment is misplaced or longer than the validator allows";
  const Pose X_WG = motion_.tcpPose(base, t.waypoints.back());
  const Pose& X_WO = world_.X_WO.at(id);
  if (!closePose(X_WO.inverse() * X_WG, r.X_OG)) return "the arm ends away from the declared grasp (IK residual)";
  if (!tcpOnObject(scene_.findObject(id)->shape, X_WO.inverse() * X_WG.translation()))
    return "the grasp is not on the object";
  return {};
}

bool Run::placeConsistent(const WorldState& w, int id, const MotionResult& pl) const {
  const auto& shape = scene_.findObject(id)->shape;
  if (pl.trajectory.waypoints.size() < 2 || pl.trajectory.waypoints.front() != w.arm_q) return false;
  if (!motion_.checkArmPath(w, pl.trajectory).free()) return false;
  // Where the gripper really leaves the object (the validator's derivation) must be the
  // declared put-down pose, position and orientation, upright on the table top.
  const Pose X_put = motion_.tcpPose(w.base, pl.trajectory.waypoints.back()) * w.X_GO;
  if ((X_put.translation() - pl.X_WO_placed.translation()).norm() > 1e-3) return false;
  if (!closePose(X_put, pl.X_WO_placed)) return false;
  if (pl.X_WO_placed.linear().col(2).z() < std::cos(rules().angle_tolerance_rad)) return false;
  if (std::abs(X_put.translation().z() - 0.5 * shape.height_m) > 4.9e-3) return false;
  if (std::abs(pl.X_WO_placed.translation().z() - 0.5 * shape.height_m) > 4.9e-3) return false;
  if (!placementFree(scene_, w, id, pl.X_WO_placed, 0.0, 0.0)) return false;
  if (pl.retreat.empty()) return true;
  WorldState placed = w;
  placed.held_id.reset();
  placed.X_WO[id] = pl.X_WO_placed;
  const auto& r = pl.retreat.waypoints;
  if (r.front() != pl.trajectory.waypoints.back()) return false;
  if (!pl.retreat.hasContact()) return motion_.checkArmPath(placed, pl.retreat).free();
  if (!contactAllowed(w.base, pl.retreat)) return false;
  WorldState without = placed;
  without.X_WO.erase(id);
  ArmTrajectory before{{r.begin(), r.begin() + pl.retreat.contact_begin + 1}};
  ArmTrajectory contact{{r.begin() + pl.retreat.contact_begin, r.begin() + pl.retreat.contact_end + 1}};
  ArmTrajectory rest{{r.begin() + pl.retreat.contact_end, r.end()}};
  return (before.waypoints.size() < 2 || motion_.checkArmPath(placed, before).free()) &&
         motion_.checkArmPath(without, contact).free() &&
         (rest.waypoints.size() < 2 || motion_.checkArmPath(placed, rest).free());
}

const SweptRegion& Run::sweptOf(int id) {
  StoredPath& p = paths_.at(id);
  if (!p.swept) {
    SweptRegion r = SweptRegion::overTable(scene_.table, cfg_.ngr_resolution_m);
    r.addObject(scene_.findObject(id)->shape, p.X_WO);
    motion_.sweep(p.base, p.result.trajectory, std::nullopt, r);
    p.swept = std::move(r);
  }
  return *p.swept;
}

SweptRegion Run::targetNgr() {
  const int t = goal_.target_id;
  if (paths_.count(t) && samePose(paths_.at(t).X_WO, world_.X_WO.at(t))) return sweptOf(t);
  SweptRegion r = SweptRegion::overTable(scene_.table, cfg_.ngr_resolution_m);
  r.addObject(scene_.findObject(t)->shape, world_.X_WO.at(t));
  return r;
}

SweptRegion Run::fullNgr(int exclude_id) {
  SweptRegion r = targetNgr();
  for (int b : sym_.obstacles) {
    if (b == exclude_id || !sym_.location.count(b)) continue;
    if (paths_.count(b) && samePose(paths_.at(b).X_WO, world_.X_WO.at(b))) {
      r.unite(sweptOf(b));
    } else {
      r.addObject(scene_.findObject(b)->shape, world_.X_WO.at(b));
    }
  }
  return r;
}

MotionResult Run::timedReach(int id) {
  const auto t = Clock::now();
  WorldState w = world_;
  w.base = graspBase(id);
  MotionResult r = motion_.reach(w, id, graspsOf(id), query(w, id));
  // The first question about an object where it stands: when its path from the first grasp
  // base is blocked (or there is none), ask from its other grasp bases too and stand where
  // the fewest objects are in the way (seed 40046: 5 from the home side, none from the far
  // one). Ties keep the earlier base (the home side first).
  if (cfg_.drive_around && r.status != MotionStatus::Ok && r.status != MotionStatus::Timeout) {
    auto& bases = grasp_bases_[id];
    const auto seen = based_.find(id);
    if (bases.size() > 1 && (seen == based_.end() || !samePose(seen->second, world_.X_WO.at(id)))) {
      based_[id] = world_.X_WO.at(id);
      auto cost = [](const MotionResult& m) {
        return m.status == MotionStatus::Ok        ? std::size_t{0}
               : m.status == MotionStatus::Blocked ? m.blockers.size()
                                                   : std::numeric_limits<std::size_t>::max();
      };
      std::size_t best = 0;
      for (std::size_t k = 1; k < bases.size() && cost(r) > 0 && !budgetSpent(); ++k) {
        WorldState wk = world_;
        wk.base = bases[k];
        MotionResult rk = motion_.reach(wk, id, graspsOf(id), query(wk, id));
        ++res_.stats.grasp_base_queries;
        if (rk.status == MotionStatus::Timeout || cost(rk) >= cost(r)) continue;
        r = std::move(rk);
        best = k;
      }
      if (best > 0) {
        std::rotate(bases.begin(), bases.begin() + static_cast<std::ptrdiff_t>(best),
                    bases.begin() + static_cast<std::ptrdiff_t>(best) + 1);
        w.base = bases.front();
        ++res_.stats.grasp_bases_chosen;
      }
    }
  }
  // The paper's method leaves an obstacle where it was cleared to: a path that would need one
  // moved again (the NGR could not know this path: it was found later, from another base or
  // around a cycle) is planned again with the cleared obstacles standing, and kept when one
  // exists.
  std::vector<int> cleared;
  for (int pass = 0; pass < 3 && cfg_.method == Method::Ngr && r.status == MotionStatus::Blocked; ++pass) {
    bool more = false;
    for (int b : r.blockers)
      if (b != goal_.target_id && sym_.put_downs.count(b) && sym_.put_downs.at(b) > 0 &&
          std::find(cleared.begin(), cleared.end(), b) == cleared.end()) {
        cleared.push_back(b);
        more = true;
      }
    if (!more || budgetSpent()) break;
    MotionResult around = motion_.reach(w, id, graspsOf(id), query(w, id, cleared));
    if (around.status != MotionStatus::Ok && around.status != MotionStatus::Blocked) break;
    r = std::move(around);
    ++res_.stats.paths_around_cleared;
  }
  res_.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
  if (r.status == MotionStatus::Ok || r.status == MotionStatus::Blocked) {
    StoredPath p;
    p.X_WO = world_.X_WO.at(id);
    p.base = w.base;
    p.result = r;
    paths_[id] = std::move(p);
  }
  return r;
}

void Run::addObstructs(int obj, const std::vector<int>& blockers, RoundRecord& rr) {
  for (int b : blockers) {
    const std::string traj = refs::armMotionToGrasp(obj);
    if (sym_.obstructs.insert({b, traj, obj}).second)
      rr.learned.push_back("(obstructs " + refs::object(b) + " " + traj + " " + refs::object(obj) + ")");
    if (cfg_.method == Method::Srivastava) continue;
    if (sym_.obstacles.insert(b).second) rr.learned.push_back("(obstacle " + refs::object(b) + ")");
    const std::string loc = sym_.nextPutDownLocation(b);
    if (sym_.clearance.insert({loc, b, obj}).second)
      rr.learned.push_back("(isClearanceLocation " + loc + " " + refs::object(b) + " " + refs::object(obj) + ")");
  }
}

void Run::learn(int id, const MotionResult& r, RoundRecord& rr) {
  auto addFacts = [&](int obj, const std::vector<int>& blockers) { addObstructs(obj, blockers, rr); };
  addFacts(id, r.blockers);
  if (cfg_.method != Method::Ngr || !cfg_.probe_obstacle_paths) return;
  // NGR_obstacles needs the path to every known obstacle: plan it now (movables ignored),
  // which also tells which objects block it in turn. Facts are added as soon as they are
  // known, so each later probe avoids the objects already waiting for it (no cycles).
  std::vector<int> to_probe = r.blockers;
  for (std::size_t i = 0; i < to_probe.size(); ++i) {
    const int b = to_probe[i];
    if (probed_.count(b) || !sym_.location.count(b) || unmovable_.count(b)) continue;
    probed_.insert(b);
    if (budgetSpent()) return;
    MotionResult pr = timedReach(b);
    // Out of reach from its first base pose, or every path from there passes an object that
    // must stay: its pick will stand at the next base (doPickUp tries the next base before it
    // treats a cycle), so the NGR needs the path from there.
    while (pr.status == MotionStatus::Unreachable && grasp_bases_.count(b) && grasp_bases_[b].size() > 1 &&
           !budgetSpent()) {
      grasp_bases_[b].erase(grasp_bases_[b].begin());
      pr = timedReach(b);
    }
    if (pr.status != MotionStatus::Blocked) continue;
    addFacts(b, pr.blockers);
    to_probe.insert(to_probe.end(), pr.blockers.begin(), pr.blockers.end());
  }
}

void Run::reprobe(const std::set<int>& ids, RoundRecord& rr) {
  // The NGR needs the new paths before anything is put down (else an obstacle could be
  // cleared onto one of them): plan them now and learn what blocks them.
  for (int o : ids) {
    if (!sym_.location.count(o) || !world_.X_WO.count(o) || budgetSpent()) continue;
    const MotionResult pr = timedReach(o);
    if (pr.status == MotionStatus::Blocked) learn(o, pr, rr);
  }
}

void Run::dropObstructs(int b, int x, const std::string& why, RoundRecord& rr) {
  for (auto f = sym_.obstructs.begin(); f != sym_.obstructs.end();) {
    if (std::get<0>(*f) == b && std::get<2>(*f) == x) {
      rr.learned.push_back("dropped (obstructs " + refs::object(b) + " " + std::get<1>(*f) + " " + refs::object(x) +
                           "): " + why);
      f = sym_.obstructs.erase(f);
      ++drops_[{b, x}];
      ++res_.stats.obstructions_dropped;
    } else {
      ++f;
    }
  }
  for (auto f = sym_.clearance.begin(); f != sym_.clearance.end();)
    f = (std::get<1>(*f) == b && std::get<2>(*f) == x) ? sym_.clearance.erase(f) : std::next(f);
}

void Run::forgetIfFree(int b, RoundRecord& rr) {
  if (b == goal_.target_id) return;
  for (const auto& f : sym_.obstructs)
    if (std::get<0>(f) == b) return;
  if (sym_.obstacles.erase(b)) rr.learned.push_back("dropped (obstacle " + refs::object(b) + ")");
  for (auto f = sym_.clearance.begin(); f != sym_.clearance.end();)
    f = std::get<1>(*f) == b ? sym_.clearance.erase(f) : std::next(f);
  // Nobody needs b moved any more: what blocks b's own path no longer matters either.
  std::set<int> blockers;
  for (const auto& [o, t, x] : sym_.obstructs)
    if (x == b) blockers.insert(o);
  for (int o : blockers) dropObstructs(o, b, refs::object(b) + " need not be moved any more", rr);
  for (int o : blockers) forgetIfFree(o, rr);
}

Outcome Run::recheckObstructions(int c, RoundRecord& rr) {
  if (!cfg_.recheck_obstructions || c == goal_.target_id) return Outcome::Verified;
  bool ever_dropped = false;
  for (const auto& [k, n] : drops_) ever_dropped |= k.first == c;
  std::set<int> waiting;  // objects c was learned to obstruct
  for (const auto& [b, t, o] : sym_.obstructs)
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
    failBudget();
    rr.outcome = res_.reason;
    return Outcome::Failed;
  }
  if (rr.learned.size() == learned_before) return Outcome::Verified;  // nothing changed: pick c
  std::string names;
  for (const auto& n : freed) names += (names.empty() ? "" : ", ") + n;
  bool still = false;
  for (const auto& f : sym_.obstructs) still |= std::get<0>(f) == c;
  rr.outcome = "before moving " + refs::object(c) + ": " + names + " moved no more (re-checked in the current world)" +
               (still ? "; replanning with the updated facts" : "; it stays");
  return Outcome::Replan;
}

bool Run::recheckFacts(int c, std::vector<std::string>& freed, std::set<int>& visiting, RoundRecord& rr) {
  auto waitingFor = [&](int b) {
    std::set<int> out;
    for (const auto& [o, t, x] : sym_.obstructs)
      if (o == b) out.insert(x);
    return out;
  };
  // First, top down: do the obstacles c is moved for still have to be moved themselves? An
  // obstacle that need not move any more takes the facts about its own path with it.
  for (int x : waitingFor(c))
    if (x != goal_.target_id && !visiting.count(x)) {
      visiting.insert(x);
      if (!recheckFacts(x, freed, visiting, rr)) return false;
    }
  const std::set<int> waiting = waitingFor(c);
  for (int x : waiting) {
    if (!sym_.location.count(x) || !world_.X_WO.count(x)) continue;  // x is held: nothing to ask
    auto& asked = asked_[{c, x}];
    if (asked.first && asked.second == objects_version_) continue;  // same world, same answer
    if (drops_[{c, x}] >= cfg_.max_obstruction_drops) continue;
    if (budgetSpent()) return false;
    asked = {true, objects_version_};
    // The objects that will be moved anyway: every other object known to obstruct something,
    // except x itself and those waiting for x (they stay until x is gone).
    const std::vector<int> fixed = fixedFor(x);
    std::set<int> movers;
    for (const auto& [b, t, o] : sym_.obstructs)
      if (b != c && b != x && sym_.location.count(b) && world_.X_WO.count(b) &&
          std::find(fixed.begin(), fixed.end(), b) == fixed.end())
        movers.insert(b);
    // A reach with c in place and those movers gone: if x's path then needs c no more, the
    // movers it touches (already to be moved) replace c as x's blockers.
    // Then, if that finds nothing, a reach in the world as it stands (a path free of every
    // object now, the question a pick of x would ask). Both from x's grasp base; with
    // drive_around also the first question from x's other grasp base poses (a base move
    // instead of moving c).
    MotionResult r;
    PathCheck pc;
    bool ok = false;
    std::vector<std::pair<Pose2D, bool>> asks = {{graspBase(x), true}};  // base, movers taken away
    if (!movers.empty()) asks.push_back({graspBase(x), false});
    if (cfg_.drive_around) {
      const std::vector<Pose2D> bases = grasp_bases_[x];
      for (std::size_t k = 1; k < bases.size(); ++k) asks.push_back({bases[k], true});
    }
    // ngr leaves an obstacle where it was cleared to: the path is asked around those too.
    std::vector<int> keep = {c};
    if (cfg_.method == Method::Ngr)
      for (const auto& [b, n] : sym_.put_downs)
        if (n > 0 && b != x && b != goal_.target_id && world_.X_WO.count(b) && !movers.count(b)) keep.push_back(b);
    WorldState w = world_;
    for (std::size_t ai = 0; ai < asks.size() && !ok; ++ai) {
      if (ai > 0 && budgetSpent()) break;
      w = world_;
      w.base = asks[ai].first;
      if (asks[ai].second)
        for (int b : movers) w.X_WO.erase(b);
      const MotionQuery q = query(w, x, keep);
      const auto t = Clock::now();
      r = motion_.reach(w, x, graspsOf(x), q);
      res_.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
      ++res_.stats.obstruction_rechecks;
      if (r.status != MotionStatus::Ok || !pickGraspIssue(x, r, w.base).empty()) continue;
      // What the path touches in the real world, by the validator's rules.
      pc = pickPathCheck(x, r.trajectory, w.base);
      if (pc.hits_static) continue;
      ok = true;
      for (int b : pc.colliding_ids) ok &= b != c && movers.count(b) > 0;
    }
    if (!ok) continue;
    // The other way about: when this path, which leaves c standing, needs a longer chain of
    // moves than c does (what it touches needs other objects moved in turn), ask for a path
    // with c gone and those objects standing. The cheaper answer wins; before, the first
    // question asked decided (seed 15098: two objects cleared where one would do).
    bool keep_c = false;
    const std::size_t cost_without_c = chainCost(pc.colliding_ids, x);
    if (cost_without_c > chainCost({c}, x) && !budgetSpent()) {
      WorldState wb = world_;
      wb.base = graspBase(x);
      wb.X_WO.erase(c);
      for (int b : movers)
        if (std::find(pc.colliding_ids.begin(), pc.colliding_ids.end(), b) == pc.colliding_ids.end()) wb.X_WO.erase(b);
      std::vector<int> keep_b = pc.colliding_ids;
      for (int b : keep)
        if (b != c) keep_b.push_back(b);
      const auto t = Clock::now();
      MotionResult rb = motion_.reach(wb, x, graspsOf(x), query(wb, x, keep_b));
      res_.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
      ++res_.stats.obstruction_rechecks;
      if (rb.status == MotionStatus::Ok && pickGraspIssue(x, rb, wb.base).empty()) {
        const PathCheck pb = pickPathCheck(x, rb.trajectory, wb.base);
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
    if (!(w.base == graspBase(x))) {
      // drive_around: x is picked from that base now, first in its list.
      auto& list = grasp_bases_[x];
      const auto it = std::find(list.begin(), list.end(), w.base);
      if (it != list.end()) std::rotate(list.begin(), it, it + 1);
    }
    // Accepted: x is picked along this path (and the NGR keeps it free).
    StoredPath p;
    p.X_WO = world_.X_WO.at(x);
    p.base = w.base;
    p.result = r;
    if (!pc.colliding_ids.empty()) {
      p.result.status = MotionStatus::Blocked;
      p.result.blockers = pc.colliding_ids;
    }
    paths_[x] = std::move(p);
    const std::set<int> now(pc.colliding_ids.begin(), pc.colliding_ids.end());
    std::set<int> before;
    for (const auto& [b, tr, o] : sym_.obstructs)
      if (o == x) before.insert(b);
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
  return true;
}

std::optional<PendingPutDown> Run::choosePutDown(int id, const std::string& loc, bool allow_base_move,
                                                 std::string& why) {
  const auto t_pose = Clock::now();
  CandidateQuery q;
  q.rows = cfg_.grid_rows;
  q.cols = cfg_.grid_cols;
  q.margin_m = cfg_.grid_margin_m;
  q.gap_m = cfg_.placement_gap_m;
  q.max_refinements = cfg_.grid_refinements;
  q.ngr_inflate_m = cfg_.ngr_inflate_m;
  q.max_candidates = static_cast<std::size_t>(std::max(1, cfg_.max_put_down_attempts));
  const bool to_goal = goal_.place_in_goal_region && loc == refs::goalLocation(goal_.target_id);
  PutDownRecord rec;
  rec.object_id = id;
  std::vector<PutDownCandidate> cands;
  if (to_goal) {
    const GoalRegion& g = *cfg_.goal_region;
    const double z = 0.5 * scene_.findObject(id)->shape.height_m;
    const double yaw = yawOf(world_.X_WO.at(id));
    for (int level = 0; level <= cfg_.grid_refinements && cands.empty(); ++level) {
      const int n = 4 << level;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const Vec2 p = g.min_W + Vec2((g.max_W.x() - g.min_W.x()) * j / n, (g.max_W.y() - g.min_W.y()) * i / n);
          const Pose X = poseFromXYZYaw(p.x(), p.y(), z, yaw);
          rec.considered_W.push_back(p);
          if (!placementFree(scene_, world_, id, X, 0.005, cfg_.placement_gap_m)) continue;
          PutDownCandidate c;
          c.X_WO = X;
          const Vec3 p3(p.x(), p.y(), z);
          if (motion_.inWorkspace(home_, p3)) {
            c.base = home_;
          } else {
            const auto bases = basePosesFor(scene_.table, home_, p, motion_);
            if (bases.empty()) continue;
            c.base = bases.front();
            c.needs_base_move = true;
          }
          c.grid_level = level;
          cands.push_back(c);
        }
    }
  } else {
    SweptRegion ngr;
    if (cfg_.method == Method::Srivastava) {
      q.random_order = true;
      q.rng = &rng_;
    } else {
      ngr = cfg_.method == Method::Ngr ? fullNgr(id) : targetNgr();
      if (cfg_.method == Method::Dogar) {
        // isClearanceLocation(loc, id, tar): at loc, id no longer blocks tar. With the target's
        // part only, an obstacle cleared for another obstacle tar could go straight back onto
        // tar's path (and be moved again, round after round): keep tar's path out too.
        for (const auto& [l, o, tar] : sym_.clearance)
          if (l == loc && o == id && tar != goal_.target_id && world_.X_WO.count(tar)) {
            if (paths_.count(tar) && samePose(paths_.at(tar).X_WO, world_.X_WO.at(tar))) ngr.unite(sweptOf(tar));
            else ngr.addObject(scene_.findObject(tar)->shape, world_.X_WO.at(tar));
          }
      }
      q.ngr = &ngr;
    }
    cands = putDownCandidates(scene_, world_, id, world_.base, motion_, q, &rec.considered_W);
    if (cands.empty() && cfg_.method == Method::Ngr && cfg_.relax_ngr_when_full) {
      ngr = targetNgr();
      rec.considered_W.clear();
      cands = putDownCandidates(scene_, world_, id, world_.base, motion_, q, &rec.considered_W);
      if (!cands.empty()) ++res_.stats.ngr_relaxed;
    }
    rec.ngr = ngr;
  }
  // When every clearance location of the full NGR is taken or unreachable, the target's
  // part of the NGR still keeps the target's path free (counted in stats.ngr_relaxed).
  std::vector<PutDownCandidate> fallback;
  if (!to_goal && cfg_.method == Method::Ngr && cfg_.relax_ngr_when_full) {
    SweptRegion t_ngr = targetNgr();
    CandidateQuery q2 = q;
    q2.ngr = &t_ngr;
    for (const auto& c : putDownCandidates(scene_, world_, id, world_.base, motion_, q2, nullptr)) {
      bool dup = false;
      for (const auto& d : cands) dup |= (d.X_WO.translation() - c.X_WO.translation()).norm() < 1e-9;
      if (!dup) fallback.push_back(c);
    }
  }
  for (const auto& c : cands) rec.candidates_W.push_back(c.X_WO.translation().head<2>());
  res_.stats.pose_generation_s += std::chrono::duration<double>(Clock::now() - t_pose).count();
  res_.put_downs.push_back(std::move(rec));
  if (cands.empty()) {
    why = "no free " + std::string(cfg_.method == Method::Srivastava ? "placement" : "clearance") +
          " location on the table for " + refs::object(id);
    return std::nullopt;
  }
  int attempts = 0, blocked = 0;
  const auto t_motion = Clock::now();
  std::optional<PendingPutDown> found;
  const std::size_t n_primary = cands.size();
  cands.insert(cands.end(), fallback.begin(), fallback.end());
  // Each group (workspace, with a base move, the fallback) gets its own attempts, so that a
  // crowded workspace does not use up the tries before a base move is considered.
  std::map<int, int> group_attempts;
  for (std::size_t ci = 0; ci < cands.size(); ++ci) {
    const auto& c = cands[ci];
    if (budgetSpent()) break;
    const int group = ci >= n_primary ? 2 : (c.needs_base_move ? 1 : 0);
    if (group_attempts[group] >= cfg_.max_put_down_attempts) continue;
    if (!(c.base == world_.base) && !allow_base_move) continue;
    ++group_attempts[group];
    ++attempts;
    PendingPutDown p;
    p.object_id = id;
    p.candidate = c;
    WorldState w = world_;
    if (!(c.base == world_.base)) {
      p.base_move = motion_.moveBase(world_, c.base);
      if (p.base_move.status == MotionStatus::Ok && !baseConsistent(world_, p.base_move, c.base)) {
        p.base_move.status = MotionStatus::Unreachable;
        ++res_.stats.motion_rejected;
      }
      if (p.base_move.status != MotionStatus::Ok) continue;
      w.base = c.base;
      if (!p.base_move.arm_before.empty()) w.arm_q = p.base_move.arm_before.waypoints.back();
    } else {
      p.base_move.status = MotionStatus::Ok;
    }
    p.place = motion_.place(w, c.X_WO, query(w, -1, {}, &c.X_WO));
    if (p.place.status == MotionStatus::Ok && !placeConsistent(w, id, p.place)) {
      p.place.status = MotionStatus::Blocked;  // the motion level's answer fails the validator's rules
      ++res_.stats.motion_rejected;
    }
    if (p.place.status == MotionStatus::Ok) {
      p.world_version = world_version_;
      found = p;
      if (ci >= n_primary) ++res_.stats.ngr_relaxed;
      break;
    }
    if (p.place.status == MotionStatus::Blocked) ++blocked;
  }
  res_.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t_motion).count();
  if (!found)
    why = "none of the " + std::to_string(attempts) + " put-down locations tried for " + refs::object(id) +
          " could be reached (" + std::to_string(blocked) + " blocked)";
  return found;
}

const Pose2D& Run::graspBase(int id) {
  auto it = grasp_bases_.find(id);
  if (it == grasp_bases_.end() || it->second.empty()) {
    const auto c = graspBaseCandidates(scene_.table, home_, world_.X_WO.at(id).translation(), motion_);
    it = grasp_bases_.insert_or_assign(id, c).first;
  }
  return it->second.front();
}

Outcome Run::doMoveBase(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr) {
  const GroundAction& a = plan[i];
  if (a.args.size() != 3) throw Error("task plan: MOVEBASE needs 3 arguments");
  const std::string& to = a.args[1];
  Pose2D goal = home_;
  if (to.rfind("ROBOT_GP_", 0) == 0) {
    if (auto id = refs::objectId(to.substr(9)); id && world_.X_WO.count(*id)) goal = graspBase(*id);
  }
  BaseMoveResult mb;
  bool have_move = false;
  if (to.rfind("ROBOT_PDP_", 0) == 0) {
    const std::string loc = to.substr(10);
    // The put-down that follows decides where the base goes.
    int obj = sym_.held ? *sym_.held : -1;
    for (std::size_t k = i + 1; k < plan.size(); ++k)
      if (!plan[k].args.empty() && plan[k].args.back() == loc) {
        if (auto id = refs::objectId(plan[k].args[0])) obj = *id;
        break;
      }
    if (obj < 0) {
      fail(PlanStatus::TaskPlannerFailed, "task plan moves the base to put down " + loc + " holding nothing");
      return Outcome::Failed;
    }
    std::string why;
    auto p = choosePutDown(obj, loc, /*allow_base_move=*/true, why);
    if (!p && budgetSpent()) {
      failBudget();
      rr.outcome = res_.reason;
      return Outcome::Failed;
    }
    if (!p) {
      fail(PlanStatus::NoClearanceLocation, why);
      rr.outcome = why;
      return Outcome::Failed;
    }
    goal = p->candidate.base;
    mb = p->base_move;
    have_move = true;
    pending_[loc] = *p;
  }
  if (!have_move) {
    const auto t = Clock::now();
    mb = motion_.moveBase(world_, goal);
    if (mb.status == MotionStatus::Ok && !baseConsistent(world_, mb, goal)) {
      mb.status = MotionStatus::Unreachable;
      mb.message = "the base path found touches the table or does not join the start and the goal";
      ++res_.stats.motion_rejected;
    }
    res_.stats.motion_planning_s += std::chrono::duration<double>(Clock::now() - t).count();
  }
  if (mb.status != MotionStatus::Ok) {
    if (to.rfind("ROBOT_GP_", 0) == 0) {
      const auto id = refs::objectId(to.substr(9));
      if (id && grasp_bases_.count(*id) && grasp_bases_[*id].size() > 1) {
        // That base pose cannot be reached: try the next one for this object.
        grasp_bases_[*id].erase(grasp_bases_[*id].begin());
        rr.outcome = "MOVEBASE to " + to + " failed (" + mb.message + "); trying another base pose";
        return Outcome::Replan;
      }
    }
    fail(PlanStatus::MotionFailed, "base move to " + to + " failed: " + mb.message);
    return Outcome::Failed;
  }
  PlanAction act;
  act.kind = ActionKind::MoveBase;
  act.name = "MOVEBASE";
  act.args = a.args;
  act.round = round;
  act.base_from = world_.base;
  act.base_to = goal;
  act.base_trajectory = mb.trajectory;
  act.arm_trajectory = mb.arm_before;
  if (!mb.arm_before.empty()) world_.arm_q = mb.arm_before.waypoints.back();
  world_.base = goal;
  sym_.robot_at = to;
  act.after = world_;
  res_.actions.push_back(std::move(act));
  // A base move keeps a pending put-down valid (it was planned from this very base).
  for (auto& [loc, p] : pending_) p.world_version = world_version_ + 1;
  ++world_version_;
  return Outcome::Verified;
}

Outcome Run::doPickUp(const GroundAction& a, int round, RoundRecord& rr) {
  if (a.args.size() != 7) throw Error("task plan: PICKUP needs 7 arguments");
  const auto id = refs::objectId(a.args[0]);
  if (!id || !scene_.findObject(*id)) throw Error("task plan: PICKUP of unknown object " + a.args[0]);
  if (!(world_.base == graspBase(*id))) {
    // ROBOT_GP_<obj> got a new value after a failed pick (the robot already stands at that
    // symbol): move there first.
    std::vector<GroundAction> mv{{"MOVEBASE", {sym_.robot_at, refs::graspBase(*id), refs::baseMotionToGrasp(*id)}}};
    const Outcome o = doMoveBase(mv, 0, round, rr);
    if (o != Outcome::Verified) return o;
  }
  MotionResult r;
  bool moved_base = false;
  auto it = paths_.find(*id);
  if (it != paths_.end() && samePose(it->second.X_WO, world_.X_WO.at(*id)) && it->second.base == world_.base &&
      pickPathFree(*id, it->second.result.trajectory) &&
      pickGraspIssue(*id, it->second.result, world_.base).empty()) {
    r = it->second.result;
    r.status = MotionStatus::Ok;
    r.blockers.clear();
    ++res_.stats.path_reuses;
  } else {
    for (int attempt = 0; attempt < 3; ++attempt) {
      r = timedReach(*id);
      if (!(world_.base == graspBase(*id))) {
        moved_base = true;  // another grasp base has fewer objects in the way
        break;
      }
      if (r.status != MotionStatus::Ok) break;
      // Hold the motion level's answer to the validator's rules; objects it touches after all
      // count as blockers, unless they wait for this object (then plan again, once).
      if (const std::string issue = pickGraspIssue(*id, r, world_.base); !issue.empty()) {
        // Breaks the validator's grasp rules: plan again (another seed), else unreachable.
        ++res_.stats.motion_rejected;
        r.status = MotionStatus::Unreachable;
        r.message = issue;
        continue;
      }
      const PathCheck c = pickPathCheck(*id, r.trajectory);
      if (c.free()) break;
      ++res_.stats.motion_rejected;
      const std::vector<int> fixed = fixedFor(*id);
      // The object itself touched before the approach, an object waiting for this one, or
      // the table: not a blocker to learn; plan again.
      bool cyclic = c.colliding_ids.empty();
      for (int b : c.colliding_ids)
        cyclic |= b == *id || std::find(fixed.begin(), fixed.end(), b) != fixed.end();
      if (!cyclic) {
        r.status = MotionStatus::Blocked;
        r.blockers = c.colliding_ids;
        break;
      }
      r.status = MotionStatus::Unreachable;
      r.message = "the paths found touch objects that must stay, or the table";
    }
  }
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
    learn(*id, r, rr);
    return Outcome::Replan;
  }
  if (r.status == MotionStatus::Unreachable && grasp_bases_.count(*id) && grasp_bases_[*id].size() > 1) {
    // Not from this base: stand elsewhere and plan again.
    grasp_bases_[*id].erase(grasp_bases_[*id].begin());
    rr.outcome = "PICKUP " + a.args[0] + " out of reach from this base; trying another base pose";
    return Outcome::Replan;
  }
  if (r.status == MotionStatus::Unreachable && *id != goal_.target_id) {
    // A cycle: every path to this obstacle passes an object that waits (directly or through
    // others) for it to be moved. Break it at this obstacle: the objects it was learned to
    // obstruct get paths that avoid it, and it is moved only if it blocks something else.
    bool cycle = false;
    for (int b : r.fixed_in_way) cycle |= !unmovable_.count(b);
    std::set<int> waiting;
    for (const auto& [b, t, o] : sym_.obstructs)
      if (b == *id) waiting.insert(o);
    if (cycle && !waiting.empty()) {
      std::string names, in_way;
      for (int o : waiting) {
        avoid_[o].insert(*id);
        names += (names.empty() ? "" : ", ") + refs::object(o);
        dropObstructs(*id, o, refs::object(o) + "'s path will avoid " + a.args[0], rr);
        paths_.erase(o);
        probed_.erase(o);
      }
      for (int b : r.fixed_in_way) in_way += (in_way.empty() ? "" : ", ") + refs::object(b);
      forgetIfFree(*id, rr);
      reprobe(waiting, rr);
      ++res_.stats.cycles_broken;
      rr.outcome = "PICKUP " + a.args[0] + ": every path to it passes " + in_way +
                   ", which must stay while it is there; the paths to " + names + " will avoid it";
      return Outcome::Replan;
    }
  }
  if (r.status == MotionStatus::Unreachable && *id != goal_.target_id && !unmovable_.count(*id)) {
    // An obstacle that cannot be grasped stays where it is: forget what it obstructs, and let
    // the paths to those objects avoid it (they are planned again).
    unmovable_.insert(*id);
    std::set<int> affected;
    for (auto f = sym_.obstructs.begin(); f != sym_.obstructs.end();) {
      if (std::get<0>(*f) == *id) {
        affected.insert(std::get<2>(*f));
        f = sym_.obstructs.erase(f);
      } else {
        ++f;
      }
    }
    sym_.obstacles.erase(*id);
    for (auto f = sym_.clearance.begin(); f != sym_.clearance.end();)
      f = std::get<1>(*f) == *id ? sym_.clearance.erase(f) : std::next(f);
    for (int o : affected) {
      paths_.erase(o);
      probed_.erase(o);
    }
    reprobe(affected, rr);
    rr.outcome = "PICKUP " + a.args[0] + " impossible (" + std::string(toString(r.status)) +
                 "); it stays, the paths past it are planned again";
    rr.learned.push_back("unmovable " + a.args[0]);
    return Outcome::Replan;
  }
  if (r.status != MotionStatus::Ok) {
    const bool is_target = *id == goal_.target_id;
    const std::string detail = std::string(toString(r.status)) + (r.message.empty() ? "" : ": " + r.message);
    if (r.status == MotionStatus::Timeout) {
      fail(PlanStatus::MotionFailed, "the motion planner timed out on " + a.args[0] + " (" + detail + ")");
    } else if (is_target && !unmovable_.empty()) {
      std::string names;
      for (int u : unmovable_) names += (names.empty() ? "" : ", ") + refs::object(u);
      fail(PlanStatus::ObstacleUnreachable, "the target " + a.args[0] + " cannot be reached without moving " + names +
                                                ", which cannot be grasped (" + detail + ")");
    } else {
      fail(is_target ? PlanStatus::TargetUnreachable : PlanStatus::ObstacleUnreachable,
           (is_target ? "the target " : "the obstacle ") + a.args[0] +
               " cannot be grasped even with every other object moved (" + detail + ")");
    }
    rr.outcome = res_.reason;
    return Outcome::Failed;
  }
  PlanAction act;
  act.kind = ActionKind::PickUp;
  act.name = "PICKUP";
  act.args = a.args;
  act.round = round;
  act.object_id = *id;
  act.base = world_.base;
  act.arm_trajectory = r.trajectory;
  act.grasp_index = r.grasp_index;
  for (const auto& g : graspsOf(*id))
    if (g.index == r.grasp_index) act.grasp_kind = g.kind;
  act.X_OG = r.X_OG;
  act.X_WG = world_.X_WO.at(*id) * r.X_OG;
  act.tcp_path_W = tcpPath(world_.base, r.trajectory);
  world_.arm_q = r.trajectory.waypoints.back();
  world_.held_id = *id;
  // The object sits in the gripper where the arm really ends (IK's residual included), as the
  // validator derives it, not at the nominal grasp.
  world_.X_GO = motion_.tcpPose(world_.base, world_.arm_q).inverse() * world_.X_WO.at(*id);
  ++world_version_;
  ++objects_version_;
  sym_.held = *id;
  sym_.location.erase(*id);
  for (auto f = sym_.obstructs.begin(); f != sym_.obstructs.end();)
    f = std::get<0>(*f) == *id ? sym_.obstructs.erase(f) : std::next(f);
  act.after = world_;
  res_.actions.push_back(std::move(act));
  return Outcome::Verified;
}

Outcome Run::doPutDown(const GroundAction& a, bool clearance, int round, RoundRecord& rr) {
  if (a.args.size() != (clearance ? 8u : 7u))
    throw Error(std::string("task plan: ") + (clearance ? "PUTDOWNFORCLEARANCE needs 8" : "PUTDOWNGENERAL needs 7") +
                " arguments");
  const auto id = refs::objectId(a.args[0]);
  if (!id || !world_.held_id || *world_.held_id != *id)
    throw Error("task plan: put-down of " + a.args[0] + " which the gripper does not hold");
  const std::string loc = a.args.back();
  std::optional<PendingPutDown> p;
  auto it = pending_.find(loc);
  if (it != pending_.end() && it->second.object_id == *id && it->second.world_version == world_version_ &&
      it->second.candidate.base == world_.base)
    p = it->second;
  if (!p) {
    std::string why;
    p = choosePutDown(*id, loc, /*allow_base_move=*/false, why);
    if (!p && budgetSpent()) {
      failBudget();
      rr.outcome = res_.reason;
      return Outcome::Failed;
    }
    if (!p) {
      fail(PlanStatus::NoClearanceLocation, why);
      rr.outcome = why;
      return Outcome::Failed;
    }
  }
  pending_.erase(loc);
  PlanAction act;
  act.kind = clearance ? ActionKind::PutDownForClearance : ActionKind::PutDownGeneral;
  act.name = toString(act.kind);
  act.args = a.args;
  act.round = round;
  act.object_id = *id;
  if (clearance) {
    if (auto t = refs::objectId(a.args[1])) act.blocked_id = *t;
  }
  act.base = world_.base;
  act.arm_trajectory = p->place.trajectory;
  act.retreat_trajectory = p->place.retreat;
  act.X_WO_put = p->place.X_WO_placed;
  act.X_WG = act.X_WO_put * world_.X_GO.inverse();
  act.tcp_path_W = tcpPath(world_.base, p->place.trajectory);
  for (const auto& v : tcpPath(world_.base, p->place.retreat)) act.tcp_path_W.push_back(v);
  world_.X_WO[*id] = act.X_WO_put;
  world_.held_id.reset();
  world_.X_GO = Pose::Identity();
  if (!p->place.retreat.empty()) world_.arm_q = p->place.retreat.waypoints.back();
  else if (!p->place.trajectory.empty()) world_.arm_q = p->place.trajectory.waypoints.back();
  ++world_version_;
  ++objects_version_;
  sym_.held.reset();
  sym_.location[*id] = loc;
  ++sym_.put_downs[*id];
  if (clearance) {
    sym_.obstacles.erase(*id);
    for (auto f = sym_.clearance.begin(); f != sym_.clearance.end();)
      f = std::get<1>(*f) == *id ? sym_.clearance.erase(f) : std::next(f);
  }
  probed_.erase(*id);
  act.after = world_;
  res_.actions.push_back(std::move(act));
  return Outcome::Verified;
}

Outcome Run::verify(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr) {
  const std::string name = upper(plan[i].name);
  if (name == "MOVEBASE") {
    // A base move to pick an obstacle: first ask whether it still has to be moved, so that
    // no base move is made for a pick that is dropped.
    const auto& a = plan[i];
    if (a.args.size() == 3 && a.args[1].rfind("ROBOT_GP_", 0) == 0 && i + 1 < plan.size() &&
        upper(plan[i + 1].name) == "PICKUP" && !plan[i + 1].args.empty()) {
      const auto c = refs::objectId(plan[i + 1].args[0]);
      if (c && a.args[1] == refs::graspBase(*c)) {
        const Outcome o = recheckObstructions(*c, rr);
        if (o != Outcome::Verified) return o;
      }
    }
    return doMoveBase(plan, i, round, rr);
  }
  if (name == "PICKUP") {
    if (const auto c = refs::objectId(plan[i].args.empty() ? std::string() : plan[i].args[0])) {
      const Outcome o = recheckObstructions(*c, rr);
      if (o != Outcome::Verified) return o;
    }
    return doPickUp(plan[i], round, rr);
  }
  if (name == "PUTDOWNGENERAL") return doPutDown(plan[i], false, round, rr);
  if (name == "PUTDOWNFORCLEARANCE") return doPutDown(plan[i], true, round, rr);
  throw Error("task plan: unknown action '" + plan[i].name + "'");
}

void Run::exportRound(int round, const std::string& problem) {
  if (cfg_.export_pddl_dir.empty()) return;
  const std::filesystem::path dir(cfg_.export_pddl_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (round == 0) writeFileAtomic(dir / "domain.pddl", clearanceDomainText());
  char buf[32];
  std::snprintf(buf, sizeof buf, "problem_round%02d.pddl", round);
  writeFileAtomic(dir / buf, problem);
}

namespace {
double baseTrajectoryLength(const Pose2D& from, const BaseTrajectory& t) {
  double len = 0.0;
  Pose2D prev = from;
  for (const auto& p : t.waypoints) {
    len += std::hypot(p.x - prev.x, p.y - prev.y) + 0.3 * std::abs(wrapAngle(p.yaw - prev.yaw));
    prev = p;
  }
  return len;
}
}  // namespace

void Run::compactBaseMoves() {
  std::vector<PlanAction> out;
  WorldState before = res_.initial;  // the world before the action being looked at
  for (std::size_t i = 0; i < res_.actions.size();) {
    if (res_.actions[i].kind != ActionKind::MoveBase) {
      before = res_.actions[i].after;
      out.push_back(std::move(res_.actions[i]));
      ++i;
      continue;
    }
    // res_.actions[i, j): consecutive base moves, nothing but the base changing between them
    // (a later move with an arm motion of its own starts a new group).
    std::size_t j = i + 1;
    while (j < res_.actions.size() && res_.actions[j].kind == ActionKind::MoveBase &&
           res_.actions[j].arm_trajectory.empty())
      ++j;
    PlanAction m = res_.actions[j - 1];
    m.base_from = res_.actions[i].base_from;
    m.args[0] = res_.actions[i].args[0];
    m.arm_trajectory = res_.actions[i].arm_trajectory;  // the arm moves first, then the base drives
    m.base_trajectory = {};
    for (std::size_t k = i; k < j; ++k)
      for (const auto& p : res_.actions[k].base_trajectory.waypoints)
        if (m.base_trajectory.empty() || !(m.base_trajectory.waypoints.back() == p))
          m.base_trajectory.waypoints.push_back(p);
    const int folded = static_cast<int>(j - i);
    if (m.base_from == m.base_to && m.arm_trajectory.empty()) {
      // Back where it started (or never moved), the arm as it was: no base move at all.
      res_.stats.base_moves_merged += folded;
    } else {
      if (m.base_from == m.base_to) m.base_trajectory = {};  // only the arm moves
      if (folded > 1 && cfg_.replan_merged_base_moves && !(m.base_from == m.base_to)) {
        // A direct path is usually shorter than the detour through the intermediate goals.
        BaseMoveResult direct = motion_.moveBase(before, m.base_to);
        const std::vector<double>& arm_end = m.arm_trajectory.empty() ? before.arm_q : m.arm_trajectory.waypoints.back();
        const std::vector<double>& direct_end = direct.arm_before.empty() ? before.arm_q : direct.arm_before.waypoints.back();
        if (direct.status == MotionStatus::Ok && !direct.trajectory.empty() && direct_end == arm_end &&
            baseConsistent(before, direct, m.base_to) &&
            baseTrajectoryLength(m.base_from, direct.trajectory) <
                baseTrajectoryLength(m.base_from, m.base_trajectory) - 1e-9) {
          m.arm_trajectory = std::move(direct.arm_before);
          m.base_trajectory = std::move(direct.trajectory);
        }
      }
      res_.stats.base_moves_merged += folded - 1;
      before = m.after;
      out.push_back(std::move(m));
    }
    i = j;
  }
  res_.actions = std::move(out);
}

PlanResult Run::run() {
  t0_ = Clock::now();
  calls0_ = motion_.calls();
  const std::optional<int> target = cfg_.target_id ? cfg_.target_id : scene_.target_id;
  if (!target) throw Error("no target object: the scene has no target_id and none was given");
  if (!scene_.findObject(*target))
    throw Error("target object " + std::to_string(*target) + " is not in the scene");
  if (cfg_.grid_rows < 1 || cfg_.grid_cols < 1) throw Error("placement grid rows and cols must be >= 1");
  if (cfg_.max_motion_calls < 0)
    throw Error("max_motion_calls must be >= 0 (0 = unlimited), got " + std::to_string(cfg_.max_motion_calls));
  if (!(cfg_.time_budget_s >= 0)) throw Error("time_budget_s must be >= 0 seconds");
  if (cfg_.goal_region && (cfg_.goal_region->max_W.x() <= cfg_.goal_region->min_W.x() ||
                           cfg_.goal_region->max_W.y() <= cfg_.goal_region->min_W.y()))
    throw Error("goal region: max must exceed min in x and y");
  goal_.target_id = *target;
  goal_.place_in_goal_region = cfg_.goal_region.has_value();
  res_.method = cfg_.method;
  res_.target_id = *target;
  res_.seed = cfg_.seed;
  res_.motion_name = motion_.name();
  home_ = scene_.robot.base;
  world_ = initialWorldState(scene_, motion_);
  res_.initial = world_;
  sym_ = SymbolicState::initial(scene_);

  const std::string& domain = clearanceDomainText();
  bool done = false;
  for (int round = 0; !done; ++round) {
    if (goalHolds()) {
      res_.status = PlanStatus::Success;
      res_.reason = "goal reached";
      break;
    }
    if (round > cfg_.max_replans) {
      fail(PlanStatus::ReplanLimit, "gave up after " + std::to_string(cfg_.max_replans) + " replanning rounds");
      break;
    }
    if (budgetSpent()) {
      failBudget();
      break;
    }
    const auto t_tp = Clock::now();
    const std::string problem = generateProblem(scene_, sym_, goal_, "clearance-round" + std::to_string(round));
    exportRound(round, problem);
    const double tp_timeout = std::max(0.05, std::min(cfg_.task_planner_timeout_s, cfg_.time_budget_s - elapsed()));
    const TaskPlan tp = tp_.solve(domain, problem, tp_timeout);
    res_.stats.task_planning_s += std::chrono::duration<double>(Clock::now() - t_tp).count();
    ++res_.stats.task_planner_calls;
    RoundRecord rr;
    rr.round = round;
    if (tp.status != TaskPlan::Status::Solved) {
      rr.outcome = std::string("task planner: ") + toString(tp.status);
      res_.rounds.push_back(rr);
      if (tp.status == TaskPlan::Status::Timeout && elapsed() > cfg_.time_budget_s) {
        res_.time_capped = true;
        fail(PlanStatus::BudgetExhausted, "the wall-clock safety cap (time_budget_s) was hit in the task planner");
      }
      else
        fail(PlanStatus::TaskPlannerFailed, std::string("the task planner found no plan (") + toString(tp.status) +
                                                (tp.message.empty() ? "" : ": " + tp.message) + ")");
      break;
    }
    rr.planned_actions = static_cast<int>(tp.steps.size());
    Outcome last = Outcome::Verified;
    for (std::size_t i = 0; i < tp.steps.size(); ++i) {
      if (budgetSpent()) {
        failBudget();
        rr.outcome = res_.reason;
        last = Outcome::Failed;
        break;
      }
      last = verify(tp.steps, i, round, rr);
      if (last != Outcome::Verified) break;
      ++rr.verified_actions;
    }
    if (last == Outcome::Verified) {
      if (goalHolds()) {
        rr.outcome = "goal reached";
        res_.status = PlanStatus::Success;
        res_.reason = "goal reached";
      } else {
        rr.outcome = "plan ended before the goal";
        fail(PlanStatus::TaskPlannerFailed, "the task plan ended without reaching the goal");
      }
      done = true;
    } else if (last == Outcome::Failed) {
      done = true;
    }
    res_.rounds.push_back(rr);
  }
  // The target's path for pictures.
  if (paths_.count(goal_.target_id)) res_.target_path = sweptOf(goal_.target_id);
  if (cfg_.compact_base_moves) compactBaseMoves();

  std::map<int, int> downs;
  for (const auto& a : res_.actions)
    if (a.kind == ActionKind::PutDownGeneral || a.kind == ActionKind::PutDownForClearance) ++downs[a.object_id];
  for (const auto& [id, n] : downs) {
    if (id == goal_.target_id) continue;
    ++res_.stats.obstacles_moved;
    res_.stats.obstacle_moves += n;
    if (n >= 2) ++res_.stats.moved_twice_or_more;
  }
  res_.stats.replanning_rounds = std::max(0, static_cast<int>(res_.rounds.size()) - 1);
  res_.stats.motion_planner_calls = motion_.calls() - calls0_;
  res_.stats.actions = static_cast<int>(res_.actions.size());
  res_.stats.total_s = elapsed();
  return std::move(res_);
}

}  // namespace

PlanResult planClearance(const world_model::Scene& scene, const TampConfig& config,
                         MotionInterface& motion, TaskPlanner& task_planner) {
  if (config.method == Method::Optimal) return planOptimal(scene, config, motion);
  Run run(scene, config, motion, task_planner);
  PlanResult result = run.run();
  std::vector<WorldState> states{result.initial};
  for (const auto& a : result.actions) states.push_back(a.after);
  result.assumptions = motion.assumptions(states);
  return result;
}

}  // namespace octoclear::tamp
