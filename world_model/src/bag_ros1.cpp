// The ROS 1 back end as world_model sees it: loads the ROS 1 bag plugin on first use and
// forwards to it, so that a process that reads no .bag never loads the ROS libraries.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <mutex>

#include "bag_internal.h"
#include "bag_ros1_plugin_abi.h"
#include "octoclear/world_model/bag_io.h"
#include "octoclear/world_model/error.h"

// Where the plugin is looked for (world_model/CMakeLists.txt sets them): relative to the
// running executable's folder (an installed prefix, and the build tree's apps/), the
// configured install folder, and the build tree.
#ifndef OCTOCLEAR_PLUGIN_RELATIVE_DIR
#define OCTOCLEAR_PLUGIN_RELATIVE_DIR ""
#endif
#ifndef OCTOCLEAR_PLUGIN_INSTALL_DIR
#define OCTOCLEAR_PLUGIN_INSTALL_DIR ""
#endif
#ifndef OCTOCLEAR_PLUGIN_BUILD_DIR
#define OCTOCLEAR_PLUGIN_BUILD_DIR ""
#endif

namespace octoclear::world_model {

namespace {
namespace fs = std::filesystem;
using bag_detail::Ros1BagPlugin;

void addUnique(std::vector<fs::path>& dirs, const fs::path& dir) {
  if (dir.empty()) return;
  const fs::path d = dir.lexically_normal();
  for (const auto& e : dirs)
    if (e == d) return;
  dirs.push_back(d);
}

/// The plugin once loaded, or why it could not be.
struct LoadedPlugin {
  const Ros1BagPlugin* plugin = nullptr;
  std::string why_not;
};

LoadedPlugin loadPlugin() {
  LoadedPlugin out;
  std::string tried;
  for (const fs::path& dir : ros1BagPluginDirs()) {
    const fs::path file = dir / bag_detail::kRos1BagPluginFile;
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      tried += (tried.empty() ? "" : ", ") + dir.string();
      continue;
    }
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = ::dlerror();
      out.why_not = "cannot load the ROS 1 bag plugin " + file.string() + ": " + (e ? e : "unknown error") +
                    " (its ROS libraries come with scripts/install-deps.sh: librosbag-storage-dev)";
      return out;
    }
    using Entry = const Ros1BagPlugin* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, bag_detail::kRos1BagPluginSymbol));
    const Ros1BagPlugin* p = entry ? entry() : nullptr;
    if (!p || p->abi != bag_detail::kRos1BagPluginAbi || std::string(p->octoclear_version) != OCTOCLEAR_VERSION) {
      out.why_not = file.string() + " is not the ROS 1 bag plugin of octoclear " + OCTOCLEAR_VERSION +
                    " (interface " + std::to_string(bag_detail::kRos1BagPluginAbi) + "): install the plugin of the same build";
      ::dlclose(handle);
      return out;
    }
    out.plugin = p;  // stays loaded for the life of the process
    return out;
  }
  out.why_not = "reading or writing ROS 1 bags needs octoclear's bag plugin " + std::string(bag_detail::kRos1BagPluginFile) +
                ", not found in " + (tried.empty() ? "no folder" : tried) +
                " (build or install it with octoclear, or set OCTOCLEAR_PLUGIN_DIR to its folder; rosbag2 bags, .db3, "
                "need no plugin)";
  return out;
}

/// The plugin, loaded on the first call (thread-safe); throws Error naming `bag` when it is missing.
const Ros1BagPlugin& plugin(const fs::path& bag) {
  static const LoadedPlugin loaded = loadPlugin();
  if (!loaded.plugin) throw Error(bag.string() + ": " + loaded.why_not);
  return *loaded.plugin;
}

void check(const std::string& error) {
  if (!error.empty()) throw Error(error);
}

}  // namespace

std::vector<fs::path> ros1BagPluginDirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("OCTOCLEAR_PLUGIN_DIR"); env && *env) {
    dirs.emplace_back(env);
    return dirs;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && std::string(OCTOCLEAR_PLUGIN_RELATIVE_DIR).size())
    addUnique(dirs, exe.parent_path() / OCTOCLEAR_PLUGIN_RELATIVE_DIR);
  addUnique(dirs, OCTOCLEAR_PLUGIN_INSTALL_DIR);
  addUnique(dirs, OCTOCLEAR_PLUGIN_BUILD_DIR);
  return dirs;
}

namespace bag_detail {

BagInfo ros1Info(const fs::path& path) {
  BagInfo info;
  check(plugin(path).info(path, info));
  return info;
}

void ros1ForEachCloud(const fs::path& path, const std::string& topic,
                      const std::function<bool(std::size_t, const Pc2Message&)>& visit,
                      std::optional<std::size_t> only) {
  // The visitor's exception (a malformed cloud) is carried past the plugin and thrown here.
  std::exception_ptr failure;
  const Pc2Visitor guarded = [&](std::size_t i, const Pc2Message& m) {
    try {
      return visit(i, m);
    } catch (...) {
      failure = std::current_exception();
      return false;
    }
  };
  const std::string error = plugin(path).for_each_cloud(path, topic, guarded, only);
  if (failure) std::rethrow_exception(failure);
  check(error);
}

std::vector<TfEdge> ros1Transforms(const fs::path& path) {
  std::vector<TfEdge> edges;
  check(plugin(path).transforms(path, edges));
  return edges;
}

void ros1Write(const fs::path& path, const BagWriteInput& in) {
  Ros1WriteRequest request;
  request.topic = in.topic;
  request.frame_id = in.frame_id;
  request.compression = in.ros1_compression;
  request.static_transforms = in.static_transforms;
  request.stamps_s = in.stamps_s;
  std::exception_ptr failure;
  request.frame = [&](std::size_t k, Ros1CloudFrame& f) {
    try {
      const PointCloud& c = in.clouds[k];
      f.height = c.height;
      f.width = c.width;
      f.point_step = encodePointCloud2(c, f.fields, f.data);
      f.is_dense = c.finiteCount() == c.size();
      return true;
    } catch (...) {
      failure = std::current_exception();
      return false;
    }
  };
  const std::string error = plugin(path).write(path, request);
  if (failure) std::rethrow_exception(failure);
  check(error);
}

}  // namespace bag_detail
}  // namespace octoclear::world_model
