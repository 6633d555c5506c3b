#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"

namespace wm = octoclear::world_model;

namespace {

wm::Scene clutter(int objects, std::uint64_t seed) {
  wm::GeneratorConfig c = wm::generatorPreset("clutter");
  c.objects = objects;
  c.seed = seed;
  return wm::generateScene(c);
}

}  // namespace

TEST(ClutterGenerator, ThePresetIsListedAndDense) {
  const auto names = wm::generatorPresetNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "clutter"), names.end());
  const wm::GeneratorConfig c = wm::generatorPreset("clutter");
  EXPECT_EQ(c.preset, "clutter");
  EXPECT_EQ(c.shapes.size(), 2u);
  EXPECT_GT(c.touching_fraction, 0.0);
  EXPECT_GT(c.stacked_fraction, 0.0);
}

TEST(ClutterGenerator, ObjectsTouchStackAndObeyTheSceneRules) {
  int stacked = 0, touching = 0, boxes = 0, cylinders = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (int n : {15, 40}) {
      const wm::Scene s = clutter(n, seed);
      ASSERT_EQ(static_cast<int>(s.objects.size()), n);
      EXPECT_NO_THROW(wm::validateScene(s, "clutter"));
      ASSERT_TRUE(s.target_id);
      for (const auto& o : s.objects) {
        ++total;
        (o.shape.type == wm::ShapeType::Box ? boxes : cylinders) += 1;
        // Nothing rests on the target.
        if (o.support_id) {
          EXPECT_NE(*o.support_id, *s.target_id);
        }
        if (o.support_id) {
          ++stacked;
          const wm::MovableObject& below = *s.findObject(*o.support_id);
          EXPECT_FALSE(below.support_id) << "stacks are one level deep";
          const double bottom = o.X_WO.translation().z() - 0.5 * o.shape.height_m;
          EXPECT_NEAR(bottom, below.X_WO.translation().z() + 0.5 * below.shape.height_m, 1e-9);
          // Its axis stands over the support's footprint.
          const Eigen::Vector3d r = o.X_WO.translation() - below.X_WO.translation();
          EXPECT_LT(std::hypot(r.x(), r.y()), below.shape.footprintRadius());
        }
      }
      for (std::size_t i = 0; i < s.objects.size(); ++i)
        for (std::size_t k = 0; k < i; ++k) {
          const auto& a = s.objects[i];
          const auto& b = s.objects[k];
          if (a.support_id || b.support_id) continue;
          const double c = wm::footprintClearance(a, b);
          if (c >= 0.0 && c <= 0.0025) ++touching;
        }
    }
  }
  EXPECT_GT(stacked, total / 12);
  EXPECT_GT(touching, total / 4);
  EXPECT_GT(boxes, total / 4);
  EXPECT_GT(cylinders, total / 4);
}

TEST(ClutterGenerator, IsDeterministicAndGrowsSequentially) {
  EXPECT_EQ(wm::sceneToJson(clutter(30, 11)), wm::sceneToJson(clutter(30, 11)));
  EXPECT_NE(wm::sceneToJson(clutter(30, 11)), wm::sceneToJson(clutter(30, 12)));
  const wm::Scene small = clutter(15, 11), large = clutter(30, 11);
  for (std::size_t i = 0; i < small.objects.size(); ++i) {
    EXPECT_EQ(small.objects[i].X_WO.translation(), large.objects[i].X_WO.translation());
    EXPECT_EQ(small.objects[i].support_id, large.objects[i].support_id);
  }
}

TEST(ClutterGenerator, BadFractionsAndTargetsAreErrors) {
  wm::GeneratorConfig c = wm::generatorPreset("clutter");
  c.touching_fraction = 0.8;
  c.stacked_fraction = 0.4;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = wm::generatorPreset("clutter");
  c.stacked_fraction = NAN;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = wm::generatorPreset("clutter");
  c.target_id = c.objects;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = wm::generatorPreset("clutter");
  c.objects = 400;  // far more than the table holds
  c.max_attempts_per_object = 50;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
}
