#pragma once
/// The robot: a URDF (read with urdfdom) plus a small JSON config that names the arm chain, the
/// tool centre point (TCP), the gripper and the camera. Forward kinematics of every link and
/// inverse kinematics of the TCP (damped least squares with seeded restarts, within joint
/// limits, deterministic from a seed). Collision geometry is kept as primitives.
///
/// Frames: the URDF root link is the base frame B on the floor; the scene places it with a
/// Pose2D (x, y, yaw) at z = -table.height_m in W. Arm joint vectors are in chain order
/// (from the arm's base link to its tip), radians (revolute) or metres (prismatic).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octoclear/world_model/geometry.h"

namespace octoclear::motion {

/// Arm joint values in chain order (rad or m).
using JointVector = Eigen::VectorXd;

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

/// One URDF joint as the model keeps it.
struct JointInfo {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;           ///< index into RobotModel::links()
  int child_link = -1;
  Pose X_PJ = Pose::Identity();   ///< joint frame in the parent link's frame (URDF origin)
  Vec3 axis_J = Vec3::UnitZ();    ///< unit axis in the joint frame
  double lower = 0.0, upper = 0.0;  ///< limits (rad or m); +-pi for continuous joints
  int variable = -1;              ///< index into the full variable vector, -1 for fixed
};

enum class PrimitiveType { Box, Cylinder, Sphere };

/// A collision primitive of a link, in the link frame. Box: size; Cylinder: radius, length
/// (along its own z); Sphere: radius.
struct CollisionPrimitive {
  PrimitiveType type = PrimitiveType::Box;
  Vec3 size_m = Vec3::Zero();
  double radius_m = 0.0;
  double length_m = 0.0;
  Pose X_LG = Pose::Identity();   ///< geometry pose in its link frame
};

struct LinkInfo {
  std::string name;
  int parent_joint = -1;          ///< index into joints(), -1 for the root
  std::vector<CollisionPrimitive> collision;
  bool in_arm = false;            ///< moves with an arm joint (arm links, gripper, fingers)
};

/// The parsed JSON robot config (format "octoclear.robot/1"); see docs/motion.md.
struct RobotConfig {
  std::filesystem::path urdf_path;      ///< absolute, resolved against the config's folder
  std::string arm_base_link;            ///< root of the arm chain
  std::string arm_tip_link;             ///< last link of the arm chain
  std::string tcp_parent_link;          ///< link the TCP is fixed to (usually arm_tip_link)
  Pose X_PT = Pose::Identity();         ///< TCP in tcp_parent_link. TCP frame: x = approach
                                        ///< direction (out of the palm), y = finger closing axis
  std::vector<std::string> gripper_joints;  ///< finger joints (may be empty)
  double gripper_open_position = 0.0;   ///< finger joint value when open (rad or m)
  double gripper_closed_position = 0.0; ///< finger joint value when closed
  double gripper_max_opening_m = 0.08;  ///< widest object the open gripper takes, metres
  double gripper_finger_length_m = 0.04;  ///< depth of the fingers along the TCP x axis
  /// Lowest TCP height above a surface at which a horizontal (side) grasp keeps the hand and
  /// wrist clear of it, metres (0: no limit).
  double gripper_side_grasp_min_height_m = 0.0;
  std::string camera_link;              ///< "" when the robot has no camera
  std::string torso_joint;              ///< "" when there is none
  std::vector<double> home;             ///< arm joint values of the home (tucked) pose
  /// Optional arm joint values of a "ready" pose (hand raised in front, clear of the table):
  /// planners first try start -> ready -> goal as straight joint-space segments.
  std::vector<double> ready;
  std::vector<std::pair<std::string, std::string>> disable_collisions;  ///< extra link pairs
  double base_footprint_radius_m = 0.0;  ///< informative; the base links' geometry is checked
};

/// Reads and validates a robot config. Throws octoclear::Error naming the file and field.
RobotConfig loadRobotConfig(const std::filesystem::path& config_path);

/// An immutable robot model; share it as std::shared_ptr<const RobotModel>.
class RobotModel {
 public:
  /// Loads `config_path` (JSON) and the URDF it names. Throws octoclear::Error naming the file
  /// and the element (link, joint, field) that is wrong.
  static std::shared_ptr<const RobotModel> load(const std::filesystem::path& config_path);
  /// Loads a URDF by its path, with the config of the same stem beside it (x.urdf -> x.json).
  static std::shared_ptr<const RobotModel> loadForUrdf(const std::filesystem::path& urdf_path);
  /// From parsed parts (the URDF as XML text). Throws octoclear::Error.
  static std::shared_ptr<const RobotModel> fromUrdfString(const std::string& urdf_xml,
                                                          const RobotConfig& config,
                                                          const std::string& source = "urdf");

  const std::string& name() const { return name_; }
  const RobotConfig& config() const { return config_; }
  const std::vector<LinkInfo>& links() const { return links_; }
  const std::vector<JointInfo>& joints() const { return joints_; }
  /// Index of a link by name, -1 when absent.
  int linkIndex(const std::string& name) const;
  /// Index of a joint by name, -1 when absent.
  int jointIndex(const std::string& name) const;

  /// Number of non-fixed joints (the full variable vector's size).
  int variableCount() const { return static_cast<int>(variable_joints_.size()); }
  /// Joint index of each variable.
  const std::vector<int>& variableJoints() const { return variable_joints_; }
  /// The default full variable vector: zeros clamped into limits, gripper open, arm at home.
  Eigen::VectorXd defaultVariables() const;

  /// Arm chain: its joint indices in order, and each one's variable index.
  int armDof() const { return static_cast<int>(arm_joints_.size()); }
  const std::vector<int>& armJoints() const { return arm_joints_; }
  const std::vector<std::string>& armJointNames() const { return arm_joint_names_; }
  JointVector armLower() const;
  JointVector armUpper() const;
  /// True for arm joints that wrap around (continuous).
  const std::vector<bool>& armContinuous() const { return arm_continuous_; }
  /// The home arm configuration (config "home", else the middle of the limits).
  JointVector home() const;
  /// Clamps into the limits (continuous joints are wrapped to (-pi, pi]).
  JointVector clampToLimits(const JointVector& q) const;
  /// True when every arm joint is within its limits (tolerance 1e-9).
  bool withinLimits(const JointVector& q) const;

  int tcpParentLink() const { return tcp_parent_link_; }
  int cameraLink() const { return camera_link_; }
  /// Variable index of the torso joint, -1 when none.
  int torsoVariable() const { return torso_variable_; }
  /// Variable indices of the gripper's finger joints.
  const std::vector<int>& gripperVariables() const { return gripper_variables_; }

  /// Pose of the root (base) frame in W for a base Pose2D, with the floor at z = floor_z_m.
  static Pose baseToWorld(const Pose2D& base, double floor_z_m);

  /// Link poses in W (index = link index) for root pose X_WB and the full variable vector.
  /// Throws octoclear::Error when `variables` has the wrong size.
  void linkPoses(const Pose& X_WB, const Eigen::VectorXd& variables,
                 std::vector<Pose>& X_WL) const;
  /// Full variable vector with the arm part replaced by q_arm.
  Eigen::VectorXd withArm(const Eigen::VectorXd& variables, const JointVector& q_arm) const;
  /// The arm part of a full variable vector.
  JointVector armOf(const Eigen::VectorXd& variables) const;

  /// TCP pose in the arm base link frame A, for arm joints q.
  Pose tcpInArmBase(const JointVector& q) const;
  /// Pose of the arm base link in the root frame B for the given full variables (torso).
  Pose armBaseInRoot(const Eigen::VectorXd& variables) const;

  /// Links that may never be checked against each other (adjacent, always touching, config).
  bool collisionDisabled(int link_a, int link_b) const;
  /// Links from the first arm link to the fingers (what a sweep covers).
  const std::vector<int>& armLinks() const { return arm_links_; }
  /// For arm joint i: an upper bound of the distance from its axis to any collision point of
  /// the links it moves (the held object adds its own extent), metres.
  const std::vector<double>& armJointReach() const { return arm_joint_reach_; }
  /// For arm joint i: an upper bound of the distance from its axis to the TCP, metres.
  const std::vector<double>& armJointTcpDistance() const { return arm_joint_tcp_distance_; }
  /// Pose of the TCP in the arm tip link's frame.
  const Pose& tcpInTip() const { return X_tip_T_; }
  /// Index of the arm base / tip link.
  int armBaseLink() const { return arm_base_link_; }
  int armTipLink() const { return arm_tip_link_; }

 private:
  RobotModel() = default;
  /// Resolves the configuration against the URDF (`source` names it in messages): throws
  /// octoclear::Error naming the field of the robot config that does not fit.
  void finalize(const std::string& source);
  /// The stages of finalize: the arm chain and the TCP; the torso, gripper, home and ready
  /// settings; the arm's links and reach bounds; the self-collision matrix.
  void resolveArm(const std::string& source);
  void checkJointSettings(const std::string& source);
  void computeArmLinksAndReach();
  void buildSelfCollisionMatrix(const std::string& source);
  std::string name_;
  RobotConfig config_;
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
  std::vector<int> variable_joints_;
  std::vector<int> arm_joints_;
  std::vector<int> arm_variables_;
  std::vector<std::string> arm_joint_names_;
  std::vector<bool> arm_continuous_;
  std::vector<int> arm_links_;
  std::vector<double> arm_joint_reach_;
  std::vector<double> arm_joint_tcp_distance_;
  std::vector<int> chain_joints_;       // all joints from arm base to tip (fixed included)
  std::vector<std::uint8_t> disabled_;  // link x link
  std::vector<int> topo_joints_;        // joints in parent-before-child order
  Pose X_tip_T_ = Pose::Identity();     // TCP in arm tip link frame
  int arm_base_link_ = -1;
  int arm_tip_link_ = -1;
  int tcp_parent_link_ = -1;
  int camera_link_ = -1;
  int torso_variable_ = -1;
  std::vector<int> gripper_variables_;
};

/// Inverse kinematics settings.
struct IkConfig {
  int max_restarts = 40;              ///< random restarts after the seed configuration
  int max_iterations = 120;           ///< damped-least-squares iterations per attempt
  double position_tolerance_m = 1e-4;
  double orientation_tolerance_rad = 1e-3;
  double damping = 0.02;              ///< lambda of the DLS step
  std::uint64_t seed = 1;             ///< restarts are drawn from this seed
};

enum class IkStatus { Solved, NoSolution };

struct IkResult {
  IkStatus status = IkStatus::NoSolution;
  JointVector q;                      ///< the solution (arm joints) when Solved
  int attempts = 0;                   ///< starts tried (seed + restarts)
  int rejected_by_filter = 0;         ///< kinematic solutions refused by the filter (collision)
};

/// Solves q with tcpInArmBase(q) == X_AT (target TCP pose in the arm base link frame), within
/// limits. Starts from `q_seed`, then random restarts drawn from config.seed. A kinematic
/// solution for which `accept(q)` is false (e.g. in collision) is not a solution.
/// Deterministic for equal inputs. Never throws for an unreachable target.
IkResult solveIk(const RobotModel& robot, const Pose& X_AT, const JointVector& q_seed,
                 const IkConfig& config,
                 const std::function<bool(const JointVector&)>& accept = nullptr);

/// The starts of solveIk one at a time, without the filter: start k (0: from q_seed, then the
/// random restarts drawn from config.seed) and the kinematic solution it converges to, solved
/// when first asked for (in order). solveIk's answer is the first of these solutions that its
/// filter accepts, so a caller that keeps an IkStarts can ask the same target again with
/// another filter (the world changed) without solving the kinematics again: same answer.
class IkStarts {
 public:
  IkStarts(const RobotModel& robot, const Pose& X_AT, const JointVector& q_seed, const IkConfig& config);
  ~IkStarts();
  IkStarts(const IkStarts&) = delete;
  IkStarts& operator=(const IkStarts&) = delete;
  /// The starts there are: 0 when the target is out of the chain's reach, else max_restarts + 1.
  int count() const;
  /// The solution start k < count() converges to; nullptr when it does not converge.
  const JointVector* solution(int k);
  /// solveIk's result for `accept` (nullptr: every kinematic solution).
  IkResult solve(const std::function<bool(const JointVector&)>& accept);

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace octoclear::motion
