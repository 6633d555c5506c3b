// RobotModel: URDF (urdfdom) + JSON config -> kinematic tree, FK, DLS IK.
#include "octoclear/motion/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/error.h"
#include "json_field.h"
#include "self_collision.h"
#include "urdf_joint_graph.h"

namespace octoclear::motion {
namespace {

// Captures urdfdom's console messages so they end up in our exception, not on stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Pose poseFromUrdf(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

Pose poseFromXyzRpy(const std::vector<double>& xyz, const std::vector<double>& rpy) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(xyz[0], xyz[1], xyz[2]);
  // URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  X.linear() = (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
                   .toRotationMatrix();
  return X;
}

using json_field::Field;

/// A string that must not be empty unless `allow_empty`.
std::string nonEmptyString(const Field& f, bool allow_empty = false) {
  std::string s = f.string();
  if (s.empty() && !allow_empty) f.fail("must not be empty");
  return s;
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace

RobotConfig loadRobotConfig(const std::filesystem::path& config_path) {
  const std::string source = config_path.string();
  const json_field::Json j = json_field::parse(readFile(config_path), source);
  json_field::Object o{Field(j, source)};
  o.only({"format", "urdf", "arm", "tcp", "gripper", "camera_link", "torso_joint", "home", "ready",
          "disable_collisions"});
  const Field format = o.required("format");
  if (nonEmptyString(format) != "octoclear.robot/1") format.expected("\"octoclear.robot/1\"");
  RobotConfig c;
  std::filesystem::path urdf = nonEmptyString(o.required("urdf"));
  c.urdf_path = urdf.is_absolute() ? urdf : config_path.parent_path() / urdf;
  json_field::Object arm = o.child("arm");
  c.arm_base_link = nonEmptyString(arm.required("base_link"));
  c.arm_tip_link = nonEmptyString(arm.required("tip_link"));
  json_field::Object tcp = o.child("tcp");
  c.tcp_parent_link = nonEmptyString(tcp.required("parent_link"));
  c.X_PT = poseFromXyzRpy(tcp.required("xyz").numbers(3), tcp.required("rpy").numbers(3));
  if (o.has("gripper")) {
    json_field::Object g = o.child("gripper");
    c.gripper_joints = g.required("joints").strings();
    c.gripper_open_position = g.number("open_position");
    c.gripper_closed_position = g.number("closed_position");
    const Field max_opening = g.required("max_opening_m");
    c.gripper_max_opening_m = max_opening.number();
    c.gripper_finger_length_m = g.number("finger_length_m");
    if (const auto side = g.optional("side_grasp_min_height_m")) {
      c.gripper_side_grasp_min_height_m = side->number();
      if (c.gripper_side_grasp_min_height_m < 0.0) side->fail("must be >= 0");
    }
    if (c.gripper_max_opening_m <= 0.0) max_opening.fail("must be > 0");
  }
  if (const auto f = o.optional("camera_link")) c.camera_link = nonEmptyString(*f, true);
  if (const auto f = o.optional("torso_joint")) c.torso_joint = nonEmptyString(*f, true);
  if (const auto f = o.optional("home")) c.home = f->anyNumbers();
  if (const auto f = o.optional("ready")) c.ready = f->anyNumbers();
  if (const auto d = o.optional("disable_collisions")) {
    for (const Field& p : d->items("[link, link] pairs")) {
      const auto& v = p.json();
      if (!v.is_array() || v.size() != 2 || !v[0].is_string() || !v[1].is_string()) p.expected("[\"link\", \"link\"]");
      c.disable_collisions.emplace_back(v[0].get<std::string>(), v[1].get<std::string>());
    }
  }
  return c;
}

std::shared_ptr<const RobotModel> RobotModel::load(const std::filesystem::path& config_path) {
  RobotConfig config = loadRobotConfig(config_path);
  if (!std::filesystem::exists(config.urdf_path))
    throw Error("robot config " + config_path.string() + ": field \"urdf\": file " + config.urdf_path.string() +
                " does not exist");
  return fromUrdfString(readFile(config.urdf_path), config, config.urdf_path.string());
}

std::shared_ptr<const RobotModel> RobotModel::loadForUrdf(const std::filesystem::path& urdf_path) {
  std::filesystem::path cfg = urdf_path;
  cfg.replace_extension(".json");
  if (!std::filesystem::exists(cfg))
    throw Error("robot " + urdf_path.string() + ": no config " + cfg.string() +
                " beside it (every URDF needs a robot config; see docs/motion.md)");
  auto model = load(cfg);
  return model;
}

std::shared_ptr<const RobotModel> RobotModel::fromUrdfString(const std::string& urdf_xml, const RobotConfig& config,
                                                             const std::string& source) {
  if (const std::string problem = jointGraphProblem(urdf_xml); !problem.empty())
    throw Error("URDF " + source + ": " + problem + " (the joints must form a tree)");
  CapturingHandler handler;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    console_bridge::useOutputHandler(previous);
    throw Error("URDF " + source + ": " + e.what());
  }
  console_bridge::useOutputHandler(previous);
  if (!urdf_model)
    throw Error("URDF " + source + ": invalid (" + (handler.messages.empty() ? "urdfdom gave no reason" : handler.messages) +
                ")");
  auto model = std::shared_ptr<RobotModel>(new RobotModel());
  model->name_ = urdf_model->getName();
  model->config_ = config;
  urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw Error("URDF " + source + ": no root link");
  // Breadth-first, children sorted by name: a deterministic topological order.
  std::vector<urdf::LinkConstSharedPtr> queue = {root};
  std::map<std::string, int> link_index;
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    urdf::LinkConstSharedPtr l = queue[qi];
    LinkInfo info;
    info.name = l->name;
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionPrimitive p;
      p.X_LG = poseFromUrdf(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          auto b = std::static_pointer_cast<urdf::Box>(c->geometry);
          p.type = PrimitiveType::Box;
          p.size_m = Vec3(b->dim.x, b->dim.y, b->dim.z);
          if (!(p.size_m.minCoeff() > 0.0))
            throw Error("URDF " + source + ": link \"" + l->name + "\": box size must be positive");
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto cy = std::static_pointer_cast<urdf::Cylinder>(c->geometry);
          p.type = PrimitiveType::Cylinder;
          p.radius_m = cy->radius;
          p.length_m = cy->length;
          if (!(p.radius_m > 0.0 && p.length_m > 0.0))
            throw Error("URDF " + source + ": link \"" + l->name + "\": cylinder radius and length must be positive");
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto s = std::static_pointer_cast<urdf::Sphere>(c->geometry);
          p.type = PrimitiveType::Sphere;
          p.radius_m = s->radius;
          if (!(p.radius_m > 0.0))
            throw Error("URDF " + source + ": link \"" + l->name + "\": sphere radius must be positive");
          break;
        }
        default:
          throw Error("URDF " + source + ": link \"" + l->name +
                      "\": collision geometry is a mesh; only box, cylinder and sphere are supported");
      }
      info.collision.push_back(p);
    }
    link_index[l->name] = static_cast<int>(model->links_.size());
    model->links_.push_back(info);
    std::vector<urdf::LinkSharedPtr> children = l->child_links;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& ch : children) queue.push_back(ch);
  }
  for (size_t li = 1; li < queue.size(); ++li) {
    urdf::JointConstSharedPtr uj = queue[li]->parent_joint;
    JointInfo j;
    j.name = uj->name;
    j.parent_link = link_index.at(uj->parent_link_name);
    j.child_link = static_cast<int>(li);
    j.X_PJ = poseFromUrdf(uj->parent_to_joint_origin_transform);
    j.axis_J = Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
    switch (uj->type) {
      case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
      case urdf::Joint::REVOLUTE: j.type = JointType::Revolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::Continuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
      default:
        throw Error("URDF " + source + ": joint \"" + uj->name +
                    "\": type not supported (only fixed, revolute, continuous, prismatic)");
    }
    if (j.type != JointType::Fixed) {
      if (!(j.axis_J.norm() > 1e-9)) throw Error("URDF " + source + ": joint \"" + uj->name + "\": zero axis");
      j.axis_J.normalize();
    }
    if (j.type == JointType::Continuous) {
      j.lower = -M_PI;
      j.upper = M_PI;
    } else if (j.type != JointType::Fixed) {
      if (!uj->limits)
        throw Error("URDF " + source + ": joint \"" + uj->name + "\": <limit lower upper> is required");
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      if (!(j.lower <= j.upper))
        throw Error("URDF " + source + ": joint \"" + uj->name + "\": limit lower " + std::to_string(j.lower) +
                    " > upper " + std::to_string(j.upper));
    }
    model->links_[li].parent_joint = static_cast<int>(model->joints_.size());
    model->joints_.push_back(j);
  }
  model->finalize(source);
  return model;
}

void RobotModel::finalize(const std::string& source) {
  resolveArm(source);
  checkJointSettings(source);
  computeArmLinksAndReach();
  buildSelfCollisionMatrix(source);
}

void RobotModel::resolveArm(const std::string& source) {
  const RobotConfig& c = config_;
  auto linkOrThrow = [&](const std::string& name, const std::string& field) {
    int i = linkIndex(name);
    if (i < 0) throw Error("robot config for " + source + ": field \"" + field + "\": no link named \"" + name + "\" in the URDF");
    return i;
  };
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].type != JointType::Fixed) {
      joints_[i].variable = static_cast<int>(variable_joints_.size());
      variable_joints_.push_back(static_cast<int>(i));
    }
  }
  arm_base_link_ = linkOrThrow(c.arm_base_link, "arm.base_link");
  arm_tip_link_ = linkOrThrow(c.arm_tip_link, "arm.tip_link");
  tcp_parent_link_ = linkOrThrow(c.tcp_parent_link, "tcp.parent_link");
  if (!c.camera_link.empty()) camera_link_ = linkOrThrow(c.camera_link, "camera_link");
  // Chain from tip up to base.
  std::vector<int> chain;
  for (int l = arm_tip_link_; l != arm_base_link_;) {
    int j = links_[l].parent_joint;
    if (j < 0)
      throw Error("robot config for " + source + ": field \"arm\": link \"" + c.arm_tip_link +
                  "\" is not below link \"" + c.arm_base_link + "\"");
    chain.push_back(j);
    l = joints_[j].parent_link;
  }
  std::reverse(chain.begin(), chain.end());
  chain_joints_ = chain;
  for (int j : chain) {
    if (joints_[j].type == JointType::Fixed) continue;
    arm_joints_.push_back(j);
    arm_variables_.push_back(joints_[j].variable);
    arm_joint_names_.push_back(joints_[j].name);
    arm_continuous_.push_back(joints_[j].type == JointType::Continuous);
  }
  if (arm_joints_.empty())
    throw Error("robot config for " + source + ": field \"arm\": the chain " + c.arm_base_link + " -> " + c.arm_tip_link +
                " has no moving joint");
  // TCP: tcp parent link must be the tip or below it through fixed joints.
  X_tip_T_ = c.X_PT;
  for (int l = tcp_parent_link_; l != arm_tip_link_;) {
    int j = links_[l].parent_joint;
    if (j < 0 || joints_[j].type != JointType::Fixed)
      throw Error("robot config for " + source + ": field \"tcp.parent_link\": link \"" + c.tcp_parent_link +
                  "\" must be the arm tip \"" + c.arm_tip_link + "\" or fixed to it");
    X_tip_T_ = joints_[j].X_PJ * X_tip_T_;
    l = joints_[j].parent_link;
  }
}

void RobotModel::checkJointSettings(const std::string& source) {
  const RobotConfig& c = config_;
  if (!c.torso_joint.empty()) {
    int j = jointIndex(c.torso_joint);
    if (j < 0 || joints_[j].type == JointType::Fixed)
      throw Error("robot config for " + source + ": field \"torso_joint\": no moving joint named \"" + c.torso_joint + "\"");
    torso_variable_ = joints_[j].variable;
  }
  for (const auto& g : c.gripper_joints) {
    int j = jointIndex(g);
    if (j < 0 || joints_[j].type == JointType::Fixed)
      throw Error("robot config for " + source + ": field \"gripper.joints\": no moving joint named \"" + g + "\"");
    gripper_variables_.push_back(joints_[j].variable);
    if (c.gripper_open_position < joints_[j].lower - 1e-9 || c.gripper_open_position > joints_[j].upper + 1e-9)
      throw Error("robot config for " + source + ": field \"gripper.open_position\": " +
                  std::to_string(c.gripper_open_position) + " is outside the limits of joint \"" + g + "\"");
  }
  if (!c.home.empty() && static_cast<int>(c.home.size()) != armDof())
    throw Error("robot config for " + source + ": field \"home\": expected " + std::to_string(armDof()) +
                " values (one per arm joint), got " + std::to_string(c.home.size()));
  if (!c.ready.empty() && static_cast<int>(c.ready.size()) != armDof())
    throw Error("robot config for " + source + ": field \"ready\": expected " + std::to_string(armDof()) +
                " values (one per arm joint), got " + std::to_string(c.ready.size()));
  if (!c.home.empty()) {
    for (int i = 0; i < armDof(); ++i) {
      const JointInfo& j = joints_[arm_joints_[i]];
      if (j.type != JointType::Continuous && (c.home[i] < j.lower - 1e-9 || c.home[i] > j.upper + 1e-9))
        throw Error("robot config for " + source + ": field \"home\": value " + std::to_string(c.home[i]) +
                    " of joint \"" + j.name + "\" is outside [" + std::to_string(j.lower) + ", " +
                    std::to_string(j.upper) + "]");
    }
  }
}

void RobotModel::computeArmLinksAndReach() {
  // Arm links: every link below the first arm joint's child.
  const int first_child = joints_[arm_joints_[0]].child_link;
  std::vector<bool> below(links_.size(), false);
  below[first_child] = true;
  for (const int j : [&] {
         std::vector<int> order(joints_.size());
         for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
         return order;
       }()) {
    if (below[joints_[j].parent_link]) below[joints_[j].child_link] = true;
  }
  for (size_t l = 0; l < links_.size(); ++l) {
    links_[l].in_arm = below[l];
    if (below[l]) arm_links_.push_back(static_cast<int>(l));
  }
  // Reach bounds: for arm joint i, sum of offsets to each downstream link + primitive radius.
  arm_joint_reach_.assign(arm_joints_.size(), 0.0);
  arm_joint_tcp_distance_.assign(arm_joints_.size(), 0.0);
  for (size_t i = 0; i < arm_joints_.size(); ++i) {
    const int j0 = arm_joints_[i];
    if (joints_[j0].type == JointType::Prismatic) {
      arm_joint_reach_[i] = 1.0;  // displacement = |dq|
      arm_joint_tcp_distance_[i] = 1.0;
      continue;
    }
    // distance along the tree from joint j0's origin to each link frame below it
    std::vector<double> dist(links_.size(), -1.0);
    dist[joints_[j0].child_link] = 0.0;
    for (size_t j = 0; j < joints_.size(); ++j) {
      const JointInfo& jj = joints_[j];
      if (dist[jj.parent_link] >= 0.0 && static_cast<int>(j) != j0) {
        // prismatic finger joints: add their travel
        double travel = jj.type == JointType::Prismatic ? std::max(std::abs(jj.lower), std::abs(jj.upper)) : 0.0;
        dist[jj.child_link] = dist[jj.parent_link] + jj.X_PJ.translation().norm() + travel;
      }
    }
    double reach = 0.0;
    for (size_t l = 0; l < links_.size(); ++l) {
      if (dist[l] < 0.0) continue;
      for (const auto& p : links_[l].collision) {
        double r = p.type == PrimitiveType::Box ? 0.5 * p.size_m.norm()
                   : p.type == PrimitiveType::Sphere ? p.radius_m
                                                     : std::hypot(p.radius_m, 0.5 * p.length_m);
        reach = std::max(reach, dist[l] + p.X_LG.translation().norm() + r);
      }
    }
    arm_joint_reach_[i] = reach;
    double d_tip = dist[arm_tip_link_] >= 0.0 ? dist[arm_tip_link_] : 0.0;
    arm_joint_tcp_distance_[i] = d_tip + X_tip_T_.translation().norm();
  }
  // Topological order is the joint order already (BFS).
  topo_joints_.resize(joints_.size());
  for (size_t i = 0; i < joints_.size(); ++i) topo_joints_[i] = static_cast<int>(i);
}

void RobotModel::buildSelfCollisionMatrix(const std::string& source) {
  const RobotConfig& c = config_;
  // Self-collision matrix.
  disabled_.assign(links_.size() * links_.size(), 0);
  auto disable = [&](int a, int b) {
    disabled_[a * links_.size() + b] = 1;
    disabled_[b * links_.size() + a] = 1;
  };
  for (size_t a = 0; a < links_.size(); ++a) {
    disable(static_cast<int>(a), static_cast<int>(a));
    for (size_t b = 0; b < links_.size(); ++b) {
      if (!links_[a].in_arm && !links_[b].in_arm) disable(static_cast<int>(a), static_cast<int>(b));
      if (links_[a].collision.empty() || links_[b].collision.empty()) disable(static_cast<int>(a), static_cast<int>(b));
    }
  }
  // Tree distance <= 2 (through joints).
  for (size_t a = 0; a < links_.size(); ++a) {
    int p1 = links_[a].parent_joint >= 0 ? joints_[links_[a].parent_joint].parent_link : -1;
    if (p1 >= 0) {
      disable(static_cast<int>(a), p1);
      int p2 = links_[p1].parent_joint >= 0 ? joints_[links_[p1].parent_joint].parent_link : -1;
      if (p2 >= 0) disable(static_cast<int>(a), p2);
      for (size_t b = 0; b < links_.size(); ++b)  // siblings
        if (b != a && links_[b].parent_joint >= 0 && joints_[links_[b].parent_joint].parent_link == p1)
          disable(static_cast<int>(a), static_cast<int>(b));
    }
  }
  for (const auto& [a, b] : c.disable_collisions) {
    int ia = linkIndex(a), ib = linkIndex(b);
    if (ia < 0 || ib < 0)
      throw Error("robot config for " + source + ": field \"disable_collisions\": no link named \"" + (ia < 0 ? a : b) + "\"");
    disable(ia, ib);
  }
  // Pairs touching at the default pose (home) are always touching: disable them.
  std::vector<Pose> X;
  linkPoses(Pose::Identity(), defaultVariables(), X);
  for (const auto& [a, b] : detail::touchingLinkPairs(*this, X)) disable(a, b);
}

int RobotModel::linkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}
int RobotModel::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd RobotModel::defaultVariables() const {
  Eigen::VectorXd v(variableCount());
  for (int i = 0; i < variableCount(); ++i) {
    const JointInfo& j = joints_[variable_joints_[i]];
    v[i] = std::clamp(0.0, j.lower, j.upper);
  }
  for (int g : gripper_variables_) v[g] = config_.gripper_open_position;
  JointVector h = home();
  for (int i = 0; i < armDof(); ++i) v[arm_variables_[i]] = h[i];
  return v;
}

JointVector RobotModel::armLower() const {
  JointVector v(armDof());
  for (int i = 0; i < armDof(); ++i) v[i] = joints_[arm_joints_[i]].lower;
  return v;
}
JointVector RobotModel::armUpper() const {
  JointVector v(armDof());
  for (int i = 0; i < armDof(); ++i) v[i] = joints_[arm_joints_[i]].upper;
  return v;
}
JointVector RobotModel::home() const {
  JointVector v(armDof());
  for (int i = 0; i < armDof(); ++i) {
    const JointInfo& j = joints_[arm_joints_[i]];
    v[i] = config_.home.empty() ? 0.5 * (j.lower + j.upper) : config_.home[i];
  }
  return v;
}
JointVector RobotModel::clampToLimits(const JointVector& q) const {
  JointVector out = q;
  for (int i = 0; i < armDof(); ++i) {
    if (arm_continuous_[i]) out[i] = wrapAngle(out[i]);
    else out[i] = std::clamp(out[i], joints_[arm_joints_[i]].lower, joints_[arm_joints_[i]].upper);
  }
  return out;
}
bool RobotModel::withinLimits(const JointVector& q) const {
  if (q.size() != armDof()) return false;
  for (int i = 0; i < armDof(); ++i) {
    if (arm_continuous_[i]) continue;
    if (q[i] < joints_[arm_joints_[i]].lower - 1e-9 || q[i] > joints_[arm_joints_[i]].upper + 1e-9) return false;
  }
  return true;
}

Pose RobotModel::baseToWorld(const Pose2D& base, double floor_z_m) {
  return poseFromXYZYaw(base.x, base.y, floor_z_m, base.yaw);
}

namespace {
inline Pose jointMotion(const JointInfo& j, double q) {
  Pose M = Pose::Identity();
  if (j.type == JointType::Prismatic) M.translation() = j.axis_J * q;
  else if (j.type != JointType::Fixed) M.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
  return M;
}
}  // namespace

void RobotModel::linkPoses(const Pose& X_WB, const Eigen::VectorXd& variables, std::vector<Pose>& X_WL) const {
  if (variables.size() != variableCount())
    throw Error("RobotModel::linkPoses: expected " + std::to_string(variableCount()) + " variables, got " +
                std::to_string(variables.size()));
  X_WL.resize(links_.size());
  X_WL[0] = X_WB;
  for (int ji : topo_joints_) {
    const JointInfo& j = joints_[ji];
    Pose X = X_WL[j.parent_link] * j.X_PJ;
    if (j.type != JointType::Fixed) X = X * jointMotion(j, variables[j.variable]);
    X_WL[j.child_link] = X;
  }
}

Eigen::VectorXd RobotModel::withArm(const Eigen::VectorXd& variables, const JointVector& q_arm) const {
  if (q_arm.size() != armDof())
    throw Error("arm joint vector: expected " + std::to_string(armDof()) + " values, got " + std::to_string(q_arm.size()));
  Eigen::VectorXd v = variables;
  for (int i = 0; i < armDof(); ++i) v[arm_variables_[i]] = q_arm[i];
  return v;
}
JointVector RobotModel::armOf(const Eigen::VectorXd& variables) const {
  JointVector q(armDof());
  for (int i = 0; i < armDof(); ++i) q[i] = variables[arm_variables_[i]];
  return q;
}

Pose RobotModel::tcpInArmBase(const JointVector& q) const {
  Pose X = Pose::Identity();
  int k = 0;
  for (int ji : chain_joints_) {
    const JointInfo& j = joints_[ji];
    X = X * j.X_PJ;
    if (j.type != JointType::Fixed) X = X * jointMotion(j, q[k++]);
  }
  return X * X_tip_T_;
}

Pose RobotModel::armBaseInRoot(const Eigen::VectorXd& variables) const {
  Pose X = Pose::Identity();
  for (int l = arm_base_link_; l != 0;) {
    const JointInfo& j = joints_[links_[l].parent_joint];
    Pose M = j.X_PJ;
    if (j.type != JointType::Fixed) M = M * jointMotion(j, variables[j.variable]);
    X = M * X;
    l = j.parent_link;
  }
  return X;
}

bool RobotModel::collisionDisabled(int a, int b) const { return disabled_[a * links_.size() + b] != 0; }

struct IkStarts::State {
  const RobotModel* robot = nullptr;
  Pose X_AT = Pose::Identity();
  JointVector q_seed;
  IkConfig config;
  std::mt19937_64 rng;
  std::vector<int> chain;  // joints from the arm base to the tip (incl. fixed)
  int count = 0;
  std::vector<std::optional<JointVector>> solved;  // per start asked so far
  // scratch of one start
  Eigen::MatrixXd J;
  std::vector<Vec3> axes, origins;
  std::vector<bool> prismatic;

  std::optional<JointVector> converge(JointVector q) {
    const int n = robot->armDof();
    const JointVector lo = robot->armLower(), hi = robot->armUpper();
    const auto& cont = robot->armContinuous();
    const auto& joints = robot->joints();
    const double lambda2 = config.damping * config.damping;
    for (int it = 0; it < config.max_iterations; ++it) {
      // FK with joint axes
      Pose X = Pose::Identity();
      int k = 0;
      for (int ji : chain) {
        const JointInfo& j = joints[ji];
        X = X * j.X_PJ;
        if (j.type != JointType::Fixed) {
          axes[k] = X.linear() * j.axis_J;
          origins[k] = X.translation();
          X = X * jointMotion(j, q[k]);
          ++k;
        }
      }
      X = X * robot->tcpInTip();
      Vec3 e_p = X_AT.translation() - X.translation();
      Eigen::AngleAxisd aa(X_AT.linear() * X.linear().transpose());
      Vec3 e_r = aa.axis() * aa.angle();
      if (e_p.norm() < config.position_tolerance_m && e_r.norm() < config.orientation_tolerance_rad) return q;
      // limit the step
      const double pn = e_p.norm(), rn = e_r.norm();
      if (it == 25 && (pn > 0.05 || rn > 0.5)) break;  // not converging from this start: restart
      if (pn > 0.1) e_p *= 0.1 / pn;
      if (rn > 0.4) e_r *= 0.4 / rn;
      for (int i = 0; i < n; ++i) {
        if (prismatic[i]) {
          J.block<3, 1>(0, i) = axes[i];
          J.block<3, 1>(3, i).setZero();
        } else {
          J.block<3, 1>(0, i) = axes[i].cross(X.translation() - origins[i]);
          J.block<3, 1>(3, i) = axes[i];
        }
      }
      Eigen::Matrix<double, 6, 1> e;
      e << e_p, e_r;
      Eigen::Matrix<double, 6, 6> A = J * J.transpose();
      A.diagonal().array() += lambda2;
      JointVector dq = J.transpose() * A.ldlt().solve(e);
      q += dq;
      for (int i = 0; i < n; ++i) q[i] = cont[i] ? wrapAngle(q[i]) : std::clamp(q[i], lo[i], hi[i]);
      if (dq.norm() < 1e-7) break;  // stuck (at a limit or a singularity)
    }
    return std::nullopt;
  }
};

IkStarts::IkStarts(const RobotModel& robot, const Pose& X_AT, const JointVector& q_seed, const IkConfig& config)
    : s_(std::make_unique<State>()) {
  const int n = robot.armDof();
  if (q_seed.size() != n)
    throw Error("solveIk: seed has " + std::to_string(q_seed.size()) + " values, the arm " + std::to_string(n));
  State& s = *s_;
  s.robot = &robot;
  s.X_AT = X_AT;
  s.q_seed = q_seed;
  s.config = config;
  s.rng.seed(config.seed);
  const auto& joints = robot.joints();
  int l = robot.armTipLink();
  while (l != robot.armBaseLink()) {
    const int j = robot.links()[l].parent_joint;
    s.chain.push_back(j);
    l = joints[j].parent_link;
  }
  std::reverse(s.chain.begin(), s.chain.end());
  s.J.resize(6, n);
  s.axes.resize(n);
  s.origins.resize(n);
  s.prismatic.resize(n);
  for (int i = 0; i < n; ++i) s.prismatic[i] = joints[robot.armJoints()[i]].type == JointType::Prismatic;
  // Out of reach of the whole chain: no start can help.
  Pose X0 = Pose::Identity();
  for (int ji : s.chain) {
    X0 = X0 * joints[ji].X_PJ;
    if (ji == robot.armJoints()[0]) break;
  }
  bool has_prismatic = false;
  for (int i = 0; i < n; ++i) has_prismatic = has_prismatic || s.prismatic[i];
  const bool out_of_reach =
      !has_prismatic && (X_AT.translation() - X0.translation()).norm() > robot.armJointTcpDistance()[0] + 1e-6;
  s.count = out_of_reach ? 0 : std::max(0, config.max_restarts + 1);
}

IkStarts::~IkStarts() = default;

int IkStarts::count() const { return s_->count; }

const JointVector* IkStarts::solution(int k) {
  State& s = *s_;
  if (k < 0 || k >= s.count) throw Error("IkStarts: start " + std::to_string(k) + " of " + std::to_string(s.count));
  const int n = s.robot->armDof();
  while (static_cast<int>(s.solved.size()) <= k) {
    const int attempt = static_cast<int>(s.solved.size());
    JointVector q(n);
    if (attempt == 0) {
      q = s.robot->clampToLimits(s.q_seed);
    } else {
      const JointVector lo = s.robot->armLower(), hi = s.robot->armUpper();
      for (int i = 0; i < n; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * uniform01(s.rng);
    }
    s.solved.push_back(s.converge(std::move(q)));
  }
  return s.solved[k] ? &*s.solved[k] : nullptr;
}

IkResult IkStarts::solve(const std::function<bool(const JointVector&)>& accept) {
  IkResult result;
  for (int k = 0; k < count(); ++k) {
    ++result.attempts;
    const JointVector* q = solution(k);
    if (!q) continue;
    if (!accept || accept(*q)) {
      result.status = IkStatus::Solved;
      result.q = *q;
      return result;
    }
    ++result.rejected_by_filter;
  }
  return result;
}

IkResult solveIk(const RobotModel& robot, const Pose& X_AT, const JointVector& q_seed, const IkConfig& config,
                 const std::function<bool(const JointVector&)>& accept) {
  IkStarts starts(robot, X_AT, q_seed, config);
  return starts.solve(accept);
}

}  // namespace octoclear::motion
