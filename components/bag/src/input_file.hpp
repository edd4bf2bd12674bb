#pragma once
// Positional reads (pread) of a whole file with errors that name it. Internal to evrace_bag.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace evrace::bag {

class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path);  // throws BagError
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  uint64_t size() const { return size_; }
  const std::string& name() const { return name_; }
  // Reads exactly n bytes at offset into out (resized). Throws BagError past the end or on EIO.
  void read_at(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const;

 private:
  std::string name_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

inline uint64_t load_u64(const uint8_t* p)
{
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    v |= uint64_t{p[i]} << (8 * i);
  }
  return v;
}

inline uint32_t load_u32(const uint8_t* p)
{
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

}  // namespace evrace::bag
