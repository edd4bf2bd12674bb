#pragma once
// Little-endian binary writing and bounds-checked reading shared by the model and optimiser files.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace evrace::nn::binio {

inline void put_bytes(std::vector<uint8_t>& out, const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  out.insert(out.end(), b, b + n);
}

// Integers and floats are written as their little-endian bytes (the host must be little-endian;
// checked in the .cpp files with std::endian).
template <class T>
void put(std::vector<uint8_t>& out, T v) {
  put_bytes(out, &v, sizeof v);
}

inline void put_string(std::vector<uint8_t>& out, const std::string& s) {
  put<uint32_t>(out, static_cast<uint32_t>(s.size()));
  put_bytes(out, s.data(), s.size());
}

// Reads from a byte buffer; every read past the end throws std::runtime_error
// "<source>: truncated at offset N (needs M more bytes for <what>)".
class Reader {
 public:
  Reader(const uint8_t* data, size_t size, std::string source) : data_(data), size_(size), source_(std::move(source)) {}

  void bytes(void* p, size_t n, const char* what) {
    if (size_ - pos_ < n) {
      throw std::runtime_error(source_ + ": truncated at offset " + std::to_string(pos_) + " (needs " +
                               std::to_string(n) + " bytes for " + what + ", " + std::to_string(size_ - pos_) +
                               " left)");
    }
    std::memcpy(p, data_ + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }
  std::string string(const char* what) {
    const auto n = get<uint32_t>(what);
    if (n > size_ - pos_) {
      throw std::runtime_error(source_ + ": " + what + " length " + std::to_string(n) + " at offset " +
                               std::to_string(pos_ - 4) + " runs past the end (truncated or corrupt)");
    }
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  size_t offset() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  const std::string& source() const { return source_; }

 private:
  const uint8_t* data_;
  size_t size_;
  std::string source_;
  size_t pos_ = 0;
};

// FNV-1a 64-bit over a byte range.
inline uint64_t fnv1a64(const uint8_t* p, size_t n) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace evrace::nn::binio
