// The grasp base of an object's first path (TampConfig::grasp_base_by_blockers): the paths fix
// the NGR, so the loop asks for each from the object's grasp bases on the robot's own side and
// stands where the fewest objects are in the way. Point-arm motion level, embedded task
// planner, every plan validated.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

struct Outcome {
  PlanResult result;
  ValidationReport report;
};

Outcome plan(const world_model::Scene& scene, Method method, const TampConfig& base_cfg) {
  PointArmMotion motion(scene);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg = base_cfg;
  cfg.method = method;
  Outcome r;
  r.result = planClearance(scene, cfg, motion, *tp);
  PointArmMotion geometry(scene);
  r.report = validatePlan(scene, planFromJson(planToJson(r.result)), geometry);
  return r;
}

/// The target (1) off to the right, in reach of the home base, with two objects on its
/// left, towards the home base: every path from the home base passes one of them, the path
/// from the base along the same edge straight in front of the target passes nothing.
world_model::Scene diagonalBlockersScene() {
  auto s = test::emptyScene();
  test::addCylinder(s, 1, 0.45, 0.20);
  test::addCylinder(s, 2, 0.33, 0.00);
  test::addCylinder(s, 3, 0.35, 0.31);
  test::addCylinder(s, 9, -0.40, 0.10);  // off every path: never moved
  s.target_id = 1;
  return s;
}

TEST(TargetBaseChoice, TheTargetIsPickedFromTheBaseAlongTheEdgeWithNothingInTheWay) {
  const auto s = diagonalBlockersScene();
  for (Method m : {Method::Ngr, Method::Srivastava, Method::Dogar}) {
    SCOPED_TRACE(toString(m));
    TampConfig cfg;
    cfg.grasp_base_by_blockers = true;
    const Outcome r = plan(s, m, cfg);
    ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
    EXPECT_TRUE(r.report.valid) << r.report.summary();
    EXPECT_EQ(r.result.stats.obstacles_moved, 0);
    EXPECT_EQ(r.result.stats.grasp_bases_chosen, 1);
    ASSERT_FALSE(r.result.actions.empty());
    const PlanAction& pick = r.result.actions.back();
    EXPECT_EQ(pick.kind, ActionKind::PickUp);
    EXPECT_EQ(pick.object_id, 1);
    // The base moved along the robot's own edge: same heading, same distance from the table.
    EXPECT_NEAR(pick.base.yaw, r.result.initial.base.yaw, 1e-9);
    EXPECT_NEAR(pick.base.y, r.result.initial.base.y, 1e-9);
    EXPECT_GT(pick.base.x, r.result.initial.base.x + 0.1);
  }
}

TEST(TargetBaseChoice, WithoutTheChoiceTheObjectsOnItsLeftAreCleared) {
  const auto s = diagonalBlockersScene();
  TampConfig cfg;
  cfg.grasp_base_by_blockers = false;
  const Outcome r = plan(s, Method::Ngr, cfg);
  ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
  EXPECT_TRUE(r.report.valid) << r.report.summary();
  EXPECT_GE(r.result.stats.obstacles_moved, 1);
  EXPECT_EQ(r.result.stats.grasp_bases_chosen, 0);
}

// The choice stays on the robot's side: in Fig. 13's scene the target is straight ahead of the
// home base, and the blocker is cleared as in the paper (the other sides are drive_around's).
TEST(TargetBaseChoice, TheBlockerStraightAheadIsStillCleared) {
  const auto s = test::oneBlockerScene();
  TampConfig cfg;
  cfg.grasp_base_by_blockers = true;
  const Outcome r = plan(s, Method::Ngr, cfg);
  ASSERT_EQ(r.result.status, PlanStatus::Success) << r.result.reason;
  EXPECT_TRUE(r.report.valid) << r.report.summary();
  EXPECT_EQ(r.result.stats.obstacles_moved, 1);
}

}  // namespace
}  // namespace octoclear::tamp
