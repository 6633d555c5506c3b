// Object parts (a cap on a bottle, a handle beside a mug) join their object; stacked boxes and
// separate small objects stay apart. Hand-built scenes rendered with the Kinect noise.
#include <gtest/gtest.h>

#include "../synthetic_scenes.h"
#include "octoclear/perception/perception.h"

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

}  // namespace
}  // namespace octoclear::perception
