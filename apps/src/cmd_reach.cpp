// Placeholder until this subcommand group lands; replaced by its owner.
#include "command.h"

namespace octoclear::apps {
void registerReachCommand(CLI::App& /*app*/, Runner& /*run*/) {}
}  // namespace octoclear::apps
