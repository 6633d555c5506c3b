// The committed scenes in datasets/ are reproducible: each MANIFEST.tsv command, run again,
// gives byte-identical files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "octoclear/world_model/atomic_file.h"
#include "octoclear/world_model/cloud_io.h"
#include "octoclear/world_model/scene_io.h"
#include "octoclear_test_paths.h"

namespace fs = std::filesystem;
namespace wm = octoclear::world_model;

namespace {

struct Entry {
  std::string name;
  std::vector<std::string> args;  // after "octoclear"
};

std::vector<Entry> readManifest() {
  std::ifstream in(octoclear::test::datasetsDir() / "MANIFEST.tsv");
  std::vector<Entry> entries;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    Entry e;
    e.name = line.substr(0, tab);
    std::istringstream words(line.substr(tab + 1));
    std::string w;
    while (words >> w) e.args.push_back(w);
    entries.push_back(e);
  }
  return entries;
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& f : fs::directory_iterator(dir)) names.insert(f.path().filename().string());
  return names;
}

}  // namespace

TEST(Datasets, ManifestListsThePaperScenes) {
  const std::vector<Entry> entries = readManifest();
  std::set<std::string> names;
  for (const auto& e : entries) names.insert(e.name);
  EXPECT_EQ(names, (std::set<std::string>{"paper_15_s1", "paper_25_s2", "paper_40_s7"}));
}

TEST(Datasets, EveryCommittedSceneRegeneratesByteIdentical) {
  const fs::path scratch = octoclear::test::scratchDir("datasets_regen");
  for (const Entry& e : readManifest()) {
    SCOPED_TRACE(e.name);
    ASSERT_FALSE(e.args.empty());
    ASSERT_EQ(e.args[0], "octoclear");
    const fs::path committed = octoclear::test::datasetsDir() / "scenes" / e.name;
    ASSERT_TRUE(fs::is_directory(committed));
    std::string cmd = "'" + octoclear::test::octoclearBinary().string() + "'";
    bool out_seen = false;
    for (std::size_t i = 1; i < e.args.size(); ++i) {
      if (e.args[i] == "--out" && i + 1 < e.args.size()) {
        EXPECT_EQ(e.args[i + 1], "datasets/scenes/" + e.name);
        cmd += " --out '" + (scratch / e.name).string() + "'";
        out_seen = true;
        ++i;
      } else {
        cmd += " " + e.args[i];
      }
    }
    ASSERT_TRUE(out_seen);
    const int status = std::system((cmd + " --quiet").c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    ASSERT_EQ(filesIn(committed), filesIn(scratch / e.name));
    for (const auto& f : filesIn(committed))
      EXPECT_TRUE(octoclear::readFile(committed / f) == octoclear::readFile(scratch / e.name / f)) << f << " differs";
    // And the committed files read back as what they claim to be.
    const wm::Scene s = wm::loadScene(committed / "scene.json");
    const wm::PointCloud c = wm::loadCloud(committed / s.generator->cloud_file);
    EXPECT_EQ(static_cast<int>(s.objects.size()), s.generator->requested_objects);
    EXPECT_EQ(c.width * c.height, 640u * 480u);
  }
}
