#include <gtest/gtest.h>

#include "motion_fixtures.h"
#include "octoclear/motion/swept_volume.h"

namespace octoclear::motion {
namespace {

// A robot of one sphere on a prismatic joint: its sweep along the joint is a capsule.
std::shared_ptr<const RobotModel> slider() {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="root"/>
  <joint name="post" type="fixed"><parent link="root"/><child link="base"/><origin xyz="0 0 1.0" rpy="0 0 0"/></joint>
  <link name="base"/>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="ball"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="ball"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
</robot>)";
  RobotConfig c;
  c.arm_base_link = "base";
  c.arm_tip_link = "ball";
  c.tcp_parent_link = "ball";
  return RobotModel::fromUrdfString(urdf, c, "slider");
}

TEST(Sweep, CapsuleOfASlidingSphere) {
  CollisionWorld w(slider(), world_model::Table{});
  w.setBase(Pose2D{0.0, -2.0, 0.0});
  ArmPath path;
  JointVector a(1), b(1);
  a << -0.2;
  b << 0.3;
  path.waypoints = {a, b};
  const world_model::VoxelSet s = sweepArmPath(w, path);
  // analytic: capsule of radius R = 0.05 + half a voxel (the documented inflation), length 0.5
  const double R = 0.05 + 0.005, L = 0.5;
  const double capsule = M_PI * R * R * L + 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_NEAR(s.volume_m3(), capsule, 0.08 * capsule);
  // every voxel within the unpadded capsule is there
  EXPECT_TRUE(s.containsPoint(Vec3(0.0, -2.0, 1.0 - 0.74 + 0.0)));
  EXPECT_TRUE(s.containsPoint(Vec3(0.3 + 0.04, -2.0, 0.26)));
  EXPECT_FALSE(s.containsPoint(Vec3(0.3 + 0.07, -2.0, 0.26)));
}

TEST(Sweep, ArmAtOneConfigurationIsTheSumOfItsLinksAtMost) {
  CollisionWorld w = test::defaultWorld();
  ArmPath path;
  path.waypoints = {w.robot().home()};
  const world_model::VoxelSet s = sweepArmPath(w, path);
  double sum = 0.0;  // primitives inflated by half a voxel
  const double e = 0.005;
  for (int l : w.robot().armLinks())
    for (const auto& p : w.robot().links()[l].collision) {
      if (p.type == PrimitiveType::Sphere) sum += 4.0 / 3.0 * M_PI * std::pow(p.radius_m + e, 3);
      if (p.type == PrimitiveType::Cylinder) sum += M_PI * std::pow(p.radius_m + e, 2) * (p.length_m + 2 * e);
      if (p.type == PrimitiveType::Box) sum += (p.size_m.array() + 2 * e).prod();
    }
  EXPECT_LE(s.volume_m3(), sum * 1.05);  // overlaps between links only make it smaller
  EXPECT_GE(s.volume_m3(), sum * 0.6);
}

TEST(Sweep, GrowsWithThePathAndIncludesTheHeldObject) {
  CollisionWorld w = test::defaultWorld();
  JointVector a = w.robot().home(), b = a;
  b[0] -= 0.6;  // shoulder pan
  ArmPath p1, p2;
  p1.waypoints = {a};
  p2.waypoints = {a, b};
  const auto s1 = sweepArmPath(w, p1), s2 = sweepArmPath(w, p2);
  EXPECT_GT(s2.count(), s1.count());
  EXPECT_TRUE(differenceOf(s1, s2).empty());  // the start pose is inside the sweep
  // holding an object: it is swept too
  HeldObject h;
  h.object = test::cylinder(1, 0, 0, 0.04, 0.2);
  h.X_TO = Pose::Identity();
  h.X_TO.translation() = Vec3(0.0, 0.0, 0.0);
  w.attachObject(h);
  const auto s3 = sweepArmPath(w, p2);
  EXPECT_GT(s3.count(), s2.count());
  SweepConfig no_held;
  no_held.include_held_object = false;
  // (the held object also makes the samples denser, so the arm part may differ by a few voxels)
  EXPECT_NEAR(double(sweepArmPath(w, p2, no_held).count()), double(s2.count()), 0.01 * s2.count());
  // deterministic
  EXPECT_TRUE(sweepArmPath(w, p2) == s3);
}

}  // namespace
}  // namespace octoclear::motion
