#include "run_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "octoclear/perception/perception.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/pose_generation.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"
#include "run_render.h"

namespace octoclear::apps {
namespace wm = octoclear::world_model;

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::uint64_t benchSceneSeed(int objects, int scene_index, std::uint64_t seed_base) {
  return seed_base + 1000ull * static_cast<std::uint64_t>(objects) +
         static_cast<std::uint64_t>(scene_index) + 1ull;
}

std::optional<int> farthestFromRobot(const wm::Scene& scene) {
  std::optional<int> best;
  double best_d = -1.0;
  for (const auto& o : scene.objects) {
    const double dx = o.X_WO.translation().x() - scene.robot.base.x;
    const double dy = o.X_WO.translation().y() - scene.robot.base.y;
    const double d = std::hypot(dx, dy);
    if (d > best_d + 1e-12 || (std::abs(d - best_d) <= 1e-12 && best && o.id < *best)) {
      best_d = d;
      best = o.id;
    }
  }
  return best;
}

bool addWall(wm::Table& table, wm::TableEdge edge) {
  if (std::find(table.walls.begin(), table.walls.end(), edge) != table.walls.end()) return false;
  table.walls.push_back(edge);
  return true;
}

PickableTarget farthestPickable(const wm::Scene& scene, tamp::MotionInterface& motion, tamp::GraspSet grasps,
                                std::uint64_t seed) {
  PickableTarget out;
  // The cheap filter: a grasp fits, and the workspace holds the centre from some base pose.
  struct Kept {
    double distance;
    const wm::MovableObject* object;
    std::vector<tamp::GraspCandidate> grasps;
  };
  std::vector<Kept> kept;
  for (const auto& o : scene.objects) {
    auto g = motion.grasps(o, grasps);
    if (g.empty()) continue;
    const Vec3 c = o.X_WO.translation();
    if (!motion.inWorkspace(scene.robot.base, c) &&
        tamp::basePosesFor(scene.table, scene.robot.base, c.head<2>(), motion).empty())
      continue;
    kept.push_back({std::hypot(c.x() - scene.robot.base.x, c.y() - scene.robot.base.y), &o, std::move(g)});
  }
  out.candidates = kept.size();
  // Farthest first (ties: the smaller id); the first the arm reaches with the others ignored.
  std::stable_sort(kept.begin(), kept.end(), [](const Kept& l, const Kept& r) {
    if (std::abs(l.distance - r.distance) > 1e-12) return l.distance > r.distance;
    return l.object->id < r.object->id;
  });
  const tamp::WorldState start = tamp::initialWorldState(scene, motion);
  unsigned query = 0;
  for (const Kept& k : kept) {
    const wm::MovableObject& o = *k.object;
    for (const auto& base : tamp::graspBaseCandidates(scene.table, scene.robot.base, o.X_WO.translation(), motion)) {
      tamp::WorldState state = start;
      state.base = base;
      tamp::MotionQuery q;
      q.seed = static_cast<unsigned>((seed * 0x9E3779B97F4A7C15ull + 7919ull * ++query) >> 32);
      const tamp::MotionResult r = motion.reach(state, o.id, k.grasps, q);
      if (r.status == tamp::MotionStatus::Ok || r.status == tamp::MotionStatus::Blocked) {
        out.id = o.id;
        return out;
      }
    }
    ++out.out_of_reach;
  }
  return out;
}

std::optional<int> nearestTo(const wm::Scene& scene, double x_m, double y_m) {
  std::optional<int> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& o : scene.objects) {
    const double d = std::hypot(o.X_WO.translation().x() - x_m, o.X_WO.translation().y() - y_m);
    if (d < best_d - 1e-12 || (std::abs(d - best_d) <= 1e-12 && best && o.id < *best)) {
      best_d = d;
      best = o.id;
    }
  }
  return best;
}

std::optional<int> matchPerceivedObject(const wm::Scene& truth, int gt_id,
                                        const wm::Scene& perceived, double max_distance_m) {
  const wm::MovableObject* o = truth.findObject(gt_id);
  if (!o || !truth.camera || !perceived.perception) return std::nullopt;
  // Ground-truth W -> camera (the cloud's frame S) -> perceived W'.
  const Vec3 p_S = truth.camera->X_WC.inverse() * o->X_WO.translation();
  const Vec3 p_W = perceived.perception->X_WS * p_S;
  // Compare footprint centres: a perceived object may be shorter than the true one (its top
  // unseen), so its centre's height differs.
  std::optional<int> best;
  double best_d = max_distance_m;
  for (const auto& q : perceived.objects) {
    const double d = std::hypot(q.X_WO.translation().x() - p_W.x(), q.X_WO.translation().y() - p_W.y());
    if (d <= best_d) {
      best_d = d;
      best = q.id;
    }
  }
  return best;
}

RunRow runScene(const SceneJob& job) { return runSceneMethods(job, {job.method}).front(); }

std::vector<RunRow> runSceneMethods(const SceneJob& job, const std::vector<std::string>& methods) {
  std::vector<PlanRun> runs;
  for (const auto& m : methods) runs.push_back({m, 0, job.seed});
  return runScenePlans(job, runs);
}

namespace {

/// The phases a scene's runs share: generate, render and perceive (job.perceive), choose the
/// target. Fills `base` (counts, times) and the scene and map to plan on; false, with base's
/// status and reason, when they end the scene.
bool prepareScene(const SceneJob& job, RunRow& base, wm::Scene& planned, std::optional<wm::OccupancyMap>& map) {
  auto t0 = std::chrono::steady_clock::now();
  wm::GeneratorConfig gen = wm::generatorPreset(job.preset);
  gen.objects = job.objects;
  gen.seed = job.seed;
  const wm::Scene truth = wm::generateScene(gen);
  base.times.generate_ms = msSince(t0);
  base.objects_in_scene = static_cast<int>(truth.objects.size());
  planned = truth;
  if (job.perceive) {
    t0 = std::chrono::steady_clock::now();
    const wm::PointCloud cloud = renderSceneCloud(truth, job.seed);
    base.times.render_ms = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    perception::PerceptionConfig pc;
    perception::PerceptionResult perceived = perception::perceive(cloud, pc);
    base.times.perceive_ms = msSince(t0);
    base.objects_found = static_cast<int>(perceived.scene.objects.size());
    if (perceived.status != perception::PerceptionStatus::Ok) {
      base.status = std::string("perception_") + perception::toString(perceived.status);
      base.reason = "perception found no usable table or objects";
      return false;
    }
    planned = perceived.scene;
    // The walls perception saw, and the generated room's (known even where unseen).
    for (const auto e : truth.table.walls) addWall(planned.table, e);
    planned.table.base_edges = truth.table.base_edges;  // the experiment's, not seen
    planned.target_id.reset();
    if (truth.target_id) planned.target_id = matchPerceivedObject(truth, *truth.target_id, planned);
    if (!planned.target_id) {
      base.status = "no_target";
      base.reason = "perception did not find the ground-truth target";
      return false;
    }
    map = std::move(perceived.map);
  } else {
    base.objects_found = base.objects_in_scene;
    if (!planned.target_id) planned.target_id = farthestFromRobot(planned);
  }
  base.target_id = planned.target_id ? *planned.target_id : -1;
  if (!planned.target_id) {
    base.status = "no_target";
    base.reason = "the scene has no objects";
    return false;
  }
  return true;
}

/// A plan's outcome into its row of runs.csv (status, counts, times).
void copyOutcome(const PlanOutcome& plan, RunRow& row) {
  row.status = plan.status;
  row.success = plan.success;
  row.validated = plan.validated;
  row.reason = plan.reason;
  row.obstacles_moved = plan.obstacles_moved;
  row.moved_twice = plan.moved_twice;
  row.obstacle_moves = plan.obstacle_moves;
  row.replans = plan.replans;
  row.task_planner_calls = plan.task_planner_calls;
  row.motion_planner_calls = plan.motion_planner_calls;
  row.plan_actions = plan.plan_actions;
  row.time_capped = plan.time_capped;
  row.obstructions_dropped = plan.obstructions_dropped;
  row.base_moves_merged = plan.base_moves_merged;
  row.opt_lower = plan.opt_lower;
  row.opt_upper = plan.opt_upper;
  row.opt_proven = plan.opt_proven;
  row.relaxed_put_downs = plan.relaxed_put_downs;
  row.times.plan_ms = plan.plan_ms;
  row.times.task_planner_ms = plan.task_planner_ms;
  row.times.motion_planner_ms = plan.motion_planner_ms;
  row.times.validate_ms = plan.validate_ms;
}

}  // namespace

std::vector<RunRow> runScenePlans(const SceneJob& job, const std::vector<PlanRun>& runs) {
  RunRow base;
  base.objects = job.objects;
  base.scene_index = job.scene_index;
  base.seed = job.seed;
  base.perceive = job.perceive;
  base.times.render_ms = NAN;
  base.times.perceive_ms = NAN;
  base.times.plan_ms = NAN;
  base.times.task_planner_ms = NAN;
  base.times.motion_planner_ms = NAN;
  base.times.validate_ms = NAN;
  auto rowsFrom = [&](const RunRow& r, double shared_ms) {
    std::vector<RunRow> rows;
    for (const auto& run : runs) {
      RunRow row = r;
      row.method = run.method;
      row.repeat = run.repeat;
      row.plan_seed = run.plan_seed;
      row.times.total_ms = shared_ms;
      rows.push_back(row);
    }
    return rows;
  };
  const auto t_start = std::chrono::steady_clock::now();
  wm::Scene planned;
  std::optional<wm::OccupancyMap> map;
  try {
    if (!prepareScene(job, base, planned, map)) return rowsFrom(base, msSince(t_start));
  } catch (const Error& e) {
    base.status = "error";
    base.reason = e.what();
    return rowsFrom(base, msSince(t_start));
  } catch (const std::exception& e) {
    base.status = "internal_error";
    base.reason = e.what();
    return rowsFrom(base, msSince(t_start));
  }
  const double shared_ms = msSince(t_start);
  std::vector<RunRow> rows;
  // ngr's result per planning seed: optimal plans ngr first on the same scene and seed.
  std::map<std::uint64_t, std::shared_ptr<const tamp::PlanResult>> ngr_results;
  for (const auto& run : runs) {
    RunRow row = base;
    row.method = run.method;
    row.repeat = run.repeat;
    row.plan_seed = run.plan_seed;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const auto ngr = run.method == "optimal" ? ngr_results.find(run.plan_seed) : ngr_results.end();
      PlanOutcome outcome = planScene(planned, map ? &*map : nullptr, run.method, run.plan_seed, job.planning,
                                      std::nullopt, ngr != ngr_results.end() ? ngr->second.get() : nullptr);
      if (outcome.ngr_result) ngr_results[run.plan_seed] = outcome.ngr_result;
      copyOutcome(outcome, row);
    } catch (const Error& e) {
      row.status = "error";
      row.reason = e.what();
    } catch (const std::exception& e) {
      row.status = "internal_error";
      row.reason = e.what();
    }
    row.times.total_ms = shared_ms + msSince(t0);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace octoclear::apps
