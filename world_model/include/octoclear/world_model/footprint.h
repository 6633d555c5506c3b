#pragma once
/// Planar geometry of upright objects on the table: an object's footprint is its horizontal
/// cross-section (a disc for a cylinder, a rotated rectangle for a box) in W's xy plane.
/// The validator, the scene generator and placement code use these to test overlap, gaps and
/// whether an object stands wholly on the table's support region.
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

/// Signed horizontal clearance between the footprints of two upright objects, in metres:
/// > 0 the gap between them, 0 touching, < 0 overlapping (minus the penetration depth).
/// Uses only the xy part of X_WO and the yaw of the object's axis.
double footprintClearance(const MovableObject& a, const MovableObject& b);

/// Signed margin of an object's footprint inside the table's support region, in metres:
/// >= 0 the footprint lies wholly inside, with this distance to the nearest edge; < 0 it
/// sticks out (for a box: its worst corner is this far outside an edge line).
double supportMargin(const Table& table, const MovableObject& object);

/// The support region as a counter-clockwise polygon in W's xy plane: `support_polygon_W`
/// when set, otherwise the table's rectangle.
std::vector<Vec2> supportPolygon(const Table& table);

/// True when the object's z axis is within `tolerance_rad` of W's +z.
bool isUpright(const MovableObject& object, double tolerance_rad = 1e-6);

}  // namespace octoclear::world_model
