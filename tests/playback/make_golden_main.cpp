// playback_make_golden <folder>: regenerates the playback tests' golden capture(s).
//   build/.../tests/playback/playback_make_golden tests/playback/golden/driver_synthetic_evt3
// (the folder must not exist). Review the diff of `evrace bag info` before committing.
#include <unistd.h>

#include <cstdio>
#include <exception>

#include "playback_chain.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output bag folder>\n", argv[0]);
    return 2;
  }
  try {
    evrace::core::ParticipantOptions po;
    po.node_name = "playback_make_golden";
    po.domain_id = 1 + static_cast<int>(::getpid() % 230);
    po.profiles_file = EVRACE_QOS_FILE;
    const uint64_t n = evrace::playback::record_driver_capture(argv[1], po);
    std::printf("%s: %llu messages\n", argv[1], static_cast<unsigned long long>(n));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "playback_make_golden: %s\n", e.what());
    return 1;
  }
  return 0;
}
