#pragma once
/// Guards every reader and writer shares: an output never replaces an input, an input is a
/// regular file (not a FIFO or a device that would block or never end), and JSON text is
/// checked for the shapes that break a JSON library (deep nesting, numbers beyond a double)
/// before it is parsed, so the message can name the line and the field.
#include <filesystem>
#include <string>
#include <vector>

namespace octoclear {

/// The deepest nesting of arrays and objects a JSON input may have. Every octoclear JSON file
/// nests fewer than 10 levels; the bound keeps a recursive parser far from the stack's end.
inline constexpr int kMaxJsonDepth = 100;

/// True when `a` and `b` name the same file: after resolving links and `..` of the existing
/// part of the path, or because both exist and are the same inode (hard links).
bool samePath(const std::filesystem::path& a, const std::filesystem::path& b);

/// Throws octoclear::Error when writing any of `outputs` would replace one of `inputs` (the
/// same file, through a link, a hard link or a different spelling). `what` names the option
/// that chose the output ("--out", "--csv"). `--overwrite` never lifts this check.
void refuseOverwritingInputs(const std::vector<std::filesystem::path>& outputs,
                             const std::vector<std::filesystem::path>& inputs, const std::string& what);

/// Throws octoclear::Error when the output directory `dir` is the directory that holds one of
/// `inputs` (writing there would replace files that belong with the input, such as the ground
/// truth scene.json beside a generated cloud).
void refuseInputDirectory(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& inputs,
                          const std::string& what);

/// Throws octoclear::Error naming `path` unless it exists and is a regular file (or a link to
/// one). A FIFO or a device would block or never end. `what` says what the file is for.
void requireRegularFile(const std::filesystem::path& path, const std::string& what);

/// Checks JSON `text` before parsing: arrays and objects nested at most kMaxJsonDepth deep,
/// every number finite as a double. Throws octoclear::Error "SOURCE:LINE: field 'KEY': ..."
/// otherwise. Everything else (syntax) is left to the parser.
void checkJsonText(const std::string& text, const std::string& source);

}  // namespace octoclear
