// Loads a point cloud, perceives the table and its objects, plans the clearance of the object
// farthest from the robot with the point-arm motion level, and prints the plan.
//   clear_table CLOUD.pcd
#include <cmath>
#include <exception>
#include <iostream>
#include <optional>

#include "octoclear/perception/perception.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/task_planner.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/error.h"

namespace wm = octoclear::world_model;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " CLOUD.pcd\n";
    return 2;
  }
  try {
    const wm::PointCloud cloud = wm::loadCloud(argv[1]);
    const octoclear::perception::PerceptionResult perceived =
        octoclear::perception::perceive(cloud, octoclear::perception::PerceptionConfig{});
    wm::Scene scene = perceived.scene;
    std::cout << "perceived " << scene.objects.size() << " objects\n";
    if (scene.objects.empty()) return 1;

    // The target: the object farthest from the robot's base.
    std::optional<int> target;
    double farthest_m = -1.0;
    for (const auto& o : scene.objects) {
      const double d = std::hypot(o.X_WO.translation().x() - scene.robot.base.x,
                                  o.X_WO.translation().y() - scene.robot.base.y);
      if (d > farthest_m) farthest_m = d, target = o.id;
    }
    scene.target_id = target;

    octoclear::tamp::PointArmMotion motion(scene);
    const auto task_planner = octoclear::tamp::makeEmbeddedTaskPlanner();
    octoclear::tamp::TampConfig config;
    config.seed = 1;
    const octoclear::tamp::PlanResult plan = octoclear::tamp::planClearance(scene, config, motion, *task_planner);
    std::cout << octoclear::tamp::planListing(scene, plan, /*include_timing=*/false);
    return plan.success() ? 0 : 1;
  } catch (const octoclear::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
