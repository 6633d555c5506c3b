#pragma once
/// Writing outputs safely: every file is written to a temporary name beside it and renamed,
/// so an interrupted run never leaves a half-written file that looks complete.
#include <filesystem>
#include <functional>
#include <string>

namespace octoclear {

/// Writes `bytes` to `path` atomically (temporary file + rename). Throws octoclear::Error.
void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes);

/// Calls `writer(tmp_path)` to produce the file at a temporary path, then renames it to
/// `path`. For writers (PCL, OpenCV, OctoMap) that insist on writing a path themselves.
/// Throws octoclear::Error when the writer throws or leaves no file.
void writeViaTemporary(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path& tmp)>& writer);

/// Reads a whole file. Throws octoclear::Error naming the file when it cannot be read.
std::string readFile(const std::filesystem::path& path);

}  // namespace octoclear
