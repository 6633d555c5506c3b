#include "octoclear/tamp/validator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "octoclear/tamp/footprint.h"
#include "octoclear/tamp/stacking.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {

namespace {

std::string line(const ValidationIssue& i) {
  std::string s = i.step ? "step " + std::to_string(i.step) + " " : std::string("plan ");
  return s + "[" + i.rule + "]: " + i.message;
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string ValidationReport::summary() const {
  if (valid) return "valid";
  std::ostringstream os;
  for (std::size_t i = 0; i < issues.size() && i < 5; ++i) os << (i ? "\n" : "") << line(issues[i]);
  if (issues.size() > 5) os << "\n(" << issues.size() - 5 << " more)";
  return os.str();
}

std::string ValidationReport::fullText() const {
  if (valid) return "valid";
  std::ostringstream os;
  for (std::size_t i = 0; i < issues.size(); ++i) os << (i ? "\n" : "") << line(issues[i]);
  return os.str();
}

bool ValidationReport::names(int step, const std::string& r) const {
  for (const auto& i : issues)
    if (i.step == step && i.rule == r) return true;
  return false;
}

namespace {

using plan_rules::ContactAt;

class Replay {
 public:
  Replay(const world_model::Scene& s, const PlanResult& p, const MotionInterface& g, const ValidatorConfig& c)
      : scene_(s), plan_(p), geo_(g), cfg_(c), tol_(c.tolerances()), limits_(g.jointLimits()) {}

  ValidationReport run();

 private:
  void issue(int step, const char* rule, std::string m) { report_.issues.push_back({step, std::move(m), rule}); }
  bool closePose(const Pose& a, const Pose& b) const { return plan_rules::closePose(a, b, tol_); }
  bool closeBase(const Pose2D& a, const Pose2D& b) const { return plan_rules::closeBase(a, b, tol_); }
  static std::string str(const Pose2D& p) {
    return "(" + num(p.x) + ", " + num(p.y) + ", yaw " + num(p.yaw) + ")";
  }
  std::string names(const std::vector<int>& ids) const {
    std::string s;
    for (int id : ids) s += (s.empty() ? "" : ", ") + std::string("object ") + std::to_string(id);
    return s;
  }
  /// False (with a format issue) when a configuration has the wrong number of values or a
  /// value that is not finite.
  bool wellFormed(int step, const char* what, const ArmTrajectory& t) {
    for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
      const auto& q = t.waypoints[i];
      bool finite = true;
      for (double v : q) finite = finite && std::isfinite(v);
      if (q.size() != dof_ || !finite) {
        issue(step, rule::kFormat,
              std::string(what) + ": waypoint " + std::to_string(i) + " has " + std::to_string(q.size()) +
                  (finite ? "" : " (not all finite)") + " values, the arm has " + std::to_string(dof_) + " joints");
        return false;
      }
    }
    return true;
  }
  /// The trajectory starts where the arm is: the same joints and the same TCP pose.
  void checkStart(int step, const char* what, const WorldState& w, const ArmTrajectory& t) {
    if (t.waypoints.empty()) return;
    const auto& q0 = t.waypoints.front();
    const bool joints = plan_rules::sameConfiguration(q0, w.arm_q);
    const Pose a = geo_.tcpPose(w.base, q0), b = geo_.tcpPose(w.base, w.arm_q);
    const bool tcp = closePose(a, b);
    if (joints && tcp) return;
    double dq = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < q0.size() && i < w.arm_q.size(); ++i)
      if (std::abs(q0[i] - w.arm_q[i]) > dq) {
        dq = std::abs(q0[i] - w.arm_q[i]);
        j = i;
      }
    const std::string jn = j < limits_.names.size() ? limits_.names[j] : std::to_string(j);
    issue(step, rule::kContinuity,
          std::string(what) + " does not start where the arm is: joint " + jn + " differs by " + num(dq) +
              ", the TCP by " + num((a.translation() - b.translation()).norm()) + " m");
  }
  /// False (with a joint-limits issue) when a waypoint lies outside the joint limits.
  bool checkLimits(int step, const char* what, const ArmTrajectory& t) {
    if (limits_.empty()) return true;
    for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
      const std::string m = plan_rules::jointLimitIssue(limits_, t.waypoints[i], tol_);
      if (!m.empty()) {
        issue(step, rule::kJointLimits, std::string(what) + ", waypoint " + std::to_string(i) + ": " + m);
        return false;  // the first one says enough
      }
    }
    return true;
  }
  void reportCheck(int step, const std::string& what, const PathCheck& c) {
    if (!c.colliding_ids.empty()) issue(step, rule::kCollision, what + " collides with " + names(c.colliding_ids));
    if (c.hits_self)
      issue(step, rule::kSelfCollision,
            what + " runs the robot into its own body" + (c.self_contact.empty() ? "" : " (" + c.self_contact + ")"));
    if (c.hits_scene || (c.hits_static && !c.hits_self))
      issue(step, rule::kStaticCollision, what + " hits the table, a wall or the static map");
  }
  /// Limits, contact and collisions of one arm trajectory in world `w`; `own_id` >= 0: the
  /// object the gripper may touch in the contact segment at `at`.
  /// A trajectory outside the joint limits is not stepped along: no arm can follow it, and a
  /// value far outside would make the check as long as the value is large.
  void checkPath(int step, const char* what, const WorldState& w, const ArmTrajectory& t, int own_id, ContactAt at) {
    if (!checkLimits(step, what, t)) return;
    if (t.waypoints.size() < 2) return;
    const auto& wp = t.waypoints;
    std::vector<std::pair<ArmTrajectory, bool>> parts;  // (part, own object may be touched)
    if (own_id >= 0 && t.hasContact()) {
      const std::string m = plan_rules::contactIssue(geo_, w.base, t, at, tol_);
      if (!m.empty()) {
        issue(step, rule::kContact, std::string(what) + ": " + m);
        parts.push_back({t, false});  // no contact allowed: the whole path against every object
      } else {
        parts.push_back({ArmTrajectory{{wp.begin(), wp.begin() + t.contact_begin + 1}}, false});
        parts.push_back({ArmTrajectory{{wp.begin() + t.contact_begin, wp.begin() + t.contact_end + 1}}, true});
        parts.push_back({ArmTrajectory{{wp.begin() + t.contact_end, wp.end()}}, false});
      }
    } else {
      parts.push_back({t, false});
    }
    WorldState without = w;
    if (own_id >= 0) without.X_WO.erase(own_id);
    PathCheck all;
    for (const auto& [part, loose] : parts) {
      if (part.waypoints.size() < 2 && parts.size() > 1) continue;  // a shared endpoint only
      const PathCheck c = geo_.checkArmPath(loose ? without : w, part);
      for (int id : c.colliding_ids)
        if (std::find(all.colliding_ids.begin(), all.colliding_ids.end(), id) == all.colliding_ids.end())
          all.colliding_ids.push_back(id);
      all.hits_static |= c.hits_static;
      all.hits_self |= c.hits_self;
      all.hits_scene |= c.hits_scene;
      if (all.self_contact.empty()) all.self_contact = c.self_contact;
    }
    std::sort(all.colliding_ids.begin(), all.colliding_ids.end());
    reportCheck(step, what, all);
  }
  void checkOnTable(int step, int id, const Pose& X, const WorldState& w) {
    const auto* o = scene_.findObject(id);
    const std::string obj = "object " + std::to_string(id);
    if (!plan_rules::upright(X, tol_))
      issue(step, rule::kPutDown, obj + " is not put down upright (tilted " +
                                      num(std::acos(std::min(1.0, X.linear().col(2).z()))) + " rad)");
    const double bottom = X.translation().z() - 0.5 * o->shape.height_m;
    if (std::abs(bottom) > cfg_.table_height_tolerance_m)
      issue(step, rule::kPutDown, obj + " is put down with its bottom " + num(bottom) + " m from the table top (at most " +
                                      num(cfg_.table_height_tolerance_m) + ")");
    const Footprint f = footprintOf(o->shape, X);
    if (!footprintOnSupport(scene_.table, f, 0.0))
      issue(step, rule::kPutDown, obj + " is put down off the table's support region, at (" + num(X.translation().x()) +
                                      ", " + num(X.translation().y()) + ")");
    for (const auto& [oid, Xo] : w.X_WO) {
      if (oid == id) continue;
      if (footprintsOverlap(f, footprintOf(scene_.findObject(oid)->shape, Xo), cfg_.overlap_gap_m))
        issue(step, rule::kPutDown, obj + " is put down overlapping object " + std::to_string(oid));
    }
  }
  void checkInitial() {
    const WorldState& s = plan_.initial;
    if (!closeBase(s.base, scene_.robot.base))
      issue(0, rule::kInitialState, "initial_state: the base " + str(s.base) + " is not the scene's " + str(scene_.robot.base));
    if (!s.arm_q.empty() && !plan_rules::sameConfiguration(s.arm_q, geo_.readyConfiguration()))
      issue(0, rule::kInitialState, "initial_state: the arm is not at its ready configuration");
    if (s.held_id) issue(0, rule::kInitialState, "initial_state: the gripper holds object " + std::to_string(*s.held_id));
    if (s.X_WO.size() != scene_.objects.size())
      issue(0, rule::kInitialState, "initial_state: " + std::to_string(s.X_WO.size()) + " objects, the scene has " +
                                        std::to_string(scene_.objects.size()));
    for (const auto& o : scene_.objects) {
      auto it = s.X_WO.find(o.id);
      if (it != s.X_WO.end() && !closePose(it->second, o.X_WO))
        issue(0, rule::kInitialState, "initial_state: object " + std::to_string(o.id) + " is not where the scene has it");
    }
  }
  /// False when a configuration lacks joints or is not finite (then no geometry is asked).
  bool wellFormedPlan();
  /// One step of each kind, checked against the replayed world `w`, which it advances;
  /// false when the step makes the rest of the plan meaningless (the replay stops).
  void replayMoveBase(int step, const PlanAction& a, WorldState& w);
  bool replayPickUp(int step, const PlanAction& a, WorldState& w);
  bool replayPutDown(int step, const PlanAction& a, WorldState& w);
  /// The world the plan claims after a step (state_after) against the replayed one.
  void checkClaimedState(int step, const PlanAction& a, const WorldState& w);
  void checkGoal(const WorldState& w);
  void replay();

  const world_model::Scene& scene_;
  const PlanResult& plan_;
  const MotionInterface& geo_;
  const ValidatorConfig& cfg_;
  const plan_rules::Tolerances tol_;
  const JointLimits limits_;
  std::size_t dof_ = 0;
  ValidationReport report_;
};

ValidationReport Replay::run() {
  dof_ = geo_.readyConfiguration().size();
  if (!limits_.empty() && limits_.names.size() != dof_)
    throw Error("validator: the motion level's joint limits name " + std::to_string(limits_.names.size()) +
                " joints, its arm has " + std::to_string(dof_));
  try {
    replay();
  } catch (const Error& e) {
    // A plan the motion level cannot even evaluate (e.g. a configuration it refuses).
    issue(0, rule::kFormat, std::string("the motion level refuses the plan: ") + e.what());
  }
  report_.valid = report_.issues.empty();
  return report_;
}

bool Replay::wellFormedPlan() {
  // Every configuration must have the arm's joints before any geometry is asked about it.
  int step = 0;
  bool formed = true;
  for (const auto& a : plan_.actions) {
    ++step;
    formed &= wellFormed(step, "the arm trajectory", a.arm_trajectory);
    formed &= wellFormed(step, "the retreat", a.retreat_trajectory);
    if (a.kind != ActionKind::MoveBase) formed &= wellFormed(step, "state_after.arm_q", ArmTrajectory{{a.after.arm_q}});
  }
  return formed;
}

void Replay::replayMoveBase(int step, const PlanAction& a, WorldState& w) {
  if (!closeBase(a.base_from, w.base))
    issue(step, rule::kContinuity, "the base move starts at " + str(a.base_from) + ", the robot is at " + str(w.base));
  if (!a.arm_trajectory.empty()) {
    // The arm moves first (e.g. back to ready, a held object lifted), the base standing.
    checkStart(step, "the arm motion before the base move", w, a.arm_trajectory);
    checkPath(step, "the arm motion before the base move", w, a.arm_trajectory, -1, ContactAt::End);
    w.arm_q = a.arm_trajectory.waypoints.back();
  }
  if (a.base_trajectory.empty()) {
    if (!closeBase(a.base_from, a.base_to))
      issue(step, rule::kSequence, "the base moves from " + str(a.base_from) + " to " + str(a.base_to) + " without a trajectory");
  } else {
    if (!closeBase(a.base_trajectory.waypoints.front(), w.base))
      issue(step, rule::kContinuity, "the base trajectory starts at " + str(a.base_trajectory.waypoints.front()) +
                                         ", the robot is at " + str(w.base));
    if (!closeBase(a.base_trajectory.waypoints.back(), a.base_to))
      issue(step, rule::kContinuity, "the base trajectory ends at " + str(a.base_trajectory.waypoints.back()) +
                                         ", not at its goal " + str(a.base_to));
    const PathCheck c = geo_.checkBasePath(w, a.base_trajectory);
    reportCheck(step, "the base path", c);
  }
  w.base = a.base_to;
}

bool Replay::replayPickUp(int step, const PlanAction& a, WorldState& w) {
  const int id = a.object_id;
  if (!scene_.findObject(id) || !w.X_WO.count(id)) {
    issue(step, rule::kSequence, "pick of unknown object " + std::to_string(id));
    return false;
  }
  if (w.held_id) {
    issue(step, rule::kSequence, "pick of object " + std::to_string(id) + " while the gripper holds object " +
                                     std::to_string(*w.held_id));
    return false;
  }
  if (!closeBase(a.base, w.base))
    issue(step, rule::kContinuity, "the pick is planned from the base at " + str(a.base) + ", the robot is at " + str(w.base));
  if (a.arm_trajectory.waypoints.size() < 2) {
    issue(step, rule::kSequence, "the pick has no arm trajectory");
    return false;
  }
  {
    std::map<int, world_model::Shape> shapes;
    for (const auto& o : scene_.objects) shapes[o.id] = o.shape;
    for (int up : objectsRestingOn(id, shapes, w.X_WO))
      issue(step, rule::kSupport, "pick of object " + std::to_string(id) + " while object " + std::to_string(up) +
                                      " rests on it");
  }
  checkStart(step, "the pick's arm trajectory", w, a.arm_trajectory);
  checkPath(step, "the pick's arm path", w, a.arm_trajectory, id, ContactAt::End);
  const Pose X_WG = geo_.tcpPose(w.base, a.arm_trajectory.waypoints.back());
  const Pose& X_WO = w.X_WO.at(id);
  if (!closePose(X_WO.inverse() * X_WG, a.X_OG))
    issue(step, rule::kGrasp, "the arm ends " + num(((X_WO * a.X_OG).translation() - X_WG.translation()).norm()) +
                                  " m away from the declared grasp of object " + std::to_string(id));
  if (!closePose(X_WG, a.X_WG)) issue(step, rule::kGrasp, "the declared grasp pose X_WG is not where the arm ends");
  // The TCP must be on the object: within its footprint and its height.
  const auto& shape = scene_.findObject(id)->shape;
  if (!plan_rules::tcpOnObject(shape, X_WO.inverse() * X_WG.translation(), tol_))
    issue(step, rule::kGrasp, "the grasp of object " + std::to_string(id) + " is not on the object");
  w.arm_q = a.arm_trajectory.waypoints.back();
  w.held_id = id;
  w.X_GO = X_WG.inverse() * X_WO;
  return true;
}

bool Replay::replayPutDown(int step, const PlanAction& a, WorldState& w) {
  const int id = a.object_id;
  if (!w.held_id || *w.held_id != id) {
    issue(step, rule::kSequence, "put-down of object " + std::to_string(id) + " which the gripper does not hold");
    return false;
  }
  if (!closeBase(a.base, w.base))
    issue(step, rule::kContinuity, "the put-down is planned from the base at " + str(a.base) + ", the robot is at " + str(w.base));
  if (a.arm_trajectory.waypoints.size() < 2) {
    issue(step, rule::kSequence, "the put-down has no arm trajectory");
    return false;
  }
  checkStart(step, "the put-down's arm trajectory", w, a.arm_trajectory);
  checkPath(step, "the put-down's arm path (object held)", w, a.arm_trajectory, -1, ContactAt::End);
  const Pose X_WG = geo_.tcpPose(w.base, a.arm_trajectory.waypoints.back());
  const Pose X_WO_new = X_WG * w.X_GO;
  if (!closePose(X_WO_new, a.X_WO_put))
    issue(step, rule::kHeldObject,
          "object " + std::to_string(id) + " would not be where the plan puts it: the gripper leaves it " +
              num((X_WO_new.translation() - a.X_WO_put.translation()).norm()) + " m away");
  WorldState placed = w;
  placed.held_id.reset();
  placed.X_WO[id] = a.X_WO_put;
  checkOnTable(step, id, a.X_WO_put, placed);
  w = placed;
  w.X_GO = Pose::Identity();
  w.arm_q = a.arm_trajectory.waypoints.back();
  if (!a.retreat_trajectory.empty()) {
    checkStart(step, "the retreat", w, a.retreat_trajectory);
    checkPath(step, "the retreat", w, a.retreat_trajectory, id, ContactAt::Start);
    w.arm_q = a.retreat_trajectory.waypoints.back();
  }
  return true;
}

void Replay::checkClaimedState(int step, const PlanAction& a, const WorldState& w) {
  if (!closeBase(a.after.base, w.base)) issue(step, rule::kState, "state_after: the base is elsewhere");
  if (a.after.held_id != w.held_id) issue(step, rule::kState, "state_after: the gripper holds something else");
  if (!a.after.arm_q.empty() && !plan_rules::sameConfiguration(a.after.arm_q, w.arm_q))
    issue(step, rule::kState, "state_after: the arm is in another configuration");
  if (a.after.X_WO.size() != w.X_WO.size()) issue(step, rule::kState, "state_after: wrong number of objects");
  for (const auto& [id, X] : w.X_WO) {
    // A held object is where the gripper is (its entry in state_after is not used).
    if (w.held_id && id == *w.held_id) {
      if (!a.after.X_WO.count(id)) issue(step, rule::kState, "state_after: the held object " + std::to_string(id) + " is missing");
      continue;
    }
    auto it = a.after.X_WO.find(id);
    if (it == a.after.X_WO.end() || !closePose(it->second, X))
      issue(step, rule::kState, "state_after: object " + std::to_string(id) + " is not where the plan says");
  }
}

void Replay::checkGoal(const WorldState& w) {
  if (!cfg_.require_goal) return;
  if (cfg_.goal_region) {
    const auto it = w.X_WO.find(plan_.target_id);
    const bool in = it != w.X_WO.end() && !w.held_id.has_value() &&
                    it->second.translation().x() >= cfg_.goal_region->min_W.x() &&
                    it->second.translation().x() <= cfg_.goal_region->max_W.x() &&
                    it->second.translation().y() >= cfg_.goal_region->min_W.y() &&
                    it->second.translation().y() <= cfg_.goal_region->max_W.y();
    if (!in) issue(0, rule::kGoal, "the goal is not reached: the target is not in the goal region at the end");
  } else if (!w.held_id || *w.held_id != plan_.target_id) {
    issue(0, rule::kGoal, "the goal is not reached: the target " + std::to_string(plan_.target_id) +
                              " is not held at the end");
  }
}

void Replay::replay() {
  if (!wellFormedPlan()) return;
  WorldState w;
  w.base = scene_.robot.base;
  w.arm_q = geo_.readyConfiguration();
  for (const auto& o : scene_.objects) w.X_WO[o.id] = o.X_WO;
  checkInitial();
  if (!scene_.findObject(plan_.target_id))
    issue(0, rule::kGoal, "the target " + std::to_string(plan_.target_id) + " is not in the scene");
  int step = 0;
  for (const auto& a : plan_.actions) {
    ++step;
    const std::size_t before = report_.issues.size();
    bool go_on = true;
    if (a.kind == ActionKind::MoveBase)
      replayMoveBase(step, a, w);
    else if (a.kind == ActionKind::PickUp)
      go_on = replayPickUp(step, a, w);
    else
      go_on = replayPutDown(step, a, w);
    if (!go_on) break;
    // The world the plan claims after this step.
    if (report_.issues.size() == before) checkClaimedState(step, a, w);
  }
  checkGoal(w);
}

}  // namespace

ValidationReport validatePlan(const world_model::Scene& scene, const PlanResult& plan,
                              const MotionInterface& geometry, const ValidatorConfig& config) {
  Replay r(scene, plan, geometry, config);
  return r.run();
}

}  // namespace octoclear::tamp
