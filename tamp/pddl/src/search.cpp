// The search of a grounded task: which stages run for each planner, and the plan they give.
//   ff:    goal agenda + enforced hill-climbing (FF's extraction), hill-climbing on the whole
//          goal with FF's extraction, then with one achiever per subgoal, then the complete
//          weighted best-first search f = g + 5 h; the first stage that reaches the goal wins
//   gbfs:  greedy best-first search on hFF
//   astar: A* on h^max or blind
// Every plan is shortened by action elimination. All stages share one SearchSpace.
#include "action_elimination.h"
#include "astar_search.h"
#include "best_first_search.h"
#include "enforced_hill_climbing.h"
#include "ff_heuristic.h"
#include "goal_agenda.h"
#include "octoclear/world_model/error.h"
#include "search_space.h"

namespace octoclear::pddl {
namespace {

bool stoppedByBudget(const SolveResult& r) {
  return r.status == SolveStatus::Timeout || r.status == SolveStatus::OutOfMemory;
}

class Search {
 public:
  Search(const GroundTaskData& t, const SearchConfig& c, Clock::time_point start)
      : space_(t, c, start), h_(t, true), hb_(t, false), ehc_(space_) {}

  SolveResult run(const std::vector<int>& init) {
    SolveResult r;
    const SearchConfig& c = space_.config();
    SearchStats& stats = space_.stats();
    const int root = space_.insertRoot(init);
    std::vector<int> helpful;
    const int h0 = h_.hff(space_.state(root), &helpful);
    ++stats.evaluated;
    stats.initial_h = h0 >= kInfinity ? -1 : h0;
    if (h0 >= kInfinity) {
      r.status = SolveStatus::Unsolvable;
      r.message = "the goal is not reachable even when delete effects are ignored";
      return finish(r);
    }
    std::vector<int> acts;
    bool solved = false;
    if (c.planner == "ff") {
      solved = hillClimbing(root, init, acts, r);
      if (stoppedByBudget(r)) return finish(r);
      stats.ehc_failed = !solved;
    }
    if (!solved) {
      const int goal_state = c.planner == "astar"
                                 ? astarSearch(space_, h_, root, c.astar_heuristic == "blind", r)
                                 : bestFirstSearch(space_, hb_, root, c.planner == "ff" ? 5 : 0, r);
      if (goal_state < 0) return finish(r);
      acts = space_.pathTo(goal_state);
    }
    acts = eliminateRedundantActions(space_, init, acts);
    for (int a : acts) {
      const auto& ga = space_.task().actions[a];
      if (ga.name == "__goal") continue;
      r.plan.push_back({ga.name, ga.args});
    }
    r.status = SolveStatus::Solved;
    return finish(r);
  }

 private:
  SearchSpace space_;
  FfHeuristic h_;   // FF's hFF, for hill-climbing and its helpful actions (and h^max for A*)
  FfHeuristic hb_;  // the variant for the complete best-first search
  EnforcedHillClimbing ehc_;

  // The hill-climbing stages of "ff": 1. through FF's goal agenda, with added-goal deletion;
  // 2. on the whole goal with FF's extraction; 3. with the per-subgoal-achiever extraction,
  // whose plateaus differ. True when one reached the goal (its actions in `acts`); false
  // when all got stuck or a budget ran out (then r.status says which).
  bool hillClimbing(int root, const std::vector<int>& init, std::vector<int>& acts, SolveResult& r) {
    const GroundTaskData& t = space_.task();
    const std::vector<std::vector<int>> agenda = goalAgenda(t, init, space_.deadline());
    if (agenda.size() > 1) {
      space_.stats().goal_agenda_entries = agenda.size();
      std::vector<int> goal_so_far, path;
      int cur = root;
      for (const auto& entry : agenda) {
        goal_so_far.insert(goal_so_far.end(), entry.begin(), entry.end());
        h_.setGoal(goal_so_far);
        cur = ehc_.climb(cur, h_, goal_so_far, true, path, r);
        if (cur < 0) break;
      }
      h_.setGoal({});
      if (stoppedByBudget(r)) return false;
      if (cur >= 0 && space_.isGoal(cur)) { acts = path; return true; }
    }
    for (int attempt = 0; attempt < 2; ++attempt) {
      FfHeuristic& heur = attempt == 0 ? h_ : hb_;
      std::vector<int> path;
      const int cur = ehc_.climb(root, heur, t.goal.pos, attempt == 0, path, r);
      if (stoppedByBudget(r)) return false;
      if (cur >= 0 && space_.isGoal(cur)) { acts = path; return true; }
    }
    return false;
  }

  SolveResult& finish(SolveResult& r) {
    r.stats = space_.stats();
    r.stats.grounded_actions = space_.task().actions.size();
    r.stats.grounded_facts = space_.task().fact_names.size();
    return r;
  }
};

}  // namespace

SolveResult searchGrounded(const GroundTaskData& task, const std::vector<int>& init, const SearchConfig& config,
                           Clock::time_point start) {
  if (config.planner != "ff" && config.planner != "gbfs" && config.planner != "astar")
    throw Error("unknown planner '" + config.planner + "' (expected ff, gbfs, astar or external)");
  if (config.planner == "astar" && config.astar_heuristic != "hmax" && config.astar_heuristic != "blind")
    throw Error("unknown A* heuristic '" + config.astar_heuristic + "' (expected hmax or blind)");
  const auto t0 = Clock::now();
  SolveResult r;
  if (task.goal_impossible) {
    r.status = SolveStatus::Unsolvable;
    r.message = "the goal is false in every reachable state (grounding)";
    r.stats.grounded_actions = task.actions.size();
    r.stats.grounded_facts = task.fact_names.size();
  } else {
    Search s(task, config, start);
    r = s.run(init);
  }
  r.stats.search_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace octoclear::pddl
