#pragma once
/// The task planner as the TAMP loop sees it: PDDL text in, a sequence of ground actions out.
/// The embedded FF-style planner (pddl/) is the default; tests may script one.
#include <memory>
#include <string>
#include <vector>

namespace octoclear::tamp {

/// One ground action of a task plan; names and arguments in upper case.
struct GroundAction {
  std::string name;
  std::vector<std::string> args;
};

/// The answer of the task planner.
struct TaskPlan {
  enum class Status { Solved, Unsolvable, Timeout, Failed };
  Status status = Status::Failed;
  std::vector<GroundAction> steps;
  std::string message;   ///< why, when not solved
};

/// "solved", "unsolvable", "timeout", "failed".
const char* toString(TaskPlan::Status s);

/// The task planner the loop calls once per round.
class TaskPlanner {
 public:
  virtual ~TaskPlanner() = default;
  /// Solves the problem `problem_pddl` of domain `domain_pddl` within `timeout_s` seconds.
  /// Expected failures are statuses; a PDDL syntax error throws octoclear::Error.
  virtual TaskPlan solve(const std::string& domain_pddl, const std::string& problem_pddl,
                         double timeout_s) = 0;
};

/// The embedded planner of octoclear::pddl (FF heuristic, enforced hill-climbing, then greedy
/// best-first search). Each returned plan is checked by the pddl validator before it is used.
std::unique_ptr<TaskPlanner> makeEmbeddedTaskPlanner();

}  // namespace octoclear::tamp
