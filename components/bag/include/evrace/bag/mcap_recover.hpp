#pragma once
// Restores a readable, indexed MCAP file from one that a crash, a SIGKILL or a full disk cut short
// (no DataEnd/summary/Footer, possibly a half-written last chunk). Backs `evrace bag recover`.

#include <cstdint>
#include <filesystem>
#include <string>

namespace evrace::bag {

struct RecoverResult {
  uint64_t messages = 0;       // messages in the recovered file
  uint64_t chunks = 0;         // chunks in the recovered file
  uint64_t input_bytes_used = 0;  // the input was good up to this offset
  uint64_t input_bytes = 0;       // input file size
  bool input_was_complete = false;  // the input already had a valid summary and footer
  std::string stop_reason;          // why reading stopped (truncation or corruption), "" if complete
};

// Reads `input` record by record and writes `output` with every Schema, Channel and every message
// of the complete, CRC-valid chunks (same chunk boundaries, the input's chunk compression, same
// log/publish times and sequence numbers), then a fresh summary and Footer. Stops at the first
// truncated or corrupt record. Throws BagError when input is not an MCAP file at all, or when
// output cannot be written.
RecoverResult recover_mcap(const std::filesystem::path& input, const std::filesystem::path& output);

// The same, replacing `path` (through a temporary file in the same folder, renamed at the end).
RecoverResult recover_mcap_in_place(const std::filesystem::path& path);

}  // namespace evrace::bag
