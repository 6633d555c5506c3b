#pragma once
// Internal: FF's enforced hill-climbing (Hoffmann & Nebel 2001) with helpful actions and,
// optionally, added-goal deletion.
#include <vector>

#include "ff_heuristic.h"
#include "search_space.h"

namespace octoclear::pddl {

/// Enforced hill-climbing over a shared SearchSpace.
class EnforcedHillClimbing {
 public:
  explicit EnforcedHillClimbing(SearchSpace& space) : space_(space) {}

  /// Climbs from state `start` until `heuristic`'s current goal holds (h = 0), appending the
  /// actions to `path`. Each step is a breadth-first search over helpful successors for a
  /// state of smaller h; a step that finds none is repeated once over all applicable
  /// actions, and a step that expands config().ehc_plateau_limit states gives up. With
  /// `added_goal_deletion`, a successor whose relaxed plan deletes a fact of `goal_facts`
  /// that its last action has just achieved is dropped (FF). Returns the state reached, or
  /// -1 when stuck or when a budget ran out (then `result.status` says which).
  int climb(int start, FfHeuristic& heuristic, const std::vector<int>& goal_facts, bool added_goal_deletion,
            std::vector<int>& path, SolveResult& result);

 private:
  struct Node { int state; int parent; int action; };
  /// How a breadth-first step ended.
  enum class Step { Improved, Stuck, GaveUp };

  SearchSpace& space_;
  std::vector<int> visit_;  // visit_[state] == visit_stamp_: seen in the current step
  int visit_stamp_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::vector<int>> node_actions_;
  std::vector<int> added_;

  // One breadth-first step from `cur` (value `hcur`) whose root expands `root_actions`;
  // with `all_actions` every node expands all its applicable actions. On Improved, `found`
  // is the node reached and `found_helpful` its helpful actions (or all applicable ones).
  Step breadthFirstStep(int cur, int hcur, std::vector<int> root_actions, bool all_actions, FfHeuristic& heuristic,
                        const std::vector<int>& goal_facts, bool added_goal_deletion, int& found, int& hfound,
                        std::vector<int>& found_helpful, SolveResult& result);
  bool seen(int state);
  void mark(int state);
};

}  // namespace octoclear::pddl
