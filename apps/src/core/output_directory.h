#pragma once
/// The --out directory of every command that writes files into one (plan, run, bench, bench
/// merge, perceive, scene generate/render, reach): one way to make it ready, one set of messages.
#include <filesystem>
#include <string>
#include <vector>

namespace octoclear::apps {

/// How an existing, non-empty output directory is treated.
enum class ExistingOutput {
  Refuse,     ///< refused (the message says what to pass)
  Overwrite,  ///< the command's own outputs in it are removed first; other files stay
  Resume,     ///< taken as it is, nothing removed (the command continues an earlier run)
};

/// Makes `dir`, the value of --out, ready to take a command's outputs, or throws
/// octoclear::Error whose message names --out, the path and what to pass instead:
///   - an empty path is refused (the directory is required);
///   - when `dir / name` for one of `outputs` (the file names the command writes) is one of
///     `inputs` (the files the run reads; the same file through a link, a hard link or another
///     spelling), it is refused whatever `existing` says: an input is never removed or written over;
///   - a path that exists and is not a directory is refused;
///   - a missing directory is created with its parents; an empty one is taken as it is;
///   - a non-empty one is refused under Refuse (the message says "pass `reuse`"), taken as it is
///     under Resume, and under Overwrite the `outputs` it holds are removed first, so that no
///     stale result of an earlier run mixes with the new ones.
void prepareOutputDirectory(const std::filesystem::path& dir, ExistingOutput existing,
                            const std::vector<std::string>& outputs,
                            const std::vector<std::filesystem::path>& inputs,
                            const std::string& reuse = "--overwrite");

}  // namespace octoclear::apps
