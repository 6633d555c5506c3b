// octoclear reach: can the robot grasp an object of a scene, and if not, which objects block
// which grasp? Prints a summary, writes reach.json and a top-view picture (reach.png).
#include <octomap/OcTree.h>

#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/output_directory.h"
#include "command.h"
#include "motion_factory.h"
#include "octoclear/motion/planner.h"
#include "octoclear/motion/swept_volume.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/scene_io.h"
#include "run_common.h"

namespace octoclear::apps {
namespace fs = std::filesystem;
namespace wm = octoclear::world_model;
using namespace octoclear::motion;

namespace {

struct ReachOptions {
  std::string scene;
  int object = -1;
  std::string grasps = "side";
  std::uint64_t seed = 1;
  std::string out;
  bool overwrite = false;
  std::string planner = "RRTConnect";
  double time_limit_s = 1.0;
  long long max_checks = 0;
  int rotations = 6;
  std::string robot;
  double resolution_m = 0.01;
  bool quiet = false;
};

std::string idList(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

nlohmann::json poseJson(const Pose& X) {
  nlohmann::json j;
  j["translation_m"] = {X.translation().x(), X.translation().y(), X.translation().z()};
  nlohmann::json R = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) R.push_back({X.linear()(r, 0), X.linear()(r, 1), X.linear()(r, 2)});
  j["rotation"] = R;
  return j;
}

nlohmann::json pathJson(const ArmPath& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& q : p.waypoints) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < q.size(); ++i) row.push_back(q[i]);
    a.push_back(row);
  }
  return a;
}

/// Grasp rotations per family at most this (each is one IK and planning problem).
constexpr int kMaxRotations = 360;

// Top view of the table: objects, robot base, the swept volume and the gripper's path.
std::string renderTopView(const wm::Scene& scene, const CollisionWorld& world, const ReachResult& r, int target,
                          const wm::VoxelSet& swept) {
  const double ppm = 400.0;  // pixels per metre
  const double margin = 0.15;
  const auto& t = scene.table;
  const Pose2D base = world.base();
  double x0 = -t.length_m / 2 - margin, x1 = t.length_m / 2 + margin;
  double y0 = std::min(-t.width_m / 2, base.y - 0.4) - margin, y1 = t.width_m / 2 + margin;
  const int W = static_cast<int>(std::ceil((x1 - x0) * ppm)), H = static_cast<int>(std::ceil((y1 - y0) * ppm));
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - x0) * ppm)), static_cast<int>(std::lround((y1 - y) * ppm)));
  };
  cv::rectangle(img, px(-t.length_m / 2, t.width_m / 2), px(t.length_m / 2, -t.width_m / 2), cv::Scalar(190, 215, 230),
                cv::FILLED);
  cv::rectangle(img, px(-t.length_m / 2, t.width_m / 2), px(t.length_m / 2, -t.width_m / 2), cv::Scalar(90, 110, 130), 2);
  for (const auto& w : wm::wallBoxes(t))  // the walls the table stands against
    cv::rectangle(img, px(w.center_W.x() - 0.5 * w.size_m.x(), w.center_W.y() + 0.5 * w.size_m.y()),
                  px(w.center_W.x() + 0.5 * w.size_m.x(), w.center_W.y() - 0.5 * w.size_m.y()), cv::Scalar(90, 90, 90),
                  cv::FILLED);
  // swept volume, projected (voxels above the floor)
  cv::Mat overlay = img.clone();
  const double res = swept.resolution();
  for (const auto& k : swept.keys()) {
    const double x = k.x * res, y = k.y * res;
    cv::rectangle(overlay, px(x, y + res), px(x + res, y), cv::Scalar(230, 160, 90), cv::FILLED);
  }
  cv::addWeighted(overlay, 0.45, img, 0.55, 0.0, img);
  // robot base footprint (the PR2-like base is 0.668 m square)
  {
    const double h = 0.334, c = std::cos(base.yaw), s = std::sin(base.yaw);
    std::vector<cv::Point> pts;
    for (auto [u, v] : std::vector<std::pair<double, double>>{{h, h}, {-h, h}, {-h, -h}, {h, -h}})
      pts.push_back(px(base.x + c * u - s * v, base.y + s * u + c * v));
    cv::polylines(img, pts, true, cv::Scalar(80, 80, 80), 2);
    cv::arrowedLine(img, px(base.x, base.y), px(base.x + 0.25 * c, base.y + 0.25 * s), cv::Scalar(80, 80, 80), 2);
  }
  for (const auto& o : scene.objects) {
    const bool blocker = std::find(r.blocking_ids.begin(), r.blocking_ids.end(), o.id) != r.blocking_ids.end();
    const cv::Scalar fill(o.color.b, o.color.g, o.color.r);
    const cv::Scalar edge = o.id == target ? cv::Scalar(0, 170, 0) : blocker ? cv::Scalar(0, 0, 230) : cv::Scalar(60, 60, 60);
    const int thick = (o.id == target || blocker) ? 3 : 1;
    const Vec3 c = o.X_WO.translation();
    if (o.shape.type == wm::ShapeType::Cylinder) {
      const int rad = static_cast<int>(std::lround(o.shape.radius_m * ppm));
      cv::circle(img, px(c.x(), c.y()), rad, fill, cv::FILLED, cv::LINE_AA);
      cv::circle(img, px(c.x(), c.y()), rad, edge, thick, cv::LINE_AA);
    } else {
      const double yaw = yawOf(o.X_WO), ca = std::cos(yaw), sa = std::sin(yaw);
      const double hx = o.shape.size_x_m / 2, hy = o.shape.size_y_m / 2;
      std::vector<cv::Point> pts;
      for (auto [u, v] : std::vector<std::pair<double, double>>{{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
        pts.push_back(px(c.x() + ca * u - sa * v, c.y() + sa * u + ca * v));
      cv::fillConvexPoly(img, pts, fill, cv::LINE_AA);
      cv::polylines(img, pts, true, edge, thick, cv::LINE_AA);
    }
    cv::putText(img, std::to_string(o.id), px(c.x() - 0.012, c.y() - 0.008), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // gripper (TCP) path
  const ArmPath full = r.fullPath();
  std::vector<cv::Point> tcp;
  for (const auto& q : world.densify(full.waypoints, 0.01)) {
    const Vec3 p = world.tcpInWorld(q).translation();
    tcp.push_back(px(p.x(), p.y()));
  }
  if (tcp.size() >= 2) cv::polylines(img, tcp, false, cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
  if (r.grasp) {
    const Vec3 g = r.grasp->X_WT.translation(), a = r.grasp->X_WT.linear().col(0);
    cv::arrowedLine(img, px(g.x() - 0.08 * a.x(), g.y() - 0.08 * a.y()), px(g.x(), g.y()), cv::Scalar(0, 100, 0), 2);
  }
  std::ostringstream title;
  title << "reach object " << target << ": " << toString(r.status);
  if (!r.blocking_ids.empty()) title << " by " << idList(r.blocking_ids);
  cv::putText(img, title.str(), cv::Point(10, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return encodePng(img.ptr(), img.cols, img.rows, img.step[0], PixelFormat::Bgr8);
}

int runReach(const ReachOptions& opt) {
  const fs::path scene_path = opt.scene;
  const wm::Scene scene = wm::loadScene(scene_path);
  const int target = opt.object >= 0 ? opt.object : (scene.target_id ? *scene.target_id : -1);
  if (target < 0) throw Error("--object: the scene has no target_id; give an object id");
  if (!scene.findObject(target)) {
    std::string ids;
    for (const auto& o : scene.objects) ids += (ids.empty() ? "" : ", ") + std::to_string(o.id);
    throw Error("--object: scene " + scene_path.string() + " has no object with id " + std::to_string(target) +
                " (ids: " + ids + ")");
  }
  const GraspFamilies families = graspFamiliesFromString(opt.grasps);
  if (opt.rotations < 1 || opt.rotations > kMaxRotations)
    throw Error("--rotations: must be in [1, " + std::to_string(kMaxRotations) + "], got " + std::to_string(opt.rotations));
  fs::path robot_path;
  if (!opt.robot.empty()) {
    robot_path = opt.robot;
  } else {
    fs::path urdf = scene.robot.urdf;
    if (!urdf.is_absolute()) urdf = robotsDir() / urdf;
    robot_path = urdf.replace_extension(".json");
  }
  auto robot = RobotModel::load(robot_path);
  std::shared_ptr<octomap::OcTree> map;
  if (!scene.static_map_file.empty()) {
    const fs::path mp = scene_path.parent_path() / scene.static_map_file;
    if (!fs::exists(mp)) throw Error("scene " + scene_path.string() + ": static_map_file " + mp.string() + " does not exist");
    map = std::make_shared<octomap::OcTree>(0.01);
    if (!map->readBinary(mp.string())) throw Error("static map " + mp.string() + ": not a readable OctoMap .bt file");
  }
  CollisionWorld world = CollisionWorld::fromScene(robot, scene, map);
  PlannerConfig pc;
  pc.planner = opt.planner;
  pc.time_limit_s = opt.time_limit_s;
  if (opt.max_checks < 0) throw Error("--max-checks must be >= 0, got " + std::to_string(opt.max_checks));
  pc.max_checks = opt.max_checks;
  pc.seed = opt.seed;
  pc.ik.seed = opt.seed;
  // Everything that can be refused is checked before --out is touched, and --out before planning.
  if (!opt.out.empty())
    prepareOutputDirectory(opt.out, opt.overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse,
                           {"reach.json", "reach.png"}, {scene_path, robot_path}, "--overwrite to replace its files");
  MotionPlanner planner(world, pc);
  ReachRequest req;
  req.object_id = target;
  req.families = families;
  req.grasp_config.rotations = opt.rotations;
  req.stop_at_first_free = false;
  const ReachResult r = planner.reach(req);
  if (!opt.quiet) {
    const wm::MovableObject* o = scene.findObject(target);
    std::cout << "object " << target << " (" << o->name << "): ";
    if (r.status == ArmPlanStatus::Solved) std::cout << "can be grasped (" << r.grasp->name() << ")\n";
    else if (r.status == ArmPlanStatus::Blocked)
      std::cout << "blocked; fewest blockers with grasp " << r.grasp->name() << ": " << idList(r.blocking_ids) << "\n";
    else std::cout << "cannot be grasped (" << toString(r.status) << ")\n";
    if (r.time_capped)
      std::cout << "warning: a planner call hit the wall-clock cap; this result may differ between runs "
                   "(raise --time-limit or lower --max-checks)\n";
    for (const auto& g : r.per_grasp) {
      std::cout << "  " << std::left << std::setw(6) << g.grasp.name() << " " << std::setw(16) << toString(g.status);
      if (g.status == ArmPlanStatus::Blocked) std::cout << " blocked by " << idList(g.blocking_ids);
      if (g.status == ArmPlanStatus::Solved || g.status == ArmPlanStatus::Blocked)
        std::cout << "  (path " << std::fixed << std::setprecision(2) << g.path_length << " rad)";
      std::cout << "\n";
    }
  }
  if (!opt.out.empty()) {
    const fs::path out = opt.out;
    SweepConfig sc;
    sc.resolution_m = opt.resolution_m;
    const wm::VoxelSet swept = r.grasp ? sweepArmPath(world, r.fullPath(), sc) : wm::VoxelSet(opt.resolution_m);
    nlohmann::json j;
    j["format"] = "octoclear.reach/1";
    j["scene"] = scene_path.string();
    j["object_id"] = target;
    j["status"] = toString(r.status);
    j["blocking_ids"] = r.blocking_ids;
    j["seed"] = opt.seed;
    j["planner"] = opt.planner;
    j["arm_joints"] = robot->armJointNames();
    if (r.grasp) {
      j["grasp"] = {{"name", r.grasp->name()}, {"X_WT", poseJson(r.grasp->X_WT)}, {"X_WP", poseJson(r.grasp->X_WP)}};
      j["arm_path"] = pathJson(r.arm_path);
      j["approach_path"] = pathJson(r.approach_path);
      j["swept_voxels"] = swept.count();
      j["swept_resolution_m"] = swept.resolution();
    }
    nlohmann::json per = nlohmann::json::array();
    for (const auto& g : r.per_grasp)
      per.push_back({{"grasp", g.grasp.name()}, {"status", toString(g.status)}, {"blocking_ids", g.blocking_ids},
                     {"path_length", g.path_length}});
    j["per_grasp"] = per;
    writeFileAtomic(out / "reach.json", j.dump(2) + "\n");
    writeFileAtomic(out / "reach.png", renderTopView(scene, world, r, target, swept));
    if (!opt.quiet) std::cout << "wrote " << (out / "reach.json").string() << " and " << (out / "reach.png").string() << "\n";
  }
  return r.status == ArmPlanStatus::Solved ? kExitOk : kExitNoResult;
}

}  // namespace

void registerReachCommand(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<ReachOptions>();
  CLI::App* cmd = app.add_subcommand("reach", "Can the robot grasp an object, and if not, which objects block which grasp?");
  cmd->add_option("--scene", opt->scene, "Scene JSON (required)")->required();
  cmd->add_option("--object", opt->object, "Object id to grasp (default: the scene's target_id)");
  cmd->add_option("--grasps", opt->grasps, "Grasp families: side, top or all (default: side)");
  cmd->add_option("--rotations", opt->rotations,
                  "Grasp rotations about the object's axis per family, 1 to " + std::to_string(kMaxRotations) + " (default: 6)");
  cmd->add_option("--seed", opt->seed, "Seed for IK restarts and the planner, unsigned 64-bit (default: 1)")
      ->check(unsignedInteger());
  cmd->add_option("--planner", opt->planner, "OMPL planner: RRTConnect, RRT, RRTstar, PRM, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL (default: RRTConnect)");
  cmd->add_option("--time-limit", opt->time_limit_s,
                  "Nominal budget per planner call, seconds (default: 1.0); turned into a work limit of "
                  "150000 validity checks per second, so results do not depend on the machine's load; the wall "
                  "clock only caps a call at max(1, 10 x this) seconds");
  cmd->add_option("--max-checks", opt->max_checks,
                  "Work limit per planner call in state validity checks (default: 0 = derived from --time-limit)");
  cmd->add_option("--robot", opt->robot, "Robot config JSON (default: the scene's URDF with .json, in datasets/robots)");
  cmd->add_option("--resolution", opt->resolution_m, "Swept-volume voxel size for the picture, metres (default: 0.01)");
  cmd->add_option("--out", opt->out, "Output directory for reach.json and reach.png (default: none); refused when not empty")
      ->check(nonEmptyOutput());
  cmd->add_flag("--overwrite", opt->overwrite, "Write into an existing non-empty output directory (default: off)");
  cmd->add_flag("--quiet", opt->quiet, "Print nothing (default: off)");
  cmd->callback([opt, &run] { run = [opt] { return runReach(*opt); }; });
}

}  // namespace octoclear::apps
