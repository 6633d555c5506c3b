// libFuzzer target: the PLY reader (ASCII and binary). Bad input must end in octoclear::Error (a clear message), never
// a crash, a leak, a hang or a memory blow-up; anything else the sanitizers report.
#include "octoclear/world_model/cloud_io.h"
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

namespace {
/// A per-process scratch file with the fuzzer's bytes (the readers take paths).
std::filesystem::path scratch(const std::string& name, const uint8_t* data, size_t size) {
  const auto dir = std::filesystem::temp_directory_path() / ("octoclear_fuzz_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  octoclear::writeFileAtomic(p, std::string(reinterpret_cast<const char*>(data), size));
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto p = scratch("in.ply", data, size);
  try {
    (void)octoclear::world_model::loadCloud(p);
  } catch (const octoclear::Error&) {
  }
  return 0;
}
