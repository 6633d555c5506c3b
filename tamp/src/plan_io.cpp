#include "octoclear/tamp/plan_io.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "octoclear/tamp/problem.h"
#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/png_writer.h"

namespace octoclear::tamp {
namespace {

using nlohmann::ordered_json;

ordered_json poseJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vec3 t = X.translation();
  return ordered_json{{"position", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

ordered_json pose2Json(const Pose2D& p) { return ordered_json{{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}}; }

ordered_json armJson(const ArmTrajectory& t) {
  ordered_json a = ordered_json::array();
  for (const auto& q : t.waypoints) a.push_back(q);
  return a;
}

ordered_json baseTrajJson(const BaseTrajectory& t) {
  ordered_json a = ordered_json::array();
  for (const auto& p : t.waypoints) a.push_back({p.x, p.y, p.yaw});
  return a;
}

ordered_json stateJson(const WorldState& w) {
  ordered_json j;
  j["base"] = pose2Json(w.base);
  j["arm_q"] = w.arm_q;
  j["held"] = w.held_id ? ordered_json(*w.held_id) : ordered_json(nullptr);
  if (w.held_id) j["X_GO"] = poseJson(w.X_GO);
  ordered_json objs = ordered_json::array();
  for (const auto& [id, X] : w.X_WO) objs.push_back({{"id", id}, {"pose", poseJson(X)}});
  j["objects"] = objs;
  return j;
}

// Reading, with errors that name the field.
struct Reader {
  std::string source;
  [[noreturn]] void bad(const std::string& where, const std::string& what) const {
    throw Error(source + ": " + where + ": " + what);
  }
  const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) bad(where, std::string("missing field \"") + key + "\"");
    return j.at(key);
  }
  double num(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_number()) bad(where, "expected a number");
    return j.get<double>();
  }
  Pose pose(const nlohmann::json& j, const std::string& where) const {
    const auto& p = at(j, "position", where);
    const auto& q = at(j, "quaternion_wxyz", where);
    if (!p.is_array() || p.size() != 3) bad(where + ".position", "expected [x, y, z]");
    if (!q.is_array() || q.size() != 4) bad(where + ".quaternion_wxyz", "expected [w, x, y, z]");
    Pose X = Pose::Identity();
    X.translation() = Vec3(num(p[0], where), num(p[1], where), num(p[2], where));
    Eigen::Quaterniond quat(num(q[0], where), num(q[1], where), num(q[2], where), num(q[3], where));
    if (quat.norm() < 1e-9) bad(where + ".quaternion_wxyz", "zero quaternion");
    X.linear() = quat.normalized().toRotationMatrix();
    return X;
  }
  Pose2D pose2(const nlohmann::json& j, const std::string& where) const {
    return Pose2D{num(at(j, "x", where), where + ".x"), num(at(j, "y", where), where + ".y"),
                  num(at(j, "yaw", where), where + ".yaw")};
  }
  ArmTrajectory arm(const nlohmann::json& j, const std::string& where) const {
    ArmTrajectory t;
    if (!j.is_array()) bad(where, "expected an array of configurations");
    for (const auto& q : j) {
      if (!q.is_array()) bad(where, "expected each configuration as an array of numbers");
      std::vector<double> v;
      for (const auto& x : q) v.push_back(num(x, where));
      t.waypoints.push_back(v);
    }
    return t;
  }
  BaseTrajectory base(const nlohmann::json& j, const std::string& where) const {
    BaseTrajectory t;
    if (!j.is_array()) bad(where, "expected an array of [x, y, yaw]");
    for (const auto& p : j) {
      if (!p.is_array() || p.size() != 3) bad(where, "expected [x, y, yaw]");
      t.waypoints.push_back({num(p[0], where), num(p[1], where), num(p[2], where)});
    }
    return t;
  }
  void contact(const nlohmann::json& x, const char* key, const std::string& where, ArmTrajectory& t) const {
    if (!x.contains(key)) return;
    const auto& c = x.at(key);
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
      bad(where + "." + key, "expected [begin, end] waypoint indices");
    t.contact_begin = c[0].get<int>();
    t.contact_end = c[1].get<int>();
  }
  WorldState state(const nlohmann::json& j, const std::string& where) const {
    WorldState w;
    w.base = pose2(at(j, "base", where), where + ".base");
    for (const auto& x : at(j, "arm_q", where)) w.arm_q.push_back(num(x, where + ".arm_q"));
    const auto& h = at(j, "held", where);
    if (!h.is_null()) {
      if (!h.is_number_integer()) bad(where + ".held", "expected an object id or null");
      w.held_id = h.get<int>();
      w.X_GO = pose(at(j, "X_GO", where), where + ".X_GO");
    }
    for (const auto& o : at(j, "objects", where)) {
      const auto& id = at(o, "id", where + ".objects");
      if (!id.is_number_integer()) bad(where + ".objects.id", "expected an integer");
      w.X_WO[id.get<int>()] = pose(at(o, "pose", where + ".objects"), where + ".objects[" + std::to_string(id.get<int>()) + "]");
    }
    return w;
  }
};

}  // namespace

std::string planToJson(const PlanResult& p, bool include_timing) {
  ordered_json j;
  j["format"] = kPlanFormat;
  j["status"] = toString(p.status);
  j["reason"] = p.reason;
  j["method"] = toString(p.method);
  j["motion"] = p.motion_name;
  j["target"] = p.target_id;
  j["seed"] = p.seed;
  j["initial_state"] = stateJson(p.initial);
  ordered_json acts = ordered_json::array();
  int step = 0;
  for (const auto& a : p.actions) {
    ordered_json x;
    x["step"] = ++step;
    x["name"] = a.name;
    x["args"] = a.args;
    x["round"] = a.round;
    if (a.kind == ActionKind::MoveBase) {
      x["base_from"] = pose2Json(a.base_from);
      x["base_to"] = pose2Json(a.base_to);
      x["base_trajectory"] = baseTrajJson(a.base_trajectory);
      if (!a.arm_trajectory.empty()) x["arm_trajectory"] = armJson(a.arm_trajectory);
    } else {
      x["object"] = a.object_id;
      if (a.kind == ActionKind::PutDownForClearance) x["blocked_object"] = a.blocked_id;
      x["base"] = pose2Json(a.base);
      if (a.kind == ActionKind::PickUp)
        x["grasp"] = {{"index", a.grasp_index}, {"kind", a.grasp_kind}, {"X_OG", poseJson(a.X_OG)}};
      else
        x["put_down_pose"] = poseJson(a.X_WO_put);
      if (a.kind != ActionKind::PickUp) x["put_down_region"] = toString(a.put_down_region);
      x["X_WG"] = poseJson(a.X_WG);
      x["arm_trajectory"] = armJson(a.arm_trajectory);
      x["arm_contact"] = {a.arm_trajectory.contact_begin, a.arm_trajectory.contact_end};
      if (a.kind != ActionKind::PickUp) {
        x["retreat_trajectory"] = armJson(a.retreat_trajectory);
        x["retreat_contact"] = {a.retreat_trajectory.contact_begin, a.retreat_trajectory.contact_end};
      }
      ordered_json tcp = ordered_json::array();
      for (const auto& v : a.tcp_path_W) tcp.push_back({v.x(), v.y(), v.z()});
      x["tcp_path_W"] = tcp;
    }
    x["state_after"] = stateJson(a.after);
    acts.push_back(x);
  }
  j["actions"] = acts;
  const PlanStats& s = p.stats;
  ordered_json st;
  st["obstacles_moved"] = s.obstacles_moved;
  st["moved_twice_or_more"] = s.moved_twice_or_more;
  st["obstacle_moves"] = s.obstacle_moves;
  st["replanning_rounds"] = s.replanning_rounds;
  st["task_planner_calls"] = s.task_planner_calls;
  st["motion_planner_calls"] = s.motion_planner_calls;
  st["path_reuses"] = s.path_reuses;
  st["ngr_relaxed"] = s.ngr_relaxed;
  st["put_down_blockers_learned"] = s.put_down_blockers_learned;
  st["motion_rejected"] = s.motion_rejected;
  st["obstruction_rechecks"] = s.obstruction_rechecks;
  st["cycles_broken"] = s.cycles_broken;
  st["paths_around_cleared"] = s.paths_around_cleared;
  st["obstructions_dropped"] = s.obstructions_dropped;
  st["base_moves_merged"] = s.base_moves_merged;
  st["grasp_base_queries"] = s.grasp_base_queries;
  st["grasp_bases_chosen"] = s.grasp_bases_chosen;
  st["actions"] = s.actions;
  if (include_timing)
    st["time_s"] = {{"task_planning", s.task_planning_s}, {"motion_planning", s.motion_planning_s},
                    {"pose_generation", s.pose_generation_s}, {"total", s.total_s}};
  j["stats"] = st;
  j["time_capped"] = p.time_capped;
  j["assumptions"] = p.assumptions;
  ordered_json rounds = ordered_json::array();
  for (const auto& r : p.rounds)
    rounds.push_back({{"round", r.round}, {"planned_actions", r.planned_actions},
                      {"verified_actions", r.verified_actions}, {"outcome", r.outcome}, {"learned", r.learned}});
  j["rounds"] = rounds;
  if (p.optimum) {
    const OptimumReport& o = *p.optimum;
    j["optimum"] = {{"lower_bound", o.lower_bound},     {"upper_bound", o.upper_bound},
                    {"proven", o.proven},               {"closure_objects", o.closure_objects},
                    {"alternatives", o.alternatives},   {"motion_calls", o.motion_calls},
                    {"search_nodes", o.search_nodes},   {"certificate_attempts", o.certificate_attempts},
                    {"why_not_proven", o.why_not_proven}};
  }
  return j.dump(2) + "\n";
}

PlanResult planFromJson(const std::string& text, const std::string& source) {
  Reader rd{source};
  nlohmann::json j;
  checkJsonText(text, source);
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
  const auto& fmt = rd.at(j, "format", "top level");
  if (!fmt.is_string() || fmt.get<std::string>() != kPlanFormat)
    rd.bad("format", std::string("expected \"") + kPlanFormat + "\"");
  PlanResult p;
  const std::string status = rd.at(j, "status", "top level").get<std::string>();
  bool known = false;
  for (PlanStatus s : {PlanStatus::Success, PlanStatus::TargetUnreachable, PlanStatus::ObstacleUnreachable,
                       PlanStatus::NoClearanceLocation, PlanStatus::TaskPlannerFailed, PlanStatus::BudgetExhausted,
                       PlanStatus::ReplanLimit, PlanStatus::MotionFailed})
    if (status == toString(s)) {
      p.status = s;
      known = true;
    }
  if (!known) rd.bad("status", "unknown status \"" + status + "\"");
  if (j.contains("reason")) p.reason = j["reason"].get<std::string>();
  p.method = methodFromString(rd.at(j, "method", "top level").get<std::string>());
  if (j.contains("motion")) p.motion_name = j["motion"].get<std::string>();
  p.target_id = rd.at(j, "target", "top level").get<int>();
  if (j.contains("seed")) p.seed = j["seed"].get<std::uint64_t>();
  p.initial = rd.state(rd.at(j, "initial_state", "top level"), "initial_state");
  const auto& acts = rd.at(j, "actions", "top level");
  if (!acts.is_array()) rd.bad("actions", "expected an array");
  for (std::size_t i = 0; i < acts.size(); ++i) {
    const auto& x = acts[i];
    const std::string where = "actions[" + std::to_string(i) + "]";
    PlanAction a;
    a.name = rd.at(x, "name", where).get<std::string>();
    bool kind_ok = false;
    for (ActionKind k : {ActionKind::MoveBase, ActionKind::PickUp, ActionKind::PutDownGeneral, ActionKind::PutDownForClearance})
      if (a.name == toString(k)) {
        a.kind = k;
        kind_ok = true;
      }
    if (!kind_ok) rd.bad(where + ".name", "unknown action \"" + a.name + "\"");
    for (const auto& s : rd.at(x, "args", where)) a.args.push_back(s.get<std::string>());
    a.round = x.value("round", 0);
    if (a.kind == ActionKind::MoveBase) {
      a.base_from = rd.pose2(rd.at(x, "base_from", where), where + ".base_from");
      a.base_to = rd.pose2(rd.at(x, "base_to", where), where + ".base_to");
      a.base_trajectory = rd.base(rd.at(x, "base_trajectory", where), where + ".base_trajectory");
      if (x.contains("arm_trajectory")) a.arm_trajectory = rd.arm(x.at("arm_trajectory"), where + ".arm_trajectory");
    } else {
      a.object_id = rd.at(x, "object", where).get<int>();
      if (a.kind == ActionKind::PutDownForClearance) a.blocked_id = rd.at(x, "blocked_object", where).get<int>();
      a.base = rd.pose2(rd.at(x, "base", where), where + ".base");
      if (a.kind == ActionKind::PickUp) {
        const auto& g = rd.at(x, "grasp", where);
        a.grasp_index = rd.at(g, "index", where + ".grasp").get<int>();
        a.grasp_kind = rd.at(g, "kind", where + ".grasp").get<std::string>();
        a.X_OG = rd.pose(rd.at(g, "X_OG", where + ".grasp"), where + ".grasp.X_OG");
      } else {
        a.X_WO_put = rd.pose(rd.at(x, "put_down_pose", where), where + ".put_down_pose");
        if (x.contains("put_down_region")) {
          if (!x.at("put_down_region").is_string())
            throw Error(source + ": " + where + ".put_down_region: expected a string");
          try {
            a.put_down_region = putDownRegionFromString(x.at("put_down_region").get<std::string>());
          } catch (const Error& e) {
            throw Error(source + ": " + where + ".put_down_region: " + e.what());
          }
        }
        a.retreat_trajectory = rd.arm(rd.at(x, "retreat_trajectory", where), where + ".retreat_trajectory");
        rd.contact(x, "retreat_contact", where, a.retreat_trajectory);
      }
      a.X_WG = rd.pose(rd.at(x, "X_WG", where), where + ".X_WG");
      a.arm_trajectory = rd.arm(rd.at(x, "arm_trajectory", where), where + ".arm_trajectory");
      rd.contact(x, "arm_contact", where, a.arm_trajectory);
      if (x.contains("tcp_path_W"))
        for (const auto& v : x["tcp_path_W"]) a.tcp_path_W.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    }
    a.after = rd.state(rd.at(x, "state_after", where), where + ".state_after");
    p.actions.push_back(std::move(a));
  }
  if (j.contains("stats")) {
    const auto& s = j["stats"];
    p.stats.obstacles_moved = s.value("obstacles_moved", 0);
    p.stats.moved_twice_or_more = s.value("moved_twice_or_more", 0);
    p.stats.obstacle_moves = s.value("obstacle_moves", 0);
    p.stats.replanning_rounds = s.value("replanning_rounds", 0);
    p.stats.task_planner_calls = s.value("task_planner_calls", 0);
    p.stats.motion_planner_calls = s.value("motion_planner_calls", 0L);
    p.stats.path_reuses = s.value("path_reuses", 0);
    p.stats.ngr_relaxed = s.value("ngr_relaxed", 0);
    p.stats.put_down_blockers_learned = s.value("put_down_blockers_learned", 0);
    p.stats.motion_rejected = s.value("motion_rejected", 0);
    p.stats.obstruction_rechecks = s.value("obstruction_rechecks", 0);
    p.stats.cycles_broken = s.value("cycles_broken", 0);
    p.stats.paths_around_cleared = s.value("paths_around_cleared", 0);
    p.stats.obstructions_dropped = s.value("obstructions_dropped", 0);
    p.stats.base_moves_merged = s.value("base_moves_merged", 0);
    p.stats.grasp_base_queries = s.value("grasp_base_queries", 0);
    p.stats.grasp_bases_chosen = s.value("grasp_bases_chosen", 0);
    p.stats.actions = s.value("actions", 0);
    if (s.contains("time_s")) {
      const auto& t = s["time_s"];
      p.stats.task_planning_s = t.value("task_planning", 0.0);
      p.stats.motion_planning_s = t.value("motion_planning", 0.0);
      p.stats.pose_generation_s = t.value("pose_generation", 0.0);
      p.stats.total_s = t.value("total", 0.0);
    }
  }
  p.time_capped = j.value("time_capped", false);
  if (j.contains("assumptions"))
    for (const auto& a : j["assumptions"]) p.assumptions.push_back(a.get<std::string>());
  if (j.contains("rounds"))
    for (const auto& r : j["rounds"]) {
      RoundRecord rr;
      rr.round = r.value("round", 0);
      rr.planned_actions = r.value("planned_actions", 0);
      rr.verified_actions = r.value("verified_actions", 0);
      rr.outcome = r.value("outcome", std::string());
      if (r.contains("learned"))
        for (const auto& f : r["learned"]) rr.learned.push_back(f.get<std::string>());
      p.rounds.push_back(rr);
    }
  if (j.contains("optimum")) {
    const auto& x = j["optimum"];
    OptimumReport o;
    o.lower_bound = x.value("lower_bound", 0);
    o.upper_bound = x.value("upper_bound", -1);
    o.proven = x.value("proven", false);
    o.closure_objects = x.value("closure_objects", 0);
    o.alternatives = x.value("alternatives", 0);
    o.motion_calls = x.value("motion_calls", 0L);
    o.search_nodes = x.value("search_nodes", 0L);
    o.certificate_attempts = x.value("certificate_attempts", 0);
    o.why_not_proven = x.value("why_not_proven", std::string());
    p.optimum = o;
  }
  return p;
}

std::string planListing(const world_model::Scene& scene, const PlanResult& p, bool include_timing) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  // Which objects blocked the target directly.
  std::set<int> direct;
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::PutDownForClearance && a.blocked_id == p.target_id) direct.insert(a.object_id);
  out << "Goal: grasp the " << refs::object(p.target_id);
  if (!direct.empty()) {
    out << " (obstructed by";
    bool first = true;
    for (int id : direct) {
      out << (first ? " " : ", ") << refs::object(id);
      first = false;
    }
    out << ")";
  }
  out << "\n";
  out << "Task plan from the " << toString(p.method) << " method (" << p.actions.size() << " actions, "
      << p.stats.replanning_rounds << " replanning rounds, status " << toString(p.status) << "):\n\n";
  int step = 0;
  auto deg = [](double r) { return r * 180.0 / M_PI; };
  std::string at = refs::kRobotInit;  // the reference the robot's base stands at
  Pose2D at_pose = p.initial.base;
  for (const auto& a : p.actions) {
    out << ++step << " " << a.name << "\n  (";
    for (std::size_t i = 0; i < a.args.size(); ++i) out << (i ? " " : "") << a.args[i];
    out << ")\n";
    // Compacted plans leave out base moves that go nowhere: then the action's base reference
    // names the pose the robot already stands at under another reference.
    const std::size_t base_arg = a.kind == ActionKind::MoveBase ? 0 : a.kind == ActionKind::PutDownForClearance ? 4 : 3;
    if (base_arg < a.args.size() && a.args[base_arg] != at)
      out << "    " << a.args[base_arg] << " = " << at << " (" << at_pose.x << ", " << at_pose.y << ", "
          << std::setprecision(1) << deg(at_pose.yaw) << std::setprecision(3)
          << " deg): the robot already stands there, no base move\n";
    if (a.kind == ActionKind::MoveBase && a.args.size() > 1) {
      at = a.args[1];
      at_pose = a.base_to;
    } else if (base_arg < a.args.size()) {
      at = a.args[base_arg];
    }
    if (a.kind == ActionKind::MoveBase) {
      out << "    base (" << a.base_from.x << ", " << a.base_from.y << ", " << std::setprecision(1)
          << deg(a.base_from.yaw) << " deg) -> (" << std::setprecision(3) << a.base_to.x << ", " << a.base_to.y
          << ", " << std::setprecision(1) << deg(a.base_to.yaw) << " deg)" << std::setprecision(3)
          << (a.base_trajectory.empty() ? ", no move needed" : "")
          << (a.arm_trajectory.empty() ? "" : ", the arm back to ready first (" +
                                                  std::to_string(a.arm_trajectory.waypoints.size()) + " waypoints)")
          << "\n";
    } else if (a.kind == ActionKind::PickUp) {
      const Vec3 g = a.X_WG.translation();
      out << "    grasp " << a.grasp_kind << " #" << a.grasp_index << " at (" << g.x() << ", " << g.y() << ", "
          << g.z() << "), arm path of " << a.arm_trajectory.waypoints.size() << " waypoints\n";
    } else {
      const Vec3 t = a.X_WO_put.translation();
      out << "    put down at (" << t.x() << ", " << t.y() << ", " << t.z() << "), arm path of "
          << a.arm_trajectory.waypoints.size() << " + " << a.retreat_trajectory.waypoints.size() << " waypoints";
      if (a.kind == ActionKind::PutDownForClearance) out << ", clearing the way to " << refs::object(a.blocked_id);
      out << "; spot admitted by: " << toString(a.put_down_region) << "\n";
    }
  }
  if (!p.rounds.empty()) {
    out << "\nRounds (Algorithm 1):\n";
    for (const auto& r : p.rounds) {
      out << "  round " << r.round << ": " << r.verified_actions << " of " << r.planned_actions
          << " planned actions verified; " << r.outcome << "\n";
      for (const auto& f : r.learned) out << "      " << f << "\n";
    }
  }
  out << "\n";
  if (p.stats.base_moves_merged > 0)
    out << "Compacted: " << p.stats.base_moves_merged
        << " base move(s) folded into the next one or dropped (the robot already stood there)\n";
  if (p.stats.obstructions_dropped > 0)
    out << "Re-checked: " << p.stats.obstructions_dropped << " obstructs fact(s) dropped before moving an obstacle ("
        << p.stats.obstruction_rechecks << " re-check reaches)\n";
  if (p.stats.ngr_relaxed > 0)
    out << "Relaxed: " << p.stats.ngr_relaxed
        << " put-down(s) outside the target's part of the NGR only (no spot outside the full NGR could be had)\n";
  if (p.stats.put_down_blockers_learned > 0)
    out << "Put-down blockers: learned " << p.stats.put_down_blockers_learned
        << " time(s) and cleared before the object they kept from being put down was picked\n";
  if (p.time_capped) out << "Note: the wall-clock safety cap ended the run; the result depends on the machine's load\n";
  out << "Statistics: " << p.stats.obstacles_moved << " obstacles moved, " << p.stats.moved_twice_or_more
      << " moved twice or more (" << p.stats.obstacle_moves << " put-downs), " << p.stats.task_planner_calls << " task-planner calls, "
      << p.stats.motion_planner_calls << " motion-planner calls";
  if (include_timing && p.stats.total_s > 0) out << ", " << std::setprecision(3) << p.stats.total_s << " s";
  out << "\n";
  if (p.optimum) {
    const OptimumReport& o = *p.optimum;
    out << "Optimum: " << (o.proven ? "proven " : "bounded ") << o.lower_bound;
    if (o.upper_bound != o.lower_bound) out << " .. " << (o.upper_bound < 0 ? std::string("?") : std::to_string(o.upper_bound));
    out << " object(s) to move (" << o.closure_objects << " objects in the blocking closure, " << o.alternatives
        << " alternatives probed, " << o.search_nodes << " search nodes)";
    if (!o.proven) out << "; not proven: " << o.why_not_proven;
    out << "\n";
  }
  if (!p.success()) out << "Outcome: " << toString(p.status) << ": " << p.reason << "\n";
  for (const auto& a : p.assumptions) out << "Assumption: " << a << "\n";
  (void)scene;
  return out.str();
}

void writePlanPicture(const std::filesystem::path& png, const world_model::Scene& scene,
                      const PlanResult& p, int ppm) {
  Vec2 lo, hi;
  supportBounds(scene.table, lo, hi);
  // Include the robot's base poses.
  Vec2 vlo = lo - Vec2(0.15, 0.15), vhi = hi + Vec2(0.15, 0.15);
  const std::vector<world_model::WallBox> walls = world_model::wallBoxes(scene.table);
  for (const auto& w : walls) {  // the wall's band beside the table (the view clips the rest)
    const Vec2 c = w.center_W.head<2>(), h = 0.5 * w.size_m.head<2>();
    vlo = vlo.cwiseMin((c - h).cwiseMax(lo - Vec2(0.15, 0.15)) - Vec2(0.02, 0.02));
    vhi = vhi.cwiseMax((c + h).cwiseMin(hi + Vec2(0.15, 0.15)) + Vec2(0.02, 0.02));
  }
  auto includeBase = [&](const Pose2D& b) {
    vlo = vlo.cwiseMin(Vec2(b.x - 0.4, b.y - 0.4));
    vhi = vhi.cwiseMax(Vec2(b.x + 0.4, b.y + 0.4));
  };
  includeBase(p.initial.base);
  for (const auto& a : p.actions) {
    if (a.kind == ActionKind::MoveBase) includeBase(a.base_to);
    for (const auto& v : a.tcp_path_W) {  // arm paths, within 1.5 m of the table
      const Vec2 q = v.head<2>().cwiseMax(lo - Vec2(1.5, 1.5)).cwiseMin(hi + Vec2(1.5, 1.5));
      vlo = vlo.cwiseMin(q - Vec2(0.05, 0.05));
      vhi = vhi.cwiseMax(q + Vec2(0.05, 0.05));
    }
  }
  // A picture at most about 8000 pixels on a side, however far the base stands from the table.
  const double extent_m = std::max(vhi.x() - vlo.x(), vhi.y() - vlo.y());
  while (ppm > 1 && extent_m * ppm > 8000.0) ppm /= 2;
  if (!(extent_m * ppm <= 8000.0))
    throw Error(png.string() + ": the view is " + std::to_string(extent_m) + " m wide; too large to draw");
  const int W = static_cast<int>(std::ceil((vhi.x() - vlo.x()) * ppm));
  const int H = static_cast<int>(std::ceil((vhi.y() - vlo.y()) * ppm)) + 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const Vec2& w) {
    return cv::Point(static_cast<int>(std::lround((w.x() - vlo.x()) * ppm)),
                     static_cast<int>(std::lround((vhi.y() - w.y()) * ppm)));
  };
  // Table.
  cv::rectangle(img, px(Vec2(lo.x(), hi.y())), px(Vec2(hi.x(), lo.y())), cv::Scalar(200, 225, 235), cv::FILLED);
  cv::rectangle(img, px(Vec2(lo.x(), hi.y())), px(Vec2(hi.x(), lo.y())), cv::Scalar(120, 140, 150), 2);
  // Walls, dark grey.
  for (const auto& w : walls) {
    const Vec2 c = w.center_W.head<2>(), h = 0.5 * w.size_m.head<2>();
    cv::rectangle(img, px(Vec2(c.x() - h.x(), c.y() + h.y())), px(Vec2(c.x() + h.x(), c.y() - h.y())),
                  cv::Scalar(90, 90, 90), cv::FILLED);
  }
  // NGR of the last clearance put-down (or the target's path), shaded blue.
  const SweptRegion* ngr = nullptr;
  for (const auto& r : p.put_downs)
    if (!r.ngr.empty()) ngr = &r.ngr;
  if (!ngr && !p.target_path.empty()) ngr = &p.target_path;
  if (ngr) {
    cv::Mat overlay = img.clone();
    const double res = ngr->resolutionM();
    for (int iy = 0; iy < ngr->rows(); ++iy)
      for (int ix = 0; ix < ngr->cols(); ++ix)
        if (std::isfinite(ngr->lowestZ(ix, iy))) {
          const Vec2 c = ngr->cellCentre(ix, iy);
          cv::rectangle(overlay, px(c + Vec2(-0.5 * res, 0.5 * res)), px(c + Vec2(0.5 * res, -0.5 * res)),
                        cv::Scalar(230, 160, 110), cv::FILLED);
        }
    cv::addWeighted(overlay, 0.45, img, 0.55, 0.0, img);
  }
  // Candidates of the last put-down.
  if (!p.put_downs.empty())
    for (const auto& c : p.put_downs.back().candidates_W) cv::circle(img, px(c), 3, cv::Scalar(60, 160, 60), cv::FILLED);
  // Objects.
  std::set<int> moved;
  for (const auto& a : p.actions)
    if (a.kind != ActionKind::MoveBase && a.kind != ActionKind::PickUp) moved.insert(a.object_id);
  auto drawObject = [&](const world_model::MovableObject& o, const Pose& X, cv::Scalar fill, bool outline_only) {
    const Footprint f = footprintOf(o.shape, X);
    const int thick = outline_only ? 2 : cv::FILLED;
    if (f.type == world_model::ShapeType::Cylinder) {
      cv::circle(img, px(f.centre_W), static_cast<int>(std::lround(f.radius_m * ppm)), fill, thick, cv::LINE_AA);
    } else {
      const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
      std::vector<cv::Point> pts;
      for (auto [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}})
        pts.push_back(px(f.centre_W + Vec2(c * sx * f.half_x_m - s * sy * f.half_y_m, s * sx * f.half_x_m + c * sy * f.half_y_m)));
      if (outline_only) cv::polylines(img, pts, true, fill, 2, cv::LINE_AA);
      else cv::fillConvexPoly(img, pts, fill, cv::LINE_AA);
    }
  };
  for (const auto& o : scene.objects) {
    const bool is_target = o.id == p.target_id;
    const cv::Scalar col = is_target ? cv::Scalar(40, 40, 220) : moved.count(o.id) ? cv::Scalar(0, 150, 255) : cv::Scalar(150, 150, 150);
    drawObject(o, o.X_WO, col, false);
    cv::putText(img, std::to_string(o.id), px(o.X_WO.translation().head<2>()) + cv::Point(-6, 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Put-down spots.
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::PutDownGeneral || a.kind == ActionKind::PutDownForClearance) {
      const auto* o = scene.findObject(a.object_id);
      if (o) drawObject(*o, a.X_WO_put, cv::Scalar(0, 110, 200), true);
    }
  // Paths numbered by step.
  int step = 0;
  for (const auto& a : p.actions) {
    ++step;
    if (a.tcp_path_W.size() < 2) continue;
    const cv::Scalar col = a.kind == ActionKind::PickUp ? cv::Scalar(160, 40, 40) : cv::Scalar(40, 120, 40);
    std::vector<cv::Point> pts;
    for (const auto& v : a.tcp_path_W) pts.push_back(px(v.head<2>()));
    cv::polylines(img, pts, false, col, 1, cv::LINE_AA);
    const cv::Point label = a.kind == ActionKind::PickUp ? pts.back() : px(a.X_WO_put.translation().head<2>());
    cv::putText(img, std::to_string(step), label + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_AA);
  }
  // Base poses.
  auto drawBase = [&](const Pose2D& b, cv::Scalar col) {
    cv::circle(img, px(Vec2(b.x, b.y)), static_cast<int>(0.3 * ppm), col, 1, cv::LINE_AA);
    cv::arrowedLine(img, px(Vec2(b.x, b.y)), px(Vec2(b.x + 0.25 * std::cos(b.yaw), b.y + 0.25 * std::sin(b.yaw))), col, 1, cv::LINE_AA);
  };
  drawBase(p.initial.base, cv::Scalar(80, 80, 80));
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::MoveBase && !a.base_trajectory.empty()) drawBase(a.base_to, cv::Scalar(0, 110, 200));
  std::ostringstream title;
  title << toString(p.method) << ": " << toString(p.status) << ", target " << p.target_id << ", "
        << p.stats.obstacles_moved << " moved, " << p.stats.moved_twice_or_more << " twice, " << p.actions.size()
        << " actions";
  cv::putText(img, title.str(), cv::Point(8, H - 14), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  writeFileAtomic(png, encodePng(img.ptr(), img.cols, img.rows, img.step[0], PixelFormat::Bgr8));
}

}  // namespace octoclear::tamp
