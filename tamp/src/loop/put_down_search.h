#pragma once
// Where an obstacle (or the target, into the goal region) is put down (private to tamp/src):
// candidate spots from the placement grid outside the region the method's policy names, in
// the policy's order, each asked of the motion level (a base move first when the spot needs
// one) until one passes the validator's rules.
#include <optional>
#include <string>

#include "loop/loop_state.h"

namespace octoclear::tamp::loop {

/// Why no put-down was found, when movable objects are to blame.
struct PutDownBlockers {
  /// The blockers of the tried spot with the fewest, each one an object that may be moved
  /// before `id` is picked; empty when no tried spot was blocked by such objects alone.
  std::vector<int> cheapest;
  bool free_spot = false;  ///< some spot on the table was free (the failure is reachability)
};

/// A put-down of object `id` (held) at location `loc`, reachable from the current base or,
/// with `allow_base_move`, after a base move; nullopt with `why` when none was found (and, in
/// `blockers` when given, the movable objects that block the cheapest spot). Records the
/// region and the candidates in s.res.put_downs.
std::optional<PendingPutDown> choosePutDown(LoopState& s, int id, const std::string& loc, bool allow_base_move,
                                            std::string& why, PutDownBlockers* blockers = nullptr);

}  // namespace octoclear::tamp::loop
