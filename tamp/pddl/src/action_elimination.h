#pragma once
// Internal: plan shortening by action elimination (Nakhost & Mueller 2010).
#include <vector>

#include "search_space.h"

namespace octoclear::pddl {

/// Drops step i of `plan` (action ids from the facts `init`) together with the later steps
/// that become inapplicable without it, whenever the rest still reaches the goal; repeats
/// until no step can be dropped or the space's deadline passes.
std::vector<int> eliminateRedundantActions(SearchSpace& space, const std::vector<int>& init, std::vector<int> plan);

}  // namespace octoclear::pddl
