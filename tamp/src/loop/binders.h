#pragma once
// The binders of the clearance loop (private to tamp/src), one per action kind of the
// domain, in the spirit of MoveIt Task Constructor's stages: each takes one action of the
// task plan, generates its poses, asks the motion level, holds the answer to the validator's
// rules and, when it passes, binds the action (appends it to the plan, updates the world and
// the symbolic state). Otherwise it says why: replan (with what was learned) or fail.
#include <optional>
#include <string>
#include <vector>

#include "loop/loop_state.h"
#include "loop/obstruction_learner.h"

namespace octoclear::tamp::loop {

/// MOVEBASE: to an object's grasp base, or to the base of the put-down that follows (which
/// it chooses ahead and keeps in LoopState::pending).
class MoveBaseBinder {
 public:
  explicit MoveBaseBinder(LoopState& s) : s_(s) {}
  /// Binds plan[i] (a MOVEBASE); the actions after it tell which put-down it is for.
  Outcome bind(const std::vector<GroundAction>& plan, std::size_t i, int round, RoundRecord& rr);

 private:
  LoopState& s_;
};

/// PICKUP: reuses a stored path that has become free, else reaches; learns the blockers of a
/// blocked path, tries the next grasp base, breaks cycles, leaves ungraspable obstacles.
class PickUpBinder {
 public:
  PickUpBinder(LoopState& s, ObstructionLearner& learner, MoveBaseBinder& move_base)
      : s_(s), learner_(learner), move_base_(move_base) {}
  /// Binds a PICKUP (moving to the object's grasp base first when it changed). When the task
  /// plan puts the object down at `put_down_loc` afterwards, that put-down is planned first
  /// (probePutDown).
  Outcome bind(const GroundAction& a, const std::optional<std::string>& put_down_loc, int round, RoundRecord& rr);

 private:
  /// The pick path of `id` from the current base: a stored path that is free now, else a
  /// reach held to the validator's rules; moved_base when another grasp base was chosen.
  MotionResult pickPath(int id, bool& moved_base);
  /// Every path to obstacle `id` passes an object waiting for it: the objects it obstructs
  /// get paths that avoid it. False when there is no such cycle.
  bool breakCycle(const GroundAction& a, int id, const MotionResult& r, RoundRecord& rr);
  /// An obstacle that cannot be grasped stays: its facts go, the paths past it are planned again.
  void markUnmovable(const GroundAction& a, int id, const MotionResult& r, RoundRecord& rr);
  /// Ends the run: the target or an obstacle cannot be grasped, or the motion planner timed out.
  void failPick(const GroundAction& a, int id, const MotionResult& r);
  /// Plans the put-down of `id` at `loc` in the world the pick `r` will leave (kept in
  /// LoopState::pending for the put-down). nullopt when there is one; Replan when the spots
  /// are blocked by movable objects (learned as obstructs facts of `id`); Failed when there is
  /// none to be had (`id` is then not picked).
  std::optional<Outcome> probePutDown(const GroundAction& a, int id, const MotionResult& r, const std::string& loc,
                                      RoundRecord& rr);
  /// Appends the verified pick and applies it to the world and the symbolic state.
  Outcome apply(const GroundAction& a, int round, int id, const MotionResult& r);

  LoopState& s_;
  ObstructionLearner& learner_;
  MoveBaseBinder& move_base_;
};

/// PUTDOWNGENERAL / PUTDOWNFORCLEARANCE: the put-down chosen at the base move before it when
/// the world is unchanged, else one reachable from where the robot stands.
class PutDownBinder {
 public:
  explicit PutDownBinder(LoopState& s) : s_(s) {}
  /// Binds a put-down; `clearance` for PUTDOWNFORCLEARANCE.
  Outcome bind(const GroundAction& a, bool clearance, int round, RoundRecord& rr);

 private:
  LoopState& s_;
};

}  // namespace octoclear::tamp::loop
