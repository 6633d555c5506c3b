// libFuzzer target: the robot config reader and the URDF loader: the input is a robot config; when it names "fuzz.urdf", the bytes after the first NUL are that URDF. Bad input must end in octoclear::Error (a clear message), never
// a crash, a leak, a hang or a memory blow-up; anything else the sanitizers report.
#include "octoclear/motion/robot_model.h"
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
  const std::string all(reinterpret_cast<const char*>(data), size);
  const auto nul = all.find('\0');
  const std::string config = all.substr(0, nul);
  const std::string urdf = nul == std::string::npos ? std::string() : all.substr(nul + 1);
  const auto p = scratch("robot.json", reinterpret_cast<const uint8_t*>(config.data()), config.size());
  scratch("fuzz.urdf", reinterpret_cast<const uint8_t*>(urdf.data()), urdf.size());
  try {
    (void)octoclear::motion::RobotModel::load(p);
  } catch (const octoclear::Error&) {
  }
  return 0;
}
