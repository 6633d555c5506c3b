#pragma once
namespace octoclear::tamp {
/// The module's name ("tamp").
const char* moduleName();
}  // namespace octoclear::tamp
