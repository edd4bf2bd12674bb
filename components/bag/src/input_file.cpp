#include "input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

InputFile::InputFile(const std::filesystem::path& path) : name_(path.string())
{
  fd_ = ::open(name_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw BagError(fmt::format("{}: cannot open: {}", name_, std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw BagError(fmt::format("{}: not a regular file", name_));
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

InputFile::~InputFile()
{
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void InputFile::read_at(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const
{
  if (offset > size_ || n > size_ - offset) {
    throw BagError(fmt::format("{}: offset {}: read of {} bytes runs past the end of the file ({} bytes)",
                               name_, offset, n, size_));
  }
  out.resize(static_cast<size_t>(n));
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd_, out.data() + done, out.size() - done,
                              static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) {
      continue;
    }
    if (r <= 0) {
      throw BagError(fmt::format("{}: offset {}: read failed: {}", name_, offset + done,
                                 r < 0 ? std::strerror(errno) : "unexpected end of file"));
    }
    done += static_cast<size_t>(r);
  }
}

}  // namespace evrace::bag
