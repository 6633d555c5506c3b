// The TaskPlanner of the TAMP loop on top of the embedded PDDL planner (octoclear::pddl, tamp/pddl).
#include <algorithm>
#include <optional>

#include "octoclear/pddl/parser.h"
#include "octoclear/pddl/planner.h"
#include "octoclear/pddl/validator.h"
#include "octoclear/tamp/task_planner.h"

namespace octoclear::tamp {
namespace {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

class EmbeddedTaskPlanner : public TaskPlanner {
 public:
  TaskPlan solve(const std::string& domain_pddl, const std::string& problem_pddl, double timeout_s) override {
    if (!domain_ || domain_text_ != domain_pddl) {
      domain_ = pddl::parseDomain(domain_pddl, "clearance.pddl");
      domain_text_ = domain_pddl;
    }
    const pddl::Problem problem = pddl::parseProblem(problem_pddl, "problem.pddl", *domain_);
    pddl::SearchConfig cfg;
    cfg.planner = "ff";
    cfg.timeout_s = timeout_s;
    const pddl::SolveResult r = pddl::solve(*domain_, problem, cfg);
    TaskPlan out;
    out.message = r.message;
    switch (r.status) {
      case pddl::SolveStatus::Solved: out.status = TaskPlan::Status::Solved; break;
      case pddl::SolveStatus::Unsolvable: out.status = TaskPlan::Status::Unsolvable; return out;
      case pddl::SolveStatus::Timeout: out.status = TaskPlan::Status::Timeout; return out;
      default: out.status = TaskPlan::Status::Failed; return out;
    }
    const pddl::ValidationResult v = pddl::validatePlan(*domain_, problem, r.plan);
    if (!v.valid) {
      out.status = TaskPlan::Status::Failed;
      out.message = "the task plan does not validate: " + v.reason;
      return out;
    }
    for (const auto& s : r.plan) {
      GroundAction a;
      a.name = upper(s.action);
      for (const auto& x : s.args) a.args.push_back(upper(x));
      out.steps.push_back(std::move(a));
    }
    return out;
  }

 private:
  std::optional<pddl::Domain> domain_;
  std::string domain_text_;
};

}  // namespace

std::unique_ptr<TaskPlanner> makeEmbeddedTaskPlanner() { return std::make_unique<EmbeddedTaskPlanner>(); }

}  // namespace octoclear::tamp
