#include "octoclear/tamp/motion_adapter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "octoclear/motion/collision_world.h"
#include "octoclear/motion/grasps.h"
#include "octoclear/motion/planner.h"
#include "octoclear/motion/robot_model.h"
#include "octoclear/motion/swept_volume.h"
#include "octoclear/tamp/stacking.h"
#include "octoclear/world_model/error.h"

namespace octoclear::tamp {
namespace {

using motion::JointVector;

JointVector toJ(const std::vector<double>& q) {
  JointVector v(static_cast<Eigen::Index>(q.size()));
  for (std::size_t i = 0; i < q.size(); ++i) v[static_cast<Eigen::Index>(i)] = q[i];
  return v;
}
std::vector<double> fromJ(const JointVector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

ArmTrajectory toTraj(const motion::ArmPath& p) {
  ArmTrajectory t;
  for (const auto& q : p.waypoints) t.waypoints.push_back(fromJ(q));
  return t;
}

MotionStatus toStatus(motion::ArmPlanStatus s) {
  switch (s) {
    case motion::ArmPlanStatus::Solved: return MotionStatus::Ok;
    case motion::ArmPlanStatus::Blocked: return MotionStatus::Blocked;
    case motion::ArmPlanStatus::Timeout: return MotionStatus::Timeout;
    default: return MotionStatus::Unreachable;
  }
}

class RobotMotion : public MotionInterface {
 public:
  RobotMotion(const world_model::Scene& scene, const RobotMotionConfig& cfg)
      : cfg_(cfg),
        robot_(motion::RobotModel::loadForUrdf(cfg.robot_urdf)),
        world_(motion::CollisionWorld::fromScene(robot_, scene)) {
    for (const auto& o : scene.objects) objects_[o.id] = o;
    if (cfg.static_map) {
      // The shadows go with their objects: a path through object k's shadow is blocked by k
      // (moving k reveals the space), not by the static map.
      world_.setStaticMap(cfg.static_map->treeWithoutShadows());
      for (const auto& o : scene.objects)
        if (auto t = cfg.static_map->shadowTree(o.id)) shadows_[o.id] = t;
    }
    motion::PlannerConfig pc;
    pc.planner = cfg.planner;
    pc.time_limit_s = cfg.time_limit_s;
    pc.seed = cfg.seed;
    planner_ = std::make_unique<motion::MotionPlanner>(world_, pc);
    grasp_cfg_.rotations = cfg.grasp_rotations;
    grasp_cfg_.max_opening_m = std::min(grasp_cfg_.max_opening_m, robot_->config().gripper_max_opening_m);
    grasp_cfg_.side_min_height_m = std::max(grasp_cfg_.side_min_height_m, robot_->config().gripper_side_grasp_min_height_m);
    const auto& d = robot_->armJointTcpDistance();
    reach_m_ = (d.empty() ? 0.8 : d.front()) * cfg.reach_radius_scale;
  }

  std::string name() const override { return "robot:" + robot_->name(); }
  std::vector<double> readyConfiguration() const override { return fromJ(robot_->home()); }

  std::vector<GraspCandidate> grasps(const world_model::MovableObject& o, GraspSet set) const override {
    std::vector<GraspCandidate> out;
    const auto gs = motion::generateGrasps(o, families(set), grasp_cfg_);
    for (std::size_t i = 0; i < gs.size(); ++i) {
      GraspCandidate c;
      c.index = static_cast<int>(i);
      c.kind = motion::toString(gs[i].type);
      c.X_OG = o.X_WO.inverse() * gs[i].X_WT;
      out.push_back(c);
    }
    return out;
  }

  MotionResult reach(const WorldState& state, int id, const std::vector<GraspCandidate>& grasps,
                     const MotionQuery& query) override {
    ++calls_;
    sync(state);
    world_model::MovableObject o = objects_.at(id);
    o.X_WO = state.X_WO.at(id);
    // What rests on it must go first; when that must stay, no path is worth searching for.
    std::map<int, world_model::Shape> shapes;
    for (const auto& [k, obj] : objects_) shapes[k] = obj.shape;
    const std::vector<int> resting = objectsRestingOn(id, shapes, state.X_WO, state.held_id.value_or(-1));
    {
      MotionResult carries;
      carries.status = MotionStatus::Ok;
      addRestingBlockers(carries, id, resting, query.fixed_ids);
      if (carries.status == MotionStatus::Unreachable) return carries;
    }
    // The same candidates at the object's current pose (X_OG is kept).
    std::vector<motion::Grasp> all = motion::generateGrasps(o, motion::GraspFamilies::All, grasp_cfg_);
    std::vector<motion::Grasp> cands;
    std::vector<int> cand_index;
    for (const auto& g : grasps)
      for (const auto& m : all)
        if (closeRel(o.X_WO.inverse() * m.X_WT, g.X_OG)) {
          cands.push_back(m);
          cand_index.push_back(g.index);
          break;
        }
    MotionResult r = reachWith(state, id, o, cands, cand_index, query);
    // Paths through objects that must stay (query.fixed_ids): retry with the grasps that avoid them.
    if (r.status == MotionStatus::Blocked && touchesFixed(r.blockers, query.fixed_ids)) {
      std::vector<int> in_way;
      for (int b : r.blockers)
        if (std::find(query.fixed_ids.begin(), query.fixed_ids.end(), b) != query.fixed_ids.end()) in_way.push_back(b);
      std::vector<motion::Grasp> keep;
      std::vector<int> keep_index;
      for (std::size_t i = 0; i < last_reports_.size() && i < cands.size(); ++i)
        if (!touchesFixed(last_reports_[i].blocking_ids, query.fixed_ids) &&
            (last_reports_[i].status == motion::ArmPlanStatus::Solved || last_reports_[i].status == motion::ArmPlanStatus::Blocked)) {
          keep.push_back(cands[i]);
          keep_index.push_back(cand_index[i]);
        }
      if (keep.empty()) {
        r = MotionResult{};
        r.status = MotionStatus::Unreachable;
        r.message = "every path to object " + std::to_string(id) + " passes objects that must stay";
        r.fixed_in_way = in_way;
      } else {
        r = reachWith(state, id, o, keep, keep_index, query);
        if (r.status == MotionStatus::Blocked && touchesFixed(r.blockers, query.fixed_ids)) {
          r = MotionResult{};
          r.status = MotionStatus::Unreachable;
          r.message = "every path to object " + std::to_string(id) + " passes objects that must stay";
          r.fixed_in_way = in_way;
        }
      }
    }
    addRestingBlockers(r, id, resting, query.fixed_ids);
    return r;
  }

  MotionResult place(const WorldState& state, const Pose& X_WO_goal, const MotionQuery& query) override {
    ++calls_;
    if (!state.held_id) throw Error("RobotMotion::place: the gripper holds nothing");
    sync(state);
    setSeed(query.seed);
    motion::PlaceRequest req;
    req.X_WO_goal = X_WO_goal;
    req.start = toJ(state.arm_q);
    req.lift_m = cfg_.place_lift_m;
    req.avoid_time_s = cfg_.place_avoid_time_s;
    req.retreat_m = cfg_.retreat_m;
    motion::PlaceResult pr = planner_->place(req);
    motion::ArmPath prefix;  // a back-off before the place path, when one was needed
    if (pr.status == motion::ArmPlanStatus::Blocked) {
      // Lifting straight up from the grasp touches something: first pull the object back out
      // along the approach axis (the way the gripper came in), then place from there.
      const Pose X_WT = world_.tcpInWorld(toJ(state.arm_q));
      const Pose X_back = Eigen::Translation3d(-cfg_.retreat_m * X_WT.linear().col(0)) * X_WT;
      const motion::LinearResult back = planner_->planLinear(toJ(state.arm_q), X_back, motion::CheckOptions{});
      if (back.status == motion::ArmPlanStatus::Solved && back.object_ids.empty()) {
        motion::PlaceRequest req2 = req;
        req2.start = back.path.waypoints.back();
        motion::PlaceResult pr2 = planner_->place(req2);
        if (pr2.status == motion::ArmPlanStatus::Solved ||
            (pr2.status == motion::ArmPlanStatus::Blocked && pr2.blocking_ids.size() < pr.blocking_ids.size())) {
          pr = pr2;
          prefix = back.path;
        }
      }
    }
    MotionResult r;
    r.status = toStatus(pr.status);
    r.blockers = pr.blocking_ids;
    if (pr.status != motion::ArmPlanStatus::Solved) {
      r.message = std::string("place: ") + motion::toString(pr.status);
      return r;
    }
    for (const auto& q : prefix.waypoints) r.trajectory.waypoints.push_back(fromJ(q));
    if (!r.trajectory.waypoints.empty()) r.trajectory.waypoints.pop_back();  // shared with the place path
    for (const auto& q : pr.fullPath().waypoints) r.trajectory.waypoints.push_back(fromJ(q));
    // Where the gripper really leaves it: the TCP at the end of the path carries X_GO.
    r.X_WO_placed = world_.tcpInWorld(pr.fullPath().waypoints.back()) * state.X_GO;
    // Release, back off along the approach axis, then back to ready.
    const JointVector q_put = pr.fullPath().waypoints.back();
    world_.detachObject(q_put, r.X_WO_placed);
    const Pose X_WT = world_.tcpInWorld(q_put);
    const Pose X_back = Eigen::Translation3d(-cfg_.retreat_m * X_WT.linear().col(0)) * X_WT;
    motion::CheckOptions others;
    others.ignore_object_ids = {*state.held_id};
    const motion::LinearResult back = planner_->planLinear(q_put, X_back, others);
    if (back.status != motion::ArmPlanStatus::Solved || !back.object_ids.empty()) {
      r.status = back.object_ids.empty() ? MotionStatus::Unreachable : MotionStatus::Blocked;
      r.blockers = back.object_ids;
      r.message = "no retreat from the put-down";
      return r;
    }
    motion::ArmPlanRequest ar;
    ar.start = back.path.waypoints.back();
    ar.goals = {robot_->home()};
    const motion::ArmPlanResult home = planner_->planArm(ar);
    if (home.status != motion::ArmPlanStatus::Solved) {
      r.status = MotionStatus::Unreachable;
      r.message = std::string("no path back to ready: ") + motion::toString(home.status);
      return r;
    }
    r.retreat = toTraj(back.path);
    r.retreat.contact_begin = 0;
    r.retreat.contact_end = static_cast<int>(r.retreat.waypoints.size()) - 1;
    for (std::size_t i = 1; i < home.path.waypoints.size(); ++i) r.retreat.waypoints.push_back(fromJ(home.path.waypoints[i]));
    return r;
  }

  BaseMoveResult moveBase(const WorldState& state, const Pose2D& goal) override {
    ++calls_;
    BaseMoveResult r;
    if (state.base == goal) {
      r.status = MotionStatus::Ok;
      return r;
    }
    sync(state);
    // Never drive with the arm out over the table: bring it back to ready first (a held
    // object is lifted off the table on the way).
    JointVector arm = toJ(state.arm_q);
    if (!sameQ(arm, robot_->home())) {
      std::string why;
      if (!stowArm(state, r.arm_before, why)) {
        r.status = MotionStatus::Blocked;
        r.message = "cannot bring the arm back before the base move: " + why;
        return r;
      }
      arm = robot_->home();
    }
    motion::BasePlanRequest req;
    req.start = state.base;
    req.goal = goal;
    req.arm = arm;
    // Base moves go around the table: a longer budget than the arm's.
    const motion::PlannerConfig saved = planner_->config();
    motion::PlannerConfig pc = saved;
    pc.time_limit_s = cfg_.base_time_limit_s;
    planner_->setConfig(pc);
    const motion::BasePlanResult br = planner_->planBase(req);
    planner_->setConfig(saved);
    r.status = toStatus(br.status);
    if (br.status == motion::ArmPlanStatus::Solved) r.trajectory.waypoints = br.path;
    else r.message = std::string("base: ") + motion::toString(br.status);
    return r;
  }

  bool inWorkspace(const Pose2D& base, const Vec3& p_W) const override {
    const Pose X_WA = motion::RobotModel::baseToWorld(base, world_.floorZ()) * robot_->armBaseInRoot(world_.variables());
    const Vec3 d = p_W - X_WA.translation();
    const Vec2 fwd(std::cos(base.yaw), std::sin(base.yaw));
    return d.norm() <= reach_m_ && d.head<2>().dot(fwd) > 0.15;
  }

  void sweep(const Pose2D& base, const ArmTrajectory& t,
             const std::optional<std::pair<world_model::Shape, Pose>>& held, SweptRegion& region) const override {
    if (t.waypoints.empty()) return;
    motion::CollisionWorld& w = world_;
    const Pose2D saved = w.base();
    w.setBase(base);
    const bool had_held = w.heldObject().has_value();
    motion::SweepConfig sc;
    sc.resolution_m = cfg_.sweep_resolution_m;
    sc.include_held_object = held.has_value() && had_held;
    motion::ArmPath p;
    for (const auto& q : t.waypoints) p.waypoints.push_back(toJ(q));
    const world_model::VoxelSet v = motion::sweepArmPath(w, p, sc);
    const double r = v.resolution();
    for (std::uint64_t k : v.packed()) {
      const world_model::VoxelKey key = world_model::VoxelSet::unpack(k);
      region.addDisc(Vec2((key.x + 0.5) * r, (key.y + 0.5) * r), 0.5 * r, key.z * r);
    }
    w.setBase(saved);
  }

  Pose tcpPose(const Pose2D& base, const std::vector<double>& q) const override {
    const Pose2D saved = world_.base();
    world_.setBase(base);
    const Pose X = world_.tcpInWorld(toJ(q));
    world_.setBase(saved);
    return X;
  }

  PathCheck checkArmPath(const WorldState& state, const ArmTrajectory& t) const override {
    const_cast<RobotMotion*>(this)->sync(state);
    PathCheck c;
    std::vector<JointVector> wp;
    for (const auto& q : t.waypoints) wp.push_back(toJ(q));
    if (wp.size() == 1) wp.push_back(wp.front());
    motion::CheckOptions o;
    const motion::PathCheckReport rep = world_.checkPath(wp, o);
    c.colliding_ids = rep.object_ids;
    c.hits_static = rep.fixed_obstacle;
    c.hits_self = rep.self;
    c.hits_scene = rep.table_or_map;
    if (rep.self) {
      const auto& links = robot_->links();
      auto name = [&](int l) { return l < 0 ? std::string("the held object") : links[static_cast<std::size_t>(l)].name; };
      c.self_contact = name(rep.self_link_a) + " and " + name(rep.self_link_b);
    }
    return c;
  }

  JointLimits jointLimits() const override {
    JointLimits l;
    l.names = robot_->armJointNames();
    const JointVector lo = robot_->armLower(), hi = robot_->armUpper();
    l.lower = fromJ(lo);
    l.upper = fromJ(hi);
    l.continuous = robot_->armContinuous();
    return l;
  }

  double contactTravelM() const override { return std::max(grasp_cfg_.pregrasp_backoff_m, cfg_.retreat_m); }

  PathCheck checkBasePath(const WorldState& state, const BaseTrajectory& t) const override {
    const_cast<RobotMotion*>(this)->sync(state);
    PathCheck c;
    const JointVector q = toJ(state.arm_q);
    for (std::size_t i = 0; i + 1 < t.waypoints.size() || i == 0; ++i) {
      if (t.waypoints.empty()) break;
      const Pose2D& a = t.waypoints[i];
      const Pose2D& b = i + 1 < t.waypoints.size() ? t.waypoints[i + 1] : a;
      // The base planner's own sampling (motion/src/planner.cpp, planBase: one check per 2 cm
      // of travel plus 0.02 rad of turn), so that a path it accepts is checked at the same poses.
      const int steps = std::max(1, static_cast<int>(std::ceil((std::hypot(b.x - a.x, b.y - a.y) +
                                                                std::abs(wrapAngle(b.yaw - a.yaw))) / 0.02)));
      for (int k = 0; k <= steps; ++k) {
        const double s = static_cast<double>(k) / steps;
        const Pose2D p{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), wrapAngle(a.yaw + s * wrapAngle(b.yaw - a.yaw))};
        if (!world_.baseFree(p, q)) c.hits_static = true;
      }
      if (i + 1 >= t.waypoints.size()) break;
    }
    return c;
  }

  long calls() const override { return calls_; }

 private:
  static motion::GraspFamilies families(GraspSet s) {
    switch (s) {
      case GraspSet::Side: return motion::GraspFamilies::Side;
      case GraspSet::Top: return motion::GraspFamilies::Top;
      default: return motion::GraspFamilies::All;
    }
  }
  static bool closeRel(const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm() < 1e-6 && (a.linear() - b.linear()).norm() < 1e-6;
  }
  static bool sameQ(const JointVector& a, const JointVector& b) {
    return a.size() == b.size() && (a - b).cwiseAbs().maxCoeff() < 1e-9;
  }
  /// The arm from state.arm_q back to ready, touching no object: with an object held, first
  /// straight up by place_lift_m (or, when that touches something, back along the approach
  /// axis first). Returns false with `why` when no such motion is found.
  bool stowArm(const WorldState& state, ArmTrajectory& out, std::string& why) {
    const JointVector q0 = toJ(state.arm_q);
    motion::ArmPath prefix;
    prefix.waypoints = {q0};
    if (state.held_id) {
      auto lift = [&](const JointVector& from) {
        Pose X = world_.tcpInWorld(from);
        X.translation().z() += cfg_.place_lift_m;
        return planner_->planLinear(from, X, motion::CheckOptions{});
      };
      motion::LinearResult up = lift(q0);
      if (up.status != motion::ArmPlanStatus::Solved || !up.object_ids.empty()) {
        // Straight up touches something: pull the object back along the approach axis first,
        // or back and up at once, or lift less.
        const Pose X_WT = world_.tcpInWorld(q0);
        const Vec3 back_dir = -X_WT.linear().col(0);
        bool found = false;
        const motion::LinearResult back =
            planner_->planLinear(q0, Eigen::Translation3d(cfg_.retreat_m * back_dir) * X_WT, motion::CheckOptions{});
        if (back.status == motion::ArmPlanStatus::Solved && back.object_ids.empty()) {
          up = lift(back.path.waypoints.back());
          if (up.status == motion::ArmPlanStatus::Solved && up.object_ids.empty()) {
            prefix = back.path;
            found = true;
          }
        }
        if (!found) {
          for (const Vec3& d : {Vec3(cfg_.retreat_m * back_dir + Vec3(0, 0, cfg_.place_lift_m)),
                                Vec3(0, 0, 0.5 * cfg_.place_lift_m)}) {
            up = planner_->planLinear(q0, Eigen::Translation3d(d) * X_WT, motion::CheckOptions{});
            if (up.status == motion::ArmPlanStatus::Solved && up.object_ids.empty()) {
              found = true;
              break;
            }
          }
        }
        if (!found) {
          why = "lifting the held object touches objects, straight up, after pulling it back and diagonally";
          return false;
        }
      }
      for (std::size_t i = 1; i < up.path.waypoints.size(); ++i) prefix.waypoints.push_back(up.path.waypoints[i]);
    }
    motion::ArmPlanRequest ar;
    ar.start = prefix.waypoints.back();
    ar.goals = {robot_->home()};
    motion::ArmPlanResult home = planner_->planArm(ar);
    if (home.status != motion::ArmPlanStatus::Solved && state.held_id) {
      // Ready with an object in the hand often touches the robot or the table: carry it
      // instead above the table's near edge, higher than every object, the gripper as it is.
      double top = 0.0;
      for (int id : world_.objectIds()) {
        const auto& o = world_.object(id);
        top = std::max(top, o.X_WO.translation().z() + 0.5 * o.shape.height_m);
      }
      const Pose X_WT = world_.tcpInWorld(ar.start);
      const Pose X_WO = X_WT * state.X_GO;
      const double below = X_WT.translation().z() - (X_WO.translation().z() - 0.5 * objects_.at(*state.held_id).shape.height_m);
      const Pose X_WA = world_.armBaseInWorld();
      const Vec2 b(state.base.x, state.base.y);
      const Vec2 fwd(std::cos(state.base.yaw), std::sin(state.base.yaw));
      const Vec2 side = X_WA.translation().head<2>() - b - fwd * fwd.dot(X_WA.translation().head<2>() - b);
      // The gripper turned about W's z so that its approach axis points along the base's
      // forward direction, or as it is; a few distances ahead.
      const Vec3 a = X_WT.linear().col(0);
      const double turn = a.head<2>().norm() > 1e-6 ? wrapAngle(state.base.yaw - std::atan2(a.y(), a.x())) : 0.0;
      const double z = std::max(X_WT.translation().z(), top + 0.03 + below);
      for (double yaw : {turn, 0.0}) {
        for (double ahead : {cfg_.carry_forward_m, cfg_.carry_forward_m - 0.1, cfg_.carry_forward_m + 0.1}) {
          Pose X_carry = X_WT;
          X_carry.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * X_WT.linear();
          const Vec2 p = b + ahead * fwd + side;
          X_carry.translation() = Vec3(p.x(), p.y(), z);
          motion::ArmPlanRequest cr;
          cr.start = ar.start;
          cr.goal_pose_W = X_carry;
          home = planner_->planArm(cr);
          if (home.status == motion::ArmPlanStatus::Solved) break;
        }
        if (home.status == motion::ArmPlanStatus::Solved) break;
      }
    }
    if (home.status != motion::ArmPlanStatus::Solved) {
      why = std::string("no path back to ready or to a carry pose: ") + motion::toString(home.status);
      return false;
    }
    out = toTraj(prefix);
    for (std::size_t i = 1; i < home.path.waypoints.size(); ++i) out.waypoints.push_back(fromJ(home.path.waypoints[i]));
    return true;
  }
  static bool touchesFixed(const std::vector<int>& ids, const std::vector<int>& fixed) {
    for (int i : ids)
      if (std::find(fixed.begin(), fixed.end(), i) != fixed.end()) return true;
    return false;
  }
  void setSeed(unsigned seed) {
    motion::PlannerConfig pc = planner_->config();
    pc.seed = cfg_.seed + seed;
    planner_->setConfig(pc);
  }
  MotionResult reachWith(const WorldState& state, int id, const world_model::MovableObject& o,
                         const std::vector<motion::Grasp>& cands, const std::vector<int>& cand_index,
                         const MotionQuery& query) {
    MotionResult r;
    if (cands.empty()) {
      r.status = MotionStatus::Unreachable;
      std::ostringstream m;
      if (!motion::sideGraspFitsHeight(o.shape, grasp_cfg_)) {
        m << "no grasp candidate: object " << id << " is " << o.shape.height_m * 100.0
          << " cm tall, too low for a side grasp (the hand needs the TCP "
          << grasp_cfg_.side_min_height_m * 100.0 << " cm above the table and "
          << grasp_cfg_.side_min_overlap_m * 100.0
          << " cm below the object's top), and no other grasp tried fits the gripper's "
          << grasp_cfg_.max_opening_m * 100.0 << " cm opening";
      } else {
        m << "no grasp candidate: the gripper opens " << grasp_cfg_.max_opening_m * 100.0
          << " cm, less than object " << id << " is wide across every grasp direction tried";
      }
      r.message = m.str();
      return r;
    }
    setSeed(query.seed);
    motion::ReachRequest req;
    req.object_id = id;
    req.grasps = cands;
    req.start = toJ(state.arm_q);
    req.paths_per_grasp = cfg_.paths_per_grasp;
    req.stop_at_first_free = true;
    req.lift_m = cfg_.place_lift_m;  // a grasp it could not lift from is no pick
    for (int k : query.fixed_ids)
      if (k != id) req.keep_ids.push_back(k);
    const motion::ReachResult rr = planner_->reach(req);
    last_reports_ = rr.per_grasp;
    r.status = toStatus(rr.status);
    r.blockers = rr.blocking_ids;
    if (!rr.grasp) {
      r.message = std::string("reach: ") + motion::toString(rr.status);
      return r;
    }
    // The approach as one contact segment at the end: arm path, then pre-grasp -> grasp.
    const motion::ArmPath full = rr.fullPath();
    r.trajectory = toTraj(rr.arm_path);
    if (r.trajectory.empty()) r.trajectory.waypoints.push_back(state.arm_q);
    r.trajectory.contact_begin = static_cast<int>(r.trajectory.waypoints.size()) - 1;
    for (std::size_t i = 1; i < rr.approach_path.waypoints.size(); ++i)
      r.trajectory.waypoints.push_back(fromJ(rr.approach_path.waypoints[i]));
    r.trajectory.contact_end = static_cast<int>(r.trajectory.waypoints.size()) - 1;
    (void)full;
    for (std::size_t i = 0; i < cands.size(); ++i)
      if (cands[i].type == rr.grasp->type && cands[i].index == rr.grasp->index) r.grasp_index = cand_index[i];
    r.X_OG = o.X_WO.inverse() * rr.grasp->X_WT;
    return r;
  }
  /// Objects not where the scene perceived them (or held): their shadows are free.
  std::set<int> movedIds(const WorldState& state) const {
    std::set<int> moved;
    for (const auto& [id, o] : objects_) {
      if (state.held_id && *state.held_id == id) { moved.insert(id); continue; }
      auto it = state.X_WO.find(id);
      if (it != state.X_WO.end() && !closeRel(it->second, o.X_WO)) moved.insert(id);
    }
    return moved;
  }
  std::vector<std::string> assumptions(const std::vector<WorldState>& states) const override {
    if (!cfg_.static_map) return {};
    std::set<int> moved;
    for (const auto& s : states)
      for (int id : movedIds(s)) moved.insert(id);
    return cfg_.static_map->assumptions(moved);
  }
  void sync(const WorldState& state) {
    world_.setBase(state.base);
    const auto& held = world_.heldObject();
    if (held && (!state.held_id || held->object.id != *state.held_id)) {
      const int hid = held->object.id;
      world_.detachObject(toJ(state.arm_q), state.X_WO.count(hid) ? std::optional<Pose>(state.X_WO.at(hid)) : std::nullopt);
    }
    // Objects the state leaves out are not there (a question asked with some objects taken
    // away, e.g. the loop's re-check of an obstruction).
    for (int id : world_.objectIds())
      if (!state.X_WO.count(id) && !(state.held_id && id == *state.held_id)) world_.removeObject(id);
    for (const auto& [id, X] : state.X_WO) {
      if (state.held_id && id == *state.held_id) continue;
      if (world_.hasObject(id)) {
        world_.moveObject(id, X);
      } else {
        world_model::MovableObject o = objects_.at(id);
        o.X_WO = X;
        world_.addObject(o);
      }
    }
    if (state.held_id) {
      const auto& h = world_.heldObject();
      if (!h || h->object.id != *state.held_id || !closeRel(h->X_TO, state.X_GO)) {
        if (h) world_.detachObject(toJ(state.arm_q));
        if (world_.hasObject(*state.held_id)) world_.removeObject(*state.held_id);
        motion::HeldObject ho;
        ho.object = objects_.at(*state.held_id);
        ho.X_TO = state.X_GO;
        world_.attachObject(ho);
      }
    }
    // An object keeps its shadow while it stands where it was perceived.
    if (!shadows_.empty()) {
      const std::set<int> moved = movedIds(state);
      for (const auto& [id, t] : shadows_) {
        if (!world_.hasObject(id)) continue;
        const bool want = !moved.count(id);
        if (want != world_.hasObjectShadow(id)) world_.setObjectShadow(id, want ? t : nullptr);
      }
    }
  }

  RobotMotionConfig cfg_;
  std::shared_ptr<const motion::RobotModel> robot_;
  mutable motion::CollisionWorld world_;
  std::unique_ptr<motion::MotionPlanner> planner_;
  std::map<int, world_model::MovableObject> objects_;
  motion::GraspConfig grasp_cfg_;
  std::vector<motion::GraspReport> last_reports_;
  double reach_m_ = 0.8;
  long calls_ = 0;
  /// Far shadows of the perceived objects (tamp/static_map.h), held by their objects.
  std::map<int, std::shared_ptr<const octomap::OcTree>> shadows_;
};

}  // namespace

std::unique_ptr<MotionInterface> makeRobotMotion(const world_model::Scene& scene, const RobotMotionConfig& config) {
  return std::make_unique<RobotMotion>(scene, config);
}

}  // namespace octoclear::tamp
