#pragma once
/// Paths the tests use: the repository, its datasets, the read-only shared data and a scratch dir.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace octoclear::test {

inline std::filesystem::path sourceDir() { return OCTOCLEAR_SOURCE_DIR; }
inline std::filesystem::path datasetsDir() { return OCTOCLEAR_DATASETS_DIR; }
/// `../shared` beside the repository: recorded clouds and IPC PDDL. May be absent.
inline std::filesystem::path sharedDir() { return OCTOCLEAR_SHARED_DIR; }
inline std::filesystem::path realDatasetsDir() { return sharedDir() / "datasets" / "real"; }
inline std::filesystem::path ipcDir() { return sharedDir() / "pddl" / "ipc"; }
/// The built `octoclear` executable, for command-line tests.
inline std::filesystem::path octoclearBinary() { return OCTOCLEAR_BINARY; }

/// A fresh scratch directory for one test (removed and recreated).
inline std::filesystem::path scratchDir(const std::string& name) {
  const char* base = std::getenv("OCTOCLEAR_TEST_TMP");
  std::filesystem::path dir = std::filesystem::path(base ? base : "/tmp/octoclear-test") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace octoclear::test
