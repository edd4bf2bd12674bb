// Writes the captures that tests/interop/mcap_check.mjs opens with @mcap/core, and expected.json
// with what each must contain. usage: bag_interop_write <folder>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"

int main(int argc, char** argv)
{
  using namespace evrace::bag;
  if (argc != 2) {
    std::cerr << "usage: bag_interop_write <folder>\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    std::filesystem::create_directories(dir);
    nlohmann::json files = nlohmann::json::array();
    for (Compression c : {Compression::None, Compression::Zstd, Compression::Lz4}) {
      const std::string name = std::string("capture_") + (c == Compression::None ? "none" : compression_name(c)) + ".mcap";
      const test::SampleCapture cap = test::write_sample_capture(dir / name, c, 150, 64 * 1024);
      files.push_back({{"path", name},
                       {"compression", compression_name(c)},
                       {"messages", cap.messages},
                       {"t0_ns", std::to_string(test::kSampleT0)},
                       {"per_topic",
                        {{test::kEventsTopic, cap.per_topic[0]},
                         {test::kDetectionsTopic, cap.per_topic[1]},
                         {test::kTwistTopic, cap.per_topic[2]}}}});
    }
    std::ofstream(dir / "expected.json") << nlohmann::json{{"files", files}}.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bag_interop_write: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
