// Crash safety and write errors: SIGKILL mid-recording, a file size limit hit mid-recording
// (EFBIG, like a full disk) and a full device (ENOSPC, /dev/full).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/mcap_recover.hpp"
#include "evrace/bag/mcap_writer.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

uint64_t count_stream(const std::filesystem::path& p, StreamEnd& end)
{
  McapStreamReader r(p);
  McapMessage m;
  uint64_t n = 0;
  while (r.next(m)) ++n;
  end = r.end();
  return n;
}

TEST(McapCrash, GivenAWriterKilledWithSigkillWhenReadThenOnlyTheOpenChunkIsLost)
{
  TempDir dir("kill");
  const auto path = dir / "killed.mcap";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    McapWriterOptions o;
    o.compression = Compression::Zstd;
    o.chunk_size_bytes = 1 << 30;  // chunks end only where the test says
    McapWriter w(path, o);
    const uint16_t ch = w.add_channel(w.add_ros2_schema("event_camera_msgs/msg/EventPacket"),
                                      test::kEventsTopic, "cdr");
    for (int i = 0; i < 30; ++i) {
      w.write(ch, uint64_t(i), uint64_t(i), test::event_packet_cdr(i));
      if (i % 10 == 9) w.flush_chunk();  // three chunks of ten
    }
    for (int i = 30; i < 37; ++i) w.write(ch, uint64_t(i), uint64_t(i), test::event_packet_cdr(i));
    ::raise(SIGKILL);  // the open chunk (7 messages) is in memory only
    ::_exit(3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);

  StreamEnd end;
  EXPECT_EQ(count_stream(path, end), 30u);
  EXPECT_FALSE(end.complete);
  EXPECT_EQ(end.offset, std::filesystem::file_size(path));  // the file ends at a record boundary
  const RecoverResult r = recover_mcap(path, dir / "recovered.mcap");
  EXPECT_EQ(r.messages, 30u);
  EXPECT_EQ(r.chunks, 3u);
  McapIndexedReader ir(dir / "recovered.mcap");
  auto cursor = ir.messages();
  McapMessage m;
  int i = 0;
  while (cursor.next(m)) {
    EXPECT_EQ(m.data, test::event_packet_cdr(i));
    EXPECT_EQ(m.sequence, static_cast<uint32_t>(i));
    ++i;
  }
  EXPECT_EQ(i, 30);
}

TEST(McapCrash, GivenAFileSizeLimitHitMidRecordingWhenWritingThenErrorNamesFileAndOffsetAndDataSurvives)
{
  TempDir dir("efbig");
  const auto path = dir / "limited.mcap";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  constexpr rlim_t kLimit = 300 * 1024;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing the process
    rlimit lim{kLimit, kLimit};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    std::string msg = "no error";
    try {
      McapWriterOptions o;
      o.compression = Compression::None;
      o.chunk_size_bytes = 40 * 1024;
      McapWriter w(path, o);
      const uint16_t ch = w.add_channel(w.add_ros2_schema("event_camera_msgs/msg/EventPacket"),
                                        test::kEventsTopic, "cdr");
      for (int i = 0; i < 1000; ++i) w.write(ch, uint64_t(i), uint64_t(i), test::event_packet_cdr(i));
      w.close();
    } catch (const BagError& e) {
      msg = e.what();
    }
    [[maybe_unused]] const ssize_t n = ::write(fds[1], msg.data(), msg.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string msg;
  char buf[512];
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) msg.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));

  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("at offset"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_LE(std::filesystem::file_size(path), kLimit);

  StreamEnd end;
  const uint64_t kept = count_stream(path, end);
  EXPECT_GT(kept, 0u);
  EXPECT_FALSE(end.complete);
  EXPECT_EQ(end.offset, std::filesystem::file_size(path));  // rolled back to a record boundary
  const RecoverResult r = recover_mcap(path, dir / "recovered.mcap");
  EXPECT_EQ(r.messages, kept);
}

TEST(McapCrash, GivenAFullDeviceWhenCreatingAWriterThenNoSpaceErrorNamingFileAndOffset)
{
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    McapWriter w("/dev/full");
    FAIL() << "expected BagError";
  } catch (const BagError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/dev/full"), std::string::npos) << m;
    EXPECT_NE(m.find("at offset 0"), std::string::npos) << m;
    EXPECT_NE(m.find(std::strerror(ENOSPC)), std::string::npos) << m;
  }
}

TEST(McapWriter, GivenAClosedWriterWhenWrittenThenItRefusesClearly)
{
  TempDir dir("closed");
  McapWriter w(dir / "c.mcap");
  const uint16_t ch = w.add_channel(w.add_ros2_schema("geometry_msgs/msg/TwistStamped"), "/t", "cdr");
  w.close();
  try {
    w.write(ch, 1, 1, test::twist_cdr(1));
    FAIL() << "expected BagError";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("closed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::bag
