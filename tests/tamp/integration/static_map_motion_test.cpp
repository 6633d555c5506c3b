// The static map on the real motion level: a wall of unassigned voxels, unknown space and an
// object's shadow block an arm path exactly as the policy says, and a moved object's shadow
// stops blocking and becomes a recorded assumption.
#include <gtest/gtest.h>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/static_map.h"
#include "octoclear/world_model/occupancy_map.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear_test_paths.h"

namespace octoclear::tamp {
namespace {

using world_model::OccupancyMap;

struct Fixture {
  world_model::Scene scene;
  RobotMotionConfig mc;
  WorldState w;
  ArmTrajectory path;
  Vec3 M = Vec3::Zero();  ///< the TCP halfway along the path
};

Fixture makeFixture() {
  Fixture f;
  auto gc = world_model::generatorPreset("paper");
  gc.objects = 1;
  gc.seed = 1;
  f.scene = world_model::generateScene(gc);
  f.scene.objects.clear();
  f.mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / f.scene.robot.urdf;
  auto plain = makeRobotMotion(f.scene, f.mc);
  f.w = initialWorldState(f.scene, *plain);
  // The first short joint move from ready that is collision free without a map.
  const std::vector<double> q0 = plain->readyConfiguration();
  for (std::size_t j = 0; j < q0.size() && f.path.empty(); ++j)
    for (double d : {0.4, -0.4, 0.8, -0.8}) {
      std::vector<double> q1 = q0, qm = q0;
      q1[j] += d;
      qm[j] += d / 2;
      ArmTrajectory t;
      t.waypoints = {q0, q1};
      if (!plain->checkArmPath(f.w, t).free()) continue;
      f.path = t;
      f.M = plain->tcpPose(f.w.base, qm).translation();
      break;
    }
  return f;
}

std::shared_ptr<const StaticMap> staticMap(const Fixture& f, std::shared_ptr<OccupancyMap> map,
                                           const world_model::Scene& scene, const Vec3& sensor,
                                           UnknownSpacePolicy policy, double box_half_m,
                                           bool unobstructed_free = true) {
  StaticMapConfig c;
  c.unknown_space = policy;
  c.unobstructed_free = unobstructed_free;
  c.unknown_box_W.min = f.M - Vec3::Constant(box_half_m);
  c.unknown_box_W.max = f.M + Vec3::Constant(box_half_m);
  return std::make_shared<StaticMap>(map, scene, sensor, c);
}

TEST(StaticMapMotion, PathIsFreeWithoutAMap) {
  const Fixture f = makeFixture();
  ASSERT_FALSE(f.path.empty()) << "no free joint move from ready";
  auto plain = makeRobotMotion(f.scene, f.mc);
  EXPECT_TRUE(plain->checkArmPath(f.w, f.path).free());
}

TEST(StaticMapMotion, WallOfUnassignedVoxelsBlocksThePath) {
  const Fixture f = makeFixture();
  ASSERT_FALSE(f.path.empty());
  auto map = std::make_shared<OccupancyMap>(0.01);
  std::vector<Vec3> pts;
  for (double dy = -0.06; dy <= 0.06 + 1e-9; dy += 0.005)
    for (double dz = -0.06; dz <= 0.06 + 1e-9; dz += 0.005) pts.push_back(f.M + Vec3(0, dy, dz));
  const Vec3 sensor = f.M + Vec3(0.8, 0, 0);
  map->insertCloud(pts, {}, sensor, {});
  RobotMotionConfig mc = f.mc;
  mc.static_map = staticMap(f, map, f.scene, sensor, UnknownSpacePolicy::Free, 0.02);
  auto motion = makeRobotMotion(f.scene, mc);
  EXPECT_TRUE(motion->checkArmPath(f.w, f.path).hits_static);
}

TEST(StaticMapMotion, UnknownSpaceBlocksUnderObstacleOnly) {
  const Fixture f = makeFixture();
  ASSERT_FALSE(f.path.empty());
  auto map = std::make_shared<OccupancyMap>(0.01);  // nothing seen
  RobotMotionConfig mc = f.mc;
  // Nothing was seen at all: strict mode (every unknown voxel not seen free blocks); by default
  // unknown space with nothing in front of it is assumed free.
  mc.static_map = staticMap(f, map, f.scene, f.M + Vec3(0, 0, 1), UnknownSpacePolicy::Obstacle, 0.03, false);
  EXPECT_TRUE(makeRobotMotion(f.scene, mc)->checkArmPath(f.w, f.path).hits_static);
  mc.static_map = staticMap(f, map, f.scene, f.M + Vec3(0, 0, 1), UnknownSpacePolicy::Obstacle, 0.03);
  EXPECT_TRUE(makeRobotMotion(f.scene, mc)->checkArmPath(f.w, f.path).free());
  mc.static_map = staticMap(f, map, f.scene, f.M + Vec3(0, 0, 1), UnknownSpacePolicy::Free, 0.03);
  auto optimistic = makeRobotMotion(f.scene, mc);
  EXPECT_TRUE(optimistic->checkArmPath(f.w, f.path).free());
  const auto a = optimistic->assumptions({f.w});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].find("unknown space assumed free"), std::string::npos);
}

TEST(StaticMapMotion, ShadowBlocksUntilTheObjectIsMovedAndThePlanSaysSo) {
  const Fixture f = makeFixture();
  ASSERT_FALSE(f.path.empty());
  world_model::Scene scene = f.scene;
  world_model::MovableObject o;
  o.id = 5;
  o.shape = world_model::Shape::box(0.14, 0.14, 0.10);
  o.X_WO = Pose::Identity();
  o.X_WO.translation() = f.M + Vec3(0, 0, 0.30);
  scene.objects.push_back(o);
  auto map = std::make_shared<OccupancyMap>(0.01);
  std::vector<Vec3> pts;
  std::vector<int> labels;
  for (double dx = -0.06; dx <= 0.06 + 1e-9; dx += 0.005)
    for (double dy = -0.06; dy <= 0.06 + 1e-9; dy += 0.005) {
      pts.push_back(f.M + Vec3(dx, dy, 0.35));
      labels.push_back(world_model::ownerOfObject(5));
    }
  const Vec3 sensor = f.M + Vec3(0, 0, 1.2);
  map->insertCloud(pts, labels, sensor, {});
  RobotMotionConfig mc = f.mc;
  auto sm = staticMap(f, map, scene, sensor, UnknownSpacePolicy::Obstacle, 0.03);
  ASSERT_GT(sm->shadowSize(5), 0u);
  EXPECT_EQ(sm->shadowSize(5), sm->unknownVoxels()) << "the whole box lies in the shadow";
  mc.static_map = sm;
  auto motion = makeRobotMotion(scene, mc);
  WorldState here = initialWorldState(scene, *motion);
  // The shadow belongs to OBJECT5: the path is blocked by that object (the planner learns to
  // move it), not by the static map.
  const PathCheck c = motion->checkArmPath(here, f.path);
  EXPECT_FALSE(c.hits_static);
  EXPECT_EQ(c.colliding_ids, std::vector<int>{5}) << "the shadow of OBJECT5";
  WorldState moved = here;
  moved.X_WO[5].translation() = f.M + Vec3(0, 0, 2.0);  // carried away
  EXPECT_TRUE(motion->checkArmPath(moved, f.path).free());
  EXPECT_EQ(motion->checkArmPath(here, f.path).colliding_ids, std::vector<int>{5}) << "back in place: hidden again";
  EXPECT_TRUE(motion->assumptions({here}).empty());
  const auto a = motion->assumptions({here, moved, here});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], "space hidden by OBJECT5 assumed free after it was moved: " +
                      std::to_string(sm->shadowSize(5)) + " voxels");
}

}  // namespace
}  // namespace octoclear::tamp
