#include <gtest/gtest.h>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/voxel_set.h"

namespace octoclear::world_model {
namespace {

TEST(VoxelSet, PackUnpackAndKeys) {
  VoxelSet s(0.01);
  for (VoxelKey k : {VoxelKey{-5, 3, 7}, VoxelKey{0, 0, 0}, VoxelKey{-1048576, 1048575, -3}}) {
    EXPECT_EQ(VoxelSet::unpack(VoxelSet::pack(k.x, k.y, k.z)), k);
  }
  EXPECT_EQ(s.keyOf(Vec3(0.005, -0.005, 0.0151)), (VoxelKey{0, -1, 1}));
  s.insert({1, 2, 3});
  s.insert({1, 2, 3});
  s.insert({-1, 0, 0});
  EXPECT_EQ(s.count(), 2u);
  EXPECT_TRUE(s.contains({1, 2, 3}));
  EXPECT_FALSE(s.contains({1, 2, 4}));
  const auto keys = s.keys();
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0], (VoxelKey{-1, 0, 0}));  // sorted
  EXPECT_THROW(VoxelSet(0.0), Error);
}

TEST(VoxelSet, CylinderVolumeMatchesTheAnalyticValue) {
  VoxelSet s(0.01);
  const Shape c = Shape::cylinder(0.05, 0.20);
  s.insertShape(c, poseFromXYZYaw(0.003, -0.002, 0.10, 0.0));
  const double exact = M_PI * 0.05 * 0.05 * 0.20;
  // conservative (a voxel touching the shape counts): somewhat larger, never smaller
  EXPECT_GT(s.volume_m3(), exact);
  EXPECT_LT(s.volume_m3(), exact * 1.6);
}

TEST(VoxelSet, RotatedBoxVolumeAndIntersection) {
  VoxelSet s(0.01);
  const Shape b = Shape::box(0.20, 0.06, 0.10);
  const Pose X = poseFromXYZYaw(0.0, 0.0, 0.05, M_PI / 4);
  s.insertShape(b, X);
  const double exact = 0.20 * 0.06 * 0.10;
  EXPECT_GT(s.volume_m3(), exact);
  EXPECT_LT(s.volume_m3(), exact * 1.9);
  // along the box's long diagonal: inside; across it: outside
  const Shape probe = Shape::cylinder(0.005, 0.02);
  EXPECT_TRUE(s.intersects(probe, poseFromXYZYaw(0.06, 0.06, 0.05, 0.0)));
  EXPECT_FALSE(s.intersects(probe, poseFromXYZYaw(0.06, -0.06, 0.05, 0.0)));
  EXPECT_FALSE(s.intersects(probe, poseFromXYZYaw(0.0, 0.0, 0.2, 0.0)));  // above
  EXPECT_TRUE(s.intersects(probe, poseFromXYZYaw(0.0, 0.0, 0.2, 0.0), 0.1));  // with a margin
}

TEST(VoxelSet, IntersectsHonoursGapsExactly) {
  VoxelSet s(0.01);
  // a wall of voxels x in [0, 0.01)
  for (int y = -20; y < 20; ++y)
    for (int z = 0; z < 20; ++z) s.insert({0, y, z});
  const Shape c = Shape::cylinder(0.03, 0.1);
  EXPECT_TRUE(s.intersects(c, poseFromXYZYaw(0.035, 0.0, 0.05, 0.0)));   // 5 mm overlap
  EXPECT_FALSE(s.intersects(c, poseFromXYZYaw(0.045, 0.0, 0.05, 0.0)));  // 5 mm gap
  EXPECT_EQ(s.countIntersecting(c, poseFromXYZYaw(-0.2, 0.0, 0.05, 0.0)), 0u);
  EXPECT_GT(s.countIntersecting(c, poseFromXYZYaw(0.0, 0.0, 0.05, 0.0)), 0u);
}

TEST(VoxelSet, UnionAndDifference) {
  VoxelSet a(0.01), b(0.01);
  a.insertShape(Shape::box(0.10, 0.10, 0.10), poseFromXYZYaw(0.0, 0.0, 0.05, 0.0));
  b.insertShape(Shape::box(0.10, 0.10, 0.10), poseFromXYZYaw(0.05, 0.0, 0.05, 0.0));
  const std::size_t na = a.count(), nb = b.count();
  VoxelSet u = unionOf(a, b);
  VoxelSet d = differenceOf(a, b);
  VoxelSet i_ab = differenceOf(a, d);  // a ∩ b
  EXPECT_EQ(u.count(), na + nb - i_ab.count());
  EXPECT_EQ(d.count() + i_ab.count(), na);
  EXPECT_FALSE(d.empty());
  EXPECT_TRUE(differenceOf(a, u).empty());
  VoxelSet other(0.02);
  EXPECT_THROW(a.unite(other), Error);
  EXPECT_THROW(a.subtract(other), Error);
  // order independence (deterministic content)
  VoxelSet u2 = unionOf(b, a);
  EXPECT_TRUE(u == u2);
}

}  // namespace
}  // namespace octoclear::world_model
