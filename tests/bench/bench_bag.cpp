// Reading a 640x480 frame from a bag against reading it from a PCD file: the part of the cost of
// `perceive --cloud X.bag` (--all) that differs from `perceive --cloud X.pcd`. Run:
//   build/tests/bench_bag --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "octoclear/world_model/bag_io.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/scene_generator.h"

namespace wm = octoclear::world_model;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 10;

/// The files, written once: one PCD (binary, as `scene render` writes it) and bags of kFrames
/// frames of the same cloud.
const fs::path& dataDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "octoclear-bench-bag";
    fs::remove_all(d);
    fs::create_directories(d / "db3");
    wm::GeneratorConfig g = wm::generatorPreset("paper");
    g.objects = 20;
    g.seed = 5;
    const wm::Scene scene = wm::generateScene(g);
    const wm::PointCloud cloud = wm::renderDepthCloud(scene);
    wm::saveCloud(d / "cloud.pcd", cloud, wm::CloudFormat::PcdBinary);
    wm::saveCloud(d / "cloud_compressed.pcd", cloud, wm::CloudFormat::PcdBinaryCompressed);
    wm::BagWriteInput in;
    for (int k = 0; k < kFrames; ++k) {
      in.clouds.push_back(cloud);
      in.stamps_s.push_back(1700000000.0 + k / 30.0);
    }
    in.static_transforms = {{"world", in.frame_id, scene.camera->X_WC}};
    wm::writeBag(d / "x.bag", in);
    wm::writeBag(d / "db3" / "x.db3", in);
    return d;
  }();
  return dir;
}

void BM_LoadPcd(benchmark::State& state) {
  const fs::path p = dataDir() / (state.range(0) ? "cloud_compressed.pcd" : "cloud.pcd");
  for (auto _ : state) benchmark::DoNotOptimize(wm::loadCloud(p).points.data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LoadPcd)->ArgName("compressed")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One frame per iteration, as `perceive --all` reads them (the bag opened once per kFrames).
void BM_BagAllFrames(benchmark::State& state) {
  const fs::path p = state.range(0) ? dataDir() / "db3" / "x.db3" : dataDir() / "x.bag";
  std::size_t frames = 0;
  for (auto _ : state) {
    wm::forEachBagCloud(p, "", [&](wm::BagCloud&& b) {
      benchmark::DoNotOptimize(b.cloud.points.data());
      ++frames;
    });
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.counters["ms_per_frame"] = benchmark::Counter(
      static_cast<double>(frames) / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BagAllFrames)->ArgName("db3")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One frame by index, as `perceive --cloud X.bag --index 5` reads it (open, topics, TF, frame).
void BM_BagOneFrame(benchmark::State& state) {
  const fs::path p = state.range(0) ? dataDir() / "db3" / "x.db3" : dataDir() / "x.bag";
  for (auto _ : state) benchmark::DoNotOptimize(wm::readBagCloud(p, {"", 5, std::nullopt}).cloud.points.data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BagOneFrame)->ArgName("db3")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
