// MotionPlanner: OMPL arm planning, straight-line approaches, reach/place with blocker reports,
// SE(2) base moves.
#include "octoclear/motion/planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <functional>
#include <tuple>
#include <unordered_map>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "octoclear/world_model/error.h"

namespace octoclear::motion {
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* toString(ArmPlanStatus s) {
  switch (s) {
    case ArmPlanStatus::Solved: return "Solved";
    case ArmPlanStatus::NoIk: return "NoIk";
    case ArmPlanStatus::StartInCollision: return "StartInCollision";
    case ArmPlanStatus::GoalInCollision: return "GoalInCollision";
    case ArmPlanStatus::Timeout: return "Timeout";
    case ArmPlanStatus::Blocked: return "Blocked";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double jointDistance(const RobotModel& r, const JointVector& a, const JointVector& b) {
  double s = 0.0;
  for (int i = 0; i < r.armDof(); ++i) {
    const double d = r.armContinuous()[i] ? wrapAngle(b[i] - a[i]) : b[i] - a[i];
    s += d * d;
  }
  return std::sqrt(s);
}

JointVector lerp(const RobotModel& r, const JointVector& a, const JointVector& b, double t) {
  JointVector q = a;
  for (int i = 0; i < r.armDof(); ++i) {
    const double d = r.armContinuous()[i] ? wrapAngle(b[i] - a[i]) : b[i] - a[i];
    q[i] = a[i] + t * d;
    if (r.armContinuous()[i]) q[i] = wrapAngle(q[i]);
  }
  return q;
}

// OMPL's console handler and the generator that seeds every new RNG (samplers, planners) are
// process-wide. A sampling query holds this lock from its seed to the end of its search, so
// that queries of other threads (`bench --jobs N`) neither draw from its seed sequence nor
// restore the console while it runs: the answer depends on the query alone.
std::mutex& omplMutex() {
  static std::mutex m;
  return m;
}

// Silences OMPL's console (library code never prints) for the lifetime of the object; taken
// only under omplMutex().
class QuietOmpl {
 public:
  QuietOmpl() : previous_(ompl::msg::getOutputHandler()) { ompl::msg::noOutputHandler(); }
  ~QuietOmpl() { ompl::msg::useOutputHandler(previous_); }

 private:
  ompl::msg::OutputHandler* previous_;
};

// Reseeds OMPL's seed generator: every RNG created afterwards (samplers, planners) is
// deterministic for `seed` (OMPL takes 32-bit seeds > 0).
void seedOmpl(std::uint64_t seed) {
  const auto s = static_cast<std::uint_fast32_t>((seed ^ (seed >> 32)) & 0x7fffffffu);
  ompl::RNG::setSeed(s == 0 ? 1u : s);
}

void toState(const JointVector& q, ob::State* s) {
  auto* rs = s->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < q.size(); ++i) rs->values[i] = q[i];
}
JointVector fromState(const ob::State* s, int n) {
  const auto* rs = s->as<ob::RealVectorStateSpace::StateType>();
  JointVector q(n);
  for (int i = 0; i < n; ++i) q[i] = rs->values[i];
  return q;
}

// Motion validator: interpolates with the world's displacement bound (as checkPath does).
class ArmMotionValidator : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld& world, CheckOptions options,
                     double max_step_m, std::int64_t* checks)
      : ob::MotionValidator(si), world_(world), options_(std::move(options)), max_step_m_(max_step_m), checks_(checks) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> last(nullptr, 0.0);
    return checkMotion(s1, s2, last);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const int n = world_.robot().armDof();
    const JointVector a = fromState(s1, n), b = fromState(s2, n);
    const int steps = world_.interpolationSteps(a, b, max_step_m_);
    for (int k = 1; k <= steps; ++k) {
      const JointVector q = lerp(world_.robot(), a, b, double(k) / steps);
      ++*checks_;
      if (!world_.isFree(q, options_)) {
        last.second = double(k - 1) / steps;
        if (last.first) toState(lerp(world_.robot(), a, b, last.second), last.first);
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  const CollisionWorld& world_;
  CheckOptions options_;
  double max_step_m_;
  std::int64_t* checks_;
};

// Base motion validator: the same dense stepping as planBase's own check and the
// validator's base-path check (step in metres plus radians), so that every segment OMPL keeps
// passes them.
class BaseMotionValidator : public ob::MotionValidator {
 public:
  BaseMotionValidator(const ob::SpaceInformationPtr& si, std::function<bool(const Pose2D&)> free, double step)
      : ob::MotionValidator(si), free_(std::move(free)), step_(step) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> last(nullptr, 0.0);
    return checkMotion(s1, s2, last);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const Pose2D a = pose(s1), b = pose(s2);
    const double d = std::hypot(b.x - a.x, b.y - a.y) + std::abs(wrapAngle(b.yaw - a.yaw));
    const int n = std::max(1, static_cast<int>(std::ceil(d / step_)));
    for (int k = 1; k <= n; ++k) {
      if (!free_(at(a, b, double(k) / n))) {
        last.second = double(k - 1) / n;
        if (last.first) {
          const Pose2D p = at(a, b, last.second);
          auto* se = last.first->as<ob::SE2StateSpace::StateType>();
          se->setXY(p.x, p.y);
          se->setYaw(p.yaw);
        }
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }
  static Pose2D at(const Pose2D& a, const Pose2D& b, double t) {
    return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrapAngle(a.yaw + t * wrapAngle(b.yaw - a.yaw))};
  }

 private:
  static Pose2D pose(const ob::State* s) {
    const auto* se = s->as<ob::SE2StateSpace::StateType>();
    return {se->getX(), se->getY(), se->getYaw()};
  }
  std::function<bool(const Pose2D&)> free_;
  double step_;
};

// Deterministic termination: the planner stops when `checks` reaches the work limit (the
// planners test the condition once per iteration, so the stopping point depends only on the
// work done); the wall clock is an outer safety cap that sets `capped`.
ob::PlannerTerminationCondition workTermination(const std::int64_t& checks, std::int64_t limit,
                                                Clock::time_point deadline, bool& capped) {
  return ob::PlannerTerminationCondition([&checks, limit, deadline, &capped] {
    if (checks >= limit) return true;
    if (Clock::now() >= deadline) {
      capped = true;
      return true;
    }
    return false;
  });
}

std::int64_t workLimit(const PlannerConfig& c) {
  if (c.max_checks > 0) return c.max_checks;
  return std::max<std::int64_t>(1, std::llround(c.time_limit_s * c.checks_per_second));
}
Clock::time_point wallDeadline(Clock::time_point t0, const PlannerConfig& c) {
  return t0 + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(std::max(1.0, std::max(1.0, c.wall_cap_factor) * c.time_limit_s)));
}
// Config of an avoid-planning call with the nominal budget `time_s` (work limit scaled the same way).
PlannerConfig avoidConfig(const PlannerConfig& c, double time_s) {
  PlannerConfig a = c;
  a.time_limit_s = time_s;
  if (c.max_checks > 0) a.max_checks = std::max<std::int64_t>(1, std::llround(double(c.max_checks) * time_s / c.time_limit_s));
  return a;
}

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si, double range) {
  ob::PlannerPtr p;
  if (name == "RRTConnect") {
    auto x = std::make_shared<og::RRTConnect>(si);
    if (range > 0) x->setRange(range);
    p = x;
  } else if (name == "RRT") {
    auto x = std::make_shared<og::RRT>(si);
    if (range > 0) x->setRange(range);
    p = x;
  } else if (name == "RRTstar") {
    auto x = std::make_shared<og::RRTstar>(si);
    if (range > 0) x->setRange(range);
    p = x;
  } else if (name == "PRM") {
    p = std::make_shared<og::PRM>(si);
  } else if (name == "KPIECE1") {
    p = std::make_shared<og::KPIECE1>(si);
  } else if (name == "BKPIECE1") {
    p = std::make_shared<og::BKPIECE1>(si);
  } else if (name == "LBKPIECE1") {
    p = std::make_shared<og::LBKPIECE1>(si);
  } else if (name == "EST") {
    p = std::make_shared<og::EST>(si);
  } else if (name == "SBL") {
    p = std::make_shared<og::SBL>(si);
  }
  return p;
}

// Greedy shortcutting: from each kept waypoint jump to the farthest one reachable directly.
template <class T, class Valid>
std::vector<T> shortcut(const std::vector<T>& path, Valid&& motionValid) {
  if (path.size() <= 2) return path;
  std::vector<T> out = {path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t next = i + 1;
    for (size_t j = path.size() - 1; j > i + 1; --j)
      if (motionValid(path[i], path[j])) {
        next = j;
        break;
      }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

CheckOptions fixedOnly(const CheckOptions& base) {
  CheckOptions o = base;
  o.movable_objects = false;
  return o;
}

}  // namespace

double ArmPath::length() const {
  double s = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    s += (waypoints[i] - waypoints[i - 1]).norm();  // continuous wrap handled by planners' output
  }
  return s;
}

static ArmPath joinPaths(std::initializer_list<const ArmPath*> parts) {
  ArmPath out;
  for (const ArmPath* p : parts) {
    for (size_t i = 0; i < p->waypoints.size(); ++i) {
      if (i == 0 && !out.waypoints.empty() && (out.waypoints.back() - p->waypoints[0]).norm() < 1e-9) continue;
      out.waypoints.push_back(p->waypoints[i]);
    }
  }
  return out;
}

ArmPath ReachResult::fullPath() const { return joinPaths({&arm_path, &approach_path}); }
ArmPath PlaceResult::fullPath() const { return joinPaths({&lift_path, &arm_path, &descent_path}); }

std::vector<std::string> MotionPlanner::plannerNames() {
  return {"RRTConnect", "RRT", "RRTstar", "PRM", "KPIECE1", "BKPIECE1", "LBKPIECE1", "EST", "SBL"};
}

MotionPlanner::MotionPlanner(CollisionWorld& world, PlannerConfig config) : world_(world), config_(config) {
  setConfig(config);
}
MotionPlanner::~MotionPlanner() = default;

void MotionPlanner::setConfig(const PlannerConfig& config) {
  auto names = plannerNames();
  if (std::find(names.begin(), names.end(), config.planner) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error("planner \"" + config.planner + "\" is unknown; expected one of " + list);
  }
  if (!(config.time_limit_s > 0.0)) throw Error("planner time_limit_s must be > 0");
  if (!(config.max_step_m > 0.0)) throw Error("planner max_step_m must be > 0");
  if (config.max_checks < 0) throw Error("planner max_checks must be >= 0 (0: derived from time_limit_s)");
  if (!(config.checks_per_second > 0.0)) throw Error("planner checks_per_second must be > 0");
  if (!(config.approach_step_m > 0.0)) throw Error("planner approach_step_m must be > 0");
  config_ = config;
}

/// IkStarts per (robot, target in the arm base frame, seed configuration, IK settings), keyed
/// by their exact bits: the same question gets the same starts, so the same answer for the
/// same filter. Emptied when it grows large (asking again solves again: same answer).
struct MotionPlanner::IkMemo {
  static constexpr std::size_t kMaxEntries = 4096;
  std::unordered_map<std::string, std::unique_ptr<IkStarts>> starts;

  IkStarts& get(const RobotModel& robot, const Pose& X_AT, const JointVector& q_seed, const IkConfig& c) {
    std::string key;
    auto put = [&key](const void* p, std::size_t n) { key.append(static_cast<const char*>(p), n); };
    const RobotModel* r = &robot;
    put(&r, sizeof r);
    put(X_AT.matrix().data(), 16 * sizeof(double));
    const Eigen::Index n = q_seed.size();
    put(&n, sizeof n);
    put(q_seed.data(), static_cast<std::size_t>(n) * sizeof(double));
    put(&c.max_restarts, sizeof c.max_restarts);
    put(&c.max_iterations, sizeof c.max_iterations);
    put(&c.position_tolerance_m, sizeof c.position_tolerance_m);
    put(&c.orientation_tolerance_rad, sizeof c.orientation_tolerance_rad);
    put(&c.damping, sizeof c.damping);
    put(&c.seed, sizeof c.seed);
    auto it = starts.find(key);
    if (it != starts.end()) return *it->second;
    if (starts.size() >= kMaxEntries) starts.clear();
    auto made = std::make_unique<IkStarts>(robot, X_AT, q_seed, c);
    return *starts.emplace(std::move(key), std::move(made)).first->second;
  }
};

IkResult MotionPlanner::ik(const Pose& X_WT, const JointVector& q_seed, const CheckOptions& options) const {
  const Pose X_AT = world_.armBaseInWorld().inverse() * X_WT;
  CheckOptions o = options;
  o.first_only = true;
  if (!ik_memo_) ik_memo_ = std::make_unique<IkMemo>();
  return ik_memo_->get(world_.robot(), X_AT, q_seed, config_.ik)
      .solve([&](const JointVector& q) { return world_.isFree(q, o); });
}

namespace {

/// The sampling-based part of planArm: `config.planner` from `start` to any of `goals` (all
/// free) under the work limit and the wall-clock cap, then shortcut when config.simplify.
/// `checks` counts the validity checks (also those of `motionValid`, the shortcut's test).
template <class Valid>
ArmPlanResult sampleArmPath(const CollisionWorld& world, const PlannerConfig& config, const JointVector& start,
                            const std::vector<JointVector>& goals, const CheckOptions& opts, std::int64_t& checks,
                            Valid&& motionValid, Clock::time_point t0) {
  ArmPlanResult result;
  const RobotModel& robot = world.robot();
  const int n = robot.armDof();
  std::lock_guard<std::mutex> ompl_lock(omplMutex());
  const auto t_search = Clock::now();  // the wall-clock cap counts from when the search may run
  QuietOmpl quiet;
  seedOmpl(config.seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  const JointVector lo = robot.armLower(), hi = robot.armUpper();
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, lo[i]);
    bounds.setHigh(i, hi[i]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) {
    ++checks;
    return world.isFree(fromState(s, n), opts);
  });
  si->setMotionValidator(std::make_shared<ArmMotionValidator>(si, world, opts, config.max_step_m, &checks));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<> s(space);
    toState(start, s.get());
    pdef->addStartState(s);
  }
  auto goal = std::make_shared<ob::GoalStates>(si);
  for (const auto& g : goals) {
    ob::ScopedState<> s(space);
    toState(g, s.get());
    // A goal outside the joint bounds would never be sampled, and RRTConnect would then wait
    // for goal samples until the wall-clock cap: leave such goals out.
    if (si->satisfiesBounds(s.get())) goal->addState(s);
  }
  if (goal->getStateCount() == 0) {
    result.status = ArmPlanStatus::GoalInCollision;
    result.planning_time_s = secondsSince(t0);
    result.validity_checks = checks;
    return result;
  }
  pdef->setGoal(goal);
  ob::PlannerPtr planner = makePlanner(config.planner, si, config.range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  bool capped = false;
  ob::PlannerStatus st = planner->solve(workTermination(checks, workLimit(config), wallDeadline(t_search, config), capped));
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = ArmPlanStatus::Timeout;
    result.planning_time_s = secondsSince(t0);
    result.validity_checks = checks;
    result.time_capped = capped;
    return result;
  }
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<JointVector> wps;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) wps.push_back(fromState(path->getState(i), n));
  if (config.simplify) wps = shortcut(wps, motionValid);
  result.status = ArmPlanStatus::Solved;
  result.path.waypoints = std::move(wps);
  result.planning_time_s = secondsSince(t0);
  result.validity_checks = checks;
  result.time_capped = capped;
  return result;
}

}  // namespace

std::optional<ArmPlanStatus> MotionPlanner::armGoals(const ArmPlanRequest& request, const CheckOptions& opts,
                                                  std::vector<JointVector>& goals) const {
  const int n = world_.robot().armDof();
  bool any_goal = false;
  for (const auto& g : request.goals) {
    if (g.size() != n) throw Error("planArm: a goal has " + std::to_string(g.size()) + " values, the arm " + std::to_string(n));
    any_goal = true;
    if (world_.isFree(g, opts)) goals.push_back(g);
  }
  if (request.goal_pose_W) {
    any_goal = true;
    IkResult ikr = ik(*request.goal_pose_W, request.start, opts);
    if (ikr.status == IkStatus::Solved) goals.push_back(ikr.q);
    else if (ikr.rejected_by_filter == 0 && goals.empty()) return ArmPlanStatus::NoIk;
  }
  if (!any_goal) throw Error("planArm: no goal (give goals or goal_pose_W)");
  if (goals.empty()) return ArmPlanStatus::GoalInCollision;
  return std::nullopt;
}

ArmPlanResult MotionPlanner::planArm(const ArmPlanRequest& request) {
  const auto t0 = Clock::now();
  ArmPlanResult result;
  const RobotModel& robot = world_.robot();
  const int n = robot.armDof();
  if (request.start.size() != n)
    throw Error("planArm: start has " + std::to_string(request.start.size()) + " values, the arm " + std::to_string(n));
  CheckOptions opts = request.check;
  opts.first_only = true;
  if (!world_.isFree(request.start, opts)) {
    result.status = ArmPlanStatus::StartInCollision;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  std::vector<JointVector> goals;
  if (const auto failed = armGoals(request, opts, goals)) {
    result.status = *failed;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  std::int64_t checks = 0;
  auto motionValid = [&](const JointVector& a, const JointVector& b) {
    const int steps = world_.interpolationSteps(a, b, config_.max_step_m);
    for (int k = 1; k <= steps; ++k) {
      ++checks;
      if (!world_.isFree(lerp(robot, a, b, double(k) / steps), opts)) return false;
    }
    return true;
  };
  // Direct connection first (common in open space; also deterministic and cheapest), then
  // through the robot's ready pose.
  for (const auto& g : goals)
    if (motionValid(request.start, g)) {
      result.status = ArmPlanStatus::Solved;
      result.path.waypoints = {request.start, g};
      result.planning_time_s = secondsSince(t0);
      result.validity_checks = checks;
      return result;
    }
  if (!robot.config().ready.empty()) {
    JointVector ready(n);
    for (int i = 0; i < n; ++i) ready[i] = robot.config().ready[i];
    if (world_.isFree(ready, opts) && motionValid(request.start, ready))
      for (const auto& g : goals)
        if (motionValid(ready, g)) {
          result.status = ArmPlanStatus::Solved;
          result.path.waypoints = {request.start, ready, g};
          result.planning_time_s = secondsSince(t0);
          result.validity_checks = checks;
          return result;
        }
  }
  return sampleArmPath(world_, config_, request.start, goals, opts, checks, motionValid, t0);
}

template <class Result>
ArmPlanResult MotionPlanner::planArmCounted(const PlannerConfig& config, const JointVector& start,
                                            const JointVector& goal, const CheckOptions& check, Result& result) {
  const PlannerConfig before = config_;
  config_ = config;
  ArmPlanRequest ar;
  ar.start = start;
  ar.goals = {goal};
  ar.check = check;
  ArmPlanResult pr = planArm(ar);
  config_ = before;
  ++result.motion_planner_calls;
  result.validity_checks += pr.validity_checks;
  result.time_capped = result.time_capped || pr.time_capped;
  return pr;
}

bool MotionPlanner::followLine(const JointVector& q_start, const Pose& X_WT_end,
                               std::vector<JointVector>& waypoints) const {
  const RobotModel& robot = world_.robot();
  const Pose X_WA = world_.armBaseInWorld();
  const Pose X_AS = robot.tcpInArmBase(q_start);
  const Pose X_AE = X_WA.inverse() * X_WT_end;
  const double dist = (X_AE.translation() - X_AS.translation()).norm();
  const double ang = Eigen::AngleAxisd(X_AE.linear() * X_AS.linear().transpose()).angle();
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(dist / config_.approach_step_m, ang / 0.05))));
  const Eigen::Quaterniond qs(X_AS.linear()), qe(X_AE.linear());
  IkConfig ikc = config_.ik;
  ikc.max_restarts = 0;  // follow the line from the previous solution; no jumps
  waypoints = {q_start};
  JointVector q = q_start;
  for (int k = 1; k <= steps; ++k) {
    const double t = double(k) / steps;
    Pose X = Pose::Identity();
    X.translation() = (1 - t) * X_AS.translation() + t * X_AE.translation();
    X.linear() = qs.slerp(t, qe).toRotationMatrix();
    IkResult r = solveIk(robot, X, q, ikc);
    if (r.status != IkStatus::Solved || jointDistance(robot, q, r.q) > 0.35) return false;
    q = r.q;
    waypoints.push_back(q);
  }
  return true;
}

LinearResult MotionPlanner::planLinear(const JointVector& q_start, const Pose& X_WT_end, const CheckOptions& options) {
  LinearResult result;
  CheckOptions fixed = fixedOnly(options);
  fixed.first_only = true;
  if (!world_.isFree(q_start, fixed)) {
    result.status = ArmPlanStatus::StartInCollision;
    return result;
  }
  std::vector<JointVector> wps;
  if (!followLine(q_start, X_WT_end, wps)) {
    result.status = ArmPlanStatus::NoIk;
    return result;
  }
  PathCheckReport rep = world_.checkPath(wps, options, config_.max_step_m);
  if (rep.fixed_obstacle) {
    result.status = ArmPlanStatus::GoalInCollision;
    return result;
  }
  result.status = ArmPlanStatus::Solved;
  result.object_ids = rep.object_ids;
  result.path.waypoints = std::move(wps);
  return result;
}

namespace {
// Merges two ascending id lists.
std::vector<int> unite(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}
// Status of a set of failed candidates: the most informative one wins.
ArmPlanStatus aggregate(const std::vector<ArmPlanStatus>& s) {
  auto has = [&](ArmPlanStatus x) { return std::find(s.begin(), s.end(), x) != s.end(); };
  if (has(ArmPlanStatus::Timeout)) return ArmPlanStatus::Timeout;
  if (has(ArmPlanStatus::GoalInCollision)) return ArmPlanStatus::GoalInCollision;
  return ArmPlanStatus::NoIk;
}
}  // namespace

/// The search of one MotionPlanner::reach call: per grasp, IK, approach and lift, then a path
/// with the movable objects ignored and what it touches (phase 1); when none is free, paths
/// around the movable objects for the grasps whose approach is free (phase 2). Its
/// motion-planner work is counted in the result it is given.
class ReachSearch {
 public:
  ReachSearch(MotionPlanner& planner, const ReachRequest& request, const std::vector<Grasp>& candidates,
              const JointVector& start, ReachResult& result)
      : mp_(planner),
        world_(planner.world_),
        request_(request),
        candidates_(candidates),
        start_(start),
        result_(result),
        saved_(planner.config_),
        cands_(candidates.size()),
        pre_q_(candidates.size()),
        pre_ok_(candidates.size(), false),
        approach_blockers_(candidates.size()) {
    objects_.ignore_object_ids = {request.object_id};
    // The arm's path up to the pre-grasp avoids the object it goes to (only the straight
    // approach may touch it); the other movable objects are ignored there and reported.
    fixed_and_target_.first_only = true;
    for (int id : world_.objectIds())
      if (id != request.object_id &&
          std::find(request.keep_ids.begin(), request.keep_ids.end(), id) == request.keep_ids.end())
        fixed_and_target_.ignore_object_ids.push_back(id);
    result_.per_grasp.resize(candidates.size());
  }

  /// Phase 1 for every grasp (until the first free one when request.stop_at_first_free), then
  /// phase 2 when none is free; fills the result.
  void run();

 private:
  /// A grasp's best path: its blockers (path and approach), its length, the arm path and approach.
  struct Cand {
    bool ok = false;
    std::vector<int> blockers;
    double length = 0.0;
    ArmPath arm, approach;
  };
  /// a better than b: found, then fewer blockers, then shorter.
  static bool better(const Cand& a, const Cand& b) {
    if (!b.ok) return a.ok;
    if (!a.ok) return false;
    if (a.blockers.size() != b.blockers.size()) return a.blockers.size() < b.blockers.size();
    return a.length < b.length - 1e-12;
  }
  /// Phase 1 for grasp gi: IK + approach, then plan with the movable objects ignored and
  /// report what the path touches.
  void evaluateGrasp(size_t gi);
  /// Phase 2: nothing free yet: plan around the movable objects for grasps whose approach is
  /// free, within a small budget each.
  void planAroundObjects();

  MotionPlanner& mp_;
  CollisionWorld& world_;
  const ReachRequest& request_;
  const std::vector<Grasp>& candidates_;
  const JointVector& start_;
  ReachResult& result_;
  const PlannerConfig saved_;
  CheckOptions objects_;
  CheckOptions fixed_and_target_;
  std::vector<Cand> cands_;
  std::vector<ArmPlanStatus> failures_;
  std::vector<JointVector> pre_q_;
  std::vector<bool> pre_ok_;
  std::vector<std::vector<int>> approach_blockers_;
  bool found_free_ = false;
};

void ReachSearch::evaluateGrasp(size_t gi) {
  const Grasp& g = candidates_[gi];
  GraspReport& gr = result_.per_grasp[gi];
  gr.grasp = g;
  IkResult pre = mp_.ik(g.X_WP, start_, fixed_and_target_);
  if (pre.status != IkStatus::Solved) {
    gr.status = pre.rejected_by_filter > 0 ? ArmPlanStatus::GoalInCollision : ArmPlanStatus::NoIk;
    failures_.push_back(gr.status);
    return;
  }
  ArmPath approach;
  if (request_.include_approach) {
    LinearResult lin = mp_.planLinear(pre.q, g.X_WT, objects_);
    ++result_.motion_planner_calls;
    if (lin.status != ArmPlanStatus::Solved) {
      gr.status = lin.status;
      failures_.push_back(gr.status);
      return;
    }
    approach = lin.path;
    approach_blockers_[gi] = lin.object_ids;
  } else {
    approach.waypoints = {pre.q};
  }
  if (request_.lift_m > 0.0) {
    // The lift that every put-down starts with, checked now: the arm must rise clear of the
    // table, its walls and the static map (else the grasp is no use: every put-down would fail
    // with StartInCollision), and what it touches on the way up is in the
    // way of this pick as much as what the approach touches (else it blocks every put-down).
    Pose X_up = world_.tcpInWorld(approach.waypoints.back());
    X_up.translation().z() += request_.lift_m;
    const LinearResult up = mp_.planLinear(approach.waypoints.back(), X_up, objects_);
    if (up.status != ArmPlanStatus::Solved) {
      gr.status = up.status == ArmPlanStatus::NoIk ? ArmPlanStatus::NoIk : ArmPlanStatus::GoalInCollision;
      failures_.push_back(gr.status);
      return;
    }
    approach_blockers_[gi] = unite(approach_blockers_[gi], up.object_ids);
  }
  pre_q_[gi] = pre.q;
  pre_ok_[gi] = true;
  Cand best;
  ArmPlanStatus last = ArmPlanStatus::Timeout;
  for (int k = 0; k < std::max(1, request_.paths_per_grasp); ++k) {
    PlannerConfig c = saved_;
    c.seed = saved_.seed + 7919ull * gi + 104729ull * k;
    const ArmPlanResult pr = mp_.planArmCounted(c, start_, pre.q, fixed_and_target_, result_);
    last = pr.status;
    if (pr.status != ArmPlanStatus::Solved) continue;
    PathCheckReport rep = world_.checkPath(pr.path.waypoints, objects_, saved_.max_step_m);
    Cand cand;
    cand.ok = true;
    cand.blockers = unite(rep.object_ids, approach_blockers_[gi]);
    cand.arm = pr.path;
    cand.approach = approach;
    cand.length = pr.path.length() + approach.length();
    if (better(cand, best)) best = cand;
    if (best.ok && best.blockers.empty()) break;
    if (pr.path.waypoints.size() == 2 && k == 0 && rep.object_ids.empty()) break;
  }
  if (!best.ok) {
    gr.status = last;
    failures_.push_back(last);
    return;
  }
  gr.status = best.blockers.empty() ? ArmPlanStatus::Solved : ArmPlanStatus::Blocked;
  gr.blocking_ids = best.blockers;
  gr.path_length = best.length;
  cands_[gi] = best;
  if (best.blockers.empty()) found_free_ = true;
}

void ReachSearch::planAroundObjects() {
  std::vector<size_t> order;
  for (size_t gi = 0; gi < candidates_.size(); ++gi)
    if (pre_ok_[gi] && approach_blockers_[gi].empty()) order.push_back(gi);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return better(cands_[a], cands_[b]); });
  if (static_cast<int>(order.size()) > request_.avoid_max_grasps) order.resize(std::max(0, request_.avoid_max_grasps));
  for (size_t gi : order) {
    CheckOptions with;  // every movable object, the target too (it is not touched before the approach)
    with.first_only = true;
    PlannerConfig c = avoidConfig(saved_, request_.avoid_time_s);
    c.seed = saved_.seed + 31337ull + 7919ull * gi;
    const ArmPlanResult pr = mp_.planArmCounted(c, start_, pre_q_[gi], with, result_);
    if (pr.status != ArmPlanStatus::Solved) continue;
    Cand cand;
    cand.ok = true;
    cand.arm = pr.path;
    cand.approach = cands_[gi].approach.empty() ? ArmPath{} : cands_[gi].approach;
    if (cand.approach.empty()) {
      LinearResult lin = mp_.planLinear(pre_q_[gi], candidates_[gi].X_WT, objects_);
      cand.approach = lin.path;
    }
    cand.length = cand.arm.length() + cand.approach.length();
    cands_[gi] = cand;
    GraspReport& gr = result_.per_grasp[gi];
    gr.status = ArmPlanStatus::Solved;
    gr.blocking_ids.clear();
    gr.path_length = cand.length;
    found_free_ = true;
    if (request_.stop_at_first_free) break;
  }
}

void ReachSearch::run() {
  for (size_t gi = 0; gi < candidates_.size() && !(found_free_ && request_.stop_at_first_free); ++gi) evaluateGrasp(gi);
  if (!found_free_ && request_.avoid_time_s > 0.0) planAroundObjects();
  int best = -1;
  for (size_t gi = 0; gi < cands_.size(); ++gi)
    if (cands_[gi].ok && (best < 0 || better(cands_[gi], cands_[best]))) best = static_cast<int>(gi);
  // grasps never evaluated (stopped early) keep their grasp but no status change
  for (size_t gi = 0; gi < candidates_.size(); ++gi) result_.per_grasp[gi].grasp = candidates_[gi];
  if (best < 0) {
    result_.status = candidates_.empty() ? ArmPlanStatus::NoIk : aggregate(failures_);
  } else {
    const Cand& c = cands_[best];
    result_.status = c.blockers.empty() ? ArmPlanStatus::Solved : ArmPlanStatus::Blocked;
    result_.blocking_ids = c.blockers;
    result_.grasp = candidates_[best];
    result_.arm_path = c.arm;
    result_.approach_path = c.approach;
  }
}

ReachResult MotionPlanner::reach(const ReachRequest& request) {
  const auto t0 = Clock::now();
  ReachResult result;
  const RobotModel& robot = world_.robot();
  const world_model::MovableObject& target = world_.object(request.object_id);  // throws when unknown
  std::vector<Grasp> candidates = request.grasps;
  if (candidates.empty()) {
    GraspConfig gc = request.grasp_config;
    gc.max_opening_m = std::min(gc.max_opening_m, robot.config().gripper_max_opening_m);
    gc.side_min_height_m = std::max(gc.side_min_height_m, robot.config().gripper_side_grasp_min_height_m);
    candidates = generateGrasps(target, request.families, gc);
  }
  const JointVector start = request.start ? *request.start : robot.home();
  if (start.size() != robot.armDof())
    throw Error("reach: start has " + std::to_string(start.size()) + " values, the arm " + std::to_string(robot.armDof()));
  CheckOptions fixed;
  fixed.movable_objects = false;
  fixed.first_only = true;
  if (!world_.isFree(start, fixed)) {
    result.status = ArmPlanStatus::StartInCollision;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  ReachSearch search(*this, request, candidates, start, result);
  search.run();
  result.planning_time_s = secondsSince(t0);
  return result;
}

namespace {
// Yaws (about W's z, added to the goal's) tried for a put-down: when request.aim_from_arm_base,
// first the one that points the gripper's approach axis from the arm's base at the put-down,
// then +-30 and +-60 degrees around it (rotationally symmetric objects only); then
// request.yaw_alternatives, nearest to the aimed yaw first. Duplicates (1e-3 rad) dropped.
std::vector<double> placeYawsFor(const PlaceRequest& request, const HeldObject& held, const Pose& X_WA) {
  std::vector<double> out;
  auto add = [&out](double y) {
    y = wrapAngle(y);
    for (double o : out)
      if (std::abs(wrapAngle(o - y)) < 1e-3) return;
    out.push_back(y);
  };
  double aim = 0.0;
  if (request.aim_from_arm_base) {
    const Pose X_WT0 = request.X_WO_goal * held.X_TO.inverse();
    const Vec3 a = X_WT0.linear().col(0);
    const Vec3 d = request.X_WO_goal.translation() - X_WA.translation();
    if (a.head<2>().norm() > 1e-6 && d.head<2>().norm() > 1e-6)
      aim = wrapAngle(std::atan2(d.y(), d.x()) - std::atan2(a.y(), a.x()));
    if (held.object.shape.type == world_model::ShapeType::Cylinder) {
      for (double k : {0.0, 1.0, -1.0, 2.0, -2.0}) add(aim + k * M_PI / 6);
    }
  }
  std::vector<double> alts = request.yaw_alternatives.empty() ? std::vector<double>{0.0} : request.yaw_alternatives;
  std::stable_sort(alts.begin(), alts.end(), [aim](double x, double y) {
    return std::abs(wrapAngle(x - aim)) < std::abs(wrapAngle(y - aim));
  });
  for (double y : alts) add(y);
  return out;
}
}  // namespace

/// The search of one MotionPlanner::place call after the lift: the candidate put-downs per yaw
/// (pass 1: free ones; pass 2: the blockers of the first reachable one), the pre-place
/// configurations with their descent and the high carry. Its motion-planner work is counted
/// in the result it is given.
class PlaceSearch {
 public:
  /// A candidate put-down: the path from the lifted configuration, the descent, the object's pose.
  struct Cand {
    bool ok = false;
    std::vector<int> blockers;
    double length = 0.0;
    ArmPath arm, descent;
    Pose X_WO;
  };

  PlaceSearch(MotionPlanner& planner, const PlaceRequest& request, const HeldObject& held, const JointVector& q0,
              const std::vector<int>& lift_blockers, PlaceResult& result)
      : mp_(planner),
        world_(planner.world_),
        request_(request),
        held_(held),
        q0_(q0),
        lift_blockers_(lift_blockers),
        result_(result),
        saved_(planner.config_) {
    fixed_.movable_objects = false;
    fixed_.first_only = true;
  }

  /// Pass 1: put-down configurations that touch no object, reached by paths that touch none
  /// (a put-down's blockers are not cleared, so only free put-downs are useful). The first yaw
  /// aims the gripper's approach from the arm's base, the way a side grasp comes in.
  Cand freePutDown(const std::vector<double>& yaws, std::vector<ArmPlanStatus>& failures);
  /// Pass 2, only to say what is in the way: the first yaw with a goal that touches no fixed
  /// obstacle, planned with the movable objects ignored; its path's objects are the blockers.
  Cand blockedPutDown(const std::vector<double>& yaws, std::vector<ArmPlanStatus>& failures);

 private:
  /// The pre-place configuration and the straight descent for one yaw.
  struct PrePlace {
    ArmPlanStatus status = ArmPlanStatus::NoIk;
    JointVector q;
    ArmPath descent;
    std::vector<int> descent_blockers;
  };

  /// Can the gripper back off along its approach axis from the put-down configuration q_put?
  bool canBackOff(const JointVector& q_put) const;
  /// High carry: up until the held object clears every movable object, across, straight down.
  /// Returns a candidate only when every part is free of movable objects.
  std::optional<Cand> highCarry(const JointVector& q_from, const Pose& X_WO, const Pose& X_WT, const HeldObject& h,
                                double clearance, PlaceResult& res);
  /// The object's pose at the put-down turned by `yaw`, the TCP there, and the pre-place above it.
  std::tuple<Pose, Pose, Pose> goalAt(double yaw) const;
  /// An arm plan from the lifted configuration to `goal` under config `c`, counted in the result.
  ArmPlanResult planFromLift(const PlannerConfig& c, const JointVector& goal, const CheckOptions& check) {
    return mp_.planArmCounted(c, q0_, goal, check, result_);
  }
  /// IK from the lifted configuration first, then from the ready pose (another arm posture),
  /// the first whose put-down configuration can back off along the approach (retreat_m) wins.
  PrePlace prePlace(const Pose& X_WT, const Pose& X_WP, const CheckOptions& ik_check, bool descent_free);

  MotionPlanner& mp_;
  CollisionWorld& world_;
  const PlaceRequest& request_;
  const HeldObject& held_;
  const JointVector& q0_;
  const std::vector<int>& lift_blockers_;
  PlaceResult& result_;
  const PlannerConfig saved_;
  CheckOptions fixed_;
  CheckOptions objects_;
};

bool PlaceSearch::canBackOff(const JointVector& q_put) const {
  if (request_.retreat_m <= 0.0) return true;
  const Pose X_put = world_.tcpInWorld(q_put);
  const Pose X_back = Eigen::Translation3d(-request_.retreat_m * X_put.linear().col(0)) * X_put;
  std::vector<JointVector> line;
  return mp_.followLine(q_put, X_back, line);
}

std::optional<PlaceSearch::Cand> PlaceSearch::highCarry(const JointVector& q_from, const Pose& X_WO, const Pose& X_WT,
                                                        const HeldObject& h, double clearance, PlaceResult& res) {
  double top = -std::numeric_limits<double>::infinity();
  for (int id : world_.objectIds()) {
    const auto& o = world_.object(id);
    top = std::max(top, o.X_WO.translation().z() + 0.5 * o.shape.height_m);
  }
  if (!std::isfinite(top)) return std::nullopt;
  const double bottom_below_tcp = X_WT.translation().z() - (X_WO.translation().z() - 0.5 * h.object.shape.height_m);
  const double carry_z = top + clearance + bottom_below_tcp;
  Pose X_up = world_.tcpInWorld(q_from);
  if (carry_z <= X_up.translation().z() + 1e-3 && carry_z <= X_WT.translation().z() + 1e-3) return std::nullopt;
  CheckOptions all;  // every movable object counts
  ArmPath up;
  up.waypoints = {q_from};
  if (carry_z > X_up.translation().z() + 1e-3) {
    X_up.translation().z() = carry_z;
    LinearResult lin = mp_.planLinear(q_from, X_up, all);
    ++res.motion_planner_calls;
    if (lin.status != ArmPlanStatus::Solved || !lin.object_ids.empty()) return std::nullopt;
    up = lin.path;
  }
  Pose X_over = X_WT;
  X_over.translation().z() = std::max(carry_z, X_WT.translation().z());
  CheckOptions all_first = all;
  all_first.first_only = true;
  IkResult over = mp_.ik(X_over, up.waypoints.back(), all_first);
  if (over.status != IkStatus::Solved) return std::nullopt;
  LinearResult down = mp_.planLinear(over.q, X_WT, all);
  ++res.motion_planner_calls;
  if (down.status != ArmPlanStatus::Solved || !down.object_ids.empty()) return std::nullopt;
  if (!canBackOff(down.path.waypoints.back())) return std::nullopt;
  PlannerConfig cc = avoidConfig(saved_, std::max(request_.avoid_time_s, 0.005));
  cc.seed = saved_.seed + 4241ull;
  const ArmPlanResult across = mp_.planArmCounted(cc, up.waypoints.back(), over.q, all, res);
  if (across.status != ArmPlanStatus::Solved) return std::nullopt;
  Cand c;
  c.ok = true;
  c.arm = joinPaths({&up, &across.path});
  c.descent = down.path;
  c.X_WO = X_WO;
  c.length = c.arm.length() + c.descent.length();
  return c;
}

std::tuple<Pose, Pose, Pose> PlaceSearch::goalAt(double yaw) const {
  Pose X_WO = request_.X_WO_goal;
  X_WO.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * X_WO.linear();
  const Pose X_WT = X_WO * held_.X_TO.inverse();
  Pose X_WP = X_WT;
  if (request_.include_descent) X_WP.translation().z() += request_.descent_m;
  return std::make_tuple(X_WO, X_WT, X_WP);
}

PlaceSearch::PrePlace PlaceSearch::prePlace(const Pose& X_WT, const Pose& X_WP, const CheckOptions& ik_check,
                                            bool descent_free) {
  const RobotModel& robot = world_.robot();
  PrePlace out;
  std::vector<JointVector> seeds = {q0_};
  if (jointDistance(robot, q0_, robot.home()) > 1e-6) seeds.push_back(robot.home());
  for (const JointVector& seed : seeds) {
    IkResult pre = mp_.ik(X_WP, seed, ik_check);
    if (pre.status != IkStatus::Solved) {
      out.status = pre.rejected_by_filter > 0 ? ArmPlanStatus::GoalInCollision : ArmPlanStatus::NoIk;
      continue;
    }
    ArmPath descent;
    std::vector<int> descent_blockers;
    if (request_.include_descent) {
      LinearResult lin = mp_.planLinear(pre.q, X_WT, objects_);
      ++result_.motion_planner_calls;
      if (lin.status != ArmPlanStatus::Solved || (descent_free && !lin.object_ids.empty())) {
        out.status = lin.status == ArmPlanStatus::Solved ? ArmPlanStatus::GoalInCollision : lin.status;
        continue;
      }
      descent = lin.path;
      descent_blockers = lin.object_ids;
    }
    if (!canBackOff(descent.waypoints.empty() ? pre.q : descent.waypoints.back())) {
      out.status = ArmPlanStatus::NoIk;
      continue;
    }
    out.status = ArmPlanStatus::Solved;
    out.q = pre.q;
    out.descent = std::move(descent);
    out.descent_blockers = std::move(descent_blockers);
    break;
  }
  return out;
}

PlaceSearch::Cand PlaceSearch::freePutDown(const std::vector<double>& yaws, std::vector<ArmPlanStatus>& failures) {
  Cand best;
  int planned_yaws = 0;
  for (size_t yi = 0; yi < yaws.size() && !best.ok; ++yi) {
    const auto [X_WO, X_WT, X_WP] = goalAt(yaws[yi]);
    const PrePlace pp = prePlace(X_WT, X_WP, objects_, true);
    if (pp.status != ArmPlanStatus::Solved) {
      failures.push_back(pp.status);
      continue;
    }
    const ArmPath& descent = pp.descent;
    if (!lift_blockers_.empty()) {
      failures.push_back(ArmPlanStatus::Blocked);
      continue;
    }
    if (planned_yaws >= std::max(1, request_.max_planned_yaws)) continue;
    ++planned_yaws;
    // Around the objects: direct connection and the ready pose first (planArm), then sampling
    // with the avoid budget.
    PlannerConfig c = avoidConfig(saved_, std::max(request_.avoid_time_s, 0.005));
    c.seed = saved_.seed + 31337ull + 7919ull * yi;
    const ArmPlanResult pr = planFromLift(c, pp.q, objects_);
    if (pr.status == ArmPlanStatus::Solved) {
      best.ok = true;
      best.blockers.clear();
      best.arm = pr.path;
      best.descent = descent;
      best.X_WO = X_WO;
      best.length = pr.path.length() + descent.length();
      break;
    }
    if (request_.high_carry) {
      std::optional<Cand> hc = highCarry(q0_, X_WO, X_WT, held_, request_.carry_clearance_m, result_);
      if (hc) {
        best = *hc;
        break;
      }
    }
    failures.push_back(ArmPlanStatus::Timeout);
  }
  return best;
}

PlaceSearch::Cand PlaceSearch::blockedPutDown(const std::vector<double>& yaws, std::vector<ArmPlanStatus>& failures) {
  Cand best;
  for (size_t yi = 0; yi < yaws.size(); ++yi) {
    const auto [X_WO, X_WT, X_WP] = goalAt(yaws[yi]);
    const PrePlace pp = prePlace(X_WT, X_WP, fixed_, false);
    if (pp.status != ArmPlanStatus::Solved) continue;
    const std::vector<int>& descent_blockers = pp.descent_blockers;
    const ArmPath& descent = pp.descent;
    PlannerConfig c = saved_;
    c.seed = saved_.seed + 7919ull * yi;
    const ArmPlanResult pr = planFromLift(c, pp.q, fixed_);
    if (pr.status != ArmPlanStatus::Solved) {
      failures.push_back(pr.status);
      continue;
    }
    const PathCheckReport rep = world_.checkPath(pr.path.waypoints, objects_, saved_.max_step_m);
    best.ok = true;
    // Empty when free after all with the goal IK chose here (pass 1's goal differed): then used as free.
    best.blockers = unite(unite(rep.object_ids, descent_blockers), lift_blockers_);
    best.arm = pr.path;
    best.descent = descent;
    best.X_WO = X_WO;
    best.length = pr.path.length() + descent.length();
    break;
  }
  return best;
}

PlaceResult MotionPlanner::place(const PlaceRequest& request) {
  const auto t0 = Clock::now();
  PlaceResult result;
  const RobotModel& robot = world_.robot();
  if (!world_.heldObject()) throw Error("place: nothing is held (attach an object first)");
  const HeldObject held = *world_.heldObject();
  const JointVector start = request.start ? *request.start : robot.home();
  if (start.size() != robot.armDof())
    throw Error("place: start has " + std::to_string(start.size()) + " values, the arm " + std::to_string(robot.armDof()));
  CheckOptions fixed;
  fixed.movable_objects = false;
  fixed.first_only = true;
  CheckOptions objects;
  if (!world_.isFree(start, fixed)) {
    result.status = ArmPlanStatus::StartInCollision;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  ArmPath lift;
  JointVector q0 = start;
  std::vector<int> lift_blockers;
  if (request.lift_m > 0.0) {
    Pose X = world_.tcpInWorld(start);
    X.translation().z() += request.lift_m;
    LinearResult lin = planLinear(start, X, objects);
    ++result.motion_planner_calls;
    if (lin.status != ArmPlanStatus::Solved) {
      result.status = lin.status == ArmPlanStatus::GoalInCollision ? ArmPlanStatus::StartInCollision : lin.status;
      result.planning_time_s = secondsSince(t0);
      return result;
    }
    lift = lin.path;
    lift_blockers = lin.object_ids;
    q0 = lift.waypoints.back();
  }
  PlaceSearch search(*this, request, held, q0, lift_blockers, result);
  std::vector<ArmPlanStatus> failures;
  const std::vector<double> yaws = placeYawsFor(request, held, world_.armBaseInWorld());
  PlaceSearch::Cand best = search.freePutDown(yaws, failures);
  if (!best.ok) best = search.blockedPutDown(yaws, failures);
  if (!best.ok) {
    result.status = aggregate(failures);
  } else {
    result.status = best.blockers.empty() ? ArmPlanStatus::Solved : ArmPlanStatus::Blocked;
    result.blocking_ids = best.blockers;
    result.X_WO = best.X_WO;
    result.lift_path = lift;
    result.arm_path = best.arm;
    result.descent_path = best.descent;
  }
  result.planning_time_s = secondsSince(t0);
  return result;
}

BasePlanResult MotionPlanner::planBase(const BasePlanRequest& request) {
  const auto t0 = Clock::now();
  BasePlanResult result;
  const RobotModel& robot = world_.robot();
  const JointVector arm = request.arm.size() > 0 ? request.arm : robot.home();
  if (arm.size() != robot.armDof()) throw Error("planBase: arm has the wrong number of values");
  CheckOptions opts;
  opts.movable_objects = request.check_objects;
  if (!world_.baseFree(request.start, arm, opts)) {
    result.status = ArmPlanStatus::StartInCollision;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  if (!world_.baseFree(request.goal, arm, opts)) {
    result.status = ArmPlanStatus::GoalInCollision;
    result.planning_time_s = secondsSince(t0);
    return result;
  }
  Vec2 lo, hi;
  if (request.bounds) {
    lo = request.bounds->first;
    hi = request.bounds->second;
  } else {
    const auto& t = world_.table();
    lo = Vec2(-t.length_m / 2 - 1.5, -t.width_m / 2 - 1.5);
    hi = -lo;
  }
  const double step = 0.02;  // m (and rad) between checks along base motions
  std::int64_t checks = 0;
  auto baseFree = [&](const Pose2D& p) {
    ++checks;
    return world_.baseFree(p, arm, opts);
  };
  auto motionValid = [&](const Pose2D& a, const Pose2D& b) {
    const double d = std::hypot(b.x - a.x, b.y - a.y) + std::abs(wrapAngle(b.yaw - a.yaw));
    const int n = std::max(1, static_cast<int>(std::ceil(d / step)));
    for (int k = 1; k <= n; ++k)
      if (!baseFree(BaseMotionValidator::at(a, b, double(k) / n))) return false;
    return true;
  };
  if (motionValid(request.start, request.goal)) {
    result.status = ArmPlanStatus::Solved;
    result.path = {request.start, request.goal};
    result.planning_time_s = secondsSince(t0);
    result.validity_checks = checks;
    return result;
  }
  std::lock_guard<std::mutex> ompl_lock(omplMutex());
  const auto t_search = Clock::now();  // the wall-clock cap counts from when the search may run
  QuietOmpl quiet;
  seedOmpl(config_.seed);
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, lo.x());
  b.setLow(1, lo.y());
  b.setHigh(0, hi.x());
  b.setHigh(1, hi.y());
  space->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto toPose = [](const ob::State* s) {
    const auto* se = s->as<ob::SE2StateSpace::StateType>();
    return Pose2D{se->getX(), se->getY(), se->getYaw()};
  };
  si->setStateValidityChecker([&](const ob::State* s) {
    ++checks;
    return world_.baseFree(toPose(s), arm, opts);
  });
  si->setStateValidityCheckingResolution(step / space->getMaximumExtent());
  si->setMotionValidator(std::make_shared<BaseMotionValidator>(si, baseFree, step));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
  s->setXY(request.start.x, request.start.y);
  s->setYaw(request.start.yaw);
  g->setXY(request.goal.x, request.goal.y);
  g->setYaw(request.goal.yaw);
  // OMPL's SO(2) bounds are [-pi, pi) in practice (a yaw of exactly pi fails
  // satisfiesBounds): normalise both ends. A goal OMPL thinks invalid would make RRTConnect
  // wait for goal samples until the wall-clock cap instead of failing.
  space->enforceBounds(s.get());
  space->enforceBounds(g.get());
  if (!si->satisfiesBounds(g.get())) {
    result.status = ArmPlanStatus::GoalInCollision;
    result.planning_time_s = secondsSince(t0);
    result.validity_checks = checks;
    return result;
  }
  pdef->setStartAndGoalStates(s, g);
  ob::PlannerPtr planner = makePlanner(config_.planner, si, config_.range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  bool capped = false;
  if (planner->solve(workTermination(checks, workLimit(config_), wallDeadline(t_search, config_), capped)) !=
      ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = ArmPlanStatus::Timeout;
    result.planning_time_s = secondsSince(t0);
    result.validity_checks = checks;
    result.time_capped = capped;
    return result;
  }
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Pose2D> poses;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) poses.push_back(toPose(path->getState(i)));
  result.status = ArmPlanStatus::Solved;
  result.path = shortcut(poses, motionValid);  // with our own dense check
  result.planning_time_s = secondsSince(t0);
  result.validity_checks = checks;
  result.time_capped = capped;
  return result;
}

}  // namespace octoclear::motion
