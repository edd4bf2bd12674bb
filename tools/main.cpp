// evrace: the command line of the evrace event-camera racing stack.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"evrace: event-camera gate detection and racing stack (Fast DDS, ROS 2 compatible)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "evrace 0.1.0");
  evrace::tools::register_demo(app);
  evrace::tools::register_info(app);
  evrace::tools::register_convert(app);
  evrace::tools::register_drive(app);
  evrace::tools::register_echo(app);
  evrace::tools::register_record(app);
  evrace::tools::register_play(app);
  evrace::tools::register_bag(app);
  evrace::tools::register_detect(app);
  evrace::tools::register_datagen(app);
  evrace::tools::register_train(app);
  evrace::tools::register_eval(app);
  evrace::tools::register_model(app);
  evrace::tools::register_params(app);
  evrace::tools::register_launch(app);
  evrace::tools::register_race(app);
  evrace::tools::register_flightsim(app);
  evrace::tools::register_plan(app);
  evrace::tools::register_control(app);
  evrace::tools::register_monitor(app);
  evrace::tools::register_track(app);
  evrace::tools::register_bench(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    fmt::print(stderr, "evrace: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
