#pragma once
// Internal: FF's goal agenda (Koehler & Hoffmann 2000), which splits a conjunctive goal into
// entries that hill-climbing reaches one after another.
#include <vector>

#include "ground_data.h"
#include "search_space.h"

namespace octoclear::pddl {

/// The goal agenda of `task` from the initial facts `init`. Goal A is ordered before goal B
/// when A is unreachable, with relaxed reachability, from the facts that may hold when B has
/// just been achieved (all but False(B) and the other goals) without deleting B; False(B) is
/// what every achiever of B leaves false (its deletes, the facts mutex with its adds, and
/// the facts mutex with its preconditions that it does not add; mutexes from
/// h2MutexPairs()). The entries are the layers of the ordering graph's condensation (goals
/// on one cycle share an entry), in order. Empty when the goal is not a conjunction of 2 to
/// 512 facts, nothing is ordered, the work guard (~1e8 operator visits) trips or `deadline`
/// passes.
std::vector<std::vector<int>> goalAgenda(const GroundTaskData& task, const std::vector<int>& init,
                                         Clock::time_point deadline);

}  // namespace octoclear::pddl
