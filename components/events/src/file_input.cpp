// Block-buffered file input/output and the "% " header parser shared by the file formats.
#include <cerrno>
#include <cstring>

#include <fmt/core.h>

#include "file_input.hpp"

namespace evrace::events::detail {

namespace {
constexpr size_t kMaxHeaderLine = 64 * 1024;   // a longer "% " line is binary data, not a header
constexpr size_t kMaxHeaderBytes = 1 << 20;
}  // namespace

BlockInput::BlockInput(const std::filesystem::path& path, size_t block_bytes)
    : name_(path.string()), block_bytes_(block_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw FormatError(fmt::format("{}: is a directory, not an event file", name_));
  }
  file_.reset(std::fopen(name_.c_str(), "rb"));
  if (!file_) {
    throw FormatError(fmt::format("{}: cannot open: {}", name_, std::strerror(errno)));
  }
  const auto size = std::filesystem::file_size(path, ec);
  file_bytes_ = ec ? 0 : size;
  buffer_.resize(block_bytes_);
}

bool BlockInput::refill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (buffer_.size() < end_ + block_bytes_) buffer_.resize(end_ + block_bytes_);
  const size_t got = std::fread(buffer_.data() + end_, 1, block_bytes_, file_.get());
  if (got == 0 && std::ferror(file_.get())) {
    throw FormatError(fmt::format("{}: read error at offset {}: {}", name_, consumed_ + size(),
                                  std::strerror(errno)));
  }
  end_ += got;
  return got > 0;
}

bool BlockInput::ensure(size_t n) {
  while (size() < n) {
    if (!refill()) return false;
  }
  return true;
}

std::vector<std::string> read_percent_header(BlockInput& in) {
  std::vector<std::string> lines;
  uint64_t header_bytes = 0;
  while (in.ensure(1) && in.data()[0] == '%') {
    // Find the end of this line, pulling in more blocks if needed.
    size_t length = 0;
    for (;;) {
      const auto* start = in.data();
      const auto* nl = static_cast<const uint8_t*>(std::memchr(start, '\n', in.size()));
      if (nl) {
        length = static_cast<size_t>(nl - start);
        break;
      }
      if (in.size() > kMaxHeaderLine) {
        throw FormatError(fmt::format("{}: header line at offset {} has no end of line within {} bytes",
                                      in.name(), in.offset(), kMaxHeaderLine));
      }
      if (!in.refill()) {
        throw FormatError(fmt::format("{}: file ends inside the header line at offset {}",
                                      in.name(), in.offset()));
      }
    }
    if (length > kMaxHeaderLine) {
      throw FormatError(fmt::format("{}: header line at offset {} is {} bytes long (binary data?)",
                                    in.name(), in.offset(), length));
    }
    std::string line(reinterpret_cast<const char*>(in.data()), length);
    in.consume(length + 1);
    header_bytes += length + 1;
    if (header_bytes > kMaxHeaderBytes) {
      throw FormatError(fmt::format("{}: header is larger than {} bytes", in.name(), kMaxHeaderBytes));
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t skip = 1;
    if (line.size() > 1 && line[1] == ' ') skip = 2;
    line.erase(0, skip);
    if (line == "end") break;
    lines.push_back(std::move(line));
  }
  return lines;
}

bool header_value(const std::string& line, const std::string& key, std::string& value) {
  if (line.size() <= key.size() || line.compare(0, key.size(), key) != 0) return false;
  const char sep = line[key.size()];
  if (sep != ' ' && sep != '=' && sep != ':') return false;
  size_t start = key.size() + 1;
  while (start < line.size() && line[start] == ' ') ++start;
  value = line.substr(start);
  return true;
}

BlockOutput::BlockOutput(const std::filesystem::path& path) : name_(path.string()) {
  file_.reset(std::fopen(name_.c_str(), "wb"));
  if (!file_) {
    throw FormatError(fmt::format("{}: cannot create: {}", name_, std::strerror(errno)));
  }
  buffer_.reserve(BlockInput::kDefaultBlockBytes + 4096);
}

void BlockOutput::append(const void* bytes, size_t n) {
  const auto* p = static_cast<const uint8_t*>(bytes);
  buffer_.insert(buffer_.end(), p, p + n);
}

void BlockOutput::flush() {
  if (!file_ || buffer_.empty()) return;
  const size_t put = std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get());
  if (put != buffer_.size()) {
    const int err = errno;
    file_.reset();
    throw FormatError(fmt::format("{}: write failed: {}", name_, std::strerror(err)));
  }
  buffer_.clear();
}

void BlockOutput::close() {
  if (!file_) return;
  flush();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0) {
    throw FormatError(fmt::format("{}: closing failed: {}", name_, std::strerror(errno)));
  }
}

std::string WriteCheck::problem(const Event& e) const {
  if (e.t_ns < last_t_ns_) {
    return fmt::format("{}: event #{}: time {} ns goes backwards (previous {} ns)", name_, written_,
                       e.t_ns, last_t_ns_);
  }
  if (e.x > max_coordinate_ || e.y > max_coordinate_ || e.p > 1 ||
      (resolution_.known() && !resolution_.contains(e))) {
    return fmt::format("{}: event #{}: x {} y {} p {} outside the resolution {}x{}", name_,
                       written_, e.x, e.y, e.p, resolution_.width, resolution_.height);
  }
  return {};
}

}  // namespace evrace::events::detail
