// The TAMP loop on the real motion level (URDF robot, IK, FCL, OMPL) on a generated paper
// scene: a validated plan, checked by a second, fresh motion level.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear_test_paths.h"

namespace octoclear::tamp {
namespace {

TEST(RobotPlan, PaperSceneWithBlockersGivesAValidatedPlan) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = 15;
  gc.seed = 1;
  const world_model::Scene scene = world_model::generateScene(gc);
  RobotMotionConfig mc;
  mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / scene.robot.urdf;
  auto motion = makeRobotMotion(scene, mc);
  auto tp = makeEmbeddedTaskPlanner();
  TampConfig cfg;
  const PlanResult r = planClearance(scene, cfg, *motion, *tp);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_GE(r.stats.obstacles_moved, 1);
  EXPECT_EQ(r.stats.moved_twice_or_more, 0);
  auto geometry = makeRobotMotion(scene, mc);
  const auto report = validatePlan(scene, planFromJson(planToJson(r)), *geometry);
  EXPECT_TRUE(report.valid) << report.summary();
}

}  // namespace
}  // namespace octoclear::tamp
