// evrace bag info PATH | evrace bag recover PATH: inspect a bag like `ros2 bag info`; restore the
// index and metadata.yaml of a recording that a crash or a full disk cut short.
#include <cstdio>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/recorder/bag_info.hpp"

namespace evrace::tools {

void register_bag(CLI::App& app) {
  CLI::App* bag = app.add_subcommand("bag", "Bag files: info, recover");
  bag->require_subcommand(1);

  auto info_path = std::make_shared<std::string>();
  CLI::App* info = bag->add_subcommand("info", "Duration, times, size, messages and topics of a bag");
  info->add_option("path", *info_path, "rosbag2 folder, .mcap or .db3")->required();
  info->callback([info_path] {
    fmt::print("{}", recorder::format_bag_info(recorder::read_bag_info(*info_path)));
  });

  auto recover_path = std::make_shared<std::string>();
  CLI::App* recover = bag->add_subcommand(
      "recover", "Rebuild the index of truncated .mcap files and the folder's metadata.yaml");
  recover->add_option("path", *recover_path, "rosbag2 folder or .mcap file")->required();
  recover->callback([recover_path] {
    const recorder::RecoverReport report = recorder::recover_bag(*recover_path);
    for (const std::string& line : report.lines) fmt::print("{}\n", line);
    fmt::print("evrace bag recover: {} messages kept\n", report.messages);
  });
}

}  // namespace evrace::tools
