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
  c.unobstructed_free = false;  // nothing occupied in front of them: blocks only when asked
  c.unknown_box_W.min = Vec3(-0.045, -0.045, 0.105);  // 10 x 10 x 10 voxels
  c.unknown_box_W.max = Vec3(0.045, 0.045, 0.195);
  StaticMap obstacle(map, world_model::Scene{}, Vec3(0, 0, 1), c);
  EXPECT_TRUE(occupiedAt(*obstacle.tree({}), Vec3(0.0, 0.0, 0.15)));
  EXPECT_FALSE(occupiedAt(*obstacle.tree({}), Vec3(0.0, 0.0, 0.3))) << "outside the box";
  EXPECT_EQ(obstacle.unknownVoxels(), 10u * 10u * 10u);
  EXPECT_TRUE(obstacle.assumptions({}).empty());
  EXPECT_EQ(obstacle.counts().unobstructed, 1000u);
  EXPECT_EQ(obstacle.counts().obstacles, 1000u);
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

// A motion level that holds each shadow with its object gets it from shadowTree(), and the
// rest from treeWithoutShadows(). An object in shadow_free_ids (the target) has none: what it
// hides is assumed free, and said so.
TEST(StaticMap, ShadowTreesGoWithTheirObjectsAndTheTargetsIsAssumedFree) {
  auto map = mapWithShadow();
  const world_model::Scene scene = sceneWithObject(Vec3(0, 0, 0.45));
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(-0.015, -0.015, 0.205);
  c.unknown_box_W.max = Vec3(0.015, 0.015, 0.235);
  const Vec3 inside(0.005, 0.005, 0.215);
  StaticMap sm(map, scene, Vec3(0, 0, 1.2), c);
  ASSERT_NE(sm.shadowTree(3), nullptr);
  EXPECT_TRUE(occupiedAt(*sm.shadowTree(3), inside));
  EXPECT_EQ(sm.shadowTree(7), nullptr);
  EXPECT_FALSE(occupiedAt(*sm.treeWithoutShadows(), inside));
  EXPECT_EQ(sm.counts().obstacles, 64u);

  c.shadow_free_ids = {3};
  StaticMap target(map, scene, Vec3(0, 0, 1.2), c);
  EXPECT_EQ(target.shadowTree(3), nullptr);
  EXPECT_FALSE(occupiedAt(*target.tree({}), inside));
  EXPECT_EQ(target.counts().obstacles, 0u);
  EXPECT_EQ(target.counts().assumed_free, 64u);
  const auto a = target.assumptions({3});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].find("space hidden by OBJECT3"), std::string::npos);
  EXPECT_NE(a[0].find("it stays until it is grasped"), std::string::npos);
  EXPECT_NE(a[0].find("64 voxels"), std::string::npos);
}

TEST(StaticMap, ShadowRightBehindItsObjectIsItsBackAndFreeFromTheStart) {
  auto map = mapWithShadow();
  StaticMapConfig c;
  c.unknown_box_W.min = Vec3(-0.015, -0.015, 0.205);  // voxel centres z 0.205 .. 0.235
  c.unknown_box_W.max = Vec3(0.015, 0.015, 0.235);
  c.own_shadow_margin_m = 0.03;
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
  c.unobstructed_free = false;
  StaticMap sm(map, sceneWithObject(Vec3(0, 0, 0.45)), Vec3(0, 0, 1.2), c);
  EXPECT_EQ(sm.shadowSize(3), 0u);
  EXPECT_TRUE(occupiedAt(*sm.tree({3}), Vec3(0.315, 0.315, 0.215)));
  EXPECT_EQ(sm.counts().unobstructed, 64u) << "nothing in front, no ray near";
  c.unobstructed_free = true;  // the default: free, and said so
  StaticMap dflt(map, sceneWithObject(Vec3(0, 0, 0.45)), Vec3(0, 0, 1.2), c);
  EXPECT_FALSE(occupiedAt(*dflt.tree({}), Vec3(0.315, 0.315, 0.215)));
  const auto a = dflt.assumptions({});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], "unknown space with nothing in front of it in the camera's view (no return) assumed free: 64 voxels");
}

// A hand-built map with every class of unknown voxel, seen from (0, 0, 1) straight down, box
// x, y in [0, 0.04) x [0, 0.01), z in [0.1, 0.11) (4 voxels along x):
//   x 0.005: below an object voxel (owner 2 + 3) at z 0.505   -> shadow of object 3
//   x 0.015: below an unassigned voxel at z 0.505             -> occluded by static
//   x 0.025: below observed free voxels 2 cm above it, no hit -> seen free
//   x 0.035: nothing observed on its line of sight             -> unobstructed (no return)
TEST(StaticMap, ClassifiesEveryUnknownVoxelByItsLineOfSight) {
  auto map = std::make_shared<OccupancyMap>(0.01);
  world_model::OccupancyMapConfig mc;
  // End points at z 0.505 seen from straight above: object at x 0.005, unassigned at 0.015.
  map->insertCloud({Vec3(0.005, 0.005, 0.505), Vec3(0.015, 0.005, 0.505)},
                   {world_model::ownerOfObject(3), world_model::kOwnerUnassigned}, Vec3(0.005, 0.005, 1.0), mc);
  // Free space above the third column down to z 0.13 (a ray ending at z 0.125 would mark it;
  // here a ray box cuts it): trace a ray to (0.025, 0.005, 0.125) inside a box stopping at 0.13.
  world_model::OccupancyMapConfig mc2;
  mc2.ray_box_W.min = Vec3(0.02, 0.0, 0.13);
  mc2.ray_box_W.max = Vec3(0.03, 0.01, 0.9);
  map->insertCloud({Vec3(0.025, 0.005, 0.025)}, {world_model::kOwnerUnassigned}, Vec3(0.025, 0.005, 1.0), mc2);
  ASSERT_EQ(map->state(Vec3(0.025, 0.005, 0.135)), world_model::Occupancy::Free);
  ASSERT_EQ(map->state(Vec3(0.025, 0.005, 0.105)), world_model::Occupancy::Unknown);
  world_model::Scene scene = sceneWithObject(Vec3(0.005, 0.005, 0.45));
  scene.objects[0].shape = world_model::Shape::box(0.01, 0.01, 0.10);
  StaticMapConfig c;
  c.own_shadow_margin_m = 0.0;
  c.unknown_box_W.min = Vec3(0.0005, 0.0005, 0.1005);
  c.unknown_box_W.max = Vec3(0.0395, 0.0095, 0.1095);
  // The sensor straight above each column is not one point; look from high above instead so
  // every line of sight is nearly vertical.
  StaticMap sm(map, scene, Vec3(0.02, 0.005, 50.0), c);
  const StaticMapCounts& n = sm.counts();
  EXPECT_EQ(n.box_voxels, 4u);
  EXPECT_EQ(n.unknown, 4u);
  EXPECT_EQ(n.shadow, 1u);
  EXPECT_EQ(sm.shadowOwnerAt(Vec3(0.005, 0.005, 0.105)), 3);
  EXPECT_EQ(n.occluded_static, 1u);
  EXPECT_EQ(n.seen_free, 1u);
  EXPECT_EQ(n.unobstructed, 1u);
  EXPECT_EQ(n.out_of_view, 0u) << "no camera model: nothing is out of view";
  EXPECT_EQ(n.obstacles, 2u);
  EXPECT_EQ(n.assumed_free, 1u);
  const auto t = sm.tree({});
  EXPECT_TRUE(occupiedAt(*t, Vec3(0.005, 0.005, 0.105)));
  EXPECT_TRUE(occupiedAt(*t, Vec3(0.015, 0.005, 0.105)));
  EXPECT_FALSE(occupiedAt(*t, Vec3(0.025, 0.005, 0.105)));
  EXPECT_FALSE(occupiedAt(*t, Vec3(0.035, 0.005, 0.105)));
  EXPECT_FALSE(occupiedAt(*sm.tree({3}), Vec3(0.005, 0.005, 0.105))) << "freed once object 3 moved";
  EXPECT_EQ(sm.unknownObstacleVoxels().size(), 2u);
  EXPECT_EQ(sm.unknownObstacleVoxels({3}).size(), 1u);
}

// With the scene's camera model, unknown voxels with nothing in front of them are split into
// in view (no return) and outside the camera's view.
TEST(StaticMap, UnknownOutsideTheCameraViewIsCountedApart) {
  auto map = std::make_shared<OccupancyMap>(0.01);  // nothing observed
  world_model::Scene scene;
  world_model::Camera cam;  // 640 x 480, f 525: half-angles about 31 x 24.6 degrees
  // Camera at (0, 0, 1) looking straight down: optical z = -W z, x = W x, y = -W y.
  cam.X_WC = Pose::Identity();
  cam.X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  cam.X_WC.translation() = Vec3(0, 0, 1);
  scene.camera = cam;
  StaticMapConfig c;
  // A row of 10 voxels along x at z 0.105, x from 0.005 to 0.995: at 0.895 m below the camera
  // the image reaches x = 0.895 * 320 / 525 = 0.545 m.
  c.unknown_box_W.min = Vec3(0.0005, 0.0005, 0.1005);
  c.unknown_box_W.max = Vec3(0.9995, 0.0095, 0.1095);
  StaticMap sm(map, scene, Vec3(0, 0, 1), c);
  EXPECT_EQ(sm.counts().unknown, 100u);
  EXPECT_EQ(sm.counts().unobstructed, 55u);  // x 0.005 .. 0.545
  EXPECT_EQ(sm.counts().out_of_view, 45u);
  EXPECT_EQ(sm.counts().obstacles, 0u);
  EXPECT_EQ(sm.counts().assumed_free, 100u);
  const auto a = sm.assumptions({});
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1], "unknown space outside the camera's view assumed free: 45 voxels");
}

}  // namespace
}  // namespace octoclear::tamp
