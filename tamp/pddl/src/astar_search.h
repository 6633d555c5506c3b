#pragma once
// Internal: A* over a shared SearchSpace, optimal for unit action costs with h^max.
#include "ff_heuristic.h"
#include "search_space.h"

namespace octoclear::pddl {

/// A* from `root` with unit action costs on h^max of `heuristic` (admissible), or on the
/// blind heuristic (0 at a goal, else 1) when `blind`. Returns a goal state on an optimal
/// path, or -1 with `result.status` Unsolvable, Timeout or OutOfMemory.
int astarSearch(SearchSpace& space, FfHeuristic& heuristic, int root, bool blind, SolveResult& result);

}  // namespace octoclear::pddl
