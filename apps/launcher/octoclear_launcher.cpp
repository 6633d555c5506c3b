// The octoclear executable: answers `octoclear --version` without loading anything, and for
// every other command line loads the commands (liboctoclear_cli.so, beside the executable at
// OCTOCLEAR_PLUGIN_RELATIVE_DIR: <prefix>/lib/octoclear when installed) and runs them. Only
// libc and the C++ runtime are linked here, so the heavy libraries the commands need (OMPL,
// FCL, OpenCV, PCL, OctoMap, urdfdom) enter the process with the module.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace {

constexpr int kExitInternalError = 3;  // as apps/src/command.h: an installation or internal fault

/// The folder of the running executable, with a trailing slash; empty when unknown.
std::string executableDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  std::string path(buf, static_cast<std::size_t>(n));
  return path.substr(0, path.rfind('/') + 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::fputs("octoclear " OCTOCLEAR_VERSION "\n", stdout);
    return 0;
  }
  const std::string module = executableDir() + OCTOCLEAR_PLUGIN_RELATIVE_DIR "/liboctoclear_cli.so";
  void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    std::fprintf(stderr,
                 "octoclear: internal error: cannot load its commands from %s: %s\n"
                 "octoclear is installed incompletely: install it again (cmake --install) or "
                 "run it from its build tree.\n",
                 module.c_str(), why ? why : "unknown error");
    return kExitInternalError;
  }
  using Main = int (*)(int, char**);
  const auto run = reinterpret_cast<Main>(::dlsym(handle, "octoclear_main"));
  if (!run) {
    std::fprintf(stderr, "octoclear: internal error: %s is not octoclear's command module (no octoclear_main)\n",
                 module.c_str());
    return kExitInternalError;
  }
  return run(argc, argv);
}
