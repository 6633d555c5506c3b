// The paper's experiment on the TAMP core: generated `paper` scenes (15 to 40 cylinders, side
// grasps), each method through the same loop, every plan checked by the validator.
//
//   build/tests/bench_tamp                                  # point-arm motion, 50 scenes/size
//   OCTOCLEAR_BENCH_MOTION=robot OCTOCLEAR_BENCH_SCENES=10 build/tests/bench_tamp
//   build/tests/bench_tamp --benchmark_filter='Paper/40/'
//
// Counters per (objects, method): success (validated plans / scenes), moved (mean distinct
// obstacles moved), moves (mean put-downs of obstacles, repeats counted), twice (mean obstacles moved twice or more), replans (mean), median_s and p90_s
// (wall time per scene, all phases). Scene seeds are 1..N, the planner's seed 0.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear_test_paths.h"

namespace {

using namespace octoclear;

int envInt(const char* name, int def) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : def;
}
bool robotMotion() {
  const char* v = std::getenv("OCTOCLEAR_BENCH_MOTION");
  return v && std::string(v) == "robot";
}

std::unique_ptr<tamp::MotionInterface> motionFor(const world_model::Scene& s) {
  if (!robotMotion()) return std::make_unique<tamp::PointArmMotion>(s);
  tamp::RobotMotionConfig c;
  c.robot_urdf = test::datasetsDir() / "robots" / s.robot.urdf;
  return tamp::makeRobotMotion(s, c);
}

void Paper(benchmark::State& state) {
  const int objects = static_cast<int>(state.range(0));
  const auto method = static_cast<tamp::Method>(state.range(1));
  const int scenes = envInt("OCTOCLEAR_BENCH_SCENES", robotMotion() ? 10 : 50);
  for (auto _ : state) {
    int ok = 0;
    double moved = 0, twice = 0, replans = 0, moves = 0;
    std::vector<double> times;
    for (int seed = 1; seed <= scenes; ++seed) {
      auto gc = world_model::generatorPreset("paper");
      gc.objects = objects;
      gc.seed = static_cast<std::uint64_t>(seed);
      const world_model::Scene scene = world_model::generateScene(gc);
      auto motion = motionFor(scene);
      auto tp = tamp::makeEmbeddedTaskPlanner();
      tamp::TampConfig cfg;
      cfg.method = method;
      cfg.grasps = tamp::GraspSet::Side;
      const auto t0 = std::chrono::steady_clock::now();
      const tamp::PlanResult r = tamp::planClearance(scene, cfg, *motion, *tp);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      auto geometry = motionFor(scene);
      const auto report = tamp::validatePlan(scene, tamp::planFromJson(tamp::planToJson(r)), *geometry);
      if (r.success() && report.valid) ++ok;
      moved += r.stats.obstacles_moved;
      twice += r.stats.moved_twice_or_more;
      moves += r.stats.obstacle_moves;
      replans += r.stats.replanning_rounds;
    }
    std::sort(times.begin(), times.end());
    state.counters["success"] = static_cast<double>(ok) / scenes;
    state.counters["moved"] = moved / scenes;
    state.counters["twice"] = twice / scenes;
    state.counters["moves"] = moves / scenes;
    state.counters["replans"] = replans / scenes;
    state.counters["median_s"] = times[times.size() / 2];
    state.counters["p90_s"] = times[std::min(times.size() - 1, times.size() * 9 / 10)];
  }
  state.SetLabel(tamp::toString(method));
}

BENCHMARK(Paper)
    ->ArgsProduct({{15, 20, 25, 30, 35, 40}, {0, 1, 2}})
    ->ArgNames({"objects", "method"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
