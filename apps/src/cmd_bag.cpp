// `octoclear bag info`: what a ROS bag holds, like `rosbag info`.
#include <algorithm>
#include <cstdio>

#include "command.h"
#include "octoclear/world_model/bag_io.h"

namespace octoclear::apps {
namespace fs = std::filesystem;

namespace {

int runBagInfo(const fs::path& path) {
  const world_model::BagInfo info = world_model::readBagInfo(path);
  std::printf("path:        %s\n", info.path.string().c_str());
  std::printf("format:      %s\n", info.format.c_str());
  if (!info.compression.empty()) std::printf("compression: %s\n", info.compression.c_str());
  std::printf("duration:    %.3f s\n", info.end_s - info.start_s);
  std::printf("start:       %.3f s\n", info.start_s);
  std::printf("end:         %.3f s\n", info.end_s);
  std::printf("messages:    %zu\n", info.messages);
  std::size_t name_w = 0, type_w = 0;
  for (const auto& t : info.topics) {
    name_w = std::max(name_w, t.name.size());
    type_w = std::max(type_w, t.type.size());
  }
  for (std::size_t i = 0; i < info.topics.size(); ++i) {
    const auto& t = info.topics[i];
    std::printf("%-13s%-*s %6zu msg%s  %-*s  %.3f - %.3f s\n", i == 0 ? "topics:" : "", static_cast<int>(name_w),
                t.name.c_str(), t.messages, t.messages == 1 ? " " : "s", static_cast<int>(type_w), t.type.c_str(),
                t.first_stamp_s, t.last_stamp_s);
  }
  if (info.topics.empty()) std::printf("topics:      none\n");
  return kExitOk;
}

}  // namespace

void registerBagCommand(CLI::App& app, Runner& run) {
  CLI::App* bag = app.add_subcommand("bag", "ROS bags (.bag ROS 1, .db3 rosbag2)");
  bag->require_subcommand(1);
  auto path = std::make_shared<std::string>();
  CLI::App* info = bag->add_subcommand(
      "info", "Lists a bag's topics, message types, message counts and time ranges (like `rosbag info`)");
  info->add_option("bag", *path, "the bag: a .bag file, a .db3 file, or a rosbag2 directory (required)")->required();
  info->callback([&run, path]() { run = [path]() { return runBagInfo(*path); }; });
}

}  // namespace octoclear::apps
