#pragma once
/// The embedded planner: FF-style search (enforced hill-climbing with helpful actions on the
/// FF relaxed-plan heuristic, then a complete weighted best-first search when hill-climbing
/// gets stuck; plans are shortened by action elimination), A* for short plans on small
/// problems, and an adapter for external planners.
/// Expected outcomes (no plan, timeout, out of memory) are SolveStatus values, never
/// exceptions; bad input throws octoclear::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "octoclear/pddl/plan.h"
#include "octoclear/pddl/task.h"

namespace octoclear::pddl {

/// How to search. Every field has a default.
struct SearchConfig {
  /// "ff" (hill-climbing + helpful actions, then weighted best-first search), "gbfs" (only the
  /// complete greedy best-first search with hFF), "astar" (A*, see `astar_heuristic`), or "external"
  /// (runs `external_command`, see external_planner.h).
  std::string planner = "ff";
  double timeout_s = 60.0;            ///< wall-clock budget for grounding + search, seconds
  std::size_t memory_limit_mb = 2048; ///< budget for the search's state storage, MiB
  std::uint64_t seed = 0;             ///< reserved: the search makes no random choice
  std::string astar_heuristic = "hmax";  ///< for "astar": "hmax" (admissible) or "blind"
  /// For "ff": a hill-climbing run gives up when one breadth-first search for a better state
  /// expands this many states (0 = no limit). "ff" runs hill-climbing with FF's relaxed plan,
  /// then with the per-subgoal-achiever variant, then the complete best-first search
  /// (f = g + 5 h, FF's weights) from the initial state.
  std::size_t ehc_plateau_limit = 50000;
  /// For "external": command template with {domain} {problem} {plan} placeholders, e.g.
  /// "ff -o {domain} -f {problem}" or "fast-downward.py --plan-file {plan} {domain} {problem}
  /// --search 'lazy_greedy([ff()])'". Run through /bin/sh.
  std::string external_command;
  /// For "external": a directory for the temporary PDDL and plan files ("" = system temp).
  std::string external_work_dir;
};

/// Outcome of a solve.
enum class SolveStatus {
  Solved,       ///< a plan was found (and, for external planners, validated)
  Unsolvable,   ///< proven: the goal cannot be reached from the initial state
  Timeout,      ///< the time budget ran out
  OutOfMemory,  ///< the memory budget ran out
  Error,        ///< the external planner failed or returned an invalid plan; see message
};

/// Name of a status: "solved", "unsolvable", "timeout", "out-of-memory", "error".
const char* toString(SolveStatus status);

/// Counters and times of one solve.
struct SearchStats {
  std::uint64_t expanded = 0;         ///< states whose successors were generated
  std::uint64_t evaluated = 0;        ///< heuristic evaluations
  std::uint64_t generated = 0;        ///< successor states generated
  std::size_t grounded_actions = 0;   ///< ground actions after reachability
  std::size_t grounded_facts = 0;     ///< fluent ground facts after reachability
  double grounding_time_s = 0.0;      ///< 0 when a GroundedTask was reused
  double search_time_s = 0.0;
  double total_time_s = 0.0;
  bool ehc_failed = false;            ///< "ff": hill-climbing got stuck and GBFS took over
  bool regrounded = false;            ///< GroundedTask::solve had to ground again
  int initial_h = -1;                 ///< heuristic value of the initial state (-1 = dead end)
  /// "ff": entries of FF's goal agenda hill-climbing went through (0 = the goal was not split:
  /// no goal ordering found, or the goal is not a conjunction of facts)
  std::size_t goal_agenda_entries = 0;
};

/// Result of a solve: `plan` is set when status == Solved.
struct SolveResult {
  SolveStatus status = SolveStatus::Error;
  Plan plan;
  SearchStats stats;
  std::string message;  ///< human-readable detail (why unsolvable, what failed)
};

/// Grounds the task and searches. Throws octoclear::Error on bad input (unknown planner name,
/// missing external planner).
SolveResult solve(const Domain& domain, const Problem& problem, const SearchConfig& config);

}  // namespace octoclear::pddl
