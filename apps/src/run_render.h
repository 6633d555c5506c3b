#pragma once
/// Rendering a generated scene through the simulated head camera (apps only).
#include <cstdint>

#include "octoclear/world_model/point_cloud.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::apps {

/// The cloud the scene's camera sees (camera frame, labelled, the default Kinect noise seeded
/// with `seed`). Throws octoclear::Error when the scene has no camera.
world_model::PointCloud renderSceneCloud(const world_model::Scene& scene, std::uint64_t seed);

}  // namespace octoclear::apps
