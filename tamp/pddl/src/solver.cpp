// solve() and GroundedTask: grounding once, searching many times.
#include <algorithm>

#include "ground_data.h"
#include "octoclear/pddl/external_planner.h"
#include "octoclear/world_model/error.h"

namespace octoclear::pddl {

using Clock = std::chrono::steady_clock;

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Solved: return "solved";
    case SolveStatus::Unsolvable: return "unsolvable";
    case SolveStatus::Timeout: return "timeout";
    case SolveStatus::OutOfMemory: return "out-of-memory";
    case SolveStatus::Error: return "error";
  }
  return "error";
}

namespace {
Clock::time_point deadlineOf(Clock::time_point start, double timeout_s) {
  const double t = std::min(std::max(timeout_s, 0.0), 1e7);
  return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
}
void checkPlanner(const SearchConfig& c) {
  if (c.planner != "ff" && c.planner != "gbfs" && c.planner != "astar" && c.planner != "external")
    throw Error("unknown planner '" + c.planner + "' (expected ff, gbfs, astar or external)");
  if (!(c.timeout_s > 0)) throw Error("timeout_s must be positive, got " + std::to_string(c.timeout_s));
}
SolveResult timedOutGrounding(const GroundTaskData& d, const SearchConfig& c) {
  SolveResult r;
  if (d.out_of_memory) {
    r.status = SolveStatus::OutOfMemory;
    r.message = "grounding exceeded the memory budget of " + std::to_string(c.memory_limit_mb) + " MiB";
  } else {
    r.status = SolveStatus::Timeout;
    r.message = "grounding did not finish within the time budget of " + std::to_string(c.timeout_s) + " s";
  }
  r.stats.grounding_time_s = d.grounding_time_s;
  return r;
}
}  // namespace

SolveResult solve(const Domain& domain, const Problem& problem, const SearchConfig& config) {
  checkPlanner(config);
  if (config.planner == "external") return solveExternal(domain, problem, config);
  const auto start = Clock::now();
  GroundTaskData d = groundTask(domain, problem, {}, deadlineOf(start, config.timeout_s), config.memory_limit_mb);
  if (d.timed_out || d.out_of_memory) return timedOutGrounding(d, config);
  SolveResult r = searchGrounded(d, d.init, config, start);
  r.stats.grounding_time_s = d.grounding_time_s;
  r.stats.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

GroundedTask::GroundedTask(const Domain& domain, const Problem& problem, const GroundingOptions& options)
    : domain_(std::make_shared<const Domain>(domain)),
      problem_(std::make_shared<const Problem>(problem)),
      options_(options) {
  auto d = std::make_shared<GroundTaskData>(groundTask(*domain_, *problem_, options_, Clock::time_point::max()));
  data_ = d;
}

std::size_t GroundedTask::numFacts() const { return data_->fact_names.size(); }
std::size_t GroundedTask::numActions() const { return data_->actions.size(); }
const std::vector<GroundAction>& GroundedTask::actions() const { return data_->actions; }
std::string GroundedTask::factName(int id) const { return data_->fact_names.at(static_cast<std::size_t>(id)); }

int GroundedTask::findFact(const Atom& atom) const {
  auto it = data_->fact_index.find(atomKey(atom.predicate, atom.args));
  return it == data_->fact_index.end() ? -1 : it->second;
}

bool GroundedTask::covers(const std::vector<Atom>& init) const {
  std::size_t statics = 0;
  std::set<std::string> seen;
  for (const auto& a : init) {
    const std::string k = atomKey(a.predicate, a.args);
    if (!seen.insert(k).second) continue;
    if (data_->static_predicates.count(a.predicate)) {
      if (!data_->static_true.count(k)) return false;
      ++statics;
    } else if (!data_->fact_index.count(k)) {
      return false;
    }
  }
  return statics == data_->static_true.size();
}

SolveResult GroundedTask::solve(const SearchConfig& config) const {
  checkPlanner(config);
  if (config.planner == "external") return solveExternal(*domain_, *problem_, config);
  const auto start = Clock::now();
  SolveResult r = searchGrounded(*data_, data_->init, config, start);
  r.stats.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

SolveResult GroundedTask::solve(const std::vector<Atom>& init, const SearchConfig& config) {
  checkPlanner(config);
  const auto start = Clock::now();
  // Check names first so that a typo is an error, not a silent regrounding.
  for (const auto& a : init) {
    const PredicateDecl* p = domain_->findPredicate(a.predicate);
    if (!p) throw Error("initial state atom " + atomKey(a.predicate, a.args) + ": predicate '" + a.predicate + "' is not declared in domain '" + domain_->name + "'");
    if (p->parameters.size() != a.args.size())
      throw Error("initial state atom " + atomKey(a.predicate, a.args) + ": predicate '" + a.predicate + "' takes " + std::to_string(p->parameters.size()) + " argument(s)");
  }
  bool regrounded = false;
  if (!covers(init) || config.planner == "external") {
    auto p = std::make_shared<Problem>(*problem_);
    p->init = init;
    problem_ = p;
    if (config.planner == "external") return solveExternal(*domain_, *problem_, config);
    auto d = std::make_shared<GroundTaskData>(
        groundTask(*domain_, *problem_, options_, deadlineOf(start, config.timeout_s), config.memory_limit_mb));
    if (d->timed_out || d->out_of_memory) return timedOutGrounding(*d, config);
    data_ = d;
    regrounded = true;
  }
  std::vector<int> facts;
  for (const auto& a : init) {
    const int f = findFact(a);
    if (f >= 0) facts.push_back(f);
  }
  std::sort(facts.begin(), facts.end());
  facts.erase(std::unique(facts.begin(), facts.end()), facts.end());
  SolveResult r = searchGrounded(*data_, facts, config, start);
  r.stats.regrounded = regrounded;
  if (regrounded) r.stats.grounding_time_s = data_->grounding_time_s;
  r.stats.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace octoclear::pddl
