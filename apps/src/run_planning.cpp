// The planning step of `run` and `bench`: the one place that calls the TAMP core (issue 6):
// the clearance planner (paper Algorithm 1) with the chosen method, then the independent
// validator on the plan as written to plan.json.
#include <chrono>
#include <filesystem>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tuple>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/optimal.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/task_planner.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "motion_factory.h"
#include "run_common.h"
#include "plan_core.h"
#include "run_pipeline.h"

namespace octoclear::apps {
namespace wm = octoclear::world_model;

const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> methods{"ngr", "srivastava", "dogar", "dogar-waiting", "optimal"};
  return methods;
}

namespace {


PlanPicture pictureOf(const tamp::PlanResult& r) {
  PlanPicture pic;
  std::map<int, Pose> where = r.initial.X_WO;
  for (std::size_t i = 0; i < r.actions.size(); ++i) {
    const auto& a = r.actions[i];
    const int step = static_cast<int>(i) + 1;
    if (a.tcp_path_W.size() >= 2) {
      PlanPicture::Path p;
      p.step = step;
      for (const auto& q : a.tcp_path_W) p.xy_W.emplace_back(q.x(), q.y());
      pic.arm_paths.push_back(p);
    }
    if (a.kind == tamp::ActionKind::MoveBase &&
        std::hypot(a.base_to.x - a.base_from.x, a.base_to.y - a.base_from.y) +
                std::abs(wrapAngle(a.base_to.yaw - a.base_from.yaw)) > 1e-6) {
      PlanPicture::BaseMove m;
      m.step = step;
      m.path.push_back(a.base_from);
      for (const auto& w : a.base_trajectory.waypoints) m.path.push_back(w);
      m.path.push_back(a.base_to);
      pic.base_moves.push_back(m);
    }
    if ((a.kind == tamp::ActionKind::PutDownForClearance ||
         a.kind == tamp::ActionKind::PutDownGeneral) && a.object_id >= 0) {
      PlanPicture::PutDown d;
      d.step = step;
      d.object_id = a.object_id;
      const auto it = where.find(a.object_id);
      const Vec3 from = it != where.end() ? Vec3(it->second.translation()) : Vec3(a.X_WO_put.translation());
      d.from_W = Vec2(from.x(), from.y());
      d.to_W = Vec2(a.X_WO_put.translation().x(), a.X_WO_put.translation().y());
      pic.put_downs.push_back(d);
    }
    where = a.after.X_WO;
  }
  // The NGR of every put-down (united: each held the parts learned by then) and the
  // candidates every put-down considered.
  std::set<std::pair<long, long>> seen;
  for (const auto& pd : r.put_downs)
    for (const auto& c : pd.candidates_W) {
      const auto key = std::make_pair(std::lround(c.x() * 1000), std::lround(c.y() * 1000));
      if (seen.insert(key).second) pic.clearance_candidates_W.push_back(c);
    }
  std::set<std::pair<long, long>> ngr_seen;
  for (const auto& pd : r.put_downs) {
    const tamp::SweptRegion& ngr = pd.ngr;
    if (ngr.empty()) continue;
    pic.ngr_cell_m = ngr.resolutionM();
    for (int iy = 0; iy < ngr.rows(); ++iy)
      for (int ix = 0; ix < ngr.cols(); ++ix) {
        if (!std::isfinite(ngr.lowestZ(ix, iy))) continue;
        const Vec2 c = ngr.cellCentre(ix, iy);
        if (ngr_seen.insert({std::lround(c.x() * 1e4), std::lround(c.y() * 1e4)}).second) pic.ngr_cells_W.push_back(c);
      }
  }
  return pic;
}

}  // namespace

namespace {

/// Top-view cells (centres, W) of the columns holding any of `voxels_W`, sorted.
std::vector<Vec2> topViewCells(const std::vector<Vec3>& voxels_W, double cell_m) {
  std::set<std::pair<long, long>> cells;
  for (const Vec3& v : voxels_W)
    cells.emplace(static_cast<long>(std::floor(v.x() / cell_m)), static_cast<long>(std::floor(v.y() / cell_m)));
  std::vector<Vec2> out;
  out.reserve(cells.size());
  for (const auto& [ix, iy] : cells) out.emplace_back((ix + 0.5) * cell_m, (iy + 0.5) * cell_m);
  return out;
}

/// The unknown obstacle voxels that a plan's arm motions sweep through (top view: at or above
/// the lowest swept height of their column), objects picked before an action having freed
/// their shadows.
std::vector<Vec3> sweptUnknownObstacles(const wm::Scene& scene, const tamp::PlanResult& plan,
                                        const tamp::StaticMap& sm, const tamp::MotionInterface& motion) {
  std::set<std::tuple<long, long, long>> seen;
  std::vector<Vec3> out;
  std::set<int> moved;
  const double res = 0.01;
  for (const auto& a : plan.actions) {
    if (!a.arm_trajectory.waypoints.empty() || !a.retreat_trajectory.waypoints.empty()) {
      tamp::SweptRegion region = tamp::SweptRegion::overTable(scene.table, res, 0.3);
      if (!a.arm_trajectory.waypoints.empty()) motion.sweep(a.base, a.arm_trajectory, std::nullopt, region);
      if (!a.retreat_trajectory.waypoints.empty()) motion.sweep(a.base, a.retreat_trajectory, std::nullopt, region);
      for (const Vec3& v : sm.unknownObstacleVoxels(moved)) {
        const int ix = static_cast<int>(std::floor((v.x() - region.minW().x()) / region.resolutionM()));
        const int iy = static_cast<int>(std::floor((v.y() - region.minW().y()) / region.resolutionM()));
        if (ix < 0 || iy < 0 || ix >= region.cols() || iy >= region.rows()) continue;
        if (!(region.lowestZ(ix, iy) <= v.z() + 0.5 * res)) continue;
        if (seen.emplace(std::lround(v.x() / res * 2), std::lround(v.y() / res * 2), std::lround(v.z() / res * 2)).second)
          out.push_back(v);
      }
    }
    if (a.kind == tamp::ActionKind::PickUp && a.object_id >= 0) moved.insert(a.object_id);
  }
  return out;
}

/// The static map of a perceived scene (the same obstacles for the planner and the validator).
struct StaticMapSetup {
  std::shared_ptr<const tamp::StaticMap> map;  ///< null when not used
  std::shared_ptr<const wm::OccupancyMap> occupancy;
  tamp::StaticMapConfig config;
  Vec3 origin_W = Vec3::Zero();
};

/// Builds the static map from `map` (robot motion level, --unknown-space) and describes it in `report`.
StaticMapSetup buildStaticMap(const wm::Scene& scene, const wm::OccupancyMap& map, const PlanningOptions& planning,
                              std::optional<Vec3> sensor_origin_W, StaticMapSummary& report) {
  StaticMapSetup setup;
  setup.config.unknown_space = tamp::parseUnknownSpacePolicy(planning.unknown_space);
  if (scene.target_id) setup.config.shadow_free_ids = {*scene.target_id};
  setup.origin_W = sensor_origin_W ? *sensor_origin_W
                                   : (scene.perception ? Vec3(scene.perception->X_WS.translation()) : Vec3::Zero());
  const auto ts = std::chrono::steady_clock::now();
  setup.occupancy = std::make_shared<const wm::OccupancyMap>(map);
  auto sm = std::make_shared<const tamp::StaticMap>(setup.occupancy, scene, setup.origin_W, setup.config);
  auto& s = report;
  s.used = true;
  s.unknown_space = tamp::toString(setup.config.unknown_space);
  s.counts = sm->counts();
  s.box_W = sm->unknownBox();
  const std::vector<Vec3> st = sm->staticOccupiedVoxels(0.10);
  s.static_voxels = st.size();
  s.static_cells_W = topViewCells(st, s.cell_m);
  s.unknown_cells_W = topViewCells(sm->unknownObstacleVoxels(), s.cell_m);
  s.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - ts).count();
  s.assumptions = sm->assumptions({});
  setup.map = sm;
  return setup;
}

/// When the plan failed with unknown space an obstacle: plans once more with it free and says in
/// `report` whether the unknown space is what blocks (naming the unknown voxels that plan's arm
/// sweeps through); that plan when it keeps clear of every unknown obstacle.
std::optional<tamp::PlanResult> planWithUnknownSpaceFree(const wm::Scene& scene, const tamp::TampConfig& config,
                                                         const PlanningOptions& planning, std::uint64_t seed,
                                                         const StaticMapSetup& setup, StaticMapSummary& report) {
  tamp::StaticMapConfig free_cfg = setup.config;
  free_cfg.unknown_space = tamp::UnknownSpacePolicy::Free;
  auto free_map = std::make_shared<const tamp::StaticMap>(setup.occupancy, scene, setup.origin_W, free_cfg);
  auto free_motion = makeMotion(planning.motion, scene, seed, free_map);
  auto tp2 = tamp::makeEmbeddedTaskPlanner();
  const tamp::PlanResult rf = tamp::planClearance(scene, config, *free_motion, *tp2);
  auto& s = report;
  if (!rf.success()) {
    s.blocking = "with unknown space free the planner fails too (" + std::string(tamp::toString(rf.status)) +
                 "): the unknown space is not what blocks";
  } else {
    // The plan found with unknown space free, checked against the unknown obstacles.
    tamp::ValidatorConfig vc;
    vc.require_goal = true;
    const tamp::ValidationReport vr =
        validateWrittenPlan(scene, tamp::planToJson(rf, true), "plan.json", planning.motion, seed, setup.map, vc);
    const std::vector<Vec3> v = sweptUnknownObstacles(scene, rf, *setup.map, *free_motion);
    std::map<int, int> by_owner;  // object id (-1: not a shadow) -> voxels
    for (const Vec3& p : v) ++by_owner[setup.map->shadowOwnerAt(p)];
    std::ostringstream m;
    m << "with unknown space free a plan of " << rf.actions.size() << " actions exists";
    if (vr.valid) {
      m << " and it keeps clear of every unknown obstacle (validated against them): it is the plan";
      s.replanned_free = true;
    } else {
      std::string first = vr.summary();
      if (first.find('\n') != std::string::npos) first = first.substr(0, first.find('\n'));
      m << "; against the unknown obstacles the validator says: " << first << ". Its arm sweeps (top view) through "
        << v.size() << " unknown obstacle voxels";
      std::string parts;
      for (const auto& [id, n] : by_owner)
        parts += (parts.empty() ? "" : ", ") + std::to_string(n) +
                 (id >= 0 ? " in the shadow of OBJECT" + std::to_string(id) + " (not moved by then)" : " behind static voxels or with nothing in front");
      if (!parts.empty()) m << ": " << parts;
      if (!v.empty()) {
        Vec3 lo = v.front(), hi = v.front();
        for (const Vec3& p : v) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        m << " (centres x " << fixed(lo.x(), 3) << ".." << fixed(hi.x(), 3) << ", y " << fixed(lo.y(), 3) << ".."
          << fixed(hi.y(), 3) << ", z " << fixed(lo.z(), 3) << ".." << fixed(hi.z(), 3)
          << " m; run.json lists them, report.png draws them red)";
      }
      s.blocking_cells_W = topViewCells(v, s.cell_m);
      s.blocking_voxels_W.assign(v.begin(), v.begin() + static_cast<long>(std::min<std::size_t>(v.size(), 200)));
    }
    s.blocking = m.str();
  }
  if (!s.replanned_free) return std::nullopt;
  tamp::PlanResult fallback = rf;
  fallback.assumptions = setup.map->assumptions({});
  std::set<int> moved;
  for (const auto& a : fallback.actions)
    if (a.kind == tamp::ActionKind::PickUp && a.object_id >= 0) moved.insert(a.object_id);
  fallback.assumptions = setup.map->assumptions(moved);
  return fallback;
}

/// The outcome's figures from the plan (everything but the written files and the validation).
void fillOutcome(const tamp::PlanResult& r, PlanOutcome& out) {
  out.status = tamp::toString(r.status);
  out.success = r.success();
  out.reason = r.reason;
  out.obstacles_moved = r.stats.obstacles_moved;
  out.moved_twice = r.stats.moved_twice_or_more;
  out.replans = r.stats.replanning_rounds;
  out.task_planner_calls = r.stats.task_planner_calls;
  out.motion_planner_calls = static_cast<int>(r.stats.motion_planner_calls);
  out.plan_actions = static_cast<int>(r.actions.size());
  out.task_planner_ms = 1000.0 * r.stats.task_planning_s;
  out.motion_planner_ms = 1000.0 * r.stats.motion_planning_s;
  out.picture = pictureOf(r);
  out.obstacle_moves = r.stats.obstacle_moves;
  out.time_capped = r.time_capped;
  out.obstructions_dropped = r.stats.obstructions_dropped;
  out.base_moves_merged = r.stats.base_moves_merged;
  if (r.optimum) {
    out.opt_lower = r.optimum->lower_bound;
    out.opt_upper = r.optimum->upper_bound;
    out.opt_proven = r.optimum->proven;
  }
  out.relaxed_put_downs = r.stats.ngr_relaxed;
}

}  // namespace

tamp::TampConfig tampConfigOf(const wm::Scene& scene, const std::string& method, std::uint64_t seed,
                              const PlanningOptions& planning) {
  tamp::TampConfig config;
  config.method = tamp::methodFromString(method);
  config.seed = seed;
  config.target_id = scene.target_id;
  config.grasps = tamp::graspSetFromString(planning.grasps);
  config.time_budget_s = planning.time_budget_s;
  config.max_motion_calls = planning.max_motion_calls;
  config.max_replans = planning.max_replans;
  config.drive_around = planning.drive_around;
  config.grasp_base_by_blockers = planning.base_by_blockers;
  return config;
}

tamp::ValidationReport validateWrittenPlan(const wm::Scene& scene, const std::string& plan_json,
                                           const std::string& source, const std::string& motion, std::uint64_t seed,
                                           std::shared_ptr<const tamp::StaticMap> static_map,
                                           const tamp::ValidatorConfig& config) {
  const tamp::PlanResult written = tamp::planFromJson(plan_json, source);
  auto geometry = makeMotion(motion, scene, seed, std::move(static_map));
  return tamp::validatePlan(scene, written, *geometry, config);
}

PlanOutcome planScene(const wm::Scene& scene, const wm::OccupancyMap* map,
                      const std::string& method, std::uint64_t seed, const PlanningOptions& planning,
                      std::optional<Vec3> sensor_origin_W, const tamp::PlanResult* ngr_plan) {
  if (!scene.target_id) throw Error("planning needs a target (scene.target_id is not set)");
  const tamp::TampConfig config = tampConfigOf(scene, method, seed, planning);
  PlanOutcome out;
  StaticMapSetup setup;
  if (map && planning.use_static_map && planning.motion == "robot")
    setup = buildStaticMap(scene, *map, planning, sensor_origin_W, out.static_map);
  const std::shared_ptr<const tamp::StaticMap>& static_map = setup.map;
  auto motion = makeMotion(planning.motion, scene, seed, static_map);
  auto task_planner = tamp::makeEmbeddedTaskPlanner();
  const auto t0 = std::chrono::steady_clock::now();
  tamp::OptimalConfig optimal;
  optimal.loop_result = ngr_plan;
  const tamp::PlanResult r_first = config.method == tamp::Method::Optimal && ngr_plan && !static_map
                                       ? tamp::planOptimal(scene, config, *motion, optimal)
                                       : tamp::planClearance(scene, config, *motion, *task_planner);
  if (config.method == tamp::Method::Ngr && !static_map) out.ngr_result = std::make_shared<tamp::PlanResult>(r_first);
  std::optional<tamp::PlanResult> fallback;
  out.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (static_map && !r_first.assumptions.empty()) out.static_map.assumptions = r_first.assumptions;
  if (static_map && !r_first.success() && setup.config.unknown_space == tamp::UnknownSpacePolicy::Obstacle &&
      out.static_map.counts.obstacles > 0 && planning.motion == "robot")
    fallback = planWithUnknownSpaceFree(scene, config, planning, seed, setup, out.static_map);
  const tamp::PlanResult& r = out.static_map.replanned_free ? *fallback : r_first;
  if (out.static_map.replanned_free) out.static_map.assumptions = r.assumptions;
  out.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  fillOutcome(r, out);
  out.validate_ms = NAN;
  if (!out.success) return out;

  out.plan_json = tamp::planToJson(r, /*include_timing=*/true);
  out.listing = tamp::planListing(scene, r);
  // Validate what was written: the plan as read back from plan.json, on a fresh motion level.
  const auto t1 = std::chrono::steady_clock::now();
  tamp::ValidatorConfig vc;
  vc.require_goal = true;
  const tamp::ValidationReport report =
      validateWrittenPlan(scene, out.plan_json, "plan.json", planning.motion, seed, static_map, vc);
  out.validate_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  out.validated = report.valid;
  if (!report.valid) {
    // One line, for runs.csv and the terminal: the issues joined with "; ".
    std::string summary = report.summary();
    for (std::size_t p = summary.find('\n'); p != std::string::npos; p = summary.find('\n', p))
      summary.replace(p, 1, "; ");
    out.reason = "validator: " + summary;
  }
  return out;
}
}  // namespace octoclear::apps
