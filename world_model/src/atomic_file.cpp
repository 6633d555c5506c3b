#include "octoclear/world_model/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "octoclear/world_model/error.h"

namespace octoclear {
namespace fs = std::filesystem;

namespace {
fs::path temporaryPathFor(const fs::path& path) {
  fs::path tmp = path;
  // Keep the extension last: some writers (OpenCV) choose the format from it.
  tmp.replace_filename("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) +
                       path.extension().string());
  return tmp;
}
}  // namespace

void writeViaTemporary(const fs::path& path, const std::function<void(const fs::path&)>& writer) {
  if (path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw Error("cannot create directory '" + path.parent_path().string() + "': " + ec.message());
  }
  const fs::path tmp = temporaryPathFor(path);
  try {
    writer(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throw Error("writing '" + path.string() + "' produced no file");
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot rename temporary file to '" + path.string() + "': " + ec.message());
  }
}

void writeFileAtomic(const fs::path& path, const std::string& bytes) {
  writeViaTemporary(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot open '" + tmp.string() + "' for writing: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw Error("cannot write '" + path.string() + "' (disk full?)");
  });
}

std::string readFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::exists(st)) {
    if (fs::is_directory(st)) throw Error("'" + path.string() + "' is a directory, expected a file");
    if (!fs::is_regular_file(st))
      throw Error("'" + path.string() + "' is not a regular file (a FIFO, socket or device); expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!fs::exists(path)) throw Error("file not found: '" + path.string() + "'");
    throw Error("cannot read '" + path.string() + "': " + std::strerror(errno));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace octoclear
