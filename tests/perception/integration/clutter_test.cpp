// Perception in dense clutter: the generator's `clutter` scenes (touching, stacked and partly
// hidden cylinders and boxes) rendered with the Kinect noise model.
#include <gtest/gtest.h>

#include "octoclear/perception/evaluation.h"
#include "octoclear/perception/perception.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/scene_generator.h"

namespace octoclear::perception {
namespace {

// Objects with at least 200 visible points, and those of them found (IoU >= 0.5), over the
// 30-object clutter scenes of seeds 1-3 (the seeds the rules were tuned on).
std::pair<int, int> foundInClutter(const PerceptionConfig& cfg) {
  int objects = 0, found = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    world_model::GeneratorConfig g = world_model::generatorPreset("clutter");
    g.objects = 30;
    g.seed = seed;
    const world_model::Scene gt = world_model::generateScene(g);
    world_model::DepthCameraConfig camera;
    camera.seed = seed;
    const world_model::PointCloud cloud = world_model::renderDepthCloud(gt, camera);
    const PerceptionResult r = perceive(cloud, cfg);
    EXPECT_EQ(r.status, PerceptionStatus::Ok);
    std::vector<std::int32_t> labels;
    for (const auto& p : cloud.points) labels.push_back(p.label);
    const SegmentationScore s = scoreSegmentation(labels, r.labels, GtScheme::Objects, 200);
    for (const auto& m : s.objects) {
      ++objects;
      found += m.found ? 1 : 0;
    }
  }
  return {objects, found};
}

TEST(PerceiveClutter, TouchingAndHiddenObjectsStayApart) {
  const auto [objects, found] = foundInClutter(PerceptionConfig{});
  ASSERT_GT(objects, 60);
  EXPECT_GE(found, 0.8 * objects) << found << " of " << objects;
  // The strict convexity test and the evidence for handles are what keeps them apart.
  PerceptionConfig loose;
  loose.strict_convexity = false;
  loose.handle_lift_evidence = false;
  const auto [objects_loose, found_loose] = foundInClutter(loose);
  EXPECT_EQ(objects_loose, objects);
  EXPECT_LT(found_loose, found);
}

}  // namespace
}  // namespace octoclear::perception

namespace octoclear::perception {
namespace {

// With junction merges off every patch is its own segment, and many lifted scraps lie over
// larger ones: a rim sliver may join a segment that itself joins a larger one. Each then joins
// the end of the chain (this used to index a removed object and crash).
TEST(PerceiveClutter, ChainsOfRimSliversJoinTheirLastHost) {
  world_model::GeneratorConfig g = world_model::generatorPreset("clutter");
  g.objects = 15;
  g.seed = 3;
  const world_model::Scene gt = world_model::generateScene(g);
  world_model::DepthCameraConfig camera;
  camera.seed = 3;
  PerceptionConfig cfg;
  cfg.min_junction_edges = 1000;
  const PerceptionResult r = perceive(world_model::renderDepthCloud(gt, camera), cfg);
  ASSERT_EQ(r.status, PerceptionStatus::Ok);
  for (const auto& o : r.scene.objects) {
    EXPECT_GE(o.id, 0);
    if (o.support_id) {
      EXPECT_NE(r.scene.findObject(*o.support_id), nullptr);
    }
  }
}

}  // namespace
}  // namespace octoclear::perception

namespace octoclear::perception {
namespace {

// Stacks whose sides step in depth at the support's top and touching neighbours whose front
// recedes where they meet: both splits find objects the other rules merge.
TEST(PerceiveClutter, DepthStepsAndNotchesOfTheFrontSplitMergedObjects) {
  const auto [objects, found] = foundInClutter(PerceptionConfig{});
  ASSERT_GT(objects, 60);
  EXPECT_GE(found, 0.89 * objects) << found << " of " << objects;
  PerceptionConfig no_step;
  no_step.stack_depth_step_m = 0.0;
  EXPECT_LT(foundInClutter(no_step).second, found);
  PerceptionConfig no_notch;
  no_notch.front_notch_min_depth_m = 0.0;
  EXPECT_LT(foundInClutter(no_notch).second, found);
}

}  // namespace
}  // namespace octoclear::perception
