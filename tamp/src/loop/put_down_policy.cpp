#include "loop/put_down_policy.h"

#include "loop/ngr.h"
#include "octoclear/tamp/optimal.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp::loop {
namespace {

/// The paper's: clearance locations outside the full NGR (the target's part and that of
/// every known obstacle still to be moved), obstacle paths probed at once, cleared obstacles
/// left standing.
class NgrPolicy final : public PutDownPolicy {
 public:
  Method method() const override { return Method::Ngr; }
  bool learnsObstacleFacts() const override { return true; }
  bool probesObstaclePaths() const override { return true; }
  bool keepsClearedObstaclesStanding() const override { return true; }
  bool randomOrder() const override { return false; }
  std::optional<SweptRegion> region(LoopState& s, int id, const std::string&) const override {
    return fullNgr(s, id);
  }
  bool relaxesToTargetNgr() const override { return true; }
  const char* locationKind() const override { return "clearance"; }
  PutDownRegion regionKind() const override { return PutDownRegion::FullNgr; }
};

/// Srivastava et al. (ICRA 2014): a plain put-down at a random free placement location; the
/// loop learns obstructs facts but no obstacle facts.
class SrivastavaPolicy final : public PutDownPolicy {
 public:
  Method method() const override { return Method::Srivastava; }
  bool learnsObstacleFacts() const override { return false; }
  bool probesObstaclePaths() const override { return false; }
  bool keepsClearedObstaclesStanding() const override { return false; }
  bool randomOrder() const override { return true; }
  std::optional<SweptRegion> region(LoopState&, int, const std::string&) const override { return std::nullopt; }
  bool relaxesToTargetNgr() const override { return false; }
  const char* locationKind() const override { return "placement"; }
  PutDownRegion regionKind() const override { return PutDownRegion::None; }
};

/// Dogar and Srinivasa (2012): the NGR is the target's part only (its swept path and its
/// volume); nothing is known about the paths to the other obstacles.
class DogarPolicy final : public PutDownPolicy {
 public:
  Method method() const override { return Method::Dogar; }
  bool learnsObstacleFacts() const override { return true; }
  bool probesObstaclePaths() const override { return false; }
  bool keepsClearedObstaclesStanding() const override { return false; }
  bool randomOrder() const override { return false; }
  std::optional<SweptRegion> region(LoopState& s, int, const std::string&) const override { return targetNgr(s); }
  bool relaxesToTargetNgr() const override { return false; }
  const char* locationKind() const override { return "clearance"; }
  PutDownRegion regionKind() const override { return PutDownRegion::TargetNgr; }
};

/// Dogar's NGR plus the path and volume of the obstacle the put-down clears for (the one
/// waiting for it), so that an obstacle cleared for another is not put straight back onto
/// that one's path.
class DogarWaitingPolicy final : public PutDownPolicy {
 public:
  Method method() const override { return Method::DogarWaiting; }
  bool learnsObstacleFacts() const override { return true; }
  bool probesObstaclePaths() const override { return false; }
  bool keepsClearedObstaclesStanding() const override { return false; }
  bool randomOrder() const override { return false; }
  std::optional<SweptRegion> region(LoopState& s, int id, const std::string& loc) const override {
    return targetAndWaitingNgr(s, id, loc);
  }
  bool relaxesToTargetNgr() const override { return false; }
  const char* locationKind() const override { return "clearance"; }
  PutDownRegion regionKind() const override { return PutDownRegion::TargetAndWaitingNgr; }
};

}  // namespace

std::unique_ptr<PutDownPolicy> putDownPolicyFor(Method m) {
  switch (m) {
    case Method::Ngr: return std::make_unique<NgrPolicy>();
    case Method::Srivastava: return std::make_unique<SrivastavaPolicy>();
    case Method::Dogar: return std::make_unique<DogarPolicy>();
    case Method::DogarWaiting: return std::make_unique<DogarWaitingPolicy>();
    case Method::Optimal: break;  // not a put-down policy: ownPlannerFor(m) plans it
  }
  throw Error("no put-down policy for method " + std::to_string(static_cast<int>(m)));
}

OwnPlanner ownPlannerFor(Method m) {
  switch (m) {
    case Method::Optimal:
      return [](const world_model::Scene& scene, const TampConfig& config, MotionInterface& motion) {
        return planOptimal(scene, config, motion);
      };
    case Method::Ngr:
    case Method::Srivastava:
    case Method::Dogar:
    case Method::DogarWaiting: break;  // the loop plans them with putDownPolicyFor(m)
  }
  return nullptr;
}

}  // namespace octoclear::tamp::loop
