// The planning step of `run` and `bench`: the one place that calls the TAMP core (issue 6).
#include "octoclear/world_model/error.h"
#include "run_pipeline.h"

namespace octoclear::apps {

const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> methods{"ngr", "srivastava", "dogar"};
  return methods;
}

bool plannerAvailable() { return false; }

PlanOutcome planScene(const world_model::Scene& scene, const world_model::OccupancyMap* /*map*/,
                      const std::string& method, std::uint64_t /*seed*/,
                      const PlanningLimits& /*limits*/) {
  if (!scene.target_id) throw Error("planning needs a target (scene.target_id is not set)");
  bool known = false;
  for (const auto& m : knownMethods()) known = known || m == method;
  if (!known) throw Error("--method: unknown method '" + method + "' (known: ngr, srivastava, dogar)");
  PlanOutcome out;
  out.status = "planner_unavailable";
  out.reason = "this build does not contain the clearance planner (issue 6) yet";
  return out;
}

}  // namespace octoclear::apps
