#pragma once
// Event sources beyond the built-in "file" and "synthetic", registered by name at run time.
// Libraries above the driver (the recorder's BagSource, later the simulator) cannot be linked
// into it without a cycle, so the executables that link both register them (tools/cmd_drive.cpp
// registers "bag"); make_source() and the params loader consult this registry.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evrace/driver/event_source.hpp"

namespace evrace::driver {

struct DriverParams;

using SourceFactory = std::function<std::unique_ptr<EventSource>(const DriverParams&)>;

// The names make_source() knows without registration.
const std::vector<std::string>& builtin_sources();

// Registers (or replaces) the factory for name; thread-safe. Throws std::invalid_argument for an
// empty name, a built-in name, or an empty factory.
void register_source(const std::string& name, SourceFactory factory);
// Removes a registration (tests); unknown names are ignored.
void unregister_source(const std::string& name);
// Built-in or registered.
bool source_available(const std::string& name);
// Registered names, sorted (for error messages).
std::vector<std::string> registered_sources();
// The registered factory for name, or an empty function.
SourceFactory find_source_factory(const std::string& name);

}  // namespace evrace::driver
