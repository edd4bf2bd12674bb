// Given a launch, when a host is picked, then its entries and the `any` ones run; the dry run
// shows each command line as a shell would need it.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "evrace/launch/launch_file.hpp"
#include "launch_test_helpers.hpp"

namespace evrace::launch {
namespace {

std::vector<std::string> names(const std::vector<ProcessSpec>& processes) {
  std::vector<std::string> result;
  for (const ProcessSpec& p : processes) result.push_back(p.name);
  return result;
}

LaunchDescription three_hosts() {
  LaunchDescription d;
  for (const auto& [name, host] : {std::pair{"driver", Host::kDrone}, std::pair{"monitor", Host::kAny},
                                   std::pair{"viewer", Host::kGround}}) {
    ProcessSpec p = testing::shell_process(name, "true");
    p.host = host;
    d.processes.push_back(p);
  }
  return d;
}

TEST(HostSelection, DroneGroundAndAll) {
  const LaunchDescription d = three_hosts();
  EXPECT_EQ(names(select_host(d, HostSelection::kDrone)), (std::vector<std::string>{"driver", "monitor"}));
  EXPECT_EQ(names(select_host(d, HostSelection::kGround)), (std::vector<std::string>{"monitor", "viewer"}));
  EXPECT_EQ(names(select_host(d, HostSelection::kAll)), (std::vector<std::string>{"driver", "monitor", "viewer"}));
}

TEST(HostSelection, ParsesItsName) {
  EXPECT_EQ(parse_host_selection("drone"), HostSelection::kDrone);
  EXPECT_EQ(parse_host_selection("ground"), HostSelection::kGround);
  EXPECT_EQ(parse_host_selection("all"), HostSelection::kAll);
  EXPECT_THROW(parse_host_selection("any"), std::runtime_error);
  EXPECT_STREQ(host_name(Host::kAny), "any");
}

TEST(ShellQuote, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(shell_quote("params/flightsim.yaml"), "params/flightsim.yaml");
  EXPECT_EQ(shell_quote("--duration-s=60"), "--duration-s=60");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_join({"sh", "-c", "echo hi"}), "sh -c 'echo hi'");
}

TEST(DryRun, ShowsCommandEnvAndHost) {
  ProcessSpec p = testing::shell_process("viewer", "echo 'hi there'");
  p.host = Host::kGround;
  p.required = true;
  p.delay_s = 0.5;
  p.env = {{"EVRACE_LOG", "debug level"}};
  const std::string text = describe({p});
  EXPECT_NE(text.find("viewer (host ground, required, delay 0.5 s)"), std::string::npos) << text;
  EXPECT_NE(text.find("command: /bin/sh -c 'echo '\\''hi there'\\'''"), std::string::npos) << text;
  EXPECT_NE(text.find("env:     EVRACE_LOG='debug level'"), std::string::npos) << text;
}

}  // namespace
}  // namespace evrace::launch
