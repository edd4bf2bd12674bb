#include "test_cli_support.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "evrace/events/files.hpp"

namespace evrace::tools::test {

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
}  // namespace

std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::path(::testing::TempDir()) /
             (std::string("evrace_cli_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

RunResult run_evrace(const std::vector<std::string>& args) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto err_path = std::filesystem::path(::testing::TempDir()) /
                        (std::string("evrace_cli_stderr_") + info->test_suite_name() + "_" + info->name());
  std::string command = quote(EVRACE_BIN);
  for (const auto& a : args) command += " " + quote(a);
  command += " 2>" + quote(err_path.string()) + " </dev/null";
  RunResult result;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, got);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = slurp(err_path);
  std::filesystem::remove(err_path);
  return result;
}

std::vector<events::Event> sample_events(size_t n, uint32_t width, uint32_t height) {
  std::vector<events::Event> events(n);
  for (size_t i = 0; i < n; ++i) {
    events[i].t_ns = static_cast<int64_t>(1000 * (10 + i * 3));
    events[i].x = static_cast<uint16_t>((i * 7) % width);
    events[i].y = static_cast<uint16_t>((i * 13) % height);
    events[i].p = static_cast<uint8_t>(i % 3 == 0);
  }
  return events;
}

std::vector<events::Event> read_events(const std::filesystem::path& path) {
  auto reader = events::open_reader(path);
  std::vector<events::Event> all, part;
  while (reader->read(part, 4096)) all.insert(all.end(), part.begin(), part.end());
  return all;
}

bool contains(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

}  // namespace evrace::tools::test
