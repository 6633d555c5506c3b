#include "octoclear/world_model/scene_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear_test_paths.h"

namespace wm = octoclear::world_model;
using octoclear::Error;
using nlohmann::json;

namespace {

// A hand-built valid scene: a 1.2 x 0.8 table, a cylinder, a box, a camera and a target.
wm::Scene makeScene() {
  wm::Scene s;
  s.table.length_m = 1.2;
  s.table.width_m = 0.8;
  s.table.height_m = 0.72;
  s.table.thickness_m = 0.03;
  wm::MovableObject a;
  a.id = 0;
  a.name = "object0";
  a.shape = wm::Shape::cylinder(0.04, 0.12);
  a.X_WO = octoclear::poseFromXYZYaw(0.1, 0.2, 0.06, 0.0);
  a.color = {200, 10, 20};
  wm::MovableObject b;
  b.id = 1;
  b.name = "object1";
  b.shape = wm::Shape::box(0.1, 0.06, 0.2);
  b.X_WO = octoclear::poseFromXYZYaw(-0.3, -0.1, 0.1, 0.7);
  b.color = {1, 2, 3};
  s.objects = {a, b};
  s.robot.base = {0.0, -0.85, M_PI / 2};
  wm::Camera cam;
  cam.X_WC = octoclear::poseFromXYZYaw(0.0, -0.8, 0.8, 0.3);
  s.camera = cam;
  s.target_id = 1;
  return s;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an octoclear::Error";
  return "";
}

std::string loadMessage(const json& j) {
  return messageOf([&] { wm::sceneFromJson(j.dump(2), "bad.json"); });
}

json validJson() { return json::parse(wm::sceneToJson(makeScene())); }

void expectMentions(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

}  // namespace

TEST(SceneIo, ValidSceneLoads) {
  const wm::Scene s = wm::sceneFromJson(wm::sceneToJson(makeScene()), "ok.json");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[1].shape.type, wm::ShapeType::Box);
  ASSERT_TRUE(s.target_id.has_value());
  EXPECT_EQ(*s.target_id, 1);
}

TEST(SceneIo, RoundTripIsExact) {
  wm::Scene s = makeScene();
  // Awkward doubles: shortest forms do not exist for these, so only exact printing survives.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  s.objects[0].X_WO.translation().x() += u(rng);
  s.objects[0].X_WO.translation().y() = 1.0 / 3.0;
  s.objects[1].X_WO = octoclear::poseFromXYZYaw(-0.3 + u(rng), -0.1 + u(rng), 0.1, 2.0 / 3.0);
  s.objects[1].confidence = 0.1 + 0.2;
  s.objects[1].point_count = 1234;
  s.objects[1].fit_residual_m = 1e-300;
  s.camera->X_WC = octoclear::poseFromXYZYaw(0.0, -0.8, 0.8, 0.3) *
                   Eigen::Isometry3d(Eigen::AngleAxisd(-2.1, octoclear::Vec3(1, 0.2, 0.1).normalized()));
  s.table.support_polygon_W = {{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.4}, {-0.6, 0.4}};
  wm::GeneratorInfo g;
  g.preset = "paper";
  g.seed = 18446744073709551615ull;
  g.requested_objects = 2;
  g.min_gap_m = 0.015;
  g.shapes = {"cylinder", "box"};
  g.cloud_file = "cloud.pcd";
  s.generator = g;
  wm::PerceptionInfo p;
  p.cloud_file = "x.pcd";
  p.table_plane_S = Eigen::Vector4d(0.01, -0.7, -0.71, 1.1);
  p.unknown_fraction = 0.3;
  p.warnings = {"w1", "ünïcode"};
  s.perception = p;
  s.static_map_file = "map.bt";

  const std::string text = wm::sceneToJson(s);
  const wm::Scene t = wm::sceneFromJson(text, "rt.json");
  ASSERT_EQ(t.objects.size(), s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_TRUE(t.objects[i].X_WO.matrix() == s.objects[i].X_WO.matrix()) << i;  // bit-exact
    EXPECT_EQ(t.objects[i].shape.radius_m, s.objects[i].shape.radius_m);
    EXPECT_EQ(t.objects[i].color, s.objects[i].color);
    EXPECT_EQ(t.objects[i].confidence, s.objects[i].confidence);
    EXPECT_EQ(t.objects[i].fit_residual_m, s.objects[i].fit_residual_m);
    EXPECT_EQ(t.objects[i].point_count, s.objects[i].point_count);
  }
  EXPECT_TRUE(t.camera->X_WC.matrix() == s.camera->X_WC.matrix());
  EXPECT_EQ(t.table.support_polygon_W, s.table.support_polygon_W);
  EXPECT_EQ(t.generator->seed, g.seed);
  EXPECT_EQ(t.generator->shapes, g.shapes);
  EXPECT_EQ(t.perception->warnings, p.warnings);
  EXPECT_TRUE(t.perception->table_plane_S == p.table_plane_S);
  EXPECT_EQ(t.static_map_file, "map.bt");
  // And the text itself is a fixed point.
  EXPECT_EQ(wm::sceneToJson(t), text);
}

TEST(SceneIo, SaveAndLoadFile) {
  const auto dir = octoclear::test::scratchDir("scene_io_file");
  wm::saveScene(dir / "scene.json", makeScene());
  const wm::Scene t = wm::loadScene(dir / "scene.json");
  EXPECT_EQ(wm::sceneToJson(t), wm::sceneToJson(makeScene()));
  const std::string msg = messageOf([&] { wm::loadScene(dir / "absent.json"); });
  expectMentions(msg, {"absent.json"});
}

TEST(SceneIo, RejectsMissingField) {
  json j = validJson();
  j["objects"][1]["shape"].erase("size_y_m");
  expectMentions(loadMessage(j), {"bad.json", "object 1", "objects[1].shape.size_y_m", "missing"});
}

TEST(SceneIo, RejectsMissingTopLevelField) {
  json j = validJson();
  j.erase("table");
  expectMentions(loadMessage(j), {"bad.json", "'table'", "missing"});
}

TEST(SceneIo, RejectsUnknownField) {
  json j = validJson();
  j["objects"][0]["colour"] = "red";
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].colour", "unknown field"});
}

TEST(SceneIo, RejectsFieldOfTheOtherShape) {
  json j = validJson();
  j["objects"][0]["shape"]["size_x_m"] = 0.1;  // a cylinder has no size_x_m
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].shape.size_x_m", "unknown field"});
}

TEST(SceneIo, RejectsWrongType) {
  json j = validJson();
  j["objects"][1]["shape"]["height_m"] = "tall";
  expectMentions(loadMessage(j), {"bad.json", "object 1", "objects[1].shape.height_m", "expected a number"});
}

TEST(SceneIo, RejectsZeroDimension) {
  json j = validJson();
  j["objects"][0]["shape"]["radius_m"] = 0.0;
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].shape.radius_m", "> 0"});
}

TEST(SceneIo, RejectsNegativeDimension) {
  json j = validJson();
  j["objects"][1]["shape"]["size_x_m"] = -0.1;
  expectMentions(loadMessage(j), {"bad.json", "object 1", "objects[1].shape.size_x_m", "> 0", "-0.1"});
}

TEST(SceneIo, RejectsNonPositiveTableDimension) {
  json j = validJson();
  j["table"]["width_m"] = -0.8;
  expectMentions(loadMessage(j), {"bad.json", "table.width_m", "> 0"});
}

TEST(SceneIo, RejectsOverlap) {
  json j = validJson();
  // Put the box 5 cm right of the cylinder: the cylinder (r = 4 cm) and the box's half width
  // (>= 3 cm) overlap.
  j["objects"][1]["X_WO"]["translation_m"] = {0.15, 0.2, 0.1};
  expectMentions(loadMessage(j), {"bad.json", "object 1", "overlaps object 0", "objects[1].X_WO"});
}

TEST(SceneIo, TouchingIsNotOverlap) {
  wm::Scene s = makeScene();
  s.objects[1].shape = wm::Shape::cylinder(0.05, 0.2);
  s.objects[1].X_WO = octoclear::poseFromXYZYaw(0.1 + 0.09, 0.2, 0.1, 0.0);  // exactly r0 + r1 apart
  EXPECT_NO_THROW(wm::validateScene(s));
}

TEST(SceneIo, RejectsOffTable) {
  json j = validJson();
  // Table half width is 0.4; a cylinder of radius 0.04 at y = 0.38 sticks out by 2 cm.
  j["objects"][0]["X_WO"]["translation_m"] = {0.1, 0.38, 0.06};
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].X_WO", "off the table", "0.02"});
}

TEST(SceneIo, RejectsFloatingObject) {
  json j = validJson();
  j["objects"][0]["X_WO"]["translation_m"] = {0.1, 0.2, 0.3};
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].X_WO.translation_m", "table top"});
}

TEST(SceneIo, RejectsTiltedObject) {
  wm::Scene s = makeScene();
  s.objects[0].X_WO.linear() = Eigen::AngleAxisd(0.2, octoclear::Vec3::UnitX()).toRotationMatrix();
  expectMentions(messageOf([&] { wm::validateScene(s, "t.json"); }), {"t.json", "object 0", "upright"});
}

TEST(SceneIo, RejectsNonRotation) {
  json j = validJson();
  j["objects"][0]["X_WO"]["rotation"][0] = {2.0, 0.0, 0.0};
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].X_WO.rotation", "rotation matrix"});
}

TEST(SceneIo, RejectsDuplicateIds) {
  json j = validJson();
  j["objects"][1]["id"] = 0;
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[1].id", "duplicate id 0"});
}

TEST(SceneIo, RejectsNegativeId) {
  json j = validJson();
  j["objects"][1]["id"] = -4;
  expectMentions(loadMessage(j), {"bad.json", "objects[1].id", "[0,"});
}

TEST(SceneIo, RejectsWrongFormatVersion) {
  json j = validJson();
  j["format"] = "octoclear.scene/2";
  expectMentions(loadMessage(j), {"bad.json", "'format'", "octoclear.scene/2", "octoclear.scene/1"});
}

TEST(SceneIo, RejectsMissingFormat) {
  json j = validJson();
  j.erase("format");
  expectMentions(loadMessage(j), {"bad.json", "'format'", "missing"});
}

TEST(SceneIo, RejectsUnknownTarget) {
  json j = validJson();
  j["target_id"] = 9;
  expectMentions(loadMessage(j), {"bad.json", "'target_id'", "object 9"});
}

TEST(SceneIo, RejectsBadCamera) {
  json j = validJson();
  j["camera"]["max_range_m"] = 0.3;  // below min_range_m = 0.4
  expectMentions(loadMessage(j), {"bad.json", "camera.max_range_m", "min_range_m"});
}

TEST(SceneIo, RejectsDuplicateKey) {
  std::string text = wm::sceneToJson(makeScene());
  const auto pos = text.find("\"radius_m\"");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos, "\"radius_m\": 0.05, ");
  expectMentions(messageOf([&] { wm::sceneFromJson(text, "dup.json"); }), {"dup.json", "duplicate key 'radius_m'", "shape"});
}

TEST(SceneIo, RejectsInvalidJsonWithLine) {
  std::string text = wm::sceneToJson(makeScene());
  text.resize(text.size() / 2);  // truncated file
  expectMentions(messageOf([&] { wm::sceneFromJson(text, "cut.json"); }), {"cut.json", "not valid JSON", "line"});
}

TEST(SceneIo, RejectsNonConvexSupportPolygon) {
  wm::Scene s = makeScene();
  s.table.support_polygon_W = {{-0.5, -0.3}, {0.5, -0.3}, {0.0, 0.0}, {0.5, 0.3}, {-0.5, 0.3}};
  expectMentions(messageOf([&] { wm::validateScene(s, "p.json"); }), {"p.json", "table.support_polygon_W", "convex"});
}

TEST(SceneIo, SupportPolygonLimitsPlacement) {
  wm::Scene s = makeScene();
  // A triangle covering the left part of the table; the cylinder at (0.1, 0.2) is outside it.
  s.table.support_polygon_W = {{-0.6, -0.4}, {0.0, -0.4}, {-0.6, 0.4}};
  s.objects.resize(1);
  s.target_id.reset();
  expectMentions(messageOf([&] { wm::validateScene(s, "p.json"); }), {"object 0", "off the table"});
}

TEST(SceneIo, WallsRoundTripAndAreLeftOutWhenNone) {
  wm::Scene s = makeScene();
  EXPECT_EQ(wm::sceneToJson(s).find("walls"), std::string::npos);  // older files stay as they were
  s.table.walls = {wm::TableEdge::PlusY, wm::TableEdge::MinusX};
  const std::string text = wm::sceneToJson(s);
  EXPECT_NE(text.find("\"walls\": [\"+y\", \"-x\"]"), std::string::npos) << text;
  const wm::Scene back = wm::sceneFromJson(text, "walls.json");
  EXPECT_EQ(back.table.walls, s.table.walls);
  EXPECT_EQ(wm::sceneToJson(back), text);
}

TEST(SceneIo, RejectsBadWalls) {
  json j = json::parse(wm::sceneToJson(makeScene()));
  j["table"]["walls"] = {"+y", "back"};
  std::string m = loadMessage(j);
  EXPECT_NE(m.find("bad.json"), std::string::npos) << m;
  EXPECT_NE(m.find("table.walls[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("\"back\""), std::string::npos) << m;
  j["table"]["walls"] = {"+y", "+y"};
  m = loadMessage(j);
  EXPECT_NE(m.find("table.walls[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("twice"), std::string::npos) << m;
  j["table"]["walls"] = "+y";
  EXPECT_NE(loadMessage(j).find("expected an array"), std::string::npos);
  // The robot stands on the -y side: a wall there would shut it out.
  j["table"]["walls"] = {"+x", "-y"};
  m = loadMessage(j);
  EXPECT_NE(m.find("table.walls[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("between the table and the robot"), std::string::npos) << m;
}

TEST(SceneIo, BaseEdgesRoundTripAndAreLeftOutWhenNone) {
  wm::Scene s = makeScene();
  EXPECT_EQ(wm::sceneToJson(s).find("base_edges"), std::string::npos);  // older files stay as they were
  for (auto e : {wm::TableEdge::MinusX, wm::TableEdge::PlusX, wm::TableEdge::MinusY, wm::TableEdge::PlusY})
    EXPECT_TRUE(wm::baseMayStandAt(s.table, e)) << "no list: every open edge";
  s.table.base_edges = {wm::TableEdge::MinusY};
  const std::string text = wm::sceneToJson(s);
  EXPECT_NE(text.find("\"base_edges\": [\"-y\"]"), std::string::npos) << text;
  const wm::Scene back = wm::sceneFromJson(text, "edges.json");
  EXPECT_EQ(back.table.base_edges, s.table.base_edges);
  EXPECT_EQ(wm::sceneToJson(back), text);
  EXPECT_TRUE(wm::baseMayStandAt(back.table, wm::TableEdge::MinusY));
  EXPECT_FALSE(wm::baseMayStandAt(back.table, wm::TableEdge::PlusY));
  EXPECT_FALSE(wm::baseMayStandAt(back.table, wm::TableEdge::MinusX));
  s.table.base_edges.clear();
  s.table.walls = {wm::TableEdge::PlusX};
  EXPECT_FALSE(wm::baseMayStandAt(s.table, wm::TableEdge::PlusX)) << "never at a wall";
}

TEST(SceneIo, RejectsBadBaseEdges) {
  json j = json::parse(wm::sceneToJson(makeScene()));
  j["table"]["base_edges"] = {"-y", "front"};
  std::string m = loadMessage(j);
  EXPECT_NE(m.find("bad.json"), std::string::npos) << m;
  EXPECT_NE(m.find("table.base_edges[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("\"front\""), std::string::npos) << m;
  j["table"]["base_edges"] = {"-y", "-y"};
  m = loadMessage(j);
  EXPECT_NE(m.find("table.base_edges[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("twice"), std::string::npos) << m;
  j["table"]["base_edges"] = json::array();
  m = loadMessage(j);
  EXPECT_NE(m.find("table.base_edges"), std::string::npos) << m;
  EXPECT_NE(m.find("at least one"), std::string::npos) << m;
  j["table"]["base_edges"] = "-y";
  EXPECT_NE(loadMessage(j).find("expected an array"), std::string::npos);
  // Not at a wall.
  j["table"]["base_edges"] = {"-y", "+y"};
  j["table"]["walls"] = {"+y"};
  m = loadMessage(j);
  EXPECT_NE(m.find("table.base_edges[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("wall"), std::string::npos) << m;
  // The home base stands on the -y side: a list without -y leaves it nowhere to work from.
  j["table"].erase("walls");
  j["table"]["base_edges"] = {"+x"};
  m = loadMessage(j);
  EXPECT_NE(m.find("table.base_edges"), std::string::npos) << m;
  EXPECT_NE(m.find("none of the edges"), std::string::npos) << m;
}

TEST(SceneIo, WallBoxesStandAgainstTheirEdges) {
  wm::Table t;  // 1.6 x 0.9, 0.74 high
  t.walls = {wm::TableEdge::PlusY, wm::TableEdge::MinusX};
  const auto walls = wm::wallBoxes(t);
  ASSERT_EQ(walls.size(), 2u);
  EXPECT_EQ(walls[0].edge, wm::TableEdge::PlusY);
  EXPECT_NEAR(walls[0].center_W.y() - 0.5 * walls[0].size_m.y(), 0.45, 1e-12);  // inner face on the edge
  EXPECT_NEAR(walls[0].size_m.y(), wm::kWallThickness_m, 1e-12);
  EXPECT_NEAR(walls[0].size_m.x(), 1.6 + 2 * wm::kWallOverhang_m, 1e-12);
  EXPECT_NEAR(walls[0].center_W.z() - 0.5 * walls[0].size_m.z(), -0.74, 1e-12);  // on the floor
  EXPECT_NEAR(walls[1].center_W.x() + 0.5 * walls[1].size_m.x(), -0.8, 1e-12);
  EXPECT_NEAR(walls[1].size_m.y(), 0.9 + 2 * wm::kWallOverhang_m, 1e-12);
  for (auto e : {wm::TableEdge::MinusX, wm::TableEdge::PlusX, wm::TableEdge::MinusY, wm::TableEdge::PlusY})
    EXPECT_EQ(wm::tableEdgeFromName(wm::tableEdgeName(e)), e);
  EXPECT_FALSE(wm::tableEdgeFromName("back").has_value());
}


namespace {
// makeScene() with the cylinder (object 0, 12 cm tall) resting on a 5 cm high box (object 2).
wm::Scene stackedScene() {
  wm::Scene s = makeScene();
  wm::MovableObject base;
  base.id = 2;
  base.name = "object2";
  base.shape = wm::Shape::box(0.12, 0.12, 0.05);
  base.X_WO = octoclear::poseFromXYZYaw(0.1, 0.2, 0.025, 0.0);
  s.objects.push_back(base);
  s.objects[0].X_WO = octoclear::poseFromXYZYaw(0.1, 0.2, 0.05 + 0.06, 0.0);
  s.objects[0].support_id = 2;
  return s;
}
}  // namespace

TEST(SceneIo, StackedObjectRoundTripsAndValidates) {
  const wm::Scene s = stackedScene();
  const std::string text = wm::sceneToJson(s);
  const wm::Scene t = wm::sceneFromJson(text, "stack.json");
  ASSERT_TRUE(t.objects[0].support_id.has_value());
  EXPECT_EQ(*t.objects[0].support_id, 2);
  EXPECT_FALSE(t.objects[1].support_id.has_value());
  EXPECT_EQ(wm::sceneToJson(t), text);
  // Without the support the same object floats 5 cm above the table.
  json j = json::parse(text);
  j["objects"][0].erase("support");
  expectMentions(loadMessage(j), {"object 0", "table top"});
}

TEST(SceneIo, RejectsBadSupport) {
  json j = json::parse(wm::sceneToJson(stackedScene()));
  j["objects"][0]["support"] = 7;
  expectMentions(loadMessage(j), {"bad.json", "object 0", "objects[0].support", "not in the scene"});
  j["objects"][0]["support"] = 0;
  expectMentions(loadMessage(j), {"objects[0].support", "itself"});
  j["objects"][0]["support"] = "two";
  expectMentions(loadMessage(j), {"bad.json", "support"});
  // Resting on the box but 2 cm too high.
  j = json::parse(wm::sceneToJson(stackedScene()));
  j["objects"][0]["X_WO"]["translation_m"] = {0.1, 0.2, 0.13};
  expectMentions(loadMessage(j), {"objects[0].X_WO.translation_m", "top of its support", "object 2"});
  // A support beside it, not below it.
  j = json::parse(wm::sceneToJson(stackedScene()));
  j["objects"][2]["X_WO"]["translation_m"] = {0.4, 0.2, 0.025};
  expectMentions(loadMessage(j), {"objects[0].support", "no support"});
  // Two objects resting on each other.
  wm::Scene s = stackedScene();
  s.objects[2].support_id = 0;
  s.objects[2].X_WO = octoclear::poseFromXYZYaw(0.1, 0.2, 0.17 + 0.025, 0.0);
  expectMentions(messageOf([&] { wm::validateScene(s, "cycle.json"); }), {"cycle"});
}
