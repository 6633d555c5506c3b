// The module's name and version, so its library exists before its first feature lands.
#include "octoclear/motion/module_info.h"

namespace octoclear::motion {
const char* moduleName() { return "motion"; }
}  // namespace octoclear::motion
