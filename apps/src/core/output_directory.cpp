#include "output_directory.h"

#include "octoclear/world_model/error.h"
#include "octoclear/world_model/file_guard.h"

namespace octoclear::apps {
namespace fs = std::filesystem;

void prepareOutputDirectory(const fs::path& dir, ExistingOutput existing, const std::vector<std::string>& outputs,
                            const std::vector<fs::path>& inputs, const std::string& reuse) {
  const std::string shown = "--out: '" + dir.string() + "'";
  if (dir.empty()) throw Error("--out: an output directory is required, got ''");
  std::vector<fs::path> paths;
  for (const auto& name : outputs) paths.push_back(dir / name);
  refuseOverwritingInputs(paths, inputs, "--out");

  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) throw Error("--out: cannot create the directory '" + dir.string() + "': " + ec.message());
    return;
  }
  if (!fs::is_directory(st)) throw Error(shown + " exists and is not a directory; choose another --out");
  const bool empty = fs::is_empty(dir, ec);
  if (ec) throw Error("--out: cannot read the directory '" + dir.string() + "': " + ec.message());
  if (empty || existing == ExistingOutput::Resume) return;
  if (existing == ExistingOutput::Refuse)
    throw Error(shown + " exists and is not empty; pass " + reuse + ", or choose another --out");
  for (const fs::path& p : paths) {
    if (!fs::exists(fs::symlink_status(p, ec))) continue;
    fs::remove(p, ec);
    if (ec) throw Error("--out: cannot remove the old output '" + p.string() + "': " + ec.message());
  }
}

}  // namespace octoclear::apps
