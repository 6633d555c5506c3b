// Rendering speed of the simulated depth camera: a 640x480 cloud of the 40-object paper scene
// (goal: at most 50 ms median on the project's 2-core machine). Run:
//   build/tests/bench_render --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/scene_generator.h"

namespace wm = octoclear::world_model;

namespace {

wm::Scene paperScene(int objects) {
  wm::GeneratorConfig c = wm::generatorPreset("paper");
  c.objects = objects;
  c.seed = 7;
  return wm::generateScene(c);
}

void BM_RenderPaper(benchmark::State& state) {
  const wm::Scene scene = paperScene(static_cast<int>(state.range(0)));
  wm::DepthCameraConfig cfg;
  cfg.noise = state.range(1) ? wm::DepthNoiseModel::Kinect : wm::DepthNoiseModel::None;
  std::size_t finite = 0;
  for (auto _ : state) {
    const wm::PointCloud cloud = wm::renderDepthCloud(scene, cfg);
    finite = cloud.finiteCount();
    benchmark::DoNotOptimize(finite);
  }
  state.counters["points"] = static_cast<double>(finite);
}
BENCHMARK(BM_RenderPaper)->ArgNames({"objects", "noise"})->Args({40, 1})->Args({40, 0})->Args({15, 1})
    ->Unit(benchmark::kMillisecond);

void BM_GeneratePaper40(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(paperScene(40));
}
BENCHMARK(BM_GeneratePaper40)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
