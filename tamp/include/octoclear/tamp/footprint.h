#pragma once
/// Top-view geometry of upright objects standing on the table: footprints (circles and
/// rotated rectangles in W's xy plane), their overlaps, containment in the table's support
/// region. These are the primitives shared by the planner's pose generation and the plan
/// validator; nothing else is shared between the two.
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// The footprint of an upright object in W's xy plane: a disc (cylinder) or a rotated
/// rectangle (box). Lengths in metres.
struct Footprint {
  world_model::ShapeType type = world_model::ShapeType::Cylinder;
  Vec2 centre_W = Vec2::Zero();
  double yaw_rad = 0.0;
  double radius_m = 0.0;           ///< cylinder radius
  double half_x_m = 0.0;           ///< box half size along its own x
  double half_y_m = 0.0;           ///< box half size along its own y
};

/// The footprint of `shape` standing at pose X_WO (only x, y and yaw are used).
Footprint footprintOf(const world_model::Shape& shape, const Pose& X_WO);

/// True when the point p_W lies within `inflate_m` of the footprint (inflate_m >= 0).
bool footprintContains(const Footprint& f, const Vec2& p_W, double inflate_m = 0.0);

/// True when the two footprints come closer than `gap_m` (gap_m >= 0: 0 means touching
/// counts as no overlap; a positive gap demands clearance). Exact for disc/disc and
/// disc/rectangle; rectangle/rectangle by the separating-axis test on the inflated shapes.
bool footprintsOverlap(const Footprint& a, const Footprint& b, double gap_m = 0.0);

/// True when the whole footprint lies inside the table's support region shrunk by
/// `margin_m` (the rectangle, or the support polygon when the table has one).
bool footprintOnSupport(const world_model::Table& table, const Footprint& f,
                        double margin_m = 0.0);

/// True when the point lies inside the support region shrunk by `margin_m`.
bool pointOnSupport(const world_model::Table& table, const Vec2& p_W, double margin_m = 0.0);

/// Axis-aligned bounds of the support region: (min x, min y) and (max x, max y).
void supportBounds(const world_model::Table& table, Vec2& min_W, Vec2& max_W);

}  // namespace octoclear::tamp
