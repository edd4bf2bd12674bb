// Given /bin/sh children, when the supervisor runs them, then their lines come out prefixed,
// a required exit or a shutdown request stops the rest (SIGINT, then SIGTERM), and the exit code
// and summary say which failed. A 30 s guard only keeps a broken supervisor from hanging the suite.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "evrace/launch/supervisor.hpp"
#include "launch_test_helpers.hpp"

namespace evrace::launch {
namespace {

using testing::ScratchDir;
using testing::shell_process;

struct Outcome {
  int code = -1;
  std::string out, err;
  bool guard_fired = false;  // the run had to be stopped by the hang guard
};

// Runs the supervisor on this thread; `meanwhile` runs on another (e.g. to request a shutdown).
Outcome run(const std::vector<ProcessSpec>& processes, SupervisorOptions options = {},
            const std::function<void(Supervisor&, const std::atomic<bool>& finished)>& meanwhile = {}) {
  Supervisor supervisor;
  std::ostringstream out, err;
  std::mutex mutex;
  std::condition_variable done_cv;
  std::atomic<bool> finished{false};
  std::atomic<bool> fired{false};
  std::thread guard([&] {
    std::unique_lock<std::mutex> lock(mutex);
    if (!done_cv.wait_for(lock, std::chrono::seconds(30), [&] { return finished.load(); })) {
      fired = true;
      for (int i = 0; i < 3; ++i) supervisor.request_shutdown();  // SIGINT, SIGTERM, SIGKILL
    }
  });
  std::thread helper;
  if (meanwhile) helper = std::thread([&] { meanwhile(supervisor, finished); });
  const int code = supervisor.run(processes, options, out, err);
  {
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
  }
  done_cv.notify_all();
  guard.join();
  if (helper.joinable()) helper.join();
  return {code, out.str(), err.str(), fired.load()};
}

// Waits (up to 30 s, or until the run ends) for a child to create `path`.
bool wait_for_file(const std::string& path, const std::atomic<bool>& finished) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!finished && std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// The PID from the supervisor's "process started with pid [PID]: name" line.
std::string pid_of(const std::string& out, const std::string& name) {
  const size_t at = out.find("]: " + name + "\n");
  if (at == std::string::npos) return "(" + name + " never started)";
  const size_t open = out.rfind('[', at);
  return out.substr(open + 1, at - open - 1);
}

// The prefix of a process's output lines, "[name-PID]".
std::string tag(const std::string& out, const std::string& name) { return "[" + name + "-" + pid_of(out, name) + "]"; }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Supervisor, PrefixesStdoutAndStderrLinesIncludingPartialOnes) {
  const Outcome r = run({shell_process("talker", "echo out-line; echo err-line >&2; printf partial-out; "
                                                 "printf partial-err >&2")});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string t = tag(r.out, "talker");
  EXPECT_TRUE(contains(r.out, t + " out-line\n" + t + " partial-out\n")) << r.out;
  EXPECT_TRUE(contains(r.err, t + " err-line\n" + t + " partial-err\n")) << r.err;
  EXPECT_FALSE(contains(r.out, "err-line")) << r.out;
  EXPECT_TRUE(contains(r.out, "[INFO] [launch]: process started with pid [")) << r.out;
  EXPECT_TRUE(contains(r.out, "process has finished cleanly [pid " + pid_of(r.out, "talker") + "]")) << r.out;
  EXPECT_LT(r.out.find("partial-out"), r.out.find("finished cleanly")) << r.out;
}

TEST(Supervisor, FlushesThePartialLineWhenAGrandchildKeepsThePipeOpen) {
  // The background sleep holds stdout after sh exits: the line must come out at sh's exit.
  const Outcome r = run({shell_process("parent", "sleep 2 & printf partial-held")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, tag(r.out, "parent") + " partial-held\n")) << r.out;
  EXPECT_LT(r.out.find("partial-held"), r.out.find("finished cleanly")) << r.out;
}

TEST(Supervisor, ColoursThePrefixOnlyWhenAsked) {
  SupervisorOptions options;
  options.color = true;
  EXPECT_TRUE(contains(run({shell_process("a", "echo hi")}, options).out, "\033["));
  EXPECT_FALSE(contains(run({shell_process("a", "echo hi")}).out, "\033["));
}

TEST(Supervisor, PassesEnvAndCwd) {
  ScratchDir dir;
  ProcessSpec p = shell_process("env", "echo \"var=$EVRACE_TEST_VAR dir=$(pwd)\"");
  p.env = {{"EVRACE_TEST_VAR", "from-launch"}};
  p.cwd = dir.path();
  const Outcome r = run({p});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "var=from-launch dir=" + std::filesystem::canonical(dir.path()).string())) << r.out;
}

TEST(Supervisor, RequiredExitStopsTheOthers) {
  ProcessSpec quick = shell_process("quick", "echo done");
  quick.required = true;
  ProcessSpec sleeper;  // no shell: dash can lose a SIGINT that comes while it forks (README)
  sleeper.name = "sleeper";
  sleeper.command = {"sleep", "60"};
  const Outcome r = run({sleeper, quick});
  EXPECT_FALSE(r.guard_fired) << "sleep 60 was not stopped";
  EXPECT_EQ(r.code, 0) << r.err;  // stopped by the launcher's SIGINT: clean
  EXPECT_TRUE(contains(r.out, "required process 'quick' has exited: stopping the others")) << r.out;
  EXPECT_TRUE(contains(r.out, "finished cleanly [pid " + pid_of(r.out, "sleeper") + "]")) << r.out;
}

TEST(Supervisor, RequiredExitCancelsProcessesNotStartedYet) {
  ProcessSpec quick = shell_process("quick", "true");
  quick.required = true;
  ProcessSpec late = shell_process("late", "echo late-ran");
  late.delay_s = 25;
  const Outcome r = run({quick, late});
  EXPECT_FALSE(r.guard_fired);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.out, "late-ran")) << r.out;
  EXPECT_TRUE(contains(r.out, "[INFO] [launch]: not started: late")) << r.out;
}

TEST(Supervisor, ShutdownRequestSendsSigint) {
  ScratchDir dir;
  const std::string ready = dir.file("ready");
  // The shell waits with the `wait` builtin, which a trapped SIGINT interrupts, and forks nothing
  // after `ready` (dash can lose a SIGINT that comes while it forks).
  const std::string script =
      "sleep 60 & child=$!; trap 'echo got-int; kill $child; exit 0' INT; : > " + ready + "; wait";
  const Outcome r = run({shell_process("trapper", script)}, {},
                        [&](Supervisor& s, const std::atomic<bool>& finished) {
                          if (wait_for_file(ready, finished)) s.request_shutdown();
                        });
  EXPECT_FALSE(r.guard_fired);
  EXPECT_TRUE(contains(r.out, tag(r.out, "trapper") + " got-int\n")) << r.out << r.err;
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Supervisor, ChildIgnoringSigintGetsSigtermAfterTheTimeout) {
  ScratchDir dir;
  const std::string ready = dir.file("ready");
  SupervisorOptions options;
  options.sigterm_timeout_s = 0.5;
  const std::string script =
      "trap '' INT; sleep 60 & child=$!; trap 'echo got-term; kill $child; exit 0' TERM; : > " + ready + "; wait";
  const Outcome r = run({shell_process("stubborn", script)}, options, [&](Supervisor& s, const std::atomic<bool>& f) {
    if (wait_for_file(ready, f)) s.request_shutdown();
  });
  EXPECT_FALSE(r.guard_fired);
  EXPECT_TRUE(contains(r.err, "still running 0.5 s after SIGINT, escalating to SIGTERM")) << r.err;
  EXPECT_TRUE(contains(r.out, tag(r.out, "stubborn") + " got-term\n")) << r.out;
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Supervisor, SecondShutdownRequestEscalatesAtOnce) {
  ScratchDir dir;
  const std::string ready = dir.file("ready");
  SupervisorOptions options;
  options.sigterm_timeout_s = 60;  // longer than the guard: only the second request can stop it
  const Outcome r = run({shell_process("stubborn", "trap '' INT; : > " + ready + "; sleep 60")}, options,
                        [&](Supervisor& s, const std::atomic<bool>& f) {
                          if (!wait_for_file(ready, f)) return;
                          s.request_shutdown();
                          s.request_shutdown();
                        });
  EXPECT_FALSE(r.guard_fired);
  EXPECT_TRUE(contains(r.err, "at a second shutdown request, escalating to SIGTERM")) << r.err;
  EXPECT_EQ(r.code, 1);  // killed by SIGTERM is a failure
  EXPECT_TRUE(contains(r.err, "1 of 1 processes failed: stubborn (exit code -15 (SIGTERM))")) << r.err;
}

TEST(Supervisor, FailingChildGivesExitCodeOneAndIsNamed) {
  const Outcome r = run({shell_process("fine", "exit 0"), shell_process("broken", "exit 3")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "[ERROR] [launch]: process has died [pid " + pid_of(r.out, "broken") +
                                  ", exit code 3, cmd '/bin/sh -c 'exit 3''")) << r.err;
  EXPECT_TRUE(contains(r.err, "1 of 2 processes failed: broken (exit code 3)")) << r.err;
  EXPECT_FALSE(contains(r.err, "fine (")) << r.err;
}

TEST(Supervisor, CommandThatCannotStartFails) {
  ProcessSpec missing;
  missing.name = "missing";
  missing.command = {"/nonexistent/evrace-no-such-program"};
  const Outcome r = run({missing});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "process 'missing' could not start: cannot run '/nonexistent/evrace-no-such-program': "
                              "No such file or directory")) << r.err;
}

TEST(Supervisor, DelayedProcessStartsAfterTheOthers) {
  ProcessSpec late = shell_process("late", "echo late-ran");
  late.delay_s = 0.3;
  const Outcome r = run({late, shell_process("early", "echo early-ran")});
  EXPECT_EQ(r.code, 0) << r.err;
  const size_t early = r.out.find("]: early\n");
  const size_t late_start = r.out.find("]: late\n");
  ASSERT_NE(early, std::string::npos) << r.out;
  ASSERT_NE(late_start, std::string::npos) << r.out;
  EXPECT_LT(early, late_start) << r.out;
  EXPECT_TRUE(contains(r.out, "late-ran")) << r.out;
}

}  // namespace
}  // namespace evrace::launch
