#pragma once
// Internal: which ground actions apply in a state, and what they lead to. Actions are indexed
// by their first positive precondition fact, so a state only looks at the actions one of its
// true facts can enable.
#include <vector>

#include "ground_data.h"
#include "state_registry.h"

namespace octoclear::pddl {

/// Applicable actions and action application for one grounded task.
class SuccessorGenerator {
 public:
  /// Indexes the actions of `task` (kept by reference).
  explicit SuccessorGenerator(const GroundTaskData& task);
  /// Whether the state `s` satisfies `condition`.
  static bool holds(const GroundCondition& condition, const Word* s);
  /// Whether the goal holds in `s`.
  bool isGoal(const Word* s) const { return holds(task_.goal, s); }
  /// Whether action `a` applies in `s`.
  bool applicable(int a, const Word* s) const { return holds(task_.actions[a].pre, s); }
  /// The actions applicable in `s` (a state of `words` words), sorted by id, into `out`.
  void applicableActions(const Word* s, std::size_t words, std::vector<int>& out) const;
  /// Writes into `after` (a copy of `before`, or `before` itself) the effects of action `a`:
  /// conditional effects are decided on `before`, deletes apply before adds.
  void apply(int a, const Word* before, Word* after);

 private:
  const GroundTaskData& task_;
  std::vector<std::vector<int>> by_fact_;  // actions by their first positive precondition
  std::vector<int> always_;                // actions without a positive precondition
  std::vector<int> fire_;                  // scratch: conditional effects that fire
};

}  // namespace octoclear::pddl
