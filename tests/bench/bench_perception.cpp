// Speed of perception on one 640x480 cloud of a 40-object `paper` scene (default noise):
//   BM_Segmentation: perceive() up to the segments (preprocess, normals, table, segmentation);
//   BM_OctomapInsertion: OccupancyMap::insertCloud of the same cloud in W (1 cm, rays traced
//   over the table region) as perceive() does it;
//   BM_PerceiveTotal: the whole perceive() call (includes shapes, unknown fraction, volumes).
// Run: build/tests/bench_perception --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "octoclear/perception/perception.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/scene_generator.h"

namespace {

using namespace octoclear;

const world_model::PointCloud& cloud() {
  static const world_model::PointCloud c = [] {
    auto g = world_model::generatorPreset("paper");
    g.objects = 40;
    g.seed = 7;
    return world_model::renderDepthCloud(world_model::generateScene(g));
  }();
  return c;
}

void BM_Segmentation(benchmark::State& state) {
  const perception::PerceptionConfig cfg;
  for (auto _ : state) {
    const auto r = perception::perceive(cloud(), cfg);
    const auto& t = r.timings;
    state.SetIterationTime((t.preprocess_ms + t.normals_ms + t.table_ms + t.segmentation_ms) / 1000.0);
    state.counters["objects"] = static_cast<double>(r.scene.objects.size());
    state.counters["normals_ms"] = t.normals_ms;
    state.counters["table_ms"] = t.table_ms;
    state.counters["segments_ms"] = t.segmentation_ms;
  }
}
BENCHMARK(BM_Segmentation)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_OctomapInsertion(benchmark::State& state) {
  const perception::PerceptionConfig cfg;
  const auto r = perception::perceive(cloud(), cfg);
  std::vector<Vec3> pts;
  std::vector<int> labels;
  const Pose& X_WS = r.scene.perception->X_WS;
  for (std::size_t i = 0; i < cloud().points.size(); ++i) {
    const auto& p = cloud().points[i];
    if (!p.isFinite()) continue;
    pts.push_back(X_WS * Vec3(p.x, p.y, p.z));
    labels.push_back(r.labels[i]);
  }
  double tallest = 0.1;
  for (const auto& o : r.scene.objects) tallest = std::max(tallest, o.shape.height_m);
  world_model::OccupancyMapConfig mc;
  const double L = r.scene.table.length_m / 2 + cfg.map_margin_m, W = r.scene.table.width_m / 2 + cfg.map_margin_m;
  mc.ray_box_W.min = Vec3(-L, -W, -0.03);
  mc.ray_box_W.max = Vec3(L, W, tallest + cfg.map_margin_m);
  const Vec3 origin = X_WS * Vec3::Zero();
  for (auto _ : state) {
    world_model::OccupancyMap map(0.01);
    map.insertCloud(pts, labels, origin, mc);
    benchmark::DoNotOptimize(map.tree().size());
  }
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_OctomapInsertion)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_PerceiveTotal(benchmark::State& state) {
  const perception::PerceptionConfig cfg;
  for (auto _ : state) benchmark::DoNotOptimize(perception::perceive(cloud(), cfg).scene.objects.size());
}
BENCHMARK(BM_PerceiveTotal)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
