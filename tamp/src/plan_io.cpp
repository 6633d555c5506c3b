#include "octoclear/tamp/plan_io.h"

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "octoclear/tamp/problem.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/scene_io.h"
#include "json_field.h"

namespace octoclear::tamp {
namespace {

using nlohmann::ordered_json;
using Json = json_field::Json;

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

// Reading: every value is checked for its type and range before it is converted (the JSON
// field reader), so that no JSON library exception and no out-of-range conversion escapes: a
// malformed plan.json is an octoclear::Error naming the file and the field.
using json_field::Field;

std::string fmt(double v) { return json_field::formatNumber(v); }

/// Member `key` of the object `f`: required.
Field at(const Field& f, const char* key) { return f.get(key); }

/// Member `key` of the object `f`, or nothing when it is absent.
std::optional<Field> opt(const Field& f, const char* key) { return f.find(key); }

/// A coordinate in W (or a distance), metres: within the scenes' own bound.
double coordinate(const Field& f) {
  const double v = f.number();
  if (!(std::abs(v) <= world_model::kMaxSceneExtentM))
    f.fail("the coordinate " + fmt(v) + " m is beyond +-" + fmt(world_model::kMaxSceneExtentM) + " m");
  return v;
}

/// A joint value or an angle (radians or metres): within +-kMaxPlanJointValue.
double joint(const Field& f) {
  const double v = f.number();
  if (!(std::abs(v) <= kMaxPlanJointValue))
    f.fail("the value " + fmt(v) + " is beyond +-" + fmt(kMaxPlanJointValue) + " (a joint value or an angle)");
  return v;
}

/// A unit-free part of a quaternion: any finite number (the quaternion is normalised).
double component(const Field& f) {
  const double v = f.number();
  if (!(std::abs(v) <= 1e6)) f.fail("the quaternion component " + fmt(v) + " is beyond +-1e6");
  return v;
}

/// An optional counter of the statistics (`absent` when it is not there).
template <class Int>
Int count(const Field& f, const char* key, Int absent = 0) {
  const auto v = opt(f, key);
  return v ? v->integer<Int>() : absent;
}

Pose pose(const Field& f) {
  const Field p = at(f, "position"), q = at(f, "quaternion_wxyz");
  if (!p.json().is_array() || p.json().size() != 3) p.expected("[x, y, z]");
  if (!q.json().is_array() || q.json().size() != 4) q.expected("[w, x, y, z]");
  Pose X = Pose::Identity();
  X.translation() = Vec3(coordinate(p.at(0)), coordinate(p.at(1)), coordinate(p.at(2)));
  Eigen::Quaterniond quat(component(q.at(0)), component(q.at(1)), component(q.at(2)), component(q.at(3)));
  if (quat.norm() < 1e-9) q.fail("zero quaternion");
  X.linear() = quat.normalized().toRotationMatrix();
  return X;
}

Pose2D pose2(const Field& f) { return Pose2D{coordinate(at(f, "x")), coordinate(at(f, "y")), joint(at(f, "yaw"))}; }

std::vector<double> configuration(const Field& f) {
  std::vector<double> v;
  for (const Field& x : f.items("joint values")) v.push_back(joint(x));
  return v;
}

ArmTrajectory arm(const Field& f) {
  ArmTrajectory t;
  for (const Field& q : f.items("configurations")) t.waypoints.push_back(configuration(q));
  return t;
}

BaseTrajectory base(const Field& f) {
  BaseTrajectory t;
  for (const Field& p : f.items("[x, y, yaw]")) {
    if (!p.json().is_array() || p.json().size() != 3) p.expected("[x, y, yaw]");
    t.waypoints.push_back({coordinate(p.at(0)), coordinate(p.at(1)), joint(p.at(2))});
  }
  return t;
}

void contact(const Field& x, const char* key, ArmTrajectory& t) {
  const auto c = opt(x, key);
  if (!c) return;
  const Json& v = c->json();
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer())
    c->expected("[begin, end] waypoint indices");
  t.contact_begin = c->at(0).integer<int>();
  t.contact_end = c->at(1).integer<int>();
}

int objectId(const Field& f) { return f.integer<int>(); }

WorldState state(const Field& f) {
  WorldState w;
  w.base = pose2(at(f, "base"));
  w.arm_q = configuration(at(f, "arm_q"));
  const Field h = at(f, "held");
  if (!h.isNull()) {
    w.held_id = objectId(h);
    w.X_GO = pose(at(f, "X_GO"));
  }
  for (const Field& o : at(f, "objects").items("objects")) w.X_WO[objectId(at(o, "id"))] = pose(at(o, "pose"));
  return w;
}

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
  OCTOCLEAR_JSON_PUT_MEMBERS(st, s, obstacles_moved, moved_twice_or_more, obstacle_moves, replanning_rounds,
                             task_planner_calls, motion_planner_calls, path_reuses, ngr_relaxed,
                             put_down_blockers_learned, motion_rejected, obstruction_rechecks,
                             cycles_broken, paths_around_cleared, obstructions_dropped, base_moves_merged,
                             grasp_base_queries, grasp_bases_chosen, actions);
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

namespace {

/// One entry of "actions".
PlanAction readAction(const Field& x) {
  PlanAction a;
  const Field name = at(x, "name");
  a.name = name.string();
  bool kind_ok = false;
  for (ActionKind k : {ActionKind::MoveBase, ActionKind::PickUp, ActionKind::PutDownGeneral, ActionKind::PutDownForClearance})
    if (a.name == toString(k)) {
      a.kind = k;
      kind_ok = true;
    }
  if (!kind_ok) name.fail("unknown action \"" + a.name + "\"");
  a.args = at(x, "args").strings();
  a.round = count<int>(x, "round");
  if (a.kind == ActionKind::MoveBase) {
    a.base_from = pose2(at(x, "base_from"));
    a.base_to = pose2(at(x, "base_to"));
    a.base_trajectory = base(at(x, "base_trajectory"));
    if (const auto t = opt(x, "arm_trajectory")) a.arm_trajectory = arm(*t);
  } else {
    a.object_id = objectId(at(x, "object"));
    if (a.kind == ActionKind::PutDownForClearance) a.blocked_id = objectId(at(x, "blocked_object"));
    a.base = pose2(at(x, "base"));
    if (a.kind == ActionKind::PickUp) {
      const Field g = at(x, "grasp");
      a.grasp_index = at(g, "index").integer<int>();
      a.grasp_kind = at(g, "kind").string();
      a.X_OG = pose(at(g, "X_OG"));
    } else {
      a.X_WO_put = pose(at(x, "put_down_pose"));
      if (const auto r = opt(x, "put_down_region")) {
        const std::string region = r->string();
        try {
          a.put_down_region = putDownRegionFromString(region);
        } catch (const Error& e) {
          r->fail(e.what());
        }
      }
      a.retreat_trajectory = arm(at(x, "retreat_trajectory"));
      contact(x, "retreat_contact", a.retreat_trajectory);
    }
    a.X_WG = pose(at(x, "X_WG"));
    a.arm_trajectory = arm(at(x, "arm_trajectory"));
    contact(x, "arm_contact", a.arm_trajectory);
    if (const auto tcp = opt(x, "tcp_path_W")) {
      for (const Field& v : tcp->items("[x, y, z]")) {
        if (!v.json().is_array() || v.json().size() != 3) v.expected("[x, y, z]");
        a.tcp_path_W.emplace_back(coordinate(v.at(0)), coordinate(v.at(1)), coordinate(v.at(2)));
      }
    }
  }
  a.after = state(at(x, "state_after"));
  return a;
}

/// The "stats" object; absent counters are 0.
PlanStats readStats(const Field& s) {
  PlanStats t;
  t.obstacles_moved = count<int>(s, "obstacles_moved");
  t.moved_twice_or_more = count<int>(s, "moved_twice_or_more");
  t.obstacle_moves = count<int>(s, "obstacle_moves");
  t.replanning_rounds = count<int>(s, "replanning_rounds");
  t.task_planner_calls = count<int>(s, "task_planner_calls");
  t.motion_planner_calls = count<long>(s, "motion_planner_calls");
  t.path_reuses = count<int>(s, "path_reuses");
  t.ngr_relaxed = count<int>(s, "ngr_relaxed");
  t.put_down_blockers_learned = count<int>(s, "put_down_blockers_learned");
  t.motion_rejected = count<int>(s, "motion_rejected");
  t.obstruction_rechecks = count<int>(s, "obstruction_rechecks");
  t.cycles_broken = count<int>(s, "cycles_broken");
  t.paths_around_cleared = count<int>(s, "paths_around_cleared");
  t.obstructions_dropped = count<int>(s, "obstructions_dropped");
  t.base_moves_merged = count<int>(s, "base_moves_merged");
  t.grasp_base_queries = count<int>(s, "grasp_base_queries");
  t.grasp_bases_chosen = count<int>(s, "grasp_bases_chosen");
  t.actions = count<int>(s, "actions");
  if (const auto tj = opt(s, "time_s")) {
    auto seconds = [&](const char* key) {
      const auto v = opt(*tj, key);
      return v ? v->number() : 0.0;
    };
    t.task_planning_s = seconds("task_planning");
    t.motion_planning_s = seconds("motion_planning");
    t.pose_generation_s = seconds("pose_generation");
    t.total_s = seconds("total");
  }
  return t;
}

/// The "rounds" array.
std::vector<RoundRecord> readRounds(const Field& rs) {
  std::vector<RoundRecord> out;
  for (const Field& r : rs.items("rounds")) {
    RoundRecord rr;
    rr.round = count<int>(r, "round");
    rr.planned_actions = count<int>(r, "planned_actions");
    rr.verified_actions = count<int>(r, "verified_actions");
    if (const auto o = opt(r, "outcome")) rr.outcome = o->string();
    if (const auto l = opt(r, "learned")) rr.learned = l->strings();
    out.push_back(rr);
  }
  return out;
}

/// The "optimum" object of an `optimal` run.
OptimumReport readOptimum(const Field& x) {
  OptimumReport o;
  o.lower_bound = count<int>(x, "lower_bound");
  o.upper_bound = count<int>(x, "upper_bound", -1);
  if (const auto v = opt(x, "proven")) o.proven = v->boolean();
  o.closure_objects = count<int>(x, "closure_objects");
  o.alternatives = count<int>(x, "alternatives");
  o.motion_calls = count<long>(x, "motion_calls");
  o.search_nodes = count<long>(x, "search_nodes");
  o.certificate_attempts = count<int>(x, "certificate_attempts");
  if (const auto v = opt(x, "why_not_proven")) o.why_not_proven = v->string();
  return o;
}

PlanResult readPlan(const Field& j) {
  const Field format = at(j, "format");
  if (!format.json().is_string() || format.json().get<std::string>() != kPlanFormat)
    format.expected(std::string("\"") + kPlanFormat + "\"");
  PlanResult p;
  const Field status_field = at(j, "status");
  const std::string status = status_field.string();
  bool known = false;
  for (PlanStatus s : kAllPlanStatuses)
    if (status == toString(s)) {
      p.status = s;
      known = true;
    }
  if (!known) status_field.fail("unknown status \"" + status + "\"");
  if (const auto r = opt(j, "reason")) p.reason = r->string();
  const Field method = at(j, "method");
  const std::string method_name = method.string();
  try {
    p.method = methodFromString(method_name);
  } catch (const Error& e) {
    method.fail(e.what());
  }
  if (const auto m = opt(j, "motion")) p.motion_name = m->string();
  p.target_id = objectId(at(j, "target"));
  if (const auto s = opt(j, "seed")) p.seed = s->unsignedInteger();
  p.initial = state(at(j, "initial_state"));
  for (const Field& a : at(j, "actions").items("actions")) p.actions.push_back(readAction(a));
  if (const auto sj = opt(j, "stats")) p.stats = readStats(*sj);
  if (const auto c = opt(j, "time_capped")) p.time_capped = c->boolean();
  if (const auto a = opt(j, "assumptions")) p.assumptions = a->strings();
  if (const auto rs = opt(j, "rounds")) p.rounds = readRounds(*rs);
  if (const auto oj = opt(j, "optimum")) p.optimum = readOptimum(*oj);
  return p;
}

}  // namespace

PlanResult planFromJson(const std::string& text, const std::string& source) {
  const Json j = json_field::parse(text, source);
  try {
    return readPlan(Field(j, source));
  } catch (const Json::exception& e) {
    // Every field is checked before it is converted; this is a safety net.
    throw Error(source + ": a field has the wrong type or value: " + e.what());
  }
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

}  // namespace octoclear::tamp
