#include "octoclear/tamp/clearance_planner.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "loop/binders.h"
#include "loop/compaction.h"
#include "loop/loop_state.h"
#include "loop/ngr.h"
#include "loop/obstruction_learner.h"
#include "loop/put_down_policy.h"
#include "planned_states.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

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

using loop::Clock;
using loop::Outcome;
using loop::upper;

/// The location where the task plan puts down the object plan[i] picks; nullopt when it does not.
std::optional<std::string> putDownLocationAfter(const std::vector<GroundAction>& plan, std::size_t i);

/// One run of Algorithm 1: task plan, then each action bound by its binder (or a replan with
/// what was learned), round after round, until the goal holds or the run fails.
class Loop {
 public:
  Loop(const world_model::Scene& scene, const TampConfig& cfg, MotionInterface& motion, TaskPlanner& tp)
      : policy_(loop::putDownPolicyFor(cfg.method)),
        s_(scene, cfg, motion, *policy_),
        tp_(tp),
        learner_(s_),
        move_base_(s_),
        pick_up_(s_, learner_, move_base_),
        put_down_(s_) {}

  PlanResult run();

 private:
  /// Throws octoclear::Error on a bad config or target; the target's id.
  int checkInput() const;
  /// The world, the symbolic state and the result's header before the first round.
  void start(int target);
  /// One round: the task plan from the current symbolic state, its actions verified in turn.
  /// True when the run is over (goal, failure); false to replan.
  bool playRound(int round, const std::string& domain);
  /// Verifies plan[i] (the re-check of an obstacle first, before its base move or its pick).
  Outcome verify(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr);
  void exportRound(int round, const std::string& problem);
  /// The statistics that are counted from the finished plan.
  void finishStats();

  std::unique_ptr<loop::PutDownPolicy> policy_;
  loop::LoopState s_;
  TaskPlanner& tp_;
  loop::ObstructionLearner learner_;
  loop::MoveBaseBinder move_base_;
  loop::PickUpBinder pick_up_;
  loop::PutDownBinder put_down_;
};

int Loop::checkInput() const {
  const std::optional<int> target = s_.cfg.target_id ? s_.cfg.target_id : s_.scene.target_id;
  if (!target) throw Error("no target object: the scene has no target_id and none was given");
  if (!s_.scene.findObject(*target))
    throw Error("target object " + std::to_string(*target) + " is not in the scene");
  if (s_.cfg.grid_rows < 1 || s_.cfg.grid_cols < 1) throw Error("placement grid rows and cols must be >= 1");
  if (s_.cfg.max_motion_calls < 0)
    throw Error("max_motion_calls must be >= 0 (0 = unlimited), got " + std::to_string(s_.cfg.max_motion_calls));
  if (!(s_.cfg.time_budget_s >= 0)) throw Error("time_budget_s must be >= 0 seconds");
  if (s_.cfg.goal_region && (s_.cfg.goal_region->max_W.x() <= s_.cfg.goal_region->min_W.x() ||
                           s_.cfg.goal_region->max_W.y() <= s_.cfg.goal_region->min_W.y()))
    throw Error("goal region: max must exceed min in x and y");
  return *target;
}

void Loop::start(int target) {
  s_.goal.target_id = target;
  s_.goal.place_in_goal_region = s_.cfg.goal_region.has_value();
  s_.res.method = s_.cfg.method;
  s_.res.target_id = target;
  s_.res.seed = s_.cfg.seed;
  s_.res.motion_name = s_.motion.name();
  s_.home = s_.scene.robot.base;
  s_.world = initialWorldState(s_.scene, s_.motion);
  s_.res.initial = s_.world;
  s_.sym = SymbolicState::initial(s_.scene);
}

bool Loop::playRound(int round, const std::string& domain) {
  const auto t_tp = Clock::now();
  const std::string problem = generateProblem(s_.scene, s_.sym, s_.goal, "clearance-round" + std::to_string(round));
  exportRound(round, problem);
  const double tp_timeout = std::max(
      0.05, std::min(s_.cfg.task_planner_timeout_s, s_.cfg.time_budget_s - s_.cfg.time_budget_used_s - s_.elapsed()));
  const TaskPlan tp = tp_.solve(domain, problem, tp_timeout);
  s_.res.stats.task_planning_s += std::chrono::duration<double>(Clock::now() - t_tp).count();
  ++s_.res.stats.task_planner_calls;
  RoundRecord rr;
  rr.round = round;
  if (tp.status != TaskPlan::Status::Solved) {
    rr.outcome = std::string("task planner: ") + toString(tp.status);
    s_.res.rounds.push_back(rr);
    if (tp.status == TaskPlan::Status::Timeout && s_.timeUp()) {
      s_.res.time_capped = true;
      s_.fail(PlanStatus::Timeout, "the wall-clock safety cap (time_budget_s) was hit in the task planner");
    }
    else
      s_.fail(PlanStatus::TaskPlannerFailed, std::string("the task planner found no plan (") + toString(tp.status) +
                                              (tp.message.empty() ? "" : ": " + tp.message) + ")");
    return true;
  }
  rr.planned_actions = static_cast<int>(tp.steps.size());
  Outcome last = Outcome::Verified;
  for (std::size_t i = 0; i < tp.steps.size(); ++i) {
    if (s_.budgetSpent()) {
      s_.failBudget();
      rr.outcome = s_.res.reason;
      last = Outcome::Failed;
      break;
    }
    last = verify(tp.steps, i, round, rr);
    if (last != Outcome::Verified) break;
    ++rr.verified_actions;
  }
  if (last == Outcome::Verified) {
    if (s_.goalHolds()) {
      rr.outcome = "goal reached";
      s_.res.status = PlanStatus::Success;
      s_.res.reason = "goal reached";
    } else {
      rr.outcome = "plan ended before the goal";
      s_.fail(PlanStatus::TaskPlannerFailed, "the task plan ended without reaching the goal");
    }
  }
  s_.res.rounds.push_back(rr);
  return last != Outcome::Replan;
}

std::optional<std::string> putDownLocationAfter(const std::vector<GroundAction>& plan, std::size_t i) {
  for (std::size_t k = i + 1; k < plan.size(); ++k) {
    const std::string n = upper(plan[k].name);
    if ((n == "PUTDOWNGENERAL" || n == "PUTDOWNFORCLEARANCE") && !plan[k].args.empty() && !plan[i].args.empty() &&
        plan[k].args[0] == plan[i].args[0])
      return plan[k].args.back();
  }
  return std::nullopt;
}

Outcome Loop::verify(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr) {
  const std::string name = upper(plan[i].name);
  if (name == "MOVEBASE") {
    // A base move to pick an obstacle: first ask whether it still has to be moved, so that
    // no base move is made for a pick that is dropped.
    const auto& a = plan[i];
    if (a.args.size() == 3 && a.args[1].rfind("ROBOT_GP_", 0) == 0 && i + 1 < plan.size() &&
        upper(plan[i + 1].name) == "PICKUP" && !plan[i + 1].args.empty()) {
      const auto c = refs::objectId(plan[i + 1].args[0]);
      if (c && a.args[1] == refs::graspBase(*c)) {
        const Outcome o = learner_.recheckObstructions(*c, rr);
        if (o != Outcome::Verified) return o;
      }
    }
    return move_base_.bind(plan, i, round, rr);
  }
  if (name == "PICKUP") {
    if (const auto c = refs::objectId(plan[i].args.empty() ? std::string() : plan[i].args[0])) {
      const Outcome o = learner_.recheckObstructions(*c, rr);
      if (o != Outcome::Verified) return o;
    }
    return pick_up_.bind(plan[i], putDownLocationAfter(plan, i), round, rr);
  }
  if (name == "PUTDOWNGENERAL") return put_down_.bind(plan[i], false, round, rr);
  if (name == "PUTDOWNFORCLEARANCE") return put_down_.bind(plan[i], true, round, rr);
  throw Error("task plan: unknown action '" + plan[i].name + "'");
}

void Loop::exportRound(int round, const std::string& problem) {
  if (s_.cfg.export_pddl_dir.empty()) return;
  const std::filesystem::path dir(s_.cfg.export_pddl_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (round == 0) writeFileAtomic(dir / "domain.pddl", clearanceDomainText());
  char buf[32];
  std::snprintf(buf, sizeof buf, "problem_round%02d.pddl", round);
  writeFileAtomic(dir / buf, problem);
}

void Loop::finishStats() {
  // The target's path for pictures.
  if (s_.paths.count(s_.goal.target_id)) s_.res.target_path = loop::sweptOf(s_, s_.goal.target_id);
  if (s_.cfg.compact_base_moves) loop::compactBaseMoves(s_);

  std::map<int, int> downs;
  s_.res.stats.ngr_relaxed = 0;
  for (const auto& a : s_.res.actions)
    if (a.kind == ActionKind::PutDownGeneral || a.kind == ActionKind::PutDownForClearance) {
      ++downs[a.object_id];
      if (a.put_down_region == PutDownRegion::RelaxedToTargetNgr) ++s_.res.stats.ngr_relaxed;
    }
  for (const auto& [id, n] : downs) {
    if (id == s_.goal.target_id) continue;
    ++s_.res.stats.obstacles_moved;
    s_.res.stats.obstacle_moves += n;
    if (n >= 2) ++s_.res.stats.moved_twice_or_more;
  }
  s_.res.stats.replanning_rounds = std::max(0, static_cast<int>(s_.res.rounds.size()) - 1);
  s_.res.stats.motion_planner_calls = s_.motion.calls() - s_.calls0;
  s_.res.stats.actions = static_cast<int>(s_.res.actions.size());
  s_.res.stats.total_s = s_.elapsed();
}

PlanResult Loop::run() {
  s_.t0 = Clock::now();
  s_.calls0 = s_.motion.calls();
  start(checkInput());
  const std::string& domain = clearanceDomainText();
  for (int round = 0;; ++round) {
    if (s_.goalHolds()) {
      s_.res.status = PlanStatus::Success;
      s_.res.reason = "goal reached";
      break;
    }
    if (round > s_.cfg.max_replans) {
      s_.fail(PlanStatus::ReplanLimit, "gave up after " + std::to_string(s_.cfg.max_replans) + " replanning rounds");
      break;
    }
    if (s_.budgetSpent()) {
      s_.failBudget();
      break;
    }
    if (playRound(round, domain)) break;
  }
  finishStats();
  return std::move(s_.res);
}

}  // namespace

PlanResult planClearance(const world_model::Scene& scene, const TampConfig& config,
                         MotionInterface& motion, TaskPlanner& task_planner) {
  if (const loop::OwnPlanner own = loop::ownPlannerFor(config.method)) return own(scene, config, motion);
  Loop run(scene, config, motion, task_planner);
  PlanResult result = run.run();
  result.assumptions = motion.assumptions(plannedStates(result));
  return result;
}

}  // namespace octoclear::tamp
