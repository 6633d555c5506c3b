#pragma once
/// The octoclear command line: each subcommand lives in its own cmd_*.cpp and registers
/// itself on the top-level CLI11 app. A subcommand's callback stores the function that runs
/// it; main() calls that function and maps exceptions to exit codes.
#include <CLI/CLI.hpp>
#include <functional>

namespace octoclear::apps {

/// Exit codes, documented in the README.
enum ExitCode : int {
  kExitOk = 0,             ///< the job succeeded (a plan was found and validated, ...)
  kExitNoResult = 1,       ///< an expected failure: no plan, target unreachable, timeout
  kExitBadInput = 2,       ///< bad flags, unreadable or invalid input files
  kExitInternalError = 3,  ///< a bug: please report it with the command line
};

/// The function the chosen subcommand runs; returns an ExitCode.
using Runner = std::function<int()>;

void registerSceneCommands(CLI::App& app, Runner& run);       // scene generate
void registerPerceptionCommands(CLI::App& app, Runner& run);  // perceive, eval perception
void registerReachCommand(CLI::App& app, Runner& run);        // reach
void registerPddlCommands(CLI::App& app, Runner& run);        // pddl solve, pddl validate
void registerPlanCommand(CLI::App& app, Runner& run);         // plan
void registerRunCommands(CLI::App& app, Runner& run);         // run, bench
void registerValidateCommand(CLI::App& app, Runner& run);     // validate
void registerBagCommand(CLI::App& app, Runner& run);          // bag info

}  // namespace octoclear::apps
