// octoclear plan: the TAMP core on one scene (paper Algorithm 1), writing plan.json, the
// Fig. 13-style listing and a top-view picture, then validating the written plan.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "motion_factory.h"
#include "run_common.h"
#include "plan_core.h"
#include "run_pipeline.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_io.h"

namespace octoclear::apps {
namespace {

struct PlanOptions {
  std::string scene;
  int target = -1;
  std::string method = "ngr";
  std::string grasps = "side";
  std::uint64_t seed = 0;
  double time_budget_s = tamp::TampConfig{}.time_budget_s;
  long max_motion_calls = tamp::TampConfig{}.max_motion_calls;
  int max_replans = 60;
  std::string export_pddl;
  std::string motion = "robot";
  std::string goal_region;
  std::string out;
  bool overwrite = false;
  bool no_timing = false;
  bool drive_around = false;
  bool base_by_blockers = true;
};


std::string fmtSeconds(double s) {
  std::ostringstream os;
  os << s;
  return os.str();
}

int runPlan(const PlanOptions& o) {
  namespace fs = std::filesystem;
  // --time-budget covers the whole command: loading, planning and drawing plan.png.
  const auto t_start = std::chrono::steady_clock::now();
  const world_model::Scene scene = world_model::loadScene(o.scene);
  world_model::validateRobotPlacement(scene, o.scene);
  const fs::path out(o.out);
  prepareOutputDirectory(out, o.overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse,
                         {"plan.json", "plan.txt", "plan.png"}, {o.scene}, "--overwrite to replace its plan files");

  PlanningOptions planning;
  planning.grasps = o.grasps;
  planning.time_budget_s = o.time_budget_s;
  planning.max_motion_calls = o.max_motion_calls;
  planning.max_replans = o.max_replans;
  planning.drive_around = o.drive_around;
  planning.base_by_blockers = o.base_by_blockers;
  tamp::TampConfig cfg = tampConfigOf(scene, o.method, o.seed, planning);
  cfg.target_id.reset();  // --target, else the scene's (the planner's own default)
  if (o.target >= 0) cfg.target_id = o.target;
  if (!o.goal_region.empty()) {
    cfg.goal_region = parseGoalRegion(o.goal_region);
    const tamp::GoalRegion& g = *cfg.goal_region;
    const double hx = 0.5 * scene.table.length_m, hy = 0.5 * scene.table.width_m;
    if (!(g.min_W.x() < g.max_W.x() && g.min_W.y() < g.max_W.y()))
      throw Error("--goal-region '" + o.goal_region + "': expected xmin < xmax and ymin < ymax");
    if (g.max_W.x() <= -hx || g.min_W.x() >= hx || g.max_W.y() <= -hy || g.min_W.y() >= hy)
      throw Error("--goal-region '" + o.goal_region + "': the region lies wholly off the table of " + o.scene +
                  " (x in [" + std::to_string(-hx) + ", " + std::to_string(hx) + "], y in [" + std::to_string(-hy) +
                  ", " + std::to_string(hy) + "] m)");
  }
  cfg.export_pddl_dir = o.export_pddl;
  if (!cfg.target_id && !scene.target_id)
    throw Error(o.scene + ": the scene names no target_id; choose one with --target ID");

  auto motion = makeMotion(o.motion, scene, o.seed);
  auto tp = tamp::makeEmbeddedTaskPlanner();
  cfg.time_budget_used_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  tamp::PlanResult result = tamp::planClearance(scene, cfg, *motion, *tp);

  // The picture first, in what is left of the budget: when it runs out before or while drawing,
  // the run ends with timeout and no plan.png (none of an earlier run either); plan.json keeps
  // the actions found.
  tamp::PictureConfig picture;
  picture.deadline = t_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(o.time_budget_s));
  const bool drawn = result.status != tamp::PlanStatus::Timeout &&
                     tamp::writePlanPicture(out / "plan.png", scene, result, picture);
  if (!drawn) {
    std::error_code ec;
    fs::remove(out / "plan.png", ec);
    if (result.status == tamp::PlanStatus::Timeout) {
      result.reason += "; plan.png is not drawn";
    } else {
      std::ostringstream why;
      why << "the wall-clock budget of " << o.time_budget_s << " s (--time-budget) ran out while drawing plan.png, "
          << "after the search ended with " << tamp::toString(result.status) << " (" << result.reason << ")";
      result.status = tamp::PlanStatus::Timeout;
      result.reason = why.str();
    }
    result.time_capped = true;
  }
  writeFileAtomic(out / "plan.json", tamp::planToJson(result, !o.no_timing));
  writeFileAtomic(out / "plan.txt", tamp::planListing(scene, result, !o.no_timing));

  // Validate what was written, with a fresh motion level (geometry only); not when the budget
  // ran out, so that the command keeps to it (`octoclear validate` checks such a plan).
  const bool timed_out = result.status == tamp::PlanStatus::Timeout;
  tamp::ValidationReport report;
  report.valid = true;
  if (!timed_out) {
    tamp::ValidatorConfig vc;
    vc.require_goal = result.success();
    if (cfg.goal_region) vc.goal_region = &*cfg.goal_region;
    report = validateWrittenPlan(scene, readFile(out / "plan.json"), (out / "plan.json").string(), o.motion, o.seed,
                                 nullptr, vc);
  }

  const auto& s = result.stats;
  std::cout << "plan: " << tamp::toString(result.status) << " (" << result.reason << ")\n"
            << "  method " << tamp::toString(result.method) << ", target object " << result.target_id << ", "
            << result.actions.size() << " actions, " << s.obstacles_moved << " obstacles moved, "
            << s.moved_twice_or_more << " moved twice or more, " << s.replanning_rounds << " replanning rounds, "
            << s.task_planner_calls << " task-planner calls, " << s.motion_planner_calls << " motion-planner calls, "
            << s.total_s << " s" << (result.time_capped ? " (wall-clock cap hit)" : "") << "\n"
            << "  validator: "
            << (timed_out ? "not run (the budget ran out; check the plan with octoclear validate)"
                          : report.valid ? "valid" : "REJECTED")
            << "\n";
  if (result.optimum) {
    const auto& op = *result.optimum;
    std::cout << "  optimum: " << (op.proven ? "proven " : "bounded ") << op.lower_bound;
    if (op.upper_bound != op.lower_bound)
      std::cout << " .. " << (op.upper_bound < 0 ? std::string("?") : std::to_string(op.upper_bound));
    std::cout << " object(s) to move" << (op.proven ? "" : " (" + op.why_not_proven + ")") << "\n";
  }
  std::cout
            << "  wrote " << (out / "plan.json").string() << ", plan.txt"
            << (drawn ? ", plan.png" : " (no plan.png: the budget ran out)")
            << "\n";
  if (!report.valid) {
    std::cerr << "octoclear plan: the validator rejects the plan:\n" << report.summary() << "\n";
    if (result.success()) {
      std::cerr << "This is a bug; please report it with the command line.\n";
      return kExitInternalError;
    }
  }
  if (!result.success()) {
    std::cerr << "octoclear plan: no plan: " << result.reason << "\n";
    return kExitNoResult;
  }
  return kExitOk;
}

}  // namespace

void registerPlanCommand(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Plan how to clear the way to the target and grasp it (the paper's Algorithm 1); writes "
              "plan.json, plan.txt (listing as in the paper's Fig. 13) and plan.png, and validates the plan.");
  sub->add_option("--scene", o->scene, "Scene JSON (octoclear.scene/1) to plan on")->required()->check(CLI::ExistingFile);
  sub->add_option("--target", o->target, "Id of the object to grasp (default: the scene's target_id)");
  sub->add_option("--method", o->method, "Where obstacles go: ngr (paper), srivastava (random free spot), "
                                        "dogar (NGR of the target only), dogar-waiting (the target's NGR and "
                                        "the waiting obstacle's path), optimal (the exact minimum with a certificate, "
                                        "docs/optimal.md) (default: ngr)")
      ->check(CLI::IsMember({"ngr", "srivastava", "dogar", "dogar-waiting", "optimal"}));
  sub->add_option("--grasps", o->grasps, "Grasp families: side, top or all (default: side, as in the paper)")
      ->check(CLI::IsMember({"side", "top", "all"}));
  sub->add_option("--seed", o->seed, "Seed of every random choice, unsigned 64-bit (default: 0)")
      ->check(unsignedInteger());
  sub->add_option("--max-motion-calls", o->max_motion_calls,
                  "Deterministic work budget: motion-planner calls (reach, place, base move) the whole run may "
                  "make, 0 = unlimited (default: " + std::to_string(o->max_motion_calls) + ")")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--time-budget", o->time_budget_s,
                  "Wall-clock budget of the whole command (loading, search, pose generation, drawing plan.png), "
                  "seconds; running out ends it with the status timeout (exit 1), recorded as time_capped "
                  "(default: " + fmtSeconds(o->time_budget_s) + ")")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-replans", o->max_replans, "Replanning rounds after the first (default: 60)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--export-pddl", o->export_pddl,
                  "Write domain.pddl and problem_roundNN.pddl of every round to this directory (default: off)");
  sub->add_option("--motion", o->motion, "Motion level: robot (URDF robot, IK, FCL, OMPL) or point-arm "
                                         "(kinematics-free gripper sphere, fast) (default: robot)")
      ->check(CLI::IsMember({"robot", "point-arm"}));
  sub->add_option("--goal-region", o->goal_region,
                  "Also put the target down in this region, xmin,ymin,xmax,ymax in metres in W (default: grasp only)");
  sub->add_option("--out", o->out, "Output directory for plan.json, plan.txt, plan.png")
      ->required()
      ->check(nonEmptyOutput());
  sub->add_flag("--overwrite", o->overwrite, "Replace the plan files in a non-empty --out (default: refuse)");
  sub->add_flag("--drive-around", o->drive_around,
                "Drive rather than clear: pick each object from the side of the table where the fewest objects "
                "are in its way, and before moving an obstacle try the object waiting for it from another side "
                "(default: off, as in the paper)");
  sub->add_flag_callback("--first-grasp-base", [o]() { o->base_by_blockers = false; },
                "Ask each object's first path only from its first grasp base, as in the paper's experiment "
                "(default: off: when that path is blocked, the object's other grasp bases along the robot's "
                "side of the table are asked too, a base move along that edge, and the one whose path passes "
                "the fewest objects is kept; every method)");
  sub->add_flag("--no-timing", o->no_timing,
                "Leave the times out of plan.json and plan.txt so that reruns give byte-identical files (default: times included)");
  sub->callback([o, &run]() { run = [o]() { return runPlan(*o); }; });
}

}  // namespace octoclear::apps
