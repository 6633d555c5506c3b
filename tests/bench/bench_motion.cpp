// Motion benchmarks (issue 4 targets). Each benchmark runs its own sample loop once and reports
// medians as counters: ik_success_pct, reach_median_ms, check_median_us, sweep_median_ms.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "octoclear/motion/planner.h"
#include "octoclear/motion/swept_volume.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

using namespace octoclear;
using namespace octoclear::motion;
namespace wm = octoclear::world_model;
#include <ctime>
// Per-call times are thread CPU time: the machine is shared, so wall time mostly measures the
// other processes (the summary also prints wall time for the whole loop).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  }
};
inline double elapsedMs(double t0) { return (Clock::now() - t0) * 1e3; }
inline double elapsedUs(double t0) { return (Clock::now() - t0) * 1e6; }

namespace {

std::shared_ptr<const RobotModel> robot() {
  static auto r = RobotModel::load(test::datasetsDir() / "robots" / "pr2_like.json");
  return r;
}

wm::Scene scene40() {
  static wm::Scene s = wm::loadScene(test::datasetsDir() / "scenes" / "paper_40_s7" / "scene.json");
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A static map standing for the table's surface and a shelf wall behind the table (voxels).
std::shared_ptr<octomap::OcTree> staticMap(const wm::Table& t) {
  auto tree = std::make_shared<octomap::OcTree>(0.01);
  for (double x = -t.length_m / 2; x < t.length_m / 2; x += 0.01)
    for (double y = -t.width_m / 2; y < t.width_m / 2; y += 0.01) tree->updateNode(octomap::point3d(x + 0.005, y + 0.005, -0.005), true);
  for (double x = -t.length_m / 2; x < t.length_m / 2; x += 0.01)
    for (double z = 0.0; z < 0.5; z += 0.01) tree->updateNode(octomap::point3d(x + 0.005, t.width_m / 2 + 0.05, z + 0.005), true);
  return tree;
}

// Reachable part of the table: object positions 0.35 .. 0.80 m from the shoulder axis
// (horizontally), on the table, with side grasps whose approach is within 60 degrees of the
// shoulder-to-object direction.
void BM_IkSideGraspSuccess(benchmark::State& state) {
  wm::Scene s = scene40();
  s.robot.torso_lift_m = 0.2;
  s.objects.clear();
  CollisionWorld w = CollisionWorld::fromScene(robot(), s);
  MotionPlanner p(w);
  const Vec3 shoulder = w.linkPosesWorld(robot()->home())[robot()->linkIndex("r_shoulder_lift_link")].translation();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-s.table.length_m / 2 + 0.05, s.table.length_m / 2 - 0.05),
      uy(-s.table.width_m / 2 + 0.05, s.table.width_m / 2 - 0.05), uh(0.10, 0.25), ua(-M_PI / 3, M_PI / 3);
  int tried = 0, solved = 0;
  std::vector<double> times;
  for (auto _ : state) {
    while (tried < 1000) {
      const double x = ux(rng), y = uy(rng);
      const double d = std::hypot(x - shoulder.x(), y - shoulder.y());
      if (d < 0.35 || d > 0.80) continue;
      const double h = uh(rng);
      wm::MovableObject o;
      o.id = 0;
      o.shape = wm::Shape::cylinder(0.03, h);
      o.X_WO = poseFromXYZYaw(x, y, h / 2, 0.0);
      const double toward = std::atan2(y - shoulder.y(), x - shoulder.x());
      GraspConfig gc;
      gc.rotations = 1;
      gc.angle_offset_rad = toward + M_PI + ua(rng);  // gripper on the robot's side of the object
      const Grasp g = generateGrasps(o, GraspFamilies::Side, gc).at(0);
      CheckOptions fixed;
      fixed.movable_objects = false;
      const auto t0 = Clock::now();
      const IkResult r = p.ik(g.X_WT, robot()->home(), fixed);
      times.push_back(elapsedUs(t0));
      ++tried;
      if (r.status == IkStatus::Solved) ++solved;
    }
  }
  state.counters["ik_success_pct"] = 100.0 * solved / std::max(1, tried);
  state.counters["ik_median_us"] = median(times);
  state.counters["poses"] = tried;
}
BENCHMARK(BM_IkSideGraspSuccess)->Iterations(1)->Unit(benchmark::kMillisecond);

// Side-grasp reach (IK, arm plan, approach, blocker report) for every object of the 40-object
// paper scene within the arm's reach, with the scene's own base pose and torso 0.2 m.
struct ReachSet {
  std::vector<ReachResult> results;
  std::vector<double> times_ms;
};
ReachSet& reachSet(CollisionWorld& w) {
  static ReachSet set;
  if (!set.results.empty()) return set;
  MotionPlanner p(w);
  const Vec3 shoulder = w.linkPosesWorld(robot()->home())[robot()->linkIndex("r_shoulder_lift_link")].translation();
  for (int id : w.objectIds()) {
    const Vec3 c = w.object(id).X_WO.translation();
    if (std::hypot(c.x() - shoulder.x(), c.y() - shoulder.y()) > 0.85) continue;
    ReachRequest rr;
    rr.object_id = id;
    const auto t0 = Clock::now();
    ReachResult r = p.reach(rr);
    set.times_ms.push_back(elapsedMs(t0));
    set.results.push_back(std::move(r));
  }
  return set;
}

CollisionWorld& world40() {
  static CollisionWorld w = [] {
    wm::Scene s = scene40();
    s.robot.torso_lift_m = 0.2;
    return CollisionWorld::fromScene(robot(), s);
  }();
  return w;
}

void BM_ReachSide40(benchmark::State& state) {
  ReachSet* set = nullptr;
  for (auto _ : state) set = &reachSet(world40());
  int solved = 0, blocked = 0;
  for (const auto& r : set->results) {
    solved += r.status == ArmPlanStatus::Solved;
    blocked += r.status == ArmPlanStatus::Blocked;
  }
  state.counters["reach_median_ms"] = median(set->times_ms);
  state.counters["reach_max_ms"] = *std::max_element(set->times_ms.begin(), set->times_ms.end());
  state.counters["targets"] = set->results.size();
  state.counters["solved"] = solved;
  state.counters["blocked"] = blocked;
}
BENCHMARK(BM_ReachSide40)->Iterations(1)->Unit(benchmark::kMillisecond);

// Planner work rate: validity checks per CPU second while OMPL plans around the 40 objects
// (the calibration of PlannerConfig::checks_per_second, which turns nominal budgets into
// deterministic work limits).
void BM_PlannerCheckRate40(benchmark::State& state) {
  CollisionWorld& w = world40();
  PlannerConfig c;
  c.time_limit_s = 0.2;
  MotionPlanner p(w, c);
  std::int64_t checks = 0;
  double cpu_s = 0.0;
  int solved = 0, calls = 0;
  for (auto _ : state) {
    for (const ReachResult& r : reachSet(w).results) {
      if (!r.grasp || r.arm_path.empty()) continue;
      ArmPlanRequest ar;
      ar.start = r.arm_path.waypoints.front();
      ar.goals = {r.arm_path.waypoints.back()};
      CheckOptions o;
      o.ignore_object_ids = {r.grasp->object_id};
      ar.check = o;
      const auto t0 = Clock::now();
      const ArmPlanResult a = p.planArm(ar);
      cpu_s += Clock::now() - t0;
      checks += a.validity_checks;
      solved += a.status == ArmPlanStatus::Solved;
      ++calls;
    }
  }
  state.counters["checks_per_cpu_s"] = cpu_s > 0 ? double(checks) / cpu_s : 0.0;
  state.counters["calls"] = calls;
  state.counters["solved"] = solved;
}
BENCHMARK(BM_PlannerCheckRate40)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_ConfigCheck40PlusOctoMap(benchmark::State& state) {
  CollisionWorld& w0 = world40();
  ReachSet& set = reachSet(w0);
  CollisionWorld w = w0.clone();
  w.setStaticMap(staticMap(w.table()));
  std::vector<JointVector> qs;
  for (const auto& r : set.results)
    for (const auto& q : w.densify(r.fullPath().waypoints, 0.02)) qs.push_back(q);
  std::vector<double> per_call_us;
  int free = 0;
  for (auto _ : state) {
    for (int rep = 0; rep < 5; ++rep)
      for (const auto& q : qs) {
        const auto t0 = Clock::now();
        const bool f = w.isFree(q);
        per_call_us.push_back(elapsedUs(t0));
        free += f;
      }
  }
  state.counters["check_median_us"] = median(per_call_us);
  state.counters["configs"] = qs.size();
  state.counters["free_pct"] = 100.0 * free / std::max<std::size_t>(1, per_call_us.size());
}
BENCHMARK(BM_ConfigCheck40PlusOctoMap)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_SweepTrajectory1cm(benchmark::State& state) {
  CollisionWorld& w = world40();
  ReachSet& set = reachSet(w);
  std::vector<double> ms;
  std::vector<double> voxels;
  std::uint32_t hash = 2166136261u;  // FNV-1a over every sweep's packed keys: equal sets, equal hash
  for (auto _ : state) {
    for (const auto& r : set.results) {
      if (!r.grasp) continue;
      const auto t0 = Clock::now();
      const wm::VoxelSet v = sweepArmPath(w, r.fullPath());
      ms.push_back(elapsedMs(t0));
      voxels.push_back(static_cast<double>(v.count()));
      for (std::uint64_t k : v.packed())
        for (int b = 0; b < 64; b += 8) hash = (hash ^ static_cast<std::uint32_t>((k >> b) & 0xff)) * 16777619u;
    }
  }
  state.counters["sweep_median_ms"] = median(ms);
  state.counters["voxels_median"] = median(voxels);
  state.counters["trajectories"] = ms.size();
  state.counters["voxels_fnv1a"] = static_cast<double>(hash);
}
BENCHMARK(BM_SweepTrajectory1cm)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_SweepTrajectory1cmSpacing2cm(benchmark::State& state) {
  CollisionWorld& w = world40();
  ReachSet& set = reachSet(w);
  SweepConfig sc;
  sc.sample_spacing_m = 0.02;
  std::vector<double> ms, voxels;
  for (auto _ : state) {
    for (const auto& r : set.results) {
      if (!r.grasp) continue;
      const auto t0 = Clock::now();
      const wm::VoxelSet v = sweepArmPath(w, r.fullPath(), sc);
      ms.push_back(elapsedMs(t0));
      voxels.push_back(static_cast<double>(v.count()));
    }
  }
  state.counters["sweep_median_ms"] = median(ms);
  state.counters["voxels_median"] = median(voxels);
}
BENCHMARK(BM_SweepTrajectory1cmSpacing2cm)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_VoxelShapeQuery(benchmark::State& state) {
  CollisionWorld& w = world40();
  ReachSet& set = reachSet(w);
  wm::VoxelSet ngr(0.01);
  for (const auto& r : set.results)
    if (r.grasp) sweepArmPathInto(w, r.fullPath(), ngr);
  const wm::Shape shape = wm::Shape::cylinder(0.04, 0.20);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uy(-0.35, 0.35);
  int hits = 0;
  for (auto _ : state) {
    hits += ngr.intersects(shape, poseFromXYZYaw(ux(rng), uy(rng), 0.10, 0.0));
  }
  state.counters["ngr_voxels"] = ngr.count();
  state.counters["hit_pct"] = benchmark::Counter(100.0 * hits, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_VoxelShapeQuery)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
