#pragma once
/// Swept volumes: the robot's arm and gripper links (and the held object) swept along an arm
/// path into a world_model::VoxelSet (the building block of the NGR).
#include "octoclear/motion/collision_world.h"
#include "octoclear/motion/planner.h"
#include "octoclear/world_model/voxel_set.h"

namespace octoclear::motion {

struct SweepConfig {
  double resolution_m = 0.01;     ///< voxel edge
  /// Geometry swept: arm links (from the first arm joint on, fingers included) and the held
  /// object when there is one. Base, torso and head are not swept (they stay still).
  bool include_held_object = true;
  /// Robot geometry inflation, metres (>= 0). The sweep is conservative anyway: samples are
  /// taken so that no point moves more than sample_spacing_m between them, and a voxel counts
  /// when its centre lies in a primitive inflated by half the sample spacing.
  double padding_m = 0.0;
  /// Largest displacement of any robot point between two samples, metres (0: one voxel).
  /// The geometry is inflated by half of it, so the sweep stays conservative; larger spacing
  /// is faster and slightly fatter.
  double sample_spacing_m = 0.0;
};

/// Sweeps the arm along `path` (base and other variables as set in `world`) into a VoxelSet at
/// config.resolution_m. Throws octoclear::Error for wrongly sized joint vectors.
world_model::VoxelSet sweepArmPath(const CollisionWorld& world, const ArmPath& path,
                                   const SweepConfig& config = {});
/// Adds the sweep to an existing set (its resolution is used).
void sweepArmPathInto(const CollisionWorld& world, const ArmPath& path,
                      world_model::VoxelSet& into, const SweepConfig& config = {});

}  // namespace octoclear::motion
