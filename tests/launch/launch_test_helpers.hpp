#pragma once
// Shared by the launcher tests: a scratch folder and /bin/sh child processes.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "evrace/launch/launch_file.hpp"

namespace evrace::launch::testing {

// A fresh folder under the test temp dir, removed with its contents at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = ::testing::TempDir() + "evrace_launch_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline ProcessSpec shell_process(const std::string& name, const std::string& script) {
  ProcessSpec spec;
  spec.name = name;
  spec.command = {"/bin/sh", "-c", script};
  return spec;
}

}  // namespace evrace::launch::testing
