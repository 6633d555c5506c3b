// The module's name and version, so its library exists before its first feature lands.
#include "octoclear/perception/module_info.h"

namespace octoclear::perception {
const char* moduleName() { return "perception"; }
}  // namespace octoclear::perception
