// The validator's rules proven by mutated plans: validated plans from generated scenes (ngr
// and srivastava, the robot and the point arm) each mutated to break exactly one rule; the
// validator must reject every mutant naming the mutated step and the broken rule, and still
// accept every plan as planned. Prints the mutants per rule and the share caught.
#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>

#include "octoclear/motion/collision_world.h"
#include "octoclear/motion/robot_model.h"
#include "octoclear/tamp/clearance_planner.h"
#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/motion_adapter.h"
#include "octoclear/tamp/plan_io.h"
#include "octoclear/tamp/point_arm_motion.h"
#include "octoclear/tamp/validator.h"
#include "octoclear/world_model/scene_generator.h"
#include "octoclear_test_paths.h"

namespace octoclear::tamp {
namespace {

/// One validated plan and what the mutants need to edit it.
struct Source {
  std::string label;
  world_model::Scene scene;
  PlanResult plan;
  std::unique_ptr<MotionInterface> geometry;  ///< the validator's (fresh, never planned with)
  // The robot only: its model and a collision world for inverse kinematics.
  std::shared_ptr<const motion::RobotModel> robot;
  std::unique_ptr<motion::CollisionWorld> world;
  bool isRobot() const { return robot != nullptr; }
  /// The world before step index s (0-based).
  const WorldState& before(std::size_t s) const { return s == 0 ? plan.initial : plan.actions[s - 1].after; }
  /// The configuration that puts the TCP d_W further (W), orientation kept; nullopt when the
  /// arm cannot.
  std::optional<std::vector<double>> shiftTcp(const Pose2D& base, const std::vector<double>& q, const Vec3& d_W) const {
    if (!isRobot()) {
      // Point arm: the joints are the TCP in the base frame.
      const Vec3 d_B = Eigen::AngleAxisd(-base.yaw, Vec3::UnitZ()) * d_W;
      std::vector<double> out = q;
      out[0] += d_B.x();
      out[1] += d_B.y();
      out[2] += d_B.z();
      return out;
    }
    Pose X = geometry->tcpPose(base, q);
    X.translation() += d_W;
    world->setBase(base);
    const Pose X_AT = world->armBaseInWorld().inverse() * X;
    motion::JointVector seed(static_cast<Eigen::Index>(q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) seed[static_cast<Eigen::Index>(i)] = q[i];
    const motion::IkResult ik = motion::solveIk(*robot, X_AT, seed, motion::IkConfig{});
    if (ik.status != motion::IkStatus::Solved) return std::nullopt;
    std::vector<double> out(ik.q.data(), ik.q.data() + ik.q.size());
    if ((geometry->tcpPose(base, out).translation() - X.translation()).norm() > 1e-3) return std::nullopt;
    return out;
  }
};

/// A mutant: the plan, the step (1-based; 0 = the plan as a whole) and the rules of which the
/// validator must name one there.
struct Mutant {
  PlanResult plan;
  int step = 0;
  std::set<std::string> rules;
  std::string what;
  /// A skipped or repeated step shows where the sequence first breaks: there or one step later.
  bool or_next_step = false;
};

using Maker = std::function<void(const Source&, std::vector<Mutant>&)>;

/// Every arm trajectory of a plan: (action index, which one).
struct TrajRef {
  std::size_t action;
  bool retreat;
};
std::vector<TrajRef> trajectories(const PlanResult& p) {
  std::vector<TrajRef> out;
  for (std::size_t i = 0; i < p.actions.size(); ++i) {
    if (p.actions[i].arm_trajectory.waypoints.size() >= 3) out.push_back({i, false});
    if (p.actions[i].retreat_trajectory.waypoints.size() >= 3) out.push_back({i, true});
  }
  return out;
}
ArmTrajectory& trajOf(PlanResult& p, const TrajRef& r) {
  return r.retreat ? p.actions[r.action].retreat_trajectory : p.actions[r.action].arm_trajectory;
}
const ArmTrajectory& trajOf(const PlanResult& p, const TrajRef& r) {
  return r.retreat ? p.actions[r.action].retreat_trajectory : p.actions[r.action].arm_trajectory;
}
/// Index of a waypoint after which a new waypoint may be inserted without entering the
/// contact segment (none inside it), or -1.
int freeGap(const ArmTrajectory& t, int which) {
  std::vector<int> gaps;
  const int n = static_cast<int>(t.waypoints.size());
  for (int k = 0; k + 1 < n; ++k) {
    if (t.hasContact() && k + 1 > t.contact_begin && k < t.contact_end) continue;
    gaps.push_back(k);
  }
  if (gaps.empty()) return -1;
  return gaps[static_cast<std::size_t>(which) % gaps.size()];
}
const Pose2D& baseOf(const PlanAction& a, const WorldState& w) { return a.kind == ActionKind::MoveBase ? w.base : a.base; }
/// True when object `id` is picked at an action index > s.
bool pickedLater(const PlanResult& p, std::size_t s, int id) {
  for (std::size_t i = s + 1; i < p.actions.size(); ++i)
    if (p.actions[i].kind == ActionKind::PickUp && p.actions[i].object_id == id) return true;
  return false;
}
double innerRadius(const world_model::Shape& s) {
  return s.type == world_model::ShapeType::Cylinder ? s.radius_m : 0.5 * std::min(s.size_x_m, s.size_y_m);
}

// --- the rules, one maker each --------------------------------------------------------

void jointLimitMutants(const Source& src, std::vector<Mutant>& out) {
  const JointLimits l = src.geometry->jointLimits();
  int made = 0;
  for (const TrajRef& r : trajectories(src.plan)) {
    const ArmTrajectory& t = trajOf(src.plan, r);
    const int n = static_cast<int>(t.waypoints.size());
    for (std::size_t j = 0; j < l.names.size() && made < 6; ++j) {
      if (l.continuous[j]) continue;
      Mutant m{src.plan, static_cast<int>(r.action) + 1, {rule::kJointLimits}, ""};
      const int i = 1 + static_cast<int>((j + r.action) % static_cast<std::size_t>(n - 2));  // interior
      auto& q = trajOf(m.plan, r).waypoints[static_cast<std::size_t>(i)];
      const bool up = (j + r.action) % 2 == 0;
      q[j] = up ? l.upper[j] + 0.02 + 0.01 * static_cast<double>(made) : l.lower[j] - 0.02 - 0.01 * static_cast<double>(made);
      m.what = "joint " + l.names[j] + " past its limit at waypoint " + std::to_string(i);
      out.push_back(std::move(m));
      ++made;
      break;  // one joint per trajectory, the next trajectory takes the next joint
    }
  }
}

/// Configurations at which the arm (at `base`) touches object `id` in world `w` and nothing
/// of the robot itself: for the point arm the TCP at the object's centre, for the robot a
/// grasp configuration of the plan pushed on through its object.
std::vector<std::vector<double>> intoObject(const Source& src, const WorldState& w, const Pose2D& base,
                                            const std::vector<double>& near_q, int skip_id, int& id_out) {
  std::vector<std::vector<double>> out;
  if (!src.isRobot()) {
    for (const auto& [id, X] : w.X_WO) {
      if ((w.held_id && id == *w.held_id) || id == skip_id) continue;
      const Vec3 d = X.translation() - src.geometry->tcpPose(base, near_q).translation();
      if (d.head<2>().norm() > 0.6) continue;  // an object near the path
      out.push_back(*src.shiftTcp(base, near_q, d));
      id_out = id;
      return out;
    }
    return out;
  }
  for (const auto& a : src.plan.actions) {
    if (a.kind != ActionKind::PickUp || !a.arm_trajectory.hasContact() || a.object_id == skip_id) continue;
    if (std::hypot(a.base.x - base.x, a.base.y - base.y) > 1e-6) continue;
    const auto it = w.X_WO.find(a.object_id);
    if (it == w.X_WO.end() || (w.held_id && *w.held_id == a.object_id)) continue;
    const auto& wp = a.arm_trajectory.waypoints;
    const auto& qg = wp.back();
    const auto& qp = wp[static_cast<std::size_t>(a.arm_trajectory.contact_begin)];
    for (double s : {0.6, 1.0}) {
      std::vector<double> q = qg;
      for (std::size_t k = 0; k < q.size(); ++k) q[k] += s * (qg[k] - qp[k]);
      WorldState only = w;
      const PathCheck c = src.geometry->checkArmPath(only, ArmTrajectory{{q, q}});
      if (std::find(c.colliding_ids.begin(), c.colliding_ids.end(), a.object_id) == c.colliding_ids.end()) continue;
      if (!src.geometry->jointLimits().empty()) {
        bool within = true;
        const JointLimits l = src.geometry->jointLimits();
        for (std::size_t k = 0; k < q.size(); ++k)
          within &= l.continuous[k] || (q[k] >= l.lower[k] && q[k] <= l.upper[k]);
        if (!within) continue;
      }
      id_out = a.object_id;
      out.push_back(q);
      return out;
    }
  }
  // Else the TCP (its orientation kept) 5 cm beyond an object's centre along its approach
  // axis, by inverse kinematics: the palm inside the object.
  const Pose X0 = src.geometry->tcpPose(base, near_q);
  std::vector<std::pair<double, int>> by_distance;
  for (const auto& [id, X] : w.X_WO)
    if (!(w.held_id && id == *w.held_id) && id != skip_id)
      by_distance.push_back({(X.translation() - X0.translation()).norm(), id});
  std::sort(by_distance.begin(), by_distance.end());
  for (std::size_t k = 0; k < by_distance.size() && k < 4; ++k) {
    const int id = by_distance[k].second;
    const Vec3 goal = w.X_WO.at(id).translation() + 0.05 * X0.linear().col(0);
    const auto q = src.shiftTcp(base, near_q, goal - X0.translation());
    if (!q) continue;
    const PathCheck c = src.geometry->checkArmPath(w, ArmTrajectory{{*q, *q}});
    if (std::find(c.colliding_ids.begin(), c.colliding_ids.end(), id) == c.colliding_ids.end()) continue;
    id_out = id;
    out.push_back(*q);
    return out;
  }
  return out;
}

void collisionMutants(const Source& src, std::vector<Mutant>& out) {
  int made = 0;
  for (const TrajRef& r : trajectories(src.plan)) {
    if (made >= 6) break;
    const PlanAction& a = src.plan.actions[r.action];
    WorldState w = src.before(r.action);
    if (r.retreat) {  // the retreat starts after the put-down: the object stands there
      w.held_id.reset();
      w.X_WO[a.object_id] = a.X_WO_put;
    }
    const ArmTrajectory& t = trajOf(src.plan, r);
    const int k = freeGap(t, made);
    if (k < 0) continue;
    int id = -1;
    const int own = a.kind == ActionKind::PickUp || r.retreat ? a.object_id : -1;  // it may touch its own
    const auto qs = intoObject(src, w, baseOf(a, w), t.waypoints[static_cast<std::size_t>(k)], own, id);
    if (qs.empty()) continue;
    Mutant m{src.plan, static_cast<int>(r.action) + 1, {rule::kCollision}, ""};
    auto& wp = trajOf(m.plan, r).waypoints;
    ArmTrajectory& mt = trajOf(m.plan, r);
    wp.insert(wp.begin() + k + 1, qs.front());
    if (mt.hasContact() && mt.contact_begin > k) {
      ++mt.contact_begin;
      ++mt.contact_end;
    }
    m.what = "through object " + std::to_string(id) + " after waypoint " + std::to_string(k);
    out.push_back(std::move(m));
    ++made;
  }
}

/// Configurations in which the robot touches its own body.
std::vector<std::vector<double>> selfColliding(const Source& src, const WorldState& w, const Pose2D& base,
                                               const std::vector<double>& near_q) {
  std::vector<std::vector<double>> out;
  if (!src.isRobot()) {
    // The point arm: the TCP on the body column, 5 cm ahead of the base centre at 0.2 m.
    const Vec3 p = src.geometry->tcpPose(base, near_q).translation();
    const Vec3 target(base.x + 0.05 * std::cos(base.yaw), base.y + 0.05 * std::sin(base.yaw), 0.2);
    out.push_back(*src.shiftTcp(base, near_q, target - p));
    return out;
  }
  // The robot: the elbow folded back through the body, found among deterministic draws
  // within the limits, nearest to `near_q` first.
  const JointLimits l = src.geometry->jointLimits();
  std::mt19937 rng(7);
  WorldState empty = w;
  empty.X_WO.clear();
  empty.held_id.reset();
  for (int attempt = 0; attempt < 400 && out.empty(); ++attempt) {
    std::vector<double> q = near_q;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const double lo = l.continuous[k] ? -M_PI : l.lower[k], hi = l.continuous[k] ? M_PI : l.upper[k];
      if (k < 4 || attempt > 200) q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    const PathCheck c = src.geometry->checkArmPath(empty, ArmTrajectory{{q, q}});
    if (c.hits_self) out.push_back(q);
  }
  return out;
}

void selfCollisionMutants(const Source& src, std::vector<Mutant>& out) {
  int made = 0;
  for (const TrajRef& r : trajectories(src.plan)) {
    if (made >= 5) break;
    const PlanAction& a = src.plan.actions[r.action];
    const WorldState& w = src.before(r.action);
    const ArmTrajectory& t = trajOf(src.plan, r);
    const int k = freeGap(t, made);
    if (k < 0) continue;
    const auto qs = selfColliding(src, w, baseOf(a, w), t.waypoints[static_cast<std::size_t>(k)]);
    if (qs.empty()) continue;
    Mutant m{src.plan, static_cast<int>(r.action) + 1, {rule::kSelfCollision}, ""};
    ArmTrajectory& mt = trajOf(m.plan, r);
    mt.waypoints.insert(mt.waypoints.begin() + k + 1, qs.front());
    if (mt.hasContact() && mt.contact_begin > k) {
      ++mt.contact_begin;
      ++mt.contact_end;
    }
    m.what = "through the robot's body after waypoint " + std::to_string(k);
    out.push_back(std::move(m));
    ++made;
  }
}

void continuityMutants(const Source& src, std::vector<Mutant>& out) {
  const JointLimits l = src.geometry->jointLimits();
  int made = 0;
  for (std::size_t s = 1; s < src.plan.actions.size() && made < 6; ++s) {
    const PlanAction& a = src.plan.actions[s];
    Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kContinuity}, ""};
    PlanAction& ma = m.plan.actions[s];
    if (!a.arm_trajectory.empty()) {
      // The first waypoint jumps: one joint 0.05 (rad or m) away from where the last step ended.
      const std::size_t j = (s + static_cast<std::size_t>(made)) % a.arm_trajectory.waypoints.front().size();
      double& v = ma.arm_trajectory.waypoints.front()[j];
      const bool room_up = l.empty() || l.continuous[j] || v + 0.05 <= l.upper[j];
      v += room_up ? 0.05 : -0.05;
      m.what = "the arm trajectory starts 0.05 away in joint " + std::to_string(j);
    } else if (a.kind == ActionKind::MoveBase && !a.base_trajectory.empty()) {
      // The base move starts 5 cm beside the base.
      ma.base_from.x += 0.05;
      ma.base_trajectory.waypoints.front().x += 0.05;
      m.what = "the base move starts 5 cm away";
    } else {
      continue;
    }
    out.push_back(std::move(m));
    ++made;
  }
}

/// Moves the put-down at action s by d_W (the arm's end, the retreat's start, the declared
/// pose and every later state). False when the arm cannot, or the object is picked again.
bool movePutDown(const Source& src, PlanResult& p, std::size_t s, const Vec3& d_W) {
  PlanAction& a = p.actions[s];
  if (pickedLater(p, s, a.object_id)) return false;
  const auto q = src.shiftTcp(a.base, a.arm_trajectory.waypoints.back(), d_W);
  if (!q) return false;
  a.arm_trajectory.waypoints.back() = *q;
  if (!a.retreat_trajectory.empty()) a.retreat_trajectory.waypoints.front() = *q;
  else a.after.arm_q = *q;
  const Pose old = a.X_WO_put;
  a.X_WO_put.translation() += d_W;
  a.X_WG.translation() += d_W;
  for (std::size_t i = s; i < p.actions.size(); ++i) {
    auto it = p.actions[i].after.X_WO.find(a.object_id);
    if (it != p.actions[i].after.X_WO.end() && (it->second.translation() - old.translation()).norm() < 1e-9)
      it->second = a.X_WO_put;
  }
  return true;
}

void putDownMutants(const Source& src, std::vector<Mutant>& out) {
  int made = 0;
  const auto& table = src.scene.table;
  for (std::size_t s = 0; s < src.plan.actions.size(); ++s) {
    const PlanAction& a = src.plan.actions[s];
    if (a.kind == ActionKind::MoveBase || a.kind == ActionKind::PickUp) continue;
    const auto& shape = src.scene.findObject(a.object_id)->shape;
    const Vec3 c = a.X_WO_put.translation();
    // Floats 3 cm above the table.
    {
      Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kPutDown}, "floats 3 cm"};
      if (movePutDown(src, m.plan, s, Vec3(0, 0, 0.03))) out.push_back(std::move(m)), ++made;
    }
    // Overlaps its nearest neighbour.
    {
      int nid = -1;
      double best = 1e9;
      for (const auto& [id, X] : a.after.X_WO) {
        if (id == a.object_id) continue;
        const double d = (X.translation() - c).head<2>().norm();
        if (d < best) best = d, nid = id;
      }
      if (nid >= 0) {
        const Vec3 cn = a.after.X_WO.at(nid).translation();
        const Vec2 v = (c - cn).head<2>().normalized();
        const double want = 0.5 * (innerRadius(shape) + innerRadius(src.scene.findObject(nid)->shape));
        const Vec2 goal = cn.head<2>() + want * v;
        Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kPutDown}, "overlaps object " + std::to_string(nid)};
        if (movePutDown(src, m.plan, s, Vec3(goal.x() - c.x(), goal.y() - c.y(), 0))) out.push_back(std::move(m)), ++made;
      }
    }
    // Stands off the table: its centre on the nearest side edge.
    {
      const double hx = 0.5 * table.length_m - std::abs(c.x()), hy = 0.5 * table.width_m - std::abs(c.y());
      Vec3 d = hx < hy ? Vec3((c.x() >= 0 ? 1 : -1) * (hx + 0.01), 0, 0) : Vec3(0, (c.y() >= 0 ? 1 : -1) * (hy + 0.01), 0);
      Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kPutDown}, "off the table's edge"};
      if (movePutDown(src, m.plan, s, d)) out.push_back(std::move(m)), ++made;
    }
    if (made >= 6) break;
  }
}

void graspMutants(const Source& src, std::vector<Mutant>& out) {
  int made = 0;
  for (std::size_t s = 0; s < src.plan.actions.size() && made < 4; ++s) {
    const PlanAction& a = src.plan.actions[s];
    if (a.kind != ActionKind::PickUp) continue;
    const WorldState& w = src.before(s);
    const Pose& X_WO = w.X_WO.at(a.object_id);
    const auto& shape = src.scene.findObject(a.object_id)->shape;
    const Vec3 tcp = src.geometry->tcpPose(a.base, a.arm_trajectory.waypoints.back()).translation();
    const Vec3 y = a.X_WG.linear().col(1);
    for (const Vec3& d : {Vec3(0, 0, X_WO.translation().z() + 0.5 * shape.height_m + 0.03 - tcp.z()),
                          Vec3((innerRadius(shape) + 0.04) * y.x(), (innerRadius(shape) + 0.04) * y.y(), 0.0)}) {
      Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kGrasp}, "the grasp moved off the object"};
      PlanAction& ma = m.plan.actions[s];
      const auto q = src.shiftTcp(a.base, ma.arm_trajectory.waypoints.back(), d);
      if (!q) continue;
      ma.arm_trajectory.waypoints.back() = *q;
      ma.X_WG = src.geometry->tcpPose(a.base, *q);
      ma.X_OG = X_WO.inverse() * ma.X_WG;
      ma.after.arm_q = *q;
      ma.after.X_GO = ma.X_WG.inverse() * X_WO;
      out.push_back(std::move(m));
      ++made;
    }
  }
}

void sequenceMutants(const Source& src, std::vector<Mutant>& out) {
  const std::size_t n = src.plan.actions.size();
  const std::set<std::string> either{rule::kSequence, rule::kContinuity, rule::kState};
  int made = 0;
  for (std::size_t s = 0; s + 1 < n && made < 6; ++s) {
    const PlanAction& a = src.plan.actions[s];
    const bool trivial_base = a.kind == ActionKind::MoveBase && a.arm_trajectory.empty() && a.base_trajectory.empty();
    if (trivial_base) continue;  // skipping or repeating a move that goes nowhere changes nothing
    Mutant skip{src.plan, static_cast<int>(s) + 1, either, "step " + std::to_string(s + 1) + " skipped"};
    skip.plan.actions.erase(skip.plan.actions.begin() + static_cast<long>(s));
    skip.or_next_step = true;
    out.push_back(std::move(skip));
    Mutant dup{src.plan, static_cast<int>(s) + 2, either, "step " + std::to_string(s + 1) + " repeated"};
    dup.plan.actions.insert(dup.plan.actions.begin() + static_cast<long>(s) + 1, a);
    dup.or_next_step = true;
    out.push_back(std::move(dup));
    made += 2;
  }
}

void stateMutants(const Source& src, std::vector<Mutant>& out) {
  const std::size_t n = src.plan.actions.size();
  int made = 0;
  for (std::size_t s = n; s-- > 0 && made < 4;) {
    const WorldState& after = src.plan.actions[s].after;
    for (const auto& [id, X] : after.X_WO) {
      if (after.held_id && id == *after.held_id) continue;
      Mutant m{src.plan, static_cast<int>(s) + 1, {rule::kState}, "object " + std::to_string(id) + " claimed 3 cm away"};
      m.plan.actions[s].after.X_WO[id].translation().x() += 0.03;
      out.push_back(std::move(m));
      ++made;
      break;
    }
    Mutant b{src.plan, static_cast<int>(s) + 1, {rule::kState}, "the base claimed 10 cm away"};
    b.plan.actions[s].after.base.y += 0.10;
    out.push_back(std::move(b));
    ++made;
  }
}

void goalMutants(const Source& src, std::vector<Mutant>& out) {
  const auto& acts = src.plan.actions;
  if (!acts.empty() && acts.back().kind == ActionKind::PickUp && acts.back().object_id == src.plan.target_id) {
    Mutant m{src.plan, 0, {rule::kGoal}, "the target's pick dropped"};
    m.plan.actions.pop_back();
    out.push_back(std::move(m));
  }
  int made = 0;
  for (const auto& o : src.scene.objects) {
    if (o.id == src.plan.target_id || made >= 3) continue;
    Mutant m{src.plan, 0, {rule::kGoal}, "target claimed to be object " + std::to_string(o.id)};
    m.plan.target_id = o.id;
    out.push_back(std::move(m));
    ++made;
  }
}

// --- the plans --------------------------------------------------------------------------

std::unique_ptr<Source> planned(bool robot, Method method, int objects, std::uint64_t seed) {
  auto gc = world_model::generatorPreset("paper");
  gc.objects = objects;
  gc.seed = seed;
  auto src = std::make_unique<Source>();
  src->scene = world_model::generateScene(gc);
  src->label = std::string(robot ? "robot" : "point-arm") + "/" + toString(method) + "/" + std::to_string(objects) +
               "-objects/seed-" + std::to_string(seed);
  std::unique_ptr<MotionInterface> motion;
  RobotMotionConfig mc;
  if (robot) {
    mc.robot_urdf = octoclear::test::datasetsDir() / "robots" / src->scene.robot.urdf;
    motion = makeRobotMotion(src->scene, mc);
    src->geometry = makeRobotMotion(src->scene, mc);
    src->robot = motion::RobotModel::loadForUrdf(mc.robot_urdf);
    src->world = std::make_unique<motion::CollisionWorld>(motion::CollisionWorld::fromScene(src->robot, src->scene));
  } else {
    motion = std::make_unique<PointArmMotion>(src->scene);
    src->geometry = std::make_unique<PointArmMotion>(src->scene);
  }
  TampConfig cfg;
  cfg.method = method;
  cfg.seed = seed;
  auto tp = makeEmbeddedTaskPlanner();
  const PlanResult r = planClearance(src->scene, cfg, *motion, *tp);
  if (!r.success()) return nullptr;
  src->plan = planFromJson(planToJson(r, false));
  return src;
}

TEST(ValidatorMutation, EveryMutantIsRejectedNamingItsStepAndRule) {
  std::vector<std::unique_ptr<Source>> sources;
  std::set<std::string> scenes;
  for (Method method : {Method::Ngr, Method::Srivastava}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed)
      if (auto s = planned(false, method, 25, seed)) sources.push_back(std::move(s)), scenes.insert("pa" + std::to_string(seed));
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      if (auto s = planned(true, method, 15, seed)) sources.push_back(std::move(s)), scenes.insert("r" + std::to_string(seed));
  }
  ASSERT_GE(scenes.size(), 10u);

  const std::vector<std::pair<std::string, Maker>> makers{
      {"a waypoint past a joint limit", jointLimitMutants},
      {"a trajectory through another object", collisionMutants},
      {"a link through the robot's own body", selfCollisionMutants},
      {"a jump between consecutive steps", continuityMutants},
      {"a put-down overlapping, floating or off the table", putDownMutants},
      {"a grasp off the object", graspMutants},
      {"a skipped or repeated step", sequenceMutants},
      {"a wrong world state claimed", stateMutants},
      {"the goal not reached", goalMutants},
  };
  std::map<std::string, std::pair<int, int>> tally;        // rule -> (mutants, caught)
  std::map<std::string, std::pair<int, int>> robot_tally;  // the robot's share of them
  for (const auto& src : sources) {
    const ValidationReport plain = validatePlan(src->scene, src->plan, *src->geometry);
    EXPECT_TRUE(plain.valid) << src->label << ": the unmutated plan is rejected:\n" << plain.fullText();
    if (!plain.valid) continue;
    for (const auto& [name, make] : makers) {
      std::vector<Mutant> ms;
      make(*src, ms);
      for (const Mutant& m : ms) {
        const ValidationReport r = validatePlan(src->scene, m.plan, *src->geometry);
        bool named = false;
        for (const auto& rl : m.rules) named |= r.names(m.step, rl) || (m.or_next_step && r.names(m.step + 1, rl));
        ++tally[name].first;
        tally[name].second += !r.valid && named;
        if (src->isRobot()) ++robot_tally[name].first, robot_tally[name].second += !r.valid && named;
        EXPECT_TRUE(!r.valid && named) << src->label << ", " << name << " (" << m.what << ") at step " << m.step
                                       << ": " << (r.valid ? "accepted" : "rejected for other reasons:\n" + r.fullText());
      }
    }
  }
  std::printf("validator mutation test: %zu plans from %zu scenes\n", sources.size(), scenes.size());
  std::printf("%-52s %8s %8s %7s %14s\n", "rule broken", "mutants", "caught", "share", "robot mutants");
  for (const auto& [name, make] : makers) {
    const auto [n, c] = tally[name];
    std::printf("%-52s %8d %8d %6.1f%% %14d\n", name.c_str(), n, c, n ? 100.0 * c / n : 0.0, robot_tally[name].first);
    EXPECT_GE(n, 20) << name;
  }
}

}  // namespace
}  // namespace octoclear::tamp
