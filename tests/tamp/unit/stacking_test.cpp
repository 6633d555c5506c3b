#include "octoclear/tamp/stacking.h"

#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/world_model/scene_io.h"
#include "tamp_test_scenes.h"

namespace octoclear::tamp {
namespace {

/// oneBlockerScene() with object 5 (a 6 cm cylinder) resting on the target 1.
world_model::Scene stackOnTarget() {
  auto s = test::oneBlockerScene();
  test::addCylinder(s, 5, 0.0, 0.10, 0.025, 0.06);
  s.objects.back().X_WO = poseFromXYZYaw(0.0, 0.10, 0.12 + 0.03, 0.0);
  s.objects.back().support_id = 1;
  return s;
}

std::map<int, world_model::Shape> shapesOf(const world_model::Scene& s) {
  std::map<int, world_model::Shape> m;
  for (const auto& o : s.objects) m[o.id] = o.shape;
  return m;
}

TEST(Stacking, FindsWhatRestsOnAnObject) {
  const auto s = stackOnTarget();
  EXPECT_NO_THROW(world_model::validateScene(s));
  std::map<int, Pose> X;
  for (const auto& o : s.objects) X[o.id] = o.X_WO;
  EXPECT_EQ(objectsRestingOn(1, shapesOf(s), X), std::vector<int>{5});
  EXPECT_TRUE(objectsRestingOn(5, shapesOf(s), X).empty());
  EXPECT_TRUE(objectsRestingOn(36, shapesOf(s), X).empty());  // its neighbour on the table
  EXPECT_TRUE(objectsRestingOn(1, shapesOf(s), X, 5).empty());  // held
  X[5] = poseFromXYZYaw(0.4, 0.25, 0.03, 0.0);                  // moved to the table
  EXPECT_TRUE(objectsRestingOn(1, shapesOf(s), X).empty());
}

TEST(Stacking, RestingObjectsJoinTheBlockers) {
  MotionResult ok;
  ok.status = MotionStatus::Ok;
  addRestingBlockers(ok, 1, {5}, {});
  EXPECT_EQ(ok.status, MotionStatus::Blocked);
  EXPECT_EQ(ok.blockers, std::vector<int>{5});
  MotionResult blocked;
  blocked.status = MotionStatus::Blocked;
  blocked.blockers = {7};
  addRestingBlockers(blocked, 1, {5}, {});
  EXPECT_EQ(blocked.blockers, (std::vector<int>{5, 7}));
  MotionResult stays;
  stays.status = MotionStatus::Ok;
  addRestingBlockers(stays, 1, {5}, {5});
  EXPECT_EQ(stays.status, MotionStatus::Unreachable);
  EXPECT_EQ(stays.fixed_in_way, std::vector<int>{5});
  MotionResult unreachable;
  unreachable.status = MotionStatus::Unreachable;
  addRestingBlockers(unreachable, 1, {5}, {});
  EXPECT_EQ(unreachable.status, MotionStatus::Unreachable);
}

TEST(Stacking, PointArmReachOfASupportReportsWhatRestsOnIt) {
  const auto s = stackOnTarget();
  PointArmMotion m(s);
  const WorldState st = initialWorldState(s, m);
  const auto& target = *s.findObject(1);
  const MotionResult r = m.reach(st, 1, m.grasps(target, GraspSet::All), MotionQuery{});
  EXPECT_EQ(r.status, MotionStatus::Blocked);
  EXPECT_NE(std::find(r.blockers.begin(), r.blockers.end(), 5), r.blockers.end());
  // The upper object itself is free to take.
  const MotionResult top = m.reach(st, 5, m.grasps(*s.findObject(5), GraspSet::All), MotionQuery{});
  EXPECT_EQ(std::find(top.blockers.begin(), top.blockers.end(), 1), top.blockers.end());
}

}  // namespace
}  // namespace octoclear::tamp
