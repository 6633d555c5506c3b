#pragma once
// Internal: the data of a grounded task, shared by grounding, search and GroundedTask.
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "octoclear/pddl/grounded_task.h"

namespace octoclear::pddl {

struct GroundTaskData {
  std::vector<std::string> fact_names;          // "(pred a b)" per fluent fact id
  std::unordered_map<std::string, int> fact_index;  // "(pred a b)" -> id (lookup only)
  std::set<std::string> static_true;            // "(pred a b)" of static facts true initially
  std::set<std::string> static_predicates;
  std::vector<GroundAction> actions;            // actions named "__goal" are artificial
  std::vector<int> init;                        // fluent facts true initially (sorted)
  GroundCondition goal;                         // goal as one condition (maybe artificial)
  bool goal_impossible = false;                 // the goal is false in every reachable state
  bool timed_out = false;                       // grounding ran out of time
  bool out_of_memory = false;                   // grounding ran out of its memory budget
  double grounding_time_s = 0.0;
};

// Grounds; stops early with timed_out when `deadline` passes, or with out_of_memory when the
// bindings, atoms and ground actions would need more than `memory_limit_mb` MiB (0 = no limit).
GroundTaskData groundTask(const Domain& domain, const Problem& problem,
                          const GroundingOptions& options,
                          std::chrono::steady_clock::time_point deadline, std::size_t memory_limit_mb = 0);

// Searches a grounded task from `init` (sorted fluent fact ids).
SolveResult searchGrounded(const GroundTaskData& task, const std::vector<int>& init,
                           const SearchConfig& config,
                           std::chrono::steady_clock::time_point start);

// "(pred a b)".
std::string atomKey(const std::string& pred, const std::vector<std::string>& args);

}  // namespace octoclear::pddl
