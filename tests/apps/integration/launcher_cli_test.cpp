// The octoclear executable is a launcher: `--version` is answered without loading the commands
// (liboctoclear_cli.so) or any of the libraries they need; every other command line loads them;
// a launcher without its module says which file is missing (exit 3).
#include <gtest/gtest.h>

#include "e2e_cli_support.h"

namespace octoclear::test {
namespace {
namespace fs = std::filesystem;

const char* const kCommandLibraries[] = {"liboctoclear_cli", "libompl", "libfcl", "libopencv", "libpcl",
                                         "liboctomap", "liburdfdom", "libpng", "libsqlite3"};

TEST(Launcher, VersionLoadsNoLibraryOfTheCommands) {
  const fs::path dir = scratchDir("launcher_version");
  const auto r = runOctoclearTraced({"--version"}, dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "octoclear " + std::string(OCTOCLEAR_VERSION_FOR_TESTS) + "\n");
  EXPECT_NE(r.err.find("file=libstdc++"), std::string::npos) << "no loader trace: " << r.err.substr(0, 500);
  for (const char* lib : kCommandLibraries) EXPECT_EQ(r.err.find(lib), std::string::npos) << "--version loaded " << lib;
}

TEST(Launcher, EveryOtherCommandLineLoadsTheCommands) {
  const fs::path dir = scratchDir("launcher_help");
  const auto r = runOctoclearTraced({"--help"}, dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Exit codes:"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("liboctoclear_cli.so"), std::string::npos);
  EXPECT_NE(r.err.find("libompl"), std::string::npos);
  // Only `octoclear --version` alone is the launcher's; CLI11 parses the rest.
  EXPECT_NE(runOctoclearTraced({"--version", "extra"}, dir).err.find("liboctoclear_cli.so"), std::string::npos);
}

TEST(Launcher, WithoutItsModuleItSaysWhichFileIsMissing) {
  const fs::path dir = scratchDir("launcher_alone");
  fs::create_directories(dir / "bin");
  fs::copy_file(octoclearBinary(), dir / "bin" / "octoclear");
  const std::string exe = (dir / "bin" / "octoclear").string();
  const auto version = std::system((shellQuote(exe) + " --version >" + shellQuote((dir / "v.txt").string())).c_str());
  EXPECT_EQ(WEXITSTATUS(version), 0);
  EXPECT_EQ(slurp(dir / "v.txt"), "octoclear " + std::string(OCTOCLEAR_VERSION_FOR_TESTS) + "\n");
  const int status = std::system((shellQuote(exe) + " --help >/dev/null 2>" + shellQuote((dir / "e.txt").string())).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = slurp(dir / "e.txt");
  EXPECT_NE(err.find("liboctoclear_cli.so"), std::string::npos) << err;
  EXPECT_NE(err.find((dir / "bin").string()), std::string::npos) << err;
}

}  // namespace
}  // namespace octoclear::test
