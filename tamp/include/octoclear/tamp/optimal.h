#pragma once
/// The exact optimum of the clearance problem (`--method optimal`, docs/optimal.md): the
/// minimum number of objects that must be moved before the target can be grasped, with a
/// certificate. Two parts:
/// - the exact search (pure combinatorics, `solveMinimumClearance`) over a blocking graph: per
///   object, alternatives (a base pose, a grasp, the motion level's path with the movable
///   objects ignored), each with the set of objects its path passes;
/// - `planOptimal`, which builds that graph from the motion level, solves it, and executes the
///   optimum as a normal, validated plan (upper bound); the exhausted search is the lower bound.
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/optimal_report.h"

namespace octoclear::tamp {

/// The blocking graph: for every expanded object, its alternatives' blocker sets (object ids,
/// any order). An object the search meets without an entry is treated as needing nothing moved
/// (a relaxation: the bound stays a lower bound; such an object is marked `unknown` in the
/// solution so the caller can reject it).
struct BlockingGraph {
  int target_id = -1;
  std::map<int, std::vector<std::vector<int>>> alternatives;
};

/// One set of objects to move, in an order that works, with the alternative each one (and the
/// target) uses: `choice[o]` indexes BlockingGraph::alternatives[o] (-1 for an unknown object).
struct ClearanceSolution {
  std::vector<int> order;       ///< the objects to move, first picked first (the target not included)
  std::map<int, int> choice;    ///< object (and target) -> alternative index
  std::vector<int> unknown;     ///< objects of `order` without alternatives in the graph
  int size() const { return static_cast<int>(order.size()); }
};

/// Limits of the exact search.
struct ClearanceSearchConfig {
  long max_nodes = 2000000;     ///< search nodes over all depths; 0 = unlimited
  int max_accept_calls = 8;     ///< solutions offered to `accept` before the search gives up
};

/// What the exact search proved.
struct ClearanceSearchResult {
  /// No set smaller than this works (in the relaxation: objects moved are gone, put-downs ignored).
  int lower_bound = 0;
  bool exhausted = false;       ///< the search finished: lower_bound is the relaxation's minimum
  bool infeasible = false;      ///< no set at all works (the target cannot be reached)
  std::optional<ClearanceSolution> accepted;  ///< the first solution `accept` took
  int relaxed_minimum = -1;     ///< size of the smallest solution found (-1: none)
  long nodes = 0;
  int offered = 0;              ///< solutions offered to `accept`
  bool budget_hit = false;      ///< max_nodes or max_accept_calls ended the search
  int excluded = 0;             ///< solutions `exclude` proved infeasible (never offered to `accept`)
  /// Every solution of the relaxation's minimum size was excluded and that depth was searched
  /// to the end: lower_bound is that size + 1.
  bool raised_by_exclusion = false;
};

/// The minimum |R| such that the target has an alternative with every blocker in R and the
/// members of R can be ordered so that each has an alternative whose blockers all come before
/// it (objects outside R never move; the target is never in R). Iterative deepening from the
/// cheapest target alternative, branch and bound with an admissible bound (the largest number
/// of new objects some open object needs at least), alternatives that are supersets of another
/// pruned. Solutions are offered in order of size to `accept` (the certificate plan); a rejected
/// one lets the search go on (same size first, then larger). Null `accept` takes the first.
ClearanceSearchResult solveMinimumClearance(const BlockingGraph& graph, const ClearanceSearchConfig& config,
                                            const std::function<bool(const ClearanceSolution&)>& accept = {});

/// The same, with `exclude`, asked for each solution `accept` rejects (without `accept`: before
/// taking it): true when the set is proven infeasible in a stronger model than the graph's
/// (planOptimal: one of its objects has no put-down). When every solution of the relaxation's minimum
/// size L is excluded and that depth was searched to the end, no set of size L works (each one
/// is such a solution: at the minimum size, a member no other member or the target needs could
/// be left out), so the lower bound is L + 1. It is never raised further: a set of size L + 1
/// may be a solution plus an object nobody's path passes (one whose removal frees a put-down),
/// which the search does not enumerate.
ClearanceSearchResult solveMinimumClearance(const BlockingGraph& graph, const ClearanceSearchConfig& config,
                                            const std::function<bool(const ClearanceSolution&)>& accept,
                                            const std::function<bool(const ClearanceSolution&)>& exclude);

/// Limits of planOptimal beyond TampConfig (its max_motion_calls and time_budget_s bound the whole run).
struct OptimalConfig {
  ClearanceSearchConfig search;
  /// false (the loop's bases): an object is picked from the first base pose of
  /// graspBaseCandidates from which some grasp has a path (the loop moves on only when the
  /// object is out of reach). true: every base pose of that list is an alternative (a lower
  /// bound for driving around too, and more motion calls).
  bool all_grasp_bases = false;
  int max_put_down_attempts = 48;  ///< put-down candidates tried per obstacle
  /// Further attempts of one optimal set's certificate plan when a put-down of it blocked every
  /// put-down of a later object (the retry keeps those spots free).
  int max_certificate_retries = 2;
  /// Put-downs of one set's certificate attempts that may fail (each waits for other members
  /// of the set or keeps a spot free) before the set is given up.
  int max_failed_put_downs = 2;
  /// When no optimal set has a certificate plan: rounds that grow the first one by the objects
  /// that blocked its put-downs and try again (an upper bound, reported as bounded).
  int max_grown_sets = 3;
  /// Also ask, per object and base, with only a few objects standing (the target and a set
  /// grown greedily from the objects the paths pass), the motion level planning around them:
  /// paths that pass fewer objects than one planned with the movables ignored (what the loop's
  /// re-checks find). A stronger model: a lower bound closer to what any plan can do.
  bool shrink_blocker_sets = true;
  /// Put-downs in the lower bound: a set is excluded when one of its objects has no put-down
  /// spot (the placement grid at every level, outside a path of the target the set clears)
  /// with a free place path in the world where only the objects outside the set stand
  /// (docs/optimal.md, "Put-downs in the lower bound").
  bool put_down_exclusion = true;
  int max_excluded_sets = 24;       ///< sets that may be excluded per run (each check is motion calls)
  int max_exclusion_spots = 1500;   ///< spots asked per object and hold; more left: not excluded
  /// Motion calls one set's check may make; when spent before every spot was asked, the set
  /// is not excluded.
  int max_exclusion_calls = 150;
  /// Excluded sets grown by the objects that blocked the put-down (upper bound), besides the
  /// first set whose certificate plan failed.
  int max_grown_excluded = 3;
  /// Also plan the scene with the loop (ngr, the same seed and settings): its validated plan is
  /// the upper bound when it moves fewer objects than the certificate, and when it moves fewer
  /// than the lower bound (paths outside the model) the optimum is not proven.
  bool loop_plan = true;
  /// The loop's validated plan's paths are alternatives of the model too: each object's first
  /// pick (its path, base and grasp), with the objects that path passes in the initial world.
  /// Every plan's moved set, ordered by first pick, is a solution of the relaxation with its own
  /// paths, so the lower bound never exceeds the loop's count (docs/optimal.md).
  bool loop_paths_in_model = true;
  /// In the certificate plan, an object without a put-down outside the paths still to be used
  /// (and none blocked by objects of the set alone) is put down for now outside the paths of
  /// the other objects still to be moved, and again outside the target's path once they are
  /// all moved: the same objects, one more move (the optimum counts objects).
  bool relay_put_downs = true;
  /// With loop_plan: the result of planClearance with Method::Ngr on the same scene, seed,
  /// settings and motion level (max_motion_calls and time budget as this run's; `bench` plans
  /// ngr anyway), taken as the loop's plan instead of planning it again; its motion calls and
  /// time count against this run's budget as if planned here. Null: planned here.
  const PlanResult* loop_result = nullptr;
};

/// `--method optimal`: builds the blocking graph from `motion` (every grasp candidate on the
/// object, from each grasp base pose, the movable objects ignored, the target kept fixed for the
/// others), solves it exactly and executes the optimum as a plan held to the validator's rules.
/// PlanResult::optimum holds the bounds. Throws octoclear::Error on bad input, as planClearance.
PlanResult planOptimal(const world_model::Scene& scene, const TampConfig& config, MotionInterface& motion,
                       const OptimalConfig& optimal = {});

}  // namespace octoclear::tamp
