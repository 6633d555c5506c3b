#include "octoclear/tamp/stacking.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "octoclear/world_model/footprint.h"

namespace octoclear::tamp {

std::vector<int> objectsRestingOn(int id, const std::map<int, world_model::Shape>& shapes,
                                  const std::map<int, Pose>& X_WO, int held_id, double tolerance_m) {
  std::vector<int> out;
  const auto s = shapes.find(id);
  const auto p = X_WO.find(id);
  if (s == shapes.end() || p == X_WO.end()) return out;
  world_model::MovableObject below;
  below.shape = s->second;
  below.X_WO = p->second;
  const double top = below.X_WO.translation().z() + 0.5 * below.shape.height_m;
  for (const auto& [k, shape] : shapes) {
    if (k == id || k == held_id) continue;
    const auto pk = X_WO.find(k);
    if (pk == X_WO.end()) continue;
    world_model::MovableObject upper;
    upper.shape = shape;
    upper.X_WO = pk->second;
    const double bottom = upper.X_WO.translation().z() - 0.5 * shape.height_m;
    if (std::abs(bottom - top) > tolerance_m) continue;
    if (world_model::footprintClearance(upper, below) < 0.0) out.push_back(k);
  }
  return out;
}

void addRestingBlockers(MotionResult& r, int id, const std::vector<int>& resting, const std::vector<int>& fixed_ids) {
  if (resting.empty() || (r.status != MotionStatus::Ok && r.status != MotionStatus::Blocked)) return;
  std::vector<int> fixed;
  for (int k : resting)
    if (std::find(fixed_ids.begin(), fixed_ids.end(), k) != fixed_ids.end()) fixed.push_back(k);
  if (!fixed.empty()) {
    r = MotionResult{};
    r.status = MotionStatus::Unreachable;
    r.message = "object " + std::to_string(id) + " carries objects that must stay";
    r.fixed_in_way = fixed;
    return;
  }
  std::set<int> all(r.blockers.begin(), r.blockers.end());
  all.insert(resting.begin(), resting.end());
  r.blockers.assign(all.begin(), all.end());
  r.status = MotionStatus::Blocked;
}

}  // namespace octoclear::tamp
