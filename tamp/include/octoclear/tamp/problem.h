#pragma once
/// The symbolic side of the clearance problem: the state the task planner sees (paper 3.2),
/// the references that stand for poses, trajectories and locations, named in the paper's
/// style (ROBOT_GP_OBJECT36, LARM_MP_OBJECT36, TABLE1_LOC36), and the generation of the PDDL
/// problem of one replanning round from it.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "octoclear/world_model/scene.h"

namespace octoclear::tamp {

/// Reference names. Every symbol is upper case, as in the paper's Fig. 13.
namespace refs {
inline constexpr const char* kGripper = "LGRIPPER";
inline constexpr const char* kArm = "LARM";
inline constexpr const char* kRobotInit = "ROBOT_INIT_LOC";
std::string object(int id);                ///< OBJECT36
std::string initialLocation(int id);       ///< LOC_OBJECT36: where object 36 stands at first
std::string graspBase(int id);             ///< ROBOT_GP_OBJECT36: base pose to grasp it
std::string baseMotionToGrasp(int id);     ///< ROBOT_MP_OBJECT36
std::string graspPose(int id);             ///< LARM_GP_OBJECT36
std::string armMotionToGrasp(int id);      ///< LARM_MP_OBJECT36
/// The k-th put-down location of object id (k >= 1): TABLE1_LOC36, TABLE1_LOC36_2, ...
std::string putDownLocation(int id, int k);
std::string goalLocation(int id);          ///< TABLE1_GOAL_OBJECT36 (goal region)
std::string putDownBase(const std::string& loc);        ///< ROBOT_PDP_<loc>
std::string baseMotionToPutDown(const std::string& loc);///< ROBOT_MP_<loc>
std::string putDownPose(const std::string& loc);        ///< LARM_PDP_<loc>
std::string armMotionToPutDown(const std::string& loc); ///< LARM_MP_<loc>
/// Object id of an OBJECT<id> symbol; nullopt for other symbols.
std::optional<int> objectId(const std::string& symbol);
}  // namespace refs

/// The symbolic state of a round (what the initial state of its PDDL problem says).
struct SymbolicState {
  std::string robot_at = refs::kRobotInit;
  std::optional<int> held;                        ///< object in LGRIPPER
  std::map<int, std::string> location;            ///< objects on the table -> location symbol
  std::map<int, int> put_downs;                   ///< put-downs done so far per object
  std::set<int> obstacles;                        ///< obstacle(o)
  std::set<std::tuple<int, std::string, int>> obstructs;  ///< obstructs(blocker, traj, object)
  std::set<std::tuple<std::string, int, int>> clearance;  ///< isClearanceLocation(loc, obs, tar)

  /// The first state: every object at its initial location, nothing known about obstacles.
  static SymbolicState initial(const world_model::Scene& scene);
  /// The location symbol of the next put-down of object id.
  std::string nextPutDownLocation(int id) const;
};

/// What the goal asks.
struct GoalSpec {
  int target_id = -1;
  bool place_in_goal_region = false;   ///< goal: the target put down at goalLocation(target)
};

/// The PDDL problem text of one round: objects (typed), references, the state's facts and the
/// goal. Objects that get put-down references: the target (goal region) and every object that
/// the state knows to obstruct something. Deterministic (sorted). `name` is the problem name.
std::string generateProblem(const world_model::Scene& scene, const SymbolicState& state,
                            const GoalSpec& goal, const std::string& name);

/// The clearance domain's PDDL text (tamp/domains/clearance.pddl, compiled in).
const std::string& clearanceDomainText();

}  // namespace octoclear::tamp
