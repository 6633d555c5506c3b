#pragma once
namespace octoclear::motion {
/// The module's name ("motion").
const char* moduleName();
}  // namespace octoclear::motion
