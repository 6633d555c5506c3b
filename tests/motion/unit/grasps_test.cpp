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

}  // namespace
}  // namespace octoclear::motion
