#pragma once
// Internal: pairs of fluent facts that are never true together in a reachable state, by the
// h^2 fixpoint (Haslum & Geffner 2000).
#include <vector>

#include "ground_data.h"
#include "search_space.h"

namespace octoclear::pddl {

/// The h^2 mutex pairs of `task` from the initial facts `init`, over the ground actions
/// (negative preconditions ignored, conditional effects taken as possible adds: an
/// over-approximation of the reachable pairs, so every pair reported is a true mutex).
/// Row-major bit matrix of (facts + 63) / 64 words per row (bit q of row p set: p and q are
/// mutex); empty when the task is too large for the fixpoint to pay (more than 8000 facts or
/// ~5e7 pair updates per sweep) or `deadline` passes.
std::vector<Word> h2MutexPairs(const GroundTaskData& task, const std::vector<int>& init, Clock::time_point deadline);

}  // namespace octoclear::pddl
