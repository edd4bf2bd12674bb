// Given a bringup file, when it is loaded, then args are substituted and overrides applied, and
// every kind of bad file fails with a message naming the file, the key path and the bad value.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "evrace/launch/launch_file.hpp"
#include "launch_test_helpers.hpp"

namespace evrace::launch {
namespace {

using testing::ScratchDir;

const char* const kGoodFile = R"(# a bringup file
launch:
  description: "two processes"
  args:
    duration_s: 60
    model: models/gate_detector.evnn
  processes:
    - name: flightsim
      host: drone
      command: [evrace, flightsim, --duration-s, "${duration_s}", --model, "${model}"]
      required: true
      env: {EVRACE_LOG: info, RUN_FOR: "${duration_s}s"}
      delay_s: 0.5
      cwd: ./${model}
    - name: echo
      command: [sh, -c, "echo $$HOME $${literal} 3"]
)";

// The message of the std::runtime_error that loading `text` throws ("" if it loads).
std::string load_error(const ScratchDir& dir, const std::string& text, const LoadOptions& options = {}) {
  const std::string path = dir.write("bringup.yaml", text);
  try {
    load_launch_file(path, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

LoadOptions with_exe(const std::string& exe) {
  LoadOptions options;
  options.evrace_executable = exe;
  return options;
}

TEST(LaunchFile, LoadsProcessesWithArgsSubstituted) {
  ScratchDir dir;
  const LaunchDescription d = load_launch_file(dir.write("b.yaml", kGoodFile), with_exe("/opt/bin/evrace"));
  EXPECT_EQ(d.description, "two processes");
  ASSERT_EQ(d.processes.size(), 2u);
  const ProcessSpec& sim = d.processes[0];
  EXPECT_EQ(sim.name, "flightsim");
  EXPECT_EQ(sim.host, Host::kDrone);
  EXPECT_EQ(sim.command, (std::vector<std::string>{"/opt/bin/evrace", "flightsim", "--duration-s", "60", "--model",
                                                   "models/gate_detector.evnn"}));
  EXPECT_TRUE(sim.required);
  ASSERT_EQ(sim.env.size(), 2u);
  EXPECT_EQ(sim.env[0], (std::pair<std::string, std::string>{"EVRACE_LOG", "info"}));
  EXPECT_EQ(sim.env[1], (std::pair<std::string, std::string>{"RUN_FOR", "60s"}));
  EXPECT_DOUBLE_EQ(sim.delay_s, 0.5);
  EXPECT_EQ(sim.cwd, "./models/gate_detector.evnn");
}

TEST(LaunchFile, DefaultsAndDollarsThatAreNotArgs) {
  ScratchDir dir;
  const LaunchDescription d = load_launch_file(dir.write("b.yaml", kGoodFile), with_exe("/opt/bin/evrace"));
  const ProcessSpec& echo = d.processes[1];
  EXPECT_EQ(echo.host, Host::kAny);
  EXPECT_FALSE(echo.required);
  EXPECT_TRUE(echo.env.empty());
  EXPECT_EQ(echo.delay_s, 0.0);
  EXPECT_EQ(echo.cwd, "");
  // Only a first word `evrace` is resolved; `$` without `{` stays for the shell; `$${` is a literal `${`.
  EXPECT_EQ(echo.command, (std::vector<std::string>{"sh", "-c", "echo $$HOME ${literal} 3"}));
}

TEST(LaunchFile, OverridesReplaceDefaults) {
  ScratchDir dir;
  LoadOptions options = with_exe("evrace");
  options.overrides = {{"duration_s", "5"}};
  const LaunchDescription d = load_launch_file(dir.write("b.yaml", kGoodFile), options);
  EXPECT_EQ(d.processes[0].command[3], "5");
  EXPECT_EQ(d.args[0], (std::pair<std::string, std::string>{"duration_s", "5"}));
  EXPECT_EQ(d.args[1].second, "models/gate_detector.evnn");
}

TEST(LaunchFile, EvraceWordIsThisExecutableByDefault) {
  ScratchDir dir;
  const LaunchDescription d = load_launch_file(dir.write("b.yaml", kGoodFile));
  EXPECT_EQ(d.processes[0].command[0], self_executable());
  EXPECT_EQ(self_executable().front(), '/');
  EXPECT_NE(self_executable().find("test_launch"), std::string::npos);
}

TEST(LaunchFile, ArgWithoutDefaultMustBeGiven) {
  ScratchDir dir;
  const std::string text = "launch:\n  args: {target:}\n  processes:\n    - {name: a, command: [echo, '${target}']}\n";
  const std::string e = load_error(dir, text);
  EXPECT_NE(e.find("launch.args.target"), std::string::npos) << e;
  EXPECT_NE(e.find("--arg target=VALUE"), std::string::npos) << e;
  LoadOptions options;
  options.overrides = {{"target", "gate3"}};
  EXPECT_EQ(load_launch_file(dir.file("bringup.yaml"), options).processes[0].command[1], "gate3");
}

TEST(LaunchFile, UndeclaredOverrideIsAnError) {
  ScratchDir dir;
  LoadOptions options;
  options.overrides = {{"durration_s", "5"}};
  const std::string e = load_error(dir, kGoodFile, options);
  EXPECT_NE(e.find(dir.file("bringup.yaml")), std::string::npos) << e;
  EXPECT_NE(e.find("'durration_s' is not declared"), std::string::npos) << e;
  EXPECT_NE(e.find("duration_s, model"), std::string::npos) << e;
}

TEST(LaunchFile, UnknownArgNamesFileProcessAndName) {
  ScratchDir dir;
  const std::string e = load_error(dir, "launch:\n  args: {a: 1}\n  processes:\n"
                                        "    - {name: first, command: [echo]}\n"
                                        "    - {name: second, command: [echo, 'x${nope}y']}\n");
  EXPECT_NE(e.find(dir.file("bringup.yaml")), std::string::npos) << e;
  EXPECT_NE(e.find("launch.processes[1].command[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("process 'second'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown arg 'nope'"), std::string::npos) << e;
}

TEST(LaunchFile, MissingFileAndSyntaxErrors) {
  ScratchDir dir;
  try {
    load_launch_file(dir.file("absent.yaml"));
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("absent.yaml") + ": cannot read"), std::string::npos) << e.what();
  }
  const std::string e = load_error(dir, "launch:\n  processes:\n    - name: [a\n");
  EXPECT_NE(e.find(dir.file("bringup.yaml") + ":4:"), std::string::npos) << e;  // the line yaml-cpp stops at
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

struct BadFile {
  const char* what;
  const char* text;
  const char* key;    // the key path the message must name
  const char* value;  // and the bad value (or the reason, when the key is missing)
};

const BadFile kBadFiles[] = {
    {"no launch", "{}\n", "launch is missing", "launch:"},
    {"launch is a list", "launch:\n  - name: a\n", "launch = ", "name: a"},
    {"unknown top key", "lanch: {}\n", "lanch", "unknown key"},
    {"no processes", "launch: {description: x}\n", "launch.processes is missing", "processes"},
    {"empty processes", "launch: {processes: []}\n", "launch.processes", "non-empty"},
    {"no name", "launch:\n  processes:\n    - {command: [echo]}\n", "launch.processes[0].name is missing", "name"},
    {"no command", "launch:\n  processes:\n    - {name: a}\n", "launch.processes[0].command is missing", "'a'"},
    {"bad name", "launch:\n  processes:\n    - {name: Flight Sim, command: [echo]}\n", "launch.processes[0].name",
     "'Flight Sim'"},
    {"duplicate", "launch:\n  processes:\n    - {name: a, command: [echo]}\n    - {name: b, command: [echo]}\n"
                  "    - {name: a, command: [echo]}\n",
     "launch.processes[2].name = 'a'", "duplicate name (also launch.processes[0])"},
    {"bad host", "launch:\n  processes:\n    - {name: a, command: [echo]}\n    - {name: b, command: [echo]}\n"
                 "    - {name: c, host: boat, command: [echo]}\n",
     "launch.processes[2].host = 'boat'", "drone, ground or any"},
    {"negative delay", "launch:\n  processes:\n    - {name: a, command: [echo], delay_s: -1}\n",
     "launch.processes[0].delay_s = '-1'", "negative"},
    {"delay not a number", "launch:\n  processes:\n    - {name: a, command: [echo], delay_s: soon}\n",
     "launch.processes[0].delay_s = 'soon'", "seconds"},
    {"command a string", "launch:\n  processes:\n    - {name: a, command: evrace demo}\n",
     "launch.processes[0].command = 'evrace demo'", "list of words"},
    {"command word a map", "launch:\n  processes:\n    - {name: a, command: [echo, {x: 1}]}\n",
     "launch.processes[0].command[1]", "{x: 1}"},
    {"required not a bool", "launch:\n  processes:\n    - {name: a, command: [echo], required: maybe}\n",
     "launch.processes[0].required = 'maybe'", "true or false"},
    {"env a list", "launch:\n  processes:\n    - {name: a, command: [echo], env: [A]}\n",
     "launch.processes[0].env = [A]", "map"},
    {"unknown process key", "launch:\n  processes:\n    - {name: a, command: [echo], hots: drone}\n",
     "launch.processes[0].hots = 'drone'", "unknown key"},
    {"args a list", "launch:\n  args: [a]\n  processes:\n    - {name: a, command: [echo]}\n", "launch.args = [a]",
     "map"},
};

TEST(LaunchFile, EveryBadFileNamesFileKeyAndValue) {
  ScratchDir dir;
  for (const BadFile& bad : kBadFiles) {
    const std::string e = load_error(dir, bad.text);
    EXPECT_NE(e.find(dir.file("bringup.yaml")), std::string::npos) << bad.what << ": " << e;
    EXPECT_NE(e.find(bad.key), std::string::npos) << bad.what << ": " << e;
    EXPECT_NE(e.find(bad.value), std::string::npos) << bad.what << ": " << e;
  }
}

TEST(LaunchFile, ArgOverrideText) {
  EXPECT_EQ(parse_arg_override("model=a=b.evnn"), (std::pair<std::string, std::string>{"model", "a=b.evnn"}));
  EXPECT_EQ(parse_arg_override("empty="), (std::pair<std::string, std::string>{"empty", ""}));
  EXPECT_THROW(parse_arg_override("novalue"), std::runtime_error);
  EXPECT_THROW(parse_arg_override("=5"), std::runtime_error);
}

}  // namespace
}  // namespace evrace::launch
