#pragma once
/// A simulated RGB-D camera: exact ray casting of a Scene (table slab, upright cylinders and
/// boxes, the floor) through a pinhole camera, with depth-dependent axial noise, giving an
/// organized cloud in the camera's optical frame C (z forward, x right, y down) as a real
/// sensor writes it.
///
/// Labels (the ground-truth scheme of point_cloud.h): 0 = no return (NaN point) or the floor,
/// 1 = the table, 2 + k = object k; the walls of table.walls (wallBoxes) return points
/// labelled 0 like the floor. The table legs are not modelled; rays that miss everything, or
/// whose measured depth is outside [min_range_m, max_range_m], give NaN.
/// Noise (Nguyen, Izadi, Lovell, "Modeling Kinect Sensor Noise for Improved 3D Reconstruction
/// and Tracking", 3DIMPVT 2012, eq. for the axial noise): sigma_z(z) = a + b (z - z0)^2 with
/// a = 0.0012 m, b = 0.0019 m^-1, z0 = 0.4 m, z the depth along the optical axis in metres;
/// the point moves along its ray to the noisy depth. Lateral noise and depth quantisation
/// are not modelled.
#include <cstdint>
#include <string>

#include "octoclear/world_model/point_cloud.h"
#include "octoclear/world_model/scene.h"

namespace octoclear::world_model {

enum class DepthNoiseModel {
  None,    ///< exact depths
  Kinect,  ///< axial Gaussian noise, sigma_z(z) = a + b (z - z0)^2 (Nguyen et al. 2012)
};

/// Parses "none" / "kinect". Throws octoclear::Error otherwise.
DepthNoiseModel depthNoiseModelFromName(const std::string& name);
/// "none" or "kinect".
std::string depthNoiseModelName(DepthNoiseModel model);

/// How the camera renders. The intrinsics, ranges and pose come from Scene::camera.
struct DepthCameraConfig {
  DepthNoiseModel noise = DepthNoiseModel::Kinect;
  double noise_a_m = 0.0012;      ///< constant term of sigma_z, metres
  double noise_b_per_m = 0.0019;  ///< quadratic coefficient of sigma_z, 1/metre
  double noise_z0_m = 0.4;        ///< depth where sigma_z is smallest, metres
  std::uint64_t seed = 1;         ///< noise seed; the noise of pixel (u, v) depends only on it
  bool render_floor = true;       ///< whether the floor (z = -table.height_m) returns points
  bool render_walls = true;       ///< whether the walls of table.walls return points
  Color table_color{150, 110, 70};
  Color floor_color{95, 95, 100};
  Color wall_color{205, 200, 190};
  /// Colours are shaded by the angle between the surface and the ray (0 = flat colour).
  double shading = 0.35;
};

/// sigma_z of the configured noise model at depth z_m (0 for None), metres.
double depthNoiseSigma(const DepthCameraConfig& config, double z_m);

/// Renders the scene from `scene.camera`: a width_px x height_px organized cloud in frame C,
/// row-major (row = v, column = u), with colour and label; PointCloud::sensor_pose is the
/// identity (the cloud is in the sensor's own frame; the camera pose in W is
/// scene.camera->X_WC). Deterministic for a given scene and config. Throws octoclear::Error
/// when the scene has no camera or an invalid one, or the noise parameters are negative.
PointCloud renderDepthCloud(const Scene& scene, const DepthCameraConfig& config = {});

}  // namespace octoclear::world_model
