#pragma once
// The one exception type of evrace_bag. Its message always names the file, the byte offset where
// one is known, and the bad value (a CRC pair, an opcode, a key).

#include <stdexcept>
#include <string>

namespace evrace::bag {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace evrace::bag
