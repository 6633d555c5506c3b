#include "run_render.h"

#include "octoclear/world_model/depth_camera.h"
#include "octoclear/world_model/error.h"

namespace octoclear::apps {

world_model::PointCloud renderSceneCloud(const world_model::Scene& scene, std::uint64_t seed) {
  if (!scene.camera) throw Error("the generated scene has no camera to render it with");
  world_model::DepthCameraConfig config;  // Kinect-like noise (Nguyen et al. 2012)
  config.seed = seed;
  return world_model::renderDepthCloud(scene, config);
}

}  // namespace octoclear::apps
