#include "run_single.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "command.h"
#include "motion_factory.h"
#include "octoclear/perception/perception.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear/world_model/scene_io.h"
#include "report_run.h"
#include "run_common.h"
#include "run_render.h"

namespace octoclear::apps {
namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string withThousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

std::string idList(const wm::Scene& s) {
  std::string out;
  for (const auto& o : s.objects) out += (out.empty() ? "" : ", ") + std::to_string(o.id);
  return out.empty() ? "none" : out;
}

/// Parses "X,Y" (metres).
Vec2 parseXY(const std::string& text) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument(text);
    std::size_t p1 = 0, p2 = 0;
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    const double x = std::stod(a, &p1), y = std::stod(b, &p2);
    if (p1 != a.size() || p2 != b.size()) throw std::invalid_argument(text);
    return {x, y};
  } catch (const std::exception&) {
    throw Error("--target nearest-to: '" + text + "' is not X,Y in metres (e.g. 0.2,-0.1)");
  }
}

/// Chooses the target in the scene to plan on; sets record.target_id / target_rule.
/// `truth` is the generated ground truth when there is one.
void chooseTarget(const std::vector<std::string>& spec, const wm::Scene& planned,
                  const wm::Scene* truth, bool planned_is_truth, const PlanningOptions& planning,
                  std::uint64_t seed, RunRecord& rec) {
  std::string kind = spec.empty() ? "auto" : spec[0];
  std::string arg = spec.size() > 1 ? spec[1] : "";
  for (const char* prefix : {"nearest-to=", "nearest-to:"}) {
    if (kind.rfind(prefix, 0) == 0) {
      arg = kind.substr(std::string(prefix).size());
      kind = "nearest-to";
    }
  }
  if (kind != "nearest-to" && spec.size() > 1)
    throw Error("--target: '" + kind + "' takes no value (got '" + spec[1] + "')");
  if (kind == "auto") {
    if (truth && truth->target_id) {
      rec.target_rule = "the generator's target, object " + std::to_string(*truth->target_id) +
                        " of the ground truth";
      if (planned_is_truth) {
        rec.target_id = truth->target_id;
      } else {
        rec.target_id = matchPerceivedObject(*truth, *truth->target_id, planned);
        rec.target_rule += rec.target_id ? ", matched to the perceived object nearest it"
                                         : ", which perception did not find";
      }
      return;
    }
    if (planned.target_id && planned.findObject(*planned.target_id)) {
      rec.target_id = planned.target_id;
      rec.target_rule = "the scene's target";
      return;
    }
    // A recorded cloud names no target: the farthest object the robot could pick up (farthest
    // alone chose bowls wider than the gripper and objects mid-table out of every reach).
    const auto motion = makeMotion(planning.motion, planned, seed);
    const PickableTarget pick = farthestPickable(planned, *motion, tamp::graspSetFromString(planning.grasps), seed);
    if (pick.id) {
      rec.target_id = pick.id;
      rec.target_rule = "the object farthest from the robot among the " + std::to_string(pick.candidates) + " of " +
                        std::to_string(planned.objects.size()) +
                        " that fit a grasp and lie in the arm's workspace from some base pose";
      if (pick.out_of_reach > 0)
        rec.target_rule += ", after " + std::to_string(pick.out_of_reach) + " farther one" +
                           (pick.out_of_reach == 1 ? "" : "s") + " the arm cannot reach even with every other object moved";
      return;
    }
    rec.target_id = farthestFromRobot(planned);
    rec.target_rule = pick.candidates == 0
                          ? "the object farthest from the robot; no object fits a grasp and lies in the arm's workspace"
                          : "the object farthest from the robot; none of the " + std::to_string(pick.candidates) +
                                " that fit a grasp can be reached by the arm even with every other object moved";
    return;
  }
  if (kind == "farthest") {
    rec.target_id = farthestFromRobot(planned);
    rec.target_rule = "the object farthest from the robot";
    return;
  }
  if (kind == "nearest-to") {
    if (arg.empty()) throw Error("--target nearest-to needs X,Y in metres (e.g. --target nearest-to 0.2,-0.1)");
    const Vec2 p = parseXY(arg);
    rec.target_id = nearestTo(planned, p.x(), p.y());
    rec.target_rule = "the object nearest to (" + fixed(p.x(), 3) + ", " + fixed(p.y(), 3) + ") m";
    return;
  }
  int id = -1;
  try {
    std::size_t pos = 0;
    id = std::stoi(kind, &pos);
    if (pos != kind.size()) throw std::invalid_argument(kind);
  } catch (const std::exception&) {
    throw Error("--target: '" + kind +
                "' is not auto, farthest, an object id or nearest-to X,Y");
  }
  if (!planned.findObject(id))
    throw Error("--target " + kind + ": the scene has no object " + kind + " (its objects: " +
                idList(planned) + "; see scene.json or report.png)");
  rec.target_id = id;
  rec.target_rule = "given on the command line";
}

/// Checks the options and makes --out ready (refusing to write over an input). Under --overwrite
/// the outputs of the earlier run go first, its pictures too when this run draws none (they would
/// no longer match the other outputs).
void prepareRun(const RunOptions& o) {
  if (o.cloud && o.scene) throw Error("give --cloud or --scene, not both");
  bool known = false;
  for (const auto& m : knownMethods()) known = known || m == o.method;
  if (!known) throw Error("--method: unknown method '" + o.method + "' (known: ngr, srivastava, dogar, optimal)");

  const std::vector<std::string> outputs{
      "input_scene.json", "input_cloud.pcd", "scene.json", "labels.pcd", "perception.png",
      "map.bt", "map.bt.owners", "plan.json", "plan.txt", "report.png", "report.md", "run.json"};
  std::vector<fs::path> inputs;
  if (o.cloud) inputs.push_back(*o.cloud);
  if (o.scene) inputs.push_back(*o.scene);
  if (o.perception_config) inputs.push_back(*o.perception_config);
  prepareOutputDirectory(o.out, o.overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse, outputs, inputs,
                         "--overwrite to replace the outputs of an earlier run");
}

/// The input: a cloud (a file or a bag's message), a scene.json, or the embedded generated
/// scene rendered by the simulated camera (then written as input_scene.json and input_cloud.pcd).
void loadRunInput(const RunOptions& o, perception::PerceptionConfig& pconf, RunRecord& rec,
                  std::optional<wm::Scene>& truth, std::optional<wm::PointCloud>& cloud) {
  auto t0 = std::chrono::steady_clock::now();
  if (o.cloud) {
    rec.input_kind = "cloud";
    rec.input = o.cloud->string();
    if (wm::isBagPath(*o.cloud)) {
      wm::BagCloud b = wm::readBagCloud(*o.cloud, o.bag_query);
      // The TF root is z up (REP 103): its up direction in the cloud's frame is the up hint.
      if (b.X_RF && !pconf.up_hint_S) pconf.up_hint_S = Vec3(b.X_RF->linear().transpose() * Vec3::UnitZ());
      rec.input = o.cloud->string() + "#" + b.topic + "[" + std::to_string(b.index) + "]";
      cloud = std::move(b.cloud);
    } else {
      if (!o.bag_query.topic.empty() || o.bag_query.index || o.bag_query.stamp_s)
        throw Error("--topic/--index/--stamp: " + o.cloud->string() + " is not a bag (expected .bag, .db3 or a rosbag2 directory)");
      cloud = wm::loadCloud(*o.cloud);
    }
    rec.phases.push_back({"load cloud", msSince(t0)});
  } else if (o.scene) {
    rec.input_kind = "scene";
    rec.input = o.scene->string();
    truth = wm::loadScene(*o.scene);
    rec.phases.push_back({"load scene", msSince(t0)});
  } else {
    rec.input_kind = "generated";
    rec.input = "preset " + o.preset + ", " + std::to_string(o.objects) + " objects, seed " +
                std::to_string(o.seed) + ", rendered by the simulated head camera";
    wm::GeneratorConfig gen = wm::generatorPreset(o.preset);
    gen.objects = o.objects;
    gen.seed = o.seed;
    truth = wm::generateScene(gen);
    rec.phases.push_back({"generate", msSince(t0)});
    t0 = std::chrono::steady_clock::now();
    cloud = renderSceneCloud(*truth, o.seed);
    rec.phases.push_back({"render", msSince(t0)});
    if (truth->generator) {  // as `octoclear scene generate` records it
      truth->generator->noise_model = "kinect";
      truth->generator->cloud_file = "input_cloud.pcd";
    }
    wm::saveScene(o.out / "input_scene.json", *truth);
    wm::saveCloud(o.out / "input_cloud.pcd", *cloud);
    rec.files.push_back("input_scene.json");
    rec.files.push_back("input_cloud.pcd");
  }
}

/// Perceives `cloud` into rec.scene (walls from --walls, perception or the generated room),
/// writes labels.pcd, perception.png and map.bt; the map and the sensor origin when perception
/// found the table.
void perceiveRunCloud(const RunOptions& o, const wm::PointCloud& cloud, const perception::PerceptionConfig& pconf,
                      const std::optional<wm::Scene>& truth, RunRecord& rec, std::optional<wm::OccupancyMap>& map,
                      std::optional<Vec3>& sensor_origin_W) {
  rec.cloud_summary = std::to_string(cloud.width) + " x " + std::to_string(cloud.height) +
                      (cloud.isOrganized() ? " organized" : " unorganized") + ", " +
                      withThousands(cloud.finiteCount()) + " finite points";
  auto t0 = std::chrono::steady_clock::now();
  perception::PerceptionResult pr = perception::perceive(cloud, pconf);
  rec.phases.push_back({"perceive", msSince(t0)});
  rec.perception_status = perception::toString(pr.status);
  rec.scene = pr.scene;
  // Walls: exactly those of --walls when given; else what perception saw, and the generated
  // room's (a known fact of the room, also when the camera did not see it).
  if (o.walls) {
    rec.scene.table.walls = *o.walls;
    for (const auto e : *o.walls) rec.walls.push_back(wm::tableEdgeName(e) + ": given by --walls");
  } else {
    for (const auto& w : pr.walls)
      rec.walls.push_back(wm::tableEdgeName(w.edge) + ": seen, a vertical plane " + fixed(w.offset_m, 2) +
                          " m outside the edge, " + fixed(w.width_m, 2) + " m along it, up to " +
                          fixed(w.height_m, 2) + " m above the top (" + std::to_string(w.points) +
                          " plane points)");
    if (truth)
      for (const auto e : truth->table.walls)
        if (addWall(rec.scene.table, e)) rec.walls.push_back(wm::tableEdgeName(e) + ": the generated room's, not seen");
  }
  // The edges the robot may work from are the experiment's, not something a camera sees.
  if (truth && rec.scene.table.base_edges.empty()) rec.scene.table.base_edges = truth->table.base_edges;
  if ((!rec.scene.table.walls.empty() || !rec.scene.table.base_edges.empty()) &&
      pr.status == perception::PerceptionStatus::Ok)
    wm::validateScene(rec.scene, "the perceived scene with its walls (--walls)");
  if (pr.scene.perception) rec.perception_warnings = pr.scene.perception->warnings;
  for (const auto& m : pr.suspected_merges)
    rec.suspected_merges.push_back("object " + std::to_string(m.object_id) + ": " + m.reason);
  t0 = std::chrono::steady_clock::now();
  wm::PointCloud labelled = cloud;
  labelled.has_label = true;
  for (std::size_t i = 0; i < labelled.points.size() && i < pr.labels.size(); ++i)
    labelled.points[i].label = pr.labels[i];
  wm::saveCloud(o.out / "labels.pcd", labelled);
  rec.files.push_back("labels.pcd");
  if (o.pictures) {
    perception::writePerceptionImage(o.out / "perception.png", cloud, pr);
    rec.files.push_back("perception.png");
  }
  if (pr.status == perception::PerceptionStatus::Ok || pr.status == perception::PerceptionStatus::NoObjects) {
    pr.map.save(o.out / "map.bt");
    rec.files.push_back("map.bt");
    rec.files.push_back("map.bt.owners");
    rec.scene.static_map_file = "map.bt";
    map = std::move(pr.map);
    sensor_origin_W = pr.sensor_origin_W;
  }
  rec.phases.push_back({"write perception outputs", msSince(t0)});
}

/// Writes scene.json, report.png, report.md and run.json, prints the summary; returns `code`.
int finishRun(const RunOptions& o, RunRecord& rec, int code, const std::string& outcome) {
  rec.exit_code = code;
  rec.outcome = outcome;
  if (!rec.scene.objects.empty() || rec.perception_status != "NoTable") {
    wm::Scene to_save = rec.scene;
    to_save.target_id = rec.target_id;
    wm::saveScene(o.out / "scene.json", to_save);
    rec.files.insert(rec.files.begin() + (rec.input_kind == "generated" ? 2 : 0), "scene.json");
  }
  if (o.pictures) {
    writeRunReportImage(o.out / "report.png", rec);
    rec.files.push_back("report.png");
  }
  rec.files.push_back("report.md");
  rec.files.push_back("run.json");
  writeFileAtomic(o.out / "report.md", runReportMarkdown(rec));
  writeFileAtomic(o.out / "run.json", runReportJson(rec));
  std::cout << runReportTerminal(rec, o.out);
  if (code != kExitOk) std::cerr << "octoclear run: " << outcome << "\n";
  return code;
}

}  // namespace

int runSingle(const RunOptions& o) {
  prepareRun(o);
  RunRecord rec;
  rec.method = o.method;
  perception::PerceptionConfig pconf;
  if (o.perception_config) pconf = perception::loadPerceptionConfig(*o.perception_config);
  if (o.sensor_origin_S) pconf.sensor_origin_S = *o.sensor_origin_S;
  std::optional<wm::Scene> truth;
  std::optional<wm::PointCloud> cloud;
  loadRunInput(o, pconf, rec, truth, cloud);
  if (truth) rec.ground_truth_objects = static_cast<int>(truth->objects.size());
  std::optional<wm::OccupancyMap> map;
  std::optional<Vec3> sensor_origin_W;
  if (cloud) {
    perceiveRunCloud(o, *cloud, pconf, truth, rec, map, sensor_origin_W);
  } else {
    rec.scene = *truth;
    rec.perception_status = "not_run";
  }
  if (cloud && rec.perception_status != "ok" && rec.perception_status != "Ok") {
    return finishRun(o, rec, kExitNoResult,
                     "nothing to plan: perception says " + rec.perception_status +
                         (rec.perception_warnings.empty() ? "" : " (" + rec.perception_warnings.front() + ")"));
  }
  if (rec.scene.objects.empty()) return finishRun(o, rec, kExitNoResult, "nothing to plan: no objects on the table");

  chooseTarget(o.target, rec.scene, truth ? &*truth : nullptr, !cloud, o.planning, o.seed, rec);
  if (!rec.target_id) return finishRun(o, rec, kExitNoResult, "no target: " + rec.target_rule);

  wm::Scene planned = rec.scene;
  planned.target_id = rec.target_id;
  rec.plan = planScene(planned, map ? &*map : nullptr, o.method, o.seed, o.planning, sensor_origin_W);
  rec.planned = true;
  if (rec.plan.static_map.used) rec.phases.push_back({"static map", rec.plan.static_map.build_ms});
  rec.phases.push_back({"plan", rec.plan.plan_ms});
  rec.phases.push_back({"validate", rec.plan.validate_ms});
  if (!rec.plan.plan_json.empty()) {
    writeFileAtomic(o.out / "plan.json", rec.plan.plan_json);
    rec.files.push_back("plan.json");
  }
  if (!rec.plan.listing.empty()) {
    writeFileAtomic(o.out / "plan.txt", rec.plan.listing);
    rec.files.push_back("plan.txt");
  }
  if (!rec.plan.success)
    return finishRun(o, rec, kExitNoResult, "no plan (" + rec.plan.status + "): " + rec.plan.reason);
  if (!rec.plan.validated)  // the planner claimed a plan its own validator refuses: a bug
    return finishRun(o, rec, kExitInternalError,
                     "the plan was REJECTED by the validator (a planner bug; please report it with the command line): " +
                         rec.plan.reason);
  return finishRun(o, rec, kExitOk,
                   "validated plan: " + std::to_string(rec.plan.plan_actions) + " actions, " +
                       std::to_string(rec.plan.obstacles_moved) + " obstacles moved");
}

}  // namespace octoclear::apps
