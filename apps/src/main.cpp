#include <exception>
#include <iostream>
#include <regex>

#include "command.h"
#include "motion_factory.h"
#include "octoclear/world_model/error.h"

/// The whole command line: what the octoclear executable (apps/launcher/) runs after loading
/// this module. Returns the exit code (command.h).
extern "C" __attribute__((visibility("default"))) int octoclear_main(int argc, char** argv) {
  using namespace octoclear::apps;
  CLI::App app{"octoclear: plans how a mobile manipulator clears a cluttered table to grasp a "
               "target object, from a point cloud (task-and-motion planning with a Negative "
               "Goal Region)."};
  app.set_version_flag("--version", std::string("octoclear ") + OCTOCLEAR_VERSION);
  app.add_flag_function(
      "--robots-dir",
      [](std::int64_t) {
        std::cout << robotsDir().string() << "\n";
        throw CLI::Success();
      },
      "Print the folder that relative robot names in scenes resolve to (an installed prefix's "
      "share/octoclear/robots, else the source tree's datasets/robots) and exit");
  app.require_subcommand(0, 1);
  Runner run;
  registerRunCommands(app, run);
  registerSceneCommands(app, run);
  registerPerceptionCommands(app, run);
  registerReachCommand(app, run);
  registerPlanCommand(app, run);
  registerPddlCommands(app, run);
  registerValidateCommand(app, run);
  registerBagCommand(app, run);
  app.footer(
      "Exit codes: 0 success; 1 expected failure (no plan, target unreachable, timeout);\n"
      "2 bad input (flags or files); 3 internal error.\n"
      "Run 'octoclear SUBCOMMAND --help' for the flags of one subcommand.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ValidationError& e) {
    // CLI11 prints an open range's bound as all 309 digits of DBL_MAX; say "infinity".
    static const std::regex huge("[0-9]{25,}(\\.[0-9]*)?");
    std::cerr << std::regex_replace(std::string(e.what()), huge, "infinity") << "\n"
              << "Run with --help for more information.\n";
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (!run) {
    // No subcommand: the main job on the embedded default scene, as scripts/demo.sh runs it.
    std::vector<std::string> args{"run"};
    try {
      app.parse(args);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? kExitOk : kExitBadInput;
    }
    if (!run) {
      std::cout << app.help();
      return kExitBadInput;
    }
  }
  try {
    return run();
  } catch (const octoclear::Error& e) {
    std::cerr << "octoclear: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "octoclear: internal error: " << e.what() << "\n"
              << "This is a bug; please report it with the command line that caused it.\n";
    return kExitInternalError;
  }
}
