#pragma once
// Runs the built `evrace` binary and captures its exit code, stdout and stderr.

#include <filesystem>
#include <string>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::tools::test {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// args are passed single-quoted, so paths with spaces are fine.
RunResult run_evrace(const std::vector<std::string>& args);

std::filesystem::path scratch_dir();  // fresh per test
std::vector<events::Event> sample_events(size_t n, uint32_t width, uint32_t height);
std::vector<events::Event> read_events(const std::filesystem::path& path);
bool contains(const std::string& text, const std::string& fragment);

}  // namespace evrace::tools::test
