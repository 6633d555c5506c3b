#pragma once
/// The real motion level (octoclear::motion: URDF robot, collision-aware IK, FCL, OMPL) behind
/// the TAMP loop's MotionInterface. Reach and place queries plan with the movable objects
/// ignored and report the objects the found path touches (motion/planner.h); a put-down is
/// followed by a retreat (straight back along the approach axis, then a joint-space plan to
/// the ready pose). Swept volumes come from motion/swept_volume.h, reduced to the top-view
/// SweptRegion the NGR uses.
#include <cstdint>
#include <filesystem>
#include <memory>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/static_map.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// Settings of the real motion level behind MotionInterface.
struct RobotMotionConfig {
  std::filesystem::path robot_urdf;     ///< e.g. datasets/robots/pr2_like.urdf (config beside it)
  std::string planner = "RRTConnect";   ///< OMPL planner name
  double time_limit_s = 0.25;           ///< per OMPL arm call
  double base_time_limit_s = 1.0;       ///< per base move (around the table)
  std::uint64_t seed = 1;               ///< OMPL and IK seed (each query adds its own offset)
  int paths_per_grasp = 1;              ///< planned paths per grasp when blocked
  int grasp_rotations = 6;              ///< n of the paper
  double sweep_resolution_m = 0.01;
  double retreat_m = 0.08;              ///< straight back-off after releasing an object
  double place_lift_m = 0.10;           ///< lift the held object straight up first
  double place_avoid_time_s = 0.1;      ///< per put-down, budget to plan around the objects
  /// Carrying an object on a base move: the TCP this far ahead of the base centre (on the
  /// arm's side), above every object, when ready with the object in hand is not free. Metres.
  double carry_forward_m = 0.45;
  double reach_radius_scale = 0.95;     ///< workspace: this fraction of the arm's reach
  /// The static map of a perceived scene (tamp/static_map.h): its static voxels, unknown space
  /// (per its policy) and the shadows of objects not yet moved are obstacles for every query
  /// and for the validator's path checks. Null (default): table and objects only.
  std::shared_ptr<const StaticMap> static_map;
};

/// The motion level on the robot of `config.robot_urdf` for `scene` (its table, objects, base
/// placement and torso; plus config.static_map when given). Throws octoclear::Error when the robot cannot be loaded.
std::unique_ptr<MotionInterface> makeRobotMotion(const world_model::Scene& scene,
                                                 const RobotMotionConfig& config);

}  // namespace octoclear::tamp
