#pragma once
/// The grounded (propositional) task: built once per domain + objects + initial state by
/// relaxed reachability, then searched many times. The TAMP loop changes the initial state
/// between solves; GroundedTask::solve(init, config) reuses the grounding whenever the new
/// initial state keeps the static facts and stays inside the facts the grounding reached, and
/// grounds again otherwise (reported in SearchStats::regrounded).
///
/// Grounding: predicates that no action changes are static and compiled away (evaluated on
/// the initial state); action parameters are bound by a semi-naive fixpoint over the
/// relaxed-reachable facts; quantifiers are expanded over the typed objects; preconditions
/// and effect conditions are put into negation normal form and then into DNF, one ground
/// action copy per disjunct (all copies print as the same plan step).
#include <memory>
#include <string>
#include <vector>

#include "octoclear/pddl/planner.h"
#include "octoclear/pddl/task.h"

namespace octoclear::pddl {

/// Facts that must be true (`pos`) and false (`neg`); fluent fact ids.
struct GroundCondition {
  std::vector<int> pos;
  std::vector<int> neg;
};

/// A conditional effect: when `condition` holds in the state before the action, `add` and
/// `del` apply.
struct GroundEffect {
  GroundCondition condition;
  std::vector<int> add;
  std::vector<int> del;
};

/// A ground action: the schema name and objects (as printed in plans), its precondition (one
/// DNF disjunct) and effects. Deletes are applied before adds.
struct GroundAction {
  std::string name;
  std::vector<std::string> args;
  GroundCondition pre;
  std::vector<int> add;
  std::vector<int> del;
  std::vector<GroundEffect> conditional;
};

/// Options of grounding.
struct GroundingOptions {
  /// Predicates whose initial facts the caller will change between solves (e.g. geometric
  /// relations recomputed by the TAMP loop). They are kept as fluents even when no action
  /// changes them, and grounding assumes any of their facts may hold initially, so that
  /// GroundedTask::solve(init, ...) never re-grounds for changes of them.
  std::vector<std::string> varying_predicates;
};

/// Everything the search needs, shared read-only between solves.
struct GroundTaskData;

/// A grounded task. Copyable (copies share the immutable grounding).
class GroundedTask {
 public:
  /// Grounds `problem` (its objects and initial state). Throws octoclear::Error on bad input.
  GroundedTask(const Domain& domain, const Problem& problem, const GroundingOptions& options = {});

  /// Number of fluent facts and ground actions.
  std::size_t numFacts() const;
  std::size_t numActions() const;
  /// The ground actions, indexed by action id.
  const std::vector<GroundAction>& actions() const;
  /// "(pred a b)" of fluent fact `id`.
  std::string factName(int id) const;
  /// Fluent fact id of a ground atom, or -1 when it is static or was never reached.
  int findFact(const Atom& atom) const;
  /// Whether `init` (ground atoms) can be solved without grounding again.
  bool covers(const std::vector<Atom>& init) const;

  /// Searches from the problem's initial state.
  SolveResult solve(const SearchConfig& config) const;
  /// Searches from another initial state (ground atoms, closed world), with the problem's
  /// goal. Grounds again (and keeps the new grounding) when covers(init) is false.
  /// Throws octoclear::Error when an atom names an unknown predicate or object.
  SolveResult solve(const std::vector<Atom>& init, const SearchConfig& config);

  /// The grounding itself (read-only).
  const GroundTaskData& data() const { return *data_; }

 private:
  std::shared_ptr<const Domain> domain_;
  std::shared_ptr<const Problem> problem_;
  GroundingOptions options_;
  std::shared_ptr<const GroundTaskData> data_;
};

}  // namespace octoclear::pddl
