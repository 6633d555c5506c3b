#include "motion_factory.h"

#include <filesystem>

#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/world_model/error.h"

namespace octoclear::apps {

std::filesystem::path robotsDir() {
  // Looked up once: the executable's own folder decides, never the working directory.
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const std::filesystem::path installed =
          exe.parent_path() / OCTOCLEAR_INSTALLED_DATA_DIR_FROM_BIN / "robots";
      if (std::filesystem::is_directory(installed, ec)) return installed.lexically_normal();
    }
    return std::filesystem::path(OCTOCLEAR_DATASETS_DIR) / "robots";
  }();
  return dir;
}

std::unique_ptr<tamp::MotionInterface> makeMotion(const std::string& kind,
                                                  const world_model::Scene& scene,
                                                  std::uint64_t seed,
                                                  std::shared_ptr<const tamp::StaticMap> static_map) {
  if (kind == "point-arm") return std::make_unique<tamp::PointArmMotion>(scene);
  if (kind == "robot") {
    tamp::RobotMotionConfig c;
    std::filesystem::path urdf = scene.robot.urdf;
    if (urdf.is_relative()) urdf = robotsDir() / urdf;
    c.robot_urdf = urdf;
    c.seed = seed + 1;
    c.static_map = std::move(static_map);
    return tamp::makeRobotMotion(scene, c);
  }
  throw Error("--motion: unknown motion level '" + kind + "': expected robot or point-arm");
}

}  // namespace octoclear::apps
