// PLACEHOLDER written by the lead so the tree builds; its owner replaces this file.
#include <stdexcept>

#include "commands.hpp"

namespace evrace::tools {

void register_bench_detector(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("detector", "(not built yet)");
  cmd->group("");
  cmd->callback([] { throw std::runtime_error("evrace bench detector: not built yet"); });
}

}  // namespace evrace::tools
