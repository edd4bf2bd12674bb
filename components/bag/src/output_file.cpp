#include "output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

OutputFile::OutputFile(const std::filesystem::path& path) : name_(path.string())
{
  fd_ = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw BagError(fmt::format("{}: cannot create: {}", name_, std::strerror(errno)));
  }
}

OutputFile::~OutputFile() { close(); }

void OutputFile::append(std::span<const uint8_t> bytes)
{
  if (fd_ < 0) {
    throw BagError(fmt::format("{}: write at offset {} after the file was closed", name_, size_));
  }
  const uint64_t start = size_;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;  // a zero-byte write means the device is full
      // Roll back the partial record group so the file ends at a record boundary.
      if (::ftruncate(fd_, static_cast<off_t>(start)) == 0) {
        ::lseek(fd_, static_cast<off_t>(start), SEEK_SET);
      }
      size_ = start;
      throw BagError(fmt::format("{}: write of {} bytes at offset {} failed: {} (the file keeps the "
                                 "{} bytes before that offset)",
                                 name_, bytes.size(), start + done, std::strerror(err), start));
    }
    done += static_cast<size_t>(n);
  }
  size_ += bytes.size();
}

void OutputFile::sync()
{
  if (fd_ >= 0 && ::fdatasync(fd_) != 0 && errno != EINVAL) {
    throw BagError(fmt::format("{}: fdatasync at offset {} failed: {}", name_, size_,
                               std::strerror(errno)));
  }
}

void OutputFile::close()
{
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace evrace::bag
