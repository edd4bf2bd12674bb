#pragma once
// An append-only file written with write(2), so that a failure (ENOSPC, EFBIG, EIO) is reported
// with the file name, the byte offset and errno's text, and can be rolled back to the last
// complete record group.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace evrace::bag {

class OutputFile {
 public:
  explicit OutputFile(const std::filesystem::path& path);  // creates or truncates
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Writes all bytes at the end. On failure truncates the file back to where this call started
  // (best effort) and throws BagError naming file, offset and the error.
  void append(std::span<const uint8_t> bytes);
  void sync();   // fdatasync: the bytes survive a power loss
  void close();  // idempotent
  uint64_t size() const { return size_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

}  // namespace evrace::bag
