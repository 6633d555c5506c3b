#pragma once
// Internal: the complete greedy or weighted best-first search on hFF over a shared
// SearchSpace.
#include "ff_heuristic.h"
#include "search_space.h"

namespace octoclear::pddl {

/// Best-first search on hFF from `root`: greedy (weight 0: key h) or, as FF's complete
/// fallback, weighted (key g + weight * h). Ties: smaller h, then insertion order. Dead ends
/// are pruned. Returns a goal state, or -1 with `result.status` Unsolvable (the reachable
/// space is exhausted), Timeout or OutOfMemory.
int bestFirstSearch(SearchSpace& space, FfHeuristic& heuristic, int root, int weight, SolveResult& result);

}  // namespace octoclear::pddl
