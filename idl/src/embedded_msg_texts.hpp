#pragma once
// The .msg texts compiled into the library (generated source, see cmake/EmbedMsgTexts.cmake).

#include <string_view>
#include <vector>

namespace evrace::msgs::detail {

struct EmbeddedMsgText {
  std::string_view ros_type;  // "pkg/msg/Type"
  std::string_view text;      // the .msg file, verbatim
};

const std::vector<EmbeddedMsgText>& embedded_msg_texts();

}  // namespace evrace::msgs::detail
