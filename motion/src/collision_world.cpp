// CollisionWorld: robot links, table (and its walls), movable objects, held object and static map (FCL).
#include "octoclear/motion/collision_world.h"

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "fcl_util.h"
#include "octoclear/world_model/error.h"

namespace octoclear::motion {

using detail::Aabb;
using detail::Prim;

namespace {

/// An OctoMap as an FCL obstacle, with a coarse broad phase: the cells (kCell metres) that
/// hold an occupied leaf. A primitive whose AABB touches no such cell cannot collide, which
/// skips FCL's octree traversal (an OBB test per node) for most checks.
struct OctreeObstacle {
  static constexpr double kCell = 0.04;
  std::shared_ptr<fcl::OcTreed> fcl_tree;  // holds the octomap tree
  Aabb aabb;
  std::unordered_set<std::uint64_t> cells;

  static std::uint64_t cellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffull; };
    return (u(x) << 42) | (u(y) << 21) | u(z);
  }
  static std::int64_t cellOf(double v) { return static_cast<std::int64_t>(std::floor(v / kCell)); }

  /// Null when the tree has no occupied leaf.
  static std::optional<OctreeObstacle> make(std::shared_ptr<const octomap::OcTree> t, double occupancy_threshold) {
    if (!t) return std::nullopt;
    OctreeObstacle o;
    bool any = false;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (auto it = t->begin_leafs(), end = t->end_leafs(); it != end; ++it) {
      if (it->getOccupancy() <= occupancy_threshold) continue;
      any = true;
      const double h = 0.5 * it.getSize();
      const Vec3 c(it.getX(), it.getY(), it.getZ());
      lo = lo.cwiseMin(c - Vec3::Constant(h));
      hi = hi.cwiseMax(c + Vec3::Constant(h));
      for (std::int64_t x = cellOf(c.x() - h); x <= cellOf(c.x() + h); ++x)
        for (std::int64_t y = cellOf(c.y() - h); y <= cellOf(c.y() + h); ++y)
          for (std::int64_t z = cellOf(c.z() - h); z <= cellOf(c.z() + h); ++z) o.cells.insert(cellKey(x, y, z));
    }
    if (!any) return std::nullopt;
    o.aabb = {lo, hi};
    auto f = std::make_shared<fcl::OcTreed>(t);
    f->setOccupancyThres(occupancy_threshold);
    f->setFreeThres(std::min(occupancy_threshold, 0.5) * 0.999);
    o.fcl_tree = f;
    return o;
  }
  bool mayTouch(const Aabb& box) const {
    if (!box.overlaps(aabb)) return false;
    const Vec3 lo = box.lo.cwiseMax(aabb.lo), hi = box.hi.cwiseMin(aabb.hi);
    for (std::int64_t x = cellOf(lo.x()); x <= cellOf(hi.x()); ++x)
      for (std::int64_t y = cellOf(lo.y()); y <= cellOf(hi.y()); ++y)
        for (std::int64_t z = cellOf(lo.z()); z <= cellOf(hi.z()); ++z)
          if (cells.count(cellKey(x, y, z))) return true;
    return false;
  }
  bool collides(const Prim& p, const Pose& X, const Aabb& box) const {
    if (!mayTouch(box)) return false;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::Transform3d tp(X.matrix()), tm = fcl::Transform3d::Identity();
    return fcl::collide(p.geom.get(), tp, fcl_tree.get(), tm, req, res) > 0;
  }
};

struct ObjEntry {
  world_model::MovableObject object;
  Prim prim;
  Pose X_WG = Pose::Identity();  // geometry pose (FCL cylinders/boxes are centred)
  Aabb aabb;
  /// Space hidden behind the object where it was perceived (W, does not move with it):
  /// an obstacle reported as this object.
  std::optional<OctreeObstacle> shadow;
  bool touches(const Prim& p, const Pose& X, const Aabb& box) const {
    return (box.overlaps(aabb) && detail::collideGeom(p.geom.get(), X, prim.geom.get(), X_WG)) ||
           (shadow && shadow->collides(p, X, box));
  }
};

Prim primOfShape(const world_model::Shape& s, const std::string& what, double shrink_height = 0.0) {
  CollisionPrimitive p;
  if (s.type == world_model::ShapeType::Cylinder) {
    if (!(s.radius_m > 0.0 && s.height_m > 0.0))
      throw Error(what + ": cylinder radius_m and height_m must be positive");
    p.type = PrimitiveType::Cylinder;
    p.radius_m = s.radius_m;
    p.length_m = std::max(0.2 * s.height_m, s.height_m - 2.0 * shrink_height);
  } else {
    if (!(s.size_x_m > 0.0 && s.size_y_m > 0.0 && s.height_m > 0.0))
      throw Error(what + ": box size_x_m, size_y_m and height_m must be positive");
    p.type = PrimitiveType::Box;
    p.size_m = Vec3(s.size_x_m, s.size_y_m, std::max(0.2 * s.height_m, s.height_m - 2.0 * shrink_height));
  }
  return detail::makePrim(p, 0.0);
}

struct RobotPrim {
  int link = 0;
  Prim prim;
  Pose X_LG = Pose::Identity();
  bool arm = false;
  bool gripper = false;  // rigidly attached to the tip (palm, fingers): may touch the held object
};

}  // namespace

struct CollisionWorld::Impl {
  std::shared_ptr<const RobotModel> robot;
  world_model::Table table;
  CollisionConfig config;
  Pose2D base;
  Eigen::VectorXd variables;
  Pose X_WB = Pose::Identity();
  std::vector<Pose> X_WL_fixed;  // link poses with the arm at home (non-arm links valid)
  std::vector<RobotPrim> robot_prims;
  /// Per arm part i: the parts k it is checked against for self-collision (another link, the
  /// pair not disabled, arm-arm pairs once), found once when the robot is set.
  std::vector<std::vector<int>> self_pairs;
  std::vector<int> arm_joint_order;  // joints whose child is an arm link, in topo order
  /// Per entry of arm_joint_order: the index of its value in the arm's joint vector, or -1
  /// when the joint is not an arm joint (its value comes from `variables`).
  std::vector<int> arm_joint_slot;
  /// The robot parts on arm links (their poses follow q); the other parts' poses and boxes
  /// depend on the base and the variables only and are set by updateFixedPoses.
  std::vector<int> arm_prims;
  std::vector<ObjEntry> objects;     // sorted by id
  std::optional<HeldObject> held;
  Prim held_prim;
  std::shared_ptr<const octomap::OcTree> map;
  std::optional<OctreeObstacle> static_map;
  // The table and what stands with it: its slab, its body (legs/apron) from the floor to the
  // slab, and the walls at its walled edges. Reported as `table`.
  struct FixedBox {
    Prim prim;
    Pose X_W = Pose::Identity();
    Aabb aabb;
  };
  std::vector<FixedBox> table_boxes;
  // scratch
  mutable std::vector<Pose> X_WL;
  mutable std::vector<Pose> X_WG;
  mutable std::vector<Aabb> aabbs;
  mutable std::vector<const ObjEntry*> checked;  // scratch of run(): the objects not ignored
  mutable std::vector<int> ignore_sorted;        // scratch of run()
  mutable std::vector<const ObjEntry*> near_arm;  // scratch of run(): checked objects that may touch the arm

  void rebuildTable() {
    const double L = table.length_m, Wd = table.width_m, H = table.height_m, T = table.thickness_m;
    if (!(L > 0 && Wd > 0 && H > 0 && T > 0 && T < H))
      throw Error("table: length_m, width_m, height_m, thickness_m must be positive with thickness < height");
    table_boxes.clear();
    auto add = [&](const Vec3& size, const Vec3& center) {
      CollisionPrimitive box;
      box.type = PrimitiveType::Box;
      box.size_m = size;
      FixedBox f;
      f.prim = detail::makePrim(box, 0.0);
      f.X_W.translation() = center;
      f.aabb = detail::aabbOf(f.prim, f.X_W);
      table_boxes.push_back(std::move(f));
    };
    add(Vec3(L, Wd, T), Vec3(0, 0, -T / 2));  // the slab
    const double inset = 0.05;
    add(Vec3(std::max(0.01, L - 2 * inset), std::max(0.01, Wd - 2 * inset), H - T), Vec3(0, 0, -T - (H - T) / 2));
    for (const world_model::WallBox& w : world_model::wallBoxes(table)) add(w.size_m, w.center_W);
  }

  bool hitsTable(const Prim& p, const Pose& X, const Aabb& a) const {
    for (const FixedBox& f : table_boxes)
      if (a.overlaps(f.aabb) && detail::collideGeom(p.geom.get(), X, f.prim.geom.get(), f.X_W)) return true;
    return false;
  }

  void updateFixedPoses() {
    X_WB = RobotModel::baseToWorld(base, -table.height_m);
    robot->linkPoses(X_WB, variables, X_WL_fixed);
    // computePoses rewrites only the arm links and the arm parts: everything else is set here.
    X_WL = X_WL_fixed;
    X_WG.resize(robot_prims.size());
    aabbs.resize(robot_prims.size());
    for (size_t i = 0; i < robot_prims.size(); ++i) {
      X_WG[i] = X_WL[robot_prims[i].link] * robot_prims[i].X_LG;
      aabbs[i] = detail::aabbOf(robot_prims[i].prim, X_WG[i]);
    }
  }

  void computePoses(const JointVector& q) const {
    const RobotModel& r = *robot;
    if (q.size() != r.armDof())
      throw Error("arm joint vector: expected " + std::to_string(r.armDof()) + " values, got " +
                  std::to_string(q.size()));
    // X_WL holds the fixed poses of the links off the arm (updateFixedPoses); every arm link
    // is rewritten below, parents first.
    const auto& joints = r.joints();
    for (size_t n = 0; n < arm_joint_order.size(); ++n) {
      const JointInfo& j = joints[arm_joint_order[n]];
      Pose X = X_WL[j.parent_link] * j.X_PJ;
      if (j.type != JointType::Fixed) {
        const int slot = arm_joint_slot[n];
        const double v = slot >= 0 ? q[slot] : variables[j.variable];
        if (j.type == JointType::Prismatic) {
          Pose M = Pose::Identity();
          M.translation() = j.axis_J * v;
          X = X * M;
        } else {
          X.linear() = X.linear() * Eigen::AngleAxisd(v, j.axis_J).toRotationMatrix();
        }
      }
      X_WL[j.child_link] = X;
    }
    for (int i : arm_prims) {
      X_WG[i] = X_WL[robot_prims[i].link] * robot_prims[i].X_LG;
      aabbs[i] = detail::aabbOf(robot_prims[i].prim, X_WG[i]);
    }
  }

  Pose heldPose() const {
    const Pose X_WT = X_WL[robot->armTipLink()] * robot->tcpInTip();
    return X_WT * held->X_TO;
  }

  bool ignored(const CheckOptions& o, int id) const {
    return std::find(o.ignore_object_ids.begin(), o.ignore_object_ids.end(), id) != o.ignore_object_ids.end();
  }

  bool mapCollides(const Prim& p, const Pose& X, const Aabb& box) const {
    return static_map && static_map->collides(p, X, box);
  }

  /// The movable objects a check looks at (those o does not ignore), in id order; found once
  /// per check rather than per robot part (ignore lists hold most objects in a crowded scene).
  const std::vector<const ObjEntry*>& checkedObjects(const CheckOptions& o) const {
    checked.clear();
    if (!o.movable_objects) return checked;
    ignore_sorted.assign(o.ignore_object_ids.begin(), o.ignore_object_ids.end());
    std::sort(ignore_sorted.begin(), ignore_sorted.end());
    for (const ObjEntry& e : objects)
      if (!std::binary_search(ignore_sorted.begin(), ignore_sorted.end(), e.object.id)) checked.push_back(&e);
    return checked;
  }

  // Core check after computePoses(q). Returns true when anything collides.
  bool run(const CheckOptions& o, CollisionReport* rep) const {
    const bool first = o.first_only || rep == nullptr;
    const std::vector<const ObjEntry*>& objs = checkedObjects(o);
    // The objects whose box overlaps the box around every arm part, found once per check: an
    // object outside it overlaps no part's box, so no part touches it (a shadow is tested anyway).
    near_arm.clear();
    if (!objs.empty()) {
      Aabb arm_box;
      bool first_part = true;
      for (size_t i = 0; i < robot_prims.size(); ++i) {
        if (!robot_prims[i].arm) continue;
        arm_box.lo = first_part ? aabbs[i].lo : arm_box.lo.cwiseMin(aabbs[i].lo);
        arm_box.hi = first_part ? aabbs[i].hi : arm_box.hi.cwiseMax(aabbs[i].hi);
        first_part = false;
      }
      const bool bounded = !first_part && !arm_box.lo.hasNaN() && !arm_box.hi.hasNaN();
      for (const ObjEntry* e : objs)
        if (!bounded || e->shadow || arm_box.overlaps(e->aabb)) near_arm.push_back(e);
    }
    bool hit = false;
    auto record_obj = [&](int id) {
      if (rep && std::find(rep->object_ids.begin(), rep->object_ids.end(), id) == rep->object_ids.end())
        rep->object_ids.push_back(id);
    };
    for (size_t i = 0; i < robot_prims.size(); ++i) {
      const RobotPrim& rp = robot_prims[i];
      if (!rp.arm) continue;  // base, torso and head are placed by the caller; they never move here
      const Aabb& a = aabbs[i];
      if (o.table && !(rep && rep->table)) {
        if (hitsTable(rp.prim, X_WG[i], a)) {
          hit = true;
          if (rep) rep->table = true;
          if (first) return true;
        }
      }
      if (o.static_map && !(rep && rep->static_map) && mapCollides(rp.prim, X_WG[i], a)) {
        hit = true;
        if (rep) rep->static_map = true;
        if (first) return true;
      }
      if (o.self && !(rep && rep->self)) {
        for (int k : self_pairs[i]) {
          const RobotPrim& other = robot_prims[k];
          if (!a.overlaps(aabbs[k])) continue;
          if (detail::collideGeom(rp.prim.geom.get(), X_WG[i], other.prim.geom.get(), X_WG[k])) {
            hit = true;
            if (rep) {
              rep->self = true;
              rep->self_link_a = rp.link;
              rep->self_link_b = other.link;
            }
            if (first) return true;
            break;
          }
        }
      }
      for (const ObjEntry* e : near_arm) {
        if (rep && std::find(rep->object_ids.begin(), rep->object_ids.end(), e->object.id) != rep->object_ids.end())
          continue;
        if (e->touches(rp.prim, X_WG[i], a)) {
          hit = true;
          record_obj(e->object.id);
          if (first) return true;
        }
      }
    }
    if (held && o.held_object) {
      const Pose X = heldPose();
      const Aabb a = detail::aabbOf(held_prim, X);
      auto held_hit = [&]() {
        hit = true;
        if (rep) rep->held_object = true;
      };
      if (o.table && hitsTable(held_prim, X, a)) {
        held_hit();
        if (rep) rep->table = true;
        if (first) return true;
      }
      if (o.static_map && mapCollides(held_prim, X, a)) {
        held_hit();
        if (rep) rep->static_map = true;
        if (first) return true;
      }
      if (o.self) {
        for (size_t k = 0; k < robot_prims.size(); ++k) {
          if (robot_prims[k].gripper || !a.overlaps(aabbs[k])) continue;
          if (detail::collideGeom(held_prim.geom.get(), X, robot_prims[k].prim.geom.get(), X_WG[k])) {
            held_hit();
            if (rep && !rep->self) {
              rep->self = true;
              rep->self_link_a = -1;
              rep->self_link_b = robot_prims[k].link;
            }
            if (first) return true;
            break;
          }
        }
      }
      for (const ObjEntry* e : objs) {
        if (e->touches(held_prim, X, a)) {
          held_hit();
          record_obj(e->object.id);
          if (first) return true;
        }
      }
    }
    if (rep) std::sort(rep->object_ids.begin(), rep->object_ids.end());
    return hit;
  }

  ObjEntry makeEntry(const world_model::MovableObject& o) const {
    ObjEntry e;
    e.object = o;
    e.prim = primOfShape(o.shape, "object " + std::to_string(o.id));
    e.X_WG = o.X_WO;
    e.aabb = detail::aabbOf(e.prim, e.X_WG);
    return e;
  }
  std::vector<ObjEntry>::iterator find(int id) {
    auto it = std::lower_bound(objects.begin(), objects.end(), id,
                               [](const ObjEntry& e, int v) { return e.object.id < v; });
    return (it != objects.end() && it->object.id == id) ? it : objects.end();
  }
  std::vector<ObjEntry>::const_iterator find(int id) const {
    auto it = std::lower_bound(objects.begin(), objects.end(), id,
                               [](const ObjEntry& e, int v) { return e.object.id < v; });
    return (it != objects.end() && it->object.id == id) ? it : objects.end();
  }

  double stepBound(const JointVector& a, const JointVector& b) const {
    const RobotModel& r = *robot;
    const auto& reach = r.armJointReach();
    const auto& tcp = r.armJointTcpDistance();
    const auto& cont = r.armContinuous();
    double held_r = 0.0;
    if (held) held_r = held->X_TO.translation().norm() + held_prim_radius();
    double d = 0.0;
    for (int i = 0; i < r.armDof(); ++i) {
      double dq = std::abs(cont[i] ? wrapAngle(b[i] - a[i]) : b[i] - a[i]);
      double rr = reach[i];
      if (held) rr = std::max(rr, tcp[i] + held_r);
      d += rr * dq;
    }
    return d;
  }
  double held_prim_radius() const {
    if (held_prim.type == PrimitiveType::Box) return held_prim.half.norm();
    return std::hypot(held_prim.radius, held_prim.half_length);
  }
};

CollisionWorld::CollisionWorld(std::shared_ptr<const RobotModel> robot, const world_model::Table& table,
                               CollisionConfig config)
    : impl_(std::make_unique<Impl>()) {
  if (!robot) throw Error("CollisionWorld: robot model is null");
  Impl& m = *impl_;
  m.robot = std::move(robot);
  m.table = table;
  m.config = config;
  m.rebuildTable();
  m.variables = m.robot->defaultVariables();
  const auto& links = m.robot->links();
  std::vector<bool> gripper(links.size(), false);
  gripper[m.robot->armTipLink()] = true;
  for (const auto& j : m.robot->joints())
    if (gripper[j.parent_link] && std::find(m.robot->armJoints().begin(), m.robot->armJoints().end(),
                                            &j - m.robot->joints().data()) == m.robot->armJoints().end())
      gripper[j.child_link] = true;
  for (size_t l = 0; l < links.size(); ++l)
    for (const auto& c : links[l].collision) {
      RobotPrim rp;
      rp.link = static_cast<int>(l);
      rp.prim = detail::makePrim(c, config.padding_m);
      rp.X_LG = c.X_LG;
      rp.arm = links[l].in_arm;
      rp.gripper = gripper[l];
      m.robot_prims.push_back(rp);
    }
  m.self_pairs.assign(m.robot_prims.size(), {});
  for (size_t i = 0; i < m.robot_prims.size(); ++i) {
    const RobotPrim& rp = m.robot_prims[i];
    if (!rp.arm) continue;
    for (size_t k = 0; k < m.robot_prims.size(); ++k) {
      const RobotPrim& other = m.robot_prims[k];
      if (other.link == rp.link || (other.arm && k < i)) continue;  // arm-arm pairs once
      if (m.robot->collisionDisabled(rp.link, other.link)) continue;
      m.self_pairs[i].push_back(static_cast<int>(k));
    }
  }
  for (size_t ji = 0; ji < m.robot->joints().size(); ++ji)
    if (links[m.robot->joints()[ji].child_link].in_arm) m.arm_joint_order.push_back(static_cast<int>(ji));
  const auto& arm_joints = m.robot->armJoints();
  for (int ji : m.arm_joint_order) {
    const auto it = std::find(arm_joints.begin(), arm_joints.end(), ji);
    m.arm_joint_slot.push_back(it != arm_joints.end() ? static_cast<int>(it - arm_joints.begin()) : -1);
  }
  for (size_t i = 0; i < m.robot_prims.size(); ++i)
    if (links[m.robot_prims[i].link].in_arm) m.arm_prims.push_back(static_cast<int>(i));
  m.updateFixedPoses();
}

CollisionWorld CollisionWorld::fromScene(std::shared_ptr<const RobotModel> robot, const world_model::Scene& scene,
                                         std::shared_ptr<const octomap::OcTree> static_map, CollisionConfig config) {
  CollisionWorld w(std::move(robot), scene.table, config);
  w.impl_->base = scene.robot.base;
  if (w.robot().torsoVariable() >= 0) w.setTorso(scene.robot.torso_lift_m);
  w.impl_->updateFixedPoses();
  w.setObjects(scene.objects);
  w.setStaticMap(std::move(static_map));
  return w;
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

CollisionWorld CollisionWorld::clone() const {
  CollisionWorld w;
  w.impl_ = std::make_unique<Impl>(*impl_);
  return w;
}

const RobotModel& CollisionWorld::robot() const { return *impl_->robot; }
std::shared_ptr<const RobotModel> CollisionWorld::robotPtr() const { return impl_->robot; }
const world_model::Table& CollisionWorld::table() const { return impl_->table; }
double CollisionWorld::floorZ() const { return -impl_->table.height_m; }

void CollisionWorld::setBase(const Pose2D& base) {
  impl_->base = base;
  impl_->updateFixedPoses();
}
const Pose2D& CollisionWorld::base() const { return impl_->base; }
void CollisionWorld::setTorso(double torso_m) {
  const int v = robot().torsoVariable();
  if (v < 0) return;
  const JointInfo& j = robot().joints()[robot().variableJoints()[v]];
  if (!(torso_m >= j.lower - 1e-9 && torso_m <= j.upper + 1e-9))
    throw Error("torso lift " + std::to_string(torso_m) + " m is outside [" + std::to_string(j.lower) + ", " +
                std::to_string(j.upper) + "] of joint \"" + j.name + "\"");
  impl_->variables[v] = torso_m;
  impl_->updateFixedPoses();
}
void CollisionWorld::setVariables(const Eigen::VectorXd& variables) {
  if (variables.size() != robot().variableCount())
    throw Error("CollisionWorld::setVariables: expected " + std::to_string(robot().variableCount()) + " values");
  impl_->variables = variables;
  impl_->updateFixedPoses();
}
const Eigen::VectorXd& CollisionWorld::variables() const { return impl_->variables; }
Pose CollisionWorld::armBaseInWorld() const { return impl_->X_WL_fixed[robot().armBaseLink()]; }
Pose CollisionWorld::tcpInWorld(const JointVector& q) const {
  return armBaseInWorld() * robot().tcpInArmBase(q);
}
std::vector<Pose> CollisionWorld::linkPosesWorld(const JointVector& q) const {
  impl_->computePoses(q);
  return impl_->X_WL;
}

void CollisionWorld::addObject(const world_model::MovableObject& object) {
  if (impl_->find(object.id) != impl_->objects.end() || (impl_->held && impl_->held->object.id == object.id))
    throw Error("CollisionWorld::addObject: object id " + std::to_string(object.id) + " exists already");
  ObjEntry e = impl_->makeEntry(object);
  auto it = std::lower_bound(impl_->objects.begin(), impl_->objects.end(), object.id,
                             [](const ObjEntry& x, int v) { return x.object.id < v; });
  impl_->objects.insert(it, std::move(e));
}
void CollisionWorld::moveObject(int id, const Pose& X_WO) {
  auto it = impl_->find(id);
  if (it == impl_->objects.end()) throw Error("CollisionWorld::moveObject: no object with id " + std::to_string(id));
  it->object.X_WO = X_WO;
  it->X_WG = X_WO;
  it->aabb = detail::aabbOf(it->prim, X_WO);
}
void CollisionWorld::removeObject(int id) {
  auto it = impl_->find(id);
  if (it == impl_->objects.end()) throw Error("CollisionWorld::removeObject: no object with id " + std::to_string(id));
  impl_->objects.erase(it);
}
void CollisionWorld::setObjects(const std::vector<world_model::MovableObject>& objects) {
  impl_->objects.clear();
  for (const auto& o : objects) addObject(o);
}
bool CollisionWorld::hasObject(int id) const { return impl_->find(id) != impl_->objects.end(); }
const world_model::MovableObject& CollisionWorld::object(int id) const {
  auto it = impl_->find(id);
  if (it == impl_->objects.end()) throw Error("CollisionWorld: no object with id " + std::to_string(id));
  return it->object;
}
std::vector<int> CollisionWorld::objectIds() const {
  std::vector<int> ids;
  for (const auto& e : impl_->objects) ids.push_back(e.object.id);
  return ids;
}

void CollisionWorld::attachObject(int id, const JointVector& q_grasp) {
  if (impl_->held) throw Error("CollisionWorld::attachObject: object " + std::to_string(impl_->held->object.id) + " is held already");
  const world_model::MovableObject o = object(id);
  HeldObject h;
  h.object = o;
  h.X_TO = tcpInWorld(q_grasp).inverse() * o.X_WO;
  removeObject(id);
  impl_->held = h;
  impl_->held_prim = primOfShape(o.shape, "held object " + std::to_string(id),
                                 impl_->config.held_object_vertical_tolerance_m);
}
void CollisionWorld::attachObject(const HeldObject& held) {
  if (impl_->held) throw Error("CollisionWorld::attachObject: object " + std::to_string(impl_->held->object.id) + " is held already");
  if (hasObject(held.object.id)) removeObject(held.object.id);
  impl_->held_prim = primOfShape(held.object.shape, "held object " + std::to_string(held.object.id),
                                 impl_->config.held_object_vertical_tolerance_m);
  impl_->held = held;
}
void CollisionWorld::detachObject(const JointVector& q, std::optional<Pose> X_WO) {
  if (!impl_->held) throw Error("CollisionWorld::detachObject: nothing is held");
  world_model::MovableObject o = impl_->held->object;
  o.X_WO = X_WO ? *X_WO : tcpInWorld(q) * impl_->held->X_TO;
  impl_->held.reset();
  addObject(o);
}
const std::optional<HeldObject>& CollisionWorld::heldObject() const { return impl_->held; }

void CollisionWorld::setStaticMap(std::shared_ptr<const octomap::OcTree> map) {
  impl_->map = map;
  impl_->static_map = OctreeObstacle::make(map, impl_->config.map_occupancy_threshold);
}
bool CollisionWorld::hasStaticMap() const { return impl_->static_map.has_value(); }

void CollisionWorld::setObjectShadow(int id, std::shared_ptr<const octomap::OcTree> shadow) {
  auto it = impl_->find(id);
  if (it == impl_->objects.end()) throw Error("CollisionWorld::setObjectShadow: no object with id " + std::to_string(id));
  it->shadow = OctreeObstacle::make(std::move(shadow), impl_->config.map_occupancy_threshold);
}
bool CollisionWorld::hasObjectShadow(int id) const {
  auto it = impl_->find(id);
  return it != impl_->objects.end() && it->shadow.has_value();
}

bool CollisionWorld::isFree(const JointVector& q, const CheckOptions& options) const {
  impl_->computePoses(q);
  return !impl_->run(options, nullptr);
}
CollisionReport CollisionWorld::check(const JointVector& q, const CheckOptions& options) const {
  impl_->computePoses(q);
  CollisionReport rep;
  impl_->run(options, &rep);
  return rep;
}

int CollisionWorld::interpolationSteps(const JointVector& a, const JointVector& b, double max_step_m) const {
  if (!(max_step_m > 0.0)) throw Error("max_step_m must be > 0, got " + std::to_string(max_step_m));
  const double d = impl_->stepBound(a, b);
  return std::max(1, static_cast<int>(std::ceil(d / max_step_m)));
}

namespace {
JointVector interpolate(const RobotModel& r, const JointVector& a, const JointVector& b, double t) {
  JointVector q = a;
  for (int i = 0; i < r.armDof(); ++i) {
    double d = r.armContinuous()[i] ? wrapAngle(b[i] - a[i]) : b[i] - a[i];
    q[i] = a[i] + t * d;
    if (r.armContinuous()[i]) q[i] = wrapAngle(q[i]);
  }
  return q;
}
}  // namespace

std::vector<JointVector> CollisionWorld::densify(const std::vector<JointVector>& waypoints, double max_step_m) const {
  std::vector<JointVector> out;
  if (waypoints.empty()) return out;
  out.push_back(waypoints[0]);
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const int n = interpolationSteps(waypoints[i - 1], waypoints[i], max_step_m);
    for (int s = 1; s <= n; ++s) out.push_back(interpolate(robot(), waypoints[i - 1], waypoints[i], double(s) / n));
  }
  return out;
}

PathCheckReport CollisionWorld::checkPath(const std::vector<JointVector>& waypoints, const CheckOptions& options,
                                          double max_step_m) const {
  PathCheckReport rep;
  CheckOptions o = options;
  o.first_only = false;
  int index = 0;
  auto visit = [&](const JointVector& q) {
    impl_->computePoses(q);
    CollisionReport cr;
    impl_->run(o, &cr);
    ++rep.samples_checked;
    if (cr.any()) rep.free = false;
    if (cr.fixedObstacle() && !rep.fixed_obstacle) {
      rep.fixed_obstacle = true;
      rep.first_fixed_collision_index = index;
    }
    if (cr.self && !rep.self) {
      rep.self = true;
      rep.first_self_collision_index = index;
      rep.self_link_a = cr.self_link_a;
      rep.self_link_b = cr.self_link_b;
    }
    if (cr.table || cr.static_map) rep.table_or_map = true;
    for (int id : cr.object_ids)
      if (std::find(rep.object_ids.begin(), rep.object_ids.end(), id) == rep.object_ids.end()) rep.object_ids.push_back(id);
    ++index;
  };
  if (waypoints.empty()) return rep;
  visit(waypoints[0]);
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const int n = interpolationSteps(waypoints[i - 1], waypoints[i], max_step_m);
    for (int s = 1; s <= n; ++s) visit(interpolate(robot(), waypoints[i - 1], waypoints[i], double(s) / n));
  }
  std::sort(rep.object_ids.begin(), rep.object_ids.end());
  return rep;
}

bool CollisionWorld::baseFree(const Pose2D& base, const JointVector& q, const CheckOptions& options) const {
  Impl& m = *impl_;
  const Pose2D saved = m.base;
  m.base = base;
  m.updateFixedPoses();
  m.computePoses(q);
  bool hit = false;
  // whole robot (also base, torso and head) against table, map and (optionally) objects
  for (size_t i = 0; i < m.robot_prims.size() && !hit; ++i) {
    const auto& rp = m.robot_prims[i];
    const Aabb& a = m.aabbs[i];
    if (options.table && m.hitsTable(rp.prim, m.X_WG[i], a)) hit = true;
    if (!hit && options.static_map && m.mapCollides(rp.prim, m.X_WG[i], a)) hit = true;
    if (!hit && options.movable_objects)
      for (const auto& e : m.objects)
        if (!m.ignored(options, e.object.id) && e.touches(rp.prim, m.X_WG[i], a)) {
          hit = true;
          break;
        }
  }
  if (!hit && options.self) {
    CheckOptions self_only;
    self_only.table = self_only.static_map = self_only.movable_objects = false;
    self_only.held_object = false;
    hit = m.run(self_only, nullptr);
  }
  m.base = saved;
  m.updateFixedPoses();
  return !hit;
}

}  // namespace octoclear::motion
