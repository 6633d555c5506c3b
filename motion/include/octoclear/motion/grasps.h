#pragma once
/// Grasp poses of an upright cylinder or box (paper 3.3): side and top grasps, fixed by the
/// TCP's height above the object's bottom and its distance from the object's axis, rotated
/// about the object's axis in n steps of 2*pi/n, each with a pre-grasp pose backed off along
/// the approach axis. TCP frame: x = approach direction (from the palm towards the object),
/// y = finger closing axis, z = x cross y.
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::motion {

enum class GraspType { Side, Top };
/// Which grasp families to generate.
enum class GraspFamilies { Side, Top, All };

/// "side" | "top" | "all" -> GraspFamilies. Throws octoclear::Error for anything else.
GraspFamilies graspFamiliesFromString(const std::string& text);
const char* toString(GraspType type);

/// Grasp generation parameters.
struct GraspConfig {
  int rotations = 6;                   ///< n poses per family for cylinders (paper: 6); boxes: 4, one per face
  /// Side grasps: TCP height above the object's bottom, as a fraction of its height when
  /// side_height_m < 0, else metres.
  double side_height_m = -1.0;
  double side_height_fraction = 0.5;
  double side_axis_distance_m = 0.0;   ///< TCP distance from the axis (towards the robot side)
  /// Side grasps: the lowest TCP height above the object's bottom at which the hand (palm,
  /// wrist) clears the surface it stands on; a low object is grasped there instead.
  double side_min_height_m = 0.0;
  /// Side grasps: the TCP at least this far below the object's top (the fingers must close on
  /// it); an object too low for both gets no side grasp.
  double side_min_overlap_m = 0.01;
  /// Top grasps: TCP depth below the object's top, metres (TCP height = height - this).
  double top_depth_m = 0.03;
  double top_axis_distance_m = 0.0;    ///< TCP distance from the axis, horizontal
  double pregrasp_backoff_m = 0.10;    ///< pre-grasp distance back along the approach axis
  double max_opening_m = 0.09;         ///< grasps whose object width exceeds this are dropped
  double angle_offset_rad = 0.0;       ///< added to the object's yaw for the first rotation
};

/// One grasp of one object.
struct Grasp {
  int object_id = -1;
  GraspType type = GraspType::Side;
  int index = 0;                   ///< 0..n-1 within its family (n: rotations, or 4 for a box)
  double angle_rad = 0.0;          ///< rotation about the object's axis, in W (yaw)
  Pose X_WT = Pose::Identity();    ///< TCP at the grasp
  Pose X_WP = Pose::Identity();    ///< TCP at the pre-grasp
  Pose X_TO = Pose::Identity();    ///< object centre in the TCP frame (constant while held)
  double width_m = 0.0;            ///< object width across the fingers
  /// Readable name, e.g. "side3" (used in references and reports).
  std::string name() const;
};

/// True when a side grasp of an object of this shape leaves the hand clear of the surface
/// (config.side_min_height_m) with the fingers still on the object (side_min_overlap_m).
bool sideGraspFitsHeight(const world_model::Shape& shape, const GraspConfig& config);

/// The grasps of `object` (side first, then top; each family in rotation order). Grasps whose
/// object width across the fingers exceeds config.max_opening_m are left out.
/// Throws octoclear::Error for a non-positive object size or rotations < 1.
std::vector<Grasp> generateGrasps(const world_model::MovableObject& object,
                                  GraspFamilies families, const GraspConfig& config = {});

/// The grasp of `object` when it is moved to X_WO_new, keeping the TCP relative to the object
/// (used to turn a put-down pose into a TCP goal).
Grasp regrasp(const Grasp& grasp, const Pose& X_WO_new);

}  // namespace octoclear::motion
