// Grasp generation: n rotations about a cylinder's axis (paper 3.3), a box across its faces.
#include <gtest/gtest.h>

#include "octoclear/motion/grasps.h"

namespace octoclear::motion {
namespace {

world_model::MovableObject object(const world_model::Shape& s, double yaw) {
  world_model::MovableObject o;
  o.id = 4;
  o.shape = s;
  o.X_WO = poseFromXYZYaw(0.1, 0.2, 0.5 * s.height_m, yaw);
  return o;
}

TEST(Grasps, CylinderGetsNRotationsAboutItsAxis) {
  GraspConfig gc;
  const auto gs = generateGrasps(object(world_model::Shape::cylinder(0.035, 0.16), 0.3), GraspFamilies::All, gc);
  ASSERT_EQ(gs.size(), 2u * 6u);
  for (const auto& g : gs) EXPECT_NEAR(g.width_m, 0.07, 1e-9);
}

// A 6 x 15 cm box: at the paper's 60-degree steps the fingers would span more than the
// gripper opens at every rotation but none; across its faces two side grasps close on the
// 6 cm width.
TEST(Grasps, BoxIsGraspedAcrossItsFaces) {
  GraspConfig gc;
  gc.max_opening_m = 0.09;
  const double yaw = 0.4;
  const auto gs = generateGrasps(object(world_model::Shape::box(0.06, 0.15, 0.24), yaw), GraspFamilies::Side, gc);
  ASSERT_EQ(gs.size(), 2u);
  for (const auto& g : gs) {
    EXPECT_NEAR(g.width_m, 0.06, 1e-9);
    // The approach runs along the box's long (y) axis, so the fingers close across x.
    const Vec3 approach = g.X_WT.linear().col(0);
    const Vec3 box_y(-std::sin(yaw), std::cos(yaw), 0.0);
    EXPECT_NEAR(std::abs(approach.dot(box_y)), 1.0, 1e-9);
  }
}

// A horizontal grasp at half the height of a 6 cm can would put the PR2's wrist (a 4 cm
// sphere at the TCP's height) into the table: recorded cans and boxes failed GoalInCollision.
// The TCP goes no lower than side_min_height_m; an object too low for that and the fingers'
// overlap gets no side grasp (top grasps are unaffected).
TEST(Grasps, SideGraspsKeepTheHandAboveTheTable) {
  GraspConfig gc;
  gc.side_min_height_m = 0.045;
  const auto can = object(world_model::Shape::cylinder(0.03, 0.06), 0.0);
  const double bottom = can.X_WO.translation().z() - 0.03;
  const auto side = generateGrasps(can, GraspFamilies::Side, gc);
  ASSERT_EQ(side.size(), 6u);
  for (const auto& g : side) EXPECT_NEAR(g.X_WT.translation().z() - bottom, 0.045, 1e-9);
  EXPECT_TRUE(sideGraspFitsHeight(can.shape, gc));
  // A tall one keeps the half-height grasp.
  const auto tall = object(world_model::Shape::cylinder(0.03, 0.20), 0.0);
  EXPECT_NEAR(generateGrasps(tall, GraspFamilies::Side, gc).at(0).X_WT.translation().z(), 0.10, 1e-9);
  // 5 cm: the TCP at 4.5 cm would be 5 mm under the top, less than the 1 cm overlap.
  const auto low = object(world_model::Shape::box(0.05, 0.05, 0.05), 0.0);
  EXPECT_FALSE(sideGraspFitsHeight(low.shape, gc));
  EXPECT_TRUE(generateGrasps(low, GraspFamilies::Side, gc).empty());
  EXPECT_EQ(generateGrasps(low, GraspFamilies::All, gc).size(), 4u);  // its top grasps
  // Without a limit (the default) the low box is grasped at half its height.
  EXPECT_EQ(generateGrasps(low, GraspFamilies::Side, GraspConfig{}).size(), 4u);
}

}  // namespace
}  // namespace octoclear::motion
