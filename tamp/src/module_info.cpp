// The module's name and version, so its library exists before its first feature lands.
#include "octoclear/tamp/module_info.h"

namespace octoclear::tamp {
const char* moduleName() { return "tamp"; }
}  // namespace octoclear::tamp
