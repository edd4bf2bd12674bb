// msgs_interop_dump DIR: for every sample message writes DIR/<label>.cdr (payload with the
// encapsulation header), <label>.schema (ros2msg_schema text) and <label>.json
// ({"type": "pkg/msg/T", "value": {...}}), plus DIR/index.json listing the labels.
// tests/interop/cdr_check.mjs decodes and re-encodes them with an independent implementation.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "evrace/msgs/schemas.hpp"
#include "sample_messages.hpp"

namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc != 2) {
    std::fprintf(stderr, "usage: msgs_interop_dump OUTPUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path dir(argv[1]);
    std::filesystem::create_directories(dir);
    nlohmann::json index = nlohmann::json::array();
    for (const auto& c : evrace::msgs::test::all_type_cases()) {
      const auto cdr = c.sample_cdr();
      write_file(dir / (c.label + ".cdr"), std::string(cdr.begin(), cdr.end()));
      write_file(dir / (c.label + ".schema"), evrace::msgs::ros2msg_schema(c.ros_type));
      const nlohmann::json doc{{"type", c.ros_type}, {"value", c.sample_json()}};
      write_file(dir / (c.label + ".json"), doc.dump(2));
      index.push_back(c.label);
    }
    write_file(dir / "index.json", index.dump(2));
    std::printf("msgs_interop_dump: %zu samples written to %s\n", index.size(), dir.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msgs_interop_dump: %s\n", e.what());
    return 1;
  }
}
