#include "output_directory.h"

#include "octoclear/world_model/error.h"

namespace octoclear::apps {
namespace fs = std::filesystem;

void prepareOutputDirectory(const fs::path& out, bool overwrite, const std::string& files) {
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) throw Error("--out: '" + out.string() + "' exists and is not a directory");
    if (!fs::is_empty(out, ec) && !overwrite)
      throw Error("--out: '" + out.string() + "' exists and is not empty; pass --overwrite to replace its " + files);
    return;
  }
  fs::create_directories(out, ec);
  if (ec) throw Error("--out: cannot create '" + out.string() + "': " + ec.message());
}

}  // namespace octoclear::apps
