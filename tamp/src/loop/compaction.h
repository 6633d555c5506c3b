#pragma once
// Base-move compaction after the loop (private to tamp/src): consecutive MOVEBASE actions of
// the verified plan folded into one, moves that end where they start dropped.
#include "loop/loop_state.h"

namespace octoclear::tamp::loop {

/// Folds each run of consecutive MOVEBASE actions of s.res.actions into one (from the first's
/// start to the last's goal; a direct base path when it is shorter and passes the validator's
/// check) and drops moves that end where they start; counted in stats.base_moves_merged.
void compactBaseMoves(LoopState& s);

}  // namespace octoclear::tamp::loop
