// The loop never binds a motion answer the validator would reject: motion levels that return
// answers breaking one of the validator's rules each (an IK residual at the grasp and at the
// put-down, grasps off the object, a contact segment along the whole path, a base path that
// stops short of its goal, a put-down whose declared pose is rotated) still give plans, or
// verified prefixes of failed runs, that the independent validator accepts.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

// The point arm's joints are the TCP in the base frame; at the home base (facing +y) base x is
// world y and base y is -world x.
void shiftTcpW(std::vector<double>& q, double dx_W) { q[1] -= dx_W; }

/// Ends every pick `pick_dx_m` (world x) away from the grasp it declares and every put-down
/// `place_dx_m` away from the pose it was asked for: IK residuals within the validator's
/// 2 mm position tolerance, as the robot's numerical IK leaves them.
class ResidualArm : public PointArmMotion {
 public:
  ResidualArm(const world_model::Scene& s, double pick_dx_m, double place_dx_m)
      : PointArmMotion(s), pick_dx_(pick_dx_m), place_dx_(place_dx_m) {}
  MotionResult reach(const WorldState& st, int id, const std::vector<GraspCandidate>& g,
                     const MotionQuery& q) override {
    MotionResult r = PointArmMotion::reach(st, id, g, q);
    if (!r.trajectory.empty()) shiftTcpW(r.trajectory.waypoints.back(), pick_dx_);
    return r;
  }
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    if (!r.trajectory.empty()) shiftTcpW(r.trajectory.waypoints.back(), place_dx_);
    if (!r.retreat.empty()) shiftTcpW(r.retreat.waypoints.front(), place_dx_);
    return r;
  }

 private:
  double pick_dx_, place_dx_;
};

/// Offers, before the real grasps, side grasps whose TCP is above the object's top.
class GraspAboveArm : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  std::vector<GraspCandidate> grasps(const world_model::MovableObject& o, GraspSet set) const override {
    std::vector<GraspCandidate> out;
    for (auto g : PointArmMotion::grasps(o, set)) {
      g.X_OG.translation().z() += o.shape.height_m;
      g.index += 100;
      out.push_back(g);
    }
    for (const auto& g : PointArmMotion::grasps(o, set)) out.push_back(g);
    return out;
  }
};

/// Declares the whole pick path as contact with the object (the validator allows 20 cm).
class ContactEverywhereArm : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  MotionResult reach(const WorldState& st, int id, const std::vector<GraspCandidate>& g,
                     const MotionQuery& q) override {
    MotionResult r = PointArmMotion::reach(st, id, g, q);
    if (r.trajectory.waypoints.size() >= 2) r.trajectory.contact_begin = 0;
    return r;
  }
};

/// Base paths that stop 5 mm short of their goal.
class ShortBaseArm : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  BaseMoveResult moveBase(const WorldState& st, const Pose2D& goal) override {
    BaseMoveResult r = PointArmMotion::moveBase(st, goal);
    if (!r.trajectory.empty()) r.trajectory.waypoints.back().x -= 0.005;
    return r;
  }
};

/// Declares every put-down 0.05 rad off the yaw the gripper leaves the object at.
class RotatedPutDownArm : public PointArmMotion {
 public:
  using PointArmMotion::PointArmMotion;
  MotionResult place(const WorldState& st, const Pose& X_WO_goal, const MotionQuery& q) override {
    MotionResult r = PointArmMotion::place(st, X_WO_goal, q);
    r.X_WO_placed = r.X_WO_placed * Pose(Eigen::AngleAxisd(0.05, Vec3::UnitZ()));
    return r;
  }
};

struct Planned {
  PlanResult result;
  ValidationReport report;  ///< the goal required only when the run succeeded
};

template <typename Motion, typename... A>
Planned planWith(const world_model::Scene& s, A... args) {
  Motion motion(s, args...);
  auto tp = makeEmbeddedTaskPlanner();
  Planned r;
  r.result = planClearance(s, TampConfig{}, motion, *tp);
  // The validator replays the file with the plain geometry (FK, collisions): what a robot does.
  PointArmMotion geometry(s);
  ValidatorConfig vc;
  vc.require_goal = r.result.success();
  r.report = validatePlan(s, planFromJson(planToJson(r.result)), geometry, vc);
  return r;
}

world_model::Scene farCornerScene() {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.55, 0.29);  // beyond the home base's reach
  test::addCylinder(s, 3, 0.55, 0.15);
  s.target_id = 1;
  return s;
}

// A 1.5 mm residual at the grasp and -0.8 mm at the put-down are each within tolerance, but
// the loop used to carry the object at the nominal grasp: the put-down then left it 2.3 mm
// from the declared pose and the validator rejected the plan ("the gripper leaves it
// elsewhere"). The object now sits where the arm really ends.
TEST(LoopValidatorRules, IkResidualsAtGraspAndPutDownDoNotAddUp) {
  const auto s = test::oneBlockerScene();
  const Planned r = planWith<ResidualArm>(s, 0.0015, -0.0008);
  ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
  EXPECT_EQ(r.result.stats.obstacles_moved, 1);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

// A residual beyond the validator's tolerance is not bound: the grasp is planned again and,
// always off, the target counts as unreachable; nothing the validator rejects is kept.
TEST(LoopValidatorRules, AGraspBeyondTheToleranceIsNotBound) {
  const auto s = test::oneBlockerScene();
  const Planned r = planWith<ResidualArm>(s, 0.004, 0.0);
  EXPECT_NE(r.result.status, PlanStatus::Success);
  EXPECT_GT(r.result.stats.motion_rejected, 0);
  for (const auto& a : r.result.actions) EXPECT_NE(a.kind, ActionKind::PickUp);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

TEST(LoopValidatorRules, GraspsOffTheObjectAreNeverUsed) {
  const auto s = test::oneBlockerScene();
  const Planned r = planWith<GraspAboveArm>(s);
  ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
  for (const auto& a : r.result.actions) {
    if (a.kind == ActionKind::PickUp) {
      EXPECT_LT(a.grasp_index, 100) << "step with object " << a.object_id;
    }
  }
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

TEST(LoopValidatorRules, ContactAlongTheWholePathIsNotBound) {
  const auto s = test::oneBlockerScene();
  const Planned r = planWith<ContactEverywhereArm>(s);
  EXPECT_NE(r.result.status, PlanStatus::Success);
  EXPECT_GT(r.result.stats.motion_rejected, 0);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

TEST(LoopValidatorRules, BasePathsThatStopShortAreNotBound) {
  const auto s = farCornerScene();
  const Planned r = planWith<ShortBaseArm>(s);
  for (const auto& a : r.result.actions) {
    if (a.kind == ActionKind::MoveBase) {
      EXPECT_TRUE(a.base_trajectory.empty() || a.base_trajectory.waypoints.back() == a.base_to);
    }
  }
  EXPECT_NE(r.result.status, PlanStatus::Success);  // every base path stops short
  EXPECT_GT(r.result.stats.motion_rejected, 0);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
  // The same scene with exact base paths succeeds (so the refusal is the drift's doing).
  const Planned ok = planWith<PointArmMotion>(s);
  ASSERT_EQ(ok.result.status, PlanStatus::Success) << ok.result.reason;
  EXPECT_TRUE(ok.report.valid) << ok.report.summary();
}

TEST(LoopValidatorRules, PutDownsDeclaredAtAnotherYawAreNotBound) {
  const auto s = test::oneBlockerScene();
  const Planned r = planWith<RotatedPutDownArm>(s);
  EXPECT_EQ(r.result.status, PlanStatus::NoClearanceLocation) << r.result.reason;
  for (const auto& a : r.result.actions) EXPECT_EQ(a.kind, ActionKind::PickUp);
  EXPECT_TRUE(r.report.valid) << r.report.summary();
}

}  // namespace
}  // namespace octoclear::tamp
