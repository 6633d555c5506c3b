// Object parts (a cap on a bottle, a handle beside a mug, a cup's inner wall) join their
// object; stacked boxes, separate small objects and an object hidden behind a can stay apart. Hand-built scenes rendered with the Kinect noise.
#include <gtest/gtest.h>

#include "../synthetic_scenes.h"
#include "octoclear/perception/evaluation.h"
#include "octoclear/perception/perception.h"
#include "octoclear/world_model/scene_io.h"

#include <cmath>
#include <map>
#include <set>

namespace octoclear::perception {
namespace {

using world_model::MovableObject;

// An object standing on another (its pose lifted by `base_z`).
MovableObject lifted(MovableObject o, double base_z) {
  o.X_WO.translation().z() += base_z;
  return o;
}

int objectsNear(const PerceptionResult& r, double x, double y, double radius) {
  int n = 0;
  for (const auto& o : r.scene.objects) {
    const Vec3 c = o.X_WO.translation();
    n += std::hypot(c.x() - x, c.y() - y) < radius ? 1 : 0;
  }
  return n;
}

TEST(PerceiveParts, ACapOnABottleJoinsTheBottle) {
  // A 4 cm radius, 20 cm bottle with a 1.8 cm radius, 3 cm high cap on top; a lone box apart.
  const auto scene = test::tableScene({test::cylinderAt(0, 0.0, 0.05, 0.04, 0.20),
                                       lifted(test::cylinderAt(1, 0.0, 0.05, 0.018, 0.03), 0.20),
                                       test::boxAt(2, 0.3, 0.0, 0.08, 0.06, 0.12, 0.3)});
  const auto cloud = test::render(scene, true);
  // The cap has fewer than 400 points, so the plain small-segment attach would join it too:
  // turned down here, so the part rule is what is tested.
  PerceptionConfig on;
  on.attach_max_points = 20;
  const PerceptionResult joined = perceive(cloud, on);
  ASSERT_EQ(joined.status, PerceptionStatus::Ok);
  EXPECT_EQ(objectsNear(joined, 0.0, 0.05, 0.08), 1);
  EXPECT_EQ(objectsNear(joined, 0.3, 0.0, 0.08), 1);
  EXPECT_EQ(joined.scene.objects.size(), 2u);
  // The rule is what joins them: without it the cap is an object of its own.
  PerceptionConfig off = on;
  off.part_max_points = 0;
  const PerceptionResult apart = perceive(cloud, off);
  EXPECT_EQ(objectsNear(apart, 0.0, 0.05, 0.08), 2);
}

TEST(PerceiveParts, StackedBoxesAndSmallNeighboursStayApart) {
  // A 10 cm box stacked on a 16 cm box (it rests on the top: an object, not a part), and a
  // small 4 cm cylinder standing on the table against a larger one (touching: 1 cm apart).
  const auto scene = test::tableScene({test::boxAt(0, -0.25, 0.05, 0.16, 0.12, 0.10, 0.0),
                                       lifted(test::boxAt(1, -0.25, 0.05, 0.10, 0.08, 0.08, 0.0), 0.10),
                                       test::cylinderAt(2, 0.2, 0.05, 0.05, 0.15),
                                       test::cylinderAt(3, 0.2, -0.08, 0.02, 0.04)});
  const PerceptionResult r = perceive(test::render(scene, true), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  EXPECT_EQ(r.scene.objects.size(), 4u);
  EXPECT_EQ(objectsNear(r, -0.25, 0.05, 0.06), 2);
  EXPECT_EQ(objectsNear(r, 0.2, 0.05, 0.03), 1);
  EXPECT_EQ(objectsNear(r, 0.2, -0.08, 0.03), 1);
}

TEST(PerceiveParts, WideningLeavesCorrectCylinderFitsAlone) {
  // Cylinders seen well are already as wide as their visible points: the widening must not
  // change them (known radii).
  const auto scene = test::threeObjectScene();
  const PerceptionResult r = perceive(test::render(scene, true), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  for (const auto& o : r.scene.objects) {
    if (o.shape.type != world_model::ShapeType::Cylinder) continue;
    const auto* gt = [&]() -> const MovableObject* {
      for (const auto& g : scene.objects)
        if (std::hypot(g.X_WO.translation().x() - o.X_WO.translation().x(),
                       g.X_WO.translation().y() - o.X_WO.translation().y()) < 0.05)
          return &g;
      return nullptr;
    }();
    ASSERT_NE(gt, nullptr);
    EXPECT_NEAR(o.shape.radius_m, gt->shape.radius_m, 0.006) << "object " << o.id;
  }
}

// An open cup: the cloud of a closed cylinder whose top-cap points are replaced by what a ray
// through the opening meets: the far side of the inner wall (radius - wall), or the inner floor.
world_model::PointCloud hollowOut(world_model::PointCloud cloud, const world_model::Scene& scene,
                                  const MovableObject& cup, double wall_m, double floor_m) {
  const Pose X_WC = scene.camera->X_WC;
  const Vec3 eye = X_WC.translation();
  const Vec2 c = cup.X_WO.translation().head<2>();
  const double h = cup.shape.height_m, ri = cup.shape.radius_m - wall_m;
  for (auto& p : cloud.points) {
    if (!p.isFinite()) continue;
    const Vec3 q_W = X_WC * Vec3(p.x, p.y, p.z);
    if (std::abs(q_W.z() - h) > 0.004 || (q_W.head<2>() - c).norm() > cup.shape.radius_m) continue;
    const Vec3 d = (q_W - eye).normalized();
    // |eye_xy + t d_xy - c| = ri, the far root.
    const Vec2 o = eye.head<2>() - c, dx = d.head<2>();
    const double a = dx.squaredNorm(), b = 2 * o.dot(dx), cc = o.squaredNorm() - ri * ri;
    const double disc = b * b - 4 * a * cc;
    if (disc < 0) continue;
    double t = (-b + std::sqrt(disc)) / (2 * a);
    Vec3 hit = eye + t * d;
    if (hit.z() < floor_m) {
      t = (floor_m - eye.z()) / d.z();
      hit = eye + t * d;
    }
    const Vec3 s_C = X_WC.inverse() * hit;
    p.x = static_cast<float>(s_C.x());
    p.y = static_cast<float>(s_C.y());
    p.z = static_cast<float>(s_C.z());
  }
  return cloud;
}

TEST(PerceiveParts, ACupsInnerWallJoinsTheCup) {
  // A 4 cm radius, 10 cm open cup (3 mm wall) near the robot, seen over its rim; a box apart.
  const auto scene = test::tableScene({test::cylinderAt(0, 0.0, -0.15, 0.04, 0.10),
                                       test::boxAt(1, 0.3, 0.0, 0.08, 0.06, 0.12, 0.3)});
  const auto cloud = hollowOut(test::render(scene, true), scene, scene.objects[0], 0.003, 0.008);
  const PerceptionResult r = perceive(cloud, PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  ASSERT_EQ(r.scene.objects.size(), 2u);
  ASSERT_EQ(objectsNear(r, 0.0, -0.15, 0.06), 1);
  for (const auto& o : r.scene.objects) {
    if (std::hypot(o.X_WO.translation().x(), o.X_WO.translation().y() + 0.15) > 0.06) continue;
    ASSERT_EQ(o.shape.type, world_model::ShapeType::Cylinder);
    EXPECT_NEAR(o.shape.radius_m, 0.04, 0.01);
    // Its points are two parts (outer and inner wall) of one object.
    std::set<int> parts;
    for (std::size_t i = 0; i < r.labels.size(); ++i)
      if (r.labels[i] == 2 + o.id) parts.insert(r.part_labels[i]);
    EXPECT_EQ(parts.size(), 2u);
  }
  // Without the rule the inside is an object of its own, overlapping the cup.
  PerceptionConfig off;
  off.inside_wall_max_residual_m = 0;
  const PerceptionResult apart = perceive(cloud, off);
  EXPECT_EQ(objectsNear(apart, 0.0, -0.15, 0.06), 2);
  EXPECT_EQ(apart.part_labels, apart.labels);
}

TEST(PerceiveParts, AnObjectHiddenBehindACanIsNotItsInside) {
  // A short box 2 cm behind a taller can, the paper's hidden target: its visible part floats
  // above the table, lies behind the can's front and faces the sensor, but on no wall of the can.
  const auto scene = test::tableScene({test::cylinderAt(0, 0.0, -0.05, 0.035, 0.15),
                                       test::boxAt(1, 0.0, 0.04, 0.07, 0.03, 0.10, 0.0),
                                       test::cylinderAt(2, 0.02, 0.09, 0.03, 0.08)});
  const PerceptionResult r = perceive(test::render(scene, true), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  EXPECT_EQ(r.scene.objects.size(), 3u);
  EXPECT_EQ(r.part_labels, r.labels);
}

TEST(PerceiveParts, AMugIsFittedByItsBodyNotItsHandle) {
  // A 4 cm radius mug with a handle on its right: 3 cm out, 1.2 cm thin, 6 cm tall, 2 cm off
  // the table. The handle joins the mug; the circle is fitted to the body, the handle's points
  // left out of it, so the mug is as wide as its body (the gripper opens 9 cm).
  const auto scene = test::tableScene({test::cylinderAt(0, 0.0, -0.15, 0.04, 0.10),
                                       lifted(test::boxAt(1, 0.055, -0.15, 0.03, 0.012, 0.06, 0.0), 0.02),
                                       test::boxAt(2, 0.3, 0.0, 0.08, 0.06, 0.12, 0.3)});
  const PerceptionResult r = perceive(test::render(scene, true), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  ASSERT_EQ(r.scene.objects.size(), 2u);
  ASSERT_EQ(objectsNear(r, 0.0, -0.15, 0.03), 1);
  for (const auto& o : r.scene.objects) {
    const Vec3 c = o.X_WO.translation();
    if (std::hypot(c.x(), c.y() + 0.15) > 0.03) continue;
    ASSERT_EQ(o.shape.type, world_model::ShapeType::Cylinder);
    EXPECT_NEAR(o.shape.radius_m, 0.04, 0.006);
    EXPECT_LT(std::hypot(c.x(), c.y() + 0.15), 0.01) << c.transpose();
  }
}

}  // namespace
}  // namespace octoclear::perception

namespace octoclear::perception {
namespace {

// A cylinder (object 1) standing on a box (object 0), and a cylinder on the table beside them.
world_model::Scene stackScene() {
  auto s = test::tableScene({test::boxAt(0, 0.0, 0.05, 0.16, 0.12, 0.08, 0.3), test::cylinderAt(1, 0.0, 0.05, 0.03, 0.10),
                             test::cylinderAt(2, 0.25, 0.0, 0.035, 0.14)});
  s.objects[1].X_WO = poseFromXYZYaw(0.0, 0.05, 0.08 + 0.05, 0.0);
  s.objects[1].support_id = 0;
  return s;
}

TEST(PerceiveStacks, AnObjectOnAnotherRestsOnItAndStartsAtItsTop) {
  const auto gt = stackScene();
  world_model::validateScene(gt, "stack scene");
  for (bool noise : {false, true}) {
    const world_model::PointCloud cloud = test::render(gt, noise);
    const PerceptionResult r = perceive(cloud, PerceptionConfig{});
    ASSERT_EQ(r.status, PerceptionStatus::Ok);
    std::vector<std::int32_t> labels;
    for (const auto& p : cloud.points) labels.push_back(p.label);
    const auto score = scoreSegmentation(labels, r.labels, GtScheme::Objects, 200);
    int lower = -1, upper = -1, beside = -1;
    for (const auto& m : score.objects) {
      ASSERT_TRUE(m.found) << "object " << m.gt_label - 2 << " noise " << noise;
      (m.gt_label == 2 ? lower : m.gt_label == 3 ? upper : beside) = m.best_segment - 2;
    }
    const auto* up = r.scene.findObject(upper);
    ASSERT_NE(up, nullptr);
    ASSERT_TRUE(up->support_id.has_value()) << "noise " << noise;
    EXPECT_EQ(*up->support_id, lower);
    EXPECT_NEAR(up->X_WO.translation().z() - 0.5 * up->shape.height_m, 0.08, 0.01) << "noise " << noise;
    EXPECT_NEAR(up->shape.height_m, 0.10, 0.015) << "noise " << noise;
    EXPECT_FALSE(r.scene.findObject(lower)->support_id.has_value());
    EXPECT_FALSE(r.scene.findObject(beside)->support_id.has_value());
    EXPECT_NO_THROW(world_model::validateScene(r.scene, "perceived"));
    // Turned off, the upper object stands on the table as before.
    PerceptionConfig off;
    off.stack_min_lift_m = 0.0;
    for (const auto& o : perceive(cloud, off).scene.objects) EXPECT_FALSE(o.support_id.has_value());
  }
}

}  // namespace
}  // namespace octoclear::perception

namespace octoclear::perception {
namespace {

// A cylinder resting on a narrower one (their sides continue each other: no junction parts
// them), a box resting on a larger box turned against it, and a cylinder on the table beside
// them.
world_model::Scene flushStackScene() {
  auto s = test::tableScene({test::cylinderAt(0, -0.15, 0.05, 0.030, 0.10), test::cylinderAt(1, -0.145, 0.05, 0.036, 0.12),
                             test::boxAt(2, 0.15, 0.05, 0.12, 0.08, 0.09, 0.2), test::boxAt(3, 0.15, 0.05, 0.08, 0.06, 0.12, 0.6),
                             test::cylinderAt(4, 0.40, 0.0, 0.035, 0.14)});
  s.objects[1].X_WO = poseFromXYZYaw(-0.145, 0.05, 0.10 + 0.06, 0.0);
  s.objects[1].support_id = 0;
  s.objects[3].X_WO = poseFromXYZYaw(0.15, 0.05, 0.09 + 0.06, 0.6);
  s.objects[3].support_id = 2;
  return s;
}

TEST(PerceiveStacks, AStackSeenAsOneSegmentIsSplitAtTheSupportsTop) {
  const auto gt = flushStackScene();
  world_model::validateScene(gt, "flush stack scene");
  const world_model::PointCloud cloud = test::render(gt, true);
  std::vector<std::int32_t> labels;
  for (const auto& p : cloud.points) labels.push_back(p.label);
  auto found = [&](const PerceptionConfig& cfg, PerceptionResult& r) {
    r = perceive(cloud, cfg);
    EXPECT_EQ(r.status, PerceptionStatus::Ok);
    std::map<int, int> seg_of;  // ground-truth object -> its best segment's object id, when found
    for (const auto& m : scoreSegmentation(labels, r.labels, GtScheme::Objects, 200).objects)
      if (m.found) seg_of[m.gt_label - 2] = m.best_segment - 2;
    return seg_of;
  };
  PerceptionResult r;
  const auto seg_of = found(PerceptionConfig{}, r);
  ASSERT_EQ(seg_of.size(), 5u);
  for (const auto& [upper, lower] : {std::pair{1, 0}, std::pair{3, 2}}) {
    const auto* up = r.scene.findObject(seg_of.at(upper));
    ASSERT_NE(up, nullptr);
    ASSERT_TRUE(up->support_id.has_value()) << "object " << upper;
    EXPECT_EQ(*up->support_id, seg_of.at(lower));
  }
  EXPECT_NO_THROW(world_model::validateScene(r.scene, "perceived"));
  // Without the split (and the depth tests that would cut the cylinders too) they are one
  // segment and the lower one is not found (the boxes stay apart either way: the support's
  // top shows, and meets the upper box concavely).
  PerceptionConfig off;
  off.stack_split_min_step_m = 0.0;
  off.stack_depth_step_m = 0.0;
  off.front_notch_min_depth_m = 0.0;
  PerceptionResult r_off;
  const auto seg_off = found(off, r_off);
  EXPECT_EQ(seg_off.count(0), 0u);
  EXPECT_EQ(seg_off.size(), 4u);
}

}  // namespace
}  // namespace octoclear::perception

namespace octoclear::perception {
namespace {

// A tall cylinder with a shorter box touching it at its side (1 mm apart, below the noise:
// the sensor sees them in contact), and a tall box with a shorter cylinder touching it.
TEST(PerceiveNeighbours, AShorterObjectTouchingATallerOneIsSplitOff) {
  const auto gt = test::tableScene({test::cylinderAt(0, -0.2, 0.1, 0.035, 0.22), test::boxAt(1, -0.129, 0.1, 0.07, 0.07, 0.10, 0.0),
                                    test::boxAt(2, 0.15, 0.1, 0.08, 0.06, 0.20, 0.0), test::cylinderAt(3, 0.226, 0.1, 0.035, 0.09)});
  world_model::validateScene(gt, "touching scene");
  const world_model::PointCloud cloud = test::render(gt, true);
  std::vector<std::int32_t> labels;
  for (const auto& p : cloud.points) labels.push_back(p.label);
  auto found = [&](const PerceptionConfig& cfg) {
    const PerceptionResult r = perceive(cloud, cfg);
    EXPECT_EQ(r.status, PerceptionStatus::Ok);
    std::set<int> ids;
    for (const auto& m : scoreSegmentation(labels, r.labels, GtScheme::Objects, 200).objects)
      if (m.found) ids.insert(m.gt_label - 2);
    return ids;
  };
  EXPECT_EQ(found(PerceptionConfig{}).size(), 4u);
  PerceptionConfig off;
  off.neighbour_split_min_extent_m = 0.0;
  off.stack_depth_step_m = 0.0;
  off.front_notch_min_depth_m = 0.0;  // the fronts of the pairs recede where they meet too
  EXPECT_LT(found(off).size(), 4u);
}

}  // namespace
}  // namespace octoclear::perception
