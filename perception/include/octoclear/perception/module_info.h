#pragma once
namespace octoclear::perception {
/// The module's name ("perception").
const char* moduleName();
}  // namespace octoclear::perception
