// libFuzzer target: the scene.json reader and validator. Bad input must end in octoclear::Error (a clear message), never
// a crash, a leak, a hang or a memory blow-up; anything else the sanitizers report.
#include "octoclear/world_model/scene_io.h"
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    (void)octoclear::world_model::sceneFromJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const octoclear::Error&) {
  }
  return 0;
}
