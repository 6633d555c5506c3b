// octoclear validate: replays any plan.json on its scene with the independent validator
// (tamp/validator.h) and lists every rule it breaks, step by step.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.h"
#include "motion_factory.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_io.h"
#include "run_common.h"

namespace octoclear::apps {
namespace {

struct ValidateOptions {
  std::string scene;
  std::string plan;
  std::string motion;   ///< "" = as plan.json says
  std::string robot;    ///< "" = the scene's URDF, or the one plan.json names
  std::string goal_region;
  std::string goal = "auto";
};

int runValidate(const ValidateOptions& o) {
  namespace fs = std::filesystem;
  world_model::Scene scene = world_model::loadScene(o.scene);
  tamp::PlanResult plan;
  try {
    plan = tamp::planFromJson(readFile(o.plan), o.plan);
  } catch (const nlohmann::json::exception& e) {
    // A field of the wrong type (planFromJson names missing fields itself).
    throw Error(o.plan + ": a field has the wrong type: " + e.what());
  }
  // The motion level: as plan.json says ("point-arm" or "robot:NAME"), unless overridden.
  std::string kind = o.motion;
  const std::string& said = plan.motion_name;
  if (kind.empty()) {
    if (said == "point-arm") kind = "point-arm";
    else if (said.rfind("robot:", 0) == 0) kind = "robot";
    else
      throw Error(o.plan + ": motion: \"" + said + "\" is not a motion level this build knows (robot:NAME or "
                  "point-arm); choose one with --motion");
  }
  if (kind == "robot") {
    if (!o.robot.empty()) {
      scene.robot.urdf = fs::absolute(o.robot).string();
    } else if (said.rfind("robot:", 0) == 0) {
      // The robot plan.json names: the scene's, else the one of that name in datasets/robots/.
      const std::string name = said.substr(6);
      auto probe = makeMotion("robot", scene, 0);
      if (probe->name() != said) {
        const fs::path named = fs::path(OCTOCLEAR_DATASETS_DIR) / "robots" / (name + ".urdf");
        if (!fs::exists(named))
          throw Error(o.plan + ": motion: the plan is for robot " + name + ", the scene's robot is " +
                      probe->name().substr(6) + " and there is no " + named.string() + " (choose one with --robot)");
        scene.robot.urdf = named.string();
      }
    }
  }
  auto geometry = makeMotion(kind, scene, plan.seed);

  tamp::ValidatorConfig vc;
  if (o.goal == "auto") vc.require_goal = plan.success();
  else vc.require_goal = o.goal == "required";
  tamp::GoalRegion region;
  if (!o.goal_region.empty()) {
    region = parseGoalRegion(o.goal_region);
    vc.goal_region = &region;
  }
  const tamp::ValidationReport r = tamp::validatePlan(scene, plan, *geometry, vc);
  std::cout << "validate: " << o.plan << " on " << o.scene << " with " << geometry->name() << ": "
            << plan.actions.size() << " steps, status " << tamp::toString(plan.status) << ", goal "
            << (vc.require_goal ? (vc.goal_region ? "target in the goal region" : "target held") : "not required")
            << "\n";
  if (r.valid) {
    std::cout << "  valid\n";
    return kExitOk;
  }
  std::cout << "  INVALID: " << r.issues.size() << " issue(s)\n";
  std::istringstream lines(r.fullText());
  for (std::string l; std::getline(lines, l);) std::cout << "  " << l << "\n";
  return kExitNoResult;
}

}  // namespace

void registerValidateCommand(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate", "Check a plan.json (made by octoclear or not) against its scene as strictly as a robot would: "
                  "joint limits, collisions (objects, table, walls, static map, the robot's own body), "
                  "continuity between steps, grasps, put-downs, the claimed states and the goal. "
                  "Exit 0 valid, 1 invalid (every reason listed: step, rule, values), 2 unreadable input.");
  sub->add_option("--scene", o->scene, "Scene JSON (octoclear.scene/1) the plan was made for")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--plan", o->plan, "Plan JSON (octoclear.plan/1) to check")->required()->check(CLI::ExistingFile);
  sub->add_option("--motion", o->motion,
                  "Motion level whose kinematics and collision model the plan is checked with: robot or point-arm "
                  "(default: the one plan.json names in \"motion\")")
      ->check(CLI::IsMember({"robot", "point-arm"}));
  sub->add_option("--robot", o->robot,
                  "Robot URDF (with its .json config beside it) for --motion robot (default: the robot plan.json "
                  "names, the scene's when they agree)")
      ->check(CLI::ExistingFile);
  sub->add_option("--goal", o->goal,
                  "auto (the target must be held at the end when plan.json's status is success), required or none "
                  "(default: auto)")
      ->check(CLI::IsMember({"auto", "required", "none"}));
  sub->add_option("--goal-region", o->goal_region,
                  "The goal is the target put down in this region, xmin,ymin,xmax,ymax in metres in W, as given to "
                  "plan (default: the target grasped)");
  sub->callback([o, &run]() { run = [o]() { return runValidate(*o); }; });
}

}  // namespace octoclear::apps
