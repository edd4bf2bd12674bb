#include <gtest/gtest.h>

#include "evrace/core/params.hpp"
#include "evrace/recorder/recorder_params.hpp"

namespace evrace::recorder {
namespace {

TEST(RecorderParams, GivenShippedParamsFile_WhenLoaded_ThenValid) {
  const RecorderParams p = load_recorder_params(EVRACE_RECORDER_YAML, {});
  EXPECT_EQ(p.compression, "zstd");
  EXPECT_TRUE(p.sync_chunks);
}

TEST(RecorderParams, GivenOverrides_WhenLoaded_ThenApplied) {
  const RecorderParams p = load_recorder_params("", {"compression:=lz4", "topics:=['/a', '/b']", "max_bag_size_bytes:=1000000"});
  EXPECT_EQ(p.compression, "lz4");
  EXPECT_EQ(p.topics, (std::vector<std::string>{"/a", "/b"}));
  EXPECT_EQ(p.max_bag_size_bytes, 1000000u);
}

TEST(RecorderParams, GivenBadValues_WhenLoaded_ThenErrorNamesKeyAndValue) {
  auto message = [](std::vector<std::string> o) {
    try {
      load_recorder_params("", o);
    } catch (const core::ParamError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"compression:=gzip"}).find("gzip"), std::string::npos);
  EXPECT_NE(message({"topics:=['rel']"}).find("'rel'"), std::string::npos);
  EXPECT_NE(message({"chunk_sizee:=5"}).find("chunk_sizee"), std::string::npos);
  EXPECT_NE(message({"max_bag_duration_s:=-1"}).find("max_bag_duration_s"), std::string::npos);
}

}  // namespace
}  // namespace evrace::recorder
