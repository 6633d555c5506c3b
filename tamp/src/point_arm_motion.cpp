#include "octoclear/tamp/point_arm_motion.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "octoclear/tamp/stacking.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {
namespace {

Pose baseFrame(const Pose2D& b) { return poseFromXYZYaw(b.x, b.y, 0.0, b.yaw); }

Pose tcpInBase(const std::vector<double>& q) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(q[0], q[1], q[2]);
  X.linear() = (Eigen::AngleAxisd(q[3], Vec3::UnitZ()) * Eigen::AngleAxisd(q[4], Vec3::UnitY()))
                   .toRotationMatrix();
  return X;
}

std::vector<double> lerp(const std::vector<double>& a, const std::vector<double>& b, double s) {
  std::vector<double> q(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    double d = b[i] - a[i];
    if (i >= 3) d = wrapAngle(d);
    q[i] = a[i] + s * d;
  }
  return q;
}

double qDistance(const std::vector<double>& a, const std::vector<double>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Steps of at most step_m along a segment of length_m. Throws octoclear::Error when the
/// segment is not finite or would take more than 10 million steps.
int stepsAlong(double length_m, double step_m) {
  const double n = std::ceil(length_m / step_m);
  if (!(n <= 1e7))
    throw Error("point arm: a path segment of " + std::to_string(length_m) + " m is too long to check in steps of " +
                std::to_string(step_m) + " m");
  return std::max(1, static_cast<int>(n));
}

double pathLength(const ArmTrajectory& t) {
  double L = 0.0;
  for (std::size_t i = 1; i < t.waypoints.size(); ++i) L += qDistance(t.waypoints[i - 1], t.waypoints[i]);
  return L;
}

}  // namespace

PointArmMotion::PointArmMotion(const world_model::Scene& scene, PointArmConfig config)
    : table_(scene.table), config_(config) {
  for (const auto& o : scene.objects) shapes_[o.id] = o.shape;
  // The walls reach 2 m above the floor, higher than the gripper ever goes: a footprint test.
  for (const auto& w : world_model::wallBoxes(scene.table)) {
    Footprint f;
    f.type = world_model::ShapeType::Box;
    f.centre_W = w.center_W.head<2>();
    f.half_x_m = 0.5 * w.size_m.x();
    f.half_y_m = 0.5 * w.size_m.y();
    walls_.push_back(f);
  }
}

const world_model::Shape& PointArmMotion::shapeOf(int id) const {
  auto it = shapes_.find(id);
  if (it == shapes_.end()) throw Error("PointArmMotion: unknown object id " + std::to_string(id));
  return it->second;
}

std::vector<double> PointArmMotion::readyConfiguration() const {
  return {config_.ready_forward_m, 0.0, config_.ready_z_m, 0.0, 0.0};
}

std::vector<GraspCandidate> PointArmMotion::grasps(const world_model::MovableObject& o,
                                                   GraspSet set) const {
  std::vector<GraspCandidate> out;
  const int n = std::max(1, config_.rotations);
  const double h = o.shape.height_m;
  if (set != GraspSet::Top) {
    for (int k = 0; k < n; ++k) {
      const double th = 2.0 * M_PI * k / n;
      GraspCandidate g;
      g.index = static_cast<int>(out.size());
      g.kind = "side";
      g.X_OG = Pose::Identity();
      g.X_OG.linear() = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
      // Approach along the TCP's x axis, towards the object's axis.
      const Vec3 a(std::cos(th), std::sin(th), 0.0);
      g.X_OG.translation() = -config_.side_tcp_axis_m * a + Vec3(0, 0, config_.side_tcp_height_m - 0.5 * h);
      out.push_back(g);
    }
  }
  if (set != GraspSet::Side) {
    for (int k = 0; k < n; ++k) {
      const double th = 2.0 * M_PI * k / n;
      GraspCandidate g;
      g.index = static_cast<int>(out.size());
      g.kind = "top";
      g.X_OG = Pose::Identity();
      g.X_OG.linear() = (Eigen::AngleAxisd(th, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()))
                            .toRotationMatrix();
      g.X_OG.translation() = Vec3(0, 0, 0.5 * h - config_.top_tcp_depth_m);
      out.push_back(g);
    }
  }
  return out;
}

Pose PointArmMotion::tcpPose(const Pose2D& base, const std::vector<double>& q) const {
  if (q.size() != 5) throw Error("PointArmMotion: a configuration has 5 values, got " + std::to_string(q.size()));
  return baseFrame(base) * tcpInBase(q);
}

std::vector<double> PointArmMotion::qFromTcp(const Pose2D& base, const Pose& X_WG) const {
  const Pose X_BG = baseFrame(base).inverse() * X_WG;
  const Eigen::Matrix3d R = X_BG.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const Vec3 p = X_BG.translation();
  return {p.x(), p.y(), p.z(), yaw, pitch};
}

bool PointArmMotion::inWorkspace(const Pose2D& base, const Vec3& p_W) const {
  const Vec2 d(p_W.x() - base.x, p_W.y() - base.y);
  const Vec2 fwd(std::cos(base.yaw), std::sin(base.yaw));
  return d.norm() <= config_.reach_m && d.dot(fwd) > 0.0;
}

std::vector<int> PointArmMotion::touched(const WorldState& state, const ArmTrajectory& t,
                                         int skip_id, bool skip_only_last, bool* wall) const {
  std::set<int> hit;
  if (wall) *wall = false;
  const std::size_t n = t.waypoints.size();
  if (n == 0) return {};
  const double r = config_.gripper_radius_m;
  std::optional<world_model::Shape> held;
  if (state.held_id) held = shapeOf(*state.held_id);
  auto checkAt = [&](const std::vector<double>& q, bool last_segment) {
    const Pose X_WG = tcpPose(state.base, q);
    const Vec3 p = X_WG.translation();
    std::optional<Footprint> held_fp;
    double held_lo = 0, held_hi = 0;
    if (held) {
      const Pose X_WH = X_WG * state.X_GO;
      held_fp = footprintOf(*held, X_WH);
      held_lo = X_WH.translation().z() - 0.5 * held->height_m;
      held_hi = X_WH.translation().z() + 0.5 * held->height_m;
    }
    if (wall)
      for (const Footprint& w : walls_)
        if (footprintContains(w, p.head<2>(), r) || (held_fp && footprintsOverlap(*held_fp, w, 0.0))) *wall = true;
    for (const auto& [id, X_WO] : state.X_WO) {
      if (state.held_id && id == *state.held_id) continue;
      if (id == skip_id && (!skip_only_last || last_segment)) continue;
      const auto& s = shapeOf(id);
      const double lo = X_WO.translation().z() - 0.5 * s.height_m;
      const double hi = X_WO.translation().z() + 0.5 * s.height_m;
      const Footprint f = footprintOf(s, X_WO);
      if (p.z() - r < hi && p.z() + r > lo && footprintContains(f, p.head<2>(), r)) hit.insert(id);
      if (held_fp && held_lo < hi - 1e-4 && held_hi > lo + 1e-4 && footprintsOverlap(*held_fp, f, 0.0))
        hit.insert(id);
    }
  };
  if (n == 1) checkAt(t.waypoints[0], true);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const bool last = (i + 2 == n);
    const double L = qDistance(t.waypoints[i], t.waypoints[i + 1]);
    const int steps = stepsAlong(L, config_.step_m);
    for (int k = (i == 0 ? 0 : 1); k <= steps; ++k)
      checkAt(lerp(t.waypoints[i], t.waypoints[i + 1], static_cast<double>(k) / steps), last);
  }
  return {hit.begin(), hit.end()};
}

std::string PointArmMotion::selfContact(const WorldState& state, const ArmTrajectory& t) const {
  const std::size_t n = t.waypoints.size();
  if (n == 0) return {};
  const double r = config_.gripper_radius_m;
  Footprint body;
  body.type = world_model::ShapeType::Cylinder;
  body.centre_W = Vec2(state.base.x, state.base.y);
  body.radius_m = config_.body_radius_m;
  std::optional<world_model::Shape> held;
  if (state.held_id) held = shapeOf(*state.held_id);
  std::string what;
  auto checkAt = [&](const std::vector<double>& q) {
    const Pose X_WG = tcpPose(state.base, q);
    const Vec3 p = X_WG.translation();
    if (p.z() - r < config_.body_top_z_m && footprintContains(body, p.head<2>(), r)) what = "the gripper";
    if (held) {
      const Pose X_WH = X_WG * state.X_GO;
      if (X_WH.translation().z() - 0.5 * held->height_m < config_.body_top_z_m &&
          footprintsOverlap(footprintOf(*held, X_WH), body, 0.0))
        what = "the held object " + std::to_string(*state.held_id);
    }
  };
  if (n == 1) checkAt(t.waypoints[0]);
  for (std::size_t i = 0; i + 1 < n && what.empty(); ++i) {
    const double L = qDistance(t.waypoints[i], t.waypoints[i + 1]);
    const int steps = stepsAlong(L, config_.step_m);
    for (int k = (i == 0 ? 0 : 1); k <= steps && what.empty(); ++k)
      checkAt(lerp(t.waypoints[i], t.waypoints[i + 1], static_cast<double>(k) / steps));
  }
  return what.empty() ? what : what + " and the robot's body column";
}

PathCheck PointArmMotion::checkArmPath(const WorldState& state, const ArmTrajectory& t) const {
  PathCheck c;
  bool wall = false;
  c.colliding_ids = touched(state, t, -1, false, &wall);
  if (wall) c.hits_static = c.hits_scene = true;
  for (const auto& q : t.waypoints) {
    const Vec3 p = tcpPose(state.base, q).translation();
    if (p.z() - config_.gripper_radius_m < -1e-9 && pointOnSupport(table_, p.head<2>(), -config_.gripper_radius_m))
      c.hits_static = c.hits_scene = true;
  }
  c.self_contact = selfContact(state, t);
  if (!c.self_contact.empty()) c.hits_static = c.hits_self = true;
  return c;
}

JointLimits PointArmMotion::jointLimits() const {
  JointLimits l;
  const double R = config_.reach_m;
  l.names = {"x", "y", "z", "yaw", "pitch"};
  l.lower = {-R, -R, config_.min_z_m, -M_PI, -0.5 * M_PI};
  l.upper = {R, R, config_.max_z_m, M_PI, 0.5 * M_PI};
  l.continuous = {false, false, false, true, false};
  return l;
}

MotionResult PointArmMotion::reach(const WorldState& state, int object_id,
                                   const std::vector<GraspCandidate>& grasps, const MotionQuery& query) {
  ++calls_;
  MotionResult best;
  best.status = MotionStatus::Unreachable;
  best.message = "no grasp of object " + std::to_string(object_id) + " is within reach";
  auto it = state.X_WO.find(object_id);
  if (it == state.X_WO.end()) throw Error("PointArmMotion::reach: unknown object id " + std::to_string(object_id));
  const Pose& X_WO = it->second;
  const std::set<int> fixed(query.fixed_ids.begin(), query.fixed_ids.end());
  const std::vector<double> ready = readyConfiguration();
  double best_len = 1e300;
  std::size_t best_n = static_cast<std::size_t>(-1);
  std::set<int> in_way;  // objects that must stay on the paths of grasps within reach
  for (const auto& g : grasps) {
    const Pose X_WG = X_WO * g.X_OG;
    const Vec3 a = X_WG.linear().col(0);
    const Pose X_WP = Eigen::Translation3d(-config_.approach_m * a) * X_WG;
    if (!inWorkspace(state.base, X_WG.translation()) || !inWorkspace(state.base, X_WP.translation())) continue;
    ArmTrajectory t;
    t.waypoints.push_back(ready);
    if (g.kind == "top") {
      std::vector<double> up = ready;
      up[2] = config_.travel_z_m;
      t.waypoints.push_back(up);
      std::vector<double> above = qFromTcp(state.base, X_WP);
      above[2] = std::max(above[2], config_.travel_z_m);
      t.waypoints.push_back(above);
    }
    t.waypoints.push_back(qFromTcp(state.base, X_WP));
    t.waypoints.push_back(qFromTcp(state.base, X_WG));
    t.contact_begin = static_cast<int>(t.waypoints.size()) - 2;
    t.contact_end = static_cast<int>(t.waypoints.size()) - 1;
    WorldState s = state;
    s.held_id.reset();
    bool wall = false;
    const std::vector<int> hits = touched(s, t, object_id, true, &wall);
    bool ok = !wall;  // a path into a wall is no path
    std::vector<int> blockers;
    for (int id : hits) {
      if (id == object_id || fixed.count(id)) ok = false;
      else blockers.push_back(id);
      if (fixed.count(id)) in_way.insert(id);
    }
    if (!ok) continue;
    const double len = pathLength(t);
    if (blockers.size() < best_n || (blockers.size() == best_n && len < best_len - 1e-12)) {
      best_n = blockers.size();
      best_len = len;
      best.status = blockers.empty() ? MotionStatus::Ok : MotionStatus::Blocked;
      best.blockers = blockers;
      best.trajectory = t;
      best.grasp_index = g.index;
      best.X_OG = g.X_OG;
      best.message.clear();
    }
  }
  if (best.status == MotionStatus::Unreachable && !in_way.empty()) {
    best.message = "every path to object " + std::to_string(object_id) + " within reach passes objects that must stay";
    best.fixed_in_way.assign(in_way.begin(), in_way.end());
  }
  addRestingBlockers(best, object_id, objectsRestingOn(object_id, shapes_, state.X_WO, state.held_id.value_or(-1)),
                     query.fixed_ids);
  return best;
}

MotionResult PointArmMotion::place(const WorldState& state, const Pose& X_WO_goal, const MotionQuery&) {
  ++calls_;
  MotionResult r;
  if (!state.held_id) throw Error("PointArmMotion::place: the gripper holds nothing");
  const Pose X_WG = X_WO_goal * state.X_GO.inverse();
  r.X_WO_placed = X_WO_goal;
  if (!inWorkspace(state.base, X_WG.translation())) {
    r.status = MotionStatus::Unreachable;
    r.message = "the put-down pose is out of reach from this base pose";
    return r;
  }
  const std::vector<double> q0 = state.arm_q;
  std::vector<double> lift = q0;
  lift[2] = config_.travel_z_m;
  std::vector<double> goal = qFromTcp(state.base, X_WG);
  std::vector<double> above = goal;
  above[2] = std::max(goal[2], config_.travel_z_m);
  r.trajectory.waypoints = {q0, lift, above, goal};
  // Retreat with the gripper empty: back off along the approach axis, up, over to ready.
  const Vec3 a = X_WG.linear().col(0);
  const Pose X_WB = Eigen::Translation3d(-config_.approach_m * a) * X_WG;
  std::vector<double> back = qFromTcp(state.base, X_WB);
  std::vector<double> back_up = back;
  back_up[2] = std::max(back[2], config_.travel_z_m);
  const std::vector<double> ready = readyConfiguration();
  std::vector<double> ready_up = ready;
  ready_up[2] = config_.travel_z_m;
  r.retreat.waypoints = {goal, back, back_up, ready_up, ready};
  r.retreat.contact_begin = 0;
  r.retreat.contact_end = 1;
  std::set<int> hit;
  bool wall[3] = {false, false, false};
  for (int id : touched(state, r.trajectory, -1, false, &wall[0])) hit.insert(id);
  WorldState after = state;
  after.X_WO[*state.held_id] = X_WO_goal;
  after.held_id.reset();
  ArmTrajectory first{{goal, back}}, rest{{back, back_up, ready_up, ready}};
  for (int id : touched(after, first, *state.held_id, false, &wall[1])) hit.insert(id);
  for (int id : touched(after, rest, -1, false, &wall[2])) hit.insert(id);
  if (wall[0] || wall[1] || wall[2]) {
    r.status = MotionStatus::Unreachable;
    r.message = "the put-down path runs into a wall";
    return r;
  }
  r.blockers.assign(hit.begin(), hit.end());
  r.status = r.blockers.empty() ? MotionStatus::Ok : MotionStatus::Blocked;
  return r;
}

BaseMoveResult PointArmMotion::moveBase(const WorldState& state, const Pose2D& goal) {
  ++calls_;
  BaseMoveResult r;
  if (state.base == goal) {
    r.status = MotionStatus::Ok;
    return r;
  }
  // Straight, or around the table through one or two corners of a rectangle that keeps the
  // base clear of it; the shortest free route wins (a route through a wall is not free).
  const double hx = 0.5 * table_.length_m + config_.base_radius_m + 0.05;
  const double hy = 0.5 * table_.width_m + config_.base_radius_m + 0.05;
  const Pose2D corners[4] = {{hx, hy, 0}, {-hx, hy, 0}, {-hx, -hy, 0}, {hx, -hy, 0}};
  std::vector<std::vector<Pose2D>> routes{{state.base, goal}};
  for (int i = 0; i < 4; ++i) {
    routes.push_back({state.base, corners[i], goal});
    routes.push_back({state.base, corners[i], corners[(i + 1) % 4], goal});
    routes.push_back({state.base, corners[(i + 1) % 4], corners[i], goal});
  }
  double best = 1e300;
  for (auto& route : routes) {
    // Turn on the spot at the start, keep the heading, turn at the goal.
    std::vector<Pose2D> wp;
    for (std::size_t k = 0; k < route.size(); ++k) {
      Pose2D p = route[k];
      p.yaw = k + 1 == route.size() ? goal.yaw : state.base.yaw;
      wp.push_back(p);
    }
    BaseTrajectory t{wp};
    if (!checkBasePath(state, t).free()) continue;
    double L = 0.0;
    for (std::size_t k = 1; k < wp.size(); ++k) L += std::hypot(wp[k].x - wp[k - 1].x, wp[k].y - wp[k - 1].y);
    if (L < best - 1e-12) {
      best = L;
      r.trajectory = t;
    }
  }
  r.status = r.trajectory.empty() ? MotionStatus::Unreachable : MotionStatus::Ok;
  if (r.trajectory.empty()) r.message = "no route of the base around the table";
  return r;
}

PathCheck PointArmMotion::checkBasePath(const WorldState&, const BaseTrajectory& t) const {
  PathCheck c;
  Footprint table_fp;
  table_fp.type = world_model::ShapeType::Box;
  table_fp.half_x_m = 0.5 * table_.length_m;
  table_fp.half_y_m = 0.5 * table_.width_m;
  for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
    const Pose2D& a = t.waypoints[i];
    const Pose2D& b = i + 1 < t.waypoints.size() ? t.waypoints[i + 1] : a;
    const double L = std::hypot(b.x - a.x, b.y - a.y);
    const int steps = stepsAlong(L, config_.step_m);
    for (int k = 0; k <= steps; ++k) {
      const double s = static_cast<double>(k) / steps;
      const Vec2 p(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y));
      if (footprintContains(table_fp, p, config_.base_radius_m - 1e-9)) c.hits_static = true;
      for (const Footprint& w : walls_)
        if (footprintContains(w, p, config_.base_radius_m - 1e-9)) c.hits_static = true;
    }
  }
  return c;
}

void PointArmMotion::sweep(const Pose2D& base, const ArmTrajectory& t,
                           const std::optional<std::pair<world_model::Shape, Pose>>& held,
                           SweptRegion& region) const {
  const std::size_t n = t.waypoints.size();
  auto addAt = [&](const std::vector<double>& q) {
    const Pose X_WG = tcpPose(base, q);
    region.addDisc(X_WG.translation().head<2>(), config_.gripper_radius_m,
                   X_WG.translation().z() - config_.gripper_radius_m);
    if (held) {
      const Pose X_WH = X_WG * held->second;
      region.addFootprint(footprintOf(held->first, X_WH), X_WH.translation().z() - 0.5 * held->first.height_m);
    }
  };
  if (n == 1) addAt(t.waypoints[0]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double L = qDistance(t.waypoints[i], t.waypoints[i + 1]);
    const int steps = stepsAlong(L, (0.5 * region.resolutionM()));
    for (int k = 0; k <= steps; ++k)
      addAt(lerp(t.waypoints[i], t.waypoints[i + 1], static_cast<double>(k) / steps));
  }
}

}  // namespace octoclear::tamp
