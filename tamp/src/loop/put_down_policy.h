#pragma once
// How a method puts obstacles down (private to tamp/src). Everything else in the loop is
// shared, so a comparison of methods measures only this. The loop asks the policy instead of
// branching on the method; putDownPolicyFor() is the registry of the methods.
#include <memory>
#include <optional>
#include <string>

#include "loop/loop_state.h"

namespace octoclear::tamp::loop {

/// One method's put-down behaviour, and what the loop learns and keeps for it.
class PutDownPolicy {
 public:
  virtual ~PutDownPolicy() = default;
  /// The method this policy implements.
  virtual Method method() const = 0;
  /// True when obstacle(b) and isClearanceLocation(loc, b, x) are learned with every
  /// obstructs(b, traj, x) (false: only obstructs facts, plain PutDownGeneral put-downs).
  virtual bool learnsObstacleFacts() const = 0;
  /// True when the paths to newly learned obstacles are planned at once (movables ignored),
  /// so that they make up NGR_obstacles and their own blockers are learned in the same round
  /// (TampConfig::probe_obstacle_paths switches it off).
  virtual bool probesObstaclePaths() const = 0;
  /// True when an obstacle cleared once stays where it was put: paths that would need it
  /// moved again, and the re-checks, are planned around it.
  virtual bool keepsClearedObstaclesStanding() const = 0;
  /// True when put-down spots are tried in a random (seeded) order instead of the paper's
  /// priority (workspace farthest first, then base moves nearest first).
  virtual bool randomOrder() const = 0;
  /// The region a put-down of object `id` at location `loc` must avoid; nullopt: none.
  virtual std::optional<SweptRegion> region(LoopState& s, int id, const std::string& loc) const = 0;
  /// True when, with no spot outside region(), the target's part of the NGR may admit one
  /// instead (TampConfig::relax_ngr_when_full switches it off).
  virtual bool relaxesToTargetNgr() const = 0;
  /// What the put-down spots are called in reasons: "clearance" or "placement".
  virtual const char* locationKind() const = 0;
  /// The region region() builds, as a put-down records it.
  virtual PutDownRegion regionKind() const = 0;
};

/// The put-down policy of a method (the registry of the methods: one entry per Method).
std::unique_ptr<PutDownPolicy> putDownPolicyFor(Method m);

/// A method that plans without the clearance loop, by a planner of its own (Method::Optimal:
/// planOptimal). planClearance calls it instead of the loop.
using OwnPlanner = PlanResult (*)(const world_model::Scene& scene, const TampConfig& config,
                                  MotionInterface& motion);
/// The own planner of a method (the registry's second half); nullptr for the methods the loop
/// plans with putDownPolicyFor(m).
OwnPlanner ownPlannerFor(Method m);

}  // namespace octoclear::tamp::loop
