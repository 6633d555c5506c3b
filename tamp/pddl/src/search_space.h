#pragma once
// Internal: the search space every search of one solve shares: the registry of states, for
// each state the action and parent it was first reached by and its depth g, the successor
// generator, the counters (SearchStats) and the time and memory budgets. Hill-climbing, the
// best-first searches and A* of one solve all grow the same space, so a state keeps its id
// and its first parent from one stage to the next.
#include <chrono>
#include <vector>

#include "ground_data.h"
#include "state_registry.h"
#include "successor_generator.h"

namespace octoclear::pddl {

using Clock = std::chrono::steady_clock;

/// The states, parents, counters and budgets of one solve.
class SearchSpace {
 public:
  /// An empty space for `task` under the budgets of `config`, counted from `start`.
  SearchSpace(const GroundTaskData& task, const SearchConfig& config, Clock::time_point start);

  const GroundTaskData& task() const { return task_; }
  const SearchConfig& config() const { return config_; }
  Clock::time_point deadline() const { return deadline_; }
  SearchStats& stats() { return stats_; }
  SuccessorGenerator& successors() { return successors_; }

  /// Number of words of a state.
  std::size_t words() const { return registry_.words(); }
  /// Number of states stored.
  std::size_t size() const { return registry_.size(); }
  /// The bits of state `id`.
  const Word* state(int id) const { return registry_.get(id); }
  /// A fresh bitset (words() words) with exactly the facts `facts` true.
  std::vector<Word> makeState(const std::vector<int>& facts) const;
  /// Stores the initial state (facts `init`) as the root (no parent, g = 0); returns its id.
  int insertRoot(const std::vector<int>& init);
  /// The successor of state `sid` by action `a`; returns (id, whether it is new). A new
  /// state records `sid` as its parent and g(sid) + 1. Counts one generated state.
  std::pair<int, bool> successor(int sid, int a);

  /// Whether the goal holds in state `id`.
  bool isGoal(int id) const { return successors_.isGoal(state(id)); }
  /// The actions applicable in state `id`, sorted, into `out`.
  void applicableActions(int id, std::vector<int>& out) const {
    successors_.applicableActions(state(id), words(), out);
  }

  /// Depth of state `id`: the number of actions on its parent chain.
  int g(int id) const { return g_[id]; }
  /// Makes `parent` (by `action`) the parent of `child`, with g(parent) + 1 (A* reopening).
  void reparent(int child, int parent, int action);
  /// The actions from the root to `id` along the parent chain.
  std::vector<int> pathTo(int id) const;

  /// Bytes of the open list of the running search, counted against the memory budget.
  void setOpenListBytes(std::size_t bytes) { open_bytes_ = bytes; }
  /// Whether the time or memory budget ran out; if so sets `result`'s status and message.
  bool outOfBudget(SolveResult& result) const;

 private:
  const GroundTaskData& task_;
  const SearchConfig& config_;
  Clock::time_point deadline_;
  StateRegistry registry_;
  SuccessorGenerator successors_;
  SearchStats stats_;
  std::vector<int> parent_, via_, g_;
  std::vector<Word> scratch_;
  std::size_t open_bytes_ = 0;
};

}  // namespace octoclear::pddl
