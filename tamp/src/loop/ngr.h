#pragma once
// The Negative Goal Region (paper 3.3): the swept volume of the arm's path to an object plus
// the object's volume, for the target (targetNgr) and, in the full NGR, for every known
// obstacle still to be moved (fullNgr). Put-down spots of obstacles avoid it.
#include <string>

#include "loop/loop_state.h"

namespace octoclear::tamp::loop {

/// The swept volume of the stored path to `id` plus its volume where the path was planned
/// (computed once per stored path).
const SweptRegion& sweptOf(LoopState& s, int id);
/// NGR_target: the target's swept path and volume (only its volume while no path is known).
SweptRegion targetNgr(LoopState& s);
/// The full NGR: NGR_target plus, for every known obstacle on the table other than
/// `exclude_id`, its swept path and volume (only its volume while its path is unknown), and the
/// spots whose objects blocked every put-down of an object still standing where it stood
/// (LoopState::put_down_blocked_spots).
SweptRegion fullNgr(LoopState& s, int exclude_id);
/// NGR_target plus the swept path and volume of every object `id` is put down at `loc` to
/// clear the way for (its isClearanceLocation facts), with the spots that blocked that object's
/// put-downs (LoopState::put_down_blocked_spots): the region of dogar-waiting, and the
/// relaxed region of ngr when no spot outside the full NGR is free or reachable.
SweptRegion targetAndWaitingNgr(LoopState& s, int id, const std::string& loc);

}  // namespace octoclear::tamp::loop
