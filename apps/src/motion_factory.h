#pragma once
/// The motion level by name, shared by `plan` and `run`/`bench`.
#include <cstdint>
#include <memory>
#include <string>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::apps {

/// "robot" (the scene's URDF, relative names in datasets/robots/) or "point-arm". Each call
/// makes a fresh instance, so a validator never shares state with the planner.
/// Throws octoclear::Error for any other name.
std::unique_ptr<tamp::MotionInterface> makeMotion(const std::string& kind,
                                                  const world_model::Scene& scene,
                                                  std::uint64_t seed);

}  // namespace octoclear::apps
