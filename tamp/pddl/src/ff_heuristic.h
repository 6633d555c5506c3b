#pragma once
// Internal: FF's relaxed-plan heuristic (Hoffmann & Nebel 2001) and h^max on one relaxed
// planning graph. Negative preconditions and conditions become "not p" facts that delete
// effects achieve, as FF compiles them. The graph uses counters per operator (16 bits when
// every precondition list is that short) and no per-operator reset beyond them.
#include <cstdint>
#include <limits>
#include <vector>

#include "ground_data.h"
#include "state_registry.h"

namespace octoclear::pddl {

/// The heuristic value of a dead end (some goal fact unreachable in the relaxation).
constexpr int kInfinity = std::numeric_limits<int>::max() / 4;

/// Relaxed operator: one per action (its unconditional effects) and one per conditional effect.
struct RelaxedOp {
  std::vector<int> pre;  ///< relaxed fact ids
  std::vector<int> eff;  ///< relaxed fact ids added
  std::vector<int> del;  ///< fluent facts deleted (for added-goal deletion)
  int action;            ///< the ground action
};

/// hFF with helpful actions, and h^max, for one grounded task. Not thread-safe: it keeps the
/// last graph and its scratch arrays.
class FfHeuristic {
 public:
  /// `ff_marking`: FF's extraction (facts added by a chosen action count as true at that
  /// layer and the one below); false: every subgoal gets its own achiever (more informed on
  /// some domains, e.g. depots, used by the complete fallback search).
  FfHeuristic(const GroundTaskData& task, bool ff_marking);

  /// Restricts the goal to the fluent facts `g` (a goal-agenda entry); an empty vector
  /// restores the task's goal.
  void setGoal(const std::vector<int>& g) { goal_ = g.empty() ? full_goal_ : g; }

  /// Added-goal deletion (FF): the next hff() returns kInfinity when its relaxed plan deletes
  /// one of the facts `f` (the goals the last action has just achieved). Cleared by every hff().
  void protectFacts(const std::vector<int>& f);

  /// hFF of state `s` (kInfinity on a dead end); fills `helpful` (sorted action ids: the
  /// applicable actions adding a layer-1 subgoal of the relaxed plan) when non-null.
  int hff(const Word* s, std::vector<int>* helpful);

  /// h^max of state `s`: the largest layer of a goal fact (kInfinity on a dead end).
  int hmax(const Word* s);

 private:
  const GroundTaskData& t_;
  int nf_ = 0, nrf_ = 0;
  std::vector<int> neg_of_, neg_facts_, goal_, full_goal_, no_pre_, protect_;
  int pstamp_ = 0;
  bool any_protected_ = false;
  std::vector<RelaxedOp> ops_;
  std::vector<std::vector<int>> pre_of_, adders_, buckets_;
  std::vector<int> layer_, achiever_, cur_, next_, fired_, g1_;
  std::vector<std::uint16_t> counter16_;
  std::vector<int> counter32_, pre_begin_, pre_flat_;
  bool small_counters_ = true;
  std::vector<int> marked_, used_, helpful_mark_, tstamp_, tstep_;
  std::vector<int> pre_count_, eff_begin_, eff_flat_, pre_of_begin_, pre_of_flat_;
  std::vector<int> pre_of_single_;  // beside pre_of_flat_: the operator's only effect, or -1
  std::vector<int> op_action_;      // ops_[o].action, flat
  int stamp_ = 0, hstamp_ = 0;
  int mark_mode_;  // 1: FF's extraction; 0: one achiever per subgoal

  void compileNegations();
  void buildOperators();
  void buildIndexes();
  // Builds the relaxed planning graph from `s` until the goal is reached. Returns false on a
  // dead end (some goal fact unreachable).
  bool graph(const Word* s);
  template <typename C>
  bool graphWith(const Word* s, std::vector<C>& counters);
  int extractRelaxedPlan(bool check_deletes);
  void helpfulActions(std::vector<int>& helpful);
  int opLevel(int o) const;
  void levelAndDifficulty(int o, int& level, int& diff) const;
  int difficulty(int o) const;
};

}  // namespace octoclear::pddl
