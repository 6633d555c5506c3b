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

namespace octoclear::perception::detail {

/// Limits of splitAtFrontNotch.
struct FrontNotchConfig {
  double min_depth_m = 0.012;     ///< the front recedes at least this behind its convex hull; 0: off
  double bin_m = 0.005;           ///< width of the bins across the viewing direction
  int min_bin_points = 6;         ///< side points a bin needs to count
  double front_quantile = 0.25;   ///< a bin's front: this quantile of its depths
  double min_piece_width_m = 0.025;  ///< each piece spans at least this across the view
  int min_piece_points = 150;     ///< each piece keeps at least this many points
  double max_piece_concavity_m = 0.0015;      ///< each piece's front keeps to its own hull within
  double max_piece_concavity_fraction = 0.1;  ///< this, or this share of the notch
};

/// A segment that holds two upright objects side by side as the sensor sees them: the front
/// of one object's sides (per bin across the viewing direction, the near quantile of the side
/// points' depth along it, over the whole height) is a convex function, because an upright
/// prism's visible sides are part of its convex outline; where two objects meet, the front
/// recedes at the junction (two cylinders, two faces meeting at a concave angle, an edge in
/// front of a face behind it). Finds the bin whose front lies deepest behind the lower convex
/// hull of the front; when that is at least min_depth_m and the front on either side of it
/// is convex itself (within max_piece_concavity_m or that share of the notch; a container's
/// inside seen over its rim recedes towards its middle too, but is concave), returns, per point, whether it lies
/// beyond the junction across the view (all false when there is none or a piece is too small).
std::vector<bool> splitAtFrontNotch(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                    const FrontNotchConfig& cfg);

}  // namespace octoclear::perception::detail

namespace octoclear::perception::detail {

/// Limits of splitStackAtDepthStep.
struct DepthStepConfig {
  double min_step_m = 0.004;          ///< the sides step at least this along the view; 0: off
  double max_drift_m = 0.0015;        ///< ... while each piece drifts by at most this
  double max_drift_fraction = 0.3;    ///< or by at most this share of the step
  double min_support_height_m = 0.03; ///< the cut at least this above the table
  double min_upper_height_m = 0.03;   ///< and at least this below the segment's top
  double window_m = 0.025;            ///< height of the bands compared on each side
  double gap_m = 0.005;               ///< band left out on each side of the cut
  double column_m = 0.01;             ///< width of the columns across the view
  int min_cell_points = 5;            ///< side points a column needs in a band
  int min_columns = 3;                ///< columns seen in both bands
  double min_stepping_share = 0.6;    ///< of those, the share that steps by half the step or more
  int min_piece_points = 150;         ///< each piece keeps at least this many points
};

/// A segment that is a stack seen as one, told by depth: an upright object's sides seen along
/// one column across the viewing direction lie at one depth along it over the whole height;
/// where an object rests on another that is wider, narrower or shifted, the sides seen in the
/// same columns step in depth at the support's top. For each cut height (the grid and limits
/// of splitStackAtSupportTop), the mean depth per column of the band above and the band below
/// are compared over the columns seen in both; the cut is where that step is largest, at
/// least min_step_m, most columns step, and the band beyond each band lies at its band's
/// depth. Returns, per point, whether it lies above the cut; all false when there is none.
std::vector<bool> splitStackAtDepthStep(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                                        const DepthStepConfig& cfg);

}  // namespace octoclear::perception::detail

namespace octoclear::perception::detail {

/// The limits of the four splits of a segment.
struct SegmentSplitConfig {
  StackSplitConfig stack;
  NeighbourSplitConfig neighbour;
  DepthStepConfig depth_step;
  FrontNotchConfig front_notch;
};

/// The first of splitStackAtSupportTop, splitShorterNeighbour, splitStackAtDepthStep and
/// splitAtFrontNotch that splits the segment (the view of the segment computed once).
std::vector<bool> splitSegment(const std::vector<StackPoint>& pts, const Vec2& sensor_xy_W,
                               const OccludedBeside& occluded_beside, const SegmentSplitConfig& cfg);

}  // namespace octoclear::perception::detail
