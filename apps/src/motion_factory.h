#pragma once
/// The motion level by name, shared by `plan` and `run`/`bench`.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/tamp/static_map.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::apps {

/// Folder of the robots (URDF + JSON) that relative robot names in a scene refer to: the
/// installed prefix's share/octoclear/robots when this executable runs from an installed
/// prefix (bin/octoclear), else the source tree's datasets/robots.
std::filesystem::path robotsDir();

/// "robot" (the scene's URDF, relative names in robotsDir()) or "point-arm". Each call
/// makes a fresh instance, so a validator never shares state with the planner.
/// `static_map` (perceived scenes; may be null) is an obstacle for the robot motion level
/// (RobotMotionConfig::static_map); the point arm has no collision world and ignores it.
/// Throws octoclear::Error for any other name.
std::unique_ptr<tamp::MotionInterface> makeMotion(
    const std::string& kind, const world_model::Scene& scene, std::uint64_t seed,
    std::shared_ptr<const tamp::StaticMap> static_map = nullptr);

}  // namespace octoclear::apps
