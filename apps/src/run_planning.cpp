// The planning step of `run` and `bench`: the one place that calls the TAMP core (issue 6):
// the clearance planner (paper Algorithm 1) with the chosen method, then the independent
// validator on the plan as written to plan.json.
#include <chrono>
#include <filesystem>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/task_planner.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "motion_factory.h"
#include "run_pipeline.h"

namespace octoclear::apps {
namespace wm = octoclear::world_model;

const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> methods{"ngr", "srivastava", "dogar"};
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
  // The NGR of the last clearance put-down (it holds every part learned by then) and the
  // candidates every put-down considered.
  std::set<std::pair<long, long>> seen;
  for (const auto& pd : r.put_downs)
    for (const auto& c : pd.candidates_W) {
      const auto key = std::make_pair(std::lround(c.x() * 1000), std::lround(c.y() * 1000));
      if (seen.insert(key).second) pic.clearance_candidates_W.push_back(c);
    }
  const tamp::SweptRegion* ngr = nullptr;
  for (const auto& pd : r.put_downs)
    if (!pd.ngr.empty()) ngr = &pd.ngr;
  if (ngr) {
    pic.ngr_cell_m = ngr->resolutionM();
    for (int iy = 0; iy < ngr->rows(); ++iy)
      for (int ix = 0; ix < ngr->cols(); ++ix)
        if (std::isfinite(ngr->lowestZ(ix, iy))) pic.ngr_cells_W.push_back(ngr->cellCentre(ix, iy));
  }
  return pic;
}

}  // namespace

PlanOutcome planScene(const wm::Scene& scene, const wm::OccupancyMap* /*map*/,
                      const std::string& method, std::uint64_t seed, const PlanningOptions& planning) {
  if (!scene.target_id) throw Error("planning needs a target (scene.target_id is not set)");
  tamp::TampConfig config;
  config.method = tamp::methodFromString(method);
  config.seed = seed;
  config.target_id = scene.target_id;
  config.grasps = tamp::graspSetFromString(planning.grasps);
  config.time_budget_s = planning.time_budget_s;
  config.max_motion_calls = planning.max_motion_calls;
  config.max_replans = planning.max_replans;

  PlanOutcome out;
  auto motion = makeMotion(planning.motion, scene, seed);
  auto task_planner = tamp::makeEmbeddedTaskPlanner();
  const auto t0 = std::chrono::steady_clock::now();
  const tamp::PlanResult r = tamp::planClearance(scene, config, *motion, *task_planner);
  out.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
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
  out.validate_ms = NAN;
  if (!out.success) return out;

  out.plan_json = tamp::planToJson(r, /*include_timing=*/true);
  out.listing = tamp::planListing(scene, r);
  // Validate what was written: the plan as read back from plan.json, on a fresh motion level.
  const auto t1 = std::chrono::steady_clock::now();
  const tamp::PlanResult written = tamp::planFromJson(out.plan_json, "plan.json");
  auto geometry = makeMotion(planning.motion, scene, seed);
  tamp::ValidatorConfig vc;
  vc.require_goal = true;
  const tamp::ValidationReport report = tamp::validatePlan(scene, written, *geometry, vc);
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
