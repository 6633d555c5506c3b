#include "octoclear/tamp/problem.h"

#include <algorithm>
#include <sstream>

namespace octoclear::tamp {

namespace refs {
std::string object(int id) { return "OBJECT" + std::to_string(id); }
std::string initialLocation(int id) { return "LOC_OBJECT" + std::to_string(id); }
std::string graspBase(int id) { return "ROBOT_GP_OBJECT" + std::to_string(id); }
std::string baseMotionToGrasp(int id) { return "ROBOT_MP_OBJECT" + std::to_string(id); }
std::string graspPose(int id) { return "LARM_GP_OBJECT" + std::to_string(id); }
std::string armMotionToGrasp(int id) { return "LARM_MP_OBJECT" + std::to_string(id); }
std::string putDownLocation(int id, int k) {
  std::string s = "TABLE1_LOC" + std::to_string(id);
  if (k >= 2) s += "_" + std::to_string(k);
  return s;
}
std::string goalLocation(int id) { return "TABLE1_GOAL_OBJECT" + std::to_string(id); }
std::string putDownBase(const std::string& loc) { return "ROBOT_PDP_" + loc; }
std::string baseMotionToPutDown(const std::string& loc) { return "ROBOT_MP_" + loc; }
std::string putDownPose(const std::string& loc) { return "LARM_PDP_" + loc; }
std::string armMotionToPutDown(const std::string& loc) { return "LARM_MP_" + loc; }
std::optional<int> objectId(const std::string& s) {
  std::string u = s;
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
  if (u.rfind("OBJECT", 0) != 0 || u.size() == 6) return std::nullopt;
  for (std::size_t i = 6; i < u.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(u[i]))) return std::nullopt;
  return std::stoi(u.substr(6));
}
}  // namespace refs

SymbolicState SymbolicState::initial(const world_model::Scene& scene) {
  SymbolicState s;
  for (const auto& o : scene.objects) s.location[o.id] = refs::initialLocation(o.id);
  return s;
}

std::string SymbolicState::nextPutDownLocation(int id) const {
  auto it = put_downs.find(id);
  return refs::putDownLocation(id, (it == put_downs.end() ? 0 : it->second) + 1);
}

std::string generateProblem(const world_model::Scene& scene, const SymbolicState& st,
                            const GoalSpec& goal, const std::string& name) {
  std::vector<int> ids;
  for (const auto& o : scene.objects) ids.push_back(o.id);
  std::sort(ids.begin(), ids.end());

  // Objects that may need to be put down: the target when it goes to a goal region, and every
  // object known to obstruct something (or to be an obstacle), plus the one held.
  std::set<int> movers(st.obstacles.begin(), st.obstacles.end());
  for (const auto& [b, t, o] : st.obstructs) movers.insert(b);
  if (st.held) movers.insert(*st.held);
  std::map<int, std::string> put_loc;  // object -> location symbol of its next put-down
  for (int id : movers)
    put_loc[id] = (goal.place_in_goal_region && id == goal.target_id) ? refs::goalLocation(id)
                                                                      : st.nextPutDownLocation(id);
  if (goal.place_in_goal_region) put_loc[goal.target_id] = refs::goalLocation(goal.target_id);

  std::set<std::string> locations, base_poses, arm_poses, trajs;
  for (const auto& [id, loc] : st.location) locations.insert(loc);
  for (const auto& [id, loc] : put_loc) locations.insert(loc);
  for (const auto& [l, o, t] : st.clearance) locations.insert(l);
  base_poses.insert(refs::kRobotInit);
  base_poses.insert(st.robot_at);
  // Base poses a MoveBase can go to, each with its trajectory reference.
  std::vector<std::pair<std::string, std::string>> base_targets;
  for (int id : ids) base_targets.emplace_back(refs::graspBase(id), refs::baseMotionToGrasp(id));
  for (const auto& [id, loc] : put_loc)
    base_targets.emplace_back(refs::putDownBase(loc), refs::baseMotionToPutDown(loc));
  for (const auto& b : base_targets) base_poses.insert(b.first);

  std::vector<std::string> facts;
  auto fact = [&](std::string f) { facts.push_back(std::move(f)); };
  fact("(hasGripper " + std::string(refs::kArm) + " " + refs::kGripper + ")");
  fact("(robotAt " + st.robot_at + ")");
  if (st.held) fact("(graspedBy " + refs::object(*st.held) + " " + refs::kGripper + ")");
  else fact(std::string("(empty ") + refs::kGripper + ")");
  for (const auto& [id, loc] : st.location) {
    fact("(objectAt " + refs::object(id) + " " + loc + ")");
    fact("(isGrasp " + refs::graspPose(id) + " " + refs::object(id) + " " + loc + ")");
  }
  for (int id : ids) {
    arm_poses.insert(refs::graspPose(id));
    trajs.insert(refs::armMotionToGrasp(id));
    fact("(isMotion " + refs::armMotionToGrasp(id) + " " + refs::graspBase(id) + " " +
         refs::graspPose(id) + ")");
  }
  for (const auto& [id, loc] : put_loc) {
    arm_poses.insert(refs::putDownPose(loc));
    trajs.insert(refs::armMotionToPutDown(loc));
    fact("(isPlacementLocation " + loc + " " + refs::object(id) + ")");
    fact("(isGrasp " + refs::putDownPose(loc) + " " + refs::object(id) + " " + loc + ")");
    fact("(isMotion " + refs::armMotionToPutDown(loc) + " " + refs::putDownBase(loc) + " " +
         refs::putDownPose(loc) + ")");
  }
  if (goal.place_in_goal_region) fact("(inGoalRegion " + refs::goalLocation(goal.target_id) + ")");
  // Base motions. Between the base poses of the objects the state mentions (the target, the
  // obstacles, the objects known to obstruct something, the held one) every move is offered;
  // the grasp base of any other object is offered from the initial and the current pose only.
  // This keeps the grounded task small (a few hundred moves at 40 objects instead of
  // thousands) and loses no plan: an object nobody knows to be in the way is only ever picked
  // as the first thing the robot does from where it stands.
  std::set<int> relevant = movers;
  relevant.insert(goal.target_id);
  std::set<std::string> hubs{refs::kRobotInit, st.robot_at};
  for (int id : relevant) hubs.insert(refs::graspBase(id));
  for (const auto& [id, loc] : put_loc) hubs.insert(refs::putDownBase(loc));
  for (const auto& [to, traj] : base_targets) {
    bool from_hubs_only = true;
    if (to.rfind("ROBOT_GP_", 0) == 0) {
      const auto id = refs::objectId(to.substr(9));
      from_hubs_only = id && relevant.count(*id);
    }
    trajs.insert(traj);
    if (from_hubs_only) {
      for (const auto& from : hubs)
        if (from != to) fact("(isMotion " + traj + " " + from + " " + to + ")");
    } else {
      for (const auto& from : {std::string(refs::kRobotInit), st.robot_at})
        if (from != to) fact("(isMotion " + traj + " " + from + " " + to + ")");
    }
  }
  for (int o : st.obstacles) fact("(obstacle " + refs::object(o) + ")");
  for (const auto& [b, t, o] : st.obstructs) {
    trajs.insert(t);
    fact("(obstructs " + refs::object(b) + " " + t + " " + refs::object(o) + ")");
  }
  for (const auto& [l, o, t] : st.clearance)
    fact("(isClearanceLocation " + l + " " + refs::object(o) + " " + refs::object(t) + ")");

  std::ostringstream out;
  out << "; octoclear clearance problem: " << name << "\n";
  out << "(define (problem " << name << ")\n  (:domain clearance)\n  (:objects\n";
  auto line = [&](const std::vector<std::string>& syms, const char* type) {
    if (syms.empty()) return;
    out << "   ";
    for (const auto& s : syms) out << " " << s;
    out << " - " << type << "\n";
  };
  std::vector<std::string> objs;
  for (int id : ids) objs.push_back(refs::object(id));
  line(objs, "movable");
  line({refs::kGripper}, "gripper");
  line({refs::kArm}, "arm");
  std::vector<std::string> poses(base_poses.begin(), base_poses.end());
  poses.insert(poses.end(), arm_poses.begin(), arm_poses.end());
  line(poses, "pose");
  line(std::vector<std::string>(trajs.begin(), trajs.end()), "traj");
  line(std::vector<std::string>(locations.begin(), locations.end()), "location");
  out << "  )\n  (:init\n";
  for (const auto& f : facts) out << "    " << f << "\n";
  out << "  )\n  (:goal ";
  if (goal.place_in_goal_region)
    out << "(objectAt " << refs::object(goal.target_id) << " " << refs::goalLocation(goal.target_id) << ")";
  else
    out << "(graspedBy " << refs::object(goal.target_id) << " " << refs::kGripper << ")";
  out << ")\n)\n";
  return out.str();
}

}  // namespace octoclear::tamp
