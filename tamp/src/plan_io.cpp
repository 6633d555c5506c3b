#include "octoclear/tamp/plan_io.h"

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "octoclear/tamp/problem.h"
#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"
#include "octoclear/world_model/scene_io.h"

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

// Reading, with errors that name the field. Every value is checked for its type and range
// before it is converted, so that no JSON library exception and no out-of-range conversion
// escapes: a malformed plan.json is an octoclear::Error naming the file and the field.
struct Reader {
  std::string source;
  [[noreturn]] void bad(const std::string& where, const std::string& what) const {
    throw Error(source + ": " + where + ": " + what);
  }
  const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) bad(where, std::string("missing field \"") + key + "\"");
    return j.at(key);
  }
  /// The field `key` of object `j`, or nullptr when it is absent (`j` must be an object).
  const nlohmann::json* opt(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (!j.is_object()) bad(where, "expected an object");
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  const nlohmann::json& array(const nlohmann::json& j, const std::string& where, const char* what) const {
    if (!j.is_array()) bad(where, std::string("expected an array of ") + what);
    return j;
  }
  double num(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_number()) bad(where, "expected a number");
    return j.get<double>();
  }
  /// A coordinate in W (or a distance), metres: within the scenes' own bound.
  double coordinate(const nlohmann::json& j, const std::string& where) const {
    const double v = num(j, where);
    if (!(std::abs(v) <= world_model::kMaxSceneExtentM))
      bad(where, "the coordinate " + fmt(v) + " m is beyond +-" + fmt(world_model::kMaxSceneExtentM) + " m");
    return v;
  }
  /// A joint value or an angle (radians or metres): within +-kMaxPlanJointValue.
  double joint(const nlohmann::json& j, const std::string& where) const {
    const double v = num(j, where);
    if (!(std::abs(v) <= kMaxPlanJointValue))
      bad(where, "the value " + fmt(v) + " is beyond +-" + fmt(kMaxPlanJointValue) + " (a joint value or an angle)");
    return v;
  }
  /// A unit-free part of a quaternion: any finite number (the quaternion is normalised).
  double component(const nlohmann::json& j, const std::string& where) const {
    const double v = num(j, where);
    if (!(std::abs(v) <= 1e6)) bad(where, "the quaternion component " + fmt(v) + " is beyond +-1e6");
    return v;
  }
  /// An integer within [lo, hi] (Int is a signed type of at most 64 bits).
  template <class Int>
  Int integer(const nlohmann::json& j, const std::string& where, Int lo = std::numeric_limits<Int>::min(),
              Int hi = std::numeric_limits<Int>::max()) const {
    if (!j.is_number_integer()) bad(where, "expected an integer");
    bool in_range = false;
    if (j.is_number_unsigned()) {
      in_range = hi >= 0 && j.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi);
    } else {
      const std::int64_t v = j.get<std::int64_t>();
      in_range = v >= static_cast<std::int64_t>(lo) && v <= static_cast<std::int64_t>(hi);
    }
    if (!in_range) bad(where, j.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<Int>(j.get<std::int64_t>());
  }
  /// An optional counter of the statistics (0 when absent).
  template <class Int>
  Int count(const nlohmann::json& j, const char* key, const std::string& where, Int absent = 0) const {
    const auto* v = opt(j, key, where);
    return v ? integer<Int>(*v, where + "." + key) : absent;
  }
  std::string str(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_string()) bad(where, "expected a string");
    return j.get<std::string>();
  }
  bool boolean(const nlohmann::json& j, const std::string& where) const {
    if (!j.is_boolean()) bad(where, "expected true or false");
    return j.get<bool>();
  }
  std::vector<std::string> strings(const nlohmann::json& j, const std::string& where) const {
    std::vector<std::string> out;
    for (const auto& s : array(j, where, "strings")) out.push_back(str(s, where));
    return out;
  }
  Pose pose(const nlohmann::json& j, const std::string& where) const {
    const auto& p = at(j, "position", where);
    const auto& q = at(j, "quaternion_wxyz", where);
    if (!p.is_array() || p.size() != 3) bad(where + ".position", "expected [x, y, z]");
    if (!q.is_array() || q.size() != 4) bad(where + ".quaternion_wxyz", "expected [w, x, y, z]");
    Pose X = Pose::Identity();
    const std::string wp = where + ".position", wq = where + ".quaternion_wxyz";
    X.translation() = Vec3(coordinate(p[0], wp), coordinate(p[1], wp), coordinate(p[2], wp));
    Eigen::Quaterniond quat(component(q[0], wq), component(q[1], wq), component(q[2], wq), component(q[3], wq));
    if (quat.norm() < 1e-9) bad(wq, "zero quaternion");
    X.linear() = quat.normalized().toRotationMatrix();
    return X;
  }
  Pose2D pose2(const nlohmann::json& j, const std::string& where) const {
    return Pose2D{coordinate(at(j, "x", where), where + ".x"), coordinate(at(j, "y", where), where + ".y"),
                  joint(at(j, "yaw", where), where + ".yaw")};
  }
  std::vector<double> configuration(const nlohmann::json& j, const std::string& where) const {
    std::vector<double> v;
    for (const auto& x : array(j, where, "joint values")) v.push_back(joint(x, where));
    return v;
  }
  ArmTrajectory arm(const nlohmann::json& j, const std::string& where) const {
    ArmTrajectory t;
    for (const auto& q : array(j, where, "configurations")) t.waypoints.push_back(configuration(q, where));
    return t;
  }
  BaseTrajectory base(const nlohmann::json& j, const std::string& where) const {
    BaseTrajectory t;
    for (const auto& p : array(j, where, "[x, y, yaw]")) {
      if (!p.is_array() || p.size() != 3) bad(where, "expected [x, y, yaw]");
      t.waypoints.push_back({coordinate(p[0], where), coordinate(p[1], where), joint(p[2], where)});
    }
    return t;
  }
  void contact(const nlohmann::json& x, const char* key, const std::string& where, ArmTrajectory& t) const {
    const auto* c = opt(x, key, where);
    if (!c) return;
    if (!c->is_array() || c->size() != 2 || !(*c)[0].is_number_integer() || !(*c)[1].is_number_integer())
      bad(where + "." + key, "expected [begin, end] waypoint indices");
    t.contact_begin = integer<int>((*c)[0], where + "." + key);
    t.contact_end = integer<int>((*c)[1], where + "." + key);
  }
  int objectId(const nlohmann::json& j, const std::string& where) const {
    return integer<int>(j, where, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  }
  WorldState state(const nlohmann::json& j, const std::string& where) const {
    WorldState w;
    w.base = pose2(at(j, "base", where), where + ".base");
    w.arm_q = configuration(at(j, "arm_q", where), where + ".arm_q");
    const auto& h = at(j, "held", where);
    if (!h.is_null()) {
      w.held_id = objectId(h, where + ".held");
      w.X_GO = pose(at(j, "X_GO", where), where + ".X_GO");
    }
    for (const auto& o : array(at(j, "objects", where), where + ".objects", "objects")) {
      const int id = objectId(at(o, "id", where + ".objects"), where + ".objects.id");
      w.X_WO[id] = pose(at(o, "pose", where + ".objects"), where + ".objects[" + std::to_string(id) + "]");
    }
    return w;
  }
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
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

namespace {

/// One entry of "actions" (x), at `where` ("actions[i]").
PlanAction readAction(const nlohmann::json& x, const std::string& where, const Reader& rd) {
  PlanAction a;
  a.name = rd.str(rd.at(x, "name", where), where + ".name");
  bool kind_ok = false;
  for (ActionKind k : {ActionKind::MoveBase, ActionKind::PickUp, ActionKind::PutDownGeneral, ActionKind::PutDownForClearance})
    if (a.name == toString(k)) {
      a.kind = k;
      kind_ok = true;
    }
  if (!kind_ok) rd.bad(where + ".name", "unknown action \"" + a.name + "\"");
  a.args = rd.strings(rd.at(x, "args", where), where + ".args");
  a.round = rd.count<int>(x, "round", where);
  if (a.kind == ActionKind::MoveBase) {
    a.base_from = rd.pose2(rd.at(x, "base_from", where), where + ".base_from");
    a.base_to = rd.pose2(rd.at(x, "base_to", where), where + ".base_to");
    a.base_trajectory = rd.base(rd.at(x, "base_trajectory", where), where + ".base_trajectory");
    if (const auto* t = rd.opt(x, "arm_trajectory", where)) a.arm_trajectory = rd.arm(*t, where + ".arm_trajectory");
  } else {
    a.object_id = rd.objectId(rd.at(x, "object", where), where + ".object");
    if (a.kind == ActionKind::PutDownForClearance)
      a.blocked_id = rd.objectId(rd.at(x, "blocked_object", where), where + ".blocked_object");
    a.base = rd.pose2(rd.at(x, "base", where), where + ".base");
    if (a.kind == ActionKind::PickUp) {
      const auto& g = rd.at(x, "grasp", where);
      a.grasp_index = rd.integer<int>(rd.at(g, "index", where + ".grasp"), where + ".grasp.index");
      a.grasp_kind = rd.str(rd.at(g, "kind", where + ".grasp"), where + ".grasp.kind");
      a.X_OG = rd.pose(rd.at(g, "X_OG", where + ".grasp"), where + ".grasp.X_OG");
    } else {
      a.X_WO_put = rd.pose(rd.at(x, "put_down_pose", where), where + ".put_down_pose");
      if (const auto* r = rd.opt(x, "put_down_region", where)) {
        try {
          a.put_down_region = putDownRegionFromString(rd.str(*r, where + ".put_down_region"));
        } catch (const Error& e) {
          if (!r->is_string()) throw;
          rd.bad(where + ".put_down_region", e.what());
        }
      }
      a.retreat_trajectory = rd.arm(rd.at(x, "retreat_trajectory", where), where + ".retreat_trajectory");
      rd.contact(x, "retreat_contact", where, a.retreat_trajectory);
    }
    a.X_WG = rd.pose(rd.at(x, "X_WG", where), where + ".X_WG");
    a.arm_trajectory = rd.arm(rd.at(x, "arm_trajectory", where), where + ".arm_trajectory");
    rd.contact(x, "arm_contact", where, a.arm_trajectory);
    if (const auto* tcp = rd.opt(x, "tcp_path_W", where)) {
      const std::string wt = where + ".tcp_path_W";
      for (const auto& v : rd.array(*tcp, wt, "[x, y, z]")) {
        if (!v.is_array() || v.size() != 3) rd.bad(wt, "expected [x, y, z]");
        a.tcp_path_W.emplace_back(rd.coordinate(v[0], wt), rd.coordinate(v[1], wt), rd.coordinate(v[2], wt));
      }
    }
  }
  a.after = rd.state(rd.at(x, "state_after", where), where + ".state_after");
  return a;
}

/// The "stats" object (s); absent counters are 0.
PlanStats readStats(const nlohmann::json& s, const Reader& rd) {
  const std::string w = "stats";
  PlanStats t;
  t.obstacles_moved = rd.count<int>(s, "obstacles_moved", w);
  t.moved_twice_or_more = rd.count<int>(s, "moved_twice_or_more", w);
  t.obstacle_moves = rd.count<int>(s, "obstacle_moves", w);
  t.replanning_rounds = rd.count<int>(s, "replanning_rounds", w);
  t.task_planner_calls = rd.count<int>(s, "task_planner_calls", w);
  t.motion_planner_calls = rd.count<long>(s, "motion_planner_calls", w);
  t.path_reuses = rd.count<int>(s, "path_reuses", w);
  t.ngr_relaxed = rd.count<int>(s, "ngr_relaxed", w);
  t.put_down_blockers_learned = rd.count<int>(s, "put_down_blockers_learned", w);
  t.motion_rejected = rd.count<int>(s, "motion_rejected", w);
  t.obstruction_rechecks = rd.count<int>(s, "obstruction_rechecks", w);
  t.cycles_broken = rd.count<int>(s, "cycles_broken", w);
  t.paths_around_cleared = rd.count<int>(s, "paths_around_cleared", w);
  t.obstructions_dropped = rd.count<int>(s, "obstructions_dropped", w);
  t.base_moves_merged = rd.count<int>(s, "base_moves_merged", w);
  t.grasp_base_queries = rd.count<int>(s, "grasp_base_queries", w);
  t.grasp_bases_chosen = rd.count<int>(s, "grasp_bases_chosen", w);
  t.actions = rd.count<int>(s, "actions", w);
  if (const auto* tj = rd.opt(s, "time_s", w)) {
    const std::string wt = "stats.time_s";
    auto seconds = [&](const char* key) {
      const auto* v = rd.opt(*tj, key, wt);
      return v ? rd.num(*v, wt + "." + key) : 0.0;
    };
    t.task_planning_s = seconds("task_planning");
    t.motion_planning_s = seconds("motion_planning");
    t.pose_generation_s = seconds("pose_generation");
    t.total_s = seconds("total");
  }
  return t;
}

/// The "rounds" array (rs).
std::vector<RoundRecord> readRounds(const nlohmann::json& rs, const Reader& rd) {
  std::vector<RoundRecord> out;
  for (const auto& r : rd.array(rs, "rounds", "rounds")) {
    const std::string w = "rounds[" + std::to_string(out.size()) + "]";
    RoundRecord rr;
    rr.round = rd.count<int>(r, "round", w);
    rr.planned_actions = rd.count<int>(r, "planned_actions", w);
    rr.verified_actions = rd.count<int>(r, "verified_actions", w);
    if (const auto* o = rd.opt(r, "outcome", w)) rr.outcome = rd.str(*o, w + ".outcome");
    if (const auto* l = rd.opt(r, "learned", w)) rr.learned = rd.strings(*l, w + ".learned");
    out.push_back(rr);
  }
  return out;
}

/// The "optimum" object (x) of an `optimal` run.
OptimumReport readOptimum(const nlohmann::json& x, const Reader& rd) {
  const std::string w = "optimum";
  OptimumReport o;
  o.lower_bound = rd.count<int>(x, "lower_bound", w);
  o.upper_bound = rd.count<int>(x, "upper_bound", w, -1);
  if (const auto* v = rd.opt(x, "proven", w)) o.proven = rd.boolean(*v, w + ".proven");
  o.closure_objects = rd.count<int>(x, "closure_objects", w);
  o.alternatives = rd.count<int>(x, "alternatives", w);
  o.motion_calls = rd.count<long>(x, "motion_calls", w);
  o.search_nodes = rd.count<long>(x, "search_nodes", w);
  o.certificate_attempts = rd.count<int>(x, "certificate_attempts", w);
  if (const auto* v = rd.opt(x, "why_not_proven", w)) o.why_not_proven = rd.str(*v, w + ".why_not_proven");
  return o;
}

PlanResult readPlan(const nlohmann::json& j, const Reader& rd) {
  const auto& fmt = rd.at(j, "format", "top level");
  if (!fmt.is_string() || fmt.get<std::string>() != kPlanFormat)
    rd.bad("format", std::string("expected \"") + kPlanFormat + "\"");
  PlanResult p;
  const std::string status = rd.str(rd.at(j, "status", "top level"), "status");
  bool known = false;
  for (PlanStatus s : kAllPlanStatuses)
    if (status == toString(s)) {
      p.status = s;
      known = true;
    }
  if (!known) rd.bad("status", "unknown status \"" + status + "\"");
  if (const auto* r = rd.opt(j, "reason", "top level")) p.reason = rd.str(*r, "reason");
  try {
    p.method = methodFromString(rd.str(rd.at(j, "method", "top level"), "method"));
  } catch (const Error& e) {
    rd.bad("method", e.what());
  }
  if (const auto* m = rd.opt(j, "motion", "top level")) p.motion_name = rd.str(*m, "motion");
  p.target_id = rd.objectId(rd.at(j, "target", "top level"), "target");
  if (const auto* s = rd.opt(j, "seed", "top level")) {
    if (!s->is_number_unsigned()) rd.bad("seed", "expected an unsigned 64-bit integer");
    p.seed = s->get<std::uint64_t>();
  }
  p.initial = rd.state(rd.at(j, "initial_state", "top level"), "initial_state");
  const auto& acts = rd.array(rd.at(j, "actions", "top level"), "actions", "actions");
  for (std::size_t i = 0; i < acts.size(); ++i)
    p.actions.push_back(readAction(acts[i], "actions[" + std::to_string(i) + "]", rd));
  if (const auto* sj = rd.opt(j, "stats", "top level")) p.stats = readStats(*sj, rd);
  if (const auto* c = rd.opt(j, "time_capped", "top level")) p.time_capped = rd.boolean(*c, "time_capped");
  if (const auto* a = rd.opt(j, "assumptions", "top level")) p.assumptions = rd.strings(*a, "assumptions");
  if (const auto* rs = rd.opt(j, "rounds", "top level")) p.rounds = readRounds(*rs, rd);
  if (const auto* oj = rd.opt(j, "optimum", "top level")) p.optimum = readOptimum(*oj, rd);
  return p;
}

}  // namespace

PlanResult planFromJson(const std::string& text, const std::string& source) {
  const Reader rd{source};
  checkJsonText(text, source);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
  try {
    return readPlan(j, rd);
  } catch (const nlohmann::json::exception& e) {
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
