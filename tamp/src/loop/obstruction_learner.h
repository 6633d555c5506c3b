#pragma once
// What the loop learns from the motion level and unlearns again (private to tamp/src): the
// obstructs facts of blocked paths (with obstacle and clearance facts when the method learns
// them), the paths to new obstacles probed at once, the re-checks before an obstacle is moved
// that drop the facts which no longer hold, and the paths planned again when they change.
#include <set>
#include <string>
#include <vector>

#include "loop/loop_state.h"

namespace octoclear::tamp::loop {

/// Learns, adds and drops obstruction facts of one run (in LoopState::sym).
class ObstructionLearner {
 public:
  explicit ObstructionLearner(LoopState& s) : s_(s) {}

  /// Learns the blockers of a blocked reach of `id` (addObstructs); when the policy probes
  /// obstacle paths, plans the path to each new obstacle at once and learns its blockers too.
  void learn(int id, const MotionResult& r, RoundRecord& rr);
  /// Before obstacle `c` is moved: for every object X that `c` was learned to obstruct, asks
  /// the motion level (a reach from the current world, `c` kept in place) whether X's path
  /// still needs `c` moved. Facts that no longer hold are dropped (recorded in rr.learned).
  /// Replan when `c` obstructs nothing any more, else Verified (go on with the plan).
  Outcome recheckObstructions(int c, RoundRecord& rr);
  /// How many objects would be moved for x alone to clear `ids`: those of them, and of what
  /// obstructs them in turn, that wait for nothing but x and this chain.
  std::size_t chainCost(const std::vector<int>& ids, int x) const;
  /// Drops obstacle(b) and b's clearance facts once b obstructs nothing.
  void forgetIfFree(int b, RoundRecord& rr);
  /// Adds obstructs(b, LARM_MP_obj, obj) for each blocker b, with obstacle(b) and
  /// isClearanceLocation(TABLE1_LOCb.., b, obj) unless the method learns no obstacles.
  void addObstructs(int obj, const std::vector<int>& blockers, RoundRecord& rr);
  /// Removes obstructs(b, ., x), recorded in rr.learned with `why`, and counts the drop.
  void dropObstructs(int b, int x, const std::string& why, RoundRecord& rr);
  /// Plans the paths to `ids` again (they changed: an obstacle on them has to stay) and learns
  /// their blockers, so that the NGR of the next put-downs keeps the new paths free.
  void reprobe(const std::set<int>& ids, RoundRecord& rr);

 private:
  /// A re-check's answer: x's path, what it touches in the real world, the world it was
  /// asked in, and whether it is the one with c moved (keep_c).
  struct RecheckAnswer {
    MotionResult r;
    PathCheck pc;
    WorldState w;
    bool keep_c = false;
  };
  /// The re-check of the facts obstructs(c, _, x) (recheckObstructions), after those of the
  /// obstacles x themselves (top down, each object once: `visiting`); false when the budget ran out.
  bool recheckFacts(int c, std::vector<std::string>& freed, std::set<int>& visiting, RoundRecord& rr);
  /// The re-check of obstructs(c, _, x) for one x; false when the budget ran out.
  bool recheckOne(int c, int x, std::vector<std::string>& freed, RoundRecord& rr);
  /// Asks for a path to x that leaves c standing and touches only `movers` (objects moved
  /// anyway); true when one was found (in `a`).
  bool askWithout(int c, int x, const std::set<int>& movers, const std::vector<int>& keep, RecheckAnswer& a);
  /// When the path found needs a longer chain of moves than c does, asks for one with c gone
  /// and those objects standing; the cheaper answer is kept in `a`.
  void preferCheaper(int c, int x, const std::set<int>& movers, const std::vector<int>& keep, RecheckAnswer& a);
  /// x is picked along a's path now: stores it, replaces x's blockers and says what was freed.
  void acceptPath(int c, int x, const RecheckAnswer& a, std::vector<std::string>& freed, RoundRecord& rr);

  LoopState& s_;
};

}  // namespace octoclear::tamp::loop
