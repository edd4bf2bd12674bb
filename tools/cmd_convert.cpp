// placeholder: replaced by its owner
#include "commands.hpp"
namespace evrace::tools {
void register_convert(CLI::App& app) { (void)app; }
}  // namespace evrace::tools
