#include "octoclear/tamp/validator.h"

#include <cmath>
#include <sstream>

#include "octoclear/tamp/footprint.h"

namespace octoclear::tamp {

std::string ValidationReport::summary() const {
  if (valid) return "valid";
  std::ostringstream os;
  for (std::size_t i = 0; i < issues.size() && i < 5; ++i)
    os << (i ? "\n" : "") << (issues[i].step ? "step " + std::to_string(issues[i].step) + ": " : "")
       << issues[i].message;
  if (issues.size() > 5) os << "\n(" << issues.size() - 5 << " more)";
  return os.str();
}

namespace {

class Replay {
 public:
  Replay(const world_model::Scene& s, const PlanResult& p, const MotionInterface& g, const ValidatorConfig& c)
      : scene_(s), plan_(p), geo_(g), cfg_(c) {}

  ValidationReport run();

 private:
  void issue(int step, std::string m) { report_.issues.push_back({step, std::move(m)}); }
  bool closePose(const Pose& a, const Pose& b) const {
    if ((a.translation() - b.translation()).norm() > cfg_.position_tolerance_m) return false;
    const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
    return std::abs(d.angle()) <= cfg_.angle_tolerance_rad;
  }
  bool closeBase(const Pose2D& a, const Pose2D& b) const {
    return std::hypot(a.x - b.x, a.y - b.y) <= cfg_.position_tolerance_m &&
           std::abs(wrapAngle(a.yaw - b.yaw)) <= cfg_.angle_tolerance_rad;
  }
  bool closeQ(const std::vector<double>& a, const std::vector<double>& b) const {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-6) return false;
    return true;
  }
  std::string names(const std::vector<int>& ids) const {
    std::string s;
    for (int id : ids) s += (s.empty() ? "" : ", ") + std::string("object ") + std::to_string(id);
    return s;
  }
  void checkPath(int step, const char* what, const WorldState& w, const ArmTrajectory& t, int own_id) {
    if (t.waypoints.size() < 2) return;
    const auto& wp = t.waypoints;
    const int n = static_cast<int>(wp.size());
    std::vector<std::pair<ArmTrajectory, bool>> parts;  // (part, own object may be touched)
    if (own_id >= 0 && t.hasContact()) {
      // Contact with the own object is allowed only in a short approach at the end of a pick
      // or a short departure at the start of a retreat.
      const bool at_end = t.contact_end == n - 1, at_start = t.contact_begin == 0;
      if (t.contact_end >= n || !(at_end || at_start)) {
        issue(step, std::string(what) + ": the contact segment must end the pick or start the retreat");
        return;
      }
      const double d = (geo_.tcpPose(w.base, wp[t.contact_begin]).translation() -
                        geo_.tcpPose(w.base, wp[t.contact_end]).translation()).norm();
      if (d > cfg_.max_contact_travel_m)
        issue(step, std::string(what) + ": the gripper travels " + std::to_string(d) +
                        " m in contact with its object (at most " + std::to_string(cfg_.max_contact_travel_m) + ")");
    }
    if (own_id >= 0 && t.hasContact() && t.contact_end < n) {
      parts.push_back({ArmTrajectory{{wp.begin(), wp.begin() + t.contact_begin + 1}}, false});
      parts.push_back({ArmTrajectory{{wp.begin() + t.contact_begin, wp.begin() + t.contact_end + 1}}, true});
      parts.push_back({ArmTrajectory{{wp.begin() + t.contact_end, wp.end()}}, false});
    } else {
      parts.push_back({t, false});
    }
    WorldState without = w;
    if (own_id >= 0) without.X_WO.erase(own_id);
    for (const auto& [part, loose] : parts) {
      if (part.waypoints.size() < 2 && parts.size() > 1) continue;  // a shared endpoint only
      const PathCheck c = geo_.checkArmPath(loose ? without : w, part);
      if (!c.colliding_ids.empty()) issue(step, std::string(what) + " collides with " + names(c.colliding_ids));
      if (c.hits_static) issue(step, std::string(what) + " hits the table, a wall or the static map");
    }
  }
  void checkOnTable(int step, int id, const Pose& X, const WorldState& w) {
    const auto* o = scene_.findObject(id);
    const Vec3 z = X.linear().col(2);
    if (z.z() < std::cos(cfg_.angle_tolerance_rad)) issue(step, "object " + std::to_string(id) + " is not put down upright");
    const double bottom = X.translation().z() - 0.5 * o->shape.height_m;
    if (std::abs(bottom) > cfg_.table_height_tolerance_m)
      issue(step, "object " + std::to_string(id) + " is put down " + std::to_string(bottom) + " m from the table top");
    const Footprint f = footprintOf(o->shape, X);
    if (!footprintOnSupport(scene_.table, f, 0.0))
      issue(step, "object " + std::to_string(id) + " is put down off the table's support region");
    for (const auto& [oid, Xo] : w.X_WO) {
      if (oid == id) continue;
      if (footprintsOverlap(f, footprintOf(scene_.findObject(oid)->shape, Xo), cfg_.overlap_gap_m))
        issue(step, "object " + std::to_string(id) + " is put down overlapping object " + std::to_string(oid));
    }
  }

  const world_model::Scene& scene_;
  const PlanResult& plan_;
  const MotionInterface& geo_;
  const ValidatorConfig& cfg_;
  ValidationReport report_;
};

ValidationReport Replay::run() {
  WorldState w;
  w.base = scene_.robot.base;
  w.arm_q = geo_.readyConfiguration();
  for (const auto& o : scene_.objects) w.X_WO[o.id] = o.X_WO;
  if (!scene_.findObject(plan_.target_id)) issue(0, "the target " + std::to_string(plan_.target_id) + " is not in the scene");
  int step = 0;
  for (const auto& a : plan_.actions) {
    ++step;
    const std::size_t before = report_.issues.size();
    if (a.kind == ActionKind::MoveBase) {
      if (!closeBase(a.base_from, w.base)) issue(step, "the base move starts where the robot is not");
      if (!a.arm_trajectory.empty()) {
        // The arm moves first (e.g. back to ready, a held object lifted), the base standing.
        if (!closeQ(a.arm_trajectory.waypoints.front(), w.arm_q))
          issue(step, "the arm motion before the base move does not start where the arm is");
        checkPath(step, "the arm motion before the base move", w, a.arm_trajectory, -1);
        w.arm_q = a.arm_trajectory.waypoints.back();
      }
      if (a.base_trajectory.empty()) {
        if (!closeBase(a.base_from, a.base_to)) issue(step, "the base moves without a trajectory");
      } else {
        if (!closeBase(a.base_trajectory.waypoints.front(), w.base) ||
            !closeBase(a.base_trajectory.waypoints.back(), a.base_to))
          issue(step, "the base trajectory does not join its start and goal");
        const PathCheck c = geo_.checkBasePath(w, a.base_trajectory);
        if (!c.colliding_ids.empty()) issue(step, "the base path collides with " + names(c.colliding_ids));
        if (c.hits_static) issue(step, "the base path hits the table, a wall or the static map");
      }
      w.base = a.base_to;
    } else if (a.kind == ActionKind::PickUp) {
      const int id = a.object_id;
      if (!scene_.findObject(id) || !w.X_WO.count(id)) {
        issue(step, "pick of unknown object " + std::to_string(id));
        break;
      }
      if (w.held_id) issue(step, "pick while the gripper holds object " + std::to_string(*w.held_id));
      if (!closeBase(a.base, w.base)) issue(step, "the pick is planned from another base pose");
      if (a.arm_trajectory.waypoints.size() < 2) {
        issue(step, "the pick has no arm trajectory");
        break;
      }
      if (!closeQ(a.arm_trajectory.waypoints.front(), w.arm_q)) issue(step, "the arm trajectory does not start where the arm is");
      checkPath(step, "the pick's arm path", w, a.arm_trajectory, id);
      const Pose X_WG = geo_.tcpPose(w.base, a.arm_trajectory.waypoints.back());
      const Pose& X_WO = w.X_WO.at(id);
      if (!closePose(X_WO.inverse() * X_WG, a.X_OG))
        issue(step, "the arm ends away from the declared grasp of object " + std::to_string(id));
      if (!closePose(X_WG, a.X_WG)) issue(step, "the declared grasp pose is not where the arm ends");
      // The TCP must be on the object: within its footprint and its height.
      const auto& shape = scene_.findObject(id)->shape;
      const Vec3 p_O = X_WO.inverse() * X_WG.translation();
      if (std::abs(p_O.z()) > 0.5 * shape.height_m + cfg_.position_tolerance_m ||
          !footprintContains(footprintOf(shape, Pose::Identity()), p_O.head<2>(), cfg_.position_tolerance_m))
        issue(step, "the grasp of object " + std::to_string(id) + " is not on the object");
      w.arm_q = a.arm_trajectory.waypoints.back();
      w.held_id = id;
      w.X_GO = X_WG.inverse() * X_WO;
    } else {
      const int id = a.object_id;
      if (!w.held_id || *w.held_id != id) {
        issue(step, "put-down of object " + std::to_string(id) + " which the gripper does not hold");
        break;
      }
      if (!closeBase(a.base, w.base)) issue(step, "the put-down is planned from another base pose");
      if (a.arm_trajectory.waypoints.size() < 2) {
        issue(step, "the put-down has no arm trajectory");
        break;
      }
      if (!closeQ(a.arm_trajectory.waypoints.front(), w.arm_q)) issue(step, "the arm trajectory does not start where the arm is");
      checkPath(step, "the put-down's arm path (object held)", w, a.arm_trajectory, -1);
      const Pose X_WG = geo_.tcpPose(w.base, a.arm_trajectory.waypoints.back());
      const Pose X_WO_new = X_WG * w.X_GO;
      if (!closePose(X_WO_new, a.X_WO_put))
        issue(step, "object " + std::to_string(id) + " would not be where the plan puts it (the gripper leaves it elsewhere)");
      WorldState placed = w;
      placed.held_id.reset();
      placed.X_WO[id] = a.X_WO_put;
      checkOnTable(step, id, a.X_WO_put, placed);
      w = placed;
      w.X_GO = Pose::Identity();
      w.arm_q = a.arm_trajectory.waypoints.back();
      if (!a.retreat_trajectory.empty()) {
        if (!closeQ(a.retreat_trajectory.waypoints.front(), w.arm_q)) issue(step, "the retreat does not start at the put-down");
        checkPath(step, "the retreat", w, a.retreat_trajectory, id);
        w.arm_q = a.retreat_trajectory.waypoints.back();
      }
    }
    // The world the plan claims after this step.
    if (report_.issues.size() == before) {
      if (!closeBase(a.after.base, w.base)) issue(step, "state_after: the base is elsewhere");
      if (a.after.held_id != w.held_id) issue(step, "state_after: the gripper holds something else");
      if (a.after.X_WO.size() != w.X_WO.size()) issue(step, "state_after: wrong number of objects");
      for (const auto& [id, X] : w.X_WO) {
        auto it = a.after.X_WO.find(id);
        if (it == a.after.X_WO.end() || !closePose(it->second, X))
          issue(step, "state_after: object " + std::to_string(id) + " is not where the plan says");
      }
    }
  }
  if (cfg_.require_goal) {
    if (cfg_.goal_region) {
      const auto it = w.X_WO.find(plan_.target_id);
      const bool in = it != w.X_WO.end() && !w.held_id.has_value() &&
                      it->second.translation().x() >= cfg_.goal_region->min_W.x() &&
                      it->second.translation().x() <= cfg_.goal_region->max_W.x() &&
                      it->second.translation().y() >= cfg_.goal_region->min_W.y() &&
                      it->second.translation().y() <= cfg_.goal_region->max_W.y();
      if (!in) issue(0, "the goal is not reached: the target is not in the goal region at the end");
    } else if (!w.held_id || *w.held_id != plan_.target_id) {
      issue(0, "the goal is not reached: the target is not held at the end");
    }
  }
  report_.valid = report_.issues.empty();
  return report_;
}

}  // namespace

ValidationReport validatePlan(const world_model::Scene& scene, const PlanResult& plan,
                              const MotionInterface& geometry, const ValidatorConfig& config) {
  Replay r(scene, plan, geometry, config);
  return r.run();
}

}  // namespace octoclear::tamp
