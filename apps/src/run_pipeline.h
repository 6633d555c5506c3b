#pragma once
/// The pipeline behind `octoclear run` and `octoclear bench` (apps only): one scene and one
/// method in, one row of measurements out. The benchmark driver knows only runScene(); the
/// planning step is behind planScene() (run_planning.cpp), which shares plan_core.h with
/// `octoclear plan`.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/static_map.h"
#include "octoclear/world_model/occupancy_map.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {
struct PlanResult;
}  // namespace octoclear::tamp

namespace octoclear::apps {

/// Methods the planner offers (`--method`), in the order they are listed.
const std::vector<std::string>& knownMethods();

/// The seed of scene `scene_index` (0-based) of size `objects` in a benchmark:
/// seed_base + 1000 * objects + scene_index + 1. Every method runs on the same scenes.
std::uint64_t benchSceneSeed(int objects, int scene_index, std::uint64_t seed_base);

/// How one scene is planned (the parts of the TAMP configuration the command line sets).
struct PlanningOptions {
  double time_budget_s = 120.0; ///< wall-clock safety cap of the clearance planning loop, seconds
  long max_motion_calls = 4000; ///< deterministic budget: motion-planner calls per run (0 = unlimited)
  int max_replans = 60;         ///< replanning rounds after the first before giving up
  /// Before moving an obstacle, try the waiting object's other grasp base poses (a base move
  /// instead of a clearance; tamp::TampConfig::drive_around).
  bool drive_around = false;
  /// The first path of each object from the grasp base along the robot's side of the table
  /// where the fewest objects are in the way (tamp::TampConfig::grasp_base_by_blockers); off
  /// with --first-grasp-base.
  bool base_by_blockers = true;
  std::string motion = "robot"; ///< motion level: "robot" (URDF, IK, FCL, OMPL) or "point-arm"
  std::string grasps = "side";  ///< grasp families: "side" (the paper's experiment), "top", "all"
  /// Plan against perception's static map (tamp/static_map.h) when a map is given: `run` sets
  /// it; `bench --perceive` leaves it off (its figures are for the objects and the table).
  bool use_static_map = false;
  /// What unknown space is under the static map: "free" (occupied voxels block, unknown space
  /// is free, as a MoveIt occupancy map treats it) or "obstacle" (conservative).
  std::string unknown_space = "free";
};

/// What the static map held and assumed (filled when planning used one).
struct StaticMapSummary {
  bool used = false;
  std::string unknown_space;            ///< "obstacle" or "free"
  tamp::StaticMapCounts counts;
  std::size_t static_voxels = 0;        ///< occupied voxels kept as static obstacles
  double build_ms = 0.0;
  std::vector<std::string> assumptions; ///< the plan's assumptions (also when there is no plan)
  world_model::AlignedBox3 box_W;       ///< where unknown space was classified
  double cell_m = 0.01;                 ///< top-view cell edge of the two lists below
  std::vector<Vec2> static_cells_W;     ///< top view: columns holding a static occupied voxel
  std::vector<Vec2> unknown_cells_W;    ///< top view: columns holding an unknown obstacle voxel
  /// When planning failed under "obstacle" and a plan exists with unknown space free: which
  /// unknown voxels that plan's robot passes through ("" when not diagnosed).
  std::string blocking;
  /// The plan is the one found with unknown space free, accepted by the validator against
  /// the unknown obstacles (the first attempt under "obstacle" had failed).
  bool replanned_free = false;
  std::vector<Vec3> blocking_voxels_W;  ///< their centres (at most 200 listed)
  std::vector<Vec2> blocking_cells_W;   ///< top view: columns holding any of them
};

/// One benchmark job: the generated scene (preset, objects, seed) x one method.
struct SceneJob {
  std::string preset = "paper";
  int objects = 15;
  int scene_index = 0;
  std::uint64_t seed = 1;
  std::string method = "ngr";
  bool perceive = false;  ///< through the simulated camera and perception, not ground truth
  PlanningOptions planning;
};

/// Wall time of each phase, milliseconds (NaN when the phase did not run).
struct PhaseTimes {
  double generate_ms = 0, render_ms = 0, perceive_ms = 0, plan_ms = 0, task_planner_ms = 0,
         motion_planner_ms = 0, validate_ms = 0, total_ms = 0;
};

/// What of a plan the top-view picture shows, in W's xy plane (metres).
struct PlanPicture {
  struct Path {
    int step = 0;                 ///< 1-based action number in the plan
    std::vector<Vec2> xy_W;       ///< the gripper's path seen from above
  };
  std::vector<Path> arm_paths;
  std::vector<Vec2> clearance_candidates_W;  ///< locations the planner considered
  struct PutDown {
    int step = 0;
    int object_id = 0;
    Vec2 from_W = Vec2::Zero();
    Vec2 to_W = Vec2::Zero();
  };
  std::vector<PutDown> put_downs;
  struct BaseMove {
    int step = 0;
    std::vector<Pose2D> path;  ///< base poses along the move, the last one where it stops
  };
  std::vector<BaseMove> base_moves;  ///< only the moves that go somewhere
  std::vector<Vec2> ngr_cells_W;  ///< centres of the NGR's voxel columns
  double ngr_cell_m = 0.0;        ///< their edge length
};

/// What the planner and the validator said about one scene (the planning step's outcome).
struct PlanOutcome {
  std::string status = "not_run";  ///< the planner's status ("success", "no_plan", ...)
  bool success = false;            ///< the planner returned a plan
  bool validated = false;          ///< the independent validator accepted it
  std::string reason;              ///< why not, when !success or !validated
  int obstacles_moved = 0;         ///< distinct obstacles picked and put away
  int moved_twice = 0;             ///< obstacles moved two or more times
  int obstacle_moves = 0;          ///< put-downs of obstacles (counting repeats)
  int replans = 0;                 ///< replanning rounds
  int task_planner_calls = 0;
  int motion_planner_calls = 0;
  int plan_actions = 0;            ///< actions in the plan
  bool time_capped = false;        ///< the wall-clock safety cap ended the run
  int obstructions_dropped = 0;    ///< obstructs facts dropped by re-checks before moving an obstacle
  int base_moves_merged = 0;       ///< base moves folded or dropped by plan compaction
  /// --method optimal: the bounds on the minimum number of objects to move (-1: not known) and
  /// whether they meet with a validated certificate plan (tamp/optimal.h).
  int opt_lower = -1, opt_upper = -1;
  bool opt_proven = false;
  int relaxed_put_downs = 0;       ///< put-downs only the target's part of the NGR admitted
  double plan_ms = 0, task_planner_ms = 0, motion_planner_ms = 0, validate_ms = 0;
  std::string plan_json;           ///< plan.json text ("" when there is no plan)
  std::string listing;             ///< the readable listing ("" when there is no plan)
  PlanPicture picture;             ///< what report.png draws of the plan
  StaticMapSummary static_map;     ///< the static map planned against (used = false: none)
  /// Method ngr without a static map: the planner's result, for planScene's `ngr_plan` of the
  /// same scene's optimal run with the same seed (null otherwise).
  std::shared_ptr<const tamp::PlanResult> ngr_result;
};

/// Plans `scene` (its target_id must be set) with `method`, then validates the plan on the
/// same scene. `map` is perception's occupancy map (null: from ground truth); with
/// planning.use_static_map it becomes a tamp::StaticMap seen from `sensor_origin_W` (W,
/// metres; nullopt: the translation of scene.perception->X_WS) for both the planner's and the
/// validator's motion level. Expected failures are statuses in the outcome; throws
/// octoclear::Error for bad input.
/// `ngr_plan`: for method optimal without a static map, the ngr_result of planScene with
/// method ngr on the same scene, seed and planning options, which optimal then does not plan
/// again (tamp::OptimalConfig::loop_result; the same outcome).
PlanOutcome planScene(const world_model::Scene& scene, const world_model::OccupancyMap* map,
                      const std::string& method, std::uint64_t seed, const PlanningOptions& planning,
                      std::optional<Vec3> sensor_origin_W = std::nullopt,
                      const tamp::PlanResult* ngr_plan = nullptr);

/// One row of runs.csv.
struct RunRow {
  // The job.
  int objects = 0;
  int scene_index = 0;
  std::string method;
  std::uint64_t seed = 0;
  bool perceive = false;
  // What happened.
  std::string status;           ///< planner status, or "error" / "internal_error" / "no_target"
  bool success = false;
  bool validated = false;
  int target_id = -1;           ///< in the scene that was planned on (-1: none)
  int objects_in_scene = 0;     ///< ground truth
  int objects_found = 0;        ///< perceived (== objects_in_scene from ground truth)
  int obstacles_moved = 0;
  int moved_twice = 0;
  int obstacle_moves = 0;
  int replans = 0;
  int task_planner_calls = 0;
  int motion_planner_calls = 0;
  int plan_actions = 0;
  std::string reason;
  PhaseTimes times;
  bool time_capped = false;       ///< the planner's wall-clock safety cap ended the run
  int obstructions_dropped = 0;
  int base_moves_merged = 0;
  int repeat = 0;                 ///< `bench --repeats`: which planning of the scene (0-based)
  std::uint64_t plan_seed = 0;    ///< the seed the planner got (the scene's seed for repeat 0)
  /// method optimal: lower and upper bound of the optimum (-1: none) and whether it is proven.
  int opt_lower = -1, opt_upper = -1;
  bool opt_proven = false;
  int relaxed_put_downs = 0;      ///< put-downs only the target's part of the NGR admitted
};

/// Runs one job: generate the scene, optionally render and perceive it, plan, validate.
/// Never throws: errors become rows with status "error" (bad input, e.g. the objects do not
/// fit) or "internal_error".
RunRow runScene(const SceneJob& job);

/// Runs `methods` on the scene of `job` (job.method is ignored): the scene is generated, and
/// rendered and perceived, once, then each method plans on it. One row per method, in the
/// order given; the shared phases' times are repeated in every row. Never throws.
std::vector<RunRow> runSceneMethods(const SceneJob& job, const std::vector<std::string>& methods);

/// One planning of a scene in runScenePlans(): the method, which repeat it is, and the seed the
/// planner gets (the scene itself is always generated from job.seed).
struct PlanRun {
  std::string method;
  int repeat = 0;
  std::uint64_t plan_seed = 0;
};

/// As runSceneMethods(), for any list of plannings: the scene of `job` is generated (and
/// rendered and perceived) once, then planned once per entry of `runs`, each with its own
/// method and planning seed. One row per entry, in the order given. Never throws.
std::vector<RunRow> runScenePlans(const SceneJob& job, const std::vector<PlanRun>& runs);

/// The perceived object that corresponds to ground-truth object `gt_id` of `truth`: the one
/// whose centre (mapped into the perceived scene's frame through the sensor pose) is nearest,
/// if within `max_distance_m`. Needs truth.camera and perceived.perception.
std::optional<int> matchPerceivedObject(const world_model::Scene& truth, int gt_id,
                                        const world_model::Scene& perceived,
                                        double max_distance_m = 0.08);

/// The object farthest from the robot's base (ties: the smaller id); nullopt when no objects.
std::optional<int> farthestFromRobot(const world_model::Scene& scene);
/// Adds `edge` to table.walls unless it is there; true when it was added.
bool addWall(world_model::Table& table, world_model::TableEdge edge);

/// The auto target of a scene that names none (a recorded cloud).
struct PickableTarget {
  std::optional<int> id;          ///< nullopt when no object passed
  std::size_t candidates = 0;     ///< objects that passed the cheap filter
  std::size_t out_of_reach = 0;   ///< of those, farther than `id` and out of the arm's reach
};
/// The object farthest from the robot among those it could pick up with every other object
/// moved. First a cheap filter: one of `motion`'s grasp candidates (families `grasps`) fits
/// it, and the arm's workspace holds its centre from the home base or from a base pose off an
/// open table edge (tamp::basePosesFor). Then, farthest first, a reach query
/// (MotionInterface::reach, from each base pose the loop would try, tamp::graspBaseCandidates):
/// the first object that IK and the planner reach (Ok, or Blocked by movable objects) is the
/// one. Against a bowl wider than the gripper, an object in the middle of a large table, or a
/// tall box whose only grasps face away from every edge. It does not judge how well an object
/// was seen: a target hidden behind others (63 points in datasets/scenes/paper_40_s7) is the
/// point of the task. `seed` fixes the queries' random choices.
PickableTarget farthestPickable(const world_model::Scene& scene, tamp::MotionInterface& motion,
                                tamp::GraspSet grasps, std::uint64_t seed);

/// The object nearest to (x, y) in W (ties: the smaller id); nullopt when no objects.
std::optional<int> nearestTo(const world_model::Scene& scene, double x_m, double y_m);

}  // namespace octoclear::apps
