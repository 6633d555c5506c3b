#pragma once
// Splitting a segment that holds a stack (an object resting on another) at the support's top
// (private to perception).
#include <functional>
#include <vector>

#include "octoclear/world_model/geometry.h"

namespace octoclear::perception::detail {

/// One point of a segment as the stack split sees it: position in W (z = height above the
/// table top, m) and the z component of its unit normal in W (oriented towards the sensor, so
/// a face seen from above has nz > 0).
struct StackPoint {
  Vec3 p_W = Vec3::Zero();
  double nz_W = 0.0;
  int pixel = -1;  ///< its pixel in an organized cloud (row-major), -1 otherwise
};

/// Whether, seen from the sensor, another object lies in front of the point at `pixel` right
/// beside it (a nearer surface of another segment in the pixels next to it or below it): an
/// occluder hides what is there.
using OccludedBeside = std::function<bool(int pixel)>;

/// Limits of splitStackAtSupportTop.
struct StackSplitConfig {
  double min_step_m = 0.01;            ///< the front steps by at least this at the cut; 0: off
  double min_edge_step_m = 0.006;      ///< or both edges step by at least this
  double max_drift_m = 0.004;          ///< ... while it drifts by at most this within each piece
  double max_drift_fraction = 0.3;     ///< or by at most this share of the step
  double min_support_height_m = 0.03;  ///< the cut at least this above the table
  double min_upper_height_m = 0.03;    ///< and at least this below the segment's top
  double window_m = 0.025;             ///< height of the side bands compared on each side
  double gap_m = 0.005;                ///< band left out on each side of the cut (its edge)
  int min_band_points = 40;            ///< side points each band needs
  int min_piece_points = 150;          ///< each piece keeps at least this many points
  double max_occluded_fraction = 0.3;  ///< a retreating edge's points with an occluder beside them
};

/// A segment that is a stack seen as one: upright objects are prisms, so the outline of the
/// segment's sides as the sensor sees them (left and right edge across the viewing direction,
/// the front along it; W, from `sensor_xy_W`) stays put along the height of one object and
/// steps where one object rests on another. The cut is the height (on a 5 mm grid, bands
/// rounded to it) between min_support_height_m and min_upper_height_m below the segment's top
/// where the side bands just below and just above differ most: two of left, right and front
/// by at least min_edge_step_m, or the front by min_step_m, while the band beyond each (both
/// must be seen) keeps its outline (max_drift_m or max_drift_fraction of the step). Returns, per point, whether it
/// lies above that cut; all false when there is none. Where the lower band is the smaller one
/// (an edge or the front retreats below the cut), the step counts only when most of the lower
/// band's points at that edge have nothing in front of them beside them (`occluded_beside`,
/// may be empty): an object in front hides the lower part of what stands behind it.
std::vector<bool> splitStackAtSupportTop(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                         const OccludedBeside& occluded_beside, const StackSplitConfig& cfg);

/// Limits of splitShorterNeighbour.
struct NeighbourSplitConfig {
  double min_extent_m = 0.02;       ///< the lower band reaches at least this beyond one edge; 0: off
  double max_other_edge_m = 0.005;  ///< while the other edge moves by at most this
  double max_drift_m = 0.004;       ///< and the taller one's outline stays put above the cut
  double min_height_m = 0.03;       ///< the cut at least this above the table and below the top
  double window_m = 0.025;          ///< height of the side bands compared on each side
  double gap_m = 0.005;             ///< band left out on each side of the cut
  int min_band_points = 40;         ///< side points each band needs
  int min_face_points = 30;         ///< points of the shorter one's top face beyond that edge
  double face_max_tilt_deg = 25.0;  ///< a face point's normal is this near up
  int min_piece_points = 150;       ///< each piece keeps at least this many points
  double edge_margin_m = 0.004;     ///< points this far beyond the taller one's edge go to the shorter
};

/// A segment that holds two touching objects side by side (as the sensor sees them), one
/// shorter: above the shorter one's top the outline is the taller one's and stays put; below
/// it, one edge reaches out by at least min_extent_m (the shorter one beside it) while the
/// other stays, and the shorter one's top face shows just below the cut beyond that edge.
/// Returns, per point, whether it belongs to the shorter one (beyond the taller one's edge,
/// up to the shorter one's top); all false when the segment is no such pair.
std::vector<bool> splitShorterNeighbour(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                        const NeighbourSplitConfig& cfg);

}  // namespace octoclear::perception::detail
