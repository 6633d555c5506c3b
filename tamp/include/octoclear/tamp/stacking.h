#pragma once
/// Stacks at the motion level: an object that another rests on cannot be picked before that one
/// is moved (lifting it would carry or drop the upper object).
#include <map>
#include <vector>

#include "octoclear/tamp/motion_interface.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// Ids of the objects resting on object `id` at the poses `X_WO` (every object of `shapes`
/// that has a pose there, except `id` and `held_id`): the bottom within `tolerance_m` of its
/// top and the footprints overlapping. Sorted; empty when nothing rests on it.
std::vector<int> objectsRestingOn(int id, const std::map<int, world_model::Shape>& shapes,
                                  const std::map<int, Pose>& X_WO, int held_id = -1, double tolerance_m = 0.01);

/// Adds the objects `resting` on the reached object `id` to a reach result: they join its
/// blockers (an Ok reach becomes Blocked, its path kept, so they are moved first), or, when one
/// of them must stay (`fixed_ids`), the reach becomes Unreachable with that one in the way.
/// Other statuses are left as they are.
void addRestingBlockers(MotionResult& r, int id, const std::vector<int>& resting, const std::vector<int>& fixed_ids);

}  // namespace octoclear::tamp
