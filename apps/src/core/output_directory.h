#pragma once
/// The --out directory of the commands that write a few fixed files (scene, reach).
#include <filesystem>
#include <string>

namespace octoclear::apps {

/// Makes `out` ready for writing: creates it when absent; an existing directory must be empty
/// unless `overwrite`. Throws octoclear::Error naming --out and the path when it is not a
/// directory, not empty (saying "pass --overwrite to replace its <files>") or cannot be created.
void prepareOutputDirectory(const std::filesystem::path& out, bool overwrite, const std::string& files);

}  // namespace octoclear::apps
