// `octoclear run` (the main job: cloud -> perception -> plan -> validation -> report) and
// `octoclear bench` (the paper's experiment, Table 1).
#include <sstream>
#include <tuple>

#include "bench_runner.h"
#include "command.h"
#include "run_common.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_generator.h"
#include "run_single.h"

namespace octoclear::apps {

namespace {

template <typename T>
std::string joinList(const std::vector<T>& v) {
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

// --repeats: a whole number from 1 (CLI11's own range check prints its bounds as doubles).
CLI::Validator positiveCount() {
  return CLI::Validator(
      [](std::string& s) {
        const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || s.size() > 9 || std::stol(s) < 1)
          return "expected a whole number from 1 to 999999999, got '" + s + "'";
        return std::string();
      },
      "INT>=1");
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void addPlanningFlags(CLI::App* sub, PlanningOptions& planning) {
  sub->add_option("--motion", planning.motion,
                  "Motion level: robot (the URDF robot of the scene: IK, FCL, OMPL) or point-arm "
                  "(a kinematics-free gripper sphere, fast) (default: " + planning.motion + ")")
      ->check(CLI::IsMember({"robot", "point-arm"}));
  sub->add_option("--grasps", planning.grasps,
                  "Grasp families: side, top or all (default: " + planning.grasps + ", as in the paper's experiment)")
      ->check(CLI::IsMember({"side", "top", "all"}));
  sub->add_option("--max-motion-calls", planning.max_motion_calls,
                  "Deterministic work budget of one planning run: motion-planner calls (reach, place, base "
                  "move), 0 = unlimited (default: " + std::to_string(planning.max_motion_calls) + ")")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--time-budget", planning.time_budget_s,
                  "Wall-clock safety cap of one planning run, seconds; a run it ends is marked time-capped "
                  "(default: " + fmt(planning.time_budget_s) + ")")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-replans", planning.max_replans,
                  "Replanning rounds after the first before the planner gives up (default: " +
                      std::to_string(planning.max_replans) + ")")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--drive-around", planning.drive_around,
                "Drive rather than clear: pick each object from the side of the table where the fewest "
                "objects are in its way, and before moving an obstacle try the object waiting for it from "
                "another side (default: off, the robot clears as in the paper's experiment)");
  sub->add_flag_callback("--first-grasp-base", [&planning]() { planning.base_by_blockers = false; },
                "Ask each object's first path only from its first grasp base, as in the paper's experiment "
                "(default: off: when that path is blocked, the object's other grasp bases along the robot's "
                "side of the table are asked too, a base move along that edge, and the one whose path passes "
                "the fewest objects is kept; every method)");
}

/// `octoclear run`: its options and the call of runSingle.
void addRunCommand(CLI::App& app, Runner& run) {
  auto ro = std::make_shared<RunOptions>();
  auto origin = std::make_shared<std::vector<double>>();
  auto cloud = std::make_shared<std::string>();
  auto scene = std::make_shared<std::string>();
  auto pconf = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>(ro->out.string());
  CLI::App* r = app.add_subcommand(
      "run",
      "The main job: perceive a cloud, build the world model, plan the clearance, validate the "
      "plan and write the report. Without --cloud or --scene it runs the embedded default: a "
      "generated `paper` scene (" + std::to_string(kDefaultRunObjects) + " objects, seed " +
      std::to_string(kDefaultRunSeed) + ") rendered by the simulated head camera and perceived.");
  r->add_option("--cloud", *cloud,
                "Point cloud to plan on (.pcd or .ply; camera frame, or any frame with "
                "--sensor-origin), or a bag (.bag ROS 1, .db3 or a rosbag2 directory) "
                "(default: none: the embedded generated scene)")
      ->check(CLI::ExistingPath);
  auto bag_index = std::make_shared<std::size_t>(0);
  auto bag_stamp = std::make_shared<double>(0.0);
  r->add_option("--topic", ro->bag_query.topic,
                "Bags: the sensor_msgs/PointCloud2 topic (default: the bag's only one; the error lists them)");
  CLI::Option* o_index =
      r->add_option("--index", *bag_index, "Bags: the message to plan on, 0-based in time order (default: 0)")
          ->check(CLI::NonNegativeNumber);
  CLI::Option* o_stamp =
      r->add_option("--stamp", *bag_stamp, "Bags: the message whose header stamp is nearest, seconds (default: none)")
          ->excludes(o_index);
  r->add_option("--scene", *scene,
                "Ground-truth scene.json to plan on directly, without perception (default: none)")
      ->check(CLI::ExistingFile)
      ->excludes("--cloud");
  std::string preset_names;
  for (const auto& n : world_model::generatorPresetNames()) preset_names += (preset_names.empty() ? "" : ", ") + n;
  r->add_option("--preset", ro->preset,
                "Embedded default only: generator preset, " + preset_names + " (default: " + ro->preset + ")");
  auto walls = std::make_shared<std::vector<std::string>>();
  r->add_option("--walls", *walls,
                "Perceived clouds: table edges that stand against a wall, comma-separated from -x, +x, "
                "-y, +y in the perceived world frame (x along the table, the robot on the -y side); the "
                "robot neither stands nor reaches there (default: none for --cloud; a generated "
                "scene's own)")
      ->delimiter(',')
      ->check(CLI::IsMember({"-x", "+x", "-y", "+y"}))
      ->excludes("--scene");
  r->add_option("--objects", ro->objects, "Embedded default only: number of objects (default: " + std::to_string(ro->objects) + ")")
      ->check(CLI::Range(1, 200));
  r->add_option("--seed", ro->seed,
                "Seed of the generated scene, of the camera noise and of the planner (default: " +
                    std::to_string(ro->seed) + ")")
      ->check(CLI::NonNegativeNumber);
  r->add_option("--target", ro->target,
                "The object to grasp: auto (the generator's target for generated scenes, the "
                "scene's own for --scene, else farthest), farthest (from the robot), an object "
                "id of the perceived scene, or nearest-to X,Y (metres, world frame) (default: auto)")
      ->expected(1, 2);
  r->add_option("--method", ro->method,
                "Clearance method: ngr (the paper's), srivastava (baseline), dogar (target-only NGR), dogar-waiting (target's NGR + the waiting obstacle's path) "
                "(default: " + ro->method + ")")
      ->check(CLI::IsMember({"ngr", "srivastava", "dogar", "dogar-waiting"}));
  r->add_option("--sensor-origin", *origin,
                "Sensor origin X,Y,Z in the cloud's frame, metres (default: the cloud's VIEWPOINT); "
                "needed for a z-up cloud whose VIEWPOINT is not the sensor")
      ->delimiter(',')
      ->expected(3);
  r->add_option("--perception-config", *pconf,
                "Perception config JSON, any subset of the fields of docs/perception.md (default: "
                "built-in)")
      ->check(CLI::ExistingFile);
  addPlanningFlags(r, ro->planning);
  r->add_option("--unknown-space", ro->planning.unknown_space,
                "Perceived clouds, robot motion level: what unknown (never observed) space over the "
                "table is when planning against the static map (map.bt); its occupied voxels that "
                "belong to no object always block. free: unknown space is free, as an occupancy "
                "map is usually taken (listed as an assumption). obstacle (conservative): space "
                "hidden behind a seen object belongs to that object, so a path through it is "
                "blocked by the object until the plan moves it (the target's shadow excepted); space "
                "behind static voxels blocks; unknown space with nothing in front of it (no return, "
                "outside the camera's view) is assumed free; the plan lists every assumption with "
                "its voxel count "
                "(default: " + ro->planning.unknown_space + ")")
      ->check(CLI::IsMember({"obstacle", "free"}));
  r->add_option("--out", *out, "Output directory; refused when it exists and is not empty (default: " +
                                    *out + ")")
      ->check(nonEmptyOutput());
  r->add_flag("--overwrite", ro->overwrite,
              "Replace the outputs of an earlier run in a non-empty --out; other files stay (default: off)");
  r->add_flag("--no-pictures{false}", ro->pictures,
              "Draw neither perception.png nor report.png (earlier ones are removed): for scripts and "
              "benchmarks that read the JSON outputs (default: drawn)");
  r->callback([&run, ro, origin, cloud, scene, pconf, out, walls, bag_index, bag_stamp, o_index, o_stamp]() {
    if (o_index->count()) ro->bag_query.index = *bag_index;
    if (o_stamp->count()) ro->bag_query.stamp_s = *bag_stamp;
    run = [ro, origin, cloud, scene, pconf, out, walls]() {
      RunOptions o = *ro;
      if (!walls->empty()) {
        o.walls.emplace();
        for (const auto& w : *walls) o.walls->push_back(*world_model::tableEdgeFromName(w));
      }
      if (!cloud->empty()) o.cloud = *cloud;
      if (!scene->empty()) o.scene = *scene;
      if (!pconf->empty()) o.perception_config = *pconf;
      if (!origin->empty()) o.sensor_origin_S = Vec3((*origin)[0], (*origin)[1], (*origin)[2]);
      o.out = *out;
      return runSingle(o);
    };
  });
}

/// `octoclear bench merge` under `bench`; returns it so that bench's own callback can tell.
CLI::App* addBenchMergeCommand(CLI::App* b, Runner& run) {
  auto mc = std::make_shared<BenchMergeConfig>();
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  CLI::App* bm = b->add_subcommand(
      "merge",
      "Combines the --out directories of the shards of one bench (`bench --shard I/N`) into one runs.csv, "
      "summary.md and summary.png, the same as one machine's run of the whole bench but for the time "
      "columns. Refuses shards of different settings, missing or repeated shards.");
  bm->add_option("dirs", *merge_dirs, "the shards' output directories (required)")->required();
  bm->add_option("--out", *merge_out, "Output directory (required); refused when not empty unless --overwrite")
      ->required()
      ->check(nonEmptyOutput());
  bm->add_flag("--overwrite", mc->overwrite, "Replace the outputs in a non-empty --out (default: off)");
  bm->callback([&run, mc, merge_dirs, merge_out]() {
    run = [mc, merge_dirs, merge_out]() {
      BenchMergeConfig m = *mc;
      m.out = *merge_out;
      std::string cmd = "octoclear bench merge";
      for (const auto& d : *merge_dirs) {
        m.shards.emplace_back(d);
        cmd += " " + d;
      }
      m.command_line = cmd + " --out " + *merge_out;
      return runBenchMerge(m);
    };
  });
  return bm;
}

/// `octoclear bench` (and `bench merge`): the options, the command line it records, runBench.
void addBenchCommand(CLI::App& app, Runner& run) {
  auto bc = std::make_shared<BenchConfig>();
  auto bout = std::make_shared<std::string>();
  auto overwrite = std::make_shared<bool>(false);
  auto resume = std::make_shared<bool>(false);
  CLI::App* b = app.add_subcommand(
      "bench",
      "The paper's experiment (Table 1): generate scenes of each size (seeded), run every method "
      "on each, validate every plan, and write runs.csv, summary.md and summary.png.");
  b->add_option("--objects", bc->objects, "Scene sizes (objects on the table), comma-separated (default: " + joinList(bc->objects) + ")")
      ->delimiter(',')
      ->check(CLI::Range(1, 200));
  b->add_option("--scenes", bc->scenes, "Scenes per size (default: " + std::to_string(bc->scenes) + ")")
      ->check(CLI::PositiveNumber);
  b->add_option("--methods", bc->methods, "Methods, comma-separated, from ngr, srivastava, dogar, dogar-waiting, optimal (default: " + joinList(bc->methods) + ")")
      ->delimiter(',')
      ->check(CLI::IsMember({"ngr", "srivastava", "dogar", "dogar-waiting", "optimal"}));
  b->add_flag("--perceive", bc->perceive,
              "Plan on what perception sees through the simulated camera (default: off, plan on the "
              "ground truth)");
  b->add_option("--preset", bc->preset, "Generator preset of the scenes (default: " + bc->preset + ")");
  b->add_option("--seed-base", bc->seed_base,
                "Added to every scene seed; scene k (from 0) of size N has seed seed-base + 1000 N + k + 1 "
                "(default: 0)")
      ->check(CLI::NonNegativeNumber);
  b->add_option("--jobs", bc->jobs, "Scenes run in parallel (threads); the results do not depend on it (default: 1)")
      ->check(CLI::Range(1, 64));
  b->add_option("--repeats", bc->repeats,
                "Plan every scene with every method this many times, repeat r (from 0) with planning seed "
                "scene seed + 1000003 r on the same scene (repeat 0: the scene's seed), to average over "
                "the planners' random choices; the paired statistics pair (scene, repeat) (default: " +
                    std::to_string(bc->repeats) + ")")
      ->check(positiveCount());
  addPlanningFlags(b, bc->planning);
  b->add_option("--out", *bout, "Output directory (required); refused when not empty unless --overwrite or --resume")
      ->check(nonEmptyOutput());
  auto shard = std::make_shared<std::string>();
  b->add_option("--shard", *shard,
                "Run only shard I of N (1 <= I <= N) of the jobs, for a cluster: the scenes in job order are "
                "dealt round-robin to the shards, every job belongs to exactly one; combine the shards' --out "
                "directories with `bench merge` (default: 1/1, the whole bench)");
  b->add_flag("--overwrite", *overwrite, "Start again in a non-empty --out, replacing its results (default: off)");
  b->add_flag("--resume", *resume,
              "Continue an interrupted run in --out with the same settings: the jobs finished in "
              "runs.journal are kept (default: off)")
      ->excludes("--overwrite");
  CLI::App* bm = addBenchMergeCommand(b, run);

  b->callback([&run, bc, bout, overwrite, resume, shard, bm]() {
    if (bm->parsed()) return;
    run = [bc, bout, overwrite, resume, shard]() {
      BenchConfig c = *bc;
      if (bout->empty()) throw Error("--out: an output directory is required");
      c.out = *bout;
      if (!shard->empty()) std::tie(c.shard_index, c.shard_count) = parseBenchShard(*shard);
      c.existing = *resume ? ExistingOutput::Resume
                           : (*overwrite ? ExistingOutput::Overwrite : ExistingOutput::Refuse);
      std::ostringstream cmd;
      cmd << "octoclear bench --objects " << joinList(c.objects) << " --scenes " << c.scenes
          << " --methods " << joinList(c.methods) << (c.perceive ? " --perceive" : "")
          << " --preset " << c.preset;
      if (c.seed_base) cmd << " --seed-base " << c.seed_base;
      if (c.repeats != 1) cmd << " --repeats " << c.repeats;
      cmd << " --jobs " << c.jobs << " --motion " << c.planning.motion << " --grasps "
          << c.planning.grasps << " --max-motion-calls " << c.planning.max_motion_calls
          << " --time-budget " << c.planning.time_budget_s
          << " --max-replans " << c.planning.max_replans << (c.planning.drive_around ? " --drive-around" : "")
          << (c.planning.base_by_blockers ? "" : " --first-grasp-base")
          << " --out " << c.out.string();
      if (c.shard_count > 1) cmd << " --shard " << c.shard_index << "/" << c.shard_count;
      c.command_line = cmd.str();
      return runBench(c);
    };
  });
}

}  // namespace

void registerRunCommands(CLI::App& app, Runner& run) {
  addRunCommand(app, run);
  addBenchCommand(app, run);
}

}  // namespace octoclear::apps
