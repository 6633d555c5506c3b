#include "motion_factory.h"

#include <filesystem>

#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/world_model/error.h"

namespace octoclear::apps {

std::unique_ptr<tamp::MotionInterface> makeMotion(const std::string& kind,
                                                  const world_model::Scene& scene,
                                                  std::uint64_t seed,
                                                  std::shared_ptr<const tamp::StaticMap> static_map) {
  if (kind == "point-arm") return std::make_unique<tamp::PointArmMotion>(scene);
  if (kind == "robot") {
    tamp::RobotMotionConfig c;
    std::filesystem::path urdf = scene.robot.urdf;
    if (urdf.is_relative()) urdf = std::filesystem::path(OCTOCLEAR_DATASETS_DIR) / "robots" / urdf;
    c.robot_urdf = urdf;
    c.seed = seed + 1;
    c.static_map = std::move(static_map);
    return tamp::makeRobotMotion(scene, c);
  }
  throw Error("--motion: unknown motion level '" + kind + "': expected robot or point-arm");
}

}  // namespace octoclear::apps
