// libFuzzer target: the plan.json reader (what `octoclear validate --plan` reads) and the
// validator replaying what it read on a fixed scene (tests/fuzz/plan_scene.json, the scene the
// seed plans were made on) with the point arm, as `validate --motion point-arm` does. Bad input
// must end in octoclear::Error or in a report of broken rules, never a crash, a leak, a hang or a
// memory blow-up. What the reader accepts must also survive being written and read again, and
// the listing (plan.txt) must be printable.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/scene_io.h"

namespace {
const octoclear::world_model::Scene& fuzzScene() {
  static const octoclear::world_model::Scene scene =
      octoclear::world_model::loadScene(OCTOCLEAR_FUZZ_DIR "/plan_scene.json");
  return scene;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace octoclear::tamp;
  const std::string text(reinterpret_cast<const char*>(data), size);
  PlanResult plan;
  try {
    plan = planFromJson(text, "fuzz.json");
  } catch (const octoclear::Error&) {
    return 0;
  }
  // The writer's output of an accepted plan is always readable (an Error here escapes: a bug).
  const PlanResult again = planFromJson(planToJson(plan), "rewritten.json");
  if (again.actions.size() != plan.actions.size() || again.status != plan.status) std::abort();
  const octoclear::world_model::Scene& scene = fuzzScene();
  (void)planListing(scene, plan);
  PointArmMotion geometry(scene);
  ValidatorConfig vc;
  vc.require_goal = plan.success();
  try {
    (void)validatePlan(scene, plan, geometry, vc);
  } catch (const octoclear::Error&) {
  }
  return 0;
}
