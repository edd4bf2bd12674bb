#pragma once
// Shared by the recorder/player tests: a DDS domain of this process, participant options.

#include <unistd.h>

#include <string>

#include "evrace/core/participant.hpp"

namespace evrace::recorder::test {

// A domain of our own, so parallel test processes never see each other.
inline int test_domain() { return 1 + static_cast<int>(::getpid() % 230); }

inline core::ParticipantOptions participant(const std::string& node) {
  core::ParticipantOptions o;
  o.node_name = node;
  o.profiles_file = EVRACE_QOS_FILE;
  o.domain_id = test_domain();
  return o;
}

}  // namespace evrace::recorder::test
