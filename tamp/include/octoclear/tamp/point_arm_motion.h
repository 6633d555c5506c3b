#pragma once
/// PointArmMotion: a kinematics-free stand-in for the motion level. The gripper is a sphere
/// whose centre is the tool centre point (TCP), moved along straight segments; its five
/// "joints" are the TCP's position and orientation in the base frame (x, y, z in metres,
/// yaw and pitch in radians). Side grasps approach horizontally from a ready point at the
/// table edge, so a reach sweeps a corridor over the table and every object in that corridor
/// blocks it: the geometry of the paper's clearance problem without IK or sampling. It is
/// deterministic, fast (microseconds per query) and exact, which makes it the scripted fake
/// of the TAMP tests and a fallback for the real motion module (motion_adapter.h).
#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/motion_interface.h"

namespace octoclear::tamp {

/// Dimensions of the point arm; lengths in metres.
struct PointArmConfig {
  /// Max horizontal distance from the base centre to the TCP: from 0.45 m off the near edge it
  /// covers a 0.7 m deep table.
  double reach_m = 1.2;
  double ready_forward_m = 0.30;     ///< ready point ahead of the base centre
  double ready_z_m = 0.08;           ///< ready point height above the table top
  double gripper_radius_m = 0.035;   ///< the gripper sphere
  double approach_m = 0.08;          ///< pre-grasp distance back along the approach axis
  double travel_z_m = 0.45;          ///< carrying height above the table top
  int rotations = 6;                 ///< grasps per family (paper: n = 6)
  double side_tcp_height_m = 0.04;   ///< TCP above the object's bottom (side grasp)
  double side_tcp_axis_m = 0.0;      ///< TCP from the object's axis (side grasp)
  double top_tcp_depth_m = 0.02;     ///< TCP below the object's top (top grasp)
  double base_radius_m = 0.33;       ///< base footprint (disc)
  double step_m = 0.005;             ///< collision-check resolution along a path
  /// The robot's own body the gripper must keep out of: a vertical column of this radius about
  /// the base centre, from the floor up to body_top_z_m above the table top.
  double body_radius_m = 0.15;
  double body_top_z_m = 1.0;
  /// Joint limits: the TCP's height above the table top (x and y within +-reach_m, the pitch
  /// within +-pi/2, the yaw continuous).
  double min_z_m = -0.3;
  double max_z_m = 0.8;
};

/// The point arm (see the file comment); MotionInterface's methods are documented there.
class PointArmMotion : public MotionInterface {
 public:
  /// Keeps a copy of the scene's table and object shapes.
  PointArmMotion(const world_model::Scene& scene, PointArmConfig config = {});

  std::string name() const override { return "point-arm"; }
  std::vector<double> readyConfiguration() const override;
  std::vector<GraspCandidate> grasps(const world_model::MovableObject& object,
                                     GraspSet set) const override;
  MotionResult reach(const WorldState& state, int object_id,
                     const std::vector<GraspCandidate>& grasps, const MotionQuery& query) override;
  MotionResult place(const WorldState& state, const Pose& X_WO_goal, const MotionQuery& query) override;
  BaseMoveResult moveBase(const WorldState& state, const Pose2D& goal) override;
  bool inWorkspace(const Pose2D& base, const Vec3& p_W) const override;
  void sweep(const Pose2D& base, const ArmTrajectory& trajectory,
             const std::optional<std::pair<world_model::Shape, Pose>>& held_X_GO,
             SweptRegion& region) const override;
  Pose tcpPose(const Pose2D& base, const std::vector<double>& q) const override;
  PathCheck checkArmPath(const WorldState& state, const ArmTrajectory& trajectory) const override;
  PathCheck checkBasePath(const WorldState& state, const BaseTrajectory& trajectory) const override;
  long calls() const override { return calls_; }
  JointLimits jointLimits() const override;
  double contactTravelM() const override { return config_.approach_m; }

  const PointArmConfig& config() const { return config_; }

 private:
  const world_model::Shape& shapeOf(int id) const;
  std::vector<double> qFromTcp(const Pose2D& base, const Pose& X_WG) const;
  /// Ids of objects the gripper (and held object) touch along the path, sorted; `skip_last`
  /// excludes `skip_id` from the check on the last segment only (the grasp approach). When
  /// `wall` is given, it is set when the gripper or the held object enters a wall.
  std::vector<int> touched(const WorldState& state, const ArmTrajectory& t, int skip_id,
                           bool skip_only_last_segment, bool* wall = nullptr) const;
  /// What of the gripper or the held object enters the robot's own body along the path ("" when
  /// nothing does).
  std::string selfContact(const WorldState& state, const ArmTrajectory& t) const;

  world_model::Table table_;
  std::vector<Footprint> walls_;  ///< the table's walls (world_model::wallBoxes), seen from above
  std::map<int, world_model::Shape> shapes_;
  PointArmConfig config_;
  long calls_ = 0;
};

}  // namespace octoclear::tamp
