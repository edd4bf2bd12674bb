# placeholder: replaced by the message-types owner
add_library(evrace_msgs INTERFACE)
