#include "octoclear/world_model/scene_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <regex>

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/footprint.h"
#include "octoclear/world_model/robot_conventions.h"
#include "octoclear/world_model/scene_io.h"

namespace wm = octoclear::world_model;

namespace {

wm::GeneratorConfig preset(const std::string& name, int objects, std::uint64_t seed) {
  wm::GeneratorConfig c = wm::generatorPreset(name);
  c.objects = objects;
  c.seed = seed;
  return c;
}

// True when another object stands in the straight corridor from the robot's side (-y) of the
// table to the target: a band as wide as the target plus 4 cm per side for the fingers.
bool targetBlockedFromRobotSide(const wm::Scene& s) {
  const wm::MovableObject& t = *s.findObject(*s.target_id);
  const double half_band = t.shape.footprintRadius() + 0.04;
  for (const auto& o : s.objects) {
    if (o.id == t.id) continue;
    const auto p = o.X_WO.translation();
    if (p.y() < t.X_WO.translation().y() && std::abs(p.x() - t.X_WO.translation().x()) < half_band + o.shape.footprintRadius())
      return true;
  }
  return false;
}

// The generator's auto_target_min_corridor_objects measure: for each approach direction (the
// yaw from object `id` towards the hand), the objects whose footprint reaches into the corridor
// from `id` that way (as wide as `id` plus `margin_m` per side); the least of them.
int leastBlockedCorridor(const wm::Scene& s, int id, const std::vector<double>& yaws_rad, double margin_m) {
  const wm::MovableObject& t = *s.findObject(id);
  const double half_band = t.shape.footprintRadius() + margin_m;
  int least = std::numeric_limits<int>::max();
  for (double yaw : yaws_rad) {
    const double dx = std::cos(yaw), dy = std::sin(yaw);
    int n = 0;
    for (const auto& o : s.objects) {
      if (o.id == id) continue;
      const auto r = o.X_WO.translation() - t.X_WO.translation();
      if (r.x() * dx + r.y() * dy > 0.0 && std::abs(r.x() * dy - r.y() * dx) < half_band + o.shape.footprintRadius()) ++n;
    }
    least = std::min(least, n);
  }
  return least;
}

}  // namespace

TEST(SceneGenerator, PresetsHaveTheDocumentedNumbers) {
  const wm::GeneratorConfig d = wm::generatorPreset("default");
  EXPECT_EQ(d.objects, 25);
  EXPECT_EQ(d.shapes.size(), 2u);
  const wm::GeneratorConfig p = wm::generatorPreset("paper");
  EXPECT_EQ(p.objects, 40);
  ASSERT_EQ(p.shapes.size(), 1u);
  EXPECT_EQ(p.shapes[0], wm::ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(p.table.length_m, 1.2);
  EXPECT_DOUBLE_EQ(p.table.width_m, 0.7);
  EXPECT_THROW(wm::generatorPreset("nope"), octoclear::Error);
  const wm::GeneratorConfig k = wm::generatorPreset("paper-counter");
  EXPECT_EQ(k.objects, 40);
  EXPECT_DOUBLE_EQ(k.table.length_m, 1.6);
  EXPECT_DOUBLE_EQ(k.table.width_m, 0.5);
  EXPECT_EQ(k.table.walls, (std::vector<wm::TableEdge>{wm::TableEdge::PlusY}));
}

// The counter's target stands 0.20-0.35 m behind the front edge (within a side reach, with
// clutter in front of it), and the wall is written into the scene.
TEST(SceneGenerator, CounterTargetIsWithinReachBehindTheFrontRow) {
  int in_band = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const wm::Scene s = wm::generateScene(preset("paper-counter", 25, seed));
    ASSERT_EQ(s.table.walls.size(), 1u);
    ASSERT_TRUE(s.target_id.has_value());
    const double depth = s.findObject(*s.target_id)->X_WO.translation().y() + 0.5 * s.table.width_m;
    if (depth >= 0.20 - 1e-9 && depth <= 0.35 + 1e-9) ++in_band;
    EXPECT_NO_THROW(wm::validateScene(s));
    EXPECT_EQ(wm::sceneFromJson(wm::sceneToJson(s), "counter").table.walls, s.table.walls);
  }
  EXPECT_EQ(in_band, 20);  // 25 objects always leave one in the band
  wm::GeneratorConfig c = wm::generatorPreset("paper-counter");
  c.auto_target_max_y_fraction = -0.5;  // below the minimum
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
}

// table1: the robot works from the -y long side only (recorded in the scene), every object
// stands wholly on the table, the target is the most blocked object of the reachable band, and
// the same seed gives the same scene.
TEST(SceneGenerator, Table1WorksFromOneSideWithTheTargetAtTheBack) {
  const wm::GeneratorConfig c = wm::generatorPreset("table1");
  EXPECT_EQ(c.objects, 40);
  ASSERT_EQ(c.shapes.size(), 1u);
  EXPECT_EQ(c.shapes[0], wm::ShapeType::Cylinder);
  EXPECT_LE(2.0 * c.cylinder_radius_m.max_m, 0.09) << "within the gripper's opening";
  EXPECT_TRUE(c.auto_target_most_blocked);
  ASSERT_EQ(c.auto_target_approach_yaws_rad.size(), 2u);
  EXPECT_NEAR(c.auto_target_approach_yaws_rad[0], -2.0 * M_PI / 3.0, 1e-12);
  EXPECT_NEAR(c.auto_target_approach_yaws_rad[1], -M_PI / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.auto_target_corridor_margin_m, 0.06);
  const double hy = 0.5 * c.table.width_m;
  for (int objects : {15, 40}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const wm::Scene s = wm::generateScene(preset("table1", objects, seed));
      ASSERT_EQ(static_cast<int>(s.objects.size()), objects);
      EXPECT_EQ(s.table.base_edges, (std::vector<wm::TableEdge>{wm::TableEdge::MinusY}));
      EXPECT_TRUE(s.table.walls.empty());
      EXPECT_LT(s.robot.base.y, -hy) << "the home base stands off the -y side";
      for (const auto& o : s.objects) EXPECT_GE(wm::supportMargin(s.table, o), c.edge_margin_m - 1e-9);
      ASSERT_TRUE(s.target_id.has_value());
      const double y = s.findObject(*s.target_id)->X_WO.translation().y();
      EXPECT_GE(y, c.auto_target_min_y_fraction * hy - 1e-9) << objects << " objects, seed " << seed;
      EXPECT_LE(y, c.auto_target_max_y_fraction * hy + 1e-9) << objects << " objects, seed " << seed;
      // The most blocked object of the band: its least blocked side-grasp approach from the -y
      // half-plane has as many objects in its corridor as any object of the band has.
      auto blocked = [&](int id) { return leastBlockedCorridor(s, id, {-2.0 * M_PI / 3.0, -M_PI / 3.0}, 0.06); };
      int best = 0;
      for (const auto& o : s.objects) {
        const double oy = o.X_WO.translation().y();
        if (oy >= c.auto_target_min_y_fraction * hy && oy <= c.auto_target_max_y_fraction * hy)
          best = std::max(best, blocked(o.id));
      }
      EXPECT_EQ(blocked(*s.target_id), best) << objects << " objects, seed " << seed;
      if (objects == 40) {
        EXPECT_GE(blocked(*s.target_id), 3) << "seed " << seed;
      }
      EXPECT_NO_THROW(wm::validateScene(s));
      const std::string text = wm::sceneToJson(s);
      EXPECT_EQ(wm::sceneFromJson(text, "table1").table.base_edges, s.table.base_edges);
      EXPECT_EQ(text, wm::sceneToJson(wm::generateScene(preset("table1", objects, seed))));
    }
  }
  // The `paper` scenes are untouched: no base edges there.
  EXPECT_TRUE(wm::generateScene(preset("paper", 40, 7)).table.base_edges.empty());
  EXPECT_EQ(wm::sceneToJson(wm::generateScene(preset("paper", 40, 7))).find("base_edges"), std::string::npos);
}

TEST(SceneGenerator, NoOverlapMinGapOnTable) {
  for (const char* name : {"default", "paper", "table1"}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const wm::GeneratorConfig c = wm::generatorPreset(name);
      wm::GeneratorConfig cs = c;
      cs.seed = seed;
      const wm::Scene s = wm::generateScene(cs);
      ASSERT_EQ(static_cast<int>(s.objects.size()), c.objects) << name << " seed " << seed;
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const wm::MovableObject& o = s.objects[i];
        EXPECT_EQ(o.id, static_cast<int>(i));
        EXPECT_EQ(o.name, "object" + std::to_string(i));
        EXPECT_DOUBLE_EQ(o.X_WO.translation().z(), 0.5 * o.shape.height_m);
        EXPECT_GE(wm::supportMargin(s.table, o), c.edge_margin_m - 1e-9) << name << " seed " << seed << " object " << i;
        EXPECT_TRUE(wm::isUpright(o));
        if (std::string(name) != "default") {
          EXPECT_EQ(o.shape.type, wm::ShapeType::Cylinder);
        }
        for (std::size_t k = 0; k < i; ++k)
          EXPECT_GE(wm::footprintClearance(o, s.objects[k]), c.min_gap_m) << name << " seed " << seed << " " << i << "/" << k;
      }
      EXPECT_NO_THROW(wm::validateScene(s));
    }
  }
}

TEST(SceneGenerator, DefaultPresetMixesShapes) {
  const wm::Scene s = wm::generateScene(wm::generatorPreset("default"));
  int boxes = 0;
  for (const auto& o : s.objects) boxes += o.shape.type == wm::ShapeType::Box ? 1 : 0;
  EXPECT_GT(boxes, 0);
  EXPECT_LT(boxes, 25);
}

TEST(SceneGenerator, Deterministic) {
  const std::string a = wm::sceneToJson(wm::generateScene(preset("paper", 40, 7)));
  const std::string b = wm::sceneToJson(wm::generateScene(preset("paper", 40, 7)));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, wm::sceneToJson(wm::generateScene(preset("paper", 40, 8))));
}

TEST(SceneGenerator, SmallerSceneIsAPrefix) {
  const wm::Scene big = wm::generateScene(preset("paper", 40, 3));
  const wm::Scene small = wm::generateScene(preset("paper", 15, 3));
  ASSERT_EQ(small.objects.size(), 15u);
  for (std::size_t i = 0; i < 15; ++i) EXPECT_TRUE(big.objects[i].X_WO.matrix() == small.objects[i].X_WO.matrix());
}

TEST(SceneGenerator, CannotFitSaysHowManyFitted) {
  wm::GeneratorConfig c = preset("paper", 400, 1);
  c.max_attempts_per_object = 300;
  std::string msg;
  try {
    wm::generateScene(c);
    FAIL() << "400 cylinders cannot fit on a 1.2 x 0.7 m table";
  } catch (const octoclear::Error& e) {
    msg = e.what();
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(msg, m, std::regex("only ([0-9]+) fitted"))) << msg;
  const int fitted = std::stoi(m[1]);
  EXPECT_GT(fitted, 40);
  EXPECT_LT(fitted, 400);
  // Placement is sequential, so exactly that many fit with the same seed.
  c.objects = fitted;
  EXPECT_EQ(static_cast<int>(wm::generateScene(c).objects.size()), fitted);
}

TEST(SceneGenerator, AutoTargetIsInTheFarHalfAndDeterministic) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const wm::Scene s = wm::generateScene(preset("paper", 25, seed));
    ASSERT_TRUE(s.target_id.has_value());
    EXPECT_GE(s.findObject(*s.target_id)->X_WO.translation().y(), 0.0);
    EXPECT_EQ(s.generator->target_choice, "auto");
    EXPECT_EQ(wm::generateScene(preset("paper", 25, seed)).target_id, s.target_id);
  }
}

TEST(SceneGenerator, GivenTargetIsRecordedAndChecked) {
  wm::GeneratorConfig c = preset("paper", 15, 2);
  c.target_id = 4;
  const wm::Scene s = wm::generateScene(c);
  EXPECT_EQ(s.target_id, 4);
  EXPECT_EQ(s.generator->target_choice, "given");
  c.target_id = 15;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
}

TEST(SceneGenerator, RobotAndHeadCameraFollowTheConventions) {
  const wm::Scene s = wm::generateScene(preset("paper", 15, 1));
  EXPECT_DOUBLE_EQ(s.robot.base.x, 0.0);
  EXPECT_DOUBLE_EQ(s.robot.base.y, -0.35 - wm::kBaseStandoffFromTableEdge_m);
  EXPECT_DOUBLE_EQ(s.robot.base.yaw, M_PI / 2);
  ASSERT_TRUE(s.camera.has_value());
  const octoclear::Vec3 eye = s.camera->X_WC.translation();
  EXPECT_NEAR(eye.x(), 0.0, 1e-12);
  EXPECT_NEAR(eye.y(), -0.35 - 0.45 + 0.05, 1e-12);
  EXPECT_NEAR(eye.z(), 1.55 - 0.74, 1e-12);
  // The optical axis goes through the table centre, image x points to W's +x (the robot's
  // right), image y points downwards.
  const octoclear::Vec3 centre_C = s.camera->X_WC.inverse() * octoclear::Vec3::Zero();
  EXPECT_NEAR(centre_C.x(), 0.0, 1e-12);
  EXPECT_NEAR(centre_C.y(), 0.0, 1e-12);
  EXPECT_GT(centre_C.z(), 0.0);
  EXPECT_NEAR(s.camera->X_WC.linear().col(0).x(), 1.0, 1e-12);
  EXPECT_LT(s.camera->X_WC.linear().col(1).z(), 0.0);
}

TEST(SceneGenerator, FarTargetIsUsuallyBlockedAtFortyObjects) {
  int blocked = 0;
  const int n = 30;
  for (std::uint64_t seed = 1; seed <= n; ++seed)
    blocked += targetBlockedFromRobotSide(wm::generateScene(preset("paper", 40, seed))) ? 1 : 0;
  EXPECT_GE(blocked, static_cast<int>(0.8 * n)) << blocked << " of " << n;
  RecordProperty("blocked_of_30", blocked);
}

TEST(SceneGenerator, RejectsBadConfig) {
  wm::GeneratorConfig c = wm::generatorPreset("default");
  c.objects = -1;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = wm::generatorPreset("default");
  c.shapes.clear();
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = wm::generatorPreset("default");
  c.cylinder_radius_m = {0.05, 0.01};
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  EXPECT_THROW(wm::shapeTypeFromName("sphere"), octoclear::Error);
}

TEST(SceneGenerator, EmptySceneHasNoTarget) {
  const wm::Scene s = wm::generateScene(preset("paper", 0, 1));
  EXPECT_TRUE(s.objects.empty());
  EXPECT_FALSE(s.target_id.has_value());
}

// The corridor rule needs at least one approach direction and a finite, non-negative margin.
TEST(SceneGenerator, CorridorRuleConfigIsChecked) {
  wm::GeneratorConfig c = preset("table1", 15, 1);
  c.auto_target_approach_yaws_rad.clear();
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = preset("table1", 15, 1);
  c.auto_target_corridor_margin_m = -0.01;
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c = preset("table1", 15, 1);
  c.auto_target_approach_yaws_rad = {std::nan("")};
  EXPECT_THROW(wm::generateScene(c), octoclear::Error);
  c.auto_target_most_blocked = false;  // the rule is off: the directions are not used
  c.auto_target_approach_yaws_rad.clear();
  EXPECT_NO_THROW(wm::generateScene(c));
}
