// The static map of a perceived scene: static voxels, unknown space per policy, and the
// shadows of movable objects, on hand-built occupancy maps with known answers.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include "octoclear/tamp/static_map.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {
namespace {

using world_model::AlignedBox3;
using world_model::OccupancyMap;

bool occupiedAt(const octomap::OcTree& t, const Vec3& p) {
  const octomap::OcTreeNode* n = t.search(p.x(), p.y(), p.z());
  return n != nullptr && t.isNodeOccupied(n);
}

// A scene with one box object (id 3) whose top face, seen from straight above, hides a column.
world_model::Scene sceneWithObject(const Vec3& centre) {
  world_model::Scene s;
  world_model::MovableObject o;
  o.id = 3;
  o.shape = world_model::Shape::box(0.12, 0.12, 0.10);
  o.X_WO = Pose::Identity();
  o.X_WO.translation() = centre;
  s.objects.push_back(o);
  return s;
}

// The map: the object's top face (z = 0.5) seen from (0, 0, 1.2), owner 2 + 3.
std::shared_ptr<OccupancyMap> mapWithShadow() {
  auto map = std::make_shared<OccupancyMap>(0.01);
  std::vector<Vec3> pts;
  std::vector<int> labels;
  for (double x = -0.05; x <= 0.05 + 1e-9; x += 0.005)
    for (double y = -0.05; y <= 0.05 + 1e-9; y += 0.005) {
      pts.emplace_back(x, y, 0.505);
      labels.push_back(world_model::ownerOfObject(3));
    }
  world_model::OccupancyMapConfig mc;
  map->insertCloud(pts, labels, Vec3(0, 0, 1.2), mc);
  return map;
}

TEST(StaticMap, ParsesThePolicyAndRejectsOthers) {
  EXPECT_EQ(parseUnknownSpacePolicy("obstacle"), UnknownSpacePolicy::Obstacle);
  EXPECT_EQ(parseUnknownSpacePolicy("free"), UnknownSpacePolicy::Free);
  EXPECT_THROW(parseUnknownSpacePolicy("maybe"), Error);
  EXPECT_STREQ(toString(UnknownSpacePolicy::Free), "free");
}

TEST(StaticMap, UnassignedWallStaysAnObstacleUnderBothPolicies) {
  auto map = std::make_shared<OccupancyMap>(0.01);
  std::vector<Vec3> pts;
  for (double y = -0.04; y <= 0.04 + 1e-9; y += 0.005)
    for (double z = 0.2; z <= 0.28 + 1e-9; z += 0.005) pts.emplace_back(0.3, y, z);
  map->insertCloud(pts, {}, Vec3(1.0, 0, 0.24), {});
  for (auto policy : {UnknownSpacePolicy::Obstacle, UnknownSpacePolicy::Free}) {
    StaticMapConfig c;
    c.unknown_space = policy;
    c.unknown_box_W.min = Vec3(0.5, -0.02, 0.2);  // observed free space only (between wall and sensor)
    c.unknown_box_W.max = Vec3(0.6, 0.02, 0.28);
    StaticMap sm(map, world_model::Scene{}, Vec3(1.0, 0, 0.24), c);
    EXPECT_TRUE(occupiedAt(*sm.tree({}), Vec3(0.3, 0.0, 0.24))) << toString(policy);
    EXPECT_FALSE(occupiedAt(*sm.tree({}), Vec3(0.55, 0.0, 0.24))) << "observed free, " << toString(policy);
  }
}

TEST(StaticMap, TableVoxelsAreLeftToTheTableSlabUnlessKept) {
  auto map = std::make_shared<OccupancyMap>(0.01);
  map->insertCloud({Vec3(0.105, 0.105, 0.005), Vec3(0.205, 0.105, 0.005)},
                   {world_model::kOwnerTable, world_model::kOwnerUnassigned}, Vec3(0.1, 0.1, 1.0), {});
  StaticMapConfig c;
  c.unknown_space = UnknownSpacePolicy::Free;
  StaticMap dropped(map, world_model::Scene{}, Vec3(0.1, 0.1, 1.0), c);
  EXPECT_FALSE(occupiedAt(*dropped.tree({}), Vec3(0.105, 0.105, 0.005)));
  EXPECT_TRUE(occupiedAt(*dropped.tree({}), Vec3(0.205, 0.105, 0.005))) << "unassigned stays";
  c.keep_table_voxels = true;
  StaticMap kept(map, world_model::Scene{}, Vec3(0.1, 0.1, 1.0), c);
  EXPECT_TRUE(occupiedAt(*kept.tree({}), Vec3(0.105, 0.105, 0.005)));
}

TEST(StaticMap, UnknownSpaceIsAnObstacleOnlyUnderObstacle) {
  auto map = std::make_shared<OccupancyMap>(0.01);  // nothing observed: all unknown
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(-0.045, -0.045, 0.105);  // 10 x 10 x 10 voxels
  c.unknown_box_W.max = Vec3(0.045, 0.045, 0.195);
  StaticMap obstacle(map, world_model::Scene{}, Vec3(0, 0, 1), c);
  EXPECT_TRUE(occupiedAt(*obstacle.tree({}), Vec3(0.0, 0.0, 0.15)));
  EXPECT_FALSE(occupiedAt(*obstacle.tree({}), Vec3(0.0, 0.0, 0.3))) << "outside the box";
  EXPECT_EQ(obstacle.unknownVoxels(), 10u * 10u * 10u);
  EXPECT_TRUE(obstacle.assumptions({}).empty());
  c.unknown_space = UnknownSpacePolicy::Free;
  StaticMap free(map, world_model::Scene{}, Vec3(0, 0, 1), c);
  EXPECT_FALSE(occupiedAt(*free.tree({}), Vec3(0.0, 0.0, 0.15)));
  ASSERT_EQ(free.assumptions({}).size(), 1u);
  EXPECT_NE(free.assumptions({})[0].find("unknown space assumed free"), std::string::npos);
}

TEST(StaticMap, ShadowBlocksUntilItsObjectIsMovedAndIsRecorded) {
  auto map = mapWithShadow();
  const world_model::Scene scene = sceneWithObject(Vec3(0, 0, 0.45));
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(-0.015, -0.015, 0.205);  // 4 x 4 x 4 voxels straight below the face
  c.unknown_box_W.max = Vec3(0.015, 0.015, 0.235);
  StaticMap sm(map, scene, Vec3(0, 0, 1.2), c);
  EXPECT_EQ(sm.shadowSize(3), 4u * 4u * 4u);
  EXPECT_EQ(sm.shadowSize(7), 0u);
  EXPECT_TRUE(occupiedAt(*sm.tree({}), Vec3(0.005, 0.005, 0.215)));
  EXPECT_FALSE(occupiedAt(*sm.tree({3}), Vec3(0.005, 0.005, 0.215)));
  EXPECT_FALSE(occupiedAt(*sm.tree({}), Vec3(0.005, 0.005, 0.505))) << "object voxels belong to the object";
  const auto a = sm.assumptions({3});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], "space hidden by OBJECT3 assumed free after it was moved: 64 voxels");
}

TEST(StaticMap, ShadowRightBehindItsObjectIsItsBackAndFreeFromTheStart) {
  auto map = mapWithShadow();
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(-0.015, -0.015, 0.205);  // voxel centres z 0.205 .. 0.235
  c.unknown_box_W.max = Vec3(0.015, 0.015, 0.235);
  // Fitted box from z 0.24 to 0.34: the layers at 0.005, 0.015, 0.025 m below it are its back.
  StaticMap sm(map, sceneWithObject(Vec3(0, 0, 0.29)), Vec3(0, 0, 1.2), c);
  EXPECT_EQ(sm.shadowSize(3), 64u);
  EXPECT_FALSE(occupiedAt(*sm.tree({}), Vec3(0.005, 0.005, 0.215)));
  EXPECT_TRUE(occupiedAt(*sm.tree({}), Vec3(0.005, 0.005, 0.205))) << "0.035 m away: still a shadow";
  const auto a = sm.assumptions({});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], "space hidden by OBJECT3 within 0.03 m of it assumed free: 48 voxels");
}

TEST(StaticMap, UnknownVoxelNotBehindAnObjectIsNoShadow) {
  auto map = mapWithShadow();
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(0.305, 0.305, 0.205);  // beside the face: no object on its ray
  c.unknown_box_W.max = Vec3(0.335, 0.335, 0.235);
  StaticMap sm(map, sceneWithObject(Vec3(0, 0, 0.45)), Vec3(0, 0, 1.2), c);
  EXPECT_EQ(sm.shadowSize(3), 0u);
  EXPECT_TRUE(occupiedAt(*sm.tree({3}), Vec3(0.315, 0.315, 0.215)));
}

}  // namespace
}  // namespace octoclear::tamp
