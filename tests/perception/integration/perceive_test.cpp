#include <gtest/gtest.h>

#include <random>

#include "../synthetic_scenes.h"
#include "octoclear/perception/evaluation.h"
#include "octoclear/perception/perception.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace octoclear::perception {
namespace {

using world_model::PointCloud;

std::vector<std::int32_t> gtLabels(const PointCloud& c) {
  std::vector<std::int32_t> l;
  for (const auto& p : c.points) l.push_back(p.label);
  return l;
}

// The estimated object matched to ground-truth object `gt_id` through the labels.
const world_model::MovableObject* matched(const PerceptionResult& r, const SegmentationScore& s, int gt_id) {
  for (const auto& m : s.objects)
    if (m.gt_label == 2 + gt_id && m.best_segment >= 2) return r.scene.findObject(m.best_segment - 2);
  return nullptr;
}

TEST(Perceive, HandBuiltSceneWithoutNoiseGivesTheKnownTableObjectsAndShapes) {
  const auto gt = test::threeObjectScene();
  const PointCloud cloud = test::render(gt, false);
  const PerceptionResult r = perceive(cloud, PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  ASSERT_EQ(r.scene.objects.size(), 3u);
  // The table plane in the camera frame equals the true one.
  const Pose X_CW = gt.camera->X_WC.inverse();
  const Vec3 n_true = X_CW.linear() * Vec3::UnitZ();
  const Vec3 p_true = X_CW * Vec3::Zero();
  const Eigen::Vector4d pl = r.scene.perception->table_plane_S;
  EXPECT_GT(Vec3(pl.head<3>()).dot(n_true), std::cos(0.5 * M_PI / 180));
  EXPECT_NEAR(Vec3(pl.head<3>()).dot(p_true) + pl(3), 0.0, 0.003);
  // Floor seen: the table height is measured, not the default.
  EXPECT_NEAR(r.scene.table.height_m, 0.74, 0.01);
  const auto score = scoreSegmentation(gtLabels(cloud), r.labels, GtScheme::Objects);
  EXPECT_GT(score.mean_iou, 0.95);
  EXPECT_EQ(score.over_segmented + score.under_segmented, 0);
  for (const auto& g : gt.objects) {
    const auto* o = matched(r, score, g.id);
    ASSERT_NE(o, nullptr) << "object " << g.id;
    EXPECT_EQ(o->shape.type, g.shape.type) << "object " << g.id;
    EXPECT_NEAR(o->shape.height_m, g.shape.height_m, 0.006) << "object " << g.id;
    EXPECT_NEAR(o->shape.footprintRadius(), g.shape.footprintRadius(), 0.008) << "object " << g.id;
    // Centres compared in the camera frame (each W has its own origin).
    const Vec3 c_gt = X_CW * g.X_WO.translation();
    const Vec3 c_est = r.scene.perception->X_WS.inverse() * o->X_WO.translation();
    EXPECT_LT((c_gt - c_est).norm(), 0.008) << "object " << g.id;
    EXPECT_GT(o->point_count, 0);
    EXPECT_GT(o->confidence, 0.0);
  }
  // W: z up (the table normal), the camera on the -y side, the robot base outside the near edge.
  const Vec3 cam_W = r.scene.perception->X_WS * Vec3::Zero();
  EXPECT_LT(cam_W.y(), 0);
  EXPECT_GT(cam_W.z(), 0);
  EXPECT_NEAR(r.scene.robot.base.y, -r.scene.table.width_m / 2 - 0.45, 1e-6);
  EXPECT_NEAR(r.scene.robot.base.yaw, M_PI / 2, 1e-6);
  ASSERT_TRUE(r.scene.camera.has_value());
  EXPECT_NEAR(r.scene.camera->fx, gt.camera->fx, 0.5);
  // The fitted scene is a valid scene.
  world_model::SceneValidationOptions opt;
  opt.support_tolerance_m = 0.002;
  EXPECT_NO_THROW(world_model::validateScene(r.scene, "perceived", opt));
  // Map: object voxels owned by their object, free space in front of the camera.
  const auto* o0 = matched(r, score, 0);
  EXPECT_EQ(r.map.owner(o0->X_WO.translation()), world_model::ownerOfObject(o0->id));
  EXPECT_GT(r.scene.perception->unknown_fraction, 0.0);
  EXPECT_LT(r.scene.perception->unknown_fraction, 1.0);
}

TEST(Perceive, GeneratedPaperSceneWithNoiseFindsEveryWellSeenObject) {
  auto gcfg = world_model::generatorPreset("paper");
  gcfg.objects = 25;
  gcfg.seed = 5;
  const auto gt = world_model::generateScene(gcfg);
  const PointCloud cloud = test::render(gt, true);
  const PerceptionResult r = perceive(cloud, PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  const auto score = scoreSegmentation(gtLabels(cloud), r.labels, GtScheme::Objects, 200);
  ASSERT_FALSE(score.objects.empty());
  for (const auto& m : score.objects) EXPECT_TRUE(m.found) << "object label " << m.gt_label;
  EXPECT_GT(score.mean_iou, 0.9);
}

TEST(Perceive, AWallBehindTheCounterIsFoundAndAFreeTableHasNone) {
  auto gcfg = world_model::generatorPreset("paper-counter");
  gcfg.objects = 25;
  gcfg.seed = 3;
  const auto counter = world_model::generateScene(gcfg);
  ASSERT_EQ(counter.table.walls, std::vector<world_model::TableEdge>{world_model::TableEdge::PlusY});
  const PerceptionResult r = perceive(test::render(counter, true), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  EXPECT_EQ(r.scene.table.walls, counter.table.walls);
  ASSERT_EQ(r.walls.size(), 1u);
  EXPECT_NEAR(r.walls[0].offset_m, 0.0, 0.03);   // its face on the edge
  EXPECT_GT(r.walls[0].width_m, 0.6 * counter.table.length_m);  // 5th to 95th percentile
  // The wall's face is no object: every object found is one of the cylinders (8 cm at most).
  for (const auto& o : r.scene.objects) {
    const double foot = o.shape.type == world_model::ShapeType::Cylinder ? 2 * o.shape.radius_m
                                                                        : std::max(o.shape.size_x_m, o.shape.size_y_m);
    EXPECT_LE(foot, 0.09) << "object " << o.id;
  }
  // The wall in the cloud is what is found: not rendered, not found.
  world_model::DepthCameraConfig no_walls;
  no_walls.render_walls = false;
  EXPECT_TRUE(perceive(world_model::renderDepthCloud(counter, no_walls), PerceptionConfig{}).scene.table.walls.empty());
  // A free-standing table with tall objects near its far edge: no wall.
  auto pcfg = world_model::generatorPreset("paper");
  pcfg.objects = 40;
  pcfg.seed = 7;
  const PerceptionResult free_table = perceive(test::render(world_model::generateScene(pcfg), true), PerceptionConfig{});
  ASSERT_EQ(free_table.status, PerceptionStatus::Ok);
  EXPECT_TRUE(free_table.scene.table.walls.empty());
}

TEST(Perceive, IsDeterministic) {
  const PointCloud cloud = test::render(test::threeObjectScene(), true);
  const auto a = perceive(cloud, PerceptionConfig{});
  const auto b = perceive(cloud, PerceptionConfig{});
  EXPECT_EQ(a.labels, b.labels);
  auto sa = a.scene, sb = b.scene;
  EXPECT_EQ(world_model::sceneToJson(sa), world_model::sceneToJson(sb));
}

TEST(Perceive, LabelsKeepTheCloudsOrderAndOrganization) {
  PointCloud cloud = test::render(test::threeObjectScene(), false);
  const auto r = perceive(cloud, PerceptionConfig{});
  ASSERT_EQ(r.labels.size(), cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    if (!cloud.points[i].isFinite()) {
      ASSERT_EQ(r.labels[i], 0) << "NaN point " << i;
    }
}

// ---- Bad and degenerate input.

TEST(PerceiveBadInput, EmptyAndAllNanCloudsGiveNoPoints) {
  PointCloud empty;
  EXPECT_EQ(perceive(empty, PerceptionConfig{}).status, PerceptionStatus::NoPoints);
  PointCloud nan;
  nan.width = 64;
  nan.height = 48;
  nan.points.resize(64 * 48);
  const auto r = perceive(nan, PerceptionConfig{});
  EXPECT_EQ(r.status, PerceptionStatus::NoPoints);
  EXPECT_FALSE(r.scene.perception->warnings.empty());
  EXPECT_EQ(r.labels.size(), nan.points.size());
}

TEST(PerceiveBadInput, ScatteredPointsHaveNoTable) {
  PointCloud c;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    world_model::CloudPoint p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = 2.0f + u(rng);
    c.points.push_back(p);
  }
  c.width = static_cast<std::uint32_t>(c.points.size());
  EXPECT_EQ(perceive(c, PerceptionConfig{}).status, PerceptionStatus::NoTable);
}

TEST(PerceiveBadInput, EmptyTableGivesAnEmptySceneWithAWarning) {
  const PointCloud cloud = test::render(test::tableScene({}), true);
  const auto r = perceive(cloud, PerceptionConfig{});
  EXPECT_EQ(r.status, PerceptionStatus::NoObjects);
  EXPECT_TRUE(r.scene.objects.empty());
  bool warned = false;
  for (const auto& w : r.scene.perception->warnings) warned = warned || w.find("nothing stands") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_NEAR(r.scene.table.length_m, 1.2, 0.25);  // partly out of view at the near corners
}

TEST(PerceiveBadInput, InconsistentOrOversizedCloudsAreErrors) {
  PointCloud c;
  c.width = 10;
  c.height = 10;
  c.points.resize(5);
  EXPECT_THROW(perceive(c, PerceptionConfig{}), Error);
  PointCloud big = test::render(test::threeObjectScene(), false);
  PerceptionConfig small;
  small.max_points = 1000;
  EXPECT_THROW(perceive(big, small), Error);
}

TEST(PerceiveBadInput, AMillionPointCloudIsHandled) {
  // An unorganized 1000 x 1000 grid of a table top 1.5 m below the sensor, with a box on it.
  PointCloud c;
  c.points.reserve(1000000);
  for (int i = 0; i < 1000; ++i)
    for (int j = 0; j < 1000; ++j) {
      world_model::CloudPoint p;
      p.x = -0.6f + 1.2f * i / 999.0f;
      p.y = -0.4f + 0.8f * j / 999.0f;
      const bool on_box = std::abs(p.x) < 0.05f && std::abs(p.y) < 0.05f;
      p.z = on_box ? 0.1f : 0.0f;
      c.points.push_back(p);
    }
  c.width = 1000000;
  c.height = 1;
  PerceptionConfig cfg;
  cfg.sensor_origin_S = Vec3(0, -0.8, 1.2);
  const auto r = perceive(c, cfg);
  EXPECT_EQ(r.status, PerceptionStatus::Ok);
  EXPECT_EQ(r.labels.size(), 1000000u);
  ASSERT_GE(r.scene.objects.size(), 1u);
  EXPECT_NEAR(r.scene.objects[0].shape.height_m, 0.1, 0.01);
}

// ---- Recorded clouds (skipped when the shared datasets are absent).

TEST(PerceiveRecorded, MosdSampleSegmentsLabelledParts) {
  const auto dir = test::realDatasetsDir() / "mosd" / "learn";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no recorded clouds at " << dir;
  for (const char* name : {"learn3.pcd", "learn19.pcd", "learn35.pcd"}) {
    const PointCloud cloud = world_model::loadCloud(dir / name);
    const auto r = perceive(cloud, PerceptionConfig{});
    ASSERT_EQ(r.status, PerceptionStatus::Ok) << name;
    // Parts against the segments before containers joined (as eval perception scores them),
    // objects against the objects.
    const auto s = scoreSegmentation(gtLabels(cloud), r.part_labels, GtScheme::MosdParts);
    EXPECT_GT(s.mean_iou, 0.8) << name;
    const auto o = scoreSegmentation(gtLabels(cloud), r.labels, GtScheme::MosdObjects);
    EXPECT_GT(o.mean_iou, 0.8) << name;
    // The table: most ground-truth table points (labels 1-9) are labelled table.
    std::size_t t = 0, tt = 0;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      if (cloud.points[i].label >= 1 && cloud.points[i].label <= 9) {
        ++t;
        tt += r.labels[i] == 1 ? 1 : 0;
      }
    }
    EXPECT_GT(static_cast<double>(tt) / t, 0.9) << name;
  }
}

// Stacks: learn22's three boxes form a chain (box 2 on the table, box 1 on box 2, box 0 on
// box 1), learn41's upper bowl rests on the lower one; each upper object's shape starts at its
// support's top. Containers: learn34's bowl and learn39's two cups are each one object (their
// insides joined to their walls), so every labelled object is found.
TEST(PerceiveRecorded, StacksGetTheirSupportAndContainersStayWhole) {
  const auto dir = test::realDatasetsDir() / "mosd" / "learn";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no recorded clouds at " << dir;
  auto supportOf = [](const world_model::Scene& s, int id) {
    const auto* o = s.findObject(id);
    return o && o->support_id ? *o->support_id : -1;
  };
  auto restsOnItsSupport = [](const world_model::Scene& s, int id) {
    const auto* o = s.findObject(id);
    const auto* below = s.findObject(*o->support_id);
    const double bottom = o->X_WO.translation().z() - 0.5 * o->shape.height_m;
    return std::abs(bottom - (below->X_WO.translation().z() + 0.5 * below->shape.height_m)) < 0.005;
  };
  {
    const auto r = perceive(world_model::loadCloud(dir / "learn22.pcd"), PerceptionConfig{});
    ASSERT_EQ(r.status, PerceptionStatus::Ok);
    ASSERT_EQ(r.scene.objects.size(), 3u);
    EXPECT_EQ(supportOf(r.scene, 2), -1);
    EXPECT_EQ(supportOf(r.scene, 1), 2);
    EXPECT_EQ(supportOf(r.scene, 0), 1);
    EXPECT_TRUE(restsOnItsSupport(r.scene, 0));
    EXPECT_TRUE(restsOnItsSupport(r.scene, 1));
  }
  {
    const auto r = perceive(world_model::loadCloud(dir / "learn41.pcd"), PerceptionConfig{});
    ASSERT_EQ(r.status, PerceptionStatus::Ok);
    ASSERT_EQ(r.scene.objects.size(), 2u);
    EXPECT_EQ(supportOf(r.scene, 0), 1);
    EXPECT_EQ(supportOf(r.scene, 1), -1);
    EXPECT_TRUE(restsOnItsSupport(r.scene, 0));
  }
  for (const char* name : {"learn34.pcd", "learn39.pcd"}) {
    const PointCloud cloud = world_model::loadCloud(dir / name);
    const auto r = perceive(cloud, PerceptionConfig{});
    ASSERT_EQ(r.status, PerceptionStatus::Ok) << name;
    const auto o = scoreSegmentation(gtLabels(cloud), r.labels, GtScheme::MosdObjects, 50);
    ASSERT_FALSE(o.objects.empty()) << name;
    for (const auto& m : o.objects) EXPECT_TRUE(m.found) << name << ": object " << m.gt_label << " IoU " << m.iou;
    EXPECT_EQ(o.over_segmented, 0) << name;
  }
}

TEST(PerceiveRecorded, FloorSupportedObjectsAreFoundOnTheFloor) {
  const auto f = test::realDatasetsDir() / "pcl-data" / "milk_cartoon_all_small_clorox.pcd";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "no recorded cloud " << f;
  const auto r = perceive(world_model::loadCloud(f), PerceptionConfig{});
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  // Three large household objects stand on the floor: at least three objects of 20+ cm.
  int tall = 0;
  for (const auto& o : r.scene.objects) tall += o.shape.height_m > 0.2 ? 1 : 0;
  EXPECT_GE(tall, 3);
}

}  // namespace
}  // namespace octoclear::perception
