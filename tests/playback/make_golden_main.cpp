// playback_make_golden [--detector] <folder>: regenerates the playback tests' golden capture(s).
//   build/.../tests/playback/playback_make_golden tests/playback/golden/driver_synthetic_evt3
//   build/.../tests/playback/playback_make_golden --detector tests/playback/golden/detector_tiny_synthetic
// (the folder must not exist; --detector replays golden/driver_synthetic_evt3 into the detector).
// Review the diff of `evrace bag info` before committing.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <exception>

#include "playback_chain.hpp"
#ifdef EVRACE_HAVE_DETECTOR_CHAIN
#include "detector_chain.hpp"
#endif

int main(int argc, char** argv) {
  const bool detector = argc == 3 && std::strcmp(argv[1], "--detector") == 0;
  if (argc != 2 && !detector) {
    std::fprintf(stderr, "usage: %s [--detector] <output bag folder>\n", argv[0]);
    return 2;
  }
  const char* out = argv[argc - 1];
  try {
    evrace::core::ParticipantOptions po;
    po.node_name = "playback_make_golden";
    po.domain_id = 1 + static_cast<int>(::getpid() % 230);
    po.profiles_file = EVRACE_QOS_FILE;
    uint64_t n = 0;
    if (detector) {
#ifdef EVRACE_HAVE_DETECTOR_CHAIN
      evrace::core::set_intraprocess_delivery(false);
      n = evrace::playback::record_detector_capture(EVRACE_PLAYBACK_GOLDEN_DIR "/driver_synthetic_evt3", out, po);
#else
      std::fprintf(stderr, "playback_make_golden: built without the detector\n");
      return 2;
#endif
    } else {
      n = evrace::playback::record_driver_capture(out, po);
    }
    std::printf("%s: %llu messages\n", out, static_cast<unsigned long long>(n));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "playback_make_golden: %s\n", e.what());
    return 1;
  }
  return 0;
}
