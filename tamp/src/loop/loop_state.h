#pragma once
// The state of one run of the clearance loop (private to tamp/src): the world as the verified
// prefix leaves it, the symbolic state the task planner sees, the versions that tell when a
// stored answer still holds, the paths and grasps found so far, and the motion questions
// asked. Every part of the loop (ObstructionLearner, the binders, the put-down policies, the
// NGR) reads and writes it; it also holds the queries that are the same for all of them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/pose_generation.h"
#include "loop_rules.h"

namespace octoclear::tamp::loop {

using Clock = std::chrono::steady_clock;

class PutDownPolicy;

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
  PutDownRegion region = PutDownRegion::None;  ///< the region that admitted the spot
};

/// What verifying one action of the task plan led to.
enum class Outcome { Verified, Replan, Failed };

/// Upper case of an ASCII string.
std::string upper(std::string s);
/// True when two poses are the same (to 1e-9).
bool samePose(const Pose& a, const Pose& b);

/// The state of one run and the queries every part of the loop shares.
struct LoopState {
  LoopState(const world_model::Scene& scene, const TampConfig& cfg, MotionInterface& motion,
            const PutDownPolicy& policy);

  const world_model::Scene& scene;
  const TampConfig& cfg;
  MotionInterface& motion;
  /// How the run's method puts obstacles down (putDownPolicyFor(cfg.method)).
  const PutDownPolicy& policy;
  std::mt19937_64 rng;
  PlanResult res;
  WorldState world;
  long world_version = 0;
  /// Bumped whenever an object leaves or reaches the table (picks, put-downs).
  long objects_version = 0;
  /// objects_version at which a re-check of obstructs(c, ., x) was last made, per (c, x).
  std::map<std::pair<int, int>, std::pair<bool, long>> asked;
  /// How often obstructs(b, traj, x) was dropped by a re-check, per (b, x): bounds relearning.
  std::map<std::pair<int, int>, int> drops;
  SymbolicState sym;
  GoalSpec goal;
  Pose2D home;
  std::map<int, StoredPath> paths;
  std::map<int, std::pair<Pose, std::vector<GraspCandidate>>> grasps;  ///< per object: where, and its grasps there
  std::map<std::string, PendingPutDown> pending;
  std::set<int> probed;
  /// Objects whose grasp bases were compared (timedReach), with the pose they were compared at.
  std::map<int, Pose> based;
  std::map<int, std::vector<Pose2D>> grasp_bases;  ///< candidate base poses per object, first = current
  /// Paths to an object avoid these: objects that cannot be moved while it stands (every path
  /// to them passes it, or something waiting for it). A cycle broken, not an unmovable object.
  std::map<int, std::set<int>> avoid;
  std::set<int> unmovable;  ///< obstacles that turned out ungraspable: paths must avoid them
  /// Facts obstructs(b, ., x), as (b, x), learned because b blocks every put-down of x (not
  /// x's pick path): the re-check of x's pick path does not drop them.
  std::set<std::pair<int, int>> put_down_obstructs;
  std::map<int, int> put_down_learnings;
  /// Per object x whose every put-down was blocked by movable objects: where x stood, and the
  /// volumes of those blockers where they stood (accumulated while x stays). While x stands
  /// there, the NGR keeps those spots free: an object put back onto one would block x's way
  /// off the table again (isClearanceLocation learned false from the motion level).
  std::map<int, std::pair<Pose, SweptRegion>> put_down_blocked_spots;  ///< how often put-down blockers were learned, per object
  Clock::time_point t0;
  long calls0 = 0;
  std::map<std::uint64_t, std::uint64_t> questions;  ///< motion questions asked so far (query())

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  bool goalHolds() const {
    if (goal.place_in_goal_region) {
      auto it = sym.location.find(goal.target_id);
      return it != sym.location.end() && it->second == refs::goalLocation(goal.target_id);
    }
    return sym.held && *sym.held == goal.target_id;
  }
  void fail(PlanStatus s, std::string reason) {
    res.status = s;
    res.reason = std::move(reason);
  }
  long motionCalls() const { return motion.calls() - calls0; }
  /// True when the wall-clock budget (time_budget_s, what the caller used before included) is spent.
  bool timeUp() const { return elapsed() + cfg.time_budget_used_s > cfg.time_budget_s; }
  /// True when the deterministic budget (motion calls) is spent or the wall-clock cap is hit.
  bool budgetSpent() const { return (cfg.max_motion_calls > 0 && motionCalls() >= cfg.max_motion_calls) || timeUp(); }
  /// Ends the run with budget_exhausted (motion calls) or timeout (wall clock), naming the budget.
  void failBudget() {
    if (cfg.max_motion_calls > 0 && motionCalls() >= cfg.max_motion_calls) {
      fail(PlanStatus::BudgetExhausted, "the motion budget of " + std::to_string(cfg.max_motion_calls) +
                                            " motion-planner calls (max_motion_calls) was spent");
    } else {
      res.time_capped = true;
      std::ostringstream os;
      os << "the wall-clock safety cap of " << cfg.time_budget_s << " s (time_budget_s) was hit after "
         << motionCalls() << " motion-planner calls";
      fail(PlanStatus::Timeout, os.str());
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
    q.timeout_s = cfg.motion_timeout_s;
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
    mix(static_cast<std::int64_t>(cfg.seed));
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
    const std::uint64_t n = questions[h]++;
    q.seed = static_cast<unsigned>(((h ^ (h >> 32)) + 7919ull * n) & 0xffffffffu);
    return q;
  }
  /// The motion level's grasp candidates of an object where it stands now, without those
  /// whose TCP is not on the object (the validator rejects such a grasp: e.g. a side grasp's
  /// TCP height above a flat box). Generated again once the object has moved: the candidates
  /// are spread about W's axes, so an object put down turned has other ones in its own frame.
  const std::vector<GraspCandidate>& graspsOf(int id) {
    world_model::MovableObject o = *scene.findObject(id);
    if (auto w = world.X_WO.find(id); w != world.X_WO.end()) o.X_WO = w->second;
    auto it = grasps.find(id);
    if (it != grasps.end() && samePose(it->second.first, o.X_WO)) return it->second.second;
    std::vector<GraspCandidate> kept;
    for (const auto& g : motion.grasps(o, cfg.grasps))
      if (tcpOnObject(o.shape, g.X_OG.translation())) kept.push_back(g);
    auto& slot = grasps[id];
    slot = {o.X_WO, std::move(kept)};
    return slot.second;
  }
  /// Why a pick answer breaks the validator's grasp rules ("" when it does not): the contact
  /// segment where the validator allows it and short enough, the arm ending at the declared
  /// grasp, the TCP on the object.
  std::string pickGraspIssue(int id, const MotionResult& r, const Pose2D& base) const;
  /// Every object waiting (directly or transitively) for `id` to be moved, the target, the
  /// unmovable objects and those the paths to `id` avoid: what a path to `id` must not move.
  std::vector<int> fixedFor(int id) const;
  std::vector<Vec3> tcpPath(const Pose2D& base, const ArmTrajectory& t) const {
    std::vector<Vec3> out;
    for (const auto& q : t.waypoints) out.push_back(motion.tcpPose(base, q).translation());
    return out;
  }
  bool pickPathFree(int id, const ArmTrajectory& t) const { return pickPathCheck(id, t).free(); }
  /// What a pick path touches, with the validator's rules (its own object only in the contact
  /// part), the robot at its current base.
  PathCheck pickPathCheck(int id, const ArmTrajectory& t) const { return pickPathCheck(id, t, world.base); }
  /// The same with the base at `base` (the arm and the objects as they are now).
  PathCheck pickPathCheck(int id, const ArmTrajectory& t, const Pose2D& base) const;
  /// True when a put-down (path with the object held, the put-down pose, the retreat) passes
  /// the validator's rules in the world `w` (object held, base set).
  bool placeConsistent(const WorldState& w, int id, const MotionResult& place) const;
  /// True when a base move (its arm motion first, then the drive) passes the validator's
  /// checks: the arm motion starts where the arm is and touches nothing, the drive joins the
  /// start and `to` and touches nothing.
  bool baseConsistent(const WorldState& w, const BaseMoveResult& mb, const Pose2D& to) const {
    WorldState driven = w;
    if (!mb.arm_before.empty()) {
      if (mb.arm_before.waypoints.front() != w.arm_q || !motion.checkArmPath(w, mb.arm_before).free() ||
          !jointLimitIssue(motion, mb.arm_before).empty())
        return false;
      driven.arm_q = mb.arm_before.waypoints.back();
    }
    if (mb.trajectory.empty()) return closeBase(w.base, to);
    return closeBase(mb.trajectory.waypoints.front(), w.base) && closeBase(mb.trajectory.waypoints.back(), to) &&
           motion.checkBasePath(driven, mb.trajectory).free();
  }
  /// A reach of `id` from its grasp base in the current world (with drive_around, from its
  /// other grasp bases too; with a policy that keeps cleared obstacles standing, around
  /// them); a path found (free or blocked) is stored in `paths`.
  MotionResult timedReach(int id);
  /// The base pose ROBOT_GP_OBJECT<id> stands for: the home base when the object is in its
  /// workspace, else one at the nearest table edge that reaches it.
  const Pose2D& graspBase(int id);
};

}  // namespace octoclear::tamp::loop
